// A consumer of vkisect (installed package or add_subdirectory): one 2D and
// one 3D query on the CPU backends, and one 2D query on the GPU (lavapipe
// when there is no GPU), which runs the shaders embedded in the library.
// Exits 0 only if every result is the expected one.
#include <vkisect/vkisect.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace {

int failures = 0;

void expect(bool ok, const char* what)
{
    if (!ok) {
        std::fprintf(stderr, "consumer: FAILED: %s\n", what);
        ++failures;
    }
}

// Two segments crossing at (1, 1), halfway along each.
void check_seg2d(vkisect::Seg2DBackend& backend, const std::vector<vkisect::Segment2D>& a,
                 const std::vector<vkisect::Segment2D>& b)
{
    std::vector<vkisect::Hit2D> hits = backend.hits(vkisect::Seg2DQuery::between(a, b));
    std::printf("%s seg2d: %zu hit(s)", std::string(backend.name()).c_str(), hits.size());
    for (const vkisect::Hit2D& h : hits) {
        std::printf("; %u x %u: %s at (%g, %g), t = %g, u = %g", h.a, h.b,
                    std::string(vkisect::to_string(h.kind)).c_str(), h.x, h.y, h.t, h.u);
    }
    std::printf("\n");
    expect(hits.size() == 1, "seg2d: one hit");
    if (hits.size() == 1) {
        const vkisect::Hit2D& h = hits[0];
        expect(h.a == 0 && h.b == 0, "seg2d: pair (0, 0)");
        expect(h.kind == vkisect::Kind2D::cross, "seg2d: kind cross");
        expect(h.x == 1.0f && h.y == 1.0f && h.t == 0.5f && h.u == 0.5f, "seg2d: at (1, 1), t = u = 0.5");
    }
}

} // namespace

int main()
{
    try {
        const std::vector<vkisect::Segment2D> a = {{0, 0, 2, 2}};
        const std::vector<vkisect::Segment2D> b = {{0, 2, 2, 0}};
        check_seg2d(*vkisect::make_cpu_seg2d(1), a, b);

        // A vertical segment through the interior of a triangle in z = 0.
        const std::vector<vkisect::Segment3D> segments = {{0.25f, 0.25f, -1, 0.25f, 0.25f, 1}};
        const std::vector<vkisect::Triangle3D> triangles = {{0, 0, 0, 1, 0, 0, 0, 1, 0}};
        std::vector<vkisect::SegTriHit> hits =
            vkisect::make_cpu_segtri(1)->hits(vkisect::SegTriQuery{segments, triangles, false});
        std::printf("cpu segtri: %zu hit(s)", hits.size());
        for (const vkisect::SegTriHit& h : hits) {
            std::printf("; segment %u x triangle %u: %s at (%g, %g, %g), r = %g, s = %g, t = %g", h.seg, h.tri,
                        std::string(vkisect::to_string(h.kind)).c_str(), h.x, h.y, h.z, h.r, h.s, h.t);
        }
        std::printf("\n");
        expect(hits.size() == 1, "segtri: one hit");
        if (hits.size() == 1) {
            const vkisect::SegTriHit& h = hits[0];
            expect(h.seg == 0 && h.tri == 0, "segtri: pair (0, 0)");
            expect(h.kind == vkisect::SegTriKind::inside, "segtri: kind inside");
            expect(h.r == 0.5f && h.x == 0.25f && h.y == 0.25f && h.z == 0.0f, "segtri: at (0.25, 0.25, 0), r = 0.5");
        }

        vkisect::Context context;
        std::printf("device: %s\n", context.device().name.c_str());
        check_seg2d(*vkisect::make_gpu_seg2d(context), a, b);
    } catch (const vkisect::Error& e) {
        std::fprintf(stderr, "consumer: vkisect: %s\n", e.what());
        return 1;
    }
    if (failures != 0) {
        return 1;
    }
    std::printf("consumer: ok\n");
    return 0;
}
