#version 450
// vkisect: 2D segment / ray x segment queries through the BVH of B (the 2D
// broad phase), one invocation per A element, traversed in the plane z = 0
// by the 3D traversal (shaders/common/bvh_traverse.glsl; the boxes are
// bvh_segment2d_box). One source, three variants chosen at build time with
// -D (host/CMakeLists.txt):
//   SEG2D_BVH_MODE_CLOSEST  closest[i] = the hit of A element i with the smallest t, ties to the
//                           smaller B index (kind disjoint if none); the interval shrinks to the best t
//   SEG2D_BVH_MODE_COUNT    flags[i] = hits of A element i
//   SEG2D_BVH_MODE_FILL     the hits of A element i at offsets[i] - out_base .. offsets[i + 1] - out_base,
//                           in traversal order (the host orders them by B index)
// With PAIR_FLAG_SELF, B is A itself: count and fill take the pairs i < j
// (each once, at i), closest every j != i. An element whose traversal needs
// more than pc.step_budget node steps gets BVH_UNFINISHED instead (count;
// closest: as its kind) and the host finishes it (host/src/bvh_gpu.hpp).
// Every candidate pair is decided by seg2d_meets and seg2d_intersect, the
// all-pairs kernels' formula, so the results are theirs, record for record.
//
// Bindings (host/src/bvh_gpu.hpp): 0 A elements (x0, y0, x1, y1), 1 B in
// slot order (x0, y0, x1, y1), 2 per-element results (fill: the offsets,
// one more than the elements bound), 3 hit records (fill), 4 the BVH nodes,
// 5 each slot's B index, 6 the number of A elements of the query.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require

#include "common/seg2d.glsl"
#include "common/bvh_types.glsl"

layout(local_size_x = 64) in;
layout(push_constant) uniform PushConstants { BvhDispatch pc; };

layout(std430, set = 0, binding = 0) readonly buffer SegmentsA { vec4 seg_a[]; };
// B in slot order (binding 1), the nodes (4) and the slots' B indices (5):
// texel buffers, or storage buffers in the storage twins
// (common/seg2d_slot_reads.glsl, common/bvh_node_reads.glsl).
#define SEG2D_SLOT_INDEX_BINDING 5
#include "common/seg2d_slot_reads.glsl"
#if defined(SEG2D_BVH_MODE_CLOSEST)
layout(std430, set = 0, binding = 2) writeonly buffer Closest { Hit2DRecord closest[]; };
#elif defined(SEG2D_BVH_MODE_COUNT)
layout(std430, set = 0, binding = 2) writeonly buffer Flags { uint flags[]; };
#elif defined(SEG2D_BVH_MODE_FILL)
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint offsets[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Hits { Hit2DRecord hits[]; };
#else
#error "define one of SEG2D_BVH_MODE_CLOSEST, _COUNT, _FILL"
#endif
#include "common/bvh_node_reads.glsl"
layout(std430, set = 0, binding = 6) readonly buffer ElementTotal { uint element_total; };

// The A element being traversed, and the mode's state (bvh_visit updates it).
vec2 g_p0;
vec2 g_p1;
bool g_ray;
bool g_self;
uint g_a; // global A index
#if defined(SEG2D_BVH_MODE_CLOSEST)
uint g_best_slot; // NO_SLOT if none
uint g_best_b;
float g_best_t;
#elif defined(SEG2D_BVH_MODE_COUNT)
uint g_hits;
#else
uint g_out;     // next record to write
uint g_out_end; // end of this element's records
#endif
const uint NO_SLOT = 0xffffffffu;

float bvh_end()
{
#if defined(SEG2D_BVH_MODE_CLOSEST)
    return g_best_slot != NO_SLOT ? seg2d_closest_end(g_best_t, SEG2D_EXACT) : BVH_FAR;
#else
    return BVH_FAR;
#endif
}

// Whether pair (g_a, b) is one of the query's (Seg2DPairFilter in
// host/src/bvh_traversal.hpp).
bool wanted(uint b)
{
#if defined(SEG2D_BVH_MODE_CLOSEST)
    return !g_self || b != g_a;
#else
    return !g_self || b > g_a;
#endif
}

Hit2DRecord record_of(uint slot)
{
    vec4 b = segment_b(slot);
    Hit2DRecord h = seg2d_intersect(g_p0, g_p1, b.xy, b.zw, g_ray, SEG2D_EXACT);
    h.a = g_a;
    h.b = segment_index(slot);
    return h;
}

bool bvh_visit(uint slot)
{
    uint b_index = segment_index(slot);
    vec4 b = segment_b(slot);
    if (!wanted(b_index) || !seg2d_meets(g_p0, g_p1, b.xy, b.zw, g_ray, SEG2D_EXACT)) {
        return false;
    }
#if defined(SEG2D_BVH_MODE_CLOSEST)
    // seg2d_is_closer on (t, B index).
    float t = record_of(slot).t;
    if (g_best_slot == NO_SLOT || t < g_best_t || (t == g_best_t && b_index < g_best_b)) {
        g_best_slot = slot;
        g_best_b = b_index;
        g_best_t = t;
    }
    return false;
#elif defined(SEG2D_BVH_MODE_COUNT)
    ++g_hits;
    return false;
#else
    // The count pass saw the same pairs: g_out never passes g_out_end
    // (checked anyway, and against the binding's capacity).
    if (g_out < g_out_end && g_out < pc.out_capacity) {
        hits[g_out] = record_of(slot);
    }
    ++g_out;
    return g_out >= g_out_end;
#endif
}

#define BVH_UNROLL [[unroll]]
#include "common/bvh_traverse.glsl"

void main()
{
    uint i = gl_GlobalInvocationID.x;
    uint a_end = min(pc.seg_count, element_total > pc.seg_first ? element_total - pc.seg_first : 0u);
    if (i >= a_end) {
        return;
    }
    vec4 a = seg_a[i];
    g_p0 = a.xy;
    g_p1 = a.zw;
    g_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    g_self = (pc.flags & PAIR_FLAG_SELF) != 0u;
    g_a = pc.seg_first + i;
    vec3 p0 = vec3(g_p0, 0.0f);
    vec3 p1 = vec3(g_p1, 0.0f);
#if defined(SEG2D_BVH_MODE_CLOSEST)
    g_best_slot = NO_SLOT;
    bool finished = bvh_traverse(p0, p1, g_ray, pc.node_count, pc.step_budget);
    Hit2DRecord best;
    best.a = g_a;
    best.b = 0u;
    best.kind = SEG2D_KIND_DISJOINT;
    best.t = 0.0f;
    best.u = 0.0f;
    best.x = 0.0f;
    best.y = 0.0f;
    best.t_end = 0.0f;
    best.u_end = 0.0f;
    best.x_end = 0.0f;
    best.y_end = 0.0f;
    if (!finished) {
        best.kind = BVH_UNFINISHED;
    } else if (g_best_slot != NO_SLOT) {
        best = record_of(g_best_slot);
    }
    closest[i] = best;
#elif defined(SEG2D_BVH_MODE_COUNT)
    g_hits = 0u;
    bool finished = bvh_traverse(p0, p1, g_ray, pc.node_count, pc.step_budget);
    flags[i] = finished ? g_hits : BVH_UNFINISHED;
#else
    g_out = offsets[i] - pc.out_base;
    g_out_end = offsets[i + 1u] - pc.out_base;
    if (g_out < g_out_end) {
        bvh_traverse(p0, p1, g_ray, pc.node_count, pc.step_budget);
    }
#endif
}
