// Probe: the CPU scene's build, closest, any and count on the sphere
// workload of vkisect-bench --scenes (1M segments against the
// 998,000-triangle sphere), three rounds in one process, the fastest of
// each printed last; the first round's closest records are hashed, so that
// builds of the library can be compared for identical results. With the
// argument "gpu" the same for the GPU scene. BENCHMARKS.md's "A 4-wide tree
// for the CPU scene", "An 8-wide tree where the CPU has AVX2" and "Closest
// records in the walk" alternate builds of the library through it.
//
// Build (from the repository root, after building build/host/libvkisect.a):
//   g++ -O2 -std=c++20 -Ihost/include -Itools -Itools/common \
//     tools/bench/probes/cpu_scene_rounds.cpp tools/common/scenes3d.cpp tools/common/scenes.cpp \
//     build/host/libvkisect.a -lvulkan -lpthread -o /tmp/cpu_scene_rounds
#include "scenes3d.hpp"

#include <vkisect/vkisect.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

using namespace vkisect;

namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

} // namespace

int main(int argc, char** argv)
{
    const bool gpu = argc > 1 && std::strcmp(argv[1], "gpu") == 0;
    const auto sphere = tools::uv_sphere(1000, 500, 0.5f, 0.5f, 0.5f, 0.35f);
    const auto segments = tools::sphere_workload_segments(1000000, 1, 0.5f);
    std::unique_ptr<Context> context;
    if (gpu) {
        context = std::make_unique<Context>();
    }
    double build = 1e9, closest = 1e9, any = 1e9, count = 1e9;
    for (int round = 0; round < 3; ++round) {
        const double t0 = now();
        auto scene = gpu ? make_gpu_scene(*context, sphere) : make_cpu_scene(sphere);
        const double t1 = now();
        const auto c = scene->closest({segments});
        const double t2 = now();
        const auto a = scene->any({segments});
        const double t3 = now();
        const auto n = scene->count({segments});
        const double t4 = now();
        std::printf("  round %d build %.3f closest %.3f any %.3f count %.3f\n", round, t1 - t0, t2 - t1, t3 - t2,
                    t4 - t3);
        build = std::min(build, t1 - t0);
        closest = std::min(closest, t2 - t1);
        any = std::min(any, t3 - t2);
        count = std::min(count, t4 - t3);
        if (round == 0) {
            uint64_t hash = 1469598103934665603ull; // FNV-1a over (seg, tri, r, kind)
            for (const SegTriHit& h : c) {
                uint32_t r;
                std::memcpy(&r, &h.r, 4);
                hash = (hash ^ h.seg ^ (uint64_t(h.tri) << 20) ^ (uint64_t(r) << 40) ^ uint64_t(h.kind)) *
                       1099511628211ull;
            }
            size_t flags = 0, hits = 0;
            for (uint32_t f : a) {
                flags += f;
            }
            for (uint32_t k : n) {
                hits += k;
            }
            std::printf("closest %zu records, hash %016llx; any %zu; count %zu\n", c.size(),
                        static_cast<unsigned long long>(hash), flags, hits);
        }
    }
    std::printf("%s build %.3f closest %.3f any %.3f count %.3f (fastest of 3)\n", gpu ? "gpu" : "cpu", build, closest,
                any, count);
}
