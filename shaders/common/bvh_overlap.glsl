// vkisect: the BVH of bvh_types.glsl walked by a box, for queries that want
// every candidate and no order: every leaf whose box overlaps the query
// box, by comparisons alone (no division, nothing rounds), each inner
// node's children tested side by side. Same includer contract and GLSL/C++
// subset as bvh_traverse.glsl, which it includes (bvh_node, bvh_visit,
// bvh_end, BVH_UNROLL; and bvh_child_wanted where BVH_OVERLAP_CHILD_WANTED
// is defined). The C++ 2D broad phase walks it for the hits and counts of
// segments (host/src/bvh_traversal.hpp): 1.45 to 1.6 times faster there
// than the slab test. shaders/seg2d_bvh.comp does not: on lavapipe it was
// as fast on the 100k map and 1.3 times slower on the mixed-length set,
// whose long segments keep their SIMD lanes busy (BENCHMARKS.md).
//
// Conservative as the boxes are: a pair the formula accepts meets inside
// both elements' padded boxes (bvh_segment2d_box pads the query's box as
// it pads the stored ones), and boxes that touch overlap (closed tests).

#ifndef VKISECT_BVH_OVERLAP_GLSL
#define VKISECT_BVH_OVERLAP_GLSL

#include "bvh_traverse.glsl" // bvh_visit_leaf

bool bvh_boxes_overlap(BvhNode n, vec3 lo, vec3 hi)
{
    return n.lo.x <= hi.x && lo.x <= n.hi.x && n.lo.y <= hi.y && lo.y <= n.hi.y && n.lo.z <= hi.z &&
           lo.z <= n.hi.z;
}

// Visits every slot of every leaf whose box overlaps [lo, hi] until
// bvh_visit asks to stop. Returns false if `step_budget` node steps did not
// suffice (the caller's results are then incomplete), true otherwise. The
// stack holds at most one node per level (BVH_MAX_DEPTH < BVH_STACK_SIZE).
bool bvh_overlap_traverse(vec3 lo, vec3 hi, uint node_count, uint step_budget)
{
    if (node_count == 0u || !bvh_boxes_overlap(bvh_node(0u), lo, hi)) {
        return true;
    }
    uint stack_node[BVH_STACK_SIZE];
    uint sp = 0u;
    uint node = 0u;
    uint steps = 0u;
    bool done = false;
    // While-while, as bvh_traverse: inner nodes in a loop of their own.
    while (!done) {
        BvhNode n = bvh_node(node);
        while (!done && n.count == 0u) {
            if (steps == step_budget) {
                return false;
            }
            ++steps;
            bool a = bvh_boxes_overlap(bvh_node(n.first), lo, hi);
            bool b = bvh_boxes_overlap(bvh_node(n.first + 1u), lo, hi);
#if defined(BVH_OVERLAP_CHILD_WANTED)
            // The includer's bvh_child_wanted(node) may leave out whole
            // subtrees it wants nothing of (the C++ plan of the 2D groups:
            // those wholly below a list's first slot).
            a = a && bvh_child_wanted(n.first);
            b = b && bvh_child_wanted(n.first + 1u);
#endif
            if (a && b) {
                stack_node[sp] = n.first + 1u;
                ++sp;
            }
            if (a || b) {
                node = a ? n.first : n.first + 1u;
            } else if (sp == 0u) {
                done = true;
            } else {
                --sp;
                node = stack_node[sp];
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
        if (!done) {
            if (sp == 0u) {
                done = true;
            } else {
                --sp;
                node = stack_node[sp];
            }
        }
    }
    return true;
}

#endif
