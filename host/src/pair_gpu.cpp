#include "pair_gpu.hpp"

#include "gpu_buffer.hpp"
#include "shared_types.hpp"

#include <algorithm>
#include <cstring>
#include <optional>

namespace vkisect::detail {
namespace {

constexpr uint32_t workgroup_size = 64; // local_size_x of every pair kernel
constexpr uint64_t default_pairs_per_dispatch = uint64_t(1) << 28;
constexpr uint64_t count_bytes = sizeof(uint32_t);

} // namespace

// The buffers and state of one query.
struct PairGpu::Run {
    const PairInput* input = nullptr;
    GpuBuffer a;
    std::optional<GpuBuffer> b_own; // absent for self queries
    GpuBuffer per_a;                // one record per A element of a tile
    GpuBuffer output;               // hits or kinds of a tile (sub-range)
    uint64_t max_binding = 0;
    const GpuBuffer& b() const { return b_own ? *b_own : a; }

    VkDescriptorBufferInfo a_range(const PairTile& t) const
    {
        return a.range(t.a_begin * input->a_bytes, t.a_count * input->a_bytes);
    }
    VkDescriptorBufferInfo b_range(const PairTile& t) const
    {
        const uint64_t b_bytes = input->self ? input->a_bytes : input->b_bytes;
        return b().range(t.b_begin * b_bytes, t.b_count * b_bytes);
    }
};

namespace {

GpuBuffer upload(Context::Impl& ctx, const void* data, uint64_t bytes)
{
    GpuBuffer buffer(ctx, bytes);
    if (bytes != 0) {
        std::memcpy(buffer.data(), data, bytes);
    }
    return buffer;
}

shared::PairDispatch push_constants(const PairInput& input, const PairTile& tile, uint32_t extra_flags)
{
    shared::PairDispatch pc{};
    pc.a_first = static_cast<uint32_t>(tile.a_begin);
    pc.a_begin = 0;
    pc.a_count = static_cast<uint32_t>(tile.a_count);
    pc.b_first = static_cast<uint32_t>(tile.b_begin);
    pc.b_count = static_cast<uint32_t>(tile.b_count);
    pc.flags = extra_flags | input.flags | (input.self ? shared::PAIR_FLAG_SELF : 0u);
    return pc;
}

void dispatch(Context::Impl& ctx, const PairKernel& kernel, std::span<const VkDescriptorBufferInfo> bindings,
              const shared::PairDispatch& pc)
{
    ComputePipeline& p = ctx.pipeline(kernel.pipeline_id, kernel.spirv, static_cast<uint32_t>(bindings.size()), sizeof pc);
    ctx.bind(p, bindings);
    uint32_t groups = (pc.a_count - pc.a_begin + workgroup_size - 1) / workgroup_size;
    ctx.submit_and_wait([&](VkCommandBuffer cb) {
        ctx.vk.vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
        ctx.vk.vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &p.set, 0, nullptr);
        ctx.vk.vkCmdPushConstants(cb, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
        ctx.vk.vkCmdDispatch(cb, groups, 1, 1);
    });
}

} // namespace

bool PairGpu::run(const PairInput& input, const PairShape& shape, const QueryOptions& options,
                  const std::function<void(Run&, const PairTile&)>& per_tile)
{
    std::lock_guard lock(ctx_.query_mutex);
    const size_t messages_before = ctx_.message_count();
    const VkPhysicalDeviceLimits& limits = ctx_.properties.limits;
    TilingLimits tiling_limits{};
    tiling_limits.max_binding_bytes = limits.maxStorageBufferRange;
    if (options.max_binding_bytes != 0) {
        tiling_limits.max_binding_bytes = std::min<uint64_t>(tiling_limits.max_binding_bytes, options.max_binding_bytes);
    }
    tiling_limits.max_workgroups_x = limits.maxComputeWorkGroupCount[0];
    tiling_limits.max_pairs_per_dispatch =
        options.max_pairs_per_dispatch != 0 ? options.max_pairs_per_dispatch : default_pairs_per_dispatch;
    tiling_limits.workgroup_size = workgroup_size;
    tiling_limits.max_b_per_dispatch = default_max_b_per_dispatch;
    PairTiling plan = plan_pair_tiles(input.n_a, input.n_b, input.self, shape, tiling_limits);
    if (plan.tiles.empty()) {
        return false;
    }

    Run r;
    r.input = &input;
    r.max_binding = tiling_limits.max_binding_bytes;
    r.a = upload(ctx_, input.a, input.n_a * input.a_bytes);
    if (!input.self) {
        r.b_own = upload(ctx_, input.b, input.n_b * input.b_bytes);
    }
    r.per_a = GpuBuffer(ctx_, plan.a_tile * shape.per_a_bytes);
    if (shape.dense_pairs) {
        r.output = GpuBuffer(ctx_, plan.a_tile * plan.b_tile * sizeof(uint32_t));
    }

    uint64_t done = 0;
    for (const PairTile& tile : plan.tiles) {
        per_tile(r, tile);
        done += tile.a_count * tile.b_count;
        if (options.progress) {
            options.progress(done, plan.tested_pairs);
        }
    }
    ctx_.throw_if_new_messages(messages_before);
    return plan.several_b_tiles;
}

void PairGpu::per_a(const PairInput& input, const PairKernel& kernel, uint64_t record_bytes, void* out,
                    const QueryOptions& options)
{
    const PairShape shape{input.a_bytes, input.b_bytes, record_bytes, 0, false};
    run(input, shape, options, [&](Run& r, const PairTile& tile) {
        const VkDescriptorBufferInfo bindings[] = {r.a_range(tile), r.b_range(tile),
                                                   r.per_a.range(0, tile.a_count * record_bytes)};
        uint32_t flags = tile.first_b_tile ? 0u : shared::PAIR_FLAG_ACCUMULATE;
        dispatch(ctx_, kernel, bindings, push_constants(input, tile, flags));
        // The per-A buffer holds this A range's results so far.
        std::memcpy(static_cast<std::byte*>(out) + tile.a_begin * record_bytes, r.per_a.data(),
                    tile.a_count * record_bytes);
    });
}

bool PairGpu::hits(const PairInput& input, const PairKernel& count, const PairKernel& fill, uint64_t record_bytes,
                   const std::function<void(const void* records, uint64_t count)>& on_records,
                   const QueryOptions& options)
{
    const PairShape shape{input.a_bytes, input.b_bytes, count_bytes, record_bytes, false};
    return run(input, shape, options, [&](Run& r, const PairTile& tile) {
        const VkDescriptorBufferInfo count_bindings[] = {r.a_range(tile), r.b_range(tile),
                                                         r.per_a.range(0, tile.a_count * count_bytes)};
        dispatch(ctx_, count, count_bindings, push_constants(input, tile, 0));
        // Exclusive offsets in place; a tile holds at most
        // max(max_pairs_per_dispatch, 64 * b_tile) < 2^32 hits.
        uint32_t* offsets = r.per_a.as<uint32_t>();
        std::vector<uint32_t> counts(offsets, offsets + tile.a_count);
        uint32_t running = 0;
        for (uint64_t i = 0; i < tile.a_count; ++i) {
            offsets[i] = running;
            running += counts[i];
        }
        const uint64_t capacity = r.max_binding / record_bytes; // >= b_tile >= any one count
        uint64_t begin = 0;
        while (begin < tile.a_count) {
            uint64_t end = begin;
            uint64_t n_hits = 0;
            while (end < tile.a_count && n_hits + counts[end] <= capacity) {
                n_hits += counts[end];
                ++end;
            }
            if (n_hits > 0) {
                if (r.output.size() < n_hits * record_bytes) {
                    uint64_t grown = std::max<uint64_t>(n_hits, 2 * r.output.size() / record_bytes);
                    r.output = GpuBuffer(ctx_, std::min(capacity, grown) * record_bytes);
                }
                shared::PairDispatch pc = push_constants(input, tile, 0);
                pc.a_begin = static_cast<uint32_t>(begin);
                pc.a_count = static_cast<uint32_t>(end);
                pc.out_base = offsets[begin];
                const VkDescriptorBufferInfo fill_bindings[] = {r.a_range(tile), r.b_range(tile),
                                                                r.per_a.range(0, tile.a_count * count_bytes),
                                                                r.output.range(0, n_hits * record_bytes)};
                dispatch(ctx_, fill, fill_bindings, pc);
                on_records(r.output.data(), n_hits);
            }
            begin = end;
        }
    });
}

void PairGpu::pairs(const PairInput& input, const PairKernel& kernel,
                    const std::function<void(const PairTile& tile, const uint32_t* kinds)>& on_tile,
                    const QueryOptions& options)
{
    const PairShape shape{input.a_bytes, input.b_bytes, count_bytes, 0, true};
    run(input, shape, options, [&](Run& r, const PairTile& tile) {
        const VkDescriptorBufferInfo bindings[] = {
            r.a_range(tile), r.b_range(tile), r.per_a.range(0, tile.a_count * count_bytes),
            r.output.range(0, tile.a_count * tile.b_count * sizeof(uint32_t))};
        dispatch(ctx_, kernel, bindings, push_constants(input, tile, 0));
        on_tile(tile, r.output.as<const uint32_t>());
    });
}

} // namespace vkisect::detail
