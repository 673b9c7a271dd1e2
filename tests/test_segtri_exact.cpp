// Exact precision of the 3D queries (shaders/common/segtri.glsl's contract)
// against an exact oracle independent of vkisect's formulas (orientation
// predicates on CGAL's exact rationals, exact_oracle_3d.hpp), on float32 sets
// built to defeat float32 decisions (tools/common/scenes3d.hpp's
// adversarial_float_segtri_scene): every kind and feature right, no segment
// through a shared vertex or edge of the closed mesh lost, the reported
// coordinates agreeing with the kind; float precision misjudges these sets
// (they are adversarial). The filter's bounds against the exact signs of its
// values, near 0. Then the broad phase against all pairs, and the GPU
// against the CPU in both precisions, element by element.
#include "exact_oracle_3d.hpp"
#include "gpu_fixture.hpp"
#include "scenes3d.hpp"
#include "shared_formulas.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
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

// Segments nearly parallel to a triangle's plane, crossing it well inside
// the triangle at angles 2^-3 to 2^-22: their den (and, starting near the
// plane, their num) is small against its error bound, where the float ratio
// num / den loses its digits. Random triangles in the unit cube, each with
// segments of length 1/4 through random interior points, rounded to
// float32.
FloatSet grazing_set()
{
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    FloatSet set;
    set.name = "grazing";
    while (set.triangles.size() < 12) {
        const glm::dvec3 a(unit(rng), unit(rng), unit(rng)), b(unit(rng), unit(rng), unit(rng)),
            c(unit(rng), unit(rng), unit(rng));
        const glm::dvec3 normal = glm::cross(b - a, c - a);
        if (glm::length(normal) < 0.2) {
            continue; // small or thin: few interior points far from its edges
        }
        const Triangle3D t{float(a.x), float(a.y), float(a.z), float(b.x), float(b.y),
                           float(b.z), float(c.x), float(c.y), float(c.z)};
        set.triangles.push_back(t);
        const glm::dvec3 n = glm::normalize(normal);
        for (int k = 3; k <= 22; ++k) {
            for (int j = 0; j < 4; ++j) {
                const double l = 0.2 + 0.3 * unit(rng), m = 0.2 + 0.3 * unit(rng);
                const glm::dvec3 at = a + (b - a) * l + (c - a) * m; // barycentric weights of at least 0.2
                const glm::dvec3 w(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
                const glm::dvec3 along = glm::normalize(w - n * glm::dot(w, n));
                const double angle = std::ldexp(1.0, -k) * (j % 2 == 0 ? 1.0 : -1.0);
                const glm::dvec3 d = (along * std::cos(angle) + n * std::sin(angle)) * 0.25;
                const double before = 0.1 + 0.8 * unit(rng);
                const glm::dvec3 p0 = at - d * before, p1 = at + d * (1.0 - before);
                set.segments.push_back({float(p0.x), float(p0.y), float(p0.z), float(p1.x), float(p1.y), float(p1.z)});
            }
        }
    }
    set.first_through = set.segments.size();
    return set;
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
    std::vector<FloatSet> sets = float_sets();
    // Where the filter's values may overflow (from 2^31, segtri_sides) and
    // where the frame's products do (s and t were NaN at 2^100).
    for (int e : {35, 100}) {
        sets.push_back(scaled(sets[0], e));
    }
    for (const FloatSet& set : sets) {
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
                    // r places the hit on the triangle: the point at r lies
                    // in the triangle's BVH box (bvh_types.glsl, with the
                    // traversal's pad for the segment) on these scenes. r
                    // once came out 2^-126 for a vertex hit at 1/6 of a
                    // segment nearly parallel to the plane (its bound:
                    // HitParametersAreWithinTheirBoundOfTheExactOnes).
                    const double px = double(s.x0) + double(h.r) * (double(s.x1) - double(s.x0));
                    const double py = double(s.y0) + double(h.r) * (double(s.y1) - double(s.y0));
                    const double pz = double(s.z0) + double(h.r) * (double(s.z1) - double(s.z0));
                    const double lo[3] = {std::min({t.x0, t.x1, t.x2}), std::min({t.y0, t.y1, t.y2}),
                                          std::min({t.z0, t.z1, t.z2})};
                    const double hi[3] = {std::max({t.x0, t.x1, t.x2}), std::max({t.y0, t.y1, t.y2}),
                                          std::max({t.z0, t.z1, t.z2})};
                    const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
                    const double magnitude =
                        std::max<double>({std::abs(s.x0), std::abs(s.y0), std::abs(s.z0), std::abs(s.x1),
                                          std::abs(s.y1), std::abs(s.z1), std::abs(lo[0]), std::abs(lo[1]),
                                          std::abs(lo[2]), std::abs(hi[0]), std::abs(hi[1]), std::abs(hi[2])});
                    const double pad = extent * 0x1p-7 + magnitude * 0x1p-19;
                    const double p[3] = {px, py, pz};
                    for (int a = 0; a < 3; ++a) {
                        EXPECT_TRUE(p[a] >= lo[a] - pad && p[a] <= hi[a] + pad)
                            << set.name << ": axis " << a << " at " << p[a] << ": " << describe(h);
                    }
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

// Every exact hit strictly between the segment's ends has its r within
// 2^-10 of the exact parameter of the plane crossing, relatively
// (SEGTRI_R_RELATIVE), or 2^-126 absolutely below 2^-126: the bound the
// BVH's pruning relies on (segtri_closest_end). The grazing set puts num
// and den near their error bounds, where the float ratio is off by more.
TEST(SegTriExact, HitParametersAreWithinTheirBoundOfTheExactOnes)
{
    auto cpu = make_cpu_segtri();
    std::vector<FloatSet> sets = float_sets();
    const size_t grazing_index = sets.size();
    sets.push_back(grazing_set());
    for (int e : {-140, 35, 100}) {
        sets.push_back(scaled(sets[0], e));
    }
    const double bound = shared::SEGTRI_R_RELATIVE;
    for (const FloatSet& set : sets) {
        const SegTriQuery q = query_of(set);
        for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
            size_t checked = 0;
            for (const SegTriHit& h : cpu->hits(q, with_precision(Precision::exact, accel))) {
                const bool crossing =
                    h.kind == SegTriKind::inside || h.kind == SegTriKind::edge || h.kind == SegTriKind::vertex;
                if (!crossing || h.r == 0.0f || h.r == 1.0f) {
                    continue; // an end on the plane: r is exactly 0 or 1 (HitsAgreeWithTheirKindsAndFeatures)
                }
                const double want = tools::exact_plane_parameter_3d(set.segments[h.seg], set.triangles[h.tri]);
                const double error = std::abs(double(h.r) - want);
                EXPECT_LE(error, bound * want + 0x1p-126) << set.name << ": exact r " << want << ", " << describe(h);
                ++checked;
            }
            EXPECT_GT(checked, 500u) << set.name;
        }
    }
    // The grazing set reaches the case the exact r is for: hits whose num
    // and den the filter decides, but too near their bounds for the float
    // ratio (segtri_r_from_filter false), and the ratio is off by more than
    // the bound for some of them.
    const FloatSet& grazing = sets[grazing_index];
    size_t near_bounds = 0, ratio_outside = 0;
    for (const Segment3D& s : grazing.segments) {
        for (const Triangle3D& t : grazing.triangles) {
            const glm::vec3 p0(s.x0, s.y0, s.z0), v0(t.x0, t.y0, t.z0);
            const shared::SegTriFrame f =
                shared::segtri_frame(v0, glm::vec3(t.x1, t.y1, t.z1), glm::vec3(t.x2, t.y2, t.z2));
            const shared::SegTriSides c = shared::segtri_sides(f, v0, p0, glm::vec3(s.x1, s.y1, s.z1) - p0);
            const bool decided = std::abs(c.num) > c.err_num && std::abs(c.den) > c.err_den;
            const double want = tools::exact_plane_parameter_3d(s, t);
            if (!decided || shared::segtri_r_from_filter(c) || !(want > 0.0 && want < 1.0)) {
                continue;
            }
            const SegTriKind kind = tools::exact_oracle_3d(s, t, false).kind;
            if (kind != SegTriKind::inside && kind != SegTriKind::edge && kind != SegTriKind::vertex) {
                continue;
            }
            ++near_bounds;
            ratio_outside += std::abs(double(c.num / c.den) - want) > bound * want;
        }
    }
    EXPECT_GT(near_bounds, 100u) << "the grazing set should reach the filter-decided hits near their bounds";
    EXPECT_GT(ratio_outside, 10u) << "the float ratio stays within the bound there: the set tests little";
}

// Where the triangle frame's float32 products overflow (coordinates 2^34
// apart: D infinite) but the location's numerators do not, s and t came out
// 0 before the snap (2^-126 after it): they are the exact ones, from the
// host's double.
TEST(SegTriExact, HitCoordinatesWhereTheFrameOverflows)
{
    const float e = 0x1p34f;
    const std::vector<Triangle3D> triangles = {{0, 0, 0, e, 0, 0, 0, e, 0}};
    const std::vector<Segment3D> segments = {{0x1p20f, 0x1p21f, 1, 0x1p20f, 0x1p21f, -1}};
    auto cpu = make_cpu_segtri();
    for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
        const std::vector<SegTriHit> hits =
            cpu->hits({segments, triangles, false}, with_precision(Precision::exact, accel));
        ASSERT_EQ(hits.size(), 1u);
        EXPECT_EQ(hits[0].kind, SegTriKind::inside) << describe(hits[0]);
        EXPECT_EQ(hits[0].r, 0.5f) << describe(hits[0]);
        EXPECT_EQ(hits[0].s, 0x1p-14f) << describe(hits[0]);
        EXPECT_EQ(hits[0].t, 0x1p-13f) << describe(hits[0]);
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
    for (int e : {-140, -60, 42, 43, 100}) {
        FloatSet set = scaled(float_sets()[0], e);
        set.segments.resize(std::min<size_t>(set.segments.size(), 300));
        const SegTriQuery q = query_of(set);
        EXPECT_EQ(
            wrong_kinds(set, oracle_of(set), cpu->pairs(q, with_precision(Precision::exact, Accel::all_pairs)), true),
            0u)
            << set.name;
    }
}

// In exact precision the broad phase (the CPU scene's wide BVH) answers
// exactly as all pairs: the same hits, closest records, counts and flags.
// Its box tests are conservative, and every hit's r is within its bound of
// the exact r, which closest's pruning allows for (segtri_closest_end).
TEST(SegTriExact, BroadPhaseEqualsAllPairs)
{
    auto cpu = make_cpu_segtri();
    std::vector<FloatSet> sets = float_sets();
    sets.push_back(scaled(sets[0], -140));
    sets.push_back(scaled(sets[1], -140));
    sets.push_back(grazing_set());
    for (const FloatSet& set : sets) {
        const SegTriQuery q = query_of(set);
        const QueryOptions all = with_precision(Precision::exact, Accel::all_pairs);
        const QueryOptions bvh = with_precision(Precision::exact, Accel::bvh);
        const std::string label = set.name + ", broad phase";
        expect_same_segtri_hits(cpu->hits(q, bvh), cpu->hits(q, all), set.segments, set.triangles, label.c_str());
        expect_same_segtri_hits(cpu->closest(q, bvh), cpu->closest(q, all), set.segments, set.triangles, label.c_str());
        expect_same_elements<uint32_t>(cpu->count(q, bvh), cpu->count(q, all), label.c_str());
        expect_same_elements<uint32_t>(cpu->any(q, bvh), cpu->any(q, all), label.c_str());
    }
}

// Pairs built to put the filter's values near 0: segment ends on the plane
// or within a few ulps of it, segments through edge points and vertices,
// segments nearly parallel to the plane, at scales 2^-60 to 2^50 (from about
// 2^43 on some values overflow float32) and far from the origin, rounded to
// float32 and nudged by ulps.
struct NearZeroPair {
    glm::vec3 p0, p1, v0, v1, v2;
};

std::vector<NearZeroPair> near_zero_pairs(size_t count, uint32_t seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> scales(-60, 50);
    std::uniform_int_distribution<int> offsets(0, 14);
    std::uniform_int_distribution<int> shapes(0, 4);
    std::uniform_int_distribution<int> nudges(-3, 3);
    auto nudge = [&](float v) {
        int k = nudges(rng);
        for (; k > 0; --k) {
            v = std::nextafter(v, std::numeric_limits<float>::infinity());
        }
        for (; k < 0; ++k) {
            v = std::nextafter(v, -std::numeric_limits<float>::infinity());
        }
        return v;
    };
    auto to_float = [&](glm::dvec3 p, bool nudged) {
        glm::vec3 f(p);
        return nudged ? glm::vec3(nudge(f.x), nudge(f.y), nudge(f.z)) : f;
    };
    std::vector<NearZeroPair> pairs;
    while (pairs.size() < count) {
        const double s = std::ldexp(1.0, scales(rng));
        const glm::dvec3 offset = glm::dvec3(unit(rng), unit(rng), unit(rng)) * s * std::ldexp(1.0, offsets(rng));
        auto random_point = [&] { return offset + glm::dvec3(unit(rng), unit(rng), unit(rng)) * s; };
        NearZeroPair q{};
        q.v0 = to_float(random_point(), false);
        q.v1 = to_float(random_point(), false);
        q.v2 = to_float(random_point(), false);
        const glm::dvec3 a(q.v0), b(q.v1), c(q.v2);
        const double l = (unit(rng) + 1.0) / 2.0, m = (unit(rng) + 1.0) / 2.0;
        const glm::dvec3 in_plane = a + (b - a) * l + (c - a) * m * (1.0 - l); // on the triangle (or its plane)
        const glm::dvec3 on_edge = shapes(rng) < 2 ? a + (b - a) * l : b + (c - b) * l;
        const glm::dvec3 dir = glm::dvec3(unit(rng), unit(rng), unit(rng)) * s;
        const bool nudged = shapes(rng) < 3;
        switch (shapes(rng)) {
        case 0: // an end on the plane
            q.p0 = to_float(in_plane, nudged);
            q.p1 = to_float(in_plane + dir, false);
            break;
        case 1: // the other end on the plane
            q.p0 = to_float(in_plane - dir, false);
            q.p1 = to_float(in_plane, nudged);
            break;
        case 2: // through an edge point
            q.p0 = to_float(on_edge - dir, nudged);
            q.p1 = to_float(on_edge + dir * l, nudged);
            break;
        case 3: // through a vertex
            q.p0 = to_float(b - dir, nudged);
            q.p1 = to_float(b + dir, nudged);
            break;
        default: // nearly parallel to the plane
            q.p0 = to_float(in_plane + dir * 1e-3, nudged);
            q.p1 = to_float(in_plane + (b - a) * m + (c - a) * l, nudged);
            break;
        }
        pairs.push_back(q);
    }
    return pairs;
}

// Sets the x86 flush modes (FTZ, DAZ: float32 subnormals read and written as
// 0) for its lifetime, where on is set and the target has them.
#if defined(__SSE__)
constexpr bool can_flush_subnormals = true;
class FlushSubnormals {
public:
    explicit FlushSubnormals(bool on) : saved_(_mm_getcsr())
    {
        if (on) {
            _mm_setcsr(saved_ | 0x8040u); // FTZ (bit 15) and DAZ (bit 6)
        }
    }
    ~FlushSubnormals() { _mm_setcsr(saved_); }
    FlushSubnormals(const FlushSubnormals&) = delete;
    FlushSubnormals& operator=(const FlushSubnormals&) = delete;

private:
    unsigned saved_;
};
#else
constexpr bool can_flush_subnormals = false;
struct FlushSubnormals {
    explicit FlushSubnormals(bool) {}
};
#endif

// Every sign the filter decides (|value| > its bound: num, dn, den and the
// three edge volumes) is the exact sign on the input points, computed on
// CGAL's rationals, also where float32 subnormals flush to 0 (inputs
// included, as on devices that flush them). The set is hard enough that
// float32 signs are wrong for some values, and the filter decides many.
TEST(SegTriExact, FilterDecidesOnlyExactSigns)
{
    using R = CGAL::Exact_rational;
    using C = tools::detail::RationalClassifier;
    auto rational = [](glm::vec3 p) { return tools::detail::rational_point(p.x, p.y, p.z); };
    for (bool flush : {false, true}) {
        if (flush && !can_flush_subnormals) {
            continue;
        }
        size_t values = 0, decided = 0, wrong = 0, float_wrong = 0;
        for (const NearZeroPair& q : near_zero_pairs(20000, flush ? 8 : 7)) {
            const C::V3 p0 = rational(q.p0), p1 = rational(q.p1), v0 = rational(q.v0), v1 = rational(q.v1),
                        v2 = rational(q.v2);
            const C::V3 d = p1 - p0;
            const C::V3 n = C::cross(v1 - v0, v2 - v0);
            const R num = C::dot(n, v0 - p0);
            const R den = C::dot(n, d);
            const R exact[6] = {num,
                                den - num,
                                den,
                                C::dot(d, C::cross(v0 - p0, v1 - p0)),
                                C::dot(d, C::cross(v1 - p0, v2 - p0)),
                                C::dot(d, C::cross(v2 - p0, v0 - p0))};
            float value[6], err[6];
            {
                FlushSubnormals mode(flush);
                const shared::SegTriFrame f = shared::segtri_frame(q.v0, q.v1, q.v2);
                const glm::vec3 dir = q.p1 - q.p0;
                const shared::SegTriSides c = shared::segtri_sides(f, q.v0, q.p0, dir);
                const shared::SegTriEdgeVolumes e = shared::segtri_edge_volumes(f, c, dir);
                const float v[6] = {c.num, c.dn, c.den, e.w.x, e.w.y, e.w.z};
                const float b[6] = {c.err_num, c.err_dn, c.err_den, e.err.x, e.err.y, e.err.z};
                std::copy(v, v + 6, value);
                std::copy(b, b + 6, err);
            }
            for (int k = 0; k < 6; ++k) {
                const int want = C::sign(exact[k]);
                const int got = value[k] > 0.0f ? 1 : (value[k] < 0.0f ? -1 : 0);
                ++values;
                float_wrong += got != want;
                if (std::abs(value[k]) > err[k]) {
                    ++decided;
                    wrong += got != want;
                }
            }
        }
        EXPECT_EQ(wrong, 0u) << "flush " << flush;
        EXPECT_GT(float_wrong, values / 200) << "flush " << flush << ": the set should reach float32's failures";
        // (The set's largest scales pass the filter's size limit, 2^31,
        // where it decides nothing.)
        EXPECT_GT(decided, values * 2 / 5) << "flush " << flush << ": the filter should decide many values";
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
    sets.push_back(scaled(sets[0], 26)); // the filter's size just below its limit, 2^31
    sets.push_back(scaled(sets[0], 35)); // exact: the filter's bounds infinite, every pair the host's
    sets.push_back(grazing_set());
    for (const FloatSet& set : sets) {
        const SegTriQuery q = query_of(set);
        for (Precision p : {Precision::exact, Precision::float32}) {
            if (p == Precision::float32 && set.name.ends_with("2^35")) {
                continue; // float precision's s and t overflow there (NaN), on both backends
            }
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
