// Probe: exact 3D precision's figures (shaders/common/segtri.glsl), quoted by
// ACCURACY.md and BENCHMARKS.md ("Exact 3D precision"):
//   1. wrong kinds (kind or feature against the exact oracle on CGAL's
//      rationals, tools/common/exact_oracle_3d.hpp) and leaks (segments
//      exactly through the closed mesh's vertices and edge midpoints with no
//      hit on it) on adversarial_float_segtri_scene, segments and rays, in
//      both precisions;
//   2. per workload, the share of pairs the first pass leaves undecided
//      (segtri_filter) and the share whose decision runs the C++ exact stage
//      (orient3d evaluations counted through SEGTRI_EXACT_PROBE);
//   3. the time of exact and float precision side by side (closest and
//      count, the fastest of five rounds), CPU backend and GPU backend (the
//      first Vulkan device), all pairs and through a BVH.
// `exact3d share` runs part 2 alone, `exact3d time` part 3 alone.
// Not built by CMake. Build and run (from the repository root, after a build
// in build/):
//
//   g++ -std=c++20 -O2 -ffp-contract=off -Ihost/include -Ihost/src -Ishaders -Itools/common \
//       -Ibuild/host/generated tools/bench/probes/exact3d.cpp build/tools/libvkisect_tools_common.a \
//       build/host/libvkisect.a -lvulkan -lgmp -lmpfr -o /tmp/exact3d && /tmp/exact3d
#include <cstdint>

namespace {
thread_local uint64_t exact_evaluations = 0;
}
#define SEGTRI_EXACT_PROBE() ++exact_evaluations

#include "exact_oracle_3d.hpp"
#include "scenes3d.hpp"
#include "shared_formulas.hpp"

#include <vkisect/vkisect.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>

using namespace vkisect;

namespace {

shared::vec3 v(float x, float y, float z) { return shared::vec3(x, y, z); }

shared::SegTriRecord decide(const Segment3D& s, const Triangle3D& t, bool ray, bool exact)
{
    return shared::segtri_intersect(v(s.x0, s.y0, s.z0), v(s.x1, s.y1, s.z1), v(t.x0, t.y0, t.z0), v(t.x1, t.y1, t.z1),
                                    v(t.x2, t.y2, t.z2), ray, exact);
}

void accuracy(bool rays)
{
    tools::FloatSegTriSet set = tools::adversarial_float_segtri_scene(4, 400, rays ? 21 : 20);
    const size_t cube = tools::lattice_cube(4).size();
    const auto& segs = set.scene.segments;
    const auto& tris = set.scene.triangles;
    for (bool exact : {true, false}) {
        uint64_t wrong = 0, false_miss = 0, false_hit = 0, leaks = 0, meets = 0;
        for (size_t i = 0; i < segs.size(); ++i) {
            bool on_mesh = false;
            for (size_t j = 0; j < tris.size(); ++j) {
                tools::ExactSegTri want = tools::exact_oracle_3d(segs[i], tris[j], rays);
                shared::SegTriRecord got = decide(segs[i], tris[j], rays, exact);
                const bool want_hit = is_hit(want.kind);
                const bool got_hit = shared::segtri_is_hit(got.kind);
                meets += want_hit;
                const bool feature = want.kind == SegTriKind::edge || want.kind == SegTriKind::vertex;
                wrong += static_cast<uint32_t>(want.kind) != got.kind || (feature && want.feature != got.feature);
                false_miss += want_hit && !got_hit;
                false_hit += !want_hit && got_hit;
                on_mesh = on_mesh || (j < cube && got_hit);
            }
            leaks += i >= set.first_through && !on_mesh;
        }
        std::printf("%-28s %-6s pairs %zu meet %llu: wrong kind or feature %llu (false miss %llu, false hit %llu); "
                    "leaks %llu of %zu through-segments\n",
                    rays ? "adversarial float rays" : "adversarial float", exact ? "exact" : "float",
                    segs.size() * tris.size(), (unsigned long long)meets, (unsigned long long)wrong,
                    (unsigned long long)false_miss, (unsigned long long)false_hit, (unsigned long long)leaks,
                    segs.size() - set.first_through);
    }
}

struct Workload {
    std::string name;
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
    bool rays = false;
};

void share(const Workload& w)
{
    uint64_t pairs = 0, undecided = 0, exact_stage = 0;
    for (const Segment3D& s : w.segments) {
        for (const Triangle3D& t : w.triangles) {
            const shared::vec3 p0 = v(s.x0, s.y0, s.z0), p1 = v(s.x1, s.y1, s.z1);
            const shared::vec3 v0 = v(t.x0, t.y0, t.z0), v1 = v(t.x1, t.y1, t.z1), v2 = v(t.x2, t.y2, t.z2);
            shared::SegTriFrame f = shared::segtri_frame(v0, v1, v2);
            shared::SegTriFiltered q = shared::segtri_filter(f, v0, p0, p1 - p0, w.rays);
            ++pairs;
            undecided += q.undecided;
            const uint64_t before = exact_evaluations;
            decide(s, t, w.rays, true);
            exact_stage += exact_evaluations != before;
        }
    }
    std::printf("%-34s pairs %llu: first pass undecided %llu (%.3g), exact stage %llu (%.3g)\n", w.name.c_str(),
                (unsigned long long)pairs, (unsigned long long)undecided, double(undecided) / double(pairs),
                (unsigned long long)exact_stage, double(exact_stage) / double(pairs));
}

double seconds(const std::function<void()>& f)
{
    auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void timing(const std::string& label, SegTriBackend& backend, const SegTriQuery& q, Accel accel)
{
    // The fastest of five rounds, the precisions alternating (the first
    // round also warms the pipelines).
    double t[4] = {1e30, 1e30, 1e30, 1e30};
    for (int rep = 0; rep < 5; ++rep) {
        for (int p = 0; p < 2; ++p) {
            QueryOptions o;
            o.accel = accel;
            o.precision = p == 0 ? Precision::exact : Precision::float32;
            t[p] = std::min(t[p], seconds([&] { backend.closest(q, o); }));
            t[2 + p] = std::min(t[2 + p], seconds([&] { backend.count(q, o); }));
        }
    }
    std::printf("%-44s closest: exact %.3f s, float %.3f s, exact / float %.2f; count: exact %.3f s, float %.3f s, "
                "exact / float %.2f\n",
                label.c_str(), t[0], t[1], t[0] / t[1], t[2], t[3], t[2] / t[3]);
}

// 3: both precisions side by side, closest and count.
void times()
{
    std::printf("\n3. Time, exact and float precision side by side\n");
    std::vector<Segment3D> segs = tools::sphere_workload_segments(20000, 5, 0.5f);
    std::vector<Triangle3D> sphere = tools::uv_sphere(200, 201, 0.5f, 0.5f, 0.5f, 0.35f);
    std::vector<Segment3D> usegs = tools::uniform_segments3d(4000, 6);
    std::vector<Segment3D> usegs_large = tools::uniform_segments3d(16000, 8);
    std::vector<Triangle3D> utris = tools::uniform_triangles(4000, 7);
    auto cpu = make_cpu_segtri();
    timing("cpu, uniform 4000 x 4000, all pairs", *cpu, {usegs, utris, false}, Accel::all_pairs);
    timing("cpu, sphere 20000 x 79,600 triangles, bvh", *cpu, {segs, sphere, false}, Accel::bvh);
    Context context;
    std::printf("gpu: %s\n", context.device().name.c_str());
    auto gpu = make_gpu_segtri(context);
    timing("gpu, uniform 4000 x 4000, all pairs", *gpu, {usegs, utris, false}, Accel::all_pairs);
    timing("gpu, uniform 16000 x 4000, all pairs", *gpu, {usegs_large, utris, false}, Accel::all_pairs);
    timing("gpu, sphere 20000 x 79,600 triangles, bvh", *gpu, {segs, sphere, false}, Accel::bvh);
    // Exact incidences, where the first pass leaves pairs to the second.
    tools::SegTriSet aimed{tools::aimed_segments(8, 8000, 4), tools::lattice_cube(8)};
    timing("cpu, aimed lattice 8000 x 768, all pairs", *cpu, {aimed.segments, aimed.triangles, false},
           Accel::all_pairs);
    timing("gpu, aimed lattice 8000 x 768, all pairs", *gpu, {aimed.segments, aimed.triangles, false},
           Accel::all_pairs);
}

} // namespace

int main(int argc, char** argv)
{
    if (argc > 1 && std::string(argv[1]) == "time") {
        times();
        return 0;
    }
    const bool share_only = argc > 1 && std::string(argv[1]) == "share";
    if (!share_only) {
        std::printf("1. Adversarial float sets against the exact oracle\n");
        accuracy(false);
        accuracy(true);
    }

    std::printf("\n2. Share of pairs left to the exact stage\n");
    std::vector<Workload> workloads;
    workloads.push_back({"uniform 2000 x 2000", tools::uniform_segments3d(2000, 1), tools::uniform_triangles(2000, 2)});
    workloads.push_back({"sphere workload 300 x 20k-triangle sphere", tools::sphere_workload_segments(300, 3, 0.5f),
                         tools::uv_sphere(100, 101, 0.5f, 0.5f, 0.5f, 0.35f)});
    tools::SegTriSet aimed{tools::aimed_segments(8, 2000, 4), tools::lattice_cube(8)};
    workloads.push_back({"aimed lattice 2000 x 768", aimed.segments, aimed.triangles});
    tools::FloatSegTriSet adv = tools::adversarial_float_segtri_scene(4, 400, 20);
    workloads.push_back({"adversarial float", adv.scene.segments, adv.scene.triangles});
    for (const Workload& w : workloads) {
        share(w);
    }
    if (share_only) {
        return 0;
    }

    times();
    return 0;
}
