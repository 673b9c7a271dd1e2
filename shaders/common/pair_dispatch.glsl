// vkisect: the push constants and flags shared by every pair kernel (2D and
// 3D). Same GLSL/C++ subset and double compilation as seg2d_types.glsl.
//
// A pair kernel processes a range of A (segments), one or several elements
// per invocation, and loops over a range of B (segments or triangles) for
// each. Indices i, j in the
// kernel are local to the bound ranges; the fields below give their global
// origins.

#ifndef VKISECT_PAIR_DISPATCH_GLSL
#define VKISECT_PAIR_DISPATCH_GLSL

// PairDispatch.flags bits.
const uint PAIR_FLAG_A_RAYS = 1u;     // elements of A are rays: parameter >= 0, unbounded
const uint PAIR_FLAG_SELF = 2u;       // A against itself: only pairs with b_index > a_index
const uint PAIR_FLAG_ACCUMULATE = 4u; // per-A kernels combine with the existing per-A results (a later B tile)
const uint PAIR_FLAG_FIRST_TILE = 8u; // hit scan: the query's first tile (its running total starts at 0)
const uint PAIR_FLAG_GLOBAL_COLUMNS = 16u; // pairs kernels: column of pair (i, j) is b_first + j, not j
const uint PAIR_FLAG_RANGE_FROM_COUNTER = 32u; // finish kernels: the records end at the HitCounter's total
const uint PAIR_FLAG_UNFINISHED_COUNTS = 64u;  // hit scan: a count of 0xffffffff (a scene traversal left
                                               // unfinished) counts 0 and makes the total 0xffffffff
const uint PAIR_FLAG_OWNER_IN_RECORD = 128u;   // 2D finish: each stored record holds its global A index in
                                               // `a` beside `b` (the 2D broad phase's groups): no search
const uint PAIR_FLAG_MARK_UNDECIDED = 256u;    // 3D count in exact precision: count decided hits only, and set
                                               // bit 31 of a segment's count if it met a pair left undecided
const uint PAIR_FLAG_LOWER_SLOT = 512u;        // 2D groups, self query: each pair once, at the element in the
                                               // lower BVH slot, decided with the smaller index as A; binding 7
                                               // holds each position's slot (host/src/seg2d_groups.hpp)

// Push constants of every pair kernel (std430, 32 bytes).
struct PairDispatch {
    uint a_first;   // global index of A element 0 of the bound A range
    uint a_begin;   // first local A index processed
    uint a_count;   // end of the local A indices processed (exclusive)
    uint b_first;   // global index of B element 0 of the bound B range
    uint b_count;   // B elements in this dispatch
    uint flags;     // PAIR_FLAG_* bits
    uint out_base;     // fill and finish kernels: subtracted from each offset (hits of earlier sub-ranges);
                       // pairs kernels: the row stride of the kinds binding
    uint out_capacity; // fill and finish kernels: records the hit binding holds; a hit at or past it is not written
};

// The running total of a recorded hits query and two indirect commands
// derived from it (std430, 32 bytes): `vertex_count` .. `first_instance` are
// a VkDrawIndirectCommand at byte offset 4 (one vertex per stored hit), and
// `groups_x` .. `groups_z` a VkDispatchIndirectCommand at byte offset 20 (one
// invocation per stored hit in workgroups of 64).
struct HitCounter {
    uint hits;           // every hit of the query, also those past the capacity (overflow if > capacity)
    uint vertex_count;   // min(hits, capacity)
    uint instance_count; // 1
    uint first_vertex;   // 0
    uint first_instance; // 0
    uint groups_x;       // ceil(min(hits, capacity) / 64)
    uint groups_y;       // 1
    uint groups_z;       // 1
};

#endif
