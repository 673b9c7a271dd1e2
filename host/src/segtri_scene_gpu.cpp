// The GPU scene: the host-built BVH in device buffers, traversed by
// shaders/segtri_bvh.comp one segment per invocation. Segments go in
// chunks that fit one binding and one dispatch; a segment the device left
// BVH_UNFINISHED (llvmpipe's loop cap) is finished on the host with the
// same traversal (bvh_traversal.hpp), reading the mapped device buffers.
#include "bvh_traversal.hpp"
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "kernels.hpp"
#include "pair_gpu.hpp"
#include "segtri_scene_common.hpp"
#include "segtri_scene_gpu.hpp"

#include <vkisect/error.hpp>
#include <vkisect/scene.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <mutex>
#include <string>

namespace vkisect {
namespace {

using detail::GpuBuffer;

constexpr uint32_t workgroup_size = 64;
constexpr uint32_t binding_count = 7;
// Node steps per segment and dispatch on a CPU device: a step costs at most
// 3 loop iterations (shaders/common/bvh_traverse.glsl's three loops) and
// BVH_MAX_LEAF more should llvmpipe keep the leaf loop, so 8000 steps stay
// below its 65535 (pair_tiling.hpp). Other devices have no such cap.
constexpr uint32_t cpu_device_step_budget = 8000;
constexpr uint32_t gpu_step_budget = 1u << 30;

// Grows `buffer` to hold at least `bytes` (contents are not kept).
void reserve(Context::Impl& ctx, GpuBuffer& buffer, uint64_t bytes)
{
    if (buffer.handle() == VK_NULL_HANDLE || buffer.size() < bytes) {
        buffer = GpuBuffer();
        buffer = GpuBuffer(ctx, std::max<uint64_t>(bytes, 16));
    }
}

GpuBuffer upload(Context::Impl& ctx, const void* data, uint64_t bytes)
{
    GpuBuffer buffer(ctx, std::max<uint64_t>(bytes, 16));
    if (bytes != 0) {
        std::memcpy(buffer.data(), data, bytes);
    }
    return buffer;
}

class GpuSegTriScene final : public SegTriScene {
public:
    GpuSegTriScene(Context::Impl& ctx, std::span<const Triangle3D> triangles) : ctx_(ctx), arena_(ctx)
    {
        detail::SceneTimer timer;
        detail::BvhData bvh = detail::build_scene_bvh(triangles, 0);
        const uint64_t binding = ctx_.properties.limits.maxStorageBufferRange;
        const uint64_t triangle_bytes = bvh.triangles.size() * sizeof(Triangle3D);
        const uint64_t node_bytes = bvh.nodes.size() * sizeof(shared::BvhNode);
        if (triangle_bytes > binding || node_bytes > binding) {
            throw Error(ErrorCode::invalid_input,
                        "a GPU scene's triangles must fit one storage binding: " + std::to_string(triangles.size()) +
                            " triangles need " + std::to_string(std::max(triangle_bytes, node_bytes)) +
                            " bytes, the device's maxStorageBufferRange is " + std::to_string(binding) +
                            " (at most " + std::to_string(binding / sizeof(Triangle3D)) + " triangles)");
        }
        nodes_ = upload(ctx_, bvh.nodes.data(), node_bytes);
        triangles_ = upload(ctx_, bvh.triangles.data(), triangle_bytes);
        index_ = upload(ctx_, bvh.triangle_index.data(), bvh.triangle_index.size() * sizeof(uint32_t));
        view_ = detail::BvhView{nodes_.as<const shared::BvhNode>(), triangles_.as<const Triangle3D>(),
                                index_.as<const uint32_t>(), static_cast<uint32_t>(bvh.nodes.size())};
        levels_ = node_levels(bvh.nodes, level_ranges_);
        no_limit_ = GpuBuffer(ctx_, sizeof(uint32_t));
        *no_limit_.as<uint32_t>() = UINT32_MAX;
        step_budget_ = ctx_.info.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? cpu_device_step_budget : gpu_step_budget;
        info_ = detail::scene_info(bvh, timer.seconds());
    }

    std::string_view backend() const override { return "gpu"; }
    const SceneInfo& info() const override { return info_; }

    std::vector<SegTriHit> closest(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<SegTriHit> out;
        per_segment(q, options, detail::segtri_bvh_closest_kernel, sizeof(shared::SegTriRecord),
                    [&](uint64_t first, uint64_t n, const void* results) {
                        const auto* records = static_cast<const shared::SegTriRecord*>(results);
                        for (uint64_t k = 0; k < n; ++k) {
                            shared::SegTriRecord h = records[k];
                            if (h.kind == shared::BVH_UNFINISHED) {
                                const uint32_t seg = static_cast<uint32_t>(first + k);
                                h = detail::bvh_closest(view_, q.segments[seg], q.rays, seg);
                            }
                            if (shared::segtri_is_hit(h.kind)) {
                                out.push_back(detail::to_public(h));
                            }
                        }
                    });
        return out;
    }

    std::vector<uint32_t> any(const SceneQuery& q, const QueryOptions& options) override
    {
        return flags(q, options, detail::segtri_bvh_any_kernel,
                     [&](uint64_t seg) { return detail::bvh_any(view_, q.segments[seg], q.rays) ? 1u : 0u; });
    }

    std::vector<uint32_t> count(const SceneQuery& q, const QueryOptions& options) override
    {
        return flags(q, options, detail::segtri_bvh_count_kernel,
                     [&](uint64_t seg) { return detail::bvh_count(view_, q.segments[seg], q.rays); });
    }

    // Counts (a count query), then per range of segments whose hits fit one
    // binding their offsets and the fill kernel; segments left unfinished,
    // or with more hits than a binding holds, are traversed on the host.
    std::vector<SegTriHit> hits(const SceneQuery& q, const QueryOptions& options) override
    {
        QueryOptions count_options = options;
        count_options.progress = nullptr;
        std::vector<uint32_t> counts;
        std::vector<bool> on_host(q.segments.size(), false);
        per_segment(q, count_options, detail::segtri_bvh_count_kernel, sizeof(uint32_t),
                    [&](uint64_t, uint64_t n, const void* results) {
                        const auto* c = static_cast<const uint32_t*>(results);
                        counts.insert(counts.end(), c, c + n);
                    });

        const detail::TilingLimits limits = detail::device_tiling_limits(ctx_, options);
        const uint64_t capacity = limits.max_binding_bytes / sizeof(shared::SegTriRecord);
        const uint64_t chunk = chunk_segments(limits);
        uint64_t total = 0;
        for (size_t i = 0; i < counts.size(); ++i) {
            if (counts[i] == shared::BVH_UNFINISHED || counts[i] > capacity) {
                on_host[i] = true;
                counts[i] = 0;
            }
            total += counts[i];
        }
        std::vector<SegTriHit> out;
        out.reserve(total);

        std::lock_guard lock(ctx_.query_mutex);
        const size_t messages_before = ctx_.message_count();
        std::vector<uint32_t> offsets;
        for (uint64_t begin = 0; begin < q.segments.size();) {
            // The longest run from `begin` within one chunk and one binding of hits.
            uint64_t end = begin;
            uint64_t run_hits = 0;
            while (end < q.segments.size() && end - begin < chunk && run_hits + counts[end] <= capacity) {
                run_hits += counts[end++];
            }
            offsets.assign(1, 0);
            for (uint64_t i = begin; i < end; ++i) {
                offsets.push_back(offsets.back() + counts[i]);
            }
            if (run_hits != 0) {
                reserve(ctx_, segments_, (end - begin) * sizeof(Segment3D));
                std::memcpy(segments_.data(), q.segments.data() + begin, (end - begin) * sizeof(Segment3D));
                reserve(ctx_, per_segment_, offsets.size() * sizeof(uint32_t));
                std::memcpy(per_segment_.data(), offsets.data(), offsets.size() * sizeof(uint32_t));
                reserve(ctx_, hits_, run_hits * sizeof(shared::SegTriRecord));
                shared::BvhDispatch pc = push_constants(q, begin, end - begin, options);
                pc.out_capacity = static_cast<uint32_t>(run_hits);
                dispatch(detail::segtri_bvh_fill_kernel, pc, offsets.size() * sizeof(uint32_t),
                         run_hits * sizeof(shared::SegTriRecord), options);
            }
            const auto* records = hits_.as<const shared::SegTriRecord>();
            for (uint64_t i = begin; i < end; ++i) {
                if (on_host[i]) {
                    detail::bvh_hits(view_, q.segments[i], q.rays, static_cast<uint32_t>(i), out);
                    continue;
                }
                const size_t first = out.size();
                for (uint32_t k = offsets[i - begin]; k < offsets[i - begin + 1]; ++k) {
                    out.push_back(detail::to_public(records[k]));
                }
                std::sort(out.begin() + first, out.end(),
                          [](const SegTriHit& a, const SegTriHit& b) { return a.tri < b.tri; });
            }
            begin = end;
            if (options.progress) {
                options.progress(end * info_.triangles, q.segments.size() * info_.triangles);
            }
        }
        ctx_.throw_if_new_messages(messages_before);
        return out;
    }

    // The device buffers are host-visible and mapped, and no query runs
    // while the query mutex is held: refit writes them in place.
    void refit(std::span<const Triangle3D> triangles) override
    {
        detail::validate_refit(triangles, info_.triangles);
        std::lock_guard lock(ctx_.query_mutex);
        detail::refit_bvh({nodes_.as<shared::BvhNode>(), info_.nodes}, {triangles_.as<Triangle3D>(), info_.triangles},
                          {index_.as<const uint32_t>(), info_.triangles}, triangles);
    }

private:
    // Segments of one dispatch: their records (64 bytes at most) and the
    // fill kernel's offsets within one binding, their workgroups within
    // maxComputeWorkGroupCount[0].
    static uint64_t chunk_segments(const detail::TilingLimits& limits)
    {
        const uint64_t by_binding = limits.max_binding_bytes / sizeof(shared::SegTriRecord) - 1;
        return std::max<uint64_t>(1, std::min(by_binding, limits.max_workgroups_x * workgroup_size));
    }

    shared::BvhDispatch push_constants(const SceneQuery& q, uint64_t first, uint64_t n,
                                       const QueryOptions& options) const
    {
        shared::BvhDispatch pc{};
        pc.seg_first = static_cast<uint32_t>(first);
        pc.seg_count = static_cast<uint32_t>(n);
        pc.flags = q.rays ? shared::PAIR_FLAG_A_RAYS : 0u;
        pc.node_count = view_.node_count;
        pc.step_budget = options.max_traversal_steps != 0 ? options.max_traversal_steps : step_budget_;
        return pc;
    }

    // Records and runs one dispatch over the segments in segments_, the
    // per-segment results in per_segment_ (per_segment_bytes) and, for fill,
    // hits_ (hit_bytes). Call with the query mutex held.
    void dispatch(const detail::PairKernel& kernel, const shared::BvhDispatch& pc, uint64_t per_segment_bytes,
                  uint64_t hit_bytes, const QueryOptions& options)
    {
        std::array<VkDescriptorBufferInfo, binding_count> b{};
        b[0] = segments_.range(0, std::max<uint64_t>(pc.seg_count * sizeof(Segment3D), 16));
        b[1] = triangles_.range(0, triangles_.size());
        b[2] = per_segment_.range(0, per_segment_bytes);
        if (hit_bytes != 0) {
            b[3] = hits_.range(0, hit_bytes);
        }
        b[4] = nodes_.range(0, nodes_.size());
        b[5] = index_.range(0, index_.size());
        b[6] = no_limit_.range(0, sizeof(uint32_t));
        ctx_.submit_and_wait(
            [&](VkCommandBuffer cb) {
                detail::record_dispatch(ctx_, cb, arena_, kernel, b, &pc, sizeof pc,
                                        (pc.seg_count + workgroup_size - 1) / workgroup_size);
            },
            options.stats);
        if (options.stats != nullptr) {
            ++options.stats->dispatches;
        }
        arena_.reset();
    }

    // Runs a per-segment kernel chunk by chunk; on_chunk(first, n, results)
    // receives each chunk's records (record_bytes each).
    template <class OnChunk>
    void per_segment(const SceneQuery& q, const QueryOptions& options, const detail::PairKernel& kernel,
                     uint64_t record_bytes, OnChunk&& on_chunk)
    {
        detail::validate_segments(q);
        if (options.stats != nullptr) {
            *options.stats = QueryStats{};
            options.stats->device_timed = ctx_.timestamp_valid_bits != 0;
        }
        std::lock_guard lock(ctx_.query_mutex);
        const size_t messages_before = ctx_.message_count();
        const uint64_t chunk = chunk_segments(detail::device_tiling_limits(ctx_, options));
        for (uint64_t first = 0; first < q.segments.size(); first += chunk) {
            const uint64_t n = std::min<uint64_t>(chunk, q.segments.size() - first);
            reserve(ctx_, segments_, n * sizeof(Segment3D));
            std::memcpy(segments_.data(), q.segments.data() + first, n * sizeof(Segment3D));
            reserve(ctx_, per_segment_, n * record_bytes);
            dispatch(kernel, push_constants(q, first, n, options), n * record_bytes, 0, options);
            on_chunk(first, n, per_segment_.data());
            if (options.progress) {
                options.progress((first + n) * info_.triangles, q.segments.size() * info_.triangles);
            }
        }
        ctx_.throw_if_new_messages(messages_before);
    }

    // any() and count(): one uint per segment, BVH_UNFINISHED ones from `on_host`.
    template <class OnHost>
    std::vector<uint32_t> flags(const SceneQuery& q, const QueryOptions& options, const detail::PairKernel& kernel,
                                OnHost&& on_host)
    {
        std::vector<uint32_t> out(q.segments.size(), 0);
        per_segment(q, options, kernel, sizeof(uint32_t), [&](uint64_t first, uint64_t n, const void* results) {
            const auto* r = static_cast<const uint32_t*>(results);
            for (uint64_t k = 0; k < n; ++k) {
                out[first + k] = r[k] == shared::BVH_UNFINISHED ? on_host(first + k) : r[k];
            }
        });
        return out;
    }

public:
    detail::GpuSceneView device_view(const Context::Impl& ctx, const char* call)
    {
        if (&ctx != &ctx_) {
            throw Error(ErrorCode::invalid_input,
                        std::string("Recorder::") + call + ": the scene was made on another context");
        }
        detail::GpuSceneView v;
        v.nodes = nodes_.range(0, nodes_.size());
        v.triangles = triangles_.range(0, triangles_.size());
        v.triangle_index = index_.range(0, index_.size());
        v.levels = levels_.range(0, levels_.size());
        v.triangle_count = static_cast<uint32_t>(info_.triangles);
        v.node_count = static_cast<uint32_t>(info_.nodes);
        v.step_budget = step_budget_;
        v.level_ranges = level_ranges_;
        return v;
    }

private:
    // Every node index ordered by depth, the deepest first, and each depth's
    // (first entry, count): the device refit's order (children before parents).
    GpuBuffer node_levels(const std::vector<shared::BvhNode>& nodes,
                          std::vector<std::pair<uint32_t, uint32_t>>& ranges)
    {
        std::vector<uint32_t> depth(nodes.size(), 0);
        uint32_t deepest = 0;
        for (size_t i = 0; i < nodes.size(); ++i) { // parents come before their children
            if (nodes[i].count == 0) {
                depth[nodes[i].first] = depth[nodes[i].first + 1] = depth[i] + 1;
                deepest = std::max(deepest, depth[i] + 1);
            }
        }
        std::vector<std::vector<uint32_t>> by_depth(nodes.empty() ? 0 : deepest + 1);
        for (size_t i = 0; i < nodes.size(); ++i) {
            by_depth[depth[i]].push_back(static_cast<uint32_t>(i));
        }
        std::vector<uint32_t> order;
        order.reserve(nodes.size());
        ranges.clear();
        for (size_t d = by_depth.size(); d-- > 0;) {
            ranges.emplace_back(static_cast<uint32_t>(order.size()), static_cast<uint32_t>(by_depth[d].size()));
            order.insert(order.end(), by_depth[d].begin(), by_depth[d].end());
        }
        return upload(ctx_, order.data(), order.size() * sizeof(uint32_t));
    }

    Context::Impl& ctx_;
    detail::DescriptorArena arena_;
    GpuBuffer nodes_, triangles_, index_, levels_;
    GpuBuffer no_limit_; // binding 6 of the host API's dispatches: UINT32_MAX
    std::vector<std::pair<uint32_t, uint32_t>> level_ranges_;
    // Query buffers, kept and grown for later queries (used under the query mutex).
    GpuBuffer segments_, per_segment_, hits_;
    detail::BvhView view_;
    uint32_t step_budget_ = gpu_step_budget;
    SceneInfo info_;
};

} // namespace

std::unique_ptr<SegTriScene> make_gpu_scene(Context& context, std::span<const Triangle3D> triangles)
{
    return std::make_unique<GpuSegTriScene>(context.impl(), triangles);
}

std::unique_ptr<SegTriScene> make_gpu_scene(Context& context, const IndexedMesh& mesh)
{
    return make_gpu_scene(context, detail::triangles_of(mesh));
}

detail::GpuSceneView detail::gpu_scene_view(SegTriScene& scene, const Context::Impl& ctx, const char* call)
{
    auto* gpu = dynamic_cast<GpuSegTriScene*>(&scene);
    if (gpu == nullptr) {
        throw Error(ErrorCode::invalid_input, std::string("Recorder::") + call + ": the scene is not a GPU scene");
    }
    return gpu->device_view(ctx, call);
}

} // namespace vkisect
