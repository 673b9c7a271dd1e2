// Probe: where the 2D broad phase built for one query (Accel::bvh: build +
// query) starts to beat all pairs (Accel::all_pairs), for hits of uniform
// segments (tools/common/scenes.hpp: A of length up to 0.1 against B of
// length up to 0.1 in the unit square), on the GPU backend (the default
// device) and the CPU backend. Not built by CMake; BENCHMARKS.md ("2D broad
// phase or all pairs") quotes its figures and
// vkisect::seg2d_broad_phase_pays_off (host/src/seg2d.cpp) follows them.
// Build against a build tree and run:
//
//   g++ -std=c++20 -O2 -Ihost/include -Itools/common tools/bench/probes/seg2d_crossover.cpp \
//       tools/common/scenes.cpp build/host/libvkisect.a -lvulkan -lpthread -o /tmp/seg2d_crossover &&
//       /tmp/seg2d_crossover
//
// Prints, per backend and size, the best of three wall times of each choice
// (after one untimed query that compiles the kernels).
#include <vkisect/vkisect.hpp>

#include "scenes.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>

int main()
{
    using namespace vkisect;
    Context context;
    auto gpu = make_gpu_seg2d(context);
    auto cpu = make_cpu_seg2d();
    std::printf("device: %s\n", context.device().name.c_str());
    std::printf("%-4s %8s %8s %12s %12s %12s %8s\n", "", "A", "B", "pairs", "all pairs s", "bvh s", "all/bvh");
    for (Seg2DBackend* backend : {gpu.get(), cpu.get()}) {
        for (size_t m : {16, 64, 256, 1024, 4096}) {
            for (size_t n : {64, 256, 1024, 4096, 16384}) {
                std::vector<Segment2D> b = tools::uniform_segments(m, 2);
                std::vector<Segment2D> a = tools::uniform_segments(n, 1);
                Seg2DQuery q = Seg2DQuery::between(a, b);
                auto best_of = [&](Accel accel) {
                    QueryOptions o;
                    o.accel = accel;
                    backend->hits(q, o); // untimed: compiles the kernels on first use
                    double best = 1e30;
                    for (int r = 0; r < 3; ++r) {
                        auto t0 = std::chrono::steady_clock::now();
                        backend->hits(q, o);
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
