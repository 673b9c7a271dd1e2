// The GPU scene's device buffers, for the record API (vkisect::Recorder),
// which records refits and queries of a scene into an engine's command
// buffer.
#pragma once

#include "context_impl.hpp"

#include <vkisect/scene.hpp>

#include <cstdint>
#include <span>
#include <utility>

namespace vkisect::detail {

struct GpuSceneView {
    VkDescriptorBufferInfo nodes, triangles, triangle_index, levels;
    uint32_t triangle_count = 0;
    uint32_t node_count = 0;
    uint32_t step_budget = 0; // node steps before a segment is left BVH_UNFINISHED
    uint64_t texels = 0;      // BvhDeviceQueries::texels(): the scene kernels' choice of reads
    const void* mapped_nodes = nullptr; // the nodes (BvhNode) as the host sees them: host-visible, mapped
    // A scene made for recorded builds (make_gpu_scene_for_recording): its
    // build buffers (lbvh_build.hpp); otherwise `recorded_build` is false.
    bool recorded_build = false;
    VkDescriptorBufferInfo build_input{}, build_work{}, build_box_tree{};
    // (first entry of `levels`, nodes), one per depth, the deepest first.
    std::span<const std::pair<uint32_t, uint32_t>> level_ranges;
};

// The buffers of `scene`, a GPU scene on `ctx`; otherwise throws
// Error(invalid_input) naming `call`.
GpuSceneView gpu_scene_view(SegTriScene& scene, const Context::Impl& ctx, const char* call);

} // namespace vkisect::detail
