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


void main()
{
    uint i = pc.a_begin + gl_GlobalInvocationID.x;
    bool in_range = i < pair_a_end();
    uint b_end = pair_b_end();
    vec4 a = in_range ? seg_a[i] : vec4(0.0f);
    uint a_global = pc.a_first + i;
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;

#if defined(SEG2D_MODE_COUNT)
    uint n = 0u;
#elif defined(SEG2D_MODE_FILL)
    uint out_index = in_range ? counts[i] - pc.out_base : 0u;
#endif

    // One loop iteration per pair: the host keeps b_count below the
    // loop-iteration cap of Mesa's llvmpipe (pair_tiling.hpp).
    for (uint j = 0u; in_range && j < b_end; ++j) {
        vec4 b = seg_b[j];
        bool wanted = !(self && pc.b_first + j <= a_global);
#if defined(SEG2D_MODE_COUNT)
        n += (wanted && seg2d_meets(a.xy, a.zw, b.xy, b.zw, a_ray)) ? 1u : 0u;
#else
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
#endif
    }

#if defined(SEG2D_MODE_COUNT)
    if (in_range) {
        bool accumulate = (pc.flags & PAIR_FLAG_ACCUMULATE) != 0u;
        counts[i] = (accumulate ? counts[i] : 0u) + n;
    }
#endif
}
