// The BVH over a scene's triangles (layout: shaders/common/bvh_types.glsl),
// built on the host by binned SAH, for both backends.
#pragma once

#include "huge_pages.hpp"
#include "shared_types.hpp"

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace vkisect::shared {
using glm::abs;
using glm::max;
using glm::min;
using glm::vec2;
using glm::vec3;
#include "common/bvh_types.glsl"
namespace {
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "common/bvh_box.glsl"
#pragma GCC diagnostic pop
} // namespace
} // namespace vkisect::shared

namespace vkisect::detail {

static_assert(sizeof(shared::BvhNode) == 32);
static_assert(offsetof(shared::BvhNode, first) == 12 && offsetof(shared::BvhNode, hi) == 16);
static_assert(offsetof(shared::BvhNode, count) == 28);
static_assert(sizeof(shared::BvhDispatch) == 32);
static_assert(sizeof(shared::BvhRefitDispatch) == 32);

// The tree of a BVH over n primitives: nodes depth first (root 0, children
// adjacent), and each slot's index in the caller's array (a leaf's `first`
// and `count` are slots).
struct BvhTree {
    HugeArray<shared::BvhNode> nodes;
    HugeArray<uint32_t> slot_index;
    uint32_t depth = 0; // of the deepest leaf, root = 0; at most BVH_MAX_DEPTH
};

// Builds the tree over primitives 0 .. n - 1 with box_of(i) their
// (conservative) boxes, on `threads` threads (0: every core), as build_bvh
// below states; box_of is called from all of them at once. Every
// primitive is in exactly one leaf.
BvhTree build_bvh_tree(size_t n, const std::function<shared::BvhBox(size_t)>& box_of, unsigned threads = 0);

// A built BVH over triangles: nodes depth first (root 0, children adjacent), the triangles
// in slot order, and each slot's index in the caller's array.
// Memory: 36 + 4 bytes per triangle, and 32 per node: fewer than 2 n nodes
// for n triangles (a leaf holds 1 to BVH_MAX_LEAF of them); the node array
// keeps its reservation of 2n - 1 nodes of address space, of which only
// the nodes written are resident. The build's working set is one 32-byte
// Primitive per triangle, and the nodes of a subtree built on another
// thread until they are appended (about half the tree's on two threads).
struct BvhData {
    HugeArray<shared::BvhNode> nodes;
    HugeArray<Triangle3D> triangles;    // slot order
    HugeArray<uint32_t> triangle_index; // slot -> index in the caller's array
    uint32_t depth = 0;                 // of the deepest leaf, root = 0; at most BVH_MAX_DEPTH
};

// Builds the BVH of `triangles` (finite coordinates; the caller validates)
// on `threads` threads (0: every core). Any triangle, degenerate or not, is
// in exactly one leaf. Binned SAH with 16 bins on the largest centroid axis,
// and for ranges of up to 16 triangles SAH over every split of their order
// along that axis (a sweep; with 32-byte primitives binned in vector lanes,
// 0.148-0.160 -> 0.098-0.113 s of build for the 998,000-triangle sphere on
// two threads, BENCHMARKS.md); below depth 28 the split is SAH's,
// from there on the median of the largest centroid axis, so that depth stays
// within 28 + 32 (BVH_MAX_DEPTH).
BvhData build_bvh(std::span<const Triangle3D> triangles, unsigned threads = 0);

// A built BVH over 2D segments (the broad phase of the 2D queries): the
// same tree, each segment's box in the plane z = 0 (bvh_segment2d_box), the
// segments in slot order. Memory: 16 + 4 bytes per segment, 32 per node.
struct Bvh2D {
    HugeArray<shared::BvhNode> nodes;
    HugeArray<Segment2D> segments;     // slot order
    HugeArray<uint32_t> segment_index; // slot -> index in the caller's array
    uint32_t depth = 0;
};

Bvh2D build_bvh_2d(std::span<const Segment2D> segments, unsigned threads = 0);

// Every node index, each parent before its children (a walk from the root:
// the node arrays need not be in that order).
HugeArray<uint32_t> nodes_parents_first(std::span<const shared::BvhNode> nodes);

// Refit: the same tree over moved triangles (same count, same order as the
// build's input: `triangles[i]` replaces the build's triangle i). Writes each
// slot's triangle and every node's box (leaves from their padded triangle
// boxes, inner nodes from their children, in any node order),
// in place: host vectors or a mapped device buffer. O(nodes + triangles).
void refit_bvh(std::span<shared::BvhNode> nodes, std::span<Triangle3D> slot_triangles,
               std::span<const uint32_t> triangle_index, std::span<const Triangle3D> triangles);

} // namespace vkisect::detail
