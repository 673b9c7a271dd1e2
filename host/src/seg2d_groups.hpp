// The GPU 2D broad phase for the hits and counts of segments, by groups
// (shaders/seg2d_groups.comp): A's elements ordered so that neighbours sit
// side by side, cut into groups of one subgroup's lanes, and for each group
// the runs of B slots whose BVH leaves overlap the union of its members'
// boxes. All lanes of a group loop over the same candidates, so a SIMD
// group never diverges, where the per-element traversal (seg2d_bvh.comp)
// diverges at every node; BENCHMARKS.md ("2D broad phase by groups") has
// the measurements.
//
// Positions (the order the device sees A in):
//   [0, solo_first)             groups of group_size, in spatial order: a
//                               self query's BVH slot order, else the Morton
//                               order of the box centres;
//   [solo_first, device_end)    one element each: those whose box is much
//                               larger than the median (4 times its extent),
//                               which would widen their neighbours' lists,
//                               and members of groups whose list would pass
//                               the loop budget; their candidates are those
//                               of their own slab traversal;
//   [device_end, size)          decided on the host (bvh_traversal.hpp):
//                               elements whose own list passes the budget.
// A group's list is conservative: it holds every slot of every leaf whose
// box overlaps one of its members' padded boxes (bvh_overlap.glsl), or for
// an element of its own every slot its slab traversal visits
// (bvh_traverse.glsl), as the C++ broad phase and seg2d_bvh.comp do.
//
// Memory: the plan holds A by position (20 bytes an element) and 8 bytes a
// run of slots (the 100,000-segment map: 1.2 million runs for a count,
// 0.6 million for hits, at most 9.4 MB); a hits query adds one bit per
// candidate pair, on the device and on the host (the map's 39 million:
// 5 MB), 8 bytes per hit for the B indices (by position, then by element;
// 12 at the peak of a self query, whose hits pass through lists by the
// larger index as well), 8 bytes per element for each of up to 4 threads
// that hand hits to their elements and per list pass, 4 for the plan's
// slot_of, and 44 per record in runs of at most 32 MB (one buffer reused),
// besides the result.
#pragma once

#include "bvh_traversal.hpp"
#include "context_impl.hpp"

#include <vkisect/query_options.hpp>
#include <vkisect/seg2d.hpp>

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace vkisect::detail {

// Consecutive B slots [first, first + count).
struct SlotRun {
    uint32_t first = 0;
    uint32_t count = 0;
};

struct Seg2DGroupPlan {
    HugeArray<uint32_t> position_index;  // position -> A index
    HugeArray<Segment2D> segments;       // A by position
    HugeArray<uint32_t> group_first_run; // per group its first run, and one past the last group
    HugeArray<SlotRun> runs;
    uint32_t group_size = 1;
    uint32_t solo_first = 0;
    uint32_t device_end = 0;
    uint64_t candidate_pairs = 0; // pairs the device tests: each position times its list's slots
    // A self query's pairs each tested once, by the element in the lower BVH
    // slot (lists hold only the slots after their first member's), decided
    // with the smaller index as A, so that the record is all pairs'; the
    // host then hands each hit to its smaller index. Hits only: a count
    // would have to add to the other element's.
    bool lower_slot_pairs = false;
    HugeArray<uint32_t> slot_of; // with lower_slot_pairs: each A index's BVH slot
};

// The plan of a query of segments (not rays) `a` against the BVH `b` of B
// (for a self query B is A and `b` its BVH). Groups hold `group_size`
// positions; a list may take at most `loop_budget` loop iterations (runs +
// slots) of the kernel. `lower_slot_pairs`: a self query's hits plan
// (Seg2DGroupPlan::lower_slot_pairs; ignored for other queries).
Seg2DGroupPlan plan_seg2d_groups(const Bvh2DView& b, std::span<const Segment2D> a, bool self, uint32_t group_size,
                                 uint64_t loop_budget, unsigned threads = 0, bool lower_slot_pairs = false);

// The plan of `query` on the GPU context: its group size (the device's
// subgroup size) and loop budget (options.max_traversal_steps if set, else
// what llvmpipe's loop cap allows, on every device), or nothing if the
// plan's buffers would not fit the device's bindings (then the caller uses
// the per-element traversal). `for_hits`: the plan of a hits query (a self
// query's pairs then at the lower slot), else of a count.
std::optional<Seg2DGroupPlan> plan_seg2d_groups_for(const Context::Impl& ctx, const Bvh2DView& b,
                                                    const Seg2DQuery& query, const QueryOptions& options,
                                                    bool for_hits);

// Seg2DBackend::count and ::hits of `query` (segments, not rays) through
// `plan` and the BVH of B; the results are the all-pairs ones.
std::vector<uint32_t> seg2d_groups_count(Context::Impl& ctx, const Bvh2D& b, const Seg2DGroupPlan& plan,
                                         const Seg2DQuery& query, const QueryOptions& options);
std::vector<Hit2D> seg2d_groups_hits(Context::Impl& ctx, const Bvh2D& b, const Seg2DGroupPlan& plan,
                                     const Seg2DQuery& query, const QueryOptions& options);

} // namespace vkisect::detail
