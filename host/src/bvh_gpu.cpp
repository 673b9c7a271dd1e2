#include "bvh_gpu.hpp"

#include "shared_types.hpp"

#include <vkisect/error.hpp>

#include <algorithm>
#include <array>
#include <cstring>
#include <mutex>
#include <string>

namespace vkisect::detail {
namespace {

constexpr uint32_t workgroup_size = 64;
constexpr uint32_t binding_count = 7;
// Node steps per element and dispatch on a CPU device: a step costs at most
// 3 loop iterations (shaders/common/bvh_traverse.glsl's three loops) and
// BVH_MAX_LEAF more should llvmpipe keep the leaf loop, so 8000 steps stay
// below its 65535 (pair_tiling.hpp). Other devices have no such cap.
constexpr uint32_t cpu_device_step_budget = 8000;
constexpr uint32_t gpu_step_budget = 1u << 30;
// The largest per-element record and hit record of the kernels (bytes).
constexpr uint64_t max_record_bytes = 64;
static_assert(sizeof(shared::SegTriRecord) <= max_record_bytes && sizeof(shared::Hit2DRecord) <= max_record_bytes);

// Grows `buffer` to hold at least `bytes` (contents are not kept).
void reserve(Context::Impl& ctx, GpuBuffer& buffer, uint64_t bytes)
{
    if (buffer.handle() == VK_NULL_HANDLE || buffer.size() < bytes) {
        buffer = GpuBuffer();
        buffer = GpuBuffer(ctx, std::max<uint64_t>(bytes, 16));
    }
}

// A buffer of `bytes`, holding `data` unless it is null (then the device fills it).
GpuBuffer upload(Context::Impl& ctx, const void* data, uint64_t bytes)
{
    GpuBuffer buffer(ctx, std::max<uint64_t>(bytes, 16));
    if (bytes != 0 && data != nullptr) {
        std::memcpy(buffer.data(), data, bytes);
    }
    return buffer;
}

} // namespace

BvhDeviceQueries::BvhDeviceQueries(Context::Impl& ctx, const void* nodes, uint64_t node_count, const void* primitives,
                                   uint64_t primitive_count, uint64_t primitive_bytes, const uint32_t* slot_index,
                                   const char* what)
    : ctx_(ctx), arena_(ctx), node_count_(static_cast<uint32_t>(node_count)), primitive_count_(primitive_count)
{
    const uint64_t binding = ctx_.properties.limits.maxStorageBufferRange;
    const uint64_t all_primitive_bytes = primitive_count * primitive_bytes;
    const uint64_t node_bytes = node_count * sizeof(shared::BvhNode);
    if (all_primitive_bytes > binding || node_bytes > binding) {
        throw Error(ErrorCode::invalid_input,
                    std::string("a GPU BVH's ") + what + " must fit one storage binding: " +
                        std::to_string(primitive_count) + " " + what + " need " +
                        std::to_string(std::max(all_primitive_bytes, node_bytes)) +
                        " bytes, the device's maxStorageBufferRange is " + std::to_string(binding) + " (at most " +
                        std::to_string(binding / std::max(primitive_bytes, 2 * sizeof(shared::BvhNode))) + " " +
                        what + ")");
    }
    nodes_ = upload(ctx_, nodes, node_bytes);
    primitives_ = upload(ctx_, primitives, all_primitive_bytes);
    index_ = upload(ctx_, slot_index, primitive_count * sizeof(uint32_t));
    // The BVH kernels read these buffers whole as texel buffers where they
    // fit (bvh_kernel in kernels.hpp): nodes of 16-byte texels, slot indices
    // of words, and primitives of 16-byte texels where their size is a
    // multiple of 16 (2D segments), else of words (triangles).
    texels_ =
        std::max({nodes_.size() / 16, index_.size() / 4, primitives_.size() / (primitive_bytes % 16 == 0 ? 16 : 4)});
    no_limit_ = GpuBuffer(ctx_, sizeof(uint32_t));
    *no_limit_.as<uint32_t>() = UINT32_MAX;
    step_budget_ = ctx_.info.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? cpu_device_step_budget : gpu_step_budget;
}

// Elements of one dispatch: their records and the fill kernel's offsets
// within one binding, their workgroups within maxComputeWorkGroupCount[0].
uint64_t BvhDeviceQueries::chunk_elements(const TilingLimits& limits) const
{
    const uint64_t by_binding = limits.max_binding_bytes / max_record_bytes - 1;
    return std::max<uint64_t>(1, std::min(by_binding, limits.max_workgroups_x * workgroup_size));
}

shared::BvhDispatch BvhDeviceQueries::push_constants(const BvhQueryElements& q, uint64_t first, uint64_t n,
                                                     const QueryOptions& options) const
{
    shared::BvhDispatch pc{};
    pc.seg_first = static_cast<uint32_t>(first);
    pc.seg_count = static_cast<uint32_t>(n);
    pc.flags = q.flags;
    pc.node_count = node_count_;
    pc.step_budget = options.max_traversal_steps != 0 ? options.max_traversal_steps : step_budget_;
    return pc;
}

void BvhDeviceQueries::upload_elements(const BvhQueryElements& q, uint64_t first, uint64_t n)
{
    reserve(ctx_, elements_, n * q.bytes);
    std::memcpy(elements_.data(), static_cast<const char*>(q.data) + first * q.bytes, n * q.bytes);
}

// Records and runs one dispatch over the elements in elements_, the
// per-element results in per_element_ (per_element_bytes) and, for fill,
// hits_ (hit_bytes). Call with the query mutex held.
void BvhDeviceQueries::dispatch(const PairKernel& kernel, const shared::BvhDispatch& pc, uint64_t element_bytes,
                                uint64_t per_element_bytes, uint64_t hit_bytes, const QueryOptions& options)
{
    std::array<VkDescriptorBufferInfo, binding_count> b{};
    b[0] = elements_.range(0, std::max<uint64_t>(pc.seg_count * element_bytes, 16));
    b[1] = primitives_.range(0, primitives_.size());
    b[2] = per_element_.range(0, per_element_bytes);
    if (hit_bytes != 0) {
        b[3] = hits_.range(0, hit_bytes);
    }
    b[4] = nodes_.range(0, nodes_.size());
    b[5] = index_.range(0, index_.size());
    b[6] = no_limit_.range(0, sizeof(uint32_t));
    submit_dispatch(ctx_, arena_, kernel_for_texels(kernel, texels_, device_tiling_limits(ctx_, options)), b, &pc,
                    sizeof pc, (pc.seg_count + workgroup_size - 1) / workgroup_size, options.stats);
}

void BvhDeviceQueries::per_element(const BvhQueryElements& q, const PairKernel& kernel, uint64_t record_bytes,
                                   const std::function<void(uint64_t, uint64_t, const void*)>& on_chunk,
                                   const QueryOptions& options)
{
    if (options.stats != nullptr) {
        *options.stats = QueryStats{};
        options.stats->device_timed = ctx_.timestamp_valid_bits != 0;
    }
    std::lock_guard lock(ctx_.query_mutex);
    const size_t messages_before = ctx_.message_count();
    const uint64_t chunk = chunk_elements(device_tiling_limits(ctx_, options));
    for (uint64_t first = 0; first < q.count; first += chunk) {
        const uint64_t n = std::min<uint64_t>(chunk, q.count - first);
        upload_elements(q, first, n);
        reserve(ctx_, per_element_, n * record_bytes);
        dispatch(kernel, push_constants(q, first, n, options), q.bytes, n * record_bytes, 0, options);
        on_chunk(first, n, per_element_.data());
        if (options.progress) {
            options.progress((first + n) * primitive_count_, q.count * primitive_count_);
        }
    }
    ctx_.throw_if_new_messages(messages_before);
}

void BvhDeviceQueries::hits(const BvhQueryElements& q, const PairKernel& count_kernel, const PairKernel& fill_kernel,
                            uint64_t record_bytes,
                            const std::function<void(uint64_t, bool, const void*, uint64_t)>& on_element,
                            const QueryOptions& options)
{
    QueryOptions count_options = options;
    count_options.progress = nullptr;
    std::vector<uint32_t> counts;
    counts.reserve(q.count);
    per_element(
        q, count_kernel, sizeof(uint32_t),
        [&](uint64_t, uint64_t n, const void* results) {
            const auto* c = static_cast<const uint32_t*>(results);
            counts.insert(counts.end(), c, c + n);
        },
        count_options);

    const TilingLimits limits = device_tiling_limits(ctx_, options);
    const uint64_t capacity = limits.max_binding_bytes / record_bytes;
    const uint64_t chunk = chunk_elements(limits);
    std::vector<bool> on_host(q.count, false);
    for (size_t i = 0; i < counts.size(); ++i) {
        if (counts[i] == shared::BVH_UNFINISHED || counts[i] > capacity) {
            on_host[i] = true;
            counts[i] = 0;
        }
    }

    std::lock_guard lock(ctx_.query_mutex);
    const size_t messages_before = ctx_.message_count();
    std::vector<uint32_t> offsets;
    for (uint64_t begin = 0; begin < q.count;) {
        // The longest run from `begin` within one chunk and one binding of hits.
        uint64_t end = begin;
        uint64_t run_hits = 0;
        while (end < q.count && end - begin < chunk && run_hits + counts[end] <= capacity) {
            run_hits += counts[end++];
        }
        offsets.assign(1, 0);
        for (uint64_t i = begin; i < end; ++i) {
            offsets.push_back(offsets.back() + counts[i]);
        }
        if (run_hits != 0) {
            upload_elements(q, begin, end - begin);
            reserve(ctx_, per_element_, offsets.size() * sizeof(uint32_t));
            std::memcpy(per_element_.data(), offsets.data(), offsets.size() * sizeof(uint32_t));
            reserve(ctx_, hits_, run_hits * record_bytes);
            shared::BvhDispatch pc = push_constants(q, begin, end - begin, options);
            pc.out_capacity = static_cast<uint32_t>(run_hits);
            dispatch(fill_kernel, pc, q.bytes, offsets.size() * sizeof(uint32_t), run_hits * record_bytes, options);
        }
        const char* records = static_cast<const char*>(hits_.data()); // null while no hit was ever filled
        for (uint64_t i = begin; i < end; ++i) {
            const uint32_t k = offsets[i - begin];
            on_element(i, !on_host[i], records + uint64_t(k) * record_bytes, offsets[i - begin + 1] - k);
        }
        begin = end;
        if (options.progress) {
            options.progress(end * primitive_count_, q.count * primitive_count_);
        }
    }
    ctx_.throw_if_new_messages(messages_before);
}

} // namespace vkisect::detail
