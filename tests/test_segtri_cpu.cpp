// The C++ 3D reference backend: hand-computed cases for every kind and every
// edge and vertex index, agreement with the exact oracle where the float
// method is exact, and the relations between the queries.
#include "exact_segtri.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <vector>

namespace vkisect::test {
namespace {

constexpr Triangle3D T{0, 0, 0, 4, 0, 0, 0, 4, 0};           // V0, V1 on x, V2 on y; plane z = 0
constexpr Triangle3D collinear{0, 0, 0, 2, 0, 0, 4, 0, 0};   // collapses to [V0, V2]
constexpr Triangle3D two_equal{1, 1, 1, 1, 1, 1, 1, 1, 5};   // V0 = V1: collapses to [V0, V2] (ties prefer V0V2)
constexpr Triangle3D point_tri{1, 0, 0, 1, 0, 0, 1, 0, 0};   // a point
constexpr uint32_t none = no_feature;

struct Case {
    const char* name;
    Segment3D s;
    Triangle3D tri;
    bool ray;
    SegTriKind kind;
    uint32_t feature;
    // For hits: start (r, s, t, x, y, z) and end.
    float r, ss, t, x, y, z;
    float r_end, s_end, t_end, x_end, y_end, z_end;
};

// Every value below is worked out by hand from the geometry.
const Case cases[] = {
    {"inside", {1, 1, -1, 1, 1, 1}, T, false, SegTriKind::inside, none, 0.5f, 0.25f, 0.25f, 1, 1, 0, 0.5f, 0.25f, 0.25f, 1, 1, 0},
    {"inside, off centre", {1, 2, -3, 1, 2, 1}, T, false, SegTriKind::inside, none, 0.75f, 0.25f, 0.5f, 1, 2, 0, 0.75f, 0.25f, 0.5f, 1, 2, 0},
    {"edge V0V1", {2, 0, -1, 2, 0, 1}, T, false, SegTriKind::edge, 0, 0.5f, 0.5f, 0, 2, 0, 0, 0.5f, 0.5f, 0, 2, 0, 0},
    {"edge V1V2", {2, 2, 1, 2, 2, -1}, T, false, SegTriKind::edge, 1, 0.5f, 0.5f, 0.5f, 2, 2, 0, 0.5f, 0.5f, 0.5f, 2, 2, 0},
    {"edge V2V0", {0, 1, -1, 0, 1, 3}, T, false, SegTriKind::edge, 2, 0.25f, 0, 0.25f, 0, 1, 0, 0.25f, 0, 0.25f, 0, 1, 0},
    {"vertex V0", {0, 0, -1, 0, 0, 1}, T, false, SegTriKind::vertex, 0, 0.5f, 0, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 0},
    {"vertex V1", {4, 0, -1, 4, 0, 1}, T, false, SegTriKind::vertex, 1, 0.5f, 1, 0, 4, 0, 0, 0.5f, 1, 0, 4, 0, 0},
    {"vertex V2", {0, 4, 2, 0, 4, -2}, T, false, SegTriKind::vertex, 2, 0.5f, 0, 1, 0, 4, 0, 0.5f, 0, 1, 0, 4, 0},
    {"slanted through the interior", {0, 0, -1, 2, 2, 1}, T, false, SegTriKind::inside, none, 0.5f, 0.25f, 0.25f, 1, 1, 0, 0.5f, 0.25f, 0.25f, 1, 1, 0},
    {"outside the triangle", {3, 3, -1, 3, 3, 1}, T, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"beyond V1", {5, 0, -1, 5, 0, 1}, T, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"plane not reached", {1, 1, 1, 1, 1, 2}, T, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ends on the plane", {1, 1, -1, 1, 1, 0}, T, false, SegTriKind::inside, none, 1, 0.25f, 0.25f, 1, 1, 0, 1, 0.25f, 0.25f, 1, 1, 0},
    {"starts on the plane", {1, 1, 0, 1, 1, 5}, T, false, SegTriKind::inside, none, 0, 0.25f, 0.25f, 1, 1, 0, 0, 0.25f, 0.25f, 1, 1, 0},
    {"ends on an edge", {2, 2, 3, 2, 2, 0}, T, false, SegTriKind::edge, 1, 1, 0.5f, 0.5f, 2, 2, 0, 1, 0.5f, 0.5f, 2, 2, 0},
    {"ray reaches the plane", {1, 1, 2, 1, 1, 1}, T, true, SegTriKind::inside, none, 2, 0.25f, 0.25f, 1, 1, 0, 2, 0.25f, 0.25f, 1, 1, 0},
    {"same as a segment misses", {1, 1, 2, 1, 1, 1}, T, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ray points away", {1, 1, 1, 1, 1, 2}, T, true, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ray origin on a vertex", {4, 0, 0, 9, 9, 9}, T, true, SegTriKind::vertex, 1, 0, 1, 0, 4, 0, 0, 0, 1, 0, 4, 0, 0},
    {"parallel above", {0, 0, 1, 4, 4, 1}, T, false, SegTriKind::parallel, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"coplanar across", {-1, 1, 0, 5, 1, 0}, T, false, SegTriKind::coplanar, none, 1.0f / 6, 0, 0.25f, 0, 1, 0, 4.0f / 6, 0.75f, 0.25f, 3, 1, 0},
    {"coplanar inside", {1, 1, 0, 2, 1, 0}, T, false, SegTriKind::coplanar, none, 0, 0.25f, 0.25f, 1, 1, 0, 1, 0.5f, 0.25f, 2, 1, 0},
    {"coplanar from inside out", {1, 1, 0, 1, 5, 0}, T, false, SegTriKind::coplanar, none, 0, 0.25f, 0.25f, 1, 1, 0, 0.5f, 0.25f, 0.75f, 1, 3, 0},
    {"coplanar along edge V0V1", {-2, 0, 0, 2, 0, 0}, T, false, SegTriKind::coplanar, none, 0.5f, 0, 0, 0, 0, 0, 1, 0.5f, 0, 2, 0, 0},
    {"coplanar touching V1", {4, 0, 0, 6, -2, 0}, T, false, SegTriKind::coplanar, none, 0, 1, 0, 4, 0, 0, 0, 1, 0, 4, 0, 0},
    {"coplanar ray through", {-4, 1, 0, -3, 1, 0}, T, true, SegTriKind::coplanar, none, 4, 0, 0.25f, 0, 1, 0, 7, 0.75f, 0.25f, 3, 1, 0},
    {"coplanar apart", {5, 5, 0, 6, 6, 0}, T, false, SegTriKind::coplanar_apart, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"point inside", {1, 1, 0, 1, 1, 0}, T, false, SegTriKind::inside, none, 0, 0.25f, 0.25f, 1, 1, 0, 0, 0.25f, 0.25f, 1, 1, 0},
    {"point on edge V1V2", {1, 3, 0, 1, 3, 0}, T, false, SegTriKind::edge, 1, 0, 0.25f, 0.75f, 1, 3, 0, 0, 0.25f, 0.75f, 1, 3, 0},
    {"point at V2", {0, 4, 0, 0, 4, 0}, T, false, SegTriKind::vertex, 2, 0, 0, 1, 0, 4, 0, 0, 0, 1, 0, 4, 0},
    {"point in the plane, outside", {4, 4, 0, 4, 4, 0}, T, false, SegTriKind::coplanar_apart, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"point off the plane", {1, 1, 1, 1, 1, 1}, T, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"degenerate: crossing the collapsed segment", {1, -1, 0, 1, 1, 0}, collinear, false, SegTriKind::degenerate, none, 0.5f, 0, 0.25f, 1, 0, 0, 0.5f, 0, 0.25f, 1, 0, 0},
    {"degenerate: crossing out of plane", {3, 0, -1, 3, 0, 3}, collinear, false, SegTriKind::degenerate, none, 0.25f, 0, 0.75f, 3, 0, 0, 0.25f, 0, 0.75f, 3, 0, 0},
    {"degenerate: skew", {1, -1, 1, 1, 1, 1}, collinear, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"degenerate: overlapping", {-1, 0, 0, 1, 0, 0}, collinear, false, SegTriKind::degenerate, none, 0.5f, 0, 0, 0, 0, 0, 1, 0, 0.25f, 1, 0, 0},
    {"degenerate: collinear apart", {5, 0, 0, 7, 0, 0}, collinear, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"degenerate: two equal vertices", {0, 1, 3, 2, 1, 3}, two_equal, false, SegTriKind::degenerate, none, 0.5f, 0, 0.5f, 1, 1, 3, 0.5f, 0, 0.5f, 1, 1, 3},
    {"degenerate: through a point triangle", {1, -1, -1, 1, 1, 1}, point_tri, false, SegTriKind::degenerate, none, 0.5f, 0, 0, 1, 0, 0, 0.5f, 0, 0, 1, 0, 0},
    {"degenerate: past a point triangle", {1, -1, -1, 1, 1, 2}, point_tri, false, SegTriKind::disjoint, none, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0},
    {"degenerate: zero-length segment on it", {3, 0, 0, 3, 0, 0}, collinear, false, SegTriKind::degenerate, none, 0, 0, 0.75f, 3, 0, 0, 0, 0, 0.75f, 3, 0, 0},
    {"degenerate: ray reaching it", {1, 5, 0, 1, 4, 0}, collinear, true, SegTriKind::degenerate, none, 5, 0, 0.25f, 1, 0, 0, 5, 0, 0.25f, 1, 0, 0},
};

class HandCases : public ::testing::TestWithParam<Case> {};

TEST_P(HandCases, KindFeatureAndParameters)
{
    const Case& c = GetParam();
    auto cpu = make_cpu_segtri(1);
    SegTriQuery q{std::span(&c.s, 1), std::span(&c.tri, 1), c.ray};
    std::vector<SegTriKind> kinds = cpu->pairs(q);
    ASSERT_EQ(kinds.size(), 1u);
    EXPECT_EQ(kinds[0], c.kind) << "got " << to_string(kinds[0]);
    tools::ExactSegTri exact = tools::exact_segtri(c.s, c.tri, c.ray);
    EXPECT_EQ(exact.kind, c.kind) << "the exact oracle disagrees with the hand value: " << to_string(exact.kind);
    EXPECT_EQ(exact.feature, c.feature) << "the exact oracle's feature";
    EXPECT_EQ(cpu->count(q), std::vector<uint32_t>{is_hit(c.kind) ? 1u : 0u});
    EXPECT_EQ(cpu->any(q), std::vector<uint32_t>{is_hit(c.kind) ? 1u : 0u});
    std::vector<SegTriHit> hits = cpu->hits(q);
    std::vector<SegTriHit> closest = cpu->closest(q);
    ASSERT_EQ(hits.size(), is_hit(c.kind) ? 1u : 0u);
    ASSERT_EQ(closest.size(), hits.size());
    if (hits.empty()) {
        return;
    }
    const SegTriHit& h = hits[0];
    EXPECT_EQ(std::memcmp(&h, &closest[0], sizeof h), 0) << "closest differs from the one hit";
    EXPECT_EQ(h.kind, c.kind);
    EXPECT_EQ(h.feature, c.feature);
    EXPECT_EQ(h.seg, 0u);
    EXPECT_EQ(h.tri, 0u);
    // Every case is exact in float but for 1/6-type quotients: the nearest float.
    EXPECT_FLOAT_EQ(h.r, c.r);
    EXPECT_FLOAT_EQ(h.s, c.ss);
    EXPECT_FLOAT_EQ(h.t, c.t);
    EXPECT_FLOAT_EQ(h.x, c.x);
    EXPECT_FLOAT_EQ(h.y, c.y);
    EXPECT_FLOAT_EQ(h.z, c.z);
    EXPECT_FLOAT_EQ(h.r_end, c.r_end);
    EXPECT_FLOAT_EQ(h.s_end, c.s_end);
    EXPECT_FLOAT_EQ(h.t_end, c.t_end);
    EXPECT_FLOAT_EQ(h.x_end, c.x_end);
    EXPECT_FLOAT_EQ(h.y_end, c.y_end);
    EXPECT_FLOAT_EQ(h.z_end, c.z_end);
}

INSTANTIATE_TEST_SUITE_P(SegTri, HandCases, ::testing::ValuesIn(cases), CaseName());

TEST(SegTriCpu, EndpointsOnThePlaneAreReportedBitForBit)
{
    // An endpoint that lies on the plane gives r exactly 0 or 1 and the input point itself.
    const Segment3D s{0.1f, 0.7f, 0.3f, 0.3f, 0.2f, 0.0f};
    const Triangle3D t{0, 0, 0, 1, 0, 0, 0, 1, 0};
    auto cpu = make_cpu_segtri(1);
    std::vector<SegTriHit> hits = cpu->hits({std::span(&s, 1), std::span(&t, 1), false});
    ASSERT_EQ(hits.size(), 1u);
    EXPECT_EQ(hits[0].r, 1.0f);
    EXPECT_EQ(hits[0].x, s.x1);
    EXPECT_EQ(hits[0].y, s.y1);
    EXPECT_EQ(hits[0].z, s.z1);
}

// On the adversarial integer scene the float method must agree with the
// exact oracle wherever its one rounding step (the point P from r) does not
// matter: every miss kind, every coplanar and degenerate pair, every plane
// hit whose r is exact (a dyadic). The disagreements elsewhere are what
// ACCURACY.md measures; here they are only required to be plane hits.
TEST(SegTriCpu, AgreesWithTheExactOracleWhereTheMethodIsExact)
{
    tools::SegTriSet scene = tools::adversarial_segtri_scene(4, 7);
    auto cpu = make_cpu_segtri();
    for (bool rays : {false, true}) {
        SegTriQuery q{scene.segments, scene.triangles, rays};
        std::vector<SegTriKind> kinds = cpu->pairs(q);
        std::map<SegTriKind, size_t> seen;
        size_t rounded = 0;
        size_t reported = 0;
        for (size_t i = 0; i < scene.segments.size(); ++i) {
            for (size_t j = 0; j < scene.triangles.size(); ++j) {
                SegTriKind got = kinds[i * scene.triangles.size() + j];
                tools::ExactSegTri want = tools::exact_segtri(scene.segments[i], scene.triangles[j], rays);
                ++seen[want.kind];
                if (got == want.kind) {
                    continue;
                }
                bool plane_hit_kinds = (got == SegTriKind::disjoint || got == SegTriKind::inside ||
                                        got == SegTriKind::edge || got == SegTriKind::vertex) &&
                                       (want.kind == SegTriKind::disjoint || want.kind == SegTriKind::inside ||
                                        want.kind == SegTriKind::edge || want.kind == SegTriKind::vertex);
                if (plane_hit_kinds) {
                    ++rounded;
                    continue;
                }
                if (reported++ < 10) {
                    ADD_FAILURE() << "pair (" << i << ", " << j << ") rays=" << rays << ": got " << to_string(got)
                                  << ", exact " << to_string(want.kind);
                }
            }
        }
        for (uint32_t k = 0; k <= static_cast<uint32_t>(SegTriKind::degenerate); ++k) {
            EXPECT_GT(seen[static_cast<SegTriKind>(k)], 0u)
                << "the scene has no pair of kind " << to_string(static_cast<SegTriKind>(k)) << " (rays=" << rays << ")";
        }
        // Most pairs must still be right: the scene is not all boundary cases.
        EXPECT_LT(rounded, kinds.size() / 50) << "rays=" << rays;
    }
}

TEST(SegTriCpu, QueriesAreConsistent)
{
    tools::SegTriSet scene = tools::adversarial_segtri_scene(3, 11);
    auto cpu = make_cpu_segtri(2);
    for (bool rays : {false, true}) {
        SegTriQuery q{scene.segments, scene.triangles, rays};
        std::vector<SegTriHit> hits = cpu->hits(q);
        std::vector<SegTriHit> closest = cpu->closest(q);
        std::vector<uint32_t> counts = cpu->count(q);
        std::vector<uint32_t> any = cpu->any(q);
        std::vector<SegTriKind> kinds = cpu->pairs(q);
        // hits lists exactly the hit pairs of pairs(), in (seg, tri) order.
        size_t k = 0;
        for (size_t i = 0; i < scene.segments.size(); ++i) {
            uint32_t n = 0;
            for (size_t j = 0; j < scene.triangles.size(); ++j) {
                if (!is_hit(kinds[i * scene.triangles.size() + j])) {
                    continue;
                }
                ASSERT_LT(k, hits.size());
                EXPECT_EQ(hits[k].seg, i);
                EXPECT_EQ(hits[k].tri, j);
                EXPECT_EQ(hits[k].kind, kinds[i * scene.triangles.size() + j]);
                ++k;
                ++n;
            }
            EXPECT_EQ(counts[i], n) << "segment " << i;
            EXPECT_EQ(any[i], n > 0 ? 1u : 0u) << "segment " << i;
        }
        EXPECT_EQ(k, hits.size());
        // closest is the minimum of hits by (r, tri), one per hitting segment.
        std::vector<SegTriHit> expected;
        for (const SegTriHit& h : hits) {
            if (expected.empty() || expected.back().seg != h.seg) {
                expected.push_back(h);
            } else if (h.r < expected.back().r) {
                expected.back() = h;
            }
        }
        ASSERT_EQ(closest.size(), expected.size());
        for (size_t c = 0; c < closest.size(); ++c) {
            EXPECT_EQ(std::memcmp(&closest[c], &expected[c], sizeof(SegTriHit)), 0)
                << "closest " << c << ": " << describe(closest[c]) << " vs " << describe(expected[c]);
        }
        EXPECT_GT(hits.size(), 100u);
    }
}

TEST(SegTriCpu, RejectsNonFiniteInputNamingTheElement)
{
    auto cpu = make_cpu_segtri(1);
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}, {0, 0, 0, 1, 1, NAN}};
    std::vector<Triangle3D> t = {T, {0, 0, 0, 1, 0, 0, 0, INFINITY, 0}};
    try {
        cpu->count({s, std::span(t).first(1), false});
        FAIL() << "NaN accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("segments[1].z1 is NaN"), std::string::npos) << e.what();
    }
    try {
        cpu->hits({std::span(s).first(1), t, false});
        FAIL() << "Inf accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("triangles[1].y2 is infinite"), std::string::npos) << e.what();
    }
}

TEST(SegTriCpu, EmptyInputs)
{
    auto cpu = make_cpu_segtri(1);
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}};
    EXPECT_TRUE(cpu->hits({s, {}, false}).empty());
    EXPECT_EQ(cpu->count({s, {}, false}), std::vector<uint32_t>{0});
    EXPECT_EQ(cpu->any({s, {}, false}), std::vector<uint32_t>{0});
    EXPECT_TRUE(cpu->closest({{}, std::span(&T, 1), false}).empty());
}

} // namespace
} // namespace vkisect::test
