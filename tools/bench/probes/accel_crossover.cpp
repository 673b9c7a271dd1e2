// Probe: where a broad phase built for one query (Accel::bvh: build + query)
// starts to beat all pairs (Accel::all_pairs), on the GPU backend (the
// default device) and the CPU backend:
//   (no argument)  3D: closest hits of the bench's uniform 3D scenes
//                  (tools/common/scenes3d.hpp), segments x triangles;
//                  vkisect::bvh_pays_off (host/src/segtri_scene.cpp) follows it
//   --2d           2D: hits of uniform segments (tools/common/scenes.hpp, A
//                  and B of length up to 0.1 in the unit square), A x B;
//                  vkisect::seg2d_broad_phase_pays_off (host/src/seg2d.cpp)
// Not built by CMake; BENCHMARKS.md ("BVH or all pairs", "2D broad phase or
// all pairs") quotes its figures. Build against a build tree and run:
//
//   g++ -std=c++20 -O2 -Ihost/include -Itools/common tools/bench/probes/accel_crossover.cpp \
//       tools/common/scenes.cpp tools/common/scenes3d.cpp build/host/libvkisect.a -lvulkan -lpthread \
//       -o /tmp/accel_crossover && /tmp/accel_crossover && /tmp/accel_crossover --2d
//
// Prints, per backend and size, the best of three wall times of each choice
// (after one untimed query that compiles the kernels).
#include <vkisect/vkisect.hpp>

#include "scenes.hpp"
#include "scenes3d.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>

namespace {

// The best of three timed runs of query(options) after an untimed one.
double best_of(const std::function<void(const vkisect::QueryOptions&)>& query, vkisect::Accel accel)
{
    vkisect::QueryOptions o;
    o.accel = accel;
    query(o); // untimed: compiles the kernels on first use
    double best = 1e30;
    for (int r = 0; r < 3; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        query(o);
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
}

// One row: backend, A and B sizes, and the two choices' times.
void row(std::string_view backend, size_t n, size_t m, const std::function<void(const vkisect::QueryOptions&)>& query)
{
    const double all = best_of(query, vkisect::Accel::all_pairs);
    const double bvh = best_of(query, vkisect::Accel::bvh);
    std::printf("%-4s %8zu %8zu %12.3g %12.5f %12.5f %8.2f\n", std::string(backend).c_str(), n, m,
                double(n) * double(m), all, bvh, all / bvh);
    std::fflush(stdout);
}

} // namespace

int main(int argc, char** argv)
{
    using namespace vkisect;
    const bool two_d = argc > 1 && std::strcmp(argv[1], "--2d") == 0;
    Context context;
    std::printf("device: %s\n", context.device().name.c_str());
    std::printf("%-4s %8s %8s %12s %12s %12s %8s\n", "", two_d ? "A" : "segments", two_d ? "B" : "tris", "pairs",
                "all pairs s", "bvh s", "all/bvh");
    if (two_d) {
        auto gpu = make_gpu_seg2d(context);
        auto cpu = make_cpu_seg2d();
        for (Seg2DBackend* backend : {gpu.get(), cpu.get()}) {
            for (size_t m : {16, 64, 256, 1024, 4096}) {
                for (size_t n : {64, 256, 1024, 4096, 16384}) {
                    const std::vector<Segment2D> b = tools::uniform_segments(m, 2);
                    const std::vector<Segment2D> a = tools::uniform_segments(n, 1);
                    const Seg2DQuery q = Seg2DQuery::between(a, b);
                    row(backend->name(), n, m, [&](const QueryOptions& o) { backend->hits(q, o); });
                }
            }
        }
        return 0;
    }
    auto gpu = make_gpu_segtri(context);
    auto cpu = make_cpu_segtri();
    for (SegTriBackend* backend : {gpu.get(), cpu.get()}) {
        for (size_t m : {16, 64, 256, 1024, 4096}) {
            for (size_t n : {64, 256, 1024, 4096, 16384}) {
                const std::vector<Triangle3D> t = tools::uniform_triangles(m, 2);
                const std::vector<Segment3D> s = tools::uniform_segments3d(n, 1);
                const SegTriQuery q{s, t, false};
                row(backend->name(), n, m, [&](const QueryOptions& o) { backend->closest(q, o); });
            }
        }
    }
    return 0;
}
