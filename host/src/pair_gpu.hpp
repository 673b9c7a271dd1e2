// The GPU side shared by every pair query (2D segment x segment, 3D segment x
// triangle), for the host API (PairGpu: host arrays in, results out) and the
// record API (vkisect::Recorder: the caller's command buffer and buffers).
// Both record the same tiles with record_pair_tile().
//
// Kernel families follow one binding convention (shaders/seg2d.comp,
// shaders/segtri.comp, shaders/hit_scan.comp): see PairBinding. Push
// constants are a PairDispatch (shaders/common/pair_dispatch.glsl).
#pragma once

#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "huge_pages.hpp"
#include "pair_tiling.hpp"
#include "shared_types.hpp"

#include <vkisect/query_options.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace vkisect::detail {

// One compiled kernel variant and the context pipeline slot it lives in.
struct PairKernel {
    uint32_t pipeline_id;
    std::span<const uint32_t> spirv;
    // A elements one workgroup processes: 64 invocations times the A
    // elements each holds (the kernel's *_A_PER_INVOCATION).
    uint32_t a_per_workgroup = 64;
    // Non-zero: the kernel runs this many workgroups whatever the tile (the
    // hit scan, one; the finish kernels, a grid they stride through).
    uint32_t fixed_groups = 0;
    // The kernel takes B spread over workgroup rows (pair_b_row_range in
    // shaders/common/pair_kernel.glsl) and then adds its per-A results
    // atomically: the count kernels and segtri any.
    bool spreads_b = false;
    // Loop iterations of one invocation per B element of a tile, at most
    // (llvmpipe's cap, pair_tiling.hpp): two passes, or the pass kernels'
    // pass 1 and up to K segments' pass 2.
    uint32_t b_iterations = 2;
    // Bindings read as uniform texel buffers instead of storage buffers
    // (bit i: binding i; the kernel declares a usamplerBuffer), of 16-byte
    // texels (VK_FORMAT_R32G32B32A32_UINT) or, in word_texel_bindings, of
    // 4-byte texels (VK_FORMAT_R32_UINT). llvmpipe fetches a texel for all
    // lanes at once, where it loads from a storage buffer lane by lane
    // (BENCHMARKS.md, "Texel buffers"). Only for buffers the library
    // allocates (GpuBuffer), not a caller's: their usage must allow it.
    uint32_t texel_bindings = 0;
    uint32_t word_texel_bindings = 0;
    // With texel bindings: the same kernel reading those bindings as storage
    // buffers, for buffers past the device's maxTexelBufferElements.
    const PairKernel* storage_twin = nullptr;
};

// `kernel`, or its storage twin where its texel bindings would hold more
// than `limits` allow: `texels`, the most texels one of them holds.
inline const PairKernel& kernel_for_texels(const PairKernel& kernel, uint64_t texels, const TilingLimits& limits)
{
    return kernel.storage_twin != nullptr && texels > limits.max_texel_elements ? *kernel.storage_twin : kernel;
}

// The kernels of a hits query: per-A counts, then (after the offsets) the
// B index of each hit, then each hit's whole record (shaders/common/hit_finish.glsl).
struct HitKernels {
    const PairKernel& count;
    const PairKernel& fill;
    const PairKernel& finish;
};

enum PairBinding : uint32_t {
    bind_a = 0,       // A elements of the tile
    bind_b = 1,       // B elements of the tile
    bind_per_a = 2,   // one record per A element (counts, flags, closest hits; fill: hit offsets)
    bind_out = 3,     // hit records or dense kinds
    bind_a_count = 4, // uint: number of A elements of the query
    bind_b_count = 5, // uint: number of B elements of the query
    bind_counter = 6, // HitCounter (hit scan; finish kernels with PAIR_FLAG_RANGE_FROM_COUNTER)
    pair_binding_count = 7
};

// The most storage buffers a kernel binds (shaders/seg2d_groups.comp: 8).
constexpr uint32_t max_kernel_bindings = 8;

// A buffer range a query reads or writes; elements of `stride` bytes.
struct PairSpan {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize range = 0;
};

// Where one query's data lives. a, b and per_a are indexed by global element
// (a tile binds its part); per_a with per_a_tile_local is a scratch buffer
// whose element 0 is the tile's first A element.
struct PairSources {
    PairSpan a, b, per_a, out, a_count, b_count, counter;
    uint64_t a_bytes = 0, b_bytes = 0, per_a_bytes = 0;
    bool per_a_tile_local = false;
    uint32_t flags = 0; // PAIR_FLAG_A_RAYS, PAIR_FLAG_SELF
};

// Descriptor sets for recorded dispatches, one per dispatch, from pools that
// grow as needed; reset() frees them all (after the commands completed).
class DescriptorArena {
public:
    explicit DescriptorArena(Context::Impl& context) : ctx_(context) {}
    ~DescriptorArena();
    DescriptorArena(const DescriptorArena&) = delete;
    DescriptorArena& operator=(const DescriptorArena&) = delete;
    VkDescriptorSet allocate(VkDescriptorSetLayout layout);
    // A texel view of `range` in `format` (VK_FORMAT_R32G32B32A32_UINT or
    // VK_FORMAT_R32_UINT; the offset a multiple of the device's
    // minTexelBufferOffsetAlignment, the range's whole texels within
    // maxTexelBufferElements), kept until reset().
    VkBufferView texel_view(const VkDescriptorBufferInfo& range, VkFormat format);
    void reset();

private:
    Context::Impl& ctx_;
    std::vector<VkDescriptorPool> pools_;
    std::vector<VkBufferView> views_;
    size_t current_ = 0;    // pool allocated from
    uint32_t left_ = 0;     // sets left in it
};

// Records one dispatch of `kernel` for the tile's A range (or its
// fixed_groups workgroups), binding the tile's parts of `src`, followed
// by a compute-to-compute barrier. With b_rows > 1 (only for a kernel that
// spreads_b, with PAIR_FLAG_ACCUMULATE set and its per-A range already
// initialised) the tile's B is spread over that many workgroup rows. Call
// with the context's query_mutex held (pipelines are created on first use).
void record_pair_tile(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const PairKernel& kernel,
                      const PairSources& src, const PairTile& tile, const shared::PairDispatch& pc,
                      uint32_t b_rows = 1);

// Records one dispatch of `kernel` (groups_x x groups_y workgroups) with
// its storage buffers (binding i = bindings[i]; a null buffer is left
// unwritten: the kernel must not use that binding; at most
// max_kernel_bindings) and push constants, followed by a compute-to-compute
// barrier. record_pair_tile and the scene kernels record through it. Call
// with the context's query_mutex held.
void record_dispatch(Context::Impl& ctx, VkCommandBuffer cb, DescriptorArena& arena, const PairKernel& kernel,
                     std::span<const VkDescriptorBufferInfo> bindings, const void* push_constants,
                     uint32_t push_constant_bytes, uint32_t groups_x, uint32_t groups_y = 1);

// One dispatch on its own: recorded (record_dispatch) into the context's
// command buffer, submitted and waited for (Context::Impl::submit_and_wait,
// `stats` filled in and its dispatches counted), the arena's descriptor
// sets then reset. Call with the context's query_mutex held.
void submit_dispatch(Context::Impl& ctx, DescriptorArena& arena, const PairKernel& kernel,
                     std::span<const VkDescriptorBufferInfo> bindings, const void* push_constants,
                     uint32_t push_constant_bytes, uint32_t groups_x, QueryStats* stats);

// Records zeroing `bytes` of `buffer` from `offset` (a multiple of 4),
// followed by a transfer-to-compute barrier.
void record_zero_fill(Context::Impl& ctx, VkCommandBuffer cb, VkBuffer buffer, VkDeviceSize offset, VkDeviceSize bytes);

// Workgroups in all that a query's dispatch aims for when its kernel
// spreads_b: every core of a CPU device busy (lavapipe runs one workgroup
// per thread at a time) and more than one per compute unit of a small GPU.
inline constexpr uint32_t target_workgroups = 64;
// The shortest share of B a workgroup row gets: each row reloads its A
// elements, which stays negligible next to this many B elements.
inline constexpr uint64_t min_b_per_row = 512;

// The workgroup rows to spread a tile's B over (1: none) for `kernel`:
// enough for target_workgroups with the tile's A workgroups, each row
// holding at least min_b_per_row elements.
uint32_t b_rows_for(const PairKernel& kernel, const PairTile& tile);

// The push constants of a tile.
shared::PairDispatch tile_push_constants(const PairSources& src, const PairTile& tile, uint32_t extra_flags);

// The tiling limits of the context's device (lowered by options, if set).
TilingLimits device_tiling_limits(const Context::Impl& ctx, const QueryOptions& options);

// The inputs of one host-API query, as tightly packed element arrays.
struct PairInput {
    const void* a = nullptr;
    uint64_t n_a = 0;
    uint64_t a_bytes = 0; // bytes per A element
    const void* b = nullptr; // ignored when self
    uint64_t n_b = 0;
    uint64_t b_bytes = 0;
    bool self = false;
    uint32_t flags = 0; // PAIR_FLAG_A_RAYS
};

// The host API's runner: uploads, then records and submits tile by tile.
class PairGpu {
public:
    explicit PairGpu(Context::Impl& context) : ctx_(context) {}

    // Runs `kernel` on every tile; its per-A records (record_bytes each) are
    // combined across the B tiles of an A range by the kernel itself
    // (PAIR_FLAG_ACCUMULATE on every tile but the first) and copied to
    // `out` (n_a records).
    void per_a(const PairInput& input, const PairKernel& kernel, uint64_t record_bytes, void* out,
               const QueryOptions& options);

    // Every hit record (record_bytes each): per tile the count kernel writes
    // each A element's hit count, the host turns them into exclusive offsets,
    // the fill kernel stores each element's hits at its offset, in B order,
    // and the finish kernel completes their records; output larger than one
    // binding is filled in several A sub-ranges.
    // on_tile_hits receives each tile's number of hits once its counts are
    // known, before its records; on_records receives the records in (A,
    // B-tile, B) order. Returns whether B needed several tiles (then the
    // caller sorts by (a, b)).
    bool hits(const PairInput& input, const HitKernels& kernels, uint64_t record_bytes,
              const std::function<void(uint64_t tile_hits)>& on_tile_hits,
              const std::function<void(const void* records, uint64_t count)>& on_records, const QueryOptions& options);

    // The 4-byte kind of every pair: on_tile receives each tile's a_count x
    // b_count kinds, row-major.
    void pairs(const PairInput& input, const PairKernel& kernel,
               const std::function<void(const PairTile& tile, const uint32_t* kinds)>& on_tile,
               const QueryOptions& options);

    // Typed form of hits(): appends the records to `out` as T (same layout).
    // Each tile's records are reserved at once, so that `out` does not grow
    // (and copy what it holds) while a tile's sub-ranges arrive.
    template <class T>
    bool hits(const PairInput& input, const HitKernels& kernels, std::vector<T>& out, const QueryOptions& options)
    {
        return hits(
            input, kernels, sizeof(T),
            [&](uint64_t tile_hits) {
                const size_t needed = out.size() + tile_hits;
                if (out.capacity() < needed) {
                    out.reserve(std::max<size_t>(needed, out.size() == 0 ? needed : 2 * out.capacity()));
                    advise_huge_pages(out.data(), out.capacity() * sizeof(T));
                }
            },
            [&](const void* records, uint64_t n) {
                const T* first = static_cast<const T*>(records);
                out.insert(out.end(), first, first + n);
            },
            options);
    }

private:
    struct Run;
    // Validation-message check, locking, upload and tiling around per_tile.
    // Returns whether B needed several tiles.
    bool run(const PairInput& input, const PairShape& shape, const QueryOptions& options,
             const std::function<void(Run&, const PairTile&)>& per_tile);

    Context::Impl& ctx_;
    // The hits queries' record buffer, kept for the next query (at most one
    // binding, maxStorageBufferRange): a fresh one costs every query the page
    // faults of its first writes (BENCHMARKS.md). Used under the context's
    // query mutex.
    GpuBuffer hit_output_;
};

} // namespace vkisect::detail
