// Exact precision of the 2D queries (shaders/common/seg2d.glsl's contract)
// against an exact oracle independent of vkisect's formulas (CGAL's exact
// kernel, exact_oracle_2d.hpp), on float32 sets built to defeat float32
// decisions (tools/common/scenes.hpp's adversarial_float_segments): every
// kind right, parameters 0 or 1 exactly where the kind puts the point at an
// end and strictly inside otherwise; float precision misjudges these sets
// (they are adversarial). Then the GPU against the CPU in both precisions,
// all pairs and through the broad phase, element by element.
#include "exact_oracle_2d.hpp"
#include "example_engine.hpp"
#include "gpu_fixture.hpp"
#include "scenes.hpp"
#include "seg2d_sets.hpp"
#include "shared_formulas.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>

namespace vkisect::test {
namespace {

std::vector<Set> adversarial_float_sets()
{
    std::vector<Set> sets;
    sets.push_back({"adversarial float", tools::adversarial_float_segments(1200, 21), {}, false});
    sets.push_back({"adversarial float A x B", tools::adversarial_float_segments(500, 22),
                    tools::adversarial_float_segments(900, 23), false});
    sets.push_back({"adversarial float rays x segments", tools::adversarial_float_segments(400, 24),
                    tools::adversarial_float_segments(900, 25), true});
    return sets;
}

// Segments of A crossing segments of B nearly parallel to them, at angles
// 2^-3 to 2^-22, at random points of both (some near A's start): d is
// small against its error bound, where the float ratio tn / d loses its
// digits. B: 40 random segments of length 1/2 in the unit
// square; A: 20 segments of length 1/4 through each, rounded to float32.
Set grazing_set()
{
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    Set set{"grazing", {}, {}, false};
    for (int j = 0; j < 40; ++j) {
        const double angle = 2.0 * std::numbers::pi * unit(rng);
        const glm::dvec2 dir(std::cos(angle), std::sin(angle));
        const glm::dvec2 q0 = glm::dvec2(0.25 + 0.5 * unit(rng), 0.25 + 0.5 * unit(rng)) - dir * 0.25;
        const glm::dvec2 q1 = q0 + dir * 0.5;
        set.b.push_back({float(q0.x), float(q0.y), float(q1.x), float(q1.y)});
        for (int k = 3; k <= 22; ++k) {
            const double tilt = std::ldexp(1.0, -k) * (k % 2 == 0 ? 1.0 : -1.0);
            const glm::dvec2 along(std::cos(angle + tilt), std::sin(angle + tilt));
            const glm::dvec2 at = q0 + (q1 - q0) * (0.2 + 0.6 * unit(rng));
            const double before = k % 3 == 0 ? 1e-3 * unit(rng) : 0.1 + 0.8 * unit(rng); // some near A's start
            const glm::dvec2 p0 = at - along * (0.25 * before), p1 = p0 + along * 0.25;
            set.a.push_back({float(p0.x), float(p0.y), float(p1.x), float(p1.y)});
        }
    }
    return set;
}

// Calls f(i, j, a_i, b_j) for every pair of the query, in pairs() order.
template <class Fn> void for_each_pair(const Set& set, Fn&& f)
{
    const std::vector<Segment2D>& b = set.b.empty() ? set.a : set.b;
    for (size_t i = 0; i < set.a.size(); ++i) {
        for (size_t j = set.b.empty() ? i + 1 : 0; j < b.size(); ++j) {
            f(i, j, set.a[i], b[j]);
        }
    }
}

struct OracleKinds {
    std::vector<tools::OracleAnswer> answers; // pairs() order
    size_t meeting = 0;
};

OracleKinds oracle_of(const Set& set)
{
    OracleKinds o;
    for_each_pair(set, [&](size_t, size_t, const Segment2D& a, const Segment2D& b) {
        o.answers.push_back(tools::exact_oracle_2d(a, b, set.rays));
        o.meeting += is_hit(o.answers.back().kind) ? 1 : 0;
    });
    return o;
}

// Pairs whose kind differs from the oracle's (the first few reported when `report`).
size_t wrong_kinds(const Set& set, const OracleKinds& oracle, std::span<const Kind2D> kinds, bool report)
{
    EXPECT_EQ(kinds.size(), oracle.answers.size());
    size_t wrong = 0;
    size_t k = 0;
    for_each_pair(set, [&](size_t i, size_t j, const Segment2D&, const Segment2D&) {
        if (k < kinds.size() && kinds[k] != oracle.answers[k].kind) {
            if (report && wrong < 10) {
                ADD_FAILURE() << set.name << ": pair (" << i << ", " << j << ") is " << to_string(kinds[k])
                              << ", exactly " << to_string(oracle.answers[k].kind);
            }
            ++wrong;
        }
        ++k;
    });
    return wrong;
}

TEST(Seg2DExact, KindsEqualTheExactOracleWhereFloatPrecisionMisjudges)
{
    auto cpu = make_cpu_seg2d();
    for (const Set& set : adversarial_float_sets()) {
        const Seg2DQuery q = query_of(set);
        const OracleKinds oracle = oracle_of(set);
        const std::vector<Kind2D> exact = cpu->pairs(q, with_precision(Precision::exact));
        EXPECT_EQ(wrong_kinds(set, oracle, exact, true), 0u) << set.name;
        // The set is adversarial: float32 decisions get some pairs wrong.
        const std::vector<Kind2D> plain = cpu->pairs(q, with_precision(Precision::float32));
        const size_t float_wrong = wrong_kinds(set, oracle, plain, false);
        EXPECT_GT(float_wrong, 0u) << set.name << ": float precision gets every pair right; the set is too easy";
        EXPECT_GT(oracle.meeting, set.a.size()) << set.name << ": too few pairs meet";
        std::printf("%s: %zu pairs, %zu meet; wrong kinds: exact 0, float %zu\n", set.name, oracle.answers.size(),
                    oracle.meeting, float_wrong);
    }
}

// Every hit in exact precision: the oracle's kind, and parameters that agree
// with it; the hits are exactly the oracle's meeting pairs, with either
// broad phase.
TEST(Seg2DExact, HitsAgreeWithTheirKinds)
{
    auto cpu = make_cpu_seg2d();
    for (const Set& set : adversarial_float_sets()) {
        const Seg2DQuery q = query_of(set);
        const std::vector<Segment2D>& b_side = set.b.empty() ? set.a : set.b;
        for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
            const std::vector<Hit2D> hits = cpu->hits(q, with_precision(Precision::exact, accel));
            size_t meeting = 0;
            size_t reported = 0;
            for (const Hit2D& h : hits) {
                const tools::OracleAnswer o = tools::exact_oracle_2d(set.a[h.a], b_side[h.b], set.rays);
                meeting += 1;
                std::string why;
                if (h.kind != o.kind) {
                    why = "kind " + std::string(to_string(h.kind)) + ", exactly " + std::string(to_string(o.kind));
                } else if (h.kind == Kind2D::cross || h.kind == Kind2D::touch) {
                    const bool t_ok = o.at_p0   ? h.t == 0.0f
                                      : o.at_p1 ? h.t == 1.0f
                                                : h.t > 0.0f && (set.rays || h.t < 1.0f);
                    const bool u_ok = o.at_q0 ? h.u == 0.0f : o.at_q1 ? h.u == 1.0f : h.u > 0.0f && h.u < 1.0f;
                    // A touch is at an input endpoint: its point is that endpoint, bit for bit.
                    const bool point_ok =
                        h.kind != Kind2D::touch || (o.point && *o.point == decltype(o.point)::value_type(h.x, h.y));
                    if (!t_ok || !u_ok || !point_ok) {
                        why = "parameters or point disagree with the exact " + std::string(to_string(o.kind)) +
                              (o.at_p0 ? " at p0" : "") + (o.at_p1 ? " at p1" : "") + (o.at_q0 ? " at q0" : "") +
                              (o.at_q1 ? " at q1" : "");
                    }
                }
                if (!why.empty() && reported++ < 10) {
                    ADD_FAILURE() << set.name << ": " << describe(h) << ": " << why;
                }
            }
            EXPECT_EQ(reported, 0u) << set.name;
            std::set<std::pair<uint32_t, uint32_t>> distinct;
            for (const Hit2D& h : hits) {
                distinct.insert({h.a, h.b});
            }
            EXPECT_EQ(distinct.size(), hits.size()) << set.name << ": a pair reported twice";
            EXPECT_EQ(meeting, oracle_of(set).meeting) << set.name << ": hits of the query against the oracle's";
        }
    }
}

// The adversarial sets scaled by powers of two from 2^-140 (subnormal
// coordinates: the filter's absolute term, the exact stage's subnormal
// rebuild) to 2^120 (products that overflow float32: the exact stage), and
// A and B 2^120 apart in scale: exact precision still equals the oracle,
// and the GPU (lavapipe, which may flush subnormals) gives the CPU's kinds.
std::vector<Set> extreme_scale_sets()
{
    auto scaled = [](std::vector<Segment2D> set, int exponent) {
        for (Segment2D& s : set) {
            s = {std::ldexp(s.x0, exponent), std::ldexp(s.y0, exponent), std::ldexp(s.x1, exponent),
                 std::ldexp(s.y1, exponent)};
        }
        return set;
    };
    std::vector<Set> sets;
    for (int exponent : {-140, -130, -100, 60, 100, 120}) {
        static std::vector<std::string> names;
        names.push_back("adversarial float x 2^" + std::to_string(exponent));
        sets.push_back(
            {names.back().c_str(), scaled(tools::adversarial_float_segments(300, 50 + exponent), exponent), {}, false});
    }
    // Three scales in one query: 1, 2^-40 and 2^40.
    static std::vector<Segment2D> mixed;
    for (int exponent : {0, -40, 40}) {
        for (const Segment2D& s : scaled(tools::adversarial_float_segments(150, 60 + exponent), exponent)) {
            mixed.push_back(s);
        }
    }
    sets.push_back({"scales 1, 2^-40 and 2^40", mixed, {}, false});
    sets.push_back({"rays 2^-120 x 2^-120", scaled(tools::adversarial_float_segments(200, 62), -120),
                    scaled(tools::adversarial_float_segments(300, 63), -120), true});
    return sets;
}

// The settled finish (seg2d.comp with SEG2D_FINISH_SETTLED, the GPU groups'
// hits) keeps a record only where seg2d_intersect_settled says it settled
// the pair: there it must be seg2d_intersect's record bit for bit, in both
// precisions, for segments and rays; the other pairs go to the whole
// finish. Both kinds of pair occur in these sets. A settled record is also
// a point, its end its start: the settled finish stores only the start.
TEST(Seg2DExact, SettledRecordsAreTheWholeFormulas)
{
    std::vector<Set> sets = adversarial_float_sets();
    for (Set& s : float_and_integer_sets()) {
        sets.push_back(std::move(s));
    }
    for (Set& s : extreme_scale_sets()) {
        sets.push_back(std::move(s));
    }
    size_t settled = 0, unsettled = 0, differing = 0, not_points = 0;
    for (const Set& set : sets) {
        const std::vector<Segment2D>& b_side = set.b.empty() ? set.a : set.b;
        for (bool exact : {true, false}) {
            for (const Segment2D& p : set.a) {
                for (const Segment2D& q : b_side) {
                    const glm::vec2 p0(p.x0, p.y0), p1(p.x1, p.y1), q0(q.x0, q.y0), q1(q.x1, q.y1);
                    const shared::Seg2DSettled got = shared::seg2d_intersect_settled(p0, p1, q0, q1, set.rays, exact);
                    if (!got.settled) {
                        ++unsettled;
                        continue;
                    }
                    ++settled;
                    const shared::Hit2DRecord want = shared::seg2d_intersect(p0, p1, q0, q1, set.rays, exact);
                    if (std::memcmp(&got.h, &want, sizeof want) != 0 && ++differing <= 5) {
                        ADD_FAILURE() << set.name << (exact ? ", exact" : ", float") << ": a settled record differs";
                    }
                    const shared::Hit2DRecord& h = got.h;
                    const float start[4] = {h.t, h.u, h.x, h.y}, end[4] = {h.t_end, h.u_end, h.x_end, h.y_end};
                    if (std::memcmp(start, end, sizeof start) != 0 && ++not_points <= 5) {
                        ADD_FAILURE() << set.name << (exact ? ", exact" : ", float")
                                      << ": a settled record's end is not its start";
                    }
                }
            }
        }
    }
    EXPECT_EQ(differing, 0u);
    EXPECT_EQ(not_points, 0u);
    EXPECT_GT(settled, 0u);
    EXPECT_GT(unsettled, 0u);
    std::printf("settled %zu pairs, left %zu to the whole finish\n", settled, unsettled);
}

TEST(Seg2DExact, ExtremeScalesEqualTheExactOracle)
{
    auto cpu = make_cpu_seg2d();
    for (const Set& set : extreme_scale_sets()) {
        const OracleKinds oracle = oracle_of(set);
        const Seg2DQuery q = query_of(set);
        EXPECT_EQ(wrong_kinds(set, oracle, cpu->pairs(q, with_precision(Precision::exact)), true), 0u) << set.name;
        EXPECT_GT(oracle.meeting, 0u) << set.name;
        // The broad phase (box walks and slab tests at these scales) finds them all.
        const QueryOptions all = with_precision(Precision::exact, Accel::all_pairs);
        const QueryOptions bvh = with_precision(Precision::exact, Accel::bvh);
        expect_same_hits(cpu->hits(q, bvh), cpu->hits(q, all), set.a, set.name);
        expect_same_elements<uint32_t>(cpu->count(q, bvh), cpu->count(q, all), set.name);
        expect_same_hits(cpu->closest(q, bvh), cpu->closest(q, all), set.a, set.name);
    }
}

// The broad phase and all pairs, the CPU backend: the same records in exact
// precision. (In float precision they may differ on these sets: float32 may
// judge a pair to meet whose boxes are apart, say by one ulp, and only all
// pairs tests it.)
// Every exact crossing's t within 2^-10 of max(1, the exact parameter)
// (SEG2D_T_BOUND), all pairs and through the broad phase: the bound the
// BVH's closest pruning relies on (seg2d_closest_end). The grazing set
// puts d near its error bound, where the float ratio is off by more.
TEST(Seg2DExact, HitParametersAreWithinTheirBoundOfTheExactOnes)
{
    auto cpu = make_cpu_seg2d();
    std::vector<Set> sets = adversarial_float_sets();
    const size_t grazing_index = sets.size();
    sets.push_back(grazing_set());
    const double bound = shared::SEG2D_T_BOUND;
    for (const Set& set : sets) {
        const Seg2DQuery q = query_of(set);
        const std::vector<Segment2D>& b_side = set.b.empty() ? set.a : set.b;
        for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
            size_t checked = 0;
            for (const Hit2D& h : cpu->hits(q, with_precision(Precision::exact, accel))) {
                if (h.kind != Kind2D::cross && h.kind != Kind2D::touch) {
                    continue;
                }
                const double want = tools::exact_parameter_2d(set.a[h.a], b_side[h.b]);
                if (h.t == 0.0f || h.t == 1.0f || !(want > 0.0)) {
                    continue; // an end of A: exactly 0 or 1 (HitsAgreeWithTheirKinds)
                }
                EXPECT_LE(std::abs(double(h.t) - want), bound * std::max(1.0, want))
                    << set.name << ": exact t " << want << ", " << describe(h);
                ++checked;
            }
            EXPECT_GT(checked, 300u) << set.name;
        }
    }
    // The grazing set reaches the case: crossings the filter's old test
    // (d and the margins above err) settled, whose float ratio is off by
    // more than the bound.
    const Set& grazing = sets[grazing_index];
    size_t ratio_outside = 0;
    for (const Segment2D& a : grazing.a) {
        for (const Segment2D& b : grazing.b) {
            const glm::vec2 r(a.x1 - a.x0, a.y1 - a.y0), s(b.x1 - b.x0, b.y1 - b.y0), qp(b.x0 - a.x0, b.y0 - a.y0);
            const shared::Seg2DCrossing c = shared::seg2d_crossing(r, s, qp);
            if (!(c.d > c.err && shared::seg2d_crossing_margin(c, false) > c.err)) {
                continue;
            }
            const double want = tools::exact_parameter_2d(a, b);
            ratio_outside += std::abs(double(c.tn / c.d) - want) > bound * std::max(1.0, want);
        }
    }
    EXPECT_GT(ratio_outside, 10u) << "the float ratio stays within the bound: the set tests little";
}

TEST(Seg2DExact, BroadPhaseEqualsAllPairs)
{
    auto cpu = make_cpu_seg2d();
    std::vector<Set> sets = adversarial_float_sets();
    sets.push_back(grazing_set());
    for (const Set& set : sets) {
        const Seg2DQuery q = query_of(set);
        const QueryOptions all = with_precision(Precision::exact, Accel::all_pairs);
        const QueryOptions bvh = with_precision(Precision::exact, Accel::bvh);
        expect_same_hits(cpu->hits(q, bvh), cpu->hits(q, all), set.a, set.name);
        expect_same_elements<uint32_t>(cpu->count(q, bvh), cpu->count(q, all), set.name);
        expect_same_hits(cpu->closest(q, bvh), cpu->closest(q, all), set.a, set.name);
    }
}

class Seg2DExactGpu : public GpuTest {};

// Every (a, b) of `inner` is a pair of `outer`, with the same kind.
void expect_pairs_within(const std::vector<Hit2D>& inner, const std::vector<Hit2D>& outer, const std::string& label)
{
    std::map<std::pair<uint32_t, uint32_t>, Kind2D> kinds;
    for (const Hit2D& h : outer) {
        kinds[{h.a, h.b}] = h.kind;
    }
    size_t missing = 0;
    for (const Hit2D& h : inner) {
        auto it = kinds.find({h.a, h.b});
        if ((it == kinds.end() || it->second != h.kind) && missing++ < 10) {
            ADD_FAILURE() << label << ": " << describe(h) << " not in the outer set";
        }
    }
    EXPECT_LE(inner.size(), outer.size()) << label;
}

// Every query mode, all pairs and through the broad phase (by groups for
// hits and counts of segments), in both precisions, against the CPU backend
// in the same precision; also on the earlier test sets (their integer
// lattice, where both precisions agree, and random float input).
TEST_F(Seg2DExactGpu, EqualsTheCpuInBothPrecisions)
{
    if (!context().has_float64()) {
        GTEST_SKIP() << context().device().name << " lacks shaderFloat64 (lavapipe, which CI runs, has it)";
    }
    auto gpu = make_gpu_seg2d(context());
    auto cpu = make_cpu_seg2d();
    std::vector<Set> sets = adversarial_float_sets();
    for (Set& s : float_and_integer_sets()) {
        sets.push_back(std::move(s));
    }
    sets.push_back(grazing_set());
    for (const Set& set : sets) {
        const Seg2DQuery q = query_of(set);
        for (Precision p : {Precision::exact, Precision::float32}) {
            const std::string label = std::string(set.name) + (p == Precision::exact ? ", exact" : ", float");
            const QueryOptions all = with_precision(p, Accel::all_pairs);
            expect_same_elements<Kind2D>(gpu->pairs(q, all), cpu->pairs(q, all), label.c_str());
            for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
                const QueryOptions o = with_precision(p, accel);
                const std::string l = label + (accel == Accel::bvh ? ", broad phase" : ", all pairs");
                if (p == Precision::float32 && accel == Accel::bvh &&
                    std::string(set.name).starts_with("adversarial")) {
                    // Float32's false hits between boxes apart are found only
                    // where the broad phase tests the pair: the GPU's groups
                    // (padded boxes) test more pairs than the CPU's BVH, all
                    // pairs every pair. Each is then within the next.
                    expect_pairs_within(cpu->hits(q, o), gpu->hits(q, o), l + ": CPU broad phase within GPU's");
                    expect_pairs_within(gpu->hits(q, o), cpu->hits(q, with_precision(p, Accel::all_pairs)),
                                        l + ": GPU broad phase within all pairs");
                    continue;
                }
                expect_same_hits(gpu->hits(q, o), cpu->hits(q, o), set.a, l.c_str());
                expect_same_elements<uint32_t>(gpu->count(q, o), cpu->count(q, o), l.c_str());
                expect_same_hits(gpu->closest(q, o), cpu->closest(q, o), set.a, l.c_str());
            }
        }
    }
}

TEST_F(Seg2DExactGpu, ExtremeScalesGiveTheCpuKinds)
{
    if (!context().has_float64()) {
        GTEST_SKIP() << context().device().name << " lacks shaderFloat64 (lavapipe, which CI runs, has it)";
    }
    auto gpu = make_gpu_seg2d(context());
    auto cpu = make_cpu_seg2d();
    for (const Set& set : extreme_scale_sets()) {
        const Seg2DQuery q = query_of(set);
        const QueryOptions o = with_precision(Precision::exact, Accel::all_pairs);
        expect_same_elements<Kind2D>(gpu->pairs(q, o), cpu->pairs(q, o), set.name);
        // Hits and closest: the same pairs and kinds (parameters may differ
        // where the device flushes subnormals).
        for (Accel accel : {Accel::all_pairs, Accel::bvh})
            for (bool closest : {false, true}) {
                const QueryOptions h = with_precision(Precision::exact, accel);
                std::vector<Hit2D> got = closest ? gpu->closest(q, h) : gpu->hits(q, h);
                std::vector<Hit2D> want = closest ? cpu->closest(q, h) : cpu->hits(q, h);
                ASSERT_EQ(got.size(), want.size()) << set.name;
                for (size_t k = 0; k < got.size(); ++k) {
                    EXPECT_TRUE(got[k].a == want[k].a && got[k].b == want[k].b && got[k].kind == want[k].kind)
                        << set.name << ": " << describe(got[k]) << " against " << describe(want[k]);
                }
            }
    }
}

// A lent device whose engine did not enable shaderFloat64 (it says so in
// BorrowedVulkan): exact precision is refused with a clear error, on the
// host API and the Recorder alike; float precision answers.
TEST(Seg2DExactLent, ExactPrecisionWithoutFloat64IsRefused)
{
    example::Engine engine(true);
    BorrowedVulkan lent = engine.lend();
    lent.shader_float64_enabled = false;
    Context context(lent);
    EXPECT_FALSE(context.has_float64());
    const std::vector<Segment2D> a = tools::adversarial_float_segments(300, 30);
    const Seg2DQuery q = Seg2DQuery::within(a);
    auto gpu = make_gpu_seg2d(context);
    for (Accel accel : {Accel::all_pairs, Accel::bvh}) {
        try {
            gpu->hits(q, with_precision(Precision::exact, accel));
            ADD_FAILURE() << "exact precision ran without shaderFloat64";
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::unsupported_feature);
            EXPECT_NE(std::string(e.what()).find("seg2d hits: exact precision needs shaderFloat64"), std::string::npos)
                << e.what();
        }
    }
    auto cpu = make_cpu_seg2d();
    expect_same_hits(gpu->hits(q, with_precision(Precision::float32)), cpu->hits(q, with_precision(Precision::float32)),
                     a, "float precision on the lent device");
    Recorder recorder(context);
    Seg2DBuffers in; // refused before its buffers are looked at
    try {
        recorder.seg2d_count(VK_NULL_HANDLE, in, BufferSpan{});
        ADD_FAILURE() << "the Recorder recorded exact precision without shaderFloat64";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::unsupported_feature) << e.what();
    }
    std::vector<std::string> messages = engine.messages();
    EXPECT_TRUE(messages.empty()) << messages.front();
}

} // namespace
} // namespace vkisect::test
