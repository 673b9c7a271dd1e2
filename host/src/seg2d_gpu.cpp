// The GPU backend: shaders/seg2d.comp in its three variants, dispatched tile
// by tile (seg2d_tiling.hpp).
//
// hits() never loses a pair: per tile, the count kernel writes each A
// element's hit count, the host turns them into exclusive offsets, and the
// fill kernel writes each element's hits at its offset in B order. Output
// larger than one binding is filled in several A sub-ranges. The result is
// ordered by (a, b) (sorted once more when B needed several tiles).
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "seg2d_tiling.hpp"
#include "shared_types.hpp"

#include <vkisect/error.hpp>
#include <vkisect/seg2d.hpp>

#include <seg2d_count_spv.h>
#include <seg2d_fill_spv.h>
#include <seg2d_pairs_spv.h>

#include <algorithm>
#include <cstring>
#include <optional>

namespace vkisect {
namespace {

using detail::GpuBuffer;
using detail::Seg2DOutput;
using detail::Seg2DTile;

constexpr uint32_t workgroup_size = 64; // SEG2D_WORKGROUP_SIZE in seg2d.comp
constexpr uint64_t default_pairs_per_dispatch = uint64_t(1) << 28;

enum PipelineId : uint32_t { seg2d_count_pipeline = 0, seg2d_fill_pipeline = 1, seg2d_pairs_pipeline = 2 };

class GpuSeg2D final : public Seg2DBackend {
public:
    explicit GpuSeg2D(Context& context) : ctx_(context.impl()) {}

    std::string_view name() const override { return "gpu"; }

    std::vector<Hit2D> hits(const Seg2DQuery& query, const QueryOptions& options) override
    {
        std::vector<Hit2D> out;
        bool several_b_tiles =
            run(query, options, Seg2DOutput::hits, [&](Run& r, const Seg2DTile& tile) { fill_tile(r, tile, out); });
        if (several_b_tiles) {
            std::sort(out.begin(), out.end(), [](const Hit2D& x, const Hit2D& y) {
                return x.a != y.a ? x.a < y.a : x.b < y.b;
            });
        }
        return out;
    }

    std::vector<uint32_t> count(const Seg2DQuery& query, const QueryOptions& options) override
    {
        std::vector<uint32_t> counts(query.a.size(), 0);
        run(query, options, Seg2DOutput::count, [&](Run& r, const Seg2DTile& tile) {
            dispatch_count(r, tile, !tile.first_b_tile);
            // The counts buffer holds this A range's running totals.
            std::memcpy(counts.data() + tile.a_begin, r.counts.data(), tile.a_count * sizeof(uint32_t));
        });
        return counts;
    }

    std::vector<Kind2D> pairs(const Seg2DQuery& query, const QueryOptions& options) override
    {
        std::vector<Kind2D> kinds(query.pair_count());
        const uint64_t n = query.a.size();
        const uint64_t n_b = query.self ? n : query.b.size();
        run(query, options, Seg2DOutput::pairs, [&](Run& r, const Seg2DTile& tile) {
            dispatch_pairs(r, tile);
            const uint32_t* tile_kinds = r.output.as<const uint32_t>();
            for (uint64_t i = 0; i < tile.a_count; ++i) {
                uint64_t a = tile.a_begin + i;
                const uint32_t* row = tile_kinds + i * tile.b_count;
                if (!query.self) {
                    std::memcpy(&kinds[a * n_b + tile.b_begin], row, tile.b_count * sizeof(uint32_t));
                    continue;
                }
                // Within: keep j > a; pair (a, j) is at a (2n - a - 1) / 2 + (j - a - 1).
                uint64_t j0 = std::max(tile.b_begin, a + 1);
                uint64_t j1 = tile.b_begin + tile.b_count;
                if (j0 < j1) {
                    uint64_t at = a * (2 * n - a - 1) / 2 + (j0 - a - 1);
                    std::memcpy(&kinds[at], row + (j0 - tile.b_begin), (j1 - j0) * sizeof(uint32_t));
                }
            }
        });
        return kinds;
    }

private:
    // The buffers and state of one query.
    struct Run {
        const Seg2DQuery* query = nullptr;
        GpuBuffer a;
        std::optional<GpuBuffer> b_own; // absent for within()
        GpuBuffer counts;               // one uint per A element of a tile
        GpuBuffer output;               // hits or kinds of a tile (sub-range)
        uint64_t max_binding = 0;
        const GpuBuffer& b() const { return b_own ? *b_own : a; }
    };

    // Validates, uploads, and calls per_tile for every tile of the plan with the
    // context locked. Returns whether B needed several tiles.
    template <class TileFn>
    bool run(const Seg2DQuery& query, const QueryOptions& options, Seg2DOutput output, TileFn&& per_tile)
    {
        detail::validate(query);
        std::lock_guard lock(ctx_.query_mutex);
        const size_t messages_before = ctx_.message_count();
        const uint64_t n_b = query.self ? query.a.size() : query.b.size();
        const VkPhysicalDeviceLimits& limits = ctx_.properties.limits;
        detail::TilingLimits tiling_limits{};
        tiling_limits.max_binding_bytes = limits.maxStorageBufferRange;
        if (options.max_binding_bytes != 0) {
            tiling_limits.max_binding_bytes = std::min<uint64_t>(tiling_limits.max_binding_bytes, options.max_binding_bytes);
        }
        tiling_limits.max_workgroups_x = limits.maxComputeWorkGroupCount[0];
        tiling_limits.max_pairs_per_dispatch =
            options.max_pairs_per_dispatch != 0 ? options.max_pairs_per_dispatch : default_pairs_per_dispatch;
        tiling_limits.workgroup_size = workgroup_size;
        tiling_limits.max_b_per_dispatch = detail::default_max_b_per_dispatch;
        detail::Seg2DTiling plan =
            detail::plan_seg2d_tiles(query.a.size(), n_b, query.self, output, tiling_limits);
        if (plan.tiles.empty()) {
            return false;
        }

        Run r;
        r.query = &query;
        r.max_binding = tiling_limits.max_binding_bytes;
        r.a = upload(query.a);
        if (!query.self) {
            r.b_own = upload(query.b);
        }
        r.counts = GpuBuffer(ctx_, plan.a_tile * sizeof(uint32_t));
        if (output == Seg2DOutput::pairs) {
            r.output = GpuBuffer(ctx_, plan.a_tile * plan.b_tile * sizeof(uint32_t));
        }

        uint64_t done = 0;
        for (const Seg2DTile& tile : plan.tiles) {
            per_tile(r, tile);
            done += tile.a_count * tile.b_count;
            if (options.progress) {
                options.progress(done, plan.tested_pairs);
            }
        }
        ctx_.throw_if_new_messages(messages_before);
        return plan.several_b_tiles;
    }

    GpuBuffer upload(std::span<const Segment2D> segments)
    {
        GpuBuffer buffer(ctx_, segments.size_bytes());
        std::memcpy(buffer.data(), segments.data(), segments.size_bytes());
        return buffer;
    }

    shared::Seg2DDispatch push_constants(const Run& r, const Seg2DTile& tile, uint32_t extra_flags) const
    {
        shared::Seg2DDispatch pc{};
        pc.a_first = static_cast<uint32_t>(tile.a_begin);
        pc.a_begin = 0;
        pc.a_count = static_cast<uint32_t>(tile.a_count);
        pc.b_first = static_cast<uint32_t>(tile.b_begin);
        pc.b_count = static_cast<uint32_t>(tile.b_count);
        pc.flags = extra_flags | (r.query->a_rays ? shared::SEG2D_FLAG_A_RAYS : 0u) |
                   (r.query->self ? shared::SEG2D_FLAG_SELF : 0u);
        return pc;
    }

    void dispatch(PipelineId id, std::span<const uint32_t> spirv, std::span<const VkDescriptorBufferInfo> bindings,
                  const shared::Seg2DDispatch& pc)
    {
        ComputePipeline& p = ctx_.pipeline(id, spirv, static_cast<uint32_t>(bindings.size()), sizeof pc);
        ctx_.bind(p, bindings);
        uint32_t groups = (pc.a_count - pc.a_begin + workgroup_size - 1) / workgroup_size;
        ctx_.submit_and_wait([&](VkCommandBuffer cb) {
            ctx_.vk.vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
            ctx_.vk.vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, p.layout, 0, 1, &p.set, 0, nullptr);
            ctx_.vk.vkCmdPushConstants(cb, p.layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof pc, &pc);
            ctx_.vk.vkCmdDispatch(cb, groups, 1, 1);
        });
    }

    VkDescriptorBufferInfo a_range(const Run& r, const Seg2DTile& t) const
    {
        return r.a.range(t.a_begin * detail::segment_bytes, t.a_count * detail::segment_bytes);
    }
    VkDescriptorBufferInfo b_range(const Run& r, const Seg2DTile& t) const
    {
        return r.b().range(t.b_begin * detail::segment_bytes, t.b_count * detail::segment_bytes);
    }

    void dispatch_count(Run& r, const Seg2DTile& tile, bool accumulate)
    {
        const VkDescriptorBufferInfo bindings[] = {a_range(r, tile), b_range(r, tile),
                                                   r.counts.range(0, tile.a_count * sizeof(uint32_t))};
        dispatch(seg2d_count_pipeline, seg2d_count_spv, bindings,
                 push_constants(r, tile, accumulate ? shared::SEG2D_FLAG_ACCUMULATE : 0u));
    }

    void dispatch_pairs(Run& r, const Seg2DTile& tile)
    {
        const VkDescriptorBufferInfo bindings[] = {a_range(r, tile), b_range(r, tile),
                                                   r.output.range(0, tile.a_count * tile.b_count * sizeof(uint32_t))};
        dispatch(seg2d_pairs_pipeline, seg2d_pairs_spv, bindings, push_constants(r, tile, 0));
    }

    void fill_tile(Run& r, const Seg2DTile& tile, std::vector<Hit2D>& out)
    {
        dispatch_count(r, tile, false);
        // Exclusive offsets in place; a tile holds at most
        // max(max_pairs_per_dispatch, 64 * b_tile) < 2^32 hits.
        uint32_t* offsets = r.counts.as<uint32_t>();
        std::vector<uint32_t> counts(offsets, offsets + tile.a_count);
        uint32_t running = 0;
        for (uint64_t i = 0; i < tile.a_count; ++i) {
            offsets[i] = running;
            running += counts[i];
        }
        const uint64_t capacity = r.max_binding / detail::hit_record_bytes; // >= b_tile >= any one count
        uint64_t begin = 0;
        while (begin < tile.a_count) {
            uint64_t end = begin;
            uint64_t hits = 0;
            while (end < tile.a_count && hits + counts[end] <= capacity) {
                hits += counts[end];
                ++end;
            }
            if (hits > 0) {
                if (r.output.size() < hits * detail::hit_record_bytes) {
                    r.output = GpuBuffer(ctx_, std::min(capacity, std::max<uint64_t>(hits, 2 * r.output.size() / detail::hit_record_bytes)) *
                                                   detail::hit_record_bytes);
                }
                shared::Seg2DDispatch pc = push_constants(r, tile, 0);
                pc.a_begin = static_cast<uint32_t>(begin);
                pc.a_count = static_cast<uint32_t>(end);
                pc.out_base = offsets[begin];
                const VkDescriptorBufferInfo bindings[] = {a_range(r, tile), b_range(r, tile),
                                                           r.counts.range(0, tile.a_count * sizeof(uint32_t)),
                                                           r.output.range(0, hits * detail::hit_record_bytes)};
                dispatch(seg2d_fill_pipeline, seg2d_fill_spv, bindings, pc);
                const auto* records = r.output.as<const shared::Hit2DRecord>();
                for (uint64_t k = 0; k < hits; ++k) {
                    out.push_back(detail::to_public(records[k]));
                }
            }
            begin = end;
        }
    }

    Context::Impl& ctx_;
};

} // namespace

std::unique_ptr<Seg2DBackend> make_gpu_seg2d(Context& context)
{
    return std::make_unique<GpuSeg2D>(context);
}

} // namespace vkisect
