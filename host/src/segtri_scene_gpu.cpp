// The GPU scene: the host-built BVH in device buffers, traversed by
// shaders/segtri_bvh.comp one segment per invocation (bvh_gpu.hpp); a
// segment the device left BVH_UNFINISHED (llvmpipe's loop cap; in exact
// precision, also a pair the device leaves undecided) is finished
// on the host with the same traversal (bvh_traversal.hpp), reading the
// mapped device buffers.
#include "bvh_gpu.hpp"
#include "bvh_traversal.hpp"
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "kernels.hpp"
#include "lbvh_build.hpp"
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

GpuBuffer upload(Context::Impl& ctx, const void* data, uint64_t bytes)
{
    GpuBuffer buffer(ctx, std::max<uint64_t>(bytes, 16));
    if (bytes != 0) {
        std::memcpy(buffer.data(), data, bytes);
    }
    return buffer;
}

detail::BvhQueryElements elements_of(const SceneQuery& q)
{
    return {q.segments.data(), q.segments.size(), sizeof(Segment3D), q.rays ? shared::PAIR_FLAG_A_RAYS : 0u};
}

class GpuSegTriScene final : public detail::SpatiallyOrderedScene {
public:
    GpuSegTriScene(Context::Impl& ctx, std::span<const Triangle3D> triangles)
        : GpuSegTriScene(ctx, timed_build(triangles))
    {
    }

    // A scene for recorded builds: the scene's buffers and the build's,
    // filled when a recorded Recorder::scene_build executes.
    struct ForRecording {};
    GpuSegTriScene(Context::Impl& ctx, uint32_t n, ForRecording)
        : ctx_(ctx), device_(ctx, nullptr, n == 0 ? 0 : 2 * uint64_t(n) - 1, nullptr, n, sizeof(Triangle3D), nullptr,
                             "triangles")
    {
        if (n != 0) {
            // Until a recorded build executes: a root leaf with an inverted
            // box, which every traversal takes for an empty tree
            // (bvh_traverse.glsl, bvh_overlap.glsl): the scene answers as
            // empty, and its unfilled triangle buffer is never read.
            shared::BvhNode& root = device_.nodes().as<shared::BvhNode>()[0];
            root.lo = glm::vec3(shared::BVH_FAR);
            root.hi = glm::vec3(-shared::BVH_FAR);
            root.first = 0;
            root.count = 1;
            build_input_ = GpuBuffer(ctx_, uint64_t(n) * sizeof(Triangle3D));
            build_work_ = GpuBuffer(ctx_, detail::lbvh_work_bytes(n));
            build_box_tree_ = GpuBuffer(ctx_, detail::lbvh_box_tree_bytes(n));
        }
        view_ = detail::BvhView{device_.nodes().as<const shared::BvhNode>(),
                                device_.primitives().as<const Triangle3D>(),
                                device_.slot_index().as<const uint32_t>(), device_.node_count()};
        levels_ = upload(ctx_, nullptr, 0);
        recorded_build_ = true;
        info_.triangles = n;
        info_.nodes = device_.node_count();
        info_.bytes = uint64_t(n) * (sizeof(Triangle3D) + sizeof(uint32_t)) + info_.nodes * sizeof(shared::BvhNode);
    }

    // The device build (lbvh_build.hpp): the triangles uploaded in input
    // order, the tree built into the scene's own buffers.
    struct DeviceBuild {};
    GpuSegTriScene(Context::Impl& ctx, std::span<const Triangle3D> triangles, DeviceBuild)
        : GpuSegTriScene(ctx, detail::SceneTimer{}, triangles, DeviceBuild{})
    {
    }

    std::string_view backend() const override { return "gpu"; }
    const SceneInfo& info() const override { return info_; }

protected:
    std::vector<SegTriHit> ordered_closest(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<SegTriHit> out;
        detail::reserve_huge(out, q.segments.size()); // at most one per segment; pages untouched stay unbacked
        device_.per_element(
            elements_of(q), detail::segtri_kernels(options.precision).bvh_closest, sizeof(shared::SegTriRecord),
            [&](uint64_t first, uint64_t n, const void* results) {
                const auto* records = static_cast<const shared::SegTriRecord*>(results);
                for (uint64_t k = 0; k < n; ++k) {
                    shared::SegTriRecord h = records[k];
                    if (h.kind == shared::BVH_UNFINISHED) {
                        const uint32_t seg = static_cast<uint32_t>(first + k);
                        h = detail::bvh_closest(view_, q.segments[seg], q.rays, options.precision == Precision::exact,
                                                seg);
                    }
                    if (shared::segtri_is_hit(h.kind)) {
                        out.push_back(detail::to_public(h));
                    }
                }
            },
            options);
        return out;
    }

    std::vector<uint32_t> ordered_any(const SceneQuery& q, const QueryOptions& options) override
    {
        return flags(q, options, detail::segtri_kernels(options.precision).bvh_any, [&](uint64_t seg) {
            return detail::bvh_any(view_, q.segments[seg], q.rays, options.precision == Precision::exact) ? 1u : 0u;
        });
    }

    std::vector<uint32_t> ordered_count(const SceneQuery& q, const QueryOptions& options) override
    {
        return flags(q, options, detail::segtri_kernels(options.precision).bvh_count, [&](uint64_t seg) {
            return detail::bvh_count(view_, q.segments[seg], q.rays, options.precision == Precision::exact);
        });
    }

    // Counts, then the fill kernel (BvhDeviceQueries::hits); segments left
    // unfinished, or with more hits than a binding holds, are traversed on
    // the host.
    std::vector<SegTriHit> ordered_hits(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<SegTriHit> out;
        device_.hits(
            elements_of(q), detail::segtri_kernels(options.precision).bvh_count,
            detail::segtri_kernels(options.precision).bvh_fill, sizeof(shared::SegTriRecord),
            [&](uint64_t i, bool on_device, const void* records, uint64_t n) {
                const auto* r = static_cast<const shared::SegTriRecord*>(records);
                // A record the device could not complete (segtri_located_hit:
                // its s and t need the host's double) sends the segment to
                // the host as well.
                if (!on_device || std::any_of(r, r + n, [](const shared::SegTriRecord& h) {
                        return shared::segtri_is_undecided(h.kind);
                    })) {
                    detail::bvh_hits(view_, q.segments[i], q.rays, options.precision == Precision::exact,
                                     static_cast<uint32_t>(i), out);
                    return;
                }
                const size_t first = out.size();
                for (uint64_t k = 0; k < n; ++k) {
                    out.push_back(detail::to_public(r[k]));
                }
                std::sort(out.begin() + first, out.end(),
                          [](const SegTriHit& a, const SegTriHit& b) { return a.tri < b.tri; });
            },
            options);
        return out;
    }

public:
    // The device buffers are host-visible and mapped, and no query runs
    // while the query mutex is held: refit writes them in place.
    void refit(std::span<const Triangle3D> triangles) override
    {
        detail::validate_refit(triangles, info_.triangles);
        std::lock_guard lock(ctx_.query_mutex);
        detail::refit_bvh({device_.nodes().as<shared::BvhNode>(), info_.nodes},
                          {device_.primitives().as<Triangle3D>(), info_.triangles},
                          {device_.slot_index().as<const uint32_t>(), info_.triangles}, triangles);
    }

private:
    struct TimedBuild {
        detail::SceneTimer timer; // started before the build
        detail::BvhData bvh;
    };
    static TimedBuild timed_build(std::span<const Triangle3D> triangles)
    {
        TimedBuild b;
        b.bvh = detail::build_scene_bvh(triangles, 0);
        return b;
    }

    GpuSegTriScene(Context::Impl& ctx, const TimedBuild& build) : GpuSegTriScene(ctx, build.timer, build.bvh) {}

    static std::span<const Triangle3D> validated(std::span<const Triangle3D> triangles)
    {
        detail::validate(SegTriQuery{{}, triangles, false});
        return triangles;
    }

    GpuSegTriScene(Context::Impl& ctx, const detail::SceneTimer& timer, std::span<const Triangle3D> triangles,
                   DeviceBuild)
        : ctx_(ctx),
          device_(ctx, nullptr, triangles.empty() ? 0 : 2 * validated(triangles).size() - 1, nullptr,
                  triangles.size(), sizeof(Triangle3D), nullptr, "triangles")
    {
        const uint32_t n = static_cast<uint32_t>(triangles.size());
        if (n != 0) {
            GpuBuffer input = upload(ctx_, triangles.data(), triangles.size_bytes());
            GpuBuffer work(ctx_, detail::lbvh_work_bytes(n));
            GpuBuffer box_tree(ctx_, detail::lbvh_box_tree_bytes(n));
            std::lock_guard lock(ctx_.query_mutex);
            const size_t messages_before = ctx_.message_count();
            detail::DescriptorArena arena(ctx_);
            detail::LbvhBuffers b{input.range(0, input.size()), work.range(0, work.size()),
                                  device_.nodes().range(0, device_.nodes().size()),
                                  device_.primitives().range(0, device_.primitives().size()),
                                  device_.slot_index().range(0, device_.slot_index().size()),
                                  box_tree.range(0, box_tree.size())};
            ctx_.submit_and_wait([&](VkCommandBuffer cb) { detail::record_lbvh_build(ctx_, cb, arena, b, n); });
            ctx_.throw_if_new_messages(messages_before);
        }
        view_ = detail::BvhView{device_.nodes().as<const shared::BvhNode>(),
                                device_.primitives().as<const Triangle3D>(),
                                device_.slot_index().as<const uint32_t>(), device_.node_count()};
        const std::span<const shared::BvhNode> nodes(view_.nodes, device_.node_count());
        levels_ = node_levels(nodes, level_ranges_);
        info_.triangles = n;
        info_.nodes = nodes.size();
        info_.depth = detail::bvh_depth(view_.nodes, nodes.size());
        info_.bytes = uint64_t(n) * (sizeof(Triangle3D) + sizeof(uint32_t)) + nodes.size() * sizeof(shared::BvhNode);
        info_.build_seconds = timer.seconds();
    }
    GpuSegTriScene(Context::Impl& ctx, const detail::SceneTimer& timer, const detail::BvhData& bvh)
        : ctx_(ctx),
          device_(ctx, bvh.nodes.data(), bvh.nodes.size(), bvh.triangles.data(), bvh.triangles.size(),
                  sizeof(Triangle3D), bvh.triangle_index.data(), "triangles")
    {
        view_ = detail::BvhView{device_.nodes().as<const shared::BvhNode>(),
                                device_.primitives().as<const Triangle3D>(),
                                device_.slot_index().as<const uint32_t>(), device_.node_count()};
        levels_ = node_levels(bvh.nodes, level_ranges_);
        info_ = detail::scene_info(bvh, timer.seconds());
    }

    // any() and count(): one uint per segment, BVH_UNFINISHED ones from `on_host`.
    template <class OnHost>
    std::vector<uint32_t> flags(const SceneQuery& q, const QueryOptions& options, const detail::PairKernel& kernel,
                                OnHost&& on_host)
    {
        std::vector<uint32_t> out = detail::huge_result<uint32_t>(q.segments.size());
        device_.per_element(
            elements_of(q), kernel, sizeof(uint32_t),
            [&](uint64_t first, uint64_t n, const void* results) {
                const auto* r = static_cast<const uint32_t*>(results);
                for (uint64_t k = 0; k < n; ++k) {
                    out[first + k] = r[k] == shared::BVH_UNFINISHED ? on_host(first + k) : r[k];
                }
            },
            options);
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
        v.nodes = device_.nodes().range(0, device_.nodes().size());
        v.triangles = device_.primitives().range(0, device_.primitives().size());
        v.triangle_index = device_.slot_index().range(0, device_.slot_index().size());
        v.levels = levels_.range(0, levels_.size());
        v.triangle_count = static_cast<uint32_t>(info_.triangles);
        v.node_count = static_cast<uint32_t>(info_.nodes);
        v.step_budget = device_.step_budget();
        v.texels = device_.texels();
        v.mapped_nodes = device_.nodes().data();
        v.recorded_build = recorded_build_;
        if (recorded_build_ && info_.triangles != 0) {
            v.build_input = build_input_.range(0, build_input_.size());
            v.build_work = build_work_.range(0, build_work_.size());
            v.build_box_tree = build_box_tree_.range(0, build_box_tree_.size());
        }
        v.level_ranges = level_ranges_;
        return v;
    }

private:
    // Every node index ordered by depth, the deepest first, and each depth's
    // (first entry, count): the device refit's order (children before parents).
    GpuBuffer node_levels(std::span<const shared::BvhNode> nodes, std::vector<std::pair<uint32_t, uint32_t>>& ranges)
    {
        detail::HugeArray<uint32_t> depth(nodes.size(), 0);
        uint32_t deepest = 0;
        for (uint32_t i : detail::nodes_parents_first(nodes)) {
            if (nodes[i].count == 0) {
                depth[nodes[i].first] = depth[nodes[i].first + 1] = depth[i] + 1;
                deepest = std::max(deepest, depth[i] + 1);
            }
        }
        // The nodes by depth, deepest first, each level in node order (a
        // counting sort).
        std::vector<uint32_t> level_size(nodes.empty() ? 0 : deepest + 1, 0), next(level_size.size(), 0);
        for (size_t i = 0; i < nodes.size(); ++i) {
            ++level_size[depth[i]];
        }
        ranges.clear();
        uint32_t at = 0;
        for (size_t d = level_size.size(); d-- > 0;) {
            ranges.emplace_back(at, level_size[d]);
            next[d] = at;
            at += level_size[d];
        }
        detail::HugeArray<uint32_t> order(nodes.size());
        for (size_t i = 0; i < nodes.size(); ++i) {
            order[next[depth[i]]++] = static_cast<uint32_t>(i);
        }
        return upload(ctx_, order.data(), order.size() * sizeof(uint32_t));
    }

    Context::Impl& ctx_;
    detail::BvhDeviceQueries device_;
    GpuBuffer levels_;
    std::vector<std::pair<uint32_t, uint32_t>> level_ranges_;
    detail::BvhView view_;
    SceneInfo info_;
    // Scenes for recorded builds only: the build's buffers.
    bool recorded_build_ = false;
    GpuBuffer build_input_, build_work_, build_box_tree_;
};

} // namespace

std::unique_ptr<SegTriScene> make_gpu_scene(Context& context, std::span<const Triangle3D> triangles, BvhBuilder builder)
{
    if (builder == BvhBuilder::device_lbvh) {
        return std::make_unique<GpuSegTriScene>(context.impl(), triangles, GpuSegTriScene::DeviceBuild{});
    }
    return std::make_unique<GpuSegTriScene>(context.impl(), triangles);
}

std::unique_ptr<SegTriScene> make_gpu_scene_for_recording(Context& context, uint32_t triangle_count)
{
    return std::make_unique<GpuSegTriScene>(context.impl(), triangle_count, GpuSegTriScene::ForRecording{});
}

std::unique_ptr<SegTriScene> make_gpu_scene(Context& context, const IndexedMesh& mesh, BvhBuilder builder)
{
    return make_gpu_scene(context, detail::triangles_of(mesh), builder);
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
