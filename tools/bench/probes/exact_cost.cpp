// Probe: exact against float 2D precision on the GPU backend, device time
// (QueryStats::device_seconds), the two alternating, three rounds: hits of
// the 100k-segment map (vkisect-bench --scenes-2d's) and the closest walls
// of 200,000 rays against it. Not built by CMake; BENCHMARKS.md ("Exact 2D
// precision") quotes its figures. Build against a build tree and run:
//
//   g++ -std=c++20 -O2 -Ihost/include -Itools/common tools/bench/probes/exact_cost.cpp \
//       tools/common/scenes.cpp build/host/libvkisect.a -lvulkan -lpthread -o /tmp/exact_cost && /tmp/exact_cost
#include "scenes.hpp"
#include <cstdio>
#include <vkisect/vkisect.hpp>
using namespace vkisect;
int main()
{
    auto map = tools::fixed_length_segments(100000, 1, 0.05f);
    auto rays = tools::uniform_rays(200000, 3);
    Context ctx;
    auto gpu = make_gpu_seg2d(ctx);
    auto q = Seg2DQuery::within(map);
    auto qr = Seg2DQuery::between(rays, map, true);
    for (int round = 0; round < 3; ++round) {
        for (Precision p : {Precision::exact, Precision::float32}) {
            QueryOptions o;
            o.precision = p;
            QueryStats st;
            o.stats = &st;
            gpu->hits(q, o);
            double map_dev = st.device_seconds;
            gpu->closest(qr, o);
            std::printf("round %d %s: map hits device %.3f s, 200k rays closest device %.3f s\n", round,
                        p == Precision::exact ? "exact" : "float", map_dev, st.device_seconds);
        }
    }
}
