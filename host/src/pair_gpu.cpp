#include "pair_gpu.hpp"

#include <algorithm>
#include <stdexcept>
#include <cstring>
#include <optional>

namespace vkisect::detail {
namespace {

// local_size_x of every pair kernel, and the fewest A elements a workgroup
// processes (kernels holding several per invocation cover more).
constexpr uint32_t workgroup_size = 64;
constexpr uint64_t default_pairs_per_dispatch = uint64_t(1) << 28;
constexpr uint64_t count_bytes = sizeof(uint32_t);
constexpr uint32_t sets_per_pool = 64;

GpuBuffer upload(Context::Impl& ctx, const void* data, uint64_t bytes)
{
    GpuBuffer buffer(ctx, bytes);
    if (bytes != 0) {
        std::memcpy(buffer.data(), data, bytes);
    }
    return buffer;
}

PairSpan whole(const GpuBuffer& b, VkDeviceSize offset, VkDeviceSize range) { return {b.handle(), offset, range}; }

} // namespace

DescriptorArena::~DescriptorArena()
{
    for (VkBufferView view : views_) {
        ctx_.vk.vkDestroyBufferView(ctx_.device, view, ctx_.allocator);
    }
    for (VkDescriptorPool pool : pools_) {
        ctx_.vk.vkDestroyDescriptorPool(ctx_.device, pool, ctx_.allocator);
    }
}

VkDescriptorSet DescriptorArena::allocate(VkDescriptorSetLayout layout)
{
    if (left_ == 0) {
        if (!pools_.empty() && current_ + 1 < pools_.size()) {
            ++current_;
        } else {
            const std::array<VkDescriptorPoolSize, 2> sizes{
                VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, sets_per_pool * max_kernel_bindings},
                VkDescriptorPoolSize{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, sets_per_pool * max_kernel_bindings}};
            VkDescriptorPoolCreateInfo info{};
            info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
            info.maxSets = sets_per_pool;
            info.poolSizeCount = static_cast<uint32_t>(sizes.size());
            info.pPoolSizes = sizes.data();
            pools_.reserve(pools_.size() + 1); // push_back cannot throw once the pool exists
            VkDescriptorPool pool = VK_NULL_HANDLE;
            VK_CHECK_ON(ctx_, ctx_.vk.vkCreateDescriptorPool(ctx_.device, &info, ctx_.allocator, &pool));
            pools_.push_back(pool);
            current_ = pools_.size() - 1;
        }
        left_ = sets_per_pool;
    }
    VkDescriptorSetAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    alloc.descriptorPool = pools_[current_];
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &layout;
    VkDescriptorSet set = VK_NULL_HANDLE;
    VK_CHECK_ON(ctx_, ctx_.vk.vkAllocateDescriptorSets(ctx_.device, &alloc, &set));
    --left_;
    return set;
}

VkBufferView DescriptorArena::texel_view(const VkDescriptorBufferInfo& range, VkFormat format)
{
    const VkPhysicalDeviceLimits& limits = ctx_.properties.limits;
    const VkDeviceSize texel_bytes = format == VK_FORMAT_R32G32B32A32_UINT ? 16 : 4;
    const VkDeviceSize texels = range.range / texel_bytes;
    if (range.offset % limits.minTexelBufferOffsetAlignment != 0 || texels == 0 ||
        texels > limits.maxTexelBufferElements) {
        throw std::logic_error("a texel binding's range is not aligned or exceeds maxTexelBufferElements");
    }
    VkBufferViewCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO;
    info.buffer = range.buffer;
    info.format = format;
    info.offset = range.offset;
    info.range = texels * texel_bytes;
    views_.reserve(views_.size() + 1); // push_back cannot throw once the view exists
    VkBufferView view = VK_NULL_HANDLE;
    VK_CHECK_ON(ctx_, ctx_.vk.vkCreateBufferView(ctx_.device, &info, ctx_.allocator, &view));
    views_.push_back(view);
    return view;
}

void DescriptorArena::reset()
{
    for (VkBufferView view : views_) {
        ctx_.vk.vkDestroyBufferView(ctx_.device, view, ctx_.allocator);
    }
    views_.clear();
    for (VkDescriptorPool pool : pools_) {
        VK_CHECK_ON(ctx_, ctx_.vk.vkResetDescriptorPool(ctx_.device, pool, 0));
    }
    current_ = 0;
    left_ = pools_.empty() ? 0 : sets_per_pool;
}

shared::PairDispatch tile_push_constants(const PairSources& src, const PairTile& tile, uint32_t extra_flags)
{
    shared::PairDispatch pc{};
    pc.a_first = static_cast<uint32_t>(tile.a_begin);
    pc.a_begin = 0;
    pc.a_count = static_cast<uint32_t>(tile.a_count);
    pc.b_first = static_cast<uint32_t>(tile.b_begin);
    pc.b_count = static_cast<uint32_t>(tile.b_count);
    pc.flags = extra_flags | src.flags;
    return pc;
}

uint32_t b_rows_for(const PairKernel& kernel, const PairTile& tile)
{
    if (!kernel.spreads_b || kernel.fixed_groups != 0) {
        return 1;
    }
    const uint64_t a_groups = (tile.a_count + kernel.a_per_workgroup - 1) / kernel.a_per_workgroup;
    const uint64_t wanted = (target_workgroups + a_groups - 1) / std::max<uint64_t>(a_groups, 1);
    const uint64_t most = std::max<uint64_t>(tile.b_count / min_b_per_row, 1);
    return static_cast<uint32_t>(std::clamp<uint64_t>(wanted, 1, most));
}

void record_pair_tile(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const PairKernel& kernel,
                      const PairSources& src, const PairTile& tile, const shared::PairDispatch& pc, uint32_t b_rows)
{
    std::array<VkDescriptorBufferInfo, pair_binding_count> info{};
    auto set_range = [&](PairBinding b, const PairSpan& s, VkDeviceSize offset, VkDeviceSize range) {
        info[b] = {s.buffer, s.offset + offset, range};
    };
    set_range(bind_a, src.a, tile.a_begin * src.a_bytes, tile.a_count * src.a_bytes);
    set_range(bind_b, src.b, tile.b_begin * src.b_bytes, tile.b_count * src.b_bytes);
    set_range(bind_per_a, src.per_a, src.per_a_tile_local ? 0 : tile.a_begin * src.per_a_bytes,
              tile.a_count * src.per_a_bytes);
    set_range(bind_out, src.out, 0, src.out.range);
    set_range(bind_a_count, src.a_count, 0, sizeof(uint32_t));
    set_range(bind_b_count, src.b_count, 0, sizeof(uint32_t));
    set_range(bind_counter, src.counter, 0, sizeof(shared::HitCounter));
    // An empty range (a query with no A or no B element) is not a valid
    // descriptor: bind the 4-byte count instead, which the kernel then never
    // indexes (its count is 0).
    for (PairBinding b : {bind_a, bind_b, bind_per_a, bind_out}) {
        if (info[b].range == 0) {
            info[b] = info[bind_a_count];
        }
    }

    const uint32_t per_group = kernel.a_per_workgroup;
    uint32_t groups =
        kernel.fixed_groups != 0 ? kernel.fixed_groups : (pc.a_count - pc.a_begin + per_group - 1) / per_group;
    record_dispatch(ctx, cb, arena, kernel, info, &pc, sizeof pc, groups, b_rows);
}

void submit_dispatch(Context::Impl& ctx, DescriptorArena& arena, const PairKernel& kernel,
                     std::span<const VkDescriptorBufferInfo> bindings, const void* push_constants,
                     uint32_t push_constant_bytes, uint32_t groups_x, QueryStats* stats)
{
    ctx.submit_and_wait(
        [&](VkCommandBuffer cb) {
            record_dispatch(ctx, cb, arena, kernel, bindings, push_constants, push_constant_bytes, groups_x);
        },
        stats);
    if (stats != nullptr) {
        ++stats->dispatches;
    }
    arena.reset();
}

void record_dispatch(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const PairKernel& kernel,
                     std::span<const VkDescriptorBufferInfo> bindings, const void* push_constants,
                     uint32_t push_constant_bytes, uint32_t groups_x, uint32_t groups_y)
{
    if (bindings.size() > max_kernel_bindings) {
        throw std::logic_error("record_dispatch: more bindings than max_kernel_bindings");
    }
    const uint32_t binding_count = static_cast<uint32_t>(bindings.size());
    ComputePipeline& p = ctx.pipeline(kernel.pipeline_id, kernel.spirv, binding_count, push_constant_bytes,
                                      kernel.texel_bindings | kernel.word_texel_bindings);
    VkDescriptorSet set = arena.allocate(p.set_layout);
    std::array<VkWriteDescriptorSet, max_kernel_bindings> writes{};
    std::array<VkBufferView, max_kernel_bindings> views{};
    uint32_t n = 0;
    for (uint32_t b = 0; b < binding_count; ++b) {
        if (bindings[b].buffer == VK_NULL_HANDLE) {
            continue; // not used by this kernel
        }
        VkWriteDescriptorSet& w = writes[n++];
        w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        w.dstSet = set;
        w.dstBinding = b;
        w.descriptorCount = 1;
        if (((kernel.texel_bindings | kernel.word_texel_bindings) & (1u << b)) != 0) {
            views[b] =
                arena.texel_view(bindings[b], (kernel.texel_bindings & (1u << b)) != 0 ? VK_FORMAT_R32G32B32A32_UINT
                                                                                       : VK_FORMAT_R32_UINT);
            w.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
            w.pTexelBufferView = &views[b];
        } else {
            w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w.pBufferInfo = &bindings[b];
        }
    }
    ctx.vk.vkUpdateDescriptorSets(ctx.device, n, writes.data(), 0, nullptr);

    ctx.vk.vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
    ctx.vk.vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &set, 0, nullptr);
    ctx.vk.vkCmdPushConstants(cb, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_constant_bytes, push_constants);
    ctx.vk.vkCmdDispatch(cb, groups_x, groups_y, 1);
    // The next dispatch may read what this one wrote (per-A results
    // accumulated across B tiles, counts scanned into offsets) or overwrite
    // what it read (the scratch counts of the next tile).
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT;
    barrier.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT;
    ctx.vk.vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                                &barrier, 0, nullptr, 0, nullptr);
}

TilingLimits device_tiling_limits(const Context::Impl& ctx, const QueryOptions& options)
{
    const VkPhysicalDeviceLimits& limits = ctx.properties.limits;
    TilingLimits t{};
    t.max_binding_bytes = limits.maxStorageBufferRange;
    if (options.max_binding_bytes != 0) {
        t.max_binding_bytes = std::min<uint64_t>(t.max_binding_bytes, options.max_binding_bytes);
    }
    t.max_workgroups_x = limits.maxComputeWorkGroupCount[0];
    t.max_pairs_per_dispatch =
        options.max_pairs_per_dispatch != 0 ? options.max_pairs_per_dispatch : default_pairs_per_dispatch;
    t.workgroup_size = workgroup_size;
    t.max_b_per_dispatch = default_max_b_per_dispatch;
    t.max_texel_elements = limits.maxTexelBufferElements;
    if (options.max_texel_buffer_elements != 0) {
        t.max_texel_elements = std::min<uint64_t>(t.max_texel_elements, options.max_texel_buffer_elements);
    }
    return t;
}

// The buffers and state of one host-API query.
struct PairGpu::Run {
    PairSources src;
    GpuBuffer a;
    std::optional<GpuBuffer> b_own; // absent for self queries
    GpuBuffer sizes;                // uint n_a at 0, n_b at 256, a HitCounter at 512 (the finish kernels bind it; unread)
    GpuBuffer per_a;                // per-A results (all A) or a tile's scratch counts
    GpuBuffer output;               // kinds of a tile (pairs queries)
    uint64_t max_binding = 0;
    std::optional<DescriptorArena> arena;
};

void record_zero_fill(Context::Impl& ctx, VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize bytes)
{
    ctx.vk.vkCmdFillBuffer(cb, buffer, offset, bytes, 0);
    VkMemoryBarrier barrier{};
    barrier.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
    barrier.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_SHADER_READ_BIT;
    ctx.vk.vkCmdPipelineBarrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                                &barrier, 0, nullptr, 0, nullptr);
}

namespace {

// Counts one dispatch recorded into a submit of a query that wants its stats.
void count_dispatch(const QueryOptions& options)
{
    if (options.stats != nullptr) {
        ++options.stats->dispatches;
    }
}

// Records the dispatch of a per-A kernel (count, any, closest) for a tile:
// on its A range's first B tile the kernel writes the results, on later
// ones it combines with them (PAIR_FLAG_ACCUMULATE). A kernel that
// spreads_b over several workgroup rows always combines, atomically, so the
// first tile's range is zeroed first.
void record_per_a_tile(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const PairKernel& kernel,
                       const PairSources& src, const PairTile& tile)
{
    uint32_t flags = tile.first_b_tile ? 0u : shared::PAIR_FLAG_ACCUMULATE;
    const uint32_t rows = b_rows_for(kernel, tile);
    if (rows > 1 && tile.first_b_tile) {
        const VkDeviceSize offset = src.per_a.offset + (src.per_a_tile_local ? 0 : tile.a_begin * src.per_a_bytes);
        record_zero_fill(ctx, cb, src.per_a.buffer, offset, tile.a_count * src.per_a_bytes);
        flags |= shared::PAIR_FLAG_ACCUMULATE;
    }
    record_pair_tile(ctx, cb, arena, kernel, src, tile, tile_push_constants(src, tile, flags), rows);
}

} // namespace

bool PairGpu::run(const PairInput& input, const PairShape& shape, const QueryOptions& options,
                  const std::function<void(Run&, const PairTile&)>& per_tile)
{
    if (options.stats != nullptr) {
        *options.stats = QueryStats{};
        options.stats->device_timed = ctx_.timestamp_valid_bits != 0;
    }
    std::lock_guard lock(ctx_.query_mutex);
    const size_t messages_before = ctx_.message_count();
    TilingLimits tiling_limits = device_tiling_limits(ctx_, options);
    PairTiling plan = plan_pair_tiles(input.n_a, input.n_b, input.self, shape, tiling_limits);
    if (plan.tiles.empty()) {
        return false;
    }

    Run r;
    r.max_binding = tiling_limits.max_binding_bytes;
    r.arena.emplace(ctx_);
    r.a = upload(ctx_, input.a, input.n_a * input.a_bytes);
    if (!input.self) {
        r.b_own = upload(ctx_, input.b, input.n_b * input.b_bytes);
    }
    r.sizes = GpuBuffer(ctx_, 512 + sizeof(shared::HitCounter));
    const uint32_t n_b = static_cast<uint32_t>(input.self ? input.n_a : input.n_b);
    r.sizes.as<uint32_t>()[0] = static_cast<uint32_t>(input.n_a);
    r.sizes.as<uint32_t>()[64] = n_b;
    // Per-A queries keep every A element's record (each tile binds its
    // part); the others a tile's scratch counts.
    const bool tile_local = shape.hit_bytes != 0 || shape.dense_pairs;
    r.per_a = GpuBuffer(ctx_, (tile_local ? plan.a_tile : input.n_a) * shape.per_a_bytes);
    if (shape.dense_pairs) {
        r.output = GpuBuffer(ctx_, plan.a_tile * plan.b_tile * sizeof(uint32_t));
    }
    const GpuBuffer& b = r.b_own ? *r.b_own : r.a;
    r.src.a = whole(r.a, 0, r.a.size());
    r.src.b = whole(b, 0, b.size());
    r.src.per_a = whole(r.per_a, 0, r.per_a.size());
    r.src.a_count = whole(r.sizes, 0, 4);
    r.src.b_count = whole(r.sizes, 256, 4);
    r.src.counter = whole(r.sizes, 512, sizeof(shared::HitCounter));
    r.src.a_bytes = input.a_bytes;
    r.src.b_bytes = input.self ? input.a_bytes : input.b_bytes;
    r.src.per_a_bytes = shape.per_a_bytes;
    r.src.per_a_tile_local = tile_local;
    r.src.flags = input.flags | (input.self ? shared::PAIR_FLAG_SELF : 0u);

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
    const PairShape shape{input.a_bytes, input.b_bytes, record_bytes, 0, false, kernel.b_iterations};
    run(input, shape, options, [&](Run& r, const PairTile& tile) {
        ctx_.submit_and_wait(
            [&](VkCommandBuffer cb) {
                record_per_a_tile(ctx_, cb, *r.arena, kernel, r.src, tile);
                count_dispatch(options);
            },
            options.stats);
        r.arena->reset();
        // The tile's A range holds its results so far (final after its last B tile).
        std::memcpy(static_cast<std::byte*>(out) + tile.a_begin * record_bytes,
                    r.per_a.as<const std::byte>() + tile.a_begin * record_bytes, tile.a_count * record_bytes);
    });
}

bool PairGpu::hits(const PairInput& input, const HitKernels& kernels, uint64_t record_bytes,
                   const std::function<void(uint64_t tile_hits)>& on_tile_hits,
                   const std::function<void(const void* records, uint64_t count)>& on_records,
                   const QueryOptions& options)
{
    const PairShape shape{input.a_bytes, input.b_bytes,
                          count_bytes,   record_bytes,
                          false,         std::max(kernels.count.b_iterations, kernels.fill.b_iterations)};
    return run(input, shape, options, [&](Run& r, const PairTile& tile) {
        ctx_.submit_and_wait(
            [&](VkCommandBuffer cb) {
                // The tile's own counts (scratch, tile-local): written afresh,
                // by several workgroup rows where the count kernel spreads B.
                PairTile own = tile;
                own.first_b_tile = true;
                record_per_a_tile(ctx_, cb, *r.arena, kernels.count, r.src, own);
                count_dispatch(options);
            },
            options.stats);
        r.arena->reset();
        // Exclusive offsets in place; a tile holds at most
        // max(max_pairs_per_dispatch, 64 * b_tile) < 2^32 hits.
        uint32_t* offsets = r.per_a.as<uint32_t>();
        std::vector<uint32_t> counts(offsets, offsets + tile.a_count);
        uint32_t running = 0;
        for (uint64_t i = 0; i < tile.a_count; ++i) {
            offsets[i] = running;
            running += counts[i];
        }
        on_tile_hits(running);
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
                if (hit_output_.size() < n_hits * record_bytes) {
                    uint64_t grown = std::max<uint64_t>(n_hits, 2 * hit_output_.size() / record_bytes);
                    hit_output_ = GpuBuffer();
                    hit_output_ = GpuBuffer(ctx_, std::min(capacity, grown) * record_bytes);
                }
                shared::PairDispatch pc = tile_push_constants(r.src, tile, 0);
                pc.a_begin = static_cast<uint32_t>(begin);
                pc.a_count = static_cast<uint32_t>(end);
                pc.out_base = offsets[begin];
                pc.out_capacity = static_cast<uint32_t>(n_hits);
                PairSources src = r.src;
                src.out = whole(hit_output_, 0, n_hits * record_bytes);
                ctx_.submit_and_wait(
                    [&](VkCommandBuffer cb) {
                        record_pair_tile(ctx_, cb, *r.arena, kernels.fill, src, tile, pc);
                        record_pair_tile(ctx_, cb, *r.arena, kernels.finish, src, tile, pc);
                        count_dispatch(options);
                        count_dispatch(options);
                    },
                    options.stats);
                r.arena->reset();
                on_records(hit_output_.data(), n_hits);
            }
            begin = end;
        }
    });
}

void PairGpu::pairs(const PairInput& input, const PairKernel& kernel,
                    const std::function<void(const PairTile& tile, const uint32_t* kinds)>& on_tile,
                    const QueryOptions& options)
{
    const PairShape shape{input.a_bytes, input.b_bytes, count_bytes, 0, true, kernel.b_iterations};
    run(input, shape, options, [&](Run& r, const PairTile& tile) {
        PairSources src = r.src;
        src.out = whole(r.output, 0, tile.a_count * tile.b_count * sizeof(uint32_t));
        shared::PairDispatch pc = tile_push_constants(src, tile, 0);
        pc.out_base = static_cast<uint32_t>(tile.b_count); // the tile's kinds, row-major
        ctx_.submit_and_wait(
            [&](VkCommandBuffer cb) {
                record_pair_tile(ctx_, cb, *r.arena, kernel, src, tile, pc);
                count_dispatch(options);
            },
            options.stats);
        r.arena->reset();
        on_tile(tile, r.output.as<const uint32_t>());
    });
}

} // namespace vkisect::detail
