// Probe: where a BVH built for one query (Accel::bvh: build + query) starts
// to beat all pairs (Accel::all_pairs), for closest hits on the uniform 3D
// scenes of vkisect-bench (tools/common/scenes3d.hpp), on the GPU backend
// (the default device) and the CPU backend. Not built by CMake;
// BENCHMARKS.md ("BVH or all pairs") quotes its figures and
// vkisect::bvh_pays_off (host/src/segtri_scene.cpp) follows them. Build
// against a build tree and run:
//
//   g++ -std=c++20 -O2 -Ihost/include -Itools/common tools/bench/probes/accel_crossover.cpp \
//       tools/common/scenes3d.cpp build/host/libvkisect.a -lvulkan -lpthread -o /tmp/accel_crossover &&
//       /tmp/accel_crossover
//
// Prints, per backend and size, the best of three wall times of each choice
// (after one untimed query that compiles the kernels).
#include <vkisect/vkisect.hpp>

#include "scenes3d.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>

int main()
{
    using namespace vkisect;
    Context context;
    auto gpu = make_gpu_segtri(context);
    auto cpu = make_cpu_segtri();
    std::printf("device: %s\n", context.device().name.c_str());
    std::printf("%-4s %8s %8s %12s %12s %12s %8s\n", "", "segments", "tris", "pairs", "all pairs s", "bvh s",
                "all/bvh");
    for (SegTriBackend* backend : {gpu.get(), cpu.get()}) {
        for (size_t m : {16, 64, 256, 1024, 4096}) {
            for (size_t n : {64, 256, 1024, 4096, 16384}) {
                std::vector<Triangle3D> t = tools::uniform_triangles(m, 2);
                std::vector<Segment3D> s = tools::uniform_segments3d(n, 1);
                SegTriQuery q{s, t, false};
                auto best_of = [&](Accel accel) {
                    QueryOptions o;
                    o.accel = accel;
                    backend->closest(q, o); // untimed: compiles the kernels on first use
                    double best = 1e30;
                    for (int r = 0; r < 3; ++r) {
                        auto t0 = std::chrono::steady_clock::now();
                        backend->closest(q, o);
                        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
                    }
                    return best;
                };
                double all = best_of(Accel::all_pairs);
                double bvh = best_of(Accel::bvh);
                std::printf("%-4s %8zu %8zu %12.3g %12.5f %12.5f %8.2f\n", std::string(backend->name()).c_str(), n, m,
                            double(n) * double(m), all, bvh, all / bvh);
                std::fflush(stdout);
            }
        }
    }
}
