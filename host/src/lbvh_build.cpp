#include "lbvh_build.hpp"

#include "bvh_build.hpp"
#include "kernels.hpp"

#include <array>
#include <utility>

namespace vkisect::detail {
namespace shared_lbvh {
using namespace vkisect::shared;
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#include "common/lbvh_types.glsl"
#pragma GCC diagnostic pop
} // namespace shared_lbvh

namespace {

constexpr uint32_t workgroup_size = 64;

uint32_t groups_for(uint64_t invocations)
{
    return static_cast<uint32_t>((invocations + workgroup_size - 1) / workgroup_size);
}

} // namespace

static_assert(sizeof(shared_lbvh::LbvhDispatch) == 32);

uint64_t lbvh_work_bytes(uint32_t n)
{
    return uint64_t(shared_lbvh::lbvh_work_words(n)) * sizeof(uint32_t);
}

uint64_t lbvh_box_tree_bytes(uint32_t n)
{
    return uint64_t(shared_lbvh::lbvh_box_entries(n)) * 6 * sizeof(float);
}

void record_lbvh_build(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const LbvhBuffers& buffers,
                       uint32_t n)
{
    const std::array<VkDescriptorBufferInfo, 6> bindings{buffers.triangles,      buffers.work,
                                                         buffers.nodes,          buffers.slot_triangles,
                                                         buffers.triangle_index, buffers.box_tree};
    auto dispatch = [&](const PairKernel& kernel, uint32_t groups, uint32_t shift = 0, uint32_t flip = 0) {
        shared_lbvh::LbvhDispatch pc{};
        pc.count = n;
        pc.shift = shift;
        pc.flip = flip;
        if (groups != 0) {
            record_dispatch(ctx, cb, arena, kernel, bindings, &pc, sizeof pc, groups);
        }
    };
    const uint32_t blocks = shared_lbvh::lbvh_blocks(n);
    dispatch(lbvh_bounds_kernel, 1);
    dispatch(lbvh_morton_kernel, groups_for(n));
    for (uint32_t pass = 0; pass < shared_lbvh::LBVH_SORT_PASSES; ++pass) {
        const uint32_t shift = 4 * pass;
        const uint32_t flip = pass % 2;
        dispatch(lbvh_sort_count_kernel, blocks, shift, flip);
        dispatch(lbvh_sort_scan_kernel, 1, shift, flip);
        dispatch(lbvh_sort_scatter_kernel, blocks, shift, flip);
    }
    dispatch(lbvh_hierarchy_kernel, groups_for(n - 1));
    dispatch(lbvh_leaves_kernel, groups_for(n));
    const uint32_t levels = shared_lbvh::lbvh_box_levels(n);
    for (uint32_t level = 1; level < levels; ++level) {
        dispatch(lbvh_box_level_kernel, groups_for(shared_lbvh::lbvh_box_level_size(n, level)), level);
    }
    dispatch(lbvh_fit_kernel, groups_for(n - 1));
}

uint32_t bvh_depth(const shared::BvhNode* nodes, uint64_t node_count)
{
    if (node_count == 0) {
        return 0;
    }
    uint32_t deepest = 0;
    std::vector<std::pair<uint32_t, uint32_t>> stack{{0u, 0u}}; // (node, depth)
    while (!stack.empty()) {
        auto [i, depth] = stack.back();
        stack.pop_back();
        deepest = std::max(deepest, depth);
        if (nodes[i].count == 0) {
            stack.emplace_back(nodes[i].first, depth + 1);
            stack.emplace_back(nodes[i].first + 1, depth + 1);
        }
    }
    return deepest;
}

} // namespace vkisect::detail
