#version 450
// vkisect: 3D segment x triangle queries through the scene's BVH, one
// invocation per segment. One source, four variants chosen at build time
// with -D (host/CMakeLists.txt):
//   SEGTRI_BVH_MODE_CLOSEST  closest[i] = the hit with the smallest r, ties to the
//                            smaller triangle index (kind disjoint if none); the
//                            interval shrinks to the best r as hits are found
//   SEGTRI_BVH_MODE_ANY      flags[i] = 1 if segment i hits a triangle (stops at the first), else 0
//   SEGTRI_BVH_MODE_COUNT    flags[i] = hits of segment i
//   SEGTRI_BVH_MODE_FILL     the hits of segment i at offsets[i] - out_base .. offsets[i + 1] - out_base,
//                            in traversal order (the host orders them by triangle)
// A segment whose traversal needs more than pc.step_budget node steps gets
// BVH_UNFINISHED instead (count, any; closest: as its kind): Mesa's
// llvmpipe ends every loop of an invocation after 65535 iterations in all
// (host/src/pair_tiling.hpp), and the host finishes such a segment with the
// same traversal in C++. Every candidate pair is decided as the all-pairs
// kernels decide it (the first pass, segtri_intersect where it leaves the
// pair open), and a record is segtri_intersect's (segtri_filtered_hit's
// where the first pass proved the hit: the same record), so the results are
// the all-pairs kernels', record for record.
//
// Bindings: 0 segments (6 floats each, vkisect::Segment3D), 1 the scene's
// triangles in slot order (9 floats each), 2 per-segment results (fill: the
// offsets, one more than the segments bound), 3 hit records (fill), 4 the
// BVH nodes, 5 each slot's triangle index, 6 the number of segments of the
// query (a uint: the host API's UINT32_MAX, or the record API's count).
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require

#include "common/segtri.glsl"
#include "common/bvh_types.glsl"

layout(local_size_x = 64) in;
layout(push_constant) uniform PushConstants { BvhDispatch pc; };

layout(std430, set = 0, binding = 0) readonly buffer Segments { float seg_data[]; };
// The scene's triangles, nodes and triangle indices are texel buffers (the
// host's PairKernel::texel_bindings: llvmpipe fetches a texel for all lanes
// at once, where it loads from a storage buffer lane by lane), or with
// VKISECT_STORAGE_READS (the storage twins, for scenes past the device's
// maxTexelBufferElements) storage buffers; the segments, which may be the
// caller's buffer (Recorder), a storage buffer.
#if defined(VKISECT_STORAGE_READS)
layout(std430, set = 0, binding = 1) readonly buffer Triangles { float tri_data[]; };
#else
layout(set = 0, binding = 1) uniform usamplerBuffer tri_texels; // 9 words per triangle
#endif
#if defined(SEGTRI_BVH_MODE_CLOSEST)
layout(std430, set = 0, binding = 2) writeonly buffer Closest { SegTriRecord closest[]; };
#elif defined(SEGTRI_BVH_MODE_ANY) || defined(SEGTRI_BVH_MODE_COUNT)
layout(std430, set = 0, binding = 2) writeonly buffer Flags { uint flags[]; };
#elif defined(SEGTRI_BVH_MODE_FILL)
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint offsets[]; };
layout(std430, set = 0, binding = 3) writeonly buffer Hits { SegTriRecord hits[]; };
#else
#error "define one of SEGTRI_BVH_MODE_CLOSEST, _ANY, _COUNT, _FILL"
#endif
#include "common/bvh_node_reads.glsl"
#if defined(VKISECT_STORAGE_READS)
layout(std430, set = 0, binding = 5) readonly buffer TriangleIndex { uint triangle_indices[]; };
#else
layout(set = 0, binding = 5) uniform usamplerBuffer triangle_index_texels; // 1 word per slot
#endif
layout(std430, set = 0, binding = 6) readonly buffer SegmentTotal { uint seg_total; };

// The segment being traversed, and the mode's state (bvh_visit updates it).
vec3 g_p0;
vec3 g_p1;
vec3 g_d; // P1 - P0, as segtri_intersect rounds it
bool g_ray;
uint g_seg;
bool g_undecided; // met a pair segtri_intersect left undecided
#if defined(SEGTRI_BVH_MODE_CLOSEST)
uint g_best_slot; // NO_SLOT if none
uint g_best_tri;
float g_best_r;
bool g_best_filtered; // exact precision's first pass proved it (segtri_filtered_hit)
#elif defined(SEGTRI_BVH_MODE_ANY) || defined(SEGTRI_BVH_MODE_COUNT)
uint g_hits;
#else
uint g_out;     // next record to write
uint g_out_end; // end of this segment's records
#endif
const uint NO_SLOT = 0xffffffffu;

vec3 tri_vertex(uint slot, uint k)
{
#if defined(VKISECT_STORAGE_READS)
    uint o = 9u * slot + 3u * k;
    return vec3(tri_data[o], tri_data[o + 1u], tri_data[o + 2u]);
#else
    int o = int(9u * slot + 3u * k);
    return uintBitsToFloat(
        uvec3(texelFetch(tri_texels, o).x, texelFetch(tri_texels, o + 1).x, texelFetch(tri_texels, o + 2).x));
#endif
}

uint triangle_index(uint slot)
{
#if defined(VKISECT_STORAGE_READS)
    return triangle_indices[slot];
#else
    return texelFetch(triangle_index_texels, int(slot)).x;
#endif
}


float bvh_end()
{
#if defined(SEGTRI_BVH_MODE_CLOSEST)
    return g_best_slot != NO_SLOT ? segtri_closest_end(g_best_r, SEGTRI_EXACT) : BVH_FAR;
#else
    return BVH_FAR;
#endif
}

// Whether the segment hits the triangle in `slot`, and its r: as the
// all-pairs kernels decide (shaders/segtri.comp), the branch-free first pass
// (segtri_first_pass) where it decides and segtri_intersect for the pairs it
// leaves undecided, whose kinds agree.
bool hits_slot(uint slot, out float r, out bool filtered)
{
    vec3 v0 = tri_vertex(slot, 0u);
    vec3 v1 = tri_vertex(slot, 1u);
    vec3 v2 = tri_vertex(slot, 2u);
    SegTriFrame f = segtri_frame(v0, v1, v2);
    SegTriFiltered q = segtri_first_pass(f, v0, g_p0, g_p1, g_d, g_ray, SEGTRI_EXACT);
    r = q.r;
    filtered = SEGTRI_EXACT && q.hit;
    if (q.undecided) {
        SegTriRecord h = segtri_intersect_hit(g_p0, g_p1, v0, v1, v2, g_ray, SEGTRI_EXACT);
        r = h.r;
        // Exact precision: a pair the device cannot decide leaves the
        // segment unfinished, for the host.
        g_undecided = g_undecided || segtri_is_undecided(h.kind);
        return segtri_is_hit(h.kind) && !segtri_is_undecided(h.kind);
    }
    return q.hit;
}

// The pair's record; where hits_slot found it `filtered`, from its r (the
// same record, segtri_filtered_hit, for less).
SegTriRecord record_of(uint slot, bool filtered, float r)
{
    vec3 v0 = tri_vertex(slot, 0u);
    vec3 v1 = tri_vertex(slot, 1u);
    vec3 v2 = tri_vertex(slot, 2u);
    SegTriRecord h = filtered ? segtri_filtered_hit(g_p0, g_d, v0, v1, v2, segtri_frame(v0, v1, v2), r)
                              : segtri_intersect_hit(g_p0, g_p1, v0, v1, v2, g_ray, SEGTRI_EXACT);
    h.seg = g_seg;
    h.tri = triangle_index(slot);
    return h;
}

bool bvh_visit(uint slot)
{
    float r;
    bool filtered;
    if (!hits_slot(slot, r, filtered)) {
        return false;
    }
#if defined(SEGTRI_BVH_MODE_CLOSEST)
    // segtri_is_closer_any_order on (r, triangle index).
    uint tri = triangle_index(slot);
    if (g_best_slot == NO_SLOT || r < g_best_r || (r == g_best_r && tri < g_best_tri)) {
        g_best_slot = slot;
        g_best_tri = tri;
        g_best_r = r;
        g_best_filtered = filtered;
    }
    return false;
#elif defined(SEGTRI_BVH_MODE_ANY)
    g_hits = 1u;
    return true;
#elif defined(SEGTRI_BVH_MODE_COUNT)
    ++g_hits;
    return false;
#else
    // The count pass saw the same pairs: g_out never passes g_out_end
    // (checked anyway, and against the binding's capacity).
    if (g_out < g_out_end && g_out < pc.out_capacity) {
        hits[g_out] = record_of(slot, filtered, r);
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
    uint seg_end = min(pc.seg_count, seg_total > pc.seg_first ? seg_total - pc.seg_first : 0u);
    if (i >= seg_end) {
        return;
    }
    g_p0 = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
    g_p1 = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
    precise vec3 d = g_p1 - g_p0;
    g_d = d;
    g_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    g_seg = pc.seg_first + i;
    g_undecided = false;
#if defined(SEGTRI_BVH_MODE_CLOSEST)
    g_best_slot = NO_SLOT;
    bool finished = bvh_traverse(g_p0, g_p1, g_ray, pc.node_count, pc.step_budget);
    // The record of the closest hit, computed once (record_of: the record
    // the all-pairs closest kernel computes).
    SegTriRecord best = segtri_no_hit(SEGTRI_KIND_DISJOINT);
    if (!finished || g_undecided) {
        best.kind = BVH_UNFINISHED;
    } else if (g_best_slot != NO_SLOT) {
        best = record_of(g_best_slot, g_best_filtered, g_best_r);
        // A record the device cannot complete (its s and t need the host's
        // double, segtri_located_hit) leaves the segment to the host too.
        best.kind = segtri_is_undecided(best.kind) ? BVH_UNFINISHED : best.kind;
    }
    closest[i] = best;
#elif defined(SEGTRI_BVH_MODE_ANY) || defined(SEGTRI_BVH_MODE_COUNT)
    g_hits = 0u;
    bool finished = bvh_traverse(g_p0, g_p1, g_ray, pc.node_count, pc.step_budget);
#if defined(SEGTRI_BVH_MODE_ANY)
    // A hit is certain; without one, an undecided pair leaves it to the host.
    finished = finished && (g_hits != 0u || !g_undecided);
#else
    finished = finished && !g_undecided;
#endif
    flags[i] = finished ? g_hits : BVH_UNFINISHED;
#else
    g_out = offsets[i] - pc.out_base;
    g_out_end = offsets[i + 1u] - pc.out_base;
    if (g_out < g_out_end) {
        bvh_traverse(g_p0, g_p1, g_ray, pc.node_count, pc.step_budget);
    }
#endif
}
