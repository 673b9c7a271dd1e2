// vkisect: the parts every pair kernel declares the same way (GLSL only; not
// compiled as C++): the push constants and the element counts read when the
// dispatch runs.
//
// Bindings 4 and 5 hold the number of A and B elements (one uint each). The
// host API writes the sizes it uploaded; the record API binds the caller's
// buffers, so an engine pass on the GPU can set them without a CPU round
// trip. A dispatch processes the local A indices [a_begin, pair_a_end()) and
// the B indices [0, pair_b_end()): its push-constant ranges, cut short where
// the counts end.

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

#endif
