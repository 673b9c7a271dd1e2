// vkisect-bench --scenes: 3D scene queries (a BVH over the mesh) against
// Embree and CGAL's AABB_tree, build and query timed apart, in one run.
//
// Workload (the sphere): a UV sphere of `slices` x `stacks` (998,000
// triangles at 1000 x 500) centred at (0.5, 0.5, 0.5), radius 0.35;
// `segments` segments of length 0.5 from origins uniform in the unit cube,
// directions uniform on the sphere (tools/common/scenes3d.hpp). Benchmarks:
//   sphere_closest/N   build + closest hit of N segments
//   sphere_any/N       build + any hit of N segments
//   sphere_count/N     build + hits per segment of N segments (vkisect only)
//   sphere_closest/few build + closest of `few_segments` segments
//   sphere_refit_closest/N  the sphere deformed: vkisect's scenes refit
//                      (SegTriScene::refit, on the host; the "build" column),
//                      Embree built anew, then the closest hits of N segments
// each for vkisect's GPU scene (the context's device; "gpu" built on the
// host, "gpu-lbvh" built on the device, BvhBuilder), its CPU scene, Embree
// (2 threads: every core) and CGAL's AABB_tree, each structure built anew for
// each benchmark. Each backend's build + query runs `runs` times in a row
// (each a structure of its own), and the row reports the run of least build
// + query, with run 1's build + query beside it: a process's first touch of
// fresh memory costs this machine about 1 ms per MB (0.06 ms for memory
// freed and touched again), so a backend timed once pays for the memory
// that no earlier work freed (BENCHMARKS.md, "Runs per backend"). vkisect's
// GPU results must equal its CPU scene's bit for bit (a difference fails
// the run); the peers' agreement with vkisect (same hit or miss and, for
// closest, the same triangle) is reported.
#pragma once

#include <vkisect/vkisect.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace vkisect::bench {

struct SceneBenchOptions {
    size_t segments = 1'000'000;
    size_t few_segments = 1000;
    int slices = 1000;
    int stacks = 500;
    bool cgal = true; // CGAL's queries take minutes at 1M segments: --no-cgal skips them
    int runs = 3;     // build + query runs per backend and benchmark (above)
};

struct SceneBenchRow {
    std::string benchmark;  // sphere_closest/1000000
    std::string backend;    // gpu, gpu-lbvh, cpu, embree, cgal
    double build_seconds = 0; // the run of least build + query
    double query_seconds = 0;
    double first_run_seconds = 0; // run 1's build + query
    std::string agreement; // "identical", or the peers' agreement with vkisect's CPU scene
    bool failed = false;
};

// Runs the benchmarks; progress lines on `progress`.
std::vector<SceneBenchRow> run_scene_benchmarks(Context& context, const SceneBenchOptions& options,
                                                std::FILE* progress);

// The table, with each backend's (build + query) time as a ratio to vkisect
// GPU's ("Embree / gpu" >= 1: vkisect faster).
void print_scene_table(std::FILE* out, const std::vector<SceneBenchRow>& rows);

} // namespace vkisect::bench
