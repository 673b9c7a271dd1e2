#version 450
// vkisect: 3D segment x triangle kernels. One source, five variants chosen at
// build time with -D (see host/CMakeLists.txt):
//   SEGTRI_MODE_COUNT    counts[i] = hits of segment i (plus counts[i] with PAIR_FLAG_ACCUMULATE)
//   SEGTRI_MODE_FILL     hits[counts[i] - out_base + k] = k-th hit of segment i, in triangle order
//   SEGTRI_MODE_PAIRS    kinds[i * out_base + j (+ b_first)] = kind of pair (i, j), every pair of the tile
//   SEGTRI_MODE_CLOSEST  closest[i] = hit of segment i with the smallest r, ties to the smaller
//                        triangle index (kind disjoint if none); with PAIR_FLAG_ACCUMULATE the
//                        existing record (from earlier, smaller triangle indices) competes
//   SEGTRI_MODE_ANY      any[i] = 1 if segment i hits a triangle, else 0 (stops at the first hit;
//                        with PAIR_FLAG_ACCUMULATE a segment already at 1 is skipped)
// Bindings and push constants follow the pair-kernel convention of
// host/src/pair_gpu.hpp (A = segments, B = triangles); indices i, j are local
// to the bound ranges and PairDispatch gives their global origins. One
// invocation per segment, looping over the triangle range.
#extension GL_GOOGLE_include_directive : require

#include "common/pair_kernel.glsl"
#include "common/segtri.glsl"

#ifndef SEGTRI_WORKGROUP_SIZE
#define SEGTRI_WORKGROUP_SIZE 64
#endif

layout(local_size_x = SEGTRI_WORKGROUP_SIZE) in;

// Tightly packed floats: segments (x0, y0, z0, x1, y1, z1), triangles
// (x0, y0, z0, x1, y1, z1, x2, y2, z2), as vkisect::Segment3D and Triangle3D.
layout(std430, set = 0, binding = 0) readonly buffer Segments { float seg_data[]; };
layout(std430, set = 0, binding = 1) readonly buffer Triangles { float tri_data[]; };

#if defined(SEGTRI_MODE_COUNT)
layout(std430, set = 0, binding = 2) buffer Counts { uint counts[]; };
#elif defined(SEGTRI_MODE_FILL)
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint counts[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Hits { SegTriRecord hits[]; };
#elif defined(SEGTRI_MODE_PAIRS)
layout(std430, set = 0, binding = 3) writeonly buffer Kinds { uint kinds[]; }; // binding 2 unused
#elif defined(SEGTRI_MODE_CLOSEST)
layout(std430, set = 0, binding = 2) buffer Closest { SegTriRecord closest[]; };
#elif defined(SEGTRI_MODE_ANY)
layout(std430, set = 0, binding = 2) buffer AnyHit { uint any_hit[]; };
#else
#error "define one of SEGTRI_MODE_COUNT, _FILL, _PAIRS, _CLOSEST, _ANY"
#endif


vec3 tri_vertex(uint j, uint k)
{
    uint o = 9u * j + 3u * k;
    return vec3(tri_data[o], tri_data[o + 1u], tri_data[o + 2u]);
}

void main()
{
    uint i = pc.a_begin + gl_GlobalInvocationID.x;
    if (i >= pair_a_end()) {
        return;
    }
    vec3 p0 = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
    vec3 p1 = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
    bool ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool accumulate = (pc.flags & PAIR_FLAG_ACCUMULATE) != 0u;

#if defined(SEGTRI_MODE_COUNT)
    uint n = 0u;
#elif defined(SEGTRI_MODE_FILL)
    uint out_index = counts[i] - pc.out_base;
#elif defined(SEGTRI_MODE_CLOSEST)
    // (An if, not ?:, which this glslang compiles to an invalid OpStore between the block and function struct types.)
    SegTriRecord best = segtri_no_hit(SEGTRI_KIND_DISJOINT);
    if (accumulate) {
        best = closest[i];
    }
#elif defined(SEGTRI_MODE_ANY)
    bool found = accumulate && any_hit[i] != 0u;
#endif

    // One loop iteration per pair: the host keeps b_count below the
    // loop-iteration cap of Mesa's llvmpipe (pair_tiling.hpp).
    uint b_end = pair_b_end();
    for (uint j = 0u; j < b_end; ++j) {
#if defined(SEGTRI_MODE_ANY)
        if (found) {
            break;
        }
#endif
        SegTriRecord h = segtri_intersect(p0, p1, tri_vertex(j, 0u), tri_vertex(j, 1u), tri_vertex(j, 2u), ray);
#if defined(SEGTRI_MODE_COUNT)
        n += segtri_is_hit(h.kind) ? 1u : 0u;
#elif defined(SEGTRI_MODE_PAIRS)
        kinds[i * pc.out_base + ((pc.flags & PAIR_FLAG_GLOBAL_COLUMNS) != 0u ? pc.b_first : 0u) + j] = h.kind;
#elif defined(SEGTRI_MODE_FILL)
        if (segtri_is_hit(h.kind)) {
            h.seg = pc.a_first + i;
            h.tri = pc.b_first + j;
            if (out_index < pc.out_capacity) {
                hits[out_index] = h;
            }
            ++out_index;
        }
#elif defined(SEGTRI_MODE_CLOSEST)
        if (segtri_is_closer(h, best)) {
            h.seg = pc.a_first + i;
            h.tri = pc.b_first + j;
            best = h;
        }
#elif defined(SEGTRI_MODE_ANY)
        found = segtri_is_hit(h.kind);
#endif
    }

#if defined(SEGTRI_MODE_COUNT)
    counts[i] = (accumulate ? counts[i] : 0u) + n;
#elif defined(SEGTRI_MODE_CLOSEST)
    closest[i] = best;
#elif defined(SEGTRI_MODE_ANY)
    any_hit[i] = found ? 1u : 0u;
#endif
}
