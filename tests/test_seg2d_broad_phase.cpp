// The 2D broad phase against all pairs, record for record: on the CPU
// backend bit for bit, on the GPU backend bit for bit against its own
// all-pairs kernels and within test_support.hpp's ULP bound against the
// C++ reference; on every 2D test set and on sets built for a broad phase
// (mixed lengths with dense clusters and points, axis-parallel segments
// meeting exactly at box edges, collinear chains, far from the origin),
// for A x B and self queries, segments and rays; tiled, with the device's
// traversal cut short, and through the Accel choice. closest() against the
// minimum of hits().
#include "gpu_fixture.hpp"
#include "seg2d_broad_phase.hpp"
#include "seg2d_groups.hpp"
#include "seg2d_sets.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

namespace vkisect::test {
namespace {

std::vector<Set> broad_phase_sets()
{
    std::vector<Set> sets = float_and_integer_sets();
    sets.push_back({"mixed lengths, clusters, points", tools::mixed_length_segments(3000, 41), {}, false});
    sets.push_back({"rays x mixed lengths", tools::uniform_rays(400, 42), tools::mixed_length_segments(3000, 43), true});
    sets.push_back({"map, length 0.05", tools::fixed_length_segments(3000, 44), {}, false});
    // B past spatial_order_min_primitives: closest runs A in spatial order.
    sets.push_back({"rays x a 40,000-segment map", tools::uniform_rays(500, 47), tools::fixed_length_segments(40000, 48),
                    true});
    // A lattice of axis-parallel segments meeting end to end and crossing
    // on grid lines: zero-width boxes, pairs meeting exactly at a box edge,
    // collinear overlaps and touches; and points on the grid.
    std::vector<Segment2D> grid;
    for (int i = 0; i <= 12; ++i) {
        for (int j = 0; j < 12; ++j) {
            grid.push_back({float(i), float(j), float(i), float(j + 1)});     // vertical unit pieces
            grid.push_back({float(j), float(i), float(j + 1), float(i)});     // horizontal unit pieces
            grid.push_back({float(j), float(i), float(j + 2), float(i)});     // overlapping doubles
            grid.push_back({float(i), float(j), float(i), float(j)});         // points on grid nodes
        }
        grid.push_back({-1.0f, float(i) + 0.5f, 13.0f, float(i) + 0.5f});     // long crossings
    }
    sets.push_back({"axis-parallel lattice", grid, {}, false});
    std::vector<Segment2D> diagonal_rays;
    for (int i = 0; i <= 12; ++i) {
        diagonal_rays.push_back({float(i), 0.0f, float(i) + 1.0f, 1.0f});  // through grid nodes
        diagonal_rays.push_back({0.0f, float(i), 0.0f, float(i) + 1.0f}); // along a grid line
        diagonal_rays.push_back({-1.0f, float(i), 0.0f, float(i)});       // along a row, from outside
    }
    sets.push_back({"rays along and through the lattice", diagonal_rays, grid, true});
    std::vector<Segment2D> far = tools::mixed_length_segments(2000, 45);
    for (Segment2D& s : far) {
        s = {s.x0 * 8.0f + 3.0e4f, s.y0 * 8.0f - 1.0e4f, s.x1 * 8.0f + 3.0e4f, s.y1 * 8.0f - 1.0e4f};
    }
    sets.push_back({"far from the origin", far, {}, false});
    return sets;
}

QueryOptions accel(Accel a, QueryOptions options = {})
{
    options.accel = a;
    return options;
}

// Each A element's closest, from its hits (every j; a self query's hits
// give only j > i, so its closest comes from between(a, a) without i == j).
std::vector<Hit2D> closest_from_hits(Seg2DBackend& backend, const Set& set)
{
    std::vector<Hit2D> all;
    if (set.b.empty()) {
        all = backend.hits(Seg2DQuery::between(set.a, set.a, set.rays), accel(Accel::all_pairs));
        std::erase_if(all, [](const Hit2D& h) { return h.a == h.b; });
    } else {
        all = backend.hits(query_of(set), accel(Accel::all_pairs));
    }
    std::vector<Hit2D> best;
    for (const Hit2D& h : all) {
        if (best.empty() || best.back().a != h.a) {
            best.push_back(h);
        } else if (h.t < best.back().t) { // hits come in b order: ties keep the smaller b
            best.back() = h;
        }
    }
    return best;
}

void expect_broad_phase_equals_all_pairs(Seg2DBackend& backend, const Set& set, const QueryOptions& options = {})
{
    const Seg2DQuery q = query_of(set);
    const std::vector<Hit2D> hits = backend.hits(q, accel(Accel::all_pairs, options));
    expect_identical<Hit2D>(backend.hits(q, accel(Accel::bvh, options)), hits, std::string(set.name) + " hits");
    expect_identical<uint32_t>(backend.count(q, accel(Accel::bvh, options)),
                               backend.count(q, accel(Accel::all_pairs, options)), std::string(set.name) + " count");
    const std::vector<Hit2D> closest = backend.closest(q, accel(Accel::all_pairs, options));
    expect_identical<Hit2D>(backend.closest(q, accel(Accel::bvh, options)), closest,
                            std::string(set.name) + " closest");
    EXPECT_FALSE(hits.empty()) << set.name << ": a set without hits tests little";
}

TEST(Seg2DBroadPhaseCpu, EqualsAllPairsOnEverySet)
{
    auto cpu = make_cpu_seg2d();
    for (const Set& set : broad_phase_sets()) {
        SCOPED_TRACE(set.name);
        expect_broad_phase_equals_all_pairs(*cpu, set);
    }
}

// The plan of the GPU's groups (seg2d_groups.hpp): every A element at one
// position, and every pair all pairs call a hit among the candidates of its
// position's list (conservative lists), for groups, elements of their own
// and under a budget that sends elements to the host; in a self query's
// hits plan (lower_slot_pairs) among those of the element in the lower
// slot, whose list holds no slot before its group's first member.
TEST(Seg2DBroadPhaseCpu, GroupListsHoldEveryHit)
{
    auto cpu = make_cpu_seg2d();
    for (const Set& set : broad_phase_sets()) {
        if (set.rays) {
            continue; // the groups serve segments; rays take the traversal
        }
        SCOPED_TRACE(set.name);
        const Seg2DQuery q = query_of(set);
        const std::vector<Segment2D>& b_elements = set.b.empty() ? set.a : set.b;
        const detail::Bvh2D bvh = detail::build_bvh_2d(b_elements, 1);
        std::vector<uint32_t> slot_of(b_elements.size());
        for (uint32_t slot = 0; slot < bvh.segment_index.size(); ++slot) {
            slot_of[bvh.segment_index[slot]] = slot;
        }
        std::map<std::pair<uint32_t, uint32_t>, bool> expected;
        for (const Hit2D& h : cpu->hits(q, accel(Accel::all_pairs))) {
            expected[{h.a, h.b}] = true;
        }
        for (uint64_t budget : {uint64_t(1) << 20, uint64_t(40)})
            for (bool lower_slot : {false, true}) {
                SCOPED_TRACE(lower_slot ? "lower slot pairs" : "pairs at a");
                const detail::Seg2DGroupPlan plan =
                    detail::plan_seg2d_groups(detail::view_of(bvh), set.a, q.self, 8, budget, 2, lower_slot);
                EXPECT_EQ(plan.lower_slot_pairs, lower_slot && q.self);
                ASSERT_EQ(plan.position_index.size(), set.a.size());
                EXPECT_EQ(std::set<uint32_t>(plan.position_index.begin(), plan.position_index.end()).size(),
                          set.a.size());
                ASSERT_LE(plan.solo_first, plan.device_end);
                const uint32_t groups = (plan.solo_first + 7) / 8;
                ASSERT_EQ(plan.group_first_run.size(), groups + (plan.device_end - plan.solo_first) + 1);
                for (uint32_t p = 0; p < plan.device_end; ++p) {
                    const uint32_t a = plan.position_index[p];
                    EXPECT_EQ(std::memcmp(&plan.segments[p], &set.a[a], sizeof(Segment2D)), 0);
                    const uint32_t g = p < plan.solo_first ? p / 8 : groups + (p - plan.solo_first);
                    std::set<uint32_t> slots;
                    uint64_t iterations = 0;
                    for (uint32_t r = plan.group_first_run[g]; r < plan.group_first_run[g + 1]; ++r) {
                        for (uint32_t k = 0; k < plan.runs[r].count; ++k) {
                            slots.insert(plan.runs[r].first + k);
                        }
                        iterations += 1 + plan.runs[r].count;
                    }
                    EXPECT_LE(iterations, budget);
                    if (!plan.lower_slot_pairs) {
                        for (uint32_t b = 0; b < b_elements.size(); ++b) {
                            if (expected.count({a, b}) != 0) {
                                EXPECT_EQ(slots.count(slot_of[b]), 1u)
                                    << "position " << p << ": A " << a << " misses B " << b;
                            }
                        }
                        continue;
                    }
                    const uint32_t list_first = p < plan.solo_first ? slot_of[plan.position_index[g * 8]] : slot_of[a];
                    EXPECT_TRUE(slots.empty() || *slots.begin() > list_first)
                        << "position " << p << ": an earlier slot";
                    for (uint32_t b = 0; b < b_elements.size(); ++b) {
                        if (expected.count({std::min(a, b), std::max(a, b)}) != 0 && slot_of[b] > slot_of[a]) {
                            EXPECT_EQ(slots.count(slot_of[b]), 1u)
                                << "position " << p << ": " << a << " misses " << b << " in a later slot";
                        }
                    }
                }
            }
    }
}
TEST(Seg2DBroadPhaseCpu, ClosestIsTheMinimumOfHits)
{
    auto cpu = make_cpu_seg2d();
    for (const Set& set : broad_phase_sets()) {
        SCOPED_TRACE(set.name);
        std::vector<Hit2D> want = closest_from_hits(*cpu, set);
        EXPECT_FALSE(want.empty());
        expect_identical<Hit2D>(cpu->closest(query_of(set), accel(Accel::all_pairs)), want, set.name);
        expect_identical<Hit2D>(cpu->closest(query_of(set), accel(Accel::bvh)), want, set.name);
    }
}

TEST(Seg2DBroadPhaseCpu, AutomaticChoiceFollowsTheMeasuredCrossover)
{
    EXPECT_FALSE(seg2d_broad_phase_pays_off("cpu", 100000, 4));
    EXPECT_TRUE(seg2d_broad_phase_pays_off("cpu", 10, 100000));
    EXPECT_FALSE(seg2d_broad_phase_pays_off("gpu", 100000, 16));
    EXPECT_TRUE(seg2d_broad_phase_pays_off("gpu", 100000, 100000));
}

TEST(Seg2DBroadPhaseCpu, EmptyInputsAndBadInput)
{
    auto cpu = make_cpu_seg2d();
    std::vector<Segment2D> some = tools::uniform_segments(10, 3);
    for (Accel a : {Accel::bvh, Accel::all_pairs}) {
        EXPECT_TRUE(cpu->hits(Seg2DQuery::between(some, {}), accel(a)).empty());
        EXPECT_TRUE(cpu->closest(Seg2DQuery::between({}, some), accel(a)).empty());
        EXPECT_EQ(cpu->count(Seg2DQuery::between(some, {}), accel(a)), std::vector<uint32_t>(10, 0));
        EXPECT_TRUE(cpu->closest(Seg2DQuery::within(std::span(some).first(1)), accel(a)).empty());
    }
    std::vector<Segment2D> bad = some;
    bad[7].y1 = std::numeric_limits<float>::infinity();
    expect_invalid_input([&] { cpu->closest(Seg2DQuery::between(some, bad), accel(Accel::bvh)); }, "B[7].y1");
}

class Seg2DBroadPhaseGpu : public GpuTest {};

TEST_F(Seg2DBroadPhaseGpu, EqualsAllPairsOnEverySet)
{
    auto gpu = make_gpu_seg2d(context());
    auto cpu = make_cpu_seg2d();
    for (const Set& set : broad_phase_sets()) {
        SCOPED_TRACE(set.name);
        expect_broad_phase_equals_all_pairs(*gpu, set);
        const Seg2DQuery q = query_of(set);
        expect_same_hits(gpu->hits(q, accel(Accel::bvh)), cpu->hits(q), set.a, set.name);
        expect_same_hits(gpu->closest(q, accel(Accel::bvh)), cpu->closest(q), set.a, set.name);
        expect_same_elements<uint32_t>(gpu->count(q, accel(Accel::bvh)), cpu->count(q), set.name);
    }
}

// B past the device's maxTexelBufferElements is read through the groups'
// and the BVH kernels' storage twins (QueryOptions::max_texel_buffer_elements
// lowers the limit to one texel): every set equals all pairs.
TEST_F(Seg2DBroadPhaseGpu, PastTheTexelLimitEqualsAllPairs)
{
    auto gpu = make_gpu_seg2d(context());
    QueryOptions storage;
    storage.max_texel_buffer_elements = 1;
    for (const Set& set : broad_phase_sets()) {
        SCOPED_TRACE(set.name);
        expect_broad_phase_equals_all_pairs(*gpu, set, storage);
    }
}

// Tiny limits: many element chunks, hits filled in many runs, elements
// with more hits than one binding holds found on the host; and traversals
// cut short after 1 to 8 node steps, finished on the host.
TEST_F(Seg2DBroadPhaseGpu, EqualsAllPairsTiledAndCutShort)
{
    auto gpu = make_gpu_seg2d(context());
    QueryOptions tiny;
    tiny.max_pairs_per_dispatch = 4096;
    tiny.max_binding_bytes = 4096; // 93 hit records, 63 elements per dispatch
    std::vector<Set> sets;
    sets.push_back({"clustered, tiled", tools::clustered_segments(1000, 51), {}, false});
    sets.push_back({"rays x mixed, tiled", tools::uniform_rays(300, 52), tools::mixed_length_segments(2000, 53), true});
    for (const Set& set : sets) {
        SCOPED_TRACE(set.name);
        expect_broad_phase_equals_all_pairs(*gpu, set, tiny);
        for (uint32_t steps : {1u, 3u, 8u}) {
            QueryOptions cut;
            cut.max_traversal_steps = steps;
            expect_broad_phase_equals_all_pairs(*gpu, set, cut);
        }
    }
}

// The GPU's groups in every configuration the plan makes: hits in several
// runs of one binding each, elements of their own, elements decided on the
// host (a small loop budget), and a binding too small for the plan (the
// per-element traversal then answers). Each is checked to have happened.
TEST_F(Seg2DBroadPhaseGpu, GroupsEqualAllPairsInRunsAndOnTheHost)
{
    auto gpu = make_gpu_seg2d(context());
    const Set set{"mixed lengths, clusters, points", tools::mixed_length_segments(6000, 71), {}, false};
    const Seg2DQuery q = query_of(set);
    const detail::Bvh2D bvh = detail::build_bvh_2d(set.a, 1);
    const std::vector<Hit2D> want = gpu->hits(q, accel(Accel::all_pairs));
    const std::vector<uint32_t> want_counts = gpu->count(q, accel(Accel::all_pairs));
    ASSERT_GT(want.size(), 4000u);

    QueryOptions runs;
    runs.max_binding_bytes = 128 * 1024; // A and B fit; 2978 records a run
    QueryOptions budget;
    budget.max_traversal_steps = 60;
    for (const QueryOptions& o : {QueryOptions{}, runs, budget}) {
        const uint64_t loop_budget = o.max_traversal_steps != 0 ? o.max_traversal_steps : 24576;
        for (bool lower_slot : {false, true}) { // the count's plan and the hits'
            const detail::Seg2DGroupPlan plan =
                detail::plan_seg2d_groups(detail::view_of(bvh), set.a, true, 8, loop_budget, 2, lower_slot);
            EXPECT_LT(plan.solo_first, plan.device_end) << "no element of its own";
            if (o.max_traversal_steps != 0) {
                EXPECT_LT(plan.device_end, plan.position_index.size()) << "no element decided on the host";
            }
        }
        // The plan the backend makes on this device (its subgroup size) fits:
        // the groups, not the traversal, answer below.
        ASSERT_TRUE(detail::plan_seg2d_groups_for(context().impl(), detail::view_of(bvh), q, o, true).has_value())
            << "the groups would not run";
        expect_identical<Hit2D>(gpu->hits(q, accel(Accel::bvh, o)), want, "hits");
        expect_identical<uint32_t>(gpu->count(q, accel(Accel::bvh, o)), want_counts, "count");
    }
    EXPECT_GT(want.size() * sizeof(Hit2D), runs.max_binding_bytes) << "a single run";

    QueryOptions too_small;
    too_small.max_binding_bytes = 4096; // A does not fit: the traversal answers
    EXPECT_FALSE(detail::plan_seg2d_groups_for(context().impl(), detail::view_of(bvh), q, too_small, true).has_value());
    expect_identical<Hit2D>(gpu->hits(q, accel(Accel::bvh, too_small)), want, "hits");
}
TEST_F(Seg2DBroadPhaseGpu, ClosestAllPairsTiledEqualsTheMinimumOfHits)
{
    auto gpu = make_gpu_seg2d(context());
    QueryOptions tiny;
    tiny.max_pairs_per_dispatch = 4096; // many B tiles: the closest kernel accumulates
    for (const Set& set : {Set{"clustered", tools::clustered_segments(700, 61), {}, false},
                           Set{"rays x map", tools::uniform_rays(300, 62), tools::fixed_length_segments(1500, 63), true}}) {
        SCOPED_TRACE(set.name);
        expect_identical<Hit2D>(gpu->closest(query_of(set), accel(Accel::all_pairs, tiny)), closest_from_hits(*gpu, set),
                                set.name);
    }
}

TEST_F(Seg2DBroadPhaseGpu, EmptyInputsAndBadInput)
{
    auto gpu = make_gpu_seg2d(context());
    std::vector<Segment2D> some = tools::uniform_segments(10, 3);
    for (Accel a : {Accel::bvh, Accel::all_pairs}) {
        EXPECT_TRUE(gpu->hits(Seg2DQuery::between(some, {}), accel(a)).empty());
        EXPECT_TRUE(gpu->closest(Seg2DQuery::between({}, some), accel(a)).empty());
        EXPECT_EQ(gpu->count(Seg2DQuery::between(some, {}), accel(a)), std::vector<uint32_t>(10, 0));
    }
    std::vector<Segment2D> bad = some;
    bad[4].x0 = std::numeric_limits<float>::quiet_NaN();
    expect_invalid_input([&] { gpu->closest(Seg2DQuery::within(bad), accel(Accel::bvh)); }, "A[4].x0");
}

TEST_F(Seg2DBroadPhaseGpu, ProgressReachesTheTotal)
{
    auto gpu = make_gpu_seg2d(context());
    std::vector<Segment2D> a = tools::fixed_length_segments(3000, 71);
    uint64_t last_done = 0, last_total = 0;
    QueryOptions options = accel(Accel::bvh);
    options.progress = [&](uint64_t done, uint64_t total) {
        last_done = done;
        last_total = total;
    };
    gpu->closest(Seg2DQuery::between(a, a), options);
    EXPECT_EQ(last_total, 3000u * 3000u);
    EXPECT_EQ(last_done, last_total);
}

} // namespace
} // namespace vkisect::test
