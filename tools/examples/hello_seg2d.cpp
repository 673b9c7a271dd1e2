// The README's API example: built with the tools and run as a test.
#include <vkisect/vkisect.hpp>

#include <cstdio>
#include <vector>

int main()
{
    try {
        // Three segments through (1, 1), and one segment along y = 0.
        std::vector<vkisect::Segment2D> a = {{0, 0, 2, 2}, {0, 2, 2, 0}, {1, -1, 1, 3}};
        std::vector<vkisect::Segment2D> b = {{-1, 0, 3, 0}};

        vkisect::Context context;                       // lavapipe when there is no GPU
        auto gpu = vkisect::make_gpu_seg2d(context);

        // A against itself: pairs i < j.
        for (const vkisect::Hit2D& h : gpu->hits(vkisect::Seg2DQuery::within(a))) {
            std::printf("%u x %u: %s at (%g, %g), t = %g, u = %g\n", h.a, h.b,
                        std::string(vkisect::to_string(h.kind)).c_str(), h.x, h.y, h.t, h.u);
        }
        // A against B, hits per row of A.
        std::vector<uint32_t> counts = gpu->count(vkisect::Seg2DQuery::between(a, b));
        std::printf("hits per A row against B: %u %u %u\n", counts[0], counts[1], counts[2]);
    } catch (const vkisect::Error& e) {
        std::fprintf(stderr, "vkisect: %s\n", e.what());
        return 1;
    }
    return 0;
}
