#version 450
// vkisect: 2D segment x segment kernels. One source, four variants chosen at
// build time with -D (see host/CMakeLists.txt):
//   SEG2D_MODE_COUNT  counts[i]  = hits of A element i (plus counts[i] with PAIR_FLAG_ACCUMULATE)
//   SEG2D_MODE_FILL   hits[counts[i] - out_base + k].b = B index of the k-th hit of A element i, in B order
//   SEG2D_MODE_FINISH the whole record of each hit stored by fill (common/hit_finish.glsl); with
//                     PAIR_FLAG_OWNER_IN_RECORD each record's A index is read from it, not searched for;
//                     with SEG2D_FINISH_SETTLED only the records one branch-free computation settles
//                     (seg2d_intersect_settled), the rest left kind SEG2D_KIND_UNSETTLED, which the host
//                     gathers for a second dispatch of the whole finish (llvmpipe pays for the exact
//                     stage's branch in every record, taken or not); this variant stores only each
//                     record's kind, t, u, x and y: a settled record is a point (its end is its start),
//                     whose end the host copies, and its a and b are the host's (dispatched with
//                     PAIR_FLAG_OWNER_IN_RECORD; llvmpipe stores each field of each lane on its own)
//   SEG2D_MODE_PAIRS  kinds[i * out_base + j (+ b_first)] = kind of pair (i, j), every pair of the tile
//   SEG2D_MODE_CLOSEST closest[i] = the hit of A element i with the smallest t, ties to the smaller
//                     B index (kind disjoint if none); with PAIR_FLAG_ACCUMULATE the existing record
//                     (from earlier B tiles) competes; with PAIR_FLAG_SELF B is A and the pair (i, i)
//                     is skipped (every other pair is tested: the host binds the whole of B)
// Bindings and push constants follow the pair-kernel convention of
// host/src/pair_gpu.hpp; indices i, j are local to the bound ranges and
// PairDispatch gives their global origins. Count and fill hold several A
// elements per invocation (below); finish steps through the stored hits;
// pairs and closest run one invocation per A element.
// B is read straight from its buffer: every invocation reads the same
// element at once (staging B through shared memory measured slower on
// lavapipe, BENCHMARKS.md).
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
#elif defined(SEG2D_MODE_FINISH)
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint counts[]; };
layout(std430, set = 0, binding = 3) buffer Hits { Hit2DRecord hits[]; };
layout(std430, set = 0, binding = 6) readonly buffer Counter { HitCounter counter; };
#include "common/hit_finish.glsl"
#elif defined(SEG2D_MODE_PAIRS)
layout(std430, set = 0, binding = 3) writeonly buffer Kinds { uint kinds[]; }; // binding 2 unused
#elif defined(SEG2D_MODE_CLOSEST)
layout(std430, set = 0, binding = 2) buffer Closest { Hit2DRecord closest[]; };
#else
#error "define one of SEG2D_MODE_COUNT, SEG2D_MODE_FILL, SEG2D_MODE_FINISH, SEG2D_MODE_PAIRS, SEG2D_MODE_CLOSEST"
#endif


#if defined(SEG2D_MODE_COUNT) || defined(SEG2D_MODE_FILL)
// Count and fill: each invocation holds SEG2D_A_PER_INVOCATION (K) segments
// of A in registers and tests each B segment it reads against all of them,
// so one load of B serves K pairs. Workgroup g covers the A indices
// a_begin + g * 64 K + k * 64 + local id, k < K (consecutive invocations read
// and write consecutive elements); count's workgroup row y covers its share
// of B (pair_b_row_range), fill's the whole. Loops over k have a constant
// trip count and are unrolled, but for pass 2's.
//
// Passes over B, one loop iteration per B element (the host keeps 1 + K of
// them below llvmpipe's loop-iteration cap: pair_tiling.hpp,
// PairKernel::b_iterations):
//  1. every pair, without branches in the test: the pairs that certainly
//     meet (seg2d_crossing_meets: float precision, the lines meet with
//     d != 0; exact precision, the filter certifies a crossing) are counted,
//     or their B index stored in B order; segments that saw an undecided pair
//     of the query (seg2d_crossing_undecided: d == 0, or within the exact
//     filter's bound) are flagged (in a self query, a segment against itself
//     is not one);
//  2. each flagged segment in turn (none on general-position input): count
//     adds its undecided pairs' hits (seg2d_undecided_meets: the exact stage
//     in exact precision); fill stores its whole list again, those hits
//     included, over what pass 1 stored.
// Branches with work inside the pass would cost every pair: llvmpipe
// evaluates a divergent branch under a mask (BENCHMARKS.md). The values
// tested are the operations seg2d_meets performs, so the counts and the hits
// equal the C++ reference's.
#ifndef SEG2D_A_PER_INVOCATION
#define SEG2D_A_PER_INVOCATION 16
#endif
#if SEG2D_A_PER_INVOCATION > 32
#error "pass 2 flags the K segments in the bits of one uint: K <= 32"
#endif
const uint K = SEG2D_A_PER_INVOCATION;

// Pass 1 over B for the K segments: every pair without branches in the
// test. WANTED(k, j) says whether pair (k, j) is one of the query's.
#if defined(SEG2D_MODE_COUNT)
#define SEG2D_RECORD_MEETING(k, j, meets) n[k] += (meets) ? 1u : 0u
#else
// Stores B index b at out_index and advances it; an index at or past the
// capacity is counted, not stored.
void store_hit_index(inout uint out_index, uint b)
{
    if (out_index < pc.out_capacity) {
        hits[out_index].b = b;
    }
    ++out_index;
}
#define SEG2D_RECORD_MEETING(k, j, meets) \
    if (meets) {                          \
        store_hit_index(out_index[k], pc.b_first + (j)); \
    }
#endif
#define SEG2D_FIRST_PASS(LOOP_CONDITION, WANTED)                                    \
    for (uint j = b_begin; (LOOP_CONDITION) && j < b_end; ++j) {                    \
        vec4 b = seg_b[j];                                                          \
        precise vec2 s = b.zw - b.xy;                                               \
        [[unroll]] for (uint k = 0u; k < K; ++k) {                                  \
            precise vec2 qp = b.xy - seg[k].xy;                                     \
            Seg2DCrossing c = seg2d_crossing(r[k], s, qp);                                       \
            SEG2D_RECORD_MEETING(k, j, (WANTED) && seg2d_crossing_meets(c, a_ray, SEG2D_EXACT)); \
            undecided_seen[k] = undecided_seen[k] || ((WANTED) && seg2d_crossing_undecided(c, a_ray, SEG2D_EXACT)); \
        }                                                                           \
    }

void main()
{
    uint a_end = pair_a_end();
#if defined(SEG2D_MODE_COUNT)
    PairBRange b_range = pair_b_row_range();
    uint b_begin = b_range.begin;
    uint b_end = b_range.end;
#else
    uint b_begin = 0u;
    uint b_end = pair_b_end();
#endif
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;
    uint first = pc.a_begin + gl_WorkGroupID.x * (SEG2D_WORKGROUP_SIZE * K) + gl_LocalInvocationID.x;

    vec4 seg[K]; // (p0, p1)
    vec2 r[K];
    float rr[K];
    uint j_min[K]; // first local B index of a wanted pair (self queries: b > a)
    bool undecided_seen[K];
#if defined(SEG2D_MODE_COUNT)
    uint n[K];
#else
    uint out_start[K]; // where the segment's hits of this dispatch begin in `hits`
    uint out_index[K];
#endif
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEG2D_WORKGROUP_SIZE;
        // Elements past the end are NaN: no pair of theirs certainly meets,
        // pass 2 skips them, and their results are never written, whatever a
        // device makes of NaN.
        vec4 a = vec4(uintBitsToFloat(0x7fc00000u));
        if (i < a_end) {
            a = seg_a[i];
        }
        seg[k] = a;
        precise vec2 d = a.zw - a.xy;
        r[k] = d;
        rr[k] = seg2d_dot(d, d);
        uint a_global = pc.a_first + i;
        j_min[k] = (self && a_global >= pc.b_first) ? a_global - pc.b_first + 1u : 0u;
        undecided_seen[k] = false;
#if defined(SEG2D_MODE_COUNT)
        n[k] = 0u;
#else
        // Past the end: at the capacity, so that nothing is ever stored.
        out_start[k] = i < a_end ? counts[i] - pc.out_base : pc.out_capacity;
        out_index[k] = out_start[k];
#endif
    }

    // Self queries test only the pairs b > a (WANTED); other dispatches
    // need no such test. Both loops are written out: the one whose
    // condition is false runs a single masked iteration.
    SEG2D_FIRST_PASS(!self, true)
    SEG2D_FIRST_PASS(self, j >= j_min[k])

    // Pass 2: the flagged segments one at a time, in a loop that is not
    // unrolled, so that the exact stage (seg2d_undecided_meets) is written
    // out once: up to K passes over B, one iteration per B element
    // (PairKernel::b_iterations). Unrolled over the K segments, the kernel
    // held K copies of it, and lavapipe took 0.4 s to create its pipeline in
    // every process (BENCHMARKS.md, "Pipeline creation"). A segment's values
    // move between the pass's arrays and scalars with unrolled selects:
    // indexing the arrays with a variable would move them from registers to
    // memory.
    uint flagged = 0u;
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        // Not the elements past the end (NaN: exact precision finds their
        // every pair undecided, and pass 2 would test them for nothing).
        bool in_range = first + k * SEG2D_WORKGROUP_SIZE < a_end;
        flagged |= (undecided_seen[k] && in_range) ? (1u << k) : 0u;
    }
    [[dont_unroll]] for (uint k = 0u; flagged != 0u && k < K; ++k) {
        if ((flagged & (1u << k)) == 0u) {
            continue;
        }
        vec4 a = vec4(0.0f);
        vec2 r_k = vec2(0.0f);
        float rr_k = 0.0f;
        uint j_min_k = 0u;
#if defined(SEG2D_MODE_COUNT)
        uint n_k = 0u;
#else
        // The segment's whole list again, over what pass 1 stored.
        uint out_k = 0u;
#endif
        [[unroll]] for (uint m = 0u; m < K; ++m) {
            a = m == k ? seg[m] : a;
            r_k = m == k ? r[m] : r_k;
            rr_k = m == k ? rr[m] : rr_k;
            j_min_k = m == k ? j_min[m] : j_min_k;
#if defined(SEG2D_MODE_COUNT)
            n_k = m == k ? n[m] : n_k;
#else
            out_k = m == k ? out_start[m] : out_k;
#endif
        }
        for (uint j = b_begin; j < b_end; ++j) {
            vec4 b = seg_b[j];
            precise vec2 s = b.zw - b.xy;
            precise float ss = seg2d_dot(s, s);
            precise vec2 qp = b.xy - a.xy;
            bool wanted = j >= j_min_k;
            Seg2DCrossing c = seg2d_crossing(r_k, s, qp);
            bool undecided_hit = wanted && seg2d_crossing_undecided(c, a_ray, SEG2D_EXACT) &&
                                 seg2d_undecided_meets(a.xy, a.zw, r_k, rr_k, b.xy, b.zw, s, ss, qp, a_ray, SEG2D_EXACT);
#if defined(SEG2D_MODE_COUNT)
            n_k += undecided_hit ? 1u : 0u;
#else
            if (undecided_hit || (wanted && seg2d_crossing_meets(c, a_ray, SEG2D_EXACT))) {
                store_hit_index(out_k, pc.b_first + j);
            }
#endif
        }
#if defined(SEG2D_MODE_COUNT)
        [[unroll]] for (uint m = 0u; m < K; ++m) {
            n[m] = m == k ? n_k : n[m];
        }
#endif
    }

#if defined(SEG2D_MODE_COUNT)
    bool accumulate = (pc.flags & PAIR_FLAG_ACCUMULATE) != 0u;
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEG2D_WORKGROUP_SIZE;
        if (i < a_end) {
            // Accumulating (a later B tile, or B spread over workgroup rows):
            // added atomically, since other rows may add at the same time.
            if (accumulate) {
                atomicAdd(counts[i], n[k]);
            } else {
                counts[i] = n[k];
            }
        }
    }
#endif
}
#elif defined(SEG2D_MODE_FINISH)
void main()
{
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    uint end = hit_range_end();
    uint stride = gl_NumWorkGroups.x * SEG2D_WORKGROUP_SIZE;
    for (uint index = hit_range_begin() + gl_GlobalInvocationID.x; index < end; index += stride) {
        uint i;
        if ((pc.flags & PAIR_FLAG_OWNER_IN_RECORD) != 0u) {
            i = hits[index].a - pc.a_first;
        } else {
            i = hit_owner(index);
        }
        uint j = hits[index].b - pc.b_first;
        vec4 a = seg_a[i];
        vec4 b = seg_b[j];
#if defined(SEG2D_FINISH_SETTLED)
        Seg2DSettled settled = seg2d_intersect_settled(a.xy, a.zw, b.xy, b.zw, a_ray, SEG2D_EXACT);
        hits[index].kind = settled.settled ? settled.h.kind : SEG2D_KIND_UNSETTLED;
        hits[index].t = settled.h.t;
        hits[index].u = settled.h.u;
        hits[index].x = settled.h.x;
        hits[index].y = settled.h.y;
#else
        Hit2DRecord h = seg2d_intersect(a.xy, a.zw, b.xy, b.zw, a_ray, SEG2D_EXACT);
        h.a = pc.a_first + i;
        h.b = pc.b_first + j;
        hits[index] = h;
#endif
    }
}
#elif defined(SEG2D_MODE_CLOSEST)
void main()
{
    uint i = pc.a_begin + gl_GlobalInvocationID.x;
    if (i >= pair_a_end()) {
        return;
    }
    uint b_end = pair_b_end();
    vec4 a = seg_a[i];
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;
    uint a_global = pc.a_first + i;
    Hit2DRecord best;
    if ((pc.flags & PAIR_FLAG_ACCUMULATE) != 0u) {
        best = closest[i];
    } else {
        best.a = a_global;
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
    }
    // One loop iteration per pair: the host keeps b_count below the
    // loop-iteration cap of Mesa's llvmpipe (pair_tiling.hpp). The full
    // record only for the pairs that meet.
    for (uint j = 0u; j < b_end; ++j) {
        vec4 b = seg_b[j];
        uint b_global = pc.b_first + j;
        if ((!self || b_global != a_global) && seg2d_meets(a.xy, a.zw, b.xy, b.zw, a_ray, SEG2D_EXACT)) {
            Hit2DRecord h = seg2d_intersect(a.xy, a.zw, b.xy, b.zw, a_ray, SEG2D_EXACT);
            h.a = a_global;
            h.b = b_global;
            if (seg2d_is_closer(h, best)) {
                best = h;
            }
        }
    }
    closest[i] = best;
}
#else
void main()
{
    uint i = pc.a_begin + gl_GlobalInvocationID.x;
    bool in_range = i < pair_a_end();
    uint b_end = pair_b_end();
    vec4 a = in_range ? seg_a[i] : vec4(0.0f);
    bool a_ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;

    // Pairs: one invocation per A element. One loop iteration per pair: the host keeps b_count below the
    // loop-iteration cap of Mesa's llvmpipe (pair_tiling.hpp).
    for (uint j = 0u; in_range && j < b_end; ++j) {
        vec4 b = seg_b[j];
        Hit2DRecord h = seg2d_intersect(a.xy, a.zw, b.xy, b.zw, a_ray, SEG2D_EXACT);
        kinds[i * pc.out_base + ((pc.flags & PAIR_FLAG_GLOBAL_COLUMNS) != 0u ? pc.b_first : 0u) + j] = h.kind;
    }
}
#endif
