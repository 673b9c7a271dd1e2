// The C++ reference backend: hand-computed cases for every kind, and exact
// agreement with the integer oracle on the adversarial lattice set.
#include "integer_oracle.hpp"
#include "scenes.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

namespace vkisect::test {
namespace {

struct Case {
    const char* name;
    Segment2D a, b;
    bool a_ray;
    Kind2D kind;
    // For hits: start (t, u, x, y) and end (t, u, x, y).
    float t, u, x, y, t_end, u_end, x_end, y_end;
};

// Every value below is worked out by hand from the geometry.
const Case cases[] = {
    {"cross", {0, 0, 2, 2}, {0, 2, 2, 0}, false, Kind2D::cross, 0.5f, 0.5f, 1, 1, 0.5f, 0.5f, 1, 1},
    {"cross off centre", {0, 0, 4, 0}, {1, -1, 1, 3}, false, Kind2D::cross, 0.25f, 0.25f, 1, 0, 0.25f, 0.25f, 1, 0},
    {"T-junction (B's end on A)", {0, 0, 2, 0}, {1, 0, 1, 3}, false, Kind2D::touch, 0.5f, 0, 1, 0, 0.5f, 0, 1, 0},
    {"T-junction (A's end on B)", {1, 3, 1, 0}, {0, 0, 2, 0}, false, Kind2D::touch, 1, 0.5f, 1, 0, 1, 0.5f, 1, 0},
    {"corner", {0, 0, 1, 0}, {1, 0, 1, 1}, false, Kind2D::touch, 1, 0, 1, 0, 1, 0, 1, 0},
    {"collinear end to end", {0, 0, 1, 0}, {1, 0, 3, 0}, false, Kind2D::touch, 1, 0, 1, 0, 1, 0, 1, 0},
    {"collinear end to end, B reversed", {0, 0, 1, 0}, {3, 0, 1, 0}, false, Kind2D::touch, 1, 1, 1, 0, 1, 1, 1, 0},
    {"overlap", {0, 0, 4, 0}, {1, 0, 6, 0}, false, Kind2D::overlap, 0.25f, 0, 1, 0, 1, 0.6f, 4, 0},
    {"overlap, B reversed", {0, 0, 4, 0}, {6, 0, 1, 0}, false, Kind2D::overlap, 0.25f, 1, 1, 0, 1, 0.4f, 4, 0},
    {"overlap, B inside A", {0, 0, 0, 8}, {0, 2, 0, 4}, false, Kind2D::overlap, 0.25f, 0, 0, 2, 0.5f, 1, 0, 4},
    {"overlap, A inside B", {0, 2, 0, 4}, {0, 0, 0, 8}, false, Kind2D::overlap, 0, 0.25f, 0, 2, 1, 0.5f, 0, 4},
    {"overlap, identical", {1, 1, 3, 3}, {1, 1, 3, 3}, false, Kind2D::overlap, 0, 0, 1, 1, 1, 1, 3, 3},
    {"collinear, apart", {0, 0, 1, 0}, {2, 0, 3, 0}, false, Kind2D::collinear, 0, 0, 0, 0, 0, 0, 0, 0},
    {"parallel", {0, 0, 1, 0}, {0, 1, 1, 1}, false, Kind2D::parallel, 0, 0, 0, 0, 0, 0, 0, 0},
    {"disjoint", {0, 0, 1, 0}, {2, 1, 3, 5}, false, Kind2D::disjoint, 0, 0, 0, 0, 0, 0, 0, 0},
    {"lines meet outside both", {0, 0, 1, 1}, {3, 0, 2, 1}, false, Kind2D::disjoint, 0, 0, 0, 0, 0, 0, 0, 0},
    {"point on segment", {1, 0, 1, 0}, {0, 0, 2, 0}, false, Kind2D::touch, 0, 0.5f, 1, 0, 0, 0.5f, 1, 0},
    {"segment through point", {0, 0, 4, 0}, {1, 0, 1, 0}, false, Kind2D::touch, 0.25f, 0, 1, 0, 0.25f, 0, 1, 0},
    {"point at segment end", {2, 0, 2, 0}, {0, 0, 2, 0}, false, Kind2D::touch, 0, 1, 2, 0, 0, 1, 2, 0},
    {"point off the line", {1, 1, 1, 1}, {0, 0, 2, 0}, false, Kind2D::disjoint, 0, 0, 0, 0, 0, 0, 0, 0},
    {"point on the line, outside", {3, 0, 3, 0}, {0, 0, 2, 0}, false, Kind2D::collinear, 0, 0, 0, 0, 0, 0, 0, 0},
    {"equal points", {5, 5, 5, 5}, {5, 5, 5, 5}, false, Kind2D::touch, 0, 0, 5, 5, 0, 0, 5, 5},
    {"distinct points", {5, 5, 5, 5}, {5, 6, 5, 6}, false, Kind2D::disjoint, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ray hits beyond its second point", {0, 0, 1, 0}, {5, -1, 5, 1}, true, Kind2D::cross, 5, 0.5f, 5, 0, 5, 0.5f, 5, 0},
    {"same as a segment misses", {0, 0, 1, 0}, {5, -1, 5, 1}, false, Kind2D::disjoint, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ray points away", {0, 0, 1, 0}, {-5, -1, -5, 1}, true, Kind2D::disjoint, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ray origin on B", {0, 0, 1, 1}, {-1, 0, 1, 0}, true, Kind2D::touch, 0, 0.5f, 0, 0, 0, 0.5f, 0, 0},
    {"ray through B's end", {0, 0, 1, 1}, {3, 3, 5, 0}, true, Kind2D::touch, 3, 0, 3, 3, 3, 0, 3, 3},
    {"ray overlaps collinear B", {0, 0, 1, 0}, {3, 0, 5, 0}, true, Kind2D::overlap, 3, 0, 3, 0, 5, 1, 5, 0},
    {"ray overlap from origin", {0, 0, 1, 0}, {-2, 0, 2, 0}, true, Kind2D::overlap, 0, 0.5f, 0, 0, 2, 1, 2, 0},
    {"ray touches collinear B at origin", {0, 0, 1, 0}, {-2, 0, 0, 0}, true, Kind2D::touch, 0, 1, 0, 0, 0, 1, 0, 0},
    {"ray behind collinear B", {0, 0, 1, 0}, {-3, 0, -1, 0}, true, Kind2D::collinear, 0, 0, 0, 0, 0, 0, 0, 0},
    {"ray through a point", {0, 0, 1, 2}, {3, 6, 3, 6}, true, Kind2D::touch, 3, 0, 3, 6, 3, 0, 3, 6},
};

class HandCases : public ::testing::TestWithParam<Case> {};

TEST_P(HandCases, KindAndParameters)
{
    const Case& c = GetParam();
    auto cpu = make_cpu_seg2d(1);
    Seg2DQuery q = Seg2DQuery::between(std::span(&c.a, 1), std::span(&c.b, 1), c.a_ray);
    std::vector<Kind2D> kinds = cpu->pairs(q);
    ASSERT_EQ(kinds.size(), 1u);
    EXPECT_EQ(kinds[0], c.kind) << "got " << to_string(kinds[0]);
    EXPECT_EQ(oracle_kind(c.a, c.b, c.a_ray), c.kind) << "the oracle disagrees with the hand value";
    std::vector<Hit2D> hits = cpu->hits(q);
    std::vector<uint32_t> counts = cpu->count(q);
    ASSERT_EQ(counts.size(), 1u);
    EXPECT_EQ(counts[0], is_hit(c.kind) ? 1u : 0u);
    ASSERT_EQ(hits.size(), is_hit(c.kind) ? 1u : 0u);
    if (hits.empty()) {
        return;
    }
    const Hit2D& h = hits[0];
    EXPECT_EQ(h.kind, c.kind);
    EXPECT_EQ(h.a, 0u);
    EXPECT_EQ(h.b, 0u);
    // The cases are exact in float: every parameter must be the nearest float.
    EXPECT_FLOAT_EQ(h.t, c.t);
    EXPECT_FLOAT_EQ(h.u, c.u);
    EXPECT_EQ(h.x, c.x);
    EXPECT_EQ(h.y, c.y);
    EXPECT_FLOAT_EQ(h.t_end, c.t_end);
    EXPECT_FLOAT_EQ(h.u_end, c.u_end);
    EXPECT_EQ(h.x_end, c.x_end);
    EXPECT_EQ(h.y_end, c.y_end);
}

INSTANTIATE_TEST_SUITE_P(Seg2D, HandCases, ::testing::ValuesIn(cases), CaseName());

TEST(Seg2DCpu, WithinEnumeratesPairsOnceInOrder)
{
    // Three segments through (1, 1): every pair crosses.
    const std::vector<Segment2D> a = {{0, 0, 2, 2}, {0, 2, 2, 0}, {1, 0, 1, 2}};
    auto cpu = make_cpu_seg2d(2);
    Seg2DQuery q = Seg2DQuery::within(a);
    EXPECT_EQ(q.pair_count(), 3u);
    std::vector<Hit2D> hits = cpu->hits(q);
    ASSERT_EQ(hits.size(), 3u);
    EXPECT_EQ(std::make_pair(hits[0].a, hits[0].b), std::make_pair(0u, 1u));
    EXPECT_EQ(std::make_pair(hits[1].a, hits[1].b), std::make_pair(0u, 2u));
    EXPECT_EQ(std::make_pair(hits[2].a, hits[2].b), std::make_pair(1u, 2u));
    EXPECT_EQ(cpu->count(q), (std::vector<uint32_t>{2, 1, 0}));
    EXPECT_EQ(cpu->pairs(q), (std::vector<Kind2D>{Kind2D::cross, Kind2D::cross, Kind2D::cross}));
}

TEST(Seg2DCpu, RejectsNonFiniteInputNamingTheElement)
{
    auto cpu = make_cpu_seg2d(1);
    std::vector<Segment2D> a = {{0, 0, 1, 1}, {0, NAN, 1, 1}};
    std::vector<Segment2D> b = {{0, 0, 1, 1}, {0, 0, INFINITY, 1}};
    try {
        cpu->hits(Seg2DQuery::within(a));
        FAIL() << "NaN accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("A[1].y0 is NaN"), std::string::npos) << e.what();
    }
    try {
        cpu->count(Seg2DQuery::between(a, b));
        FAIL() << "Inf accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("A[1].y0 is NaN"), std::string::npos) << e.what();
    }
    std::vector<Segment2D> a_ok = {{0, 0, 1, 1}};
    try {
        cpu->pairs(Seg2DQuery::between(a_ok, b));
        FAIL() << "Inf accepted";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("B[1].x1 is infinite"), std::string::npos) << e.what();
    }
}

TEST(Seg2DCpu, EmptyInputsGiveEmptyResults)
{
    auto cpu = make_cpu_seg2d();
    std::vector<Segment2D> none;
    std::vector<Segment2D> one = {{0, 0, 1, 1}};
    EXPECT_TRUE(cpu->hits(Seg2DQuery::within(none)).empty());
    EXPECT_TRUE(cpu->pairs(Seg2DQuery::within(one)).empty());
    EXPECT_EQ(cpu->count(Seg2DQuery::between(one, none)), std::vector<uint32_t>{0});
}

// Integer coordinates of magnitude <= 1000: every product is exact in float32,
// so the float method must equal exact arithmetic for every pair.
void expect_matches_oracle(std::span<const Segment2D> a, std::span<const Segment2D> b, bool self, bool rays)
{
    auto cpu = make_cpu_seg2d();
    Seg2DQuery q = self ? Seg2DQuery::within(a, rays) : Seg2DQuery::between(a, b, rays);
    std::vector<Kind2D> kinds = cpu->pairs(q);
    std::span<const Segment2D> bb = self ? a : b;
    size_t k = 0;
    size_t wrong = 0;
    size_t per_kind[6] = {};
    for (size_t i = 0; i < a.size(); ++i) {
        for (size_t j = self ? i + 1 : 0; j < bb.size(); ++j, ++k) {
            Kind2D want = oracle_kind(a[i], bb[j], rays);
            ++per_kind[static_cast<int>(want)];
            if (kinds[k] != want && ++wrong <= 10) {
                ADD_FAILURE() << "pair (" << i << ", " << j << "): got " << to_string(kinds[k]) << ", exact "
                              << to_string(want);
            }
        }
    }
    EXPECT_EQ(wrong, 0u);
    // The set must exercise every kind, or the test proves less than it says.
    for (int kind = 0; kind < 6; ++kind) {
        EXPECT_GT(per_kind[kind], 0u) << "no pair of kind " << to_string(static_cast<Kind2D>(kind));
    }

    // Touch points are input endpoints, bit for bit; crossings are the exact
    // rational point rounded (within the ULP bound).
    std::vector<Hit2D> hits = cpu->hits(q);
    size_t n_hits = 0;
    for (Kind2D kind : kinds) {
        n_hits += is_hit(kind) ? 1 : 0;
    }
    ASSERT_EQ(hits.size(), n_hits);
    // count() decides with its own fast path; it must agree with the oracle too.
    std::vector<uint32_t> counts = cpu->count(q);
    std::vector<uint32_t> oracle_counts(a.size(), 0);
    k = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        for (size_t j = self ? i + 1 : 0; j < bb.size(); ++j, ++k) {
            oracle_counts[i] += is_hit(oracle_kind(a[i], bb[j], rays)) ? 1 : 0;
        }
    }
    EXPECT_EQ(counts, oracle_counts);
    for (const Hit2D& h : hits) {
        const Segment2D& s = a[h.a];
        const Segment2D& o = bb[h.b];
        if (h.kind == Kind2D::touch && !rays) {
            bool endpoint = (h.x == s.x0 && h.y == s.y0) || (h.x == s.x1 && h.y == s.y1) ||
                            (h.x == o.x0 && h.y == o.y0) || (h.x == o.x1 && h.y == o.y1);
            EXPECT_TRUE(endpoint) << describe(h);
        }
        if (h.kind == Kind2D::cross) {
            double rx = s.x1 - s.x0, ry = s.y1 - s.y0, sx = o.x1 - o.x0, sy = o.y1 - o.y0;
            double qx = o.x0 - s.x0, qy = o.y0 - s.y0;
            double d = rx * sy - ry * sx;
            double t = (qx * sy - qy * sx) / d;
            double u = (qx * ry - qy * rx) / d;
            EXPECT_TRUE(within_ulps(h.t, static_cast<float>(t), 0) && within_ulps(h.u, static_cast<float>(u), 0))
                << describe(h) << " exact t=" << t << " u=" << u;
        }
    }
}

TEST(Seg2DCpu, AdversarialIntegerSetMatchesExactOracle)
{
    std::vector<Segment2D> a = tools::adversarial_integer_segments(3000, 11);
    expect_matches_oracle(a, {}, true, false);
}

TEST(Seg2DCpu, AdversarialIntegerRaysMatchExactOracle)
{
    std::vector<Segment2D> a = tools::adversarial_integer_segments(600, 12);
    std::vector<Segment2D> b = tools::adversarial_integer_segments(2000, 13);
    expect_matches_oracle(a, b, false, true);
}

TEST(Seg2DCpu, CountsEqualHitTallies)
{
    std::vector<Segment2D> a = tools::clustered_segments(1500, 21);
    auto cpu = make_cpu_seg2d();
    Seg2DQuery q = Seg2DQuery::within(a);
    std::vector<uint32_t> counts = cpu->count(q);
    std::vector<uint32_t> tally(a.size(), 0);
    for (const Hit2D& h : cpu->hits(q)) {
        ++tally[h.a];
    }
    EXPECT_EQ(counts, tally);
    EXPECT_GT(std::accumulate(counts.begin(), counts.end(), uint64_t{0}), 10000u);
}

} // namespace
} // namespace vkisect::test
