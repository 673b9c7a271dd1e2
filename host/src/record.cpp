// vkisect::Recorder: the host API's tiles (pair_gpu.hpp), recorded into the
// caller's command buffer on the caller's buffers; hits with the offsets
// computed on the device (shaders/hit_scan.comp).
#include "bvh_build.hpp"
#include "kernels.hpp"
#include "lbvh_build.hpp"
#include "pair_gpu.hpp"
#include "segtri_scene_gpu.hpp"

#include <vkisect/error.hpp>
#include <vkisect/record.hpp>

#include <algorithm>
#include <array>
#include <string>

namespace vkisect {

using detail::PairKernel;
using detail::PairSources;
using detail::PairSpan;
using detail::PairTile;

struct Recorder::Impl {
    Context::Impl& ctx;
    QueryOptions tiling;
    detail::DescriptorArena arena;
    std::vector<detail::GpuBuffer> scratch; // element counts given as numbers, hit counts of a tile

    Impl(Context::Impl& c, const QueryOptions& t) : ctx(c), tiling(t), arena(c) { tiling.progress = nullptr; }

    // Checks a caller's span: a buffer, an aligned offset, at least `bytes`.
    void check(const char* call, const char* what, const BufferSpan& s, uint64_t bytes) const
    {
        const uint64_t alignment = ctx.properties.limits.minStorageBufferOffsetAlignment;
        std::string where = std::string("Recorder::") + call + ": " + what;
        if (s.buffer == VK_NULL_HANDLE) {
            throw Error(ErrorCode::invalid_input, where + ".buffer is VK_NULL_HANDLE");
        }
        if (alignment != 0 && s.offset % alignment != 0) {
            throw Error(ErrorCode::invalid_input, where + ".offset " + std::to_string(s.offset) +
                                                      " is not a multiple of minStorageBufferOffsetAlignment (" +
                                                      std::to_string(alignment) + ")");
        }
        if (s.range < bytes) {
            throw Error(ErrorCode::invalid_input, where + ".range is " + std::to_string(s.range) + " bytes; " +
                                                      std::to_string(bytes) + " are needed");
        }
    }

    // The element count's buffer: the caller's, or a scratch one holding `max`.
    PairSpan count_span(const char* call, const char* what, const ElementCount& n)
    {
        if (n.count) {
            check(call, what, *n.count, sizeof(uint32_t));
            return {n.count->buffer, n.count->offset, sizeof(uint32_t)};
        }
        scratch.emplace_back(ctx, sizeof(uint32_t));
        *scratch.back().as<uint32_t>() = n.max;
        return {scratch.back().handle(), 0, sizeof(uint32_t)};
    }

    detail::PairTiling plan(uint64_t n_a, uint64_t n_b, bool self, const detail::PairShape& shape) const
    {
        return detail::plan_pair_tiles(n_a, n_b, self, shape, detail::device_tiling_limits(ctx, tiling));
    }

    // Per-A results into `out` (record_bytes per A element).
    void per_a(VkCommandBuffer cb, const PairKernel& kernel, PairSources src, uint64_t n_a, uint64_t n_b, bool self,
               const BufferSpan& out, uint64_t record_bytes, const char* call)
    {
        check(call, "output", out, n_a * record_bytes);
        src.per_a = {out.buffer, out.offset, out.range};
        src.per_a_bytes = record_bytes;
        std::lock_guard lock(ctx.query_mutex);
        detail::PairTiling p =
            plan(n_a, n_b, self, {src.a_bytes, src.b_bytes, record_bytes, 0, false, kernel.b_iterations});
        if (p.tiles.empty() && n_a > 0) {
            // No B element: every A element still gets its result (0, or no hit).
            p = plan(n_a, 1, false, {src.a_bytes, src.b_bytes, record_bytes, 0, false});
            for (PairTile& tile : p.tiles) {
                tile.b_count = 0;
            }
        }
        for (const PairTile& tile : p.tiles) {
            uint32_t flags = tile.first_b_tile ? 0u : shared::PAIR_FLAG_ACCUMULATE;
            detail::record_pair_tile(ctx, cb, arena, kernel, src, tile, detail::tile_push_constants(src, tile, flags));
        }
    }

    // Every hit into `hits`: per tile count, scan (device offsets and running
    // total in the counter), fill (B indices), finish (whole records).
    void hits(VkCommandBuffer cb, const detail::HitKernels& kernels, PairSources src, uint64_t n_a,
              uint64_t n_b, bool self, const BufferSpan& hits_span, uint32_t capacity, uint64_t record_bytes,
              const BufferSpan& counter, const char* call)
    {
        check(call, "hits", hits_span, uint64_t(capacity) * record_bytes);
        check(call, "counter", counter, sizeof(HitCounter));
        src.out = {hits_span.buffer, hits_span.offset, std::max<uint64_t>(uint64_t(capacity) * record_bytes, 4)};
        src.counter = {counter.buffer, counter.offset, sizeof(HitCounter)};
        std::lock_guard lock(ctx.query_mutex);
        detail::PairTiling p = plan(n_a, n_b, self,
                                    {src.a_bytes, src.b_bytes, 4, record_bytes, false,
                                     std::max(kernels.count.b_iterations, kernels.fill.b_iterations)});
        scratch.emplace_back(ctx, std::max<uint64_t>(p.a_tile, 1) * sizeof(uint32_t));
        src.per_a = {scratch.back().handle(), 0, scratch.back().size()};
        src.per_a_bytes = sizeof(uint32_t);
        src.per_a_tile_local = true;
        bool first = true;
        for (const PairTile& tile : p.tiles) {
            detail::record_pair_tile(ctx, cb, arena, kernels.count, src, tile, detail::tile_push_constants(src, tile, 0));
            shared::PairDispatch scan = detail::tile_push_constants(src, tile, first ? shared::PAIR_FLAG_FIRST_TILE : 0u);
            scan.out_capacity = capacity;
            detail::record_pair_tile(ctx, cb, arena, detail::hit_scan_kernel, src, tile, scan);
            shared::PairDispatch pc = detail::tile_push_constants(src, tile, 0);
            pc.out_capacity = capacity;
            detail::record_pair_tile(ctx, cb, arena, kernels.fill, src, tile, pc);
            // This tile's records: from its first offset to the running total.
            pc.flags |= shared::PAIR_FLAG_RANGE_FROM_COUNTER;
            detail::record_pair_tile(ctx, cb, arena, kernels.finish, src, tile, pc);
            first = false;
        }
        if (p.tiles.empty()) {
            // No pair: the counter still says so.
            PairTile none{0, 0, 0, 0, true};
            shared::PairDispatch scan = detail::tile_push_constants(src, none, shared::PAIR_FLAG_FIRST_TILE);
            scan.out_capacity = capacity;
            detail::record_pair_tile(ctx, cb, arena, detail::hit_scan_kernel, src, none, scan);
        }
    }

    // Dense kinds: each tile writes its rows' columns of the whole matrix.
    void pairs(VkCommandBuffer cb, const PairKernel& kernel, PairSources src, uint64_t n_a, uint64_t n_b,
               const BufferSpan& kinds, const char* call)
    {
        const uint64_t bytes = n_a * n_b * sizeof(uint32_t);
        check(call, "kinds", kinds, bytes);
        if (bytes > ctx.properties.limits.maxStorageBufferRange) {
            throw Error(ErrorCode::invalid_input, std::string("Recorder::") + call + ": " + std::to_string(n_a) +
                                                      " x " + std::to_string(n_b) +
                                                      " kinds do not fit one storage binding (maxStorageBufferRange " +
                                                      std::to_string(ctx.properties.limits.maxStorageBufferRange) +
                                                      " bytes); record count or hits instead");
        }
        std::lock_guard lock(ctx.query_mutex);
        detail::PairTiling p = plan(n_a, n_b, false, {src.a_bytes, src.b_bytes, 4, 0, false, kernel.b_iterations});
        for (const PairTile& tile : p.tiles) {
            // Rows a_begin.. of the matrix: a_begin is a multiple of 64, so
            // the offset is a multiple of 256 bytes.
            src.out = {kinds.buffer, kinds.offset + tile.a_begin * n_b * sizeof(uint32_t),
                       tile.a_count * n_b * sizeof(uint32_t)};
            shared::PairDispatch pc = detail::tile_push_constants(src, tile, shared::PAIR_FLAG_GLOBAL_COLUMNS);
            pc.out_base = static_cast<uint32_t>(n_b);
            detail::record_pair_tile(ctx, cb, arena, kernel, src, tile, pc);
        }
    }

    PairSources segtri_sources(const SegTriBuffers& in, const char* call)
    {
        check(call, "segments", in.segments, uint64_t(in.segment_count.max) * sizeof(Segment3D));
        check(call, "triangles", in.triangles, uint64_t(in.triangle_count.max) * sizeof(Triangle3D));
        PairSources src;
        src.a = {in.segments.buffer, in.segments.offset, in.segments.range};
        src.b = {in.triangles.buffer, in.triangles.offset, in.triangles.range};
        src.a_count = count_span(call, "segment_count.count", in.segment_count);
        src.b_count = count_span(call, "triangle_count.count", in.triangle_count);
        src.a_bytes = sizeof(Segment3D);
        src.b_bytes = sizeof(Triangle3D);
        src.flags = in.rays ? shared::PAIR_FLAG_A_RAYS : 0u;
        return src;
    }

    // A scene kernel over the segments of `in`, in dispatches of at most
    // the device's workgroup count, each starting at a multiple of 64
    // segments (offsets aligned for any minStorageBufferOffsetAlignment up to
    // 1536 bytes of segments, 4096 of closest records).
    void scene_query(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, const PairKernel& kernel,
                     const BufferSpan& out, uint64_t record_bytes, const char* call)
    {
        detail::GpuSceneView v = detail::gpu_scene_view(scene, ctx, call);
        const uint64_t n = in.segment_count.max;
        check(call, "segments", in.segments, n * sizeof(Segment3D));
        check(call, "output", out, n * record_bytes);
        PairSpan count = count_span(call, "segment_count.count", in.segment_count);
        std::lock_guard lock(ctx.query_mutex);
        record_scene_kernel(cb, v, in, count, kernel, {out.buffer, out.offset, out.range}, record_bytes, {}, 0);
    }

    // Dispatches of a scene kernel over the segments of `in` (at most the
    // device's workgroup count each, each starting at a multiple of 64
    // segments: offsets aligned for any minStorageBufferOffsetAlignment up
    // to 1536 bytes of segments, 4096 of closest records). `per_segment`
    // holds record_bytes a segment (fill: the offsets, one more than the
    // segments); `hits` the fill's records, `capacity` of them.
    void record_scene_kernel(VkCommandBuffer cb, const detail::GpuSceneView& v, const SceneBuffers& in,
                             const PairSpan& count, const PairKernel& kernel, const PairSpan& per_segment,
                             uint64_t record_bytes, const PairSpan& hits, uint32_t capacity)
    {
        const uint64_t n = in.segment_count.max;
        const bool fill = hits.buffer != VK_NULL_HANDLE;
        const uint64_t per_dispatch = uint64_t(ctx.properties.limits.maxComputeWorkGroupCount[0]) * 64;
        for (uint64_t first = 0; first < n; first += per_dispatch) {
            const uint64_t m = std::min(per_dispatch, n - first);
            shared::BvhDispatch pc{};
            pc.seg_first = static_cast<uint32_t>(first);
            pc.seg_count = static_cast<uint32_t>(m);
            pc.flags = in.rays ? shared::PAIR_FLAG_A_RAYS : 0u;
            pc.node_count = v.node_count;
            pc.step_budget = tiling.max_traversal_steps != 0 ? tiling.max_traversal_steps : v.step_budget;
            pc.out_capacity = capacity;
            std::array<VkDescriptorBufferInfo, 7> b{};
            b[0] = {in.segments.buffer, in.segments.offset + first * sizeof(Segment3D), m * sizeof(Segment3D)};
            b[1] = v.triangles;
            b[2] = {per_segment.buffer, per_segment.offset + first * record_bytes, (m + (fill ? 1 : 0)) * record_bytes};
            if (fill) {
                b[3] = {hits.buffer, hits.offset, hits.range};
            }
            b[4] = v.nodes;
            b[5] = v.triangle_index;
            b[6] = {count.buffer, count.offset, sizeof(uint32_t)};
            detail::record_dispatch(
                ctx, cb, arena, detail::kernel_for_texels(kernel, v.texels, detail::device_tiling_limits(ctx, tiling)),
                b, &pc, sizeof pc, static_cast<uint32_t>((m + 63) / 64));
        }
    }

    // Scene hits: counts (zeroed first, so that segments past the count
    // have none), their offsets and the HitCounter on the device (the hit
    // scan, in chunks within llvmpipe's loop cap), then the fill.
    void scene_hits(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, const BufferSpan& hits_span,
                    uint32_t capacity, const BufferSpan& counter)
    {
        const char* call = "scene_hits";
        const detail::SegTriKernels& kernels = segtri_kernels(in.precision, call, true);
        detail::GpuSceneView v = detail::gpu_scene_view(scene, ctx, call);
        const uint64_t n = in.segment_count.max;
        check(call, "segments", in.segments, n * sizeof(Segment3D));
        check(call, "hits", hits_span, uint64_t(capacity) * sizeof(SegTriHit));
        check(call, "counter", counter, sizeof(HitCounter));
        PairSpan count = count_span(call, "segment_count.count", in.segment_count);
        std::lock_guard lock(ctx.query_mutex);
        // One more entry than segments: after the scan, the total.
        scratch.emplace_back(ctx, (n + 1) * sizeof(uint32_t));
        const PairSpan offsets{scratch.back().handle(), 0, scratch.back().size()};
        scratch.emplace_back(ctx, sizeof(uint32_t));
        *scratch.back().as<uint32_t>() = static_cast<uint32_t>(n + 1);
        const PairSpan scan_total{scratch.back().handle(), 0, sizeof(uint32_t)};
        detail::record_zero_fill(ctx, cb, offsets.buffer, 0, offsets.range);
        record_scene_kernel(cb, v, in, count, kernels.bvh_count, offsets, sizeof(uint32_t), {}, 0);
        // The scan: chunks of 2^19 counts (shaders/hit_scan.comp), each
        // continuing the running total in the counter.
        const uint64_t chunk = uint64_t(1) << 19;
        for (uint64_t first = 0; first < n + 1; first += chunk) {
            const uint64_t m = std::min(chunk, n + 1 - first);
            shared::PairDispatch pc{};
            pc.a_first = static_cast<uint32_t>(first);
            pc.a_count = static_cast<uint32_t>(m);
            pc.flags = shared::PAIR_FLAG_UNFINISHED_COUNTS | (first == 0 ? shared::PAIR_FLAG_FIRST_TILE : 0u);
            pc.out_capacity = capacity;
            std::array<VkDescriptorBufferInfo, 7> b{};
            b[2] = {offsets.buffer, first * sizeof(uint32_t), m * sizeof(uint32_t)};
            b[4] = {scan_total.buffer, 0, sizeof(uint32_t)};
            b[6] = {counter.buffer, counter.offset, sizeof(HitCounter)};
            detail::record_dispatch(ctx, cb, arena, detail::hit_scan_kernel, b, &pc, sizeof pc, 1);
        }
        record_scene_kernel(
            cb, v, in, count, kernels.bvh_fill, offsets, sizeof(uint32_t),
            {hits_span.buffer, hits_span.offset, std::max<uint64_t>(uint64_t(capacity) * sizeof(SegTriHit), 4)},
            capacity);
    }

    // The mesh's buffers checked for `call` against the scene's triangles.
    void check_mesh(const char* call, const detail::GpuSceneView& v, const IndexedMeshBuffers& mesh,
                    uint64_t& vertex_bytes)
    {
        if (mesh.vertex_stride < 12 || mesh.vertex_stride % 4 != 0) {
            throw Error(ErrorCode::invalid_input, std::string("Recorder::") + call + ": vertex_stride is " +
                                                      std::to_string(mesh.vertex_stride) +
                                                      " bytes; it must be a multiple of 4, at least 12");
        }
        vertex_bytes = mesh.vertex_count == 0 ? 0 : uint64_t(mesh.vertex_count - 1) * mesh.vertex_stride + 12;
        check(call, "vertices", mesh.vertices, vertex_bytes);
        check(call, "indices", mesh.indices, uint64_t(v.triangle_count) * 3 * sizeof(uint32_t));
    }

    // The gather of the mesh's triangles (bvh_refit.comp GATHER): into the
    // scene's slots, or in order into `in_order_target`.
    void record_gather(VkCommandBuffer cb, const detail::GpuSceneView& v, const IndexedMeshBuffers& mesh,
                       uint64_t vertex_bytes, const VkDescriptorBufferInfo* in_order_target)
    {
        std::array<VkDescriptorBufferInfo, 6> b{};
        b[0] = {mesh.vertices.buffer, mesh.vertices.offset, std::max<VkDeviceSize>(vertex_bytes, 4)};
        b[1] = {mesh.indices.buffer, mesh.indices.offset, uint64_t(v.triangle_count) * 3 * sizeof(uint32_t)};
        b[2] = in_order_target != nullptr ? *in_order_target : v.triangles;
        b[3] = v.nodes;
        b[4] = v.triangle_index;
        b[5] = v.levels;
        const uint64_t per_dispatch = uint64_t(ctx.properties.limits.maxComputeWorkGroupCount[0]) * 64;
        for (uint64_t at = 0; at < v.triangle_count; at += per_dispatch) {
            shared::BvhRefitDispatch pc{};
            pc.first = static_cast<uint32_t>(at);
            pc.count = static_cast<uint32_t>(std::min<uint64_t>(per_dispatch, v.triangle_count - at));
            pc.vertex_stride = mesh.vertex_stride / 4;
            pc.vertex_count = mesh.vertex_count;
            pc.in_order = in_order_target != nullptr ? 1u : 0u;
            detail::record_dispatch(ctx, cb, arena, detail::bvh_refit_gather_kernel, b, &pc, sizeof pc,
                                    (pc.count + 63) / 64);
        }
    }

    void scene_build(VkCommandBuffer cb, SegTriScene& scene, const IndexedMeshBuffers& mesh)
    {
        const char* call = "scene_build";
        detail::GpuSceneView v = detail::gpu_scene_view(scene, ctx, call);
        if (!v.recorded_build) {
            throw Error(ErrorCode::invalid_input, "Recorder::scene_build: the scene was not made by "
                                                  "make_gpu_scene_for_recording");
        }
        uint64_t vertex_bytes = 0;
        check_mesh(call, v, mesh, vertex_bytes);
        if (v.triangle_count == 0) {
            return;
        }
        std::lock_guard lock(ctx.query_mutex);
        record_gather(cb, v, mesh, vertex_bytes, &v.build_input);
        detail::record_lbvh_build(ctx, cb, arena,
                                  {v.build_input, v.build_work, v.nodes, v.triangles, v.triangle_index,
                                   v.build_box_tree},
                                  v.triangle_count);
    }

    void scene_refit(VkCommandBuffer cb, SegTriScene& scene, const IndexedMeshBuffers& mesh)
    {
        const char* call = "scene_refit";
        detail::GpuSceneView v = detail::gpu_scene_view(scene, ctx, call);
        if (v.recorded_build) {
            throw Error(ErrorCode::invalid_input, "Recorder::scene_refit: the scene is built by recording "
                                                  "(make_gpu_scene_for_recording); record scene_build again");
        }
        uint64_t vertex_bytes = 0;
        check_mesh(call, v, mesh, vertex_bytes);
        if (v.triangle_count == 0) {
            return;
        }
        std::lock_guard lock(ctx.query_mutex);
        record_gather(cb, v, mesh, vertex_bytes, nullptr);
        std::array<VkDescriptorBufferInfo, 6> b{};
        b[0] = {mesh.vertices.buffer, mesh.vertices.offset, std::max<VkDeviceSize>(vertex_bytes, 4)};
        b[1] = {mesh.indices.buffer, mesh.indices.offset, uint64_t(v.triangle_count) * 3 * sizeof(uint32_t)};
        b[2] = v.triangles;
        b[3] = v.nodes;
        b[4] = v.triangle_index;
        b[5] = v.levels;
        const uint64_t per_dispatch = uint64_t(ctx.properties.limits.maxComputeWorkGroupCount[0]) * 64;
        for (const auto& [first, count] : v.level_ranges) {
            for (uint64_t at = 0; at < count; at += per_dispatch) {
                shared::BvhRefitDispatch pc{};
                pc.first = static_cast<uint32_t>(first + at);
                pc.count = static_cast<uint32_t>(std::min<uint64_t>(per_dispatch, count - at));
                detail::record_dispatch(ctx, cb, arena, detail::bvh_refit_level_kernel, b, &pc, sizeof pc,
                                        (pc.count + 63) / 64);
            }
        }
    }

    // The kernels of the query's precision (exact needs shaderFloat64).
    // The 3D kernels of `precision`. Scene queries (scene) mark a segment
    // with a pair the device leaves undecided scene_unfinished; the all-pairs
    // ones have no such mark, and exact precision is refused for them.
    static const detail::SegTriKernels& segtri_kernels(Precision precision, const char* call, bool scene = false)
    {
        if (precision == Precision::exact && !scene) {
            throw Error(ErrorCode::unsupported_feature,
                        std::string("Recorder::") + call +
                            ": exact 3D precision decides the pairs within its filter's bound on the host, which a "
                            "recorded all-pairs query cannot; record with Precision::float32, record a scene query "
                            "(it marks such segments scene_unfinished), or use the host API");
        }
        return detail::segtri_kernels(precision);
    }

    const detail::Seg2DKernels& seg2d_kernels(const Seg2DBuffers& in, const char* call) const
    {
        return detail::seg2d_kernels(in.precision, ctx.float64, (std::string("Recorder::") + call).c_str());
    }

    PairSources seg2d_sources(const Seg2DBuffers& in, const char* call)
    {
        check(call, "a", in.a, uint64_t(in.a_count.max) * sizeof(Segment2D));
        const BufferSpan& b = in.self ? in.a : in.b;
        const ElementCount& nb = in.self ? in.a_count : in.b_count;
        check(call, in.self ? "a" : "b", b, uint64_t(nb.max) * sizeof(Segment2D));
        PairSources src;
        src.a = {in.a.buffer, in.a.offset, in.a.range};
        src.b = {b.buffer, b.offset, b.range};
        src.a_count = count_span(call, "a_count.count", in.a_count);
        src.b_count = in.self ? src.a_count : count_span(call, "b_count.count", in.b_count);
        src.a_bytes = sizeof(Segment2D);
        src.b_bytes = sizeof(Segment2D);
        src.flags = (in.a_rays ? shared::PAIR_FLAG_A_RAYS : 0u) | (in.self ? shared::PAIR_FLAG_SELF : 0u);
        return src;
    }
};

Recorder::Recorder(Context& context, const QueryOptions& tiling)
    : impl_(std::make_unique<Impl>(context.impl(), tiling))
{
}
Recorder::~Recorder() = default;

void Recorder::segtri_count(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan counts)
{
    const detail::SegTriKernels& kernels =
        impl_->segtri_kernels(in.precision, "segtri_count"); // before the buffers are checked
    impl_->per_a(cb, kernels.count, impl_->segtri_sources(in, "segtri_count"), in.segment_count.max,
                 in.triangle_count.max, false, counts, sizeof(uint32_t), "segtri_count");
}

void Recorder::segtri_closest(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan closest)
{
    const detail::SegTriKernels& kernels =
        impl_->segtri_kernels(in.precision, "segtri_closest"); // before the buffers are checked
    impl_->per_a(cb, kernels.closest, impl_->segtri_sources(in, "segtri_closest"), in.segment_count.max,
                 in.triangle_count.max, false, closest, sizeof(SegTriHit), "segtri_closest");
}

void Recorder::segtri_any(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan any)
{
    const detail::SegTriKernels& kernels =
        impl_->segtri_kernels(in.precision, "segtri_any"); // before the buffers are checked
    impl_->per_a(cb, kernels.any, impl_->segtri_sources(in, "segtri_any"), in.segment_count.max, in.triangle_count.max,
                 false, any, sizeof(uint32_t), "segtri_any");
}

void Recorder::seg2d_count(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan counts)
{
    const detail::Seg2DKernels& kernels = impl_->seg2d_kernels(in, "seg2d_count"); // before the buffers are checked
    impl_->per_a(cb, kernels.count, impl_->seg2d_sources(in, "seg2d_count"), in.a_count.max,
                 in.self ? in.a_count.max : in.b_count.max, in.self, counts, sizeof(uint32_t), "seg2d_count");
}

void Recorder::seg2d_closest(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan closest)
{
    // A self query runs as A x A with the pairs (i, i) skipped by the
    // kernel (PAIR_FLAG_SELF in seg2d_closest): every j != i is tested.
    const detail::Seg2DKernels& kernels = impl_->seg2d_kernels(in, "seg2d_closest"); // before the buffers are checked
    impl_->per_a(cb, kernels.closest, impl_->seg2d_sources(in, "seg2d_closest"), in.a_count.max,
                 in.self ? in.a_count.max : in.b_count.max, false, closest, sizeof(Hit2D), "seg2d_closest");
}

void Recorder::segtri_pairs(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan kinds)
{
    const detail::SegTriKernels& kernels =
        impl_->segtri_kernels(in.precision, "segtri_pairs"); // before the buffers are checked
    impl_->pairs(cb, kernels.pairs, impl_->segtri_sources(in, "segtri_pairs"), in.segment_count.max,
                 in.triangle_count.max, kinds, "segtri_pairs");
}

void Recorder::seg2d_pairs(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan kinds)
{
    if (in.self) {
        throw Error(ErrorCode::invalid_input,
                    "Recorder::seg2d_pairs: self queries are not supported; pass the same buffer as a and b");
    }
    const detail::Seg2DKernels& kernels = impl_->seg2d_kernels(in, "seg2d_pairs"); // before the buffers are checked
    impl_->pairs(cb, kernels.pairs, impl_->seg2d_sources(in, "seg2d_pairs"), in.a_count.max,
                 in.b_count.max, kinds, "seg2d_pairs");
}

void Recorder::segtri_hits(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan hits, uint32_t capacity,
                           BufferSpan counter)
{
    const detail::SegTriKernels& kernels =
        impl_->segtri_kernels(in.precision, "segtri_hits"); // before the buffers are checked
    impl_->hits(cb, kernels.hits, impl_->segtri_sources(in, "segtri_hits"), in.segment_count.max, in.triangle_count.max,
                false, hits, capacity, sizeof(SegTriHit), counter, "segtri_hits");
}

void Recorder::seg2d_hits(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan hits, uint32_t capacity,
                          BufferSpan counter)
{
    const detail::Seg2DKernels& kernels = impl_->seg2d_kernels(in, "seg2d_hits"); // before the buffers are checked
    impl_->hits(cb, kernels.hits, impl_->seg2d_sources(in, "seg2d_hits"),
                in.a_count.max, in.self ? in.a_count.max : in.b_count.max, in.self, hits, capacity, sizeof(Hit2D),
                counter, "seg2d_hits");
}

void Recorder::scene_refit(VkCommandBuffer cb, SegTriScene& scene, const IndexedMeshBuffers& mesh)
{
    impl_->scene_refit(cb, scene, mesh);
}

void Recorder::scene_hits(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan hits,
                          uint32_t capacity, BufferSpan counter)
{
    impl_->scene_hits(cb, scene, in, hits, capacity, counter);
}

void Recorder::scene_build(VkCommandBuffer cb, SegTriScene& scene, const IndexedMeshBuffers& mesh)
{
    impl_->scene_build(cb, scene, mesh);
}

void Recorder::scene_closest(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan closest)
{
    const detail::SegTriKernels& kernels = impl_->segtri_kernels(in.precision, "scene_closest", true);
    impl_->scene_query(cb, scene, in, kernels.bvh_closest, closest, sizeof(SegTriHit), "scene_closest");
}

void Recorder::scene_any(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan any)
{
    const detail::SegTriKernels& kernels = impl_->segtri_kernels(in.precision, "scene_any", true);
    impl_->scene_query(cb, scene, in, kernels.bvh_any, any, sizeof(uint32_t), "scene_any");
}

void Recorder::scene_count(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan counts)
{
    const detail::SegTriKernels& kernels = impl_->segtri_kernels(in.precision, "scene_count", true);
    impl_->scene_query(cb, scene, in, kernels.bvh_count, counts, sizeof(uint32_t), "scene_count");
}

void Recorder::reset()
{
    impl_->arena.reset();
    impl_->scratch.clear();
}

} // namespace vkisect
