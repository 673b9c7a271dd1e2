// Exact precision of the 3D queries (shaders/common/segtri.glsl's contract)
// against an exact oracle independent of vkisect's formulas (orientation
// predicates on CGAL's exact rationals, exact_oracle_3d.hpp), on float32 sets
// built to defeat float32 decisions (tools/common/scenes3d.hpp's
// adversarial_float_segtri_scene): every kind and feature right, no segment
// through a shared vertex or edge of the closed mesh lost, the reported
// coordinates agreeing with the kind; float precision misjudges these sets
// (they are adversarial). Then the broad phase against all pairs, and the GPU
// against the CPU in both precisions, element by element.
#include "exact_oracle_3d.hpp"
#include "gpu_fixture.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <utility>

namespace vkisect::test {
namespace {

struct FloatSet {
    std::string name;
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
    bool rays = false;
    size_t first_through = 0;  // segments from here on pass exactly through the closed mesh's vertices or edges
    size_t cube_triangles = 0; // the closed mesh: triangles [0, cube_triangles)
};

std::vector<FloatSet> float_sets()
{
    std::vector<FloatSet> sets;
    for (bool rays : {false, true}) {
        tools::FloatSegTriSet s = tools::adversarial_float_segtri_scene(4, 400, rays ? 21 : 20);
        sets.push_back({rays ? "adversarial float rays" : "adversarial float", s.scene.segments, s.scene.triangles,
                        rays, s.first_through, tools::lattice_cube(4).size()});
    }
    return sets;
}

// The set scaled by 2^e (exact away from overflow and underflow; at 2^-140
// the coordinates are subnormal and the oracle reads what is left).
FloatSet scaled(const FloatSet& set, int e)
{
    FloatSet out = set;
    out.name = set.name + " x 2^" + std::to_string(e);
    auto scale = [e](float& v) { v = std::ldexp(v, e); };
    for (Segment3D& s : out.segments) {
        for (float* v : {&s.x0, &s.y0, &s.z0, &s.x1, &s.y1, &s.z1}) {
            scale(*v);
        }
    }
    for (Triangle3D& t : out.triangles) {
        for (float* v : {&t.x0, &t.y0, &t.z0, &t.x1, &t.y1, &t.z1, &t.x2, &t.y2, &t.z2}) {
            scale(*v);
        }
    }
    return out;
}

SegTriQuery query_of(const FloatSet& set) { return {set.segments, set.triangles, set.rays}; }

std::vector<tools::ExactSegTri> oracle_of(const FloatSet& set)
{
    std::vector<tools::ExactSegTri> out;
    out.reserve(set.segments.size() * set.triangles.size());
    for (const Segment3D& s : set.segments) {
        for (const Triangle3D& t : set.triangles) {
            out.push_back(tools::exact_oracle_3d(s, t, set.rays));
        }
    }
    return out;
}

// Pairs whose kind differs from the oracle's; the first few reported when `report`.
size_t wrong_kinds(const FloatSet& set, const std::vector<tools::ExactSegTri>& oracle,
                   std::span<const SegTriKind> kinds, bool report)
{
    size_t wrong = 0;
    for (size_t k = 0; k < kinds.size(); ++k) {
        if (kinds[k] != oracle[k].kind) {
            if (report && wrong < 10) {
                ADD_FAILURE() << set.name << ": segment " << k / set.triangles.size() << " x triangle "
                              << k % set.triangles.size() << ": kind " << static_cast<int>(kinds[k]) << ", exact "
                              << static_cast<int>(oracle[k].kind);
            }
            ++wrong;
        }
    }
    return wrong;
}

// Segments through the closed mesh's vertices and edges with no hit on it.
size_t leaks(const FloatSet& set, std::span<const SegTriHit> hits)
{
    std::vector<bool> hit(set.segments.size(), false);
    for (const SegTriHit& h : hits) {
        if (h.tri < set.cube_triangles) {
            hit[h.seg] = true;
        }
    }
    size_t n = 0;
    for (size_t i = set.first_through; i < set.segments.size(); ++i) {
        n += hit[i] ? 0 : 1;
    }
    return n;
}

TEST(SegTriExact, KindsEqualTheExactOracleWhereFloatPrecisionMisjudges)
{
    auto cpu = make_cpu_segtri();
    for (const FloatSet& set : float_sets()) {
        const std::vector<tools::ExactSegTri> oracle = oracle_of(set);
        const SegTriQuery q = query_of(set);
        EXPECT_EQ(wrong_kinds(set, oracle, cpu->pairs(q, with_precision(Precision::exact, Accel::all_pairs)), true), 0u)
            << set.name;
        EXPECT_GT(wrong_kinds(set, oracle, cpu->pairs(q, with_precision(Precision::float32, Accel::all_pairs)), false),
                  0u)
            << set.name << ": float precision gets every pair right, so the set tests little";
    }
}

// Every hit's feature is the oracle's, and its coordinates agree with its
// kind: a vertex's own (s, t) and point, bit for bit; on an edge, t == 0,
// s == 0 or s + t == 1 exactly; inside, s > 0, t > 0, s + t <= 1; r exactly 0
// or 1 where the hit is at the segment's end, with the end's point.
TEST(SegTriExact, HitsAgreeWithTheirKindsAndFeatures)
{
    auto cpu = make_cpu_segtri();
    for (const FloatSet& set : float_sets()) {
        const SegTriQuery q = query_of(set);
        for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
            std::vector<SegTriHit> hits = cpu->hits(q, with_precision(Precision::exact, accel));
            ASSERT_GT(hits.size(), 500u) << set.name;
            size_t checked = 0;
            for (const SegTriHit& h : hits) {
                const Segment3D& s = set.segments[h.seg];
                const Triangle3D& t = set.triangles[h.tri];
                const tools::ExactSegTri want = tools::exact_oracle_3d(s, t, set.rays);
                ASSERT_EQ(h.kind, want.kind) << set.name << ": " << describe(h);
                if (h.kind == SegTriKind::edge || h.kind == SegTriKind::vertex) {
                    EXPECT_EQ(h.feature, want.feature) << set.name << ": " << describe(h);
                }
                const float vx[3] = {t.x0, t.x1, t.x2}, vy[3] = {t.y0, t.y1, t.y2}, vz[3] = {t.z0, t.z1, t.z2};
                if (h.kind == SegTriKind::vertex) {
                    const float vs[3] = {0, 1, 0}, vt[3] = {0, 0, 1};
                    EXPECT_TRUE(h.s == vs[h.feature] && h.t == vt[h.feature] && h.x == vx[h.feature] &&
                                h.y == vy[h.feature] && h.z == vz[h.feature])
                        << set.name << ": " << describe(h);
                } else if (h.kind == SegTriKind::edge) {
                    const bool on = h.feature == 0 ? h.t == 0.0f && h.s > 0.0f && h.s < 1.0f
                                                   : (h.feature == 2 ? h.s == 0.0f && h.t > 0.0f && h.t < 1.0f
                                                                     : h.s + h.t == 1.0f && h.s > 0.0f && h.t > 0.0f);
                    EXPECT_TRUE(on) << set.name << ": " << describe(h);
                } else if (h.kind == SegTriKind::inside) {
                    EXPECT_TRUE(h.s > 0.0f && h.t > 0.0f && h.s + h.t <= 1.0f) << set.name << ": " << describe(h);
                }
                if (h.kind == SegTriKind::inside || h.kind == SegTriKind::edge || h.kind == SegTriKind::vertex) {
                    EXPECT_TRUE(h.r >= 0.0f && (set.rays || h.r <= 1.0f)) << set.name << ": " << describe(h);
                    if (h.r == 0.0f && h.kind != SegTriKind::vertex) {
                        EXPECT_TRUE(h.x == s.x0 && h.y == s.y0 && h.z == s.z0) << set.name << ": " << describe(h);
                    }
                }
                ++checked;
            }
            EXPECT_EQ(checked, hits.size());
        }
    }
}

// The segments exactly through the closed mesh's shared vertices and edge
// midpoints: exact precision reports every triangle they touch, so none
// passes through; every kind as the oracle's.
TEST(SegTriExact, NoSegmentLeaksThroughSharedVerticesAndEdges)
{
    auto cpu = make_cpu_segtri();
    for (const FloatSet& set : float_sets()) {
        const SegTriQuery q = query_of(set);
        const std::vector<SegTriHit> exact = cpu->hits(q, with_precision(Precision::exact, Accel::all_pairs));
        EXPECT_EQ(leaks(set, exact), 0u) << set.name;
        size_t through_hits = 0;
        for (const SegTriHit& h : exact) {
            through_hits += h.seg >= set.first_through && (h.kind == SegTriKind::edge || h.kind == SegTriKind::vertex);
        }
        EXPECT_GT(through_hits, 2 * (set.segments.size() - set.first_through))
            << set.name << ": a segment through a vertex or an edge meets several triangles there";
    }
}

// At 2^-140 (subnormal coordinates) and 2^100 (products beyond float32's
// range), exact precision still equals the oracle.
TEST(SegTriExact, ExtremeScalesEqualTheExactOracle)
{
    auto cpu = make_cpu_segtri();
    for (int e : {-140, -60, 100}) {
        FloatSet set = scaled(float_sets()[0], e);
        set.segments.resize(std::min<size_t>(set.segments.size(), 300));
        const SegTriQuery q = query_of(set);
        EXPECT_EQ(
            wrong_kinds(set, oracle_of(set), cpu->pairs(q, with_precision(Precision::exact, Accel::all_pairs)), true),
            0u)
            << set.name;
    }
}

// In exact precision the broad phase (the CPU BVH) finds exactly all pairs'
// hits: its box tests are conservative.
TEST(SegTriExact, BroadPhaseEqualsAllPairs)
{
    auto cpu = make_cpu_segtri();
    for (const FloatSet& set : float_sets()) {
        const SegTriQuery q = query_of(set);
        const std::vector<SegTriHit> all = cpu->hits(q, with_precision(Precision::exact, Accel::all_pairs));
        expect_same_segtri_hits(cpu->hits(q, with_precision(Precision::exact, Accel::bvh)), all, set.segments,
                                set.triangles, (set.name + ", broad phase").c_str());
    }
}

class SegTriExactGpu : public GpuTest {};

// Every query mode, all pairs and through the BVH, in both precisions,
// against the CPU backend in the same precision.
TEST_F(SegTriExactGpu, EqualsTheCpuInBothPrecisions)
{
    // (Exact 3D precision needs no shaderFloat64: the exact stage is the host's.)
    auto gpu = make_gpu_segtri(context());
    auto cpu = make_cpu_segtri();
    std::vector<FloatSet> sets = float_sets();
    sets.push_back(scaled(sets[0], -140));
    for (const FloatSet& set : sets) {
        const SegTriQuery q = query_of(set);
        for (Precision p : {Precision::exact, Precision::float32}) {
            const std::string label = set.name + (p == Precision::exact ? ", exact" : ", float");
            const QueryOptions all = with_precision(p, Accel::all_pairs);
            expect_same_elements<SegTriKind>(gpu->pairs(q, all), cpu->pairs(q, all), label.c_str());
            for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
                const QueryOptions o = with_precision(p, accel);
                const std::string l = label + (accel == Accel::bvh ? ", bvh" : ", all pairs");
                expect_same_segtri_hits(gpu->hits(q, o), cpu->hits(q, o), set.segments, set.triangles, l.c_str());
                expect_same_segtri_hits(gpu->closest(q, o), cpu->closest(q, o), set.segments, set.triangles, l.c_str());
                expect_same_elements<uint32_t>(gpu->count(q, o), cpu->count(q, o), l.c_str());
                expect_same_elements<uint32_t>(gpu->any(q, o), cpu->any(q, o), l.c_str());
            }
        }
    }
}

// Recorded all-pairs 3D queries cannot reach the host that exact precision
// needs for the pairs the device leaves undecided: refused with a clear
// error, before any buffer is looked at.
TEST_F(SegTriExactGpu, RecordedAllPairsQueriesRefuseExactPrecision)
{
    Recorder recorder(context());
    SegTriBuffers in;
    in.precision = Precision::exact; // float32 is the recorder's default for all-pairs 3D
    const std::vector<std::pair<const char*, std::function<void()>>> calls = {
        {"segtri_count", [&] { recorder.segtri_count(VK_NULL_HANDLE, in, {}); }},
        {"segtri_closest", [&] { recorder.segtri_closest(VK_NULL_HANDLE, in, {}); }},
        {"segtri_any", [&] { recorder.segtri_any(VK_NULL_HANDLE, in, {}); }},
        {"segtri_pairs", [&] { recorder.segtri_pairs(VK_NULL_HANDLE, in, {}); }},
        {"segtri_hits", [&] { recorder.segtri_hits(VK_NULL_HANDLE, in, {}, 0, {}); }},
    };
    for (const auto& [name, call] : calls) {
        try {
            call();
            ADD_FAILURE() << name << " recorded exact precision";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::unsupported_feature) << name;
            EXPECT_NE(std::string(e.what()).find(std::string("Recorder::") + name + ": exact 3D precision"),
                      std::string::npos)
                << e.what();
        }
    }
}

} // namespace
} // namespace vkisect::test
