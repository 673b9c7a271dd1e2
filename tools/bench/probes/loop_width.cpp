// Probe: the 2D count loop of peers_loop.cpp (same arithmetic, same order)
// on random data, to measure what the SIMD width alone is worth on a CPU.
// Not built by CMake; BENCHMARKS.md quotes its figures. Build and run each
// width in one sitting:
//
//   for w in 512 256 128; do
//     g++ -O3 -march=native -ffp-contract=off -fopenmp -mprefer-vector-width=$w
//     \
//         tools/bench/probes/loop_width.cpp -o /tmp/loop_width_$w &&
//         /tmp/loop_width_$w
//   done
//
// Prints pairs/s of three repetitions at N = M = 16384, and the hit total
// (equal at every width).
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>
int main()
{
    const int N = 16384;
    std::mt19937 g(1);
    std::uniform_real_distribution<float> U(0, 1);
    std::vector<float> ax(N), ay(N), arx(N), ary(N), bx(N), by(N), bsx(N), bsy(N);
    for (int i = 0; i < N; i++) {
        ax[i] = U(g);
        ay[i] = U(g);
        arx[i] = U(g) * 0.3f - 0.15f;
        ary[i] = U(g) * 0.3f - 0.15f;
        bx[i] = U(g);
        by[i] = U(g);
        bsx[i] = U(g) * 0.3f - 0.15f;
        bsy[i] = U(g) * 0.3f - 0.15f;
    }
    std::vector<uint32_t> cnt(N);
    for (int rep = 0; rep < 3; rep++) {
        auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(dynamic, 16)
        for (int i = 0; i < N; i++) {
            const float x0 = ax[i], y0 = ay[i], rx = arx[i], ry = ary[i];
            uint32_t h = 0;
            const float* __restrict X = bx.data();
            const float* __restrict Y = by.data();
            const float* __restrict SX = bsx.data();
            const float* __restrict SY = bsy.data();
            for (int j = 0; j < N; j++) {
                float qpx = X[j] - x0, qpy = Y[j] - y0;
                float d = rx * SY[j] - ry * SX[j];
                float tn = qpx * SY[j] - qpy * SX[j];
                float un = qpx * ry - qpy * rx;
                float s = d < 0 ? -1.f : 1.f;
                d *= s;
                tn *= s;
                un *= s;
                h += ((d != 0) & (tn >= 0) & (tn <= d) & (un >= 0) & (un <= d)) ? 1u : 0u;
            }
            cnt[i] = h;
        }
        double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        uint64_t tot = 0;
        for (auto c : cnt)
            tot += c;
        printf("%.3g pairs/s total %llu\n", double(N) * N / dt, (unsigned long long)tot);
    }
}
