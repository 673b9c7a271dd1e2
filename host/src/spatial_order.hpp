// Query elements in spatial order, for the BVH queries: consecutive
// elements then walk the same parts of the tree, which keeps the CPU's
// caches warm (the C++ traversal waits on node loads) and the lanes of a
// SIMD group (lavapipe's 8 per vector, a GPU's subgroup) on the same nodes.
// On the 1M-segment sphere workload this made the queries 1.2 to 1.5
// times faster on both backends (closest 1.2 to 1.4; BENCHMARKS.md, "3D
// scenes"). The 2D groups (seg2d_groups.hpp) take their elements in this
// order too.
#pragma once

#include "huge_pages.hpp"
#include "parallel_rows.hpp"

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <glm/glm.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace vkisect::detail {

// Queries through a tree of fewer primitives keep their order: the tree
// stays in cache, and sorting costs more than it gains. 1M sphere-workload
// segments, closest on the CPU scene (BENCHMARKS.md): ordered 0.27 -> 0.31 s
// at 80 triangles, 0.39 -> 0.48 s at 9,800, 0.42 -> 0.42 s at 39,600 (the
// GPU scene 0.63 -> 0.59 s there), 0.51 -> 0.47 s at 159,600.
constexpr uint64_t spatial_order_min_primitives = 32768;

// The indices 0 .. n - 1 of `points` in the order of their Morton codes
// (Morton 1966: 24 bits over the points' bounds, interleaved over the axes
// along which they differ, x's bit above y's above z's: 8 bits per axis
// in 3D, 12 for points in a plane z = 0, a 2D set's), ties in index order
// (a stable radix sort). NaN coordinates sort as the bounds' low corner.
// O(n) time, 16 bytes per point of scratch, on up to `threads` threads (0:
// every core; parallel_parts: from 65,536 points on); the order is the same
// on any number.
HugeArray<uint32_t> morton_order(std::span<const glm::vec3> points, unsigned threads = 0);

// The elements' indices in the Morton order of a point of each: a
// segment's midpoint, a ray's origin (rays from nearby origins share the
// top of the tree whatever their directions: 200,000 rays against 100k 2D
// walls, closest, 1.07 times faster by origin than by midpoint on the CPU
// backend and 1.10 times on the GPU backend; BENCHMARKS.md).
HugeArray<uint32_t> spatial_order(std::span<const Segment3D> elements, bool rays, unsigned threads = 0);
HugeArray<uint32_t> spatial_order(std::span<const Segment2D> elements, bool rays, unsigned threads = 0);

// A query's elements in spatial order, and the way back to the caller's
// order: a query runs on `elements`, whose element k is the caller's
// order[k], and its results, per element or records naming elements by
// position, are mapped back here. Scratch while the query runs: the copy
// and 4 bytes per element (28 in all for a 3D segment, 20 in 2D); before
// the copy, 32 per element while the order is sorted; while records are
// put back in order, 8 per element and a second copy of the records.
template <class Element>
struct SpatiallyOrdered {
    HugeArray<uint32_t> order; // position k -> the caller's index
    HugeArray<Element> elements;
    unsigned threads; // as given (0: every core): the mapping back runs on as many

    // On `threads` threads (0: every core), as spatial_order.
    SpatiallyOrdered(std::span<const Element> in, bool rays, unsigned thread_count)
        : order(spatial_order(in, rays, thread_count)), elements(huge_vector<Element>(in.size())), threads(thread_count)
    {
        for_each_part(order.size(), parallel_parts(order.size(), threads), [&](unsigned, size_t begin, size_t end) {
            for (size_t k = begin; k < end; ++k) {
                elements[k] = in[order[k]];
            }
        });
    }

    // One value per element, in the caller's order.
    template <class T>
    std::vector<T> per_element(const std::vector<T>& by_position) const
    {
        std::vector<T> out = huge_result<T>(by_position.size());
        for_each_part(by_position.size(), parallel_parts(by_position.size(), threads),
                      [&](unsigned, size_t begin, size_t end) {
                          for (size_t k = begin; k < end; ++k) {
                              out[order[k]] = by_position[k]; // a permutation: the parts write apart
                          }
                      });
        return out;
    }

    // Records whose field `Index` names an element by position, renamed and
    // in the caller's element order; one element's records keep their order
    // (a stable counting sort).
    template <auto Index, class Record> std::vector<Record> records(const std::vector<Record>& by_position) const
    {
        HugeArray<size_t> first = huge_vector<size_t>(order.size() + 1);
        for (const Record& h : by_position) {
            ++first[order[h.*Index] + 1];
        }
        for (size_t i = 1; i < first.size(); ++i) {
            first[i] += first[i - 1];
        }
        std::vector<Record> out = huge_result<Record>(by_position.size());
        for (Record h : by_position) {
            h.*Index = order[h.*Index];
            out[first[h.*Index]++] = h;
        }
        return out;
    }
};

} // namespace vkisect::detail
