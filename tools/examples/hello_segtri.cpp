// The README's 3D API example: built with the tools and run as a test.
#include <vkisect/vkisect.hpp>

#include <cstdio>
#include <vector>

int main()
{
    try {
        // A unit square in z = 0 as two triangles sharing the diagonal (0,0)-(1,1).
        std::vector<vkisect::Triangle3D> mesh = {{0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 0, 1, 1, 0, 0, 1, 0}};
        // A segment through the shared diagonal, and a ray from below.
        std::vector<vkisect::Segment3D> segments = {{0.5f, 0.5f, -1, 0.5f, 0.5f, 1}};
        std::vector<vkisect::Segment3D> rays = {{0.25f, 0.75f, -2, 0.25f, 0.75f, -1}};

        vkisect::Context context;                       // lavapipe when there is no GPU
        auto gpu = vkisect::make_gpu_segtri(context);

        // Every hit: the diagonal is an edge of both triangles.
        for (const vkisect::SegTriHit& h : gpu->hits({segments, mesh})) {
            std::printf("segment %u x triangle %u: %s %u at (%g, %g, %g), r = %g\n", h.seg, h.tri,
                        std::string(vkisect::to_string(h.kind)).c_str(), h.feature, h.x, h.y, h.z, h.r);
        }
        // The closest hit of each ray (r >= 0, unbounded).
        for (const vkisect::SegTriHit& h : gpu->closest({rays, mesh, true})) {
            std::printf("ray %u: triangle %u, %s, r = %g, s = %g, t = %g\n", h.seg, h.tri,
                        std::string(vkisect::to_string(h.kind)).c_str(), h.r, h.s, h.t);
        }
        // A scene keeps the mesh and its BVH on the device for many queries.
        auto scene = vkisect::make_gpu_scene(context, mesh);
        std::vector<uint32_t> counts = scene->count({segments});
        std::printf("scene of %llu triangles: segment 0 hits %u\n",
                    static_cast<unsigned long long>(scene->info().triangles), counts[0]);
    } catch (const vkisect::Error& e) {
        std::fprintf(stderr, "vkisect: %s\n", e.what());
        return 1;
    }
    return 0;
}
