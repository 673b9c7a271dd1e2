// What the CPU and GPU 2D backends share about the broad phase: the choice
// (QueryOptions::accel), the BVH of a query's B side and the pairs each A
// element takes (bvh_traversal.hpp's Seg2DPairFilter).
#pragma once

#include "bvh_build.hpp"
#include "bvh_traversal.hpp"
#include "spatial_order.hpp"

#include <vkisect/seg2d.hpp>

#include <chrono>
#include <string_view>

namespace vkisect::detail {

// The B side of a query: B, or A itself for within().
inline std::span<const Segment2D> b_side(const Seg2DQuery& query)
{
    return query.self ? query.a : query.b;
}

// Whether `backend` ("gpu", "cpu") answers `query` through the broad phase.
inline bool use_broad_phase(std::string_view backend, const Seg2DQuery& query, const QueryOptions& options)
{
    switch (options.accel) {
    case Accel::all_pairs: return false;
    case Accel::bvh: return true;
    case Accel::automatic: break;
    }
    return seg2d_broad_phase_pays_off(backend, query.a.size(), b_side(query).size());
}

// The pairs of A element i: as the query's hits and count take them, or
// (closest) every B element but i itself in a self query; decided in the
// options' precision.
inline Seg2DPairFilter pair_filter(const Seg2DQuery& query, const QueryOptions& options, size_t i, bool closest)
{
    return Seg2DPairFilter{static_cast<uint32_t>(i), query.self, closest, options.precision == Precision::exact};
}

// The BVH of the query's B side, and the host seconds its build took.
struct BroadPhaseBuild {
    Bvh2D bvh;
    double seconds = 0;
};

inline BroadPhaseBuild build_broad_phase(const Seg2DQuery& query, unsigned threads)
{
    const auto start = std::chrono::steady_clock::now();
    BroadPhaseBuild b;
    b.bvh = build_bvh_2d(b_side(query), threads);
    b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return b;
}

// QueryStats::build_seconds, once the query has run (running resets the stats).
inline void report_build(const QueryOptions& options, double seconds)
{
    if (options.stats != nullptr) {
        options.stats->build_seconds = seconds;
    }
}

// closest() through the broad phase, `run(q)`, with A in spatial order
// (spatial_order.hpp: 1M rays against 100k walls 1.2 to 1.45 times faster,
// BENCHMARKS.md) and the records in the caller's. A self query keeps its
// order (the kernels leave out the pair (i, i) by an element's position),
// and so does a query against a small B (spatial_order_min_primitives).
// The order is computed on `threads` threads (0: every core).
template <class Run> std::vector<Hit2D> closest_in_spatial_order(const Seg2DQuery& query, unsigned threads, Run&& run)
{
    if (query.self || query.b.size() < spatial_order_min_primitives) {
        return run(query);
    }
    const SpatiallyOrdered<Segment2D> a(query.a, query.a_rays, threads);
    return a.records<&Hit2D::a>(run(Seg2DQuery::between(a.elements, query.b, query.a_rays)));
}

inline Bvh2DView view_of(const Bvh2D& bvh)
{
    return Bvh2DView{bvh.nodes.data(), bvh.segments.data(), bvh.segment_index.data(),
                     static_cast<uint32_t>(bvh.nodes.size())};
}

} // namespace vkisect::detail
