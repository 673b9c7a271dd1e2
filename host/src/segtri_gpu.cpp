// The GPU 3D backend: shaders/segtri.comp in its five variants, run through
// the shared pair machinery (pair_gpu.hpp).
#include "context_impl.hpp"
#include "kernels.hpp"
#include "pair_gpu.hpp"
#include "segtri_scene_common.hpp"
#include "shared_types.hpp"

#include <vkisect/segtri.hpp>


#include <algorithm>
#include <cstring>

namespace vkisect {
namespace {

using detail::PairKernel;
using detail::PairTile;


detail::PairInput pair_input(const SegTriQuery& q)
{
    detail::PairInput in;
    in.a = q.segments.data();
    in.n_a = q.segments.size();
    in.a_bytes = sizeof(Segment3D);
    in.b = q.triangles.data();
    in.n_b = q.triangles.size();
    in.b_bytes = sizeof(Triangle3D);
    in.flags = q.rays ? shared::PAIR_FLAG_A_RAYS : 0u;
    return in;
}

class GpuSegTri final : public SegTriBackend {
public:
    explicit GpuSegTri(Context& context) : context_(context), gpu_(context.impl()) {}

    std::string_view name() const override { return "gpu"; }

    std::vector<SegTriHit> hits(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_gpu_scene(context_, q.triangles)->hits({q.segments, q.rays}, options);
        }
        std::vector<SegTriHit> out;
        if (gpu_.hits(pair_input(q), kernels_for(options, "segtri hits").hits, out, options)) {
            std::sort(out.begin(), out.end(), [](const SegTriHit& x, const SegTriHit& y) {
                return x.seg != y.seg ? x.seg < y.seg : x.tri < y.tri;
            });
        }
        return out;
    }

    std::vector<SegTriHit> closest(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_gpu_scene(context_, q.triangles)->closest({q.segments, q.rays}, options);
        }
        std::vector<SegTriHit> best(q.segments.size());
        gpu_.per_a(pair_input(q), kernels_for(options, "segtri closest").closest, sizeof(SegTriHit), best.data(), options);
        std::erase_if(best, [](const SegTriHit& h) { return !is_hit(h.kind); });
        return best;
    }

    std::vector<uint32_t> any(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_gpu_scene(context_, q.triangles)->any({q.segments, q.rays}, options);
        }
        std::vector<uint32_t> found(q.segments.size(), 0);
        gpu_.per_a(pair_input(q), kernels_for(options, "segtri any").any, sizeof(uint32_t), found.data(), options);
        return found;
    }

    std::vector<uint32_t> count(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_gpu_scene(context_, q.triangles)->count({q.segments, q.rays}, options);
        }
        std::vector<uint32_t> counts(q.segments.size(), 0);
        gpu_.per_a(pair_input(q), kernels_for(options, "segtri count").count, sizeof(uint32_t), counts.data(), options);
        return counts;
    }

    std::vector<SegTriKind> pairs(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        std::vector<SegTriKind> kinds(q.pair_count());
        const uint64_t n_b = q.triangles.size();
        gpu_.pairs(
            pair_input(q), kernels_for(options, "segtri pairs").pairs,
            [&](const PairTile& tile, const uint32_t* tile_kinds) {
                for (uint64_t i = 0; i < tile.a_count; ++i) {
                    std::memcpy(&kinds[(tile.a_begin + i) * n_b + tile.b_begin], tile_kinds + i * tile.b_count,
                                tile.b_count * sizeof(uint32_t));
                }
            },
            options);
        return kinds;
    }

private:
    // The kernels of the options' precision (exact needs shaderFloat64).
    const detail::SegTriKernels& kernels_for(const QueryOptions& options, const char* what) const
    {
        return detail::segtri_kernels(options.precision, context_.impl().float64, what);
    }

    Context& context_;
    detail::PairGpu gpu_;
};

} // namespace

std::unique_ptr<SegTriBackend> make_gpu_segtri(Context& context)
{
    return std::make_unique<GpuSegTri>(context);
}

} // namespace vkisect
