// Backend-independent parts of the triangle scenes.
#include "segtri_scene_common.hpp"
#include "spatial_order.hpp"

#include <vkisect/error.hpp>

#include <string>
#include <type_traits>

namespace vkisect {

namespace detail {

void validate_segments(const SceneQuery& query)
{
    validate(SegTriQuery{query.segments, {}, query.rays});
}

BvhData build_scene_bvh(std::span<const Triangle3D> triangles, unsigned threads)
{
    validate(SegTriQuery{{}, triangles, false});
    return build_bvh(triangles, threads);
}

void validate_refit(std::span<const Triangle3D> triangles, uint64_t scene_triangles)
{
    if (triangles.size() != scene_triangles) {
        throw Error(ErrorCode::invalid_input, "refit: the scene holds " + std::to_string(scene_triangles) +
                                                  " triangles, the refit gives " + std::to_string(triangles.size()));
    }
    validate(SegTriQuery{{}, triangles, false});
}

std::vector<Triangle3D> triangles_of(const IndexedMesh& mesh)
{
    if (mesh.vertex_stride < 12 || mesh.vertex_stride % 4 != 0) {
        throw Error(ErrorCode::invalid_input, "IndexedMesh: vertex_stride is " + std::to_string(mesh.vertex_stride) +
                                                  " bytes; it must be a multiple of 4, at least 12");
    }
    if (mesh.indices.size() % 3 != 0) {
        throw Error(ErrorCode::invalid_input, "IndexedMesh: " + std::to_string(mesh.indices.size()) +
                                                  " indices are not a whole number of triangles");
    }
    const size_t stride = mesh.vertex_stride / 4;
    const size_t vertices = mesh.vertices.size() < 3 ? 0 : (mesh.vertices.size() - 3) / stride + 1;
    std::vector<Triangle3D> out(mesh.indices.size() / 3);
    float* f = reinterpret_cast<float*>(out.data());
    static_assert(sizeof(Triangle3D) == 9 * sizeof(float));
    for (size_t k = 0; k < mesh.indices.size(); ++k) {
        const uint32_t v = mesh.indices[k];
        if (v >= vertices) {
            throw Error(ErrorCode::invalid_input, "IndexedMesh: indices[" + std::to_string(k) + "] is " +
                                                      std::to_string(v) + ", past the " + std::to_string(vertices) +
                                                      " vertices");
        }
        for (size_t c = 0; c < 3; ++c) {
            f[3 * k + c] = mesh.vertices[v * stride + c];
        }
    }
    return out;
}

SceneInfo scene_info(const BvhData& bvh, double build_seconds)
{
    SceneInfo info;
    info.triangles = bvh.triangles.size();
    info.nodes = bvh.nodes.size();
    info.depth = bvh.depth;
    info.bytes = bvh.triangles.size() * (sizeof(Triangle3D) + sizeof(uint32_t)) +
                 bvh.nodes.size() * sizeof(shared::BvhNode);
    info.build_seconds = build_seconds;
    return info;
}

namespace {

// validate, then run(query) on the segments in spatial order (on scenes of
// spatial_order_min_primitives triangles or more) with the answer mapped
// back to the caller's order: records by their seg, else one per segment.
template <class Run> auto in_spatial_order(const SceneInfo& info, unsigned threads, const SceneQuery& query, Run&& run)
{
    validate_segments(query);
    if (info.triangles < spatial_order_min_primitives) {
        return run(query);
    }
    const SpatiallyOrdered<Segment3D> ordered(query.segments, query.rays, threads);
    const auto answer = run(SceneQuery{ordered.elements, query.rays});
    if constexpr (std::is_same_v<std::decay_t<decltype(answer)>, std::vector<SegTriHit>>) {
        return ordered.records<&SegTriHit::seg>(answer);
    } else {
        return ordered.per_element(answer);
    }
}

} // namespace

std::vector<SegTriHit> SpatiallyOrderedScene::hits(const SceneQuery& query, const QueryOptions& options)
{
    return in_spatial_order(info(), host_threads(), query,
                            [&](const SceneQuery& q) { return ordered_hits(q, options); });
}

std::vector<SegTriHit> SpatiallyOrderedScene::closest(const SceneQuery& query, const QueryOptions& options)
{
    return in_spatial_order(info(), host_threads(), query,
                            [&](const SceneQuery& q) { return ordered_closest(q, options); });
}

std::vector<uint32_t> SpatiallyOrderedScene::any(const SceneQuery& query, const QueryOptions& options)
{
    return in_spatial_order(info(), host_threads(), query,
                            [&](const SceneQuery& q) { return ordered_any(q, options); });
}

std::vector<uint32_t> SpatiallyOrderedScene::count(const SceneQuery& query, const QueryOptions& options)
{
    return in_spatial_order(info(), host_threads(), query,
                            [&](const SceneQuery& q) { return ordered_count(q, options); });
}

} // namespace detail

bool bvh_pays_off(std::string_view backend, uint64_t segments, uint64_t triangles)
{
    // tools/bench/probes/accel_crossover.cpp: the C++ traversal beat the
    // C++ all-pairs loop at every size measured (16 to 4096 triangles, 64
    // to 16384 segments); the all-pairs kernels on lavapipe, which hold 16
    // to 32 segments per invocation against each triangle, stay ahead for
    // many segments against few triangles.
    if (backend == "cpu") {
        return triangles >= 16;
    }
    return triangles >= 1024 || (triangles >= 256 && segments <= 1024) || (triangles >= 16 && segments <= 256);
}

} // namespace vkisect
