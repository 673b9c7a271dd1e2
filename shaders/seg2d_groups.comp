#version 450
// vkisect: the 2D broad phase for the hits and counts of segments, by
// groups: the host orders A so that neighbours sit side by side, cuts the
// order into groups of one subgroup's lanes, and lists for each group the
// runs of B slots whose BVH leaves overlap the union of its members' boxes
// (host/src/seg2d_groups.hpp). Every lane of a group then loops over the same
// candidates: no divergence, no traversal stack, one B segment loaded per
// step for the whole subgroup. An A element too long to share a group (its
// box would widen its neighbours') is a group of its own, whose candidates
// are those of its slab traversal. Every candidate pair is decided by the
// operations of seg2d_meets in the two passes of seg2d.comp's count and
// fill, and its record by seg2d.comp's finish (seg2d_intersect_settled, then
// seg2d_intersect for the records that leaves unsettled), so the
// results are all pairs', record for record. One source, two variants chosen at build time
// with -D (host/CMakeLists.txt):
//   SEG2D_GROUPS_MODE_COUNT  counts[p] = hits of the A element at position p
//   SEG2D_GROUPS_MODE_MASK   one bit per pair of the element and its list, in
//                            list order (1: a hit), in words from
//                            mask_first[p] of the mask
//                            binding: one pass gives every hit, where a
//                            count pass and a fill pass would store per hit
//                            (a masked scatter that llvmpipe pays at every
//                            step). The host turns the bits into B indices
//                            in B order, and seg2d.comp's finish kernel
//                            completes each record.
// With PAIR_FLAG_SELF, B is A itself and the pairs are a < b (each once, at a);
// with PAIR_FLAG_LOWER_SLOT too, each pair is tested once at the element in
// the lower BVH slot (the host's lists hold only later slots), with the
// smaller index as A: the operands swapped where the other element's index
// is the smaller (B's qp is then -qp, exactly), so that the pair is decided
// by the same operations as all pairs decide (a, b) with a < b.
//
// Loops: a lane runs two passes of one iteration per slot of its list (one
// flat loop each, ListCursor); the host keeps each list within half of
// llvmpipe's 65535 loop iterations (pair_tiling.hpp), on every device, and
// decides the elements it cannot keep so itself.
//
// Bindings: 0 A elements by position (x0, y0, x1, y1), 1 B in slot order,
// 2 count: counts per position; mask: each position's first word in the
// mask binding, 3 the mask words (mask), 4 each group's first run (groups + 1 entries), 5 the runs
// (first slot, slots), 6 each slot's B index, 7 each position's A index (its
// slot with PAIR_FLAG_LOWER_SLOT).
#extension GL_GOOGLE_include_directive : require

#include "common/seg2d.glsl"

layout(local_size_x = 64) in;

layout(push_constant) uniform PushConstants { Seg2DGroupsDispatch pc; };

layout(std430, set = 0, binding = 0) readonly buffer SegmentsA { vec4 seg_a[]; };
// B in slot order and each slot's B index (bindings 1 and 6): texel
// buffers, or storage buffers in the storage twins
// (common/seg2d_slot_reads.glsl).
#define SEG2D_SLOT_INDEX_BINDING 6
#include "common/seg2d_slot_reads.glsl"
#if defined(SEG2D_GROUPS_MODE_COUNT)
layout(std430, set = 0, binding = 2) writeonly buffer Counts { uint counts[]; };
#elif defined(SEG2D_GROUPS_MODE_MASK)
layout(std430, set = 0, binding = 2) readonly buffer MaskFirst { uint mask_first[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Mask { uint mask[]; };
#else
#error "define one of SEG2D_GROUPS_MODE_COUNT, _MASK"
#endif
layout(std430, set = 0, binding = 4) readonly buffer GroupFirstRun { uint group_first_run[]; };
layout(std430, set = 0, binding = 5) readonly buffer Runs { uvec2 runs[]; };
layout(std430, set = 0, binding = 7) readonly buffer PositionIndex { uint position_index[]; };

#if defined(SEG2D_GROUPS_MODE_COUNT)
#define RECORD_PAIR(meets) n += (meets) ? 1u : 0u
#else
// Bit `bit` of the word being built is the pair with the list's next slot;
// each full word is stored (at the same step in every lane of a group).
#define RECORD_PAIR(meets)                   \
    word |= (meets) ? (1u << bit) : 0u;      \
    if (++bit == 32u) {                      \
        mask[next_word] = word;              \
        ++next_word;                         \
        word = 0u;                           \
        bit = 0u;                            \
    }
#endif

// A position in a list of runs: one loop over the list's slots, not a loop
// over runs around a loop over slots. llvmpipe counts the iterations of a
// SIMD vector's loops together: with nested loops, lanes whose lists differ
// (elements of their own) would cost the sum over runs of their longest
// k-th run, more than any lane's list; one flat loop costs the longest
// list, which the host keeps within the budget.
struct ListCursor {
    uint run;      // the run being walked (run_end once the list is done)
    uint slot;     // the next slot
    uint slot_end; // one past the run's last slot
};

ListCursor list_begin(uint run_first, uint run_end)
{
    ListCursor c;
    c.run = run_first;
    c.slot = 0u;
    c.slot_end = 0u;
    if (run_first < run_end) {
        uvec2 first = runs[run_first];
        c.slot = first.x;
        c.slot_end = first.x + first.y;
    }
    return c;
}

// Moves past the current slot (runs hold at least one slot each).
void list_next(inout ListCursor c, uint run_end)
{
    ++c.slot;
    if (c.slot == c.slot_end) {
        ++c.run;
        if (c.run < run_end) {
            uvec2 next = runs[c.run];
            c.slot = next.x;
            c.slot_end = next.x + next.y;
        }
    }
}

void main()
{
    uint local = gl_GlobalInvocationID.x;
    if (local >= pc.position_count) {
        return;
    }
    uint p = pc.position_first + local;
    uint group = p < pc.solo_first ? p / pc.group_size
                                   : (pc.solo_first + pc.group_size - 1u) / pc.group_size + (p - pc.solo_first);
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;
    bool lower_slot = (pc.flags & PAIR_FLAG_LOWER_SLOT) != 0u;
    uint a_slot = position_index[p]; // with PAIR_FLAG_LOWER_SLOT
    uint a_index = lower_slot ? segment_index(a_slot) : position_index[p];
#if defined(SEG2D_GROUPS_MODE_COUNT)
    uint n = 0u;
#else
    uint next_word = mask_first[p];
    uint word = 0u;
    uint bit = 0u;
#endif
    vec4 a = seg_a[p];
    precise vec2 r = a.zw - a.xy;
    precise float rr = seg2d_dot(r, r);
    uint run_first = group_first_run[group];
    uint run_end = group_first_run[group + 1u];

    // Pass 1, the pairs that certainly meet (seg2d_crossing_meets), without
    // branches in the test; a lane that saw a wanted undecided pair (d == 0,
    // or within exact precision's filter bound) is flagged for pass 2.
    bool undecided_seen = false;
    ListCursor c1 = list_begin(run_first, run_end);
    while (c1.run < run_end) {
        uint slot = c1.slot;
        list_next(c1, run_end);
        vec4 b = segment_b(slot);
        uint b_index = segment_index(slot);
        bool wanted = !self || (lower_slot ? slot > a_slot : b_index > a_index);
        bool swap = lower_slot && b_index < a_index;
        precise vec2 s = b.zw - b.xy;
        precise vec2 qp = b.xy - a.xy;
        Seg2DCrossing c = seg2d_crossing(swap ? s : r, swap ? r : s, swap ? -qp : qp);
        RECORD_PAIR(wanted && seg2d_crossing_meets(c, false, SEG2D_EXACT));
        undecided_seen = undecided_seen || (wanted && seg2d_crossing_undecided(c, false, SEG2D_EXACT));
    }

    // Pass 2, flagged lanes only (none on general-position input): count
    // adds the undecided pairs' hits; mask stores the lane's whole list
    // again, those hits included, over what pass 1 stored. Together the two passes test
    // what seg2d_meets tests.
#if defined(SEG2D_GROUPS_MODE_MASK)
    if (bit != 0u) {
        mask[next_word] = word;
    }
    next_word = mask_first[p];
    word = 0u;
    bit = 0u;
#endif
    ListCursor c2 = list_begin(run_first, run_end);
    while (undecided_seen && c2.run < run_end) {
        uint slot = c2.slot;
        list_next(c2, run_end);
        vec4 b = segment_b(slot);
        uint b_index = segment_index(slot);
        bool wanted = !self || (lower_slot ? slot > a_slot : b_index > a_index);
        bool swap = lower_slot && b_index < a_index;
        precise vec2 s = b.zw - b.xy;
        precise float ss = seg2d_dot(s, s);
        precise vec2 qp = b.xy - a.xy;
        vec4 first = swap ? b : a;
        vec4 second = swap ? a : b;
        Seg2DCrossing c = seg2d_crossing(swap ? s : r, swap ? r : s, swap ? -qp : qp);
        bool undecided_hit =
            wanted && seg2d_crossing_undecided(c, false, SEG2D_EXACT) &&
            seg2d_undecided_meets(first.xy, first.zw, swap ? s : r, swap ? ss : rr, second.xy, second.zw, swap ? r : s,
                                  swap ? rr : ss, swap ? -qp : qp, false, SEG2D_EXACT);
#if defined(SEG2D_GROUPS_MODE_COUNT)
        RECORD_PAIR(undecided_hit);
#else
        RECORD_PAIR(undecided_hit || (wanted && seg2d_crossing_meets(c, false, SEG2D_EXACT)));
#endif
    }
#if defined(SEG2D_GROUPS_MODE_COUNT)
    counts[p] = n;
#else
    if (undecided_seen && bit != 0u) {
        mask[next_word] = word;
    }
#endif
}
