// The GPU 2D backend: shaders/seg2d.comp in its three variants, run through
// the shared pair machinery (pair_gpu.hpp).
#include "context_impl.hpp"
#include "kernels.hpp"
#include "pair_gpu.hpp"
#include "shared_types.hpp"

#include <vkisect/seg2d.hpp>


#include <algorithm>
#include <cstring>

namespace vkisect {
namespace {

using detail::PairKernel;
using detail::PairTile;

using detail::seg2d_count_kernel;
using detail::seg2d_hit_kernels;
using detail::seg2d_pairs_kernel;

detail::PairInput pair_input(const Seg2DQuery& query)
{
    detail::PairInput in;
    in.a = query.a.data();
    in.n_a = query.a.size();
    in.a_bytes = sizeof(Segment2D);
    in.b = query.b.data();
    in.n_b = query.self ? query.a.size() : query.b.size();
    in.b_bytes = sizeof(Segment2D);
    in.self = query.self;
    in.flags = query.a_rays ? shared::PAIR_FLAG_A_RAYS : 0u;
    return in;
}

class GpuSeg2D final : public Seg2DBackend {
public:
    explicit GpuSeg2D(Context& context) : gpu_(context.impl()) {}

    std::string_view name() const override { return "gpu"; }

    std::vector<Hit2D> hits(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        std::vector<Hit2D> out;
        if (gpu_.hits(pair_input(query), seg2d_hit_kernels, out, options)) {
            std::sort(out.begin(), out.end(), [](const Hit2D& x, const Hit2D& y) {
                return x.a != y.a ? x.a < y.a : x.b < y.b;
            });
        }
        return out;
    }

    std::vector<uint32_t> count(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        std::vector<uint32_t> counts(query.a.size(), 0);
        gpu_.per_a(pair_input(query), seg2d_count_kernel, sizeof(uint32_t), counts.data(), options);
        return counts;
    }

    std::vector<Kind2D> pairs(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        std::vector<Kind2D> kinds(query.pair_count());
        const uint64_t n = query.a.size();
        const uint64_t n_b = query.self ? n : query.b.size();
        auto on_tile = [&](const PairTile& tile, const uint32_t* tile_kinds) {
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
        };
        gpu_.pairs(pair_input(query), seg2d_pairs_kernel, on_tile, options);
        return kinds;
    }

private:
    detail::PairGpu gpu_;
};

} // namespace

std::unique_ptr<Seg2DBackend> make_gpu_seg2d(Context& context)
{
    return std::make_unique<GpuSeg2D>(context);
}

} // namespace vkisect
