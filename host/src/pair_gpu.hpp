// The GPU side shared by every pair query (2D segment x segment, 3D segment x
// triangle): upload, tiling (pair_tiling.hpp), dispatch, and the three ways a
// pair kernel family produces output.
//
// Kernel families follow one binding convention (see shaders/seg2d.comp and
// shaders/segtri.comp): binding 0 = A elements, 1 = B elements, 2 = one
// record per A element (counts, flags, closest hits; for fill kernels the
// exclusive hit offsets), 3 = hit records or dense kinds; push constants are
// a PairDispatch (shaders/common/pair_dispatch.glsl).
#pragma once

#include "context_impl.hpp"
#include "pair_tiling.hpp"

#include <vkisect/query_options.hpp>

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace vkisect::detail {

// One compiled kernel variant and the context pipeline slot it lives in.
struct PairKernel {
    uint32_t pipeline_id;
    std::span<const uint32_t> spirv;
};

// The inputs of one query, as tightly packed element arrays, uploaded as they are.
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
    // and the fill kernel writes each element's hits at its offset, in B order;
    // output larger than one binding is filled in several A sub-ranges.
    // on_records receives the records in (A, B-tile, B) order. Returns whether
    // B needed several tiles (then the caller sorts by (a, b)).
    bool hits(const PairInput& input, const PairKernel& count, const PairKernel& fill, uint64_t record_bytes,
              const std::function<void(const void* records, uint64_t count)>& on_records, const QueryOptions& options);

    // The 4-byte kind of every pair: on_tile receives each tile's a_count x
    // b_count kinds, row-major.
    void pairs(const PairInput& input, const PairKernel& kernel,
               const std::function<void(const PairTile& tile, const uint32_t* kinds)>& on_tile,
               const QueryOptions& options);

    // Typed form of hits(): appends the records to `out` as T (same layout).
    template <class T>
    bool hits(const PairInput& input, const PairKernel& count, const PairKernel& fill, std::vector<T>& out,
              const QueryOptions& options)
    {
        return hits(
            input, count, fill, sizeof(T),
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
};

} // namespace vkisect::detail
