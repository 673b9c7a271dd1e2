#version 450
// vkisect: 3D segment x triangle kernels. One source, five variants chosen at
// build time with -D (see host/CMakeLists.txt):
//   SEGTRI_MODE_COUNT    counts[i] = hits of segment i (plus counts[i] with PAIR_FLAG_ACCUMULATE)
//   SEGTRI_MODE_FILL     hits[counts[i] - out_base + k].tri = triangle index of the k-th hit of
//                        segment i, in triangle order
//   SEGTRI_MODE_FINISH   the whole record of each hit stored by fill (common/hit_finish.glsl)
//   SEGTRI_MODE_PAIRS    kinds[i * out_base + j (+ b_first)] = kind of pair (i, j), every pair of the tile
//   SEGTRI_MODE_CLOSEST  closest[i] = hit of segment i with the smallest r, ties to the smaller
//                        triangle index (kind disjoint if none); with PAIR_FLAG_ACCUMULATE the
//                        existing record (from earlier, smaller triangle indices) competes
//   SEGTRI_MODE_ANY      any[i] = 1 if segment i hits a triangle, else 0 (stops at the first hit;
//                        with PAIR_FLAG_ACCUMULATE a segment already at 1 is skipped)
// Bindings and push constants follow the pair-kernel convention of
// host/src/pair_gpu.hpp (A = segments, B = triangles); indices i, j are local
// to the bound ranges and PairDispatch gives their global origins. Count,
// fill, closest and any hold several segments per invocation (below);
// finish steps through the stored hits; pairs runs one invocation per
// segment, looping over the triangle range.
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_control_flow_attributes : require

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
#elif defined(SEGTRI_MODE_FINISH)
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint counts[]; };
layout(std430, set = 0, binding = 3) buffer Hits { SegTriRecord hits[]; };
layout(std430, set = 0, binding = 6) readonly buffer Counter { HitCounter counter; };
#include "common/hit_finish.glsl"
#elif defined(SEGTRI_MODE_PAIRS)
layout(std430, set = 0, binding = 3) writeonly buffer Kinds { uint kinds[]; }; // binding 2 unused
#elif defined(SEGTRI_MODE_CLOSEST)
layout(std430, set = 0, binding = 2) buffer Closest { SegTriRecord closest[]; };
#elif defined(SEGTRI_MODE_ANY)
layout(std430, set = 0, binding = 2) buffer AnyHit { uint any_hit[]; };
#else
#error "define one of SEGTRI_MODE_COUNT, _FILL, _FINISH, _PAIRS, _CLOSEST, _ANY"
#endif


vec3 tri_vertex(uint j, uint k)
{
    uint o = 9u * j + 3u * k;
    return vec3(tri_data[o], tri_data[o + 1u], tri_data[o + 2u]);
}

#if defined(SEGTRI_MODE_COUNT) || defined(SEGTRI_MODE_FILL) || defined(SEGTRI_MODE_CLOSEST) || defined(SEGTRI_MODE_ANY)
// Count, fill, closest and any: each invocation holds SEGTRI_A_PER_INVOCATION (K)
// segments in registers; each triangle it reads, and the triangle's frame
// (edges, normal, the shared denominator D), serve K pairs. Workgroup g
// covers the segment indices a_begin + g * 64 K + k * 64 + local id, k < K;
// count's and any's workgroup row y covers its share of the triangles
// (pair_b_row_range), fill's and closest's all of them. Loops over k have a
// constant trip count and are unrolled.
//
// Passes over the triangles, one loop iteration per triangle (the host
// keeps 1 + K of them below llvmpipe's loop-iteration cap: pair_tiling.hpp,
// PairKernel::b_iterations):
//  1. every pair, branch-free: segtri_first_pass (certainly a hit, with its
//     r for closest; fill stores each hit's triangle index in triangle
//     order), and a flag per segment that met a pair it left undecided
//     (degenerate or coplanar; in exact precision, within the filter's bound);
//  2. each flagged segment in turn (none on general-position input): those
//     pairs, with segtri_intersect (fill stores a flagged segment's whole
//     list again, those hits included, over what pass 1 stored).
// Branches inside the pass would cost every pair: llvmpipe evaluates both
// sides of a divergent branch under a mask (BENCHMARKS.md). Closest records
// the best triangle index and recomputes its record with segtri_intersect at
// the end, so the record is the C++ reference's, bit for bit.
#ifndef SEGTRI_A_PER_INVOCATION
#define SEGTRI_A_PER_INVOCATION 16
#endif
const uint K = SEGTRI_A_PER_INVOCATION;
const uint NO_TRIANGLE = 0xffffffffu;

#if defined(SEGTRI_MODE_FILL)
// Stores triangle index t at out_index and advances it; an index at or past
// the capacity is counted, not stored.
void store_hit_index(inout uint out_index, uint t)
{
    if (out_index < pc.out_capacity) {
        hits[out_index].tri = t;
    }
    ++out_index;
}
#endif

void main()
{
    uint a_end = pair_a_end();
#if defined(SEGTRI_MODE_COUNT) || defined(SEGTRI_MODE_ANY)
    PairBRange b_range = pair_b_row_range();
    uint b_begin = b_range.begin;
    uint b_end = b_range.end;
#else
    uint b_begin = 0u;
    uint b_end = pair_b_end();
#endif
    bool ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    bool accumulate = (pc.flags & PAIR_FLAG_ACCUMULATE) != 0u;
    uint first = pc.a_begin + gl_WorkGroupID.x * (SEGTRI_WORKGROUP_SIZE * K) + gl_LocalInvocationID.x;

    vec3 p0[K];
    vec3 p1[K];
    vec3 dir[K];
    bool special_seen[K];
#if defined(SEGTRI_MODE_COUNT)
    uint n[K];
    bool undecided[K]; // met a pair left to the host (PAIR_FLAG_MARK_UNDECIDED)
    bool mark_undecided = (pc.flags & PAIR_FLAG_MARK_UNDECIDED) != 0u;
#elif defined(SEGTRI_MODE_FILL)
    uint out_start[K]; // where the segment's hits of this dispatch begin in `hits`
    uint out_index[K];
#elif defined(SEGTRI_MODE_CLOSEST)
    uint best[K]; // local index of the closest triangle so far, NO_TRIANGLE if none
    float best_r[K];
#elif defined(SEGTRI_MODE_ANY)
    bool found[K];
    bool undecided[K]; // no hit found, and a pair left to the host
#endif
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEGTRI_WORKGROUP_SIZE;
        // Segments past the end are NaN: they hit nothing (their results are
        // never written, whatever a device makes of NaN).
        p0[k] = vec3(uintBitsToFloat(0x7fc00000u));
        p1[k] = p0[k];
        if (i < a_end) {
            p0[k] = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
            p1[k] = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
        }
        precise vec3 d = p1[k] - p0[k];
        dir[k] = d;
        special_seen[k] = false;
#if defined(SEGTRI_MODE_COUNT)
        n[k] = 0u;
        undecided[k] = false;
#elif defined(SEGTRI_MODE_FILL)
        // Past the end: at the capacity, so that nothing is ever stored.
        out_start[k] = i < a_end ? counts[i] - pc.out_base : pc.out_capacity;
        out_index[k] = out_start[k];
#elif defined(SEGTRI_MODE_CLOSEST)
        best[k] = NO_TRIANGLE;
        best_r[k] = 0.0f;
#elif defined(SEGTRI_MODE_ANY)
        // A segment already hit in an earlier triangle tile stays hit; one
        // past the end counts as found, so that it does not hold up the early exit.
        // (An atomic read: with triangles spread over workgroup rows, other
        // rows may set the flag meanwhile.)
        found[k] = i >= a_end || (accumulate && (atomicOr(any_hit[i], 0u) & 1u) != 0u);
        undecided[k] = false;
#endif
    }

#if defined(SEGTRI_MODE_ANY)
    // Stops once every segment of the invocation is hit.
    bool all_found = true;
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        all_found = all_found && found[k];
    }
#else
    const bool all_found = false;
#endif
    for (uint j = b_begin; !all_found && j < b_end; ++j) {
        vec3 v0 = tri_vertex(j, 0u);
        vec3 v1 = tri_vertex(j, 1u);
        vec3 v2 = tri_vertex(j, 2u);
        SegTriFrame f = segtri_frame(v0, v1, v2);
        [[unroll]] for (uint k = 0u; k < K; ++k) {
            SegTriFiltered q = segtri_first_pass(f, v0, p0[k], p1[k], dir[k], ray, SEGTRI_EXACT);
            bool hit = q.hit;
            special_seen[k] = special_seen[k] || q.undecided;
#if defined(SEGTRI_MODE_COUNT)
            n[k] += hit ? 1u : 0u;
#elif defined(SEGTRI_MODE_FILL)
            if (hit) {
                store_hit_index(out_index[k], pc.b_first + j);
            }
#elif defined(SEGTRI_MODE_CLOSEST)
            // Strictly closer: at equal r the earlier (smaller) index stays.
            bool closer = hit && (best[k] == NO_TRIANGLE || q.r < best_r[k]);
            best[k] = closer ? j : best[k];
            best_r[k] = closer ? q.r : best_r[k];
#elif defined(SEGTRI_MODE_ANY)
            found[k] = found[k] || hit;
#endif
        }
#if defined(SEGTRI_MODE_ANY)
        all_found = true;
        [[unroll]] for (uint k = 0u; k < K; ++k) {
            all_found = all_found && found[k];
        }
#endif
    }

    // Pass 2: the flagged segments one at a time, in a loop that is not
    // unrolled, so that segtri_intersect (and its exact stage) is written
    // out once: up to K passes over the triangles, one iteration per
    // triangle (PairKernel::b_iterations). A segment's results move between
    // the pass's arrays and scalars with unrolled selects: indexing the
    // arrays with a variable would move them from registers to memory.
    uint flagged = 0u;
    [[unroll]] for (uint k = 0u; k < K; ++k) {
#if defined(SEGTRI_MODE_ANY)
        special_seen[k] = special_seen[k] && !found[k];
#endif
        // (Segments past the end are NaN, which exact precision's filter leaves undecided.)
        bool in_range = first + k * SEGTRI_WORKGROUP_SIZE < a_end;
        flagged |= (special_seen[k] && in_range) ? (1u << k) : 0u;
    }
    [[dont_unroll]] for (uint k = 0u; flagged != 0u && k < K; ++k) {
        if ((flagged & (1u << k)) == 0u) {
            continue;
        }
        uint i = first + k * SEGTRI_WORKGROUP_SIZE;
        vec3 q0 = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
        vec3 q1 = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
        precise vec3 d = q1 - q0;
#if defined(SEGTRI_MODE_COUNT)
        uint n_k = 0u;
        bool undecided_k = false;
        [[unroll]] for (uint m = 0u; m < K; ++m) {
            n_k = m == k ? n[m] : n_k;
        }
#elif defined(SEGTRI_MODE_FILL)
        // The segment's whole list again, over what pass 1 stored.
        uint out_k = 0u;
        [[unroll]] for (uint m = 0u; m < K; ++m) {
            out_k = m == k ? out_start[m] : out_k;
        }
#elif defined(SEGTRI_MODE_CLOSEST)
        uint best_k = NO_TRIANGLE;
        float best_r_k = 0.0f;
        [[unroll]] for (uint m = 0u; m < K; ++m) {
            best_k = m == k ? best[m] : best_k;
            best_r_k = m == k ? best_r[m] : best_r_k;
        }
#elif defined(SEGTRI_MODE_ANY)
        bool found_k = false;
        bool undecided_k = false;
#endif
        for (uint j = b_begin; j < b_end; ++j) {
            vec3 v0 = tri_vertex(j, 0u);
            vec3 v1 = tri_vertex(j, 1u);
            vec3 v2 = tri_vertex(j, 2u);
            SegTriFrame f = segtri_frame(v0, v1, v2);
            SegTriFiltered q = segtri_first_pass(f, v0, q0, q1, d, ray, SEGTRI_EXACT);
            bool hit = q.hit;
            float r = q.r;
            uint kind_of_full = SEGTRI_KIND_DISJOINT;
            if (q.undecided) {
                // A pair left to the host (kind undecided, r 0) counts as a
                // hit: count and fill keep it as a candidate, which the
                // finish kernel marks for the host; closest picks it, and its
                // final record marks the segment; any marks the segment.
                SegTriRecord h = segtri_intersect_hit(q0, q1, v0, v1, v2, ray, SEGTRI_EXACT);
                hit = segtri_is_hit(h.kind);
                r = h.r;
                kind_of_full = h.kind;
#if defined(SEGTRI_MODE_ANY)
                undecided_k = undecided_k || segtri_is_undecided(h.kind);
                hit = hit && !segtri_is_undecided(h.kind);
#endif
            }
#if defined(SEGTRI_MODE_COUNT)
            // Pass 1 counted the others. An undecided pair is a candidate for
            // the hits query's offsets, or with PAIR_FLAG_MARK_UNDECIDED (a
            // count query) a mark on the segment, for the host.
            undecided_k = undecided_k || (q.undecided && segtri_is_undecided(kind_of_full));
            n_k += (q.undecided && hit && !(mark_undecided && segtri_is_undecided(kind_of_full))) ? 1u : 0u;
#elif defined(SEGTRI_MODE_FILL)
            if (hit) {
                store_hit_index(out_k, pc.b_first + j);
            }
#elif defined(SEGTRI_MODE_CLOSEST)
            if (q.undecided && hit && (best_k == NO_TRIANGLE || r < best_r_k || (r == best_r_k && j < best_k))) {
                best_k = j;
                best_r_k = r;
            }
#elif defined(SEGTRI_MODE_ANY)
            found_k = found_k || hit;
#endif
        }
        [[unroll]] for (uint m = 0u; m < K; ++m) {
#if defined(SEGTRI_MODE_COUNT)
            n[m] = m == k ? n_k : n[m];
            undecided[m] = undecided[m] || (m == k && undecided_k && mark_undecided);
#elif defined(SEGTRI_MODE_CLOSEST)
            best[m] = m == k ? best_k : best[m];
            best_r[m] = m == k ? best_r_k : best_r[m];
#elif defined(SEGTRI_MODE_ANY)
            found[m] = m == k ? found_k : found[m];
            undecided[m] = undecided[m] || (m == k && undecided_k && !found_k);
#endif
        }
    }

#if defined(SEGTRI_MODE_COUNT) || defined(SEGTRI_MODE_ANY)
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEGTRI_WORKGROUP_SIZE;
        if (i < a_end) {
            // Accumulating (a later triangle tile, or triangles spread over
            // workgroup rows): added atomically, since other rows may write
            // at the same time.
#if defined(SEGTRI_MODE_COUNT)
            uint mark = undecided[k] ? 0x80000000u : 0u;
            if (accumulate) {
                atomicAdd(counts[i], n[k]);
                if (mark != 0u) {
                    atomicOr(counts[i], mark);
                }
            } else {
                counts[i] = n[k] | mark;
            }
#else
            if (!accumulate) {
                any_hit[i] = found[k] ? 1u : (undecided[k] ? 2u : 0u);
            } else if (found[k]) {
                atomicOr(any_hit[i], 1u);
            } else if (undecided[k]) {
                atomicOr(any_hit[i], 2u); // exact precision: for the host, unless another row or tile finds a hit
            }
#endif
        }
    }
#elif defined(SEGTRI_MODE_CLOSEST)
    // The records of the closest hits, in a loop that is not unrolled:
    // segtri_intersect written out K times made the kernel's first
    // compilation four times slower (BENCHMARKS.md). It reads only `chosen`
    // and the input: indexing the pass's arrays with a variable would move
    // them from registers to memory.
    uint chosen[K];
    [[unroll]] for (uint k = 0u; k < K; ++k) {
        chosen[k] = best[k];
    }
    [[dont_unroll]] for (uint k = 0u; k < K; ++k) {
        uint i = first + k * SEGTRI_WORKGROUP_SIZE;
        if (i < a_end) {
            // (An if, not ?:, which this glslang compiles to an invalid OpStore between the block and function struct types.)
            SegTriRecord h = segtri_no_hit(SEGTRI_KIND_DISJOINT);
            if (accumulate) {
                h = closest[i];
            }
            uint j = chosen[k];
            if (j != NO_TRIANGLE) {
                vec3 q0 = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
                vec3 q1 = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
                SegTriRecord mine = segtri_intersect_hit(q0, q1, tri_vertex(j, 0u), tri_vertex(j, 1u), tri_vertex(j, 2u), ray, SEGTRI_EXACT);
                mine.seg = pc.a_first + i;
                mine.tri = pc.b_first + j;
                // Earlier tiles hold smaller triangle indices: they keep ties.
                if (segtri_is_closer(mine, h)) {
                    h = mine;
                }
            }
            closest[i] = h;
        }
    }
#endif
}
#elif defined(SEGTRI_MODE_FINISH)
void main()
{
    bool ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;
    uint end = hit_range_end();
    uint stride = gl_NumWorkGroups.x * SEGTRI_WORKGROUP_SIZE;
    for (uint index = hit_range_begin() + gl_GlobalInvocationID.x; index < end; index += stride) {
        uint i = hit_owner(index);
        uint j = hits[index].tri - pc.b_first;
        vec3 p0 = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
        vec3 p1 = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
        SegTriRecord h = segtri_intersect_hit(p0, p1, tri_vertex(j, 0u), tri_vertex(j, 1u), tri_vertex(j, 2u), ray, SEGTRI_EXACT);
        h.seg = pc.a_first + i;
        h.tri = pc.b_first + j;
        hits[index] = h;
    }
}
#else
void main()
{
    uint i = pc.a_begin + gl_GlobalInvocationID.x;
    if (i >= pair_a_end()) {
        return;
    }
    vec3 p0 = vec3(seg_data[6u * i], seg_data[6u * i + 1u], seg_data[6u * i + 2u]);
    vec3 p1 = vec3(seg_data[6u * i + 3u], seg_data[6u * i + 4u], seg_data[6u * i + 5u]);
    bool ray = (pc.flags & PAIR_FLAG_A_RAYS) != 0u;

    // Pairs: one invocation per segment. One loop iteration per pair: the host keeps b_count below the
    // loop-iteration cap of Mesa's llvmpipe (pair_tiling.hpp).
    uint b_end = pair_b_end();
    for (uint j = 0u; j < b_end; ++j) {
        SegTriRecord h = segtri_intersect(p0, p1, tri_vertex(j, 0u), tri_vertex(j, 1u), tri_vertex(j, 2u), ray, SEGTRI_EXACT);
        kinds[i * pc.out_base + ((pc.flags & PAIR_FLAG_GLOBAL_COLUMNS) != 0u ? pc.b_first : 0u) + j] = h.kind;
    }
}
#endif
