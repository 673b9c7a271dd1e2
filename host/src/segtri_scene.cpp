// Backend-independent parts of the triangle scenes.
#include "segtri_scene_common.hpp"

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

} // namespace detail

bool bvh_pays_off(uint64_t segments, uint64_t triangles)
{
    // Measured crossover (BENCHMARKS.md, "BVH or all pairs"): below these
    // sizes the all-pairs kernels answer first.
    return triangles >= 64 && segments * triangles >= (uint64_t(1) << 20);
}

} // namespace vkisect
