// vkisect: 2D segment x segment record layouts and constants.
//
// This file is compiled twice: by glslangValidator as part of the compute
// shaders, and by the C++ host (host/src/shared_types.hpp) with GLM types, so
// the layouts and constants exist exactly once. It must stay in the subset of
// GLSL 4.50 that is also valid C++20: plain structs of 32-bit scalars (std430
// then equals the C layout, which host/src/shared_types.hpp checks with
// static_assert), `const uint` constants, no constructors, no out parameters.

#ifndef VKISECT_SEG2D_TYPES_GLSL
#define VKISECT_SEG2D_TYPES_GLSL

#include "pair_dispatch.glsl"

// Pair kinds. The numeric values are part of the public ABI (vkisect::Kind2D).
// Every value >= SEG2D_KIND_FIRST_HIT is an intersection.
const uint SEG2D_KIND_DISJOINT = 0u;  // not parallel and not meeting, or a point off the other's line
const uint SEG2D_KIND_PARALLEL = 1u;  // r x s == 0, on distinct lines
const uint SEG2D_KIND_COLLINEAR = 2u; // on one line, nothing shared
const uint SEG2D_KIND_CROSS = 3u;     // one point interior to both
const uint SEG2D_KIND_TOUCH = 4u;     // one point that is an endpoint of A or of B
const uint SEG2D_KIND_OVERLAP = 5u;   // collinear, shared part of positive length
const uint SEG2D_KIND_FIRST_HIT = 3u;
// Not a kind: a record seg2d.comp's finish with SEG2D_FINISH_SETTLED left
// for the whole finish to complete (seg2d_intersect_settled); never returned.
const uint SEG2D_KIND_UNSETTLED = 0xffffffffu;

// One intersecting pair as written by the fill kernel (std430, 44 bytes).
// For an overlap, (t, u, x, y) is the start of the shared part (smaller t)
// and the *_end fields its end; for cross and touch the *_end fields repeat
// the point.
struct Hit2DRecord {
    uint a;
    uint b;
    uint kind;
    float t;
    float u;
    float x;
    float y;
    float t_end;
    float u_end;
    float x_end;
    float y_end;
};

// Push constants of shaders/seg2d_groups.comp (std430, 32 bytes). Positions
// are A's elements in the host's group order (host/src/seg2d_groups.hpp):
// below solo_first, group_size consecutive positions form a group; from
// solo_first on, each position is a group of its own.
struct Seg2DGroupsDispatch {
    uint position_first; // position of invocation 0
    uint position_count; // positions this dispatch decides
    uint flags;          // PAIR_FLAG_SELF
    uint group_size;     // positions per group below solo_first (1 or more)
    uint solo_first;     // first position that is a group of its own
    uint out_capacity;   // fill: records the hit binding holds
    uint reserved0;
    uint reserved1;
};

#endif
