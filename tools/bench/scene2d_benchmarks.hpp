// The 2D scene benchmarks (vkisect-bench --scenes-2d): vkisect's 2D broad
// phase (a BVH over B's segments, built inside each query) on large sets,
// against peers on the same data in the same run:
// - map_crossings/N: every hit of within(fixed_length_segments(N, 1, 0.05))
//   (a map: midpoints uniform in the unit square, angles uniform, length
//   0.05);
// - mixed_crossings/N: every hit of within(mixed_length_segments(N, 2))
//   (long segments across the square among short ones, three dense
//   clusters, points);
// - rays_walls_closest/R: closest() of R rays (uniform_rays(R, 3): origins
//   uniform in the unit square, directions uniform) against W walls
//   (fixed_length_segments(W, 1, 0.05): the map itself when W = N).
// vkisect's rows: the GPU backend (the context's device) with Accel::automatic,
// and for the map with Accel::bvh and Accel::all_pairs too; the CPU backend
// (every core) with Accel::automatic, its result the reference. Every GPU
// result must equal the CPU backend's (hits: the same (a, b, kind) in every
// record; closest: identical records), or the row fails. Peers: the plain
// loop (A x A: both orders of every pair), CGAL's box intersection and
// surface sweep, GEOS's noder (hit sets; GEOS on the first geos_segments
// segments of a larger set, as <set>/geos_segments with vkisect's rows
// again); CGAL's AABB tree (rays: the first cgal_rays of them, likewise).
// Their agreement with vkisect is reported, not enforced.
#pragma once

#include <vkisect/vkisect.hpp>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace vkisect::bench {

struct Scene2DBenchOptions {
    size_t map_segments = 100'000;   // N of map_crossings and mixed_crossings
    size_t rays = 1'000'000;         // R of rays_walls_closest
    size_t walls = 100'000;          // W of rays_walls_closest (not an option of vkisect-bench)
    size_t cgal_rays = 20'000;       // rays CGAL's AABB tree answers (the first ones), with vkisect again
    bool cgal = true;                // CGAL's peers (the sweep takes the longest)
    bool geos = true;                // GEOS's noder
    size_t geos_segments = 20'000;   // GEOS nodes sets up to this size whole, larger ones' first this many (as
                                     // <set>/geos_segments, with vkisect's rows again): the whole map took it
                                     // 11 minutes and 14 GB
    bool loop = true;                // the plain loop, all N x N pairs of A x A
    bool gpu_all_pairs = true;       // the map's GPU query with Accel::all_pairs (20 to 30 s at N = 100000)
};

struct Scene2DBenchRow {
    std::string benchmark;      // map_crossings/100000
    std::string backend;        // gpu, gpu bvh, gpu all pairs, cpu, loop, cgal box, cgal sweep, geos, cgal aabb
    double build_seconds = 0;   // a peer's conversion and structure, timed apart; vkisect's rows: 0 (the
                                // BVH is built inside the query, whose time includes it)
    double query_seconds = 0;   // wall time of the call
    double device_seconds = -1; // GPU rows: QueryStats::device_seconds (the submits' GPU time); -1: none
    uint64_t results = 0;       // hits (pairs i < j), intersection points, crossings, or rays that hit
    std::string agreement;      // "reference", "identical to cpu", or the peer's agreement with vkisect
    bool failed = false;        // a vkisect GPU result differs from the CPU backend's
};

struct Scene2DBenchResults {
    std::vector<Scene2DBenchRow> rows;
    std::vector<std::string> notes; // peers not run and why; the map query against its target
};

// Runs the benchmarks; progress lines on `progress`.
Scene2DBenchResults run_scene2d_benchmarks(Context& context, const Scene2DBenchOptions& options,
                                           std::FILE* progress);

// The table, with each row's (build + query) time as a ratio to vkisect GPU
// (Accel::automatic, after its first query)'s ("/ gpu" >= 1: vkisect's GPU
// backend faster), then the notes.
void print_scene2d_table(std::FILE* out, const Scene2DBenchResults& results);

} // namespace vkisect::bench
