// vkisect: the parts every pair kernel declares the same way (GLSL only; not
// compiled as C++): the push constants and the element counts read when the
// dispatch runs.
//
// Bindings 4 and 5 hold the number of A and B elements (one uint each). The
// host API writes the sizes it uploaded; the record API binds the caller's
// buffers, so an engine pass on the GPU can set them without a CPU round
// trip. A dispatch processes the local A indices [a_begin, pair_a_end()) and
// the B indices [0, pair_b_end()) (or its row's share of them, below): its
// push-constant ranges, cut short where the counts end.

#ifndef VKISECT_PAIR_KERNEL_GLSL
#define VKISECT_PAIR_KERNEL_GLSL

#include "pair_dispatch.glsl"

layout(push_constant) uniform PushConstants { PairDispatch pc; };

layout(std430, set = 0, binding = 4) readonly buffer CountA { uint a_total; };
layout(std430, set = 0, binding = 5) readonly buffer CountB { uint b_total; };

// End of the local A indices to process (exclusive).
uint pair_a_end()
{
    return min(pc.a_count, a_total > pc.a_first ? a_total - pc.a_first : 0u);
}

// Number of B elements to process.
uint pair_b_end()
{
    return min(pc.b_count, b_total > pc.b_first ? b_total - pc.b_first : 0u);
}

// The count kernels and segtri any may get B spread over workgroup rows
// (the host's choice, gl_NumWorkGroups.y > 1, so that a small A still makes
// enough workgroups): row y processes the B indices [begin, end), its equal
// share. The rows' per-A results are then combined atomically
// (PAIR_FLAG_ACCUMULATE).
struct PairBRange {
    uint begin;
    uint end;
};

PairBRange pair_b_row_range()
{
    uint b_end = pair_b_end();
    uint rows = gl_NumWorkGroups.y;
    uint share = (b_end + rows - 1u) / rows;
    PairBRange range;
    range.begin = min(gl_WorkGroupID.y * share, b_end);
    range.end = min(range.begin + share, b_end);
    return range;
}

#endif
