// The device build of a scene's BVH (shaders/lbvh_build.comp: an LBVH),
// recorded into a command buffer: by the GPU scene (host API) and by
// Recorder::scene_build (an engine's command buffer).
#pragma once

#include "bvh_build.hpp"
#include "context_impl.hpp"
#include "pair_gpu.hpp"
#include "shared_types.hpp"

#include <cstdint>
#include <vector>

namespace vkisect::detail {

// The build's buffers: the triangles in input order (9 floats each), the
// work buffer (lbvh_work_bytes) and the box tree (lbvh_box_tree_bytes),
// and the scene's nodes (2n - 1 BvhNode), triangles in slot order and slot
// -> triangle index, which it writes.
struct LbvhBuffers {
    VkDescriptorBufferInfo triangles, work, nodes, slot_triangles, triangle_index, box_tree;
};

// Bytes of the work buffer for n >= 1 triangles (about 32 per triangle),
// and of the box tree (about 48 per triangle).
uint64_t lbvh_work_bytes(uint32_t n);
uint64_t lbvh_box_tree_bytes(uint32_t n);

// Records the build of n >= 1 triangles: 29 dispatches and one per level of
// the box tree (ceil(log2 n)), a compute-to-compute barrier after each. Call
// with the context's query mutex held.
void record_lbvh_build(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const LbvhBuffers& buffers,
                       uint32_t n);

// The depth of the deepest leaf of a tree in bvh_types.glsl's layout (any
// node order: children need not follow their parents), by a walk from the root.
uint32_t bvh_depth(const shared::BvhNode* nodes, uint64_t node_count);

} // namespace vkisect::detail
