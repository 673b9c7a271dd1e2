// Query elements in spatial order, for the BVH queries: consecutive
// elements then walk the same parts of the tree, which keeps the CPU's
// caches warm (the C++ traversal waits on node loads) and the lanes of a
// SIMD group (lavapipe's 8 per vector, a GPU's subgroup) on the same nodes.
// On the 1M-segment sphere workload this made the closest query 1.5 times
// faster on both backends (BENCHMARKS.md, "3D scenes"). The 2D groups
// (seg2d_groups.hpp) take their elements in this order too.
#pragma once

#include <vkisect/segtri.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace vkisect::detail {

// The indices 0 .. n - 1 of `points` in the order of their Morton codes
// (10 bits per axis, interleaved, over the points' bounds; Morton 1966),
// ties in index order (a stable radix sort). Points in a plane z = 0 (2D
// elements) get the 2D order. NaN coordinates sort as the bounds' low
// corner. O(n) time, 16 bytes per point of scratch.
std::vector<uint32_t> morton_order(std::span<const glm::vec3> points);

// The segments' indices in the Morton order of their midpoints (a ray's
// midpoint is that of p0 and p1, the point it passes through).
std::vector<uint32_t> spatial_order(std::span<const Segment3D> segments);

} // namespace vkisect::detail
