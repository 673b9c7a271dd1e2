#version 450
// vkisect: the 2D broad phase for the hits and counts of segments, by
// groups: the host orders A so that neighbours sit side by side, cuts the
// order into groups of one subgroup's lanes, and lists for each group the
// runs of B slots whose BVH leaves overlap the union of its members' boxes
// (host/src/seg2d_groups.hpp). Every lane of a group then loops over the same
// candidates: no divergence, no traversal stack, one B segment loaded per
// step for the whole subgroup. An A element too long to share a group (its
// box would widen its neighbours') is a group of its own, whose candidates
// are those of its slab traversal. Every candidate pair is decided by the
// operations of seg2d_meets in the two passes of seg2d.comp's count and
// fill, and its record by seg2d.comp's finish (seg2d_intersect), so the
// results are all pairs', record for record. One source, two variants chosen at build time
// with -D (host/CMakeLists.txt):
//   SEG2D_GROUPS_MODE_COUNT  counts[p] = hits of the A element at position p
//   SEG2D_GROUPS_MODE_FILL   the B index of each of its hits at spans[p].x ..
//                            spans[p].y of the hit binding, in slot order
//                            (the host orders them by B index, and
//                            seg2d.comp's finish kernel completes each
//                            record); nothing where spans[p].x is NO_SPAN
// With PAIR_FLAG_SELF, B is A itself and the pairs are a < b (each once, at a).
//
// Loops: a lane runs at most two passes of one iteration per run and per
// slot of its group's list; the host keeps each list within half of
// llvmpipe's 65535 loop iterations (pair_tiling.hpp), on every device, and
// decides the elements it cannot keep so itself.
//
// Bindings: 0 A elements by position (x0, y0, x1, y1), 1 B in slot order,
// 2 per-position results (count: counts; fill: spans), 3 the hits' B
// indices (fill), 4 each group's first run (groups + 1 entries), 5 the runs
// (first slot, slots), 6 each slot's B index, 7 each position's A index.
#extension GL_GOOGLE_include_directive : require

#include "common/seg2d.glsl"

layout(local_size_x = 64) in;

layout(push_constant) uniform PushConstants { Seg2DGroupsDispatch pc; };

layout(std430, set = 0, binding = 0) readonly buffer SegmentsA { vec4 seg_a[]; };
layout(std430, set = 0, binding = 1) readonly buffer SegmentsB { vec4 seg_b[]; };
#if defined(SEG2D_GROUPS_MODE_COUNT)
layout(std430, set = 0, binding = 2) writeonly buffer Counts { uint counts[]; };
#elif defined(SEG2D_GROUPS_MODE_FILL)
layout(std430, set = 0, binding = 2) readonly buffer Spans { uvec2 spans[]; };
layout(std430, set = 0, binding = 3) writeonly buffer HitB { uint hit_b[]; };
#else
#error "define one of SEG2D_GROUPS_MODE_COUNT, _FILL"
#endif
layout(std430, set = 0, binding = 4) readonly buffer GroupFirstRun { uint group_first_run[]; };
layout(std430, set = 0, binding = 5) readonly buffer Runs { uvec2 runs[]; };
layout(std430, set = 0, binding = 6) readonly buffer SegmentIndex { uint segment_index[]; };
layout(std430, set = 0, binding = 7) readonly buffer PositionIndex { uint position_index[]; };

const uint NO_SPAN = 0xffffffffu;

#if defined(SEG2D_GROUPS_MODE_FILL)
// Stores B index b at `next` and advances it; the count pass saw the same
// pairs, so `next` stays below the span's end (checked anyway, and against
// the binding's capacity).
void store_hit(inout uint next, uint end, uint b)
{
    if (next < end && next < pc.out_capacity) {
        hit_b[next] = b;
    }
    ++next;
}
#endif

void main()
{
    uint local = gl_GlobalInvocationID.x;
    if (local >= pc.position_count) {
        return;
    }
    uint p = pc.position_first + local;
    uint group = p < pc.solo_first ? p / pc.group_size
                                   : (pc.solo_first + pc.group_size - 1u) / pc.group_size + (p - pc.solo_first);
    uint a_index = position_index[p];
    bool self = (pc.flags & PAIR_FLAG_SELF) != 0u;
#if defined(SEG2D_GROUPS_MODE_COUNT)
    uint n = 0u;
#else
    uvec2 span = spans[p];
    if (span.x == NO_SPAN) {
        return;
    }
    uint next = span.x;
#endif
    vec4 a = seg_a[p];
    precise vec2 r = a.zw - a.xy;
    precise float rr = seg2d_dot(r, r);
    uint run_first = group_first_run[group];
    uint run_end = group_first_run[group + 1u];

    // Pass 1, the pairs whose lines meet (d != 0), without branches in the
    // test; a lane that saw a wanted d == 0 pair (parallel, collinear,
    // points) is flagged for pass 2.
    bool parallel_seen = false;
    for (uint k = run_first; k < run_end; ++k) {
        uvec2 run = runs[k];
        for (uint slot = run.x; slot < run.x + run.y; ++slot) {
            vec4 b = seg_b[slot];
            uint b_index = segment_index[slot];
            bool wanted = !self || b_index > a_index;
            precise vec2 s = b.zw - b.xy;
            precise vec2 qp = b.xy - a.xy;
            Seg2DCrossing c = seg2d_crossing(r, s, qp);
            bool meets = wanted && seg2d_crossing_meets(c, false);
#if defined(SEG2D_GROUPS_MODE_COUNT)
            n += meets ? 1u : 0u;
#else
            if (meets) {
                store_hit(next, span.y, b_index);
            }
#endif
            parallel_seen = parallel_seen || (wanted && c.d == 0.0f);
        }
    }

    // Pass 2, flagged lanes only (none on general-position input): count
    // adds the d == 0 hits; fill stores the lane's whole list again, d == 0
    // hits included, over what pass 1 stored. Together the two passes test
    // what seg2d_meets tests.
#if defined(SEG2D_GROUPS_MODE_FILL)
    next = span.x;
#endif
    for (uint k = run_first; parallel_seen && k < run_end; ++k) {
        uvec2 run = runs[k];
        for (uint slot = run.x; slot < run.x + run.y; ++slot) {
            vec4 b = seg_b[slot];
            uint b_index = segment_index[slot];
            bool wanted = !self || b_index > a_index;
            precise vec2 s = b.zw - b.xy;
            precise float ss = seg2d_dot(s, s);
            precise vec2 qp = b.xy - a.xy;
            Seg2DCrossing c = seg2d_crossing(r, s, qp);
            bool parallel_hit =
                wanted && c.d == 0.0f && seg2d_parallel_meet(a.xy, r, rr, b.xy, b.zw, s, ss, qp, false);
#if defined(SEG2D_GROUPS_MODE_COUNT)
            n += parallel_hit ? 1u : 0u;
#else
            if (parallel_hit || (wanted && seg2d_crossing_meets(c, false))) {
                store_hit(next, span.y, b_index);
            }
#endif
        }
    }
#if defined(SEG2D_GROUPS_MODE_COUNT)
    counts[p] = n;
#endif
}
