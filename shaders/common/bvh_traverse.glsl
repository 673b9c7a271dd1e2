// vkisect: traversal of the BVH of bvh_types.glsl by one segment or ray.
// Shared by the compute shaders (shaders/segtri_bvh.comp) and the C++
// backend (host/src/bvh_traversal.hpp), in the GLSL/C++ subset of
// seg2d_types.glsl. The includer defines, before including this file:
//   BvhNode bvh_node(uint i)  node i of the scene
//   bool bvh_visit(uint slot) tests the triangle in `slot` with the pair
//                             formula; true ends the traversal (any hit)
//   float bvh_end()           the largest parameter still wanted: 1 for a
//                             segment, BVH_FAR for a ray, and for closest
//                             queries the best hit's parameter so far,
//                             widened in exact precision by its error
//                             bound (segtri_closest_end, seg2d_closest_end)
//   BVH_UNROLL                [[unroll]] in GLSL, nothing in C++
//
// Conservative by construction (bvh_types.glsl): the boxes hold every point
// the formula can accept, the slab test widens what its own rounding could
// cut, a zero direction component tests the coordinate against the box
// instead of dividing, and a box is kept when its entry equals bvh_end(),
// so ties reach the formula. Children are visited nearer entry first;
// entries are kept on the stack so that a node whose entry passed
// bvh_end() meanwhile is skipped.

#ifndef VKISECT_BVH_TRAVERSE_GLSL
#define VKISECT_BVH_TRAVERSE_GLSL

// One axis of the slab test: the parameter interval of the segment's line
// inside [lo, hi] on this axis. A zero direction component: everything if
// the coordinate lies in the slab, an empty interval otherwise. A component
// below 2^-126 in magnitude, whose inverse may overflow (and 0 * inf is
// NaN): everything if the slab lies on the side the segment moves to (or
// holds its origin), empty otherwise, which keeps every box the exact
// segment may enter.
vec2 bvh_axis_interval(float lo, float hi, float p, float d, float inv)
{
    if (abs(d) < 1.17549435e-38f) {
        bool in_slab = (d > 0.0f || lo <= p) && (d < 0.0f || p <= hi);
        return in_slab ? vec2(-BVH_FAR, BVH_FAR) : vec2(BVH_FAR, -BVH_FAR);
    }
    float t0 = (lo - p) * inv;
    float t1 = (hi - p) * inv;
    return vec2(min(t0, t1), max(t0, t1));
}

// Rounds an interval outward by BVH_T_SLACK (both ends may be negative).
vec2 bvh_widen(vec2 t)
{
    float near_scale = t.x >= 0.0f ? 1.0f - BVH_T_SLACK : 1.0f + BVH_T_SLACK;
    float far_scale = t.y >= 0.0f ? 1.0f + BVH_T_SLACK : 1.0f - BVH_T_SLACK;
    return vec2(t.x * near_scale, t.y * far_scale);
}

// The entry parameter of the node's box (widened by `pad`) along p0 + t d,
// clipped to t >= 0, or BVH_FAR when the box is missed or entered past `end`.
float bvh_box_entry(BvhNode n, vec3 p0, vec3 d, vec3 inv, float pad, float end)
{
    vec2 x = bvh_axis_interval(n.lo.x - pad, n.hi.x + pad, p0.x, d.x, inv.x);
    vec2 y = bvh_axis_interval(n.lo.y - pad, n.hi.y + pad, p0.y, d.y, inv.y);
    vec2 z = bvh_axis_interval(n.lo.z - pad, n.hi.z + pad, p0.z, d.z, inv.z);
    vec2 t = bvh_widen(vec2(max(x.x, max(y.x, z.x)), min(x.y, min(y.y, z.y))));
    float entry = max(t.x, 0.0f);
    return (entry <= t.y && entry <= end) ? entry : BVH_FAR;
}

// Visits the leaf's slots in order until bvh_visit asks to stop; returns
// whether it did. (bvh_overlap.glsl's walk visits leaves through it too.)
bool bvh_visit_leaf(BvhNode n)
{
    bool done = false;
    BVH_UNROLL for (uint k = 0u; k < BVH_MAX_LEAF; ++k) {
        if (!done && k < n.count) {
            done = bvh_visit(n.first + k);
        }
    }
    return done;
}

// Visits every triangle whose box the segment (p0 to p1; a ray from p0
// through p1 when `ray`) may meet, until bvh_visit asks to stop. Returns
// false if `step_budget` node steps did not suffice (then the caller's
// results for this segment are incomplete), true otherwise.
bool bvh_traverse(vec3 p0, vec3 p1, bool ray, uint node_count, uint step_budget)
{
    if (node_count == 0u) {
        return true;
    }
    vec3 d = p1 - p0;
    vec3 inv = vec3(d.x != 0.0f ? 1.0f / d.x : 0.0f, d.y != 0.0f ? 1.0f / d.y : 0.0f,
                    d.z != 0.0f ? 1.0f / d.z : 0.0f);
    vec3 m = max(abs(p0), abs(p1));
    float pad = max(m.x, max(m.y, m.z)) * BVH_SEGMENT_PAD_MAGNITUDE;
    float fixed_end = ray ? BVH_FAR : 1.0f;

    uint stack_node[BVH_STACK_SIZE];
    float stack_entry[BVH_STACK_SIZE];
    uint sp = 0u;
    uint node = 0u;
    // A root whose box is inverted (lo.x > hi.x) holds nothing: a scene made
    // for recording answers as empty until its recorded build executes. The
    // slab test alone would not say so: its per-axis min and max turn an
    // inverted box into one that every segment enters.
    BvhNode root = bvh_node(0u);
    if (root.lo.x > root.hi.x || bvh_box_entry(root, p0, d, inv, pad, min(fixed_end, bvh_end())) == BVH_FAR) {
        return true;
    }
    uint steps = 0u;
    bool done = false;
    // "While-while" (Aila and Laine 2009, "Understanding the Efficiency of
    // Ray Traversal on GPUs"): inner nodes in a loop of their own until the
    // segment reaches a leaf, then the leaf: SIMD lanes (lavapipe's 8, a
    // GPU's subgroup) then test triangles together rather than each in turn.
    while (!done) {
        BvhNode n = bvh_node(node);
        while (!done && n.count == 0u) {
            if (steps == step_budget) {
                return false;
            }
            ++steps;
            float end = min(fixed_end, bvh_end());
            float ea = bvh_box_entry(bvh_node(n.first), p0, d, inv, pad, end);
            float eb = bvh_box_entry(bvh_node(n.first + 1u), p0, d, inv, pad, end);
            bool descend = false;
            if (ea != BVH_FAR && eb != BVH_FAR) {
                bool a_first = ea <= eb;
                stack_node[sp] = a_first ? n.first + 1u : n.first;
                stack_entry[sp] = a_first ? eb : ea;
                ++sp;
                node = a_first ? n.first : n.first + 1u;
                descend = true;
            } else if (ea != BVH_FAR || eb != BVH_FAR) {
                node = ea != BVH_FAR ? n.first : n.first + 1u;
                descend = true;
            }
            // Else the nearest stacked node still wanted. (This pop is
            // written twice, here and after the leaf, on purpose: popping
            // inside the inner loop keeps a lane descending with the others;
            // one shared pop after the leaf measured 1.2 to 1.5 times slower
            // on lavapipe, BENCHMARKS.md.)
            while (!descend && !done) {
                if (sp == 0u) {
                    done = true;
                } else {
                    --sp;
                    if (stack_entry[sp] <= min(fixed_end, bvh_end())) {
                        node = stack_node[sp];
                        descend = true;
                    }
                }
            }
            if (!done) {
                n = bvh_node(node);
            }
        }
        if (done) {
            break;
        }
        if (steps == step_budget) {
            return false;
        }
        ++steps;
        done = bvh_visit_leaf(n);
        bool next = false;
        while (!next && !done) {
            if (sp == 0u) {
                done = true;
            } else {
                --sp;
                if (stack_entry[sp] <= min(fixed_end, bvh_end())) {
                    node = stack_node[sp];
                    next = true;
                }
            }
        }
    }
    return true;
}

#endif
