// A 4-wide BVH collapsed from the binary tree of bvh_build.hpp, for the C++
// traversal of the CPU scene (bvh_traversal.hpp): each node holds up to
// four children's boxes, stored axis by axis, that one step tests together
// with 4-lane vector arithmetic (Wald et al. 2008, "Getting Rid of Packets";
// Embree's BVH4). The kernels keep the binary tree: on lavapipe a step that
// tests four boxes costs every SIMD lane those four tests (BENCHMARKS.md,
// "Two levels per step").
//
// The boxes are the binary tree's (conservative, bvh_types.glsl), and the
// box test is bvh_traverse.glsl's, lane by lane, so a segment reaches every
// leaf the binary traversal could reach, and more (the tree skips the
// binary levels between its own). The extra candidates change no exact
// result: every exact r is within 2^-10 of the exact one
// (segtri_r_from_filter), and a closest query prunes by its best r widened
// past that (segtri_closest_end), so the boxes it drops hold no hit that
// all pairs would pick. Float precision's r has no such bound, its results
// may change, and the CPU scene traverses the binary tree there.
#pragma once

#include "bvh_build.hpp"
#include "huge_pages.hpp"

#include <cstdint>
#include <span>

namespace vkisect::detail {

constexpr uint32_t wide_bvh_width = 4;
// A binary subtree of at most this many triangles becomes one leaf (its
// slots are consecutive). Leaves of up to 3 or 4 query as fast as a wide
// tree that keeps the binary leaves of 1 or 2; 4 halves the node count
// (BENCHMARKS.md, "A 4-wide tree for the CPU scene").
constexpr uint32_t wide_leaf_max = 4;

// One node, 128 bytes: two cache lines where the array starts on one (a
// HugeArray of 256 KiB or more starts on a huge page). Child k < arity is
// an inner node (count[k] == 0, child[k] its node index) or a leaf
// (count[k] triangles, 1 to wide_leaf_max, from slot child[k]); the lanes
// from arity on hold an empty box and are never entered.
struct WideBvhNode {
    float lo_x[wide_bvh_width];
    float lo_y[wide_bvh_width];
    float lo_z[wide_bvh_width];
    float hi_x[wide_bvh_width];
    float hi_y[wide_bvh_width];
    float hi_z[wide_bvh_width];
    uint32_t child[wide_bvh_width];
    uint8_t count[wide_bvh_width];
    uint32_t arity; // 1 to 4 (1 only for a root that is a leaf)
    uint32_t reserved[2];
};
static_assert(sizeof(WideBvhNode) == 128);

// The wide tree of a binary one (build_bvh's: children after their parent,
// each subtree's slots consecutive): each wide node takes a binary inner
// node's two children and opens the inner one of largest surface area
// until it has four, or only leaves and subtrees of at most wide_leaf_max
// triangles, which become leaves (node 0 is the root; an empty binary tree
// gives none). Its depth is at most the binary tree's, so the traversal's
// stack bound holds. Memory: 128 bytes per node, about an eighth as many
// nodes as the binary tree's (142,888 for the 998,000-triangle sphere's
// 1,122,319: 18.3 MB, 18 bytes per triangle), in huge pages. O(nodes), on
// one thread (21 to 26 ms for the sphere).
HugeArray<WideBvhNode> collapse_to_wide(std::span<const shared::BvhNode> binary);

// Refit: every child box from the moved triangles in `slot_triangles` (slot
// order), in place, the tree kept: a leaf's box is the union of its
// triangles' padded boxes (bvh_triangle_box), an inner child's the union of
// its node's children's, as refit_bvh computes the binary tree's (so each
// box equals that of the binary node it was collapsed from). O(nodes +
// triangles).
void refit_wide(std::span<WideBvhNode> wide, std::span<const Triangle3D> slot_triangles);

} // namespace vkisect::detail
