// The benchmarks of vkisect-bench: five kernels, each on vkisect's GPU and
// CPU backends and on the peers that answer it (peers.hpp), on deterministic
// scenes, N x N pairs for each size N.
//
// Kernels and backends:
//   seg2d_count     gpu cpu loop [cgal]   hits per A segment
//   seg2d_hits      gpu cpu loop          every hit (a, b, t, u)
//   segtri_count    gpu cpu loop          hits per segment
//   segtri_closest  gpu cpu loop [embree] the closest hit per segment
//   segtri_any      gpu cpu loop [embree] whether a segment hits anything
// ([cgal], [embree]: when the peer is built in.)
//
// Scenes: 2D A = uniform_segments(N, 1, 0.35), B = uniform_segments(N, 2,
// 0.35) (about 2% of pairs hit); 3D segments uniform_segments3d(N, 1),
// triangles uniform_triangles(N, 2) (tools/common/scenes*.hpp).
//
// Each benchmark runs once untimed (warm-up), then `repetitions` times timed;
// the cpu benchmark has no warm-up (its backend keeps nothing between
// queries): its first timed run is the CPU reference of its kernel and size,
// computed once by vkisect's CPU backend (untimed when the cpu benchmark is
// not selected). Every other run is compared with that reference.
// vkisect's GPU and CPU backends must equal it
// (verification.hpp): a difference marks the benchmark failed, and its
// repetitions stop. The peers are compared and their agreement recorded, but
// a difference is no failure: the loops count the special cases (parallel,
// collinear, zero-length, in-plane, degenerate) as misses, and Embree's
// triangle test is not exact at edges.
#pragma once

#include "benchmark_record.hpp"

#include <vkisect/vkisect.hpp>

#include <cstdio>
#include <optional>
#include <regex>
#include <string>
#include <vector>

namespace vkisect::bench {

struct SuiteOptions {
    std::vector<size_t> sizes;
    // Timed repetitions of every benchmark; unset: default_repetitions().
    std::optional<int> repetitions;
    // Only the benchmarks whose name it finds (std::regex_search).
    std::optional<std::regex> filter;
};

// Timed repetitions of a benchmark whose first timed run took
// `first_timed_seconds`: 5, or fewer, at least 1, so that they take about
// 1 s (the default suite then runs in under two minutes on a 2-core machine,
// where the CPU reference alone takes most of a minute at N = 16384).
int default_repetitions(double first_timed_seconds);

// The kernels, in the order they run and are reported.
const std::vector<std::string>& kernel_names();

// The names (kernel/backend/N) of the benchmarks `options` selects, in the
// order they are reported; nothing runs.
std::vector<std::string> benchmark_names(const SuiteOptions& options);

// What a run of the suite found.
struct SuiteResults {
    std::vector<BenchmarkRecord> records; // in report order
    std::vector<std::string> scene_notes; // measured hit rates of the scenes
};

// Runs the selected benchmarks on `context` (the GPU backend) and the CPU,
// writing a line per finished benchmark to `progress`. Throws vkisect::Error
// when a query fails (validation messages included).
SuiteResults run_suite(Context& context, const SuiteOptions& options, std::FILE* progress);

} // namespace vkisect::bench
