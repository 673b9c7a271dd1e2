// A 4- or 8-wide BVH collapsed from the binary tree of bvh_build.hpp, for
// the C++ traversal of the CPU scene (bvh_traversal.hpp): each node holds up
// to four (eight) children's boxes, stored axis by axis, that one step tests
// together with 4-lane (8-lane, AVX2) vector arithmetic (Wald et al. 2008,
// "Getting Rid of Packets"; Embree's BVH4 and BVH8). The kernels keep the
// binary tree: on lavapipe a step that tests four boxes costs every SIMD
// lane those four tests (BENCHMARKS.md, "Two levels per step").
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

// Children per node: 4 (SSE, NEON), or 8 where the CPU has AVX2
// (cpu_wide_width). With AVX2 the 8-wide tree's queries were 1.2 to 1.35
// times faster than the 4-wide tree's on the 998,000-triangle sphere; on
// SSE alone the 8-wide tree's took twice as long (BENCHMARKS.md, "An
// 8-wide tree where the CPU has AVX2").
constexpr uint32_t wide_bvh_narrow = 4;
constexpr uint32_t wide_bvh_avx2 = 8;

// Where the 8-wide traversal is compiled in (bvh_traversal.hpp's
// wide_traverse_avx2): x86-64.
#if defined(__x86_64__)
#define VKISECT_AVX2_TRAVERSAL 1
#else
#define VKISECT_AVX2_TRAVERSAL 0
#endif

// Whether this CPU runs the 8-wide traversal (VKISECT_AVX2_TRAVERSAL, and
// the CPU has AVX2).
bool cpu_has_avx2();

// The width the CPU scene's tree takes on this CPU: wide_bvh_avx2 where
// cpu_has_avx2, else wide_bvh_narrow.
uint32_t cpu_wide_width();

// A binary subtree of at most this many triangles becomes one leaf (its
// slots are consecutive). Leaves of up to 3 or 4 query as fast as a wide
// tree that keeps the binary leaves of 1 or 2; 4 halves the node count
// (BENCHMARKS.md, "A 4-wide tree for the CPU scene").
constexpr uint32_t wide_leaf_max = 4;

// One node of Width children, 32 bytes per child (128 or 256: two or four
// cache lines where the array starts on one; a HugeArray of 256 KiB or more
// starts on a huge page). Child k < arity is an inner node (count[k] == 0,
// child[k] its node index) or a leaf (count[k] triangles, 1 to
// wide_leaf_max, from slot child[k]); the lanes from arity on hold an
// empty box and are never entered.
template <uint32_t Width> struct WideBvhNode {
    static constexpr uint32_t width = Width;
    float lo_x[Width];
    float lo_y[Width];
    float lo_z[Width];
    float hi_x[Width];
    float hi_y[Width];
    float hi_z[Width];
    uint32_t child[Width];
    uint8_t count[Width];
    uint32_t arity; // 1 to Width (1 only for a root that is a leaf)
    uint32_t reserved[(3 * Width - 4) / 4];
};
static_assert(sizeof(WideBvhNode<wide_bvh_narrow>) == 128);
static_assert(sizeof(WideBvhNode<wide_bvh_avx2>) == 256);

// The wide tree of a binary one (build_bvh's: children after their parent,
// each subtree's slots consecutive): each wide node takes a binary inner
// node's two children and opens the inner one of largest surface area
// until it has Width, or only leaves and subtrees of at most wide_leaf_max
// triangles, which become leaves (node 0 is the root; an empty binary tree
// gives none). Its depth is at most the binary tree's, so the traversal's
// stack bound holds. Memory, in huge pages: for the 998,000-triangle
// sphere's 1,100,567 binary nodes, 142,872 nodes of 4 (128 bytes: 18.3 MB,
// 18 bytes per triangle) or 86,911 nodes of 8 (256 bytes: 22.2 MB, 22 bytes
// per triangle). O(nodes): on one thread 15 ms for the sphere at width 4,
// 19 ms at width 8. From collapse_parallel_min_nodes binary nodes on, with
// `threads` of 2 or more, the subtrees of the root's inner children are
// collapsed in two groups of about as many triangles, the second on a
// thread of its own into nodes appended after the first's: the same tree
// (WideTreeIsTheSameOnAnyNumberOfThreads), 13 to 14 ms at width 8 on two
// threads (BENCHMARKS.md, "Less work around the walk").
constexpr size_t collapse_parallel_min_nodes = size_t(1) << 16;
template <uint32_t Width>
HugeArray<WideBvhNode<Width>> collapse_to_wide(std::span<const shared::BvhNode> binary, unsigned threads = 1);

// Refit: every child box from the moved triangles in `slot_triangles` (slot
// order), in place, the tree kept: a leaf's box is the union of its
// triangles' padded boxes (bvh_triangle_box), an inner child's the union of
// its node's children's, as refit_bvh computes the binary tree's (so each
// box equals that of the binary node it was collapsed from). O(nodes +
// triangles).
template <uint32_t Width>
void refit_wide(std::span<WideBvhNode<Width>> wide, std::span<const Triangle3D> slot_triangles);

} // namespace vkisect::detail
