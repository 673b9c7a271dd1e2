// vkisect: the BVH over triangles, its node layout and constants. Same
// GLSL/C++ subset and double compilation as seg2d_types.glsl;
// host/src/bvh_build.hpp builds it and checks the layout with static_assert.
//
// A binary BVH stored depth first: node 0 is the root; an inner node's two
// children are adjacent (child_first, child_first + 1); a leaf holds
// `count` (1 to BVH_MAX_LEAF) consecutive triangle slots from `first`. The
// scene stores its triangles in slot order and, per slot, the triangle's
// index in the caller's array, which every result reports.
//
// Boxes are conservative: a triangle's box is its exact bounds (min and max
// round nothing) widened by BVH_TRIANGLE_PAD_EXTENT of its largest extent
// and BVH_TRIANGLE_PAD_MAGNITUDE of its largest coordinate magnitude, so
// that a point the float formula places on the triangle (where its
// products round, slightly off the exact triangle) lies in the box; an
// inner node's box is the exact union of its children's.

#ifndef VKISECT_BVH_TYPES_GLSL
#define VKISECT_BVH_TYPES_GLSL

// std430, 32 bytes: vec3 aligns to 16, the uint fills its fourth word.
struct BvhNode {
    vec3 lo;
    uint first; // leaf: first triangle slot; inner node: index of the first child
    vec3 hi;
    uint count; // leaf: triangles (1 to BVH_MAX_LEAF); inner node: 0
};

const uint BVH_MAX_LEAF = 2u; // 2 measured fastest on lavapipe (BENCHMARKS.md: 2, 4 and 8)
// Traversal stack entries. The builder keeps every leaf at depth
// BVH_MAX_DEPTH or less, and the traversal pushes at most one node per
// level, so the stack never overflows.
const uint BVH_STACK_SIZE = 64u;
const uint BVH_MAX_DEPTH = 60u;

const float BVH_TRIANGLE_PAD_EXTENT = 0.0078125f;       // 2^-7
const float BVH_TRIANGLE_PAD_MAGNITUDE = 9.5367432e-7f; // 2^-20
// The slab test's own rounding (Ize 2013, "Robust BVH Ray Traversal"): each
// t carries at most gamma(3) = 3u / (1 - 3u) relative error, u = 2^-24; far
// values are scaled up and near values down by 2^-20 > 2 gamma(3) before
// they are compared. The node boxes are also widened at the query by
// BVH_SEGMENT_PAD_MAGNITUDE of the segment's largest coordinate magnitude,
// for the rounding of (box - P0).
const float BVH_T_SLACK = 9.5367432e-7f;              // 2^-20
const float BVH_SEGMENT_PAD_MAGNITUDE = 9.5367432e-7f; // 2^-20
const float BVH_FAR = 3.40282347e38f; // a ray's end: the largest float

// Marks a segment the device did not finish within its loop-iteration
// budget (counts, any flags, a closest record's kind): the host finishes it.
const uint BVH_UNFINISHED = 0xffffffffu;

// Push constants of the BVH traversal kernels (std430, 32 bytes). The
// segments processed end at seg_count or where the count in binding 6 ends
// (the record API's ElementCount), whichever comes first.
struct BvhDispatch {
    uint seg_first;        // global index of segment 0 of the bound segment range
    uint seg_count;        // segments bound
    uint flags;            // PAIR_FLAG_A_RAYS
    uint node_count;       // 0: an empty scene (nothing is read)
    uint step_budget;      // traversal steps per segment before it is left BVH_UNFINISHED
    uint out_base;         // fill: subtracted from each offset (hits of earlier sub-ranges)
    uint out_capacity;     // fill: records the hit binding holds
    uint reserved;
};

// Push constants of the refit kernels (shaders/bvh_refit.comp; std430, 32 bytes).
struct BvhRefitDispatch {
    uint first;          // gather: first slot; level: first entry of the level list
    uint count;          // slots or nodes of this dispatch
    uint vertex_stride;  // gather: floats from one vertex position to the next
    uint vertex_count;   // gather: vertices in the vertex buffer (an index at or past it gives NaN)
    uint in_order;       // gather: 1 writes triangle t at position t (a device build's input), 0 in slot order
    uint reserved1;
    uint reserved2;
    uint reserved3;
};

#endif
