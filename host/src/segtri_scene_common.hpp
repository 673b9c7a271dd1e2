// What the CPU and GPU scenes share: validation, the build, SceneInfo.
#pragma once

#include "bvh_build.hpp"

#include <vkisect/scene.hpp>

#include <chrono>

namespace vkisect::detail {

// Throws Error(invalid_input) for NaN or Inf in the segments ("segments[3].z1
// is NaN") or more than 2^32 - 1 of them.
void validate_segments(const SceneQuery& query);

// Validates the triangles (as validate_segments) and builds their BVH.
BvhData build_scene_bvh(std::span<const Triangle3D> triangles, unsigned threads);

SceneInfo scene_info(const BvhData& bvh, double build_seconds);

// make_cpu_scene with a wide tree of `wide_width` children per node
// (bvh_wide.hpp), for the tests of both traversals: wide_bvh_narrow, or
// wide_bvh_avx2 where cpu_has_avx2 (make_cpu_scene takes cpu_wide_width);
// throws Error(invalid_input) for another width.
std::unique_ptr<SegTriScene> make_cpu_scene_of_width(std::span<const Triangle3D> triangles, unsigned threads,
                                                     uint32_t wide_width);

// The triangles of an indexed mesh; throws Error(invalid_input) for a bad
// stride, an index count not a multiple of 3, or an index past the vertices.
std::vector<Triangle3D> triangles_of(const IndexedMesh& mesh);

// Validates the triangles of a refit: finite, and as many as the scene holds.
void validate_refit(std::span<const Triangle3D> triangles, uint64_t scene_triangles);

// Whether `backend` ("gpu", "cpu") answers `query` through a BVH built for
// it (options.accel).
inline bool use_bvh(std::string_view backend, const SegTriQuery& query, const QueryOptions& options)
{
    switch (options.accel) {
    case Accel::all_pairs: return false;
    case Accel::bvh: return true;
    case Accel::automatic: break;
    }
    return bvh_pays_off(backend, query.segments.size(), query.triangles.size());
}

// The scenes' public queries: each validates the caller's segments, runs
// the backend's query on them in spatial order (spatial_order.hpp), and
// answers in the caller's order (scenes of spatial_order_min_primitives
// triangles or more; smaller ones keep the caller's order). A backend implements the ordered_*
// queries over `ordered`, the segments in that order: their per-segment
// results and records' seg fields are positions in it, which these map back.
class SpatiallyOrderedScene : public SegTriScene {
public:
    std::vector<SegTriHit> hits(const SceneQuery& query, const QueryOptions& options) final;
    std::vector<SegTriHit> closest(const SceneQuery& query, const QueryOptions& options) final;
    std::vector<uint32_t> any(const SceneQuery& query, const QueryOptions& options) final;
    std::vector<uint32_t> count(const SceneQuery& query, const QueryOptions& options) final;

protected:
    virtual std::vector<SegTriHit> ordered_hits(const SceneQuery& ordered, const QueryOptions& options) = 0;
    virtual std::vector<SegTriHit> ordered_closest(const SceneQuery& ordered, const QueryOptions& options) = 0;
    virtual std::vector<uint32_t> ordered_any(const SceneQuery& ordered, const QueryOptions& options) = 0;
    virtual std::vector<uint32_t> ordered_count(const SceneQuery& ordered, const QueryOptions& options) = 0;
    // The threads the host's part of a query runs on (the spatial order;
    // a CPU scene's walks): 0 for every core.
    virtual unsigned host_threads() const { return 0; }
};

struct SceneTimer {
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    double seconds() const
    {
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }
};

} // namespace vkisect::detail
