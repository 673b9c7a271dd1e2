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
// each benchmark. vkisect's GPU results must equal its CPU scene's bit for
// bit (a difference fails the run); the peers' agreement with vkisect (same
// hit or miss and, for closest, the same triangle) is reported.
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
};

struct SceneBenchRow {
    std::string benchmark;  // sphere_closest/1000000
    std::string backend;    // gpu, gpu-lbvh, cpu, embree, cgal
    double build_seconds = 0;
    double query_seconds = 0;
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
