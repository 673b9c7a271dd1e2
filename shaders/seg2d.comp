#version 450
// vkisect: 2D segment x segment kernels. One source, three variants chosen at
// build time with -D (see CMakeLists.txt):
//   SEG2D_MODE_COUNT  counts[i]  = hits of A element i (plus counts[i] with PAIR_FLAG_ACCUMULATE)
//   SEG2D_MODE_FILL   hits[counts[i] - out_base + k] = k-th hit of A element i, in B order
//   SEG2D_MODE_PAIRS  kinds[i * out_base + j (+ b_first)] = kind of pair (i, j), every pair of the tile
// Bindings and push constants follow the pair-kernel convention of
// host/src/pair_gpu.hpp; indices i, j are local to the bound ranges and
// PairDispatch gives their global origins. One invocation per A element, looping over the B range.
// (Staging B through shared memory was measured slower on lavapipe, 3.2e8
// against 4.1e8 pairs/s for count at 16384 x 16384.)
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require

#include "common/pair_kernel.glsl"
#include "common/seg2d.glsl"

#ifndef SEG2D_WORKGROUP_SIZE
#define SEG2D_WORKGROUP_SIZE 64
#endif

layout(local_size_x = SEG2D_WORKGROUP_SIZE) in;

// Segments as (x0, y0, x1, y1).
layout(std430, set = 0, binding = 0) readonly buffer SegmentsA { vec4 seg_a[]; };
layout(std430, set = 0, binding = 1) readonly buffer SegmentsB { vec4 seg_b[]; };

#if defined(SEG2D_MODE_COUNT)
layout(std430, set = 0, binding = 2) buffer Counts { uint counts[]; };
#elif defined(SEG2D_MODE_FILL)
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint counts[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Hits { Hit2DRecord hits[]; };
#elif defined(SEG2D_MODE_PAIRS)
layout(std430, set = 0, binding = 3) writeonly buffer Kinds { uint kinds[]; }; // binding 2 unused
#else
#error "define one of SEG2D_MODE_COUNT, SEG2D_MODE_FILL, SEG2D_MODE_PAIRS"
#endif


#if defined(SEG2D_MODE_COUNT)
// Count: each invocation holds SEG2D_A_PER_INVOCATION (K) segments of A in
// registers and tests each B segment it reads against all of them, so one
// load of B serves K pairs. Workgroup g covers the A indices
// a_begin + g * 64 K + k * 64 + local id, k < K (consecutive invocations read
// and write consecutive elements). Loops over k have a constant trip count
// and are unrolled.
//
// Two passes over B, each one loop iteration per B element (the host keeps
// two passes below llvmpipe's loop-iteration cap, pair_tiling.hpp):
//  1. every pair, branch-free: the lines-meet case (d != 0), and a flag per
//     A segment that saw a pair with d == 0;
//  2. only invocations with a flag (none on general-position input): the
//     d == 0 pairs of flagged segments, branch-free (seg2d_parallel_meet).
// Branches inside the pass would cost every pair: llvmpipe evaluates both
// sides of a divergent branch under a mask (BENCHMARKS.md). The differences
// r, s, qp and the products rr, ss are the operations seg2d_meets performs,
// so the counts equal the C++ reference's.
#ifndef SEG2D_A_PER_INVOCATION
#define SEG2D_A_PER_INVOCATION 16
#endif
const uint K = SEG2D_A_PER_INVOCATION;

void main()
{
    uint a_end = pair_a_end();
    uint b_end = pair_b_end();
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;
    uint first = pc.a_begin + gl_WorkGroupID.x * (SEG2D_WORKGROUP_SIZE * K) + gl_LocalInvocationID.x;

    vec2 p0[K];
    vec2 r[K];
    uint j_min[K]; // first local B index of a wanted pair (self queries: b > a)
    uint n[K];
    bool parallel_seen[K];
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEG2D_WORKGROUP_SIZE;
        // Elements past the end are NaN: they meet nothing and see no d == 0.
        vec4 a = vec4(uintBitsToFloat(0x7fc00000u));
        if (i < a_end) {
            a = seg_a[i];
        }
        p0[k] = a.xy;
        precise vec2 d = a.zw - a.xy;
        r[k] = d;
        uint a_global = pc.a_first + i;
        j_min[k] = (self && a_global >= pc.b_first) ? a_global - pc.b_first + 1u : 0u;
        n[k] = 0u;
        parallel_seen[k] = false;
    }

    for (uint j = 0u; j < b_end; ++j) {
        vec4 b = seg_b[j];
        precise vec2 s = b.zw - b.xy;
        [[unroll]] for (uint k = 0u; k < K; ++k) {
            precise vec2 qp = b.xy - p0[k];
            bool wanted = j >= j_min[k];
            n[k] += (wanted && seg2d_lines_meet_inside(r[k], s, qp, a_ray)) ? 1u : 0u;
            parallel_seen[k] = parallel_seen[k] || (wanted && seg2d_cross(r[k], s) == 0.0f);
        }
    }

    bool any_parallel = false;
    precise float rr[K];
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        any_parallel = any_parallel || parallel_seen[k];
        rr[k] = seg2d_dot(r[k], r[k]);
    }
    for (uint j = 0u; any_parallel && j < b_end; ++j) {
        vec4 b = seg_b[j];
        precise vec2 s = b.zw - b.xy;
        precise float ss = seg2d_dot(s, s);
        [[unroll]] for (uint k = 0u; k < K; ++k) {
            precise vec2 qp = b.xy - p0[k];
            bool parallel = parallel_seen[k] && j >= j_min[k] && seg2d_cross(r[k], s) == 0.0f;
            n[k] += (parallel && seg2d_parallel_meet(p0[k], r[k], rr[k], b.zw, s, ss, qp, a_ray)) ? 1u : 0u;
        }
    }

    bool accumulate = (pc.flags & PAIR_FLAG_ACCUMULATE) != 0u;
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEG2D_WORKGROUP_SIZE;
        if (i < a_end) {
            counts[i] = (accumulate ? counts[i] : 0u) + n[k];
        }
    }
}
#else
void main()
{
    uint i = pc.a_begin + gl_GlobalInvocationID.x;
    bool in_range = i < pair_a_end();
    uint b_end = pair_b_end();
    vec4 a = in_range ? seg_a[i] : vec4(0.0f);
    uint a_global = pc.a_first + i;
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;

#if defined(SEG2D_MODE_FILL)
    uint out_index = in_range ? counts[i] - pc.out_base : 0u;
#endif

    // One loop iteration per pair: the host keeps b_count below the
    // loop-iteration cap of Mesa's llvmpipe (pair_tiling.hpp).
    for (uint j = 0u; in_range && j < b_end; ++j) {
        vec4 b = seg_b[j];
        bool wanted = !(self && pc.b_first + j <= a_global);
        Hit2DRecord h = seg2d_intersect(a.xy, a.zw, b.xy, b.zw, a_ray);
#if defined(SEG2D_MODE_PAIRS)
        kinds[i * pc.out_base + ((pc.flags & PAIR_FLAG_GLOBAL_COLUMNS) != 0u ? pc.b_first : 0u) + j] = h.kind;
#else
        if (wanted && seg2d_is_hit(h.kind)) {
            h.a = a_global;
            h.b = pc.b_first + j;
            if (out_index < pc.out_capacity) {
                hits[out_index] = h;
            }
            ++out_index;
        }
#endif
    }
}
#endif
