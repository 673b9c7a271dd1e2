// vkisect: 3D segment x triangle record layouts and constants. Same GLSL/C++
// subset and double compilation as seg2d_types.glsl; host/src/shared_types.hpp
// checks the layouts against the public types with static_assert.

#ifndef VKISECT_SEGTRI_TYPES_GLSL
#define VKISECT_SEGTRI_TYPES_GLSL

#include "pair_dispatch.glsl"

// Pair kinds. The numeric values are part of the public ABI
// (vkisect::SegTriKind). Every value >= SEGTRI_KIND_FIRST_HIT is a hit.
const uint SEGTRI_KIND_DISJOINT = 0u;       // no common point
const uint SEGTRI_KIND_PARALLEL = 1u;       // parallel to the plane, off it
const uint SEGTRI_KIND_COPLANAR_APART = 2u; // in the plane, no common point
const uint SEGTRI_KIND_INSIDE = 3u;         // 0 < s, 0 < t, s + t < 1
const uint SEGTRI_KIND_EDGE = 4u;           // exactly one of s = 0, t = 0, s + t = 1
const uint SEGTRI_KIND_VERTEX = 5u;         // two of them
const uint SEGTRI_KIND_COPLANAR = 6u;       // in the plane, a shared part (start and end)
const uint SEGTRI_KIND_DEGENERATE = 7u;     // zero normal; meets the segment or point it collapses to
const uint SEGTRI_KIND_FIRST_HIT = 3u;
// Not a public kind: a pair the GPU kernels leave to the host in exact
// precision (segtri.glsl). It counts as a candidate hit (>= FIRST_HIT).
const uint SEGTRI_KIND_UNDECIDED = 0xfffffffeu;

// SegTriRecord.feature: edges 0 = V0V1 (t = 0), 1 = V1V2 (s + t = 1),
// 2 = V2V0 (s = 0); vertices 0 = V0, 1 = V1, 2 = V2; otherwise none.
const uint SEGTRI_NO_FEATURE = 0xffffffffu;

// One pair's result (std430, 64 bytes). For a coplanar hit (r, s, t, x, y, z)
// is the start of the shared part (smaller r) and the *_end fields its end;
// otherwise the *_end fields repeat the point.
struct SegTriRecord {
    uint seg;
    uint tri;
    uint kind;
    uint feature;
    float r;
    float s;
    float t;
    float x;
    float y;
    float z;
    float r_end;
    float s_end;
    float t_end;
    float x_end;
    float y_end;
    float z_end;
};

#endif
