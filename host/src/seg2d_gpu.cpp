// The GPU 2D backend: shaders/seg2d.comp's variants, run through the shared
// pair machinery (pair_gpu.hpp), or the broad phase: a BVH over B built on
// the host for the query and traversed by shaders/seg2d_bvh.comp
// (bvh_gpu.hpp), elements the device left unfinished finished on the host.
#include "bvh_gpu.hpp"
#include "context_impl.hpp"
#include "kernels.hpp"
#include "pair_gpu.hpp"
#include "seg2d_broad_phase.hpp"
#include "seg2d_groups.hpp"
#include "shared_types.hpp"

#include <vkisect/seg2d.hpp>


#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>

namespace vkisect {
namespace {

using detail::PairKernel;
using detail::PairTile;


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

// The broad phase of one query: the BVH of its B side, on the host (for
// the elements the device leaves unfinished) and in device buffers.
struct BroadPhase {
    detail::Bvh2D bvh;
    double build_seconds;
    detail::Bvh2DView view;
    detail::BvhDeviceQueries device;
    detail::BvhQueryElements elements;

    BroadPhase(Context::Impl& ctx, const Seg2DQuery& query, detail::BroadPhaseBuild built)
        : bvh(std::move(built.bvh)),
          build_seconds(built.seconds),
          view(detail::view_of(bvh)),
          device(ctx, bvh.nodes.data(), bvh.nodes.size(), bvh.segments.data(), bvh.segments.size(),
                 sizeof(Segment2D), bvh.segment_index.data(), "segments"),
          elements{query.a.data(), query.a.size(), sizeof(Segment2D),
                   (query.a_rays ? shared::PAIR_FLAG_A_RAYS : 0u) | (query.self ? shared::PAIR_FLAG_SELF : 0u)}
    {
    }
};

// The broad phase by groups (seg2d_groups.hpp) for the hits and counts of
// segments: the BVH of B and the plan, or nothing for rays and for plans
// that do not fit the device's bindings (then the per-element traversal).
struct GroupedBroadPhase {
    detail::Bvh2D bvh;
    detail::Seg2DGroupPlan plan;
    double build_seconds = 0;
};

std::optional<GroupedBroadPhase> grouped_broad_phase(Context::Impl& ctx, const Seg2DQuery& query,
                                                     detail::BroadPhaseBuild& built, const QueryOptions& options,
                                                     bool for_hits)
{
    if (query.a_rays) {
        return std::nullopt;
    }
    const auto start = std::chrono::steady_clock::now();
    std::optional<detail::Seg2DGroupPlan> plan =
        detail::plan_seg2d_groups_for(ctx, detail::view_of(built.bvh), query, options, for_hits);
    if (!plan) {
        return std::nullopt;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return GroupedBroadPhase{std::move(built.bvh), std::move(*plan), built.seconds + seconds};
}

class GpuSeg2D final : public Seg2DBackend {
public:
    explicit GpuSeg2D(Context& context) : gpu_ctx_(context.impl()), gpu_(context.impl()) {}

    std::string_view name() const override { return "gpu"; }

    std::vector<Hit2D> hits(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const detail::Seg2DKernels& kernels = kernels_for(options, "seg2d hits");
        std::vector<Hit2D> out;
        if (detail::use_broad_phase(name(), query, options)) {
            detail::BroadPhaseBuild built = detail::build_broad_phase(query, 0);
            if (std::optional<GroupedBroadPhase> g = grouped_broad_phase(gpu_ctx_, query, built, options, true)) {
                out = detail::seg2d_groups_hits(gpu_ctx_, g->bvh, g->plan, query, options);
                detail::report_build(options, g->build_seconds);
                return out;
            }
            BroadPhase bp(gpu_ctx_, query, std::move(built));
            bp.device.hits(
                bp.elements, kernels.bvh_count, kernels.bvh_fill,
                sizeof(shared::Hit2DRecord),
                [&](uint64_t i, bool on_device, const void* records, uint64_t n) {
                    if (!on_device) {
                        detail::bvh2d_hits(bp.view, query.a[i], query.a_rays,
                                           detail::pair_filter(query, options, i, false), out);
                        return;
                    }
                    const size_t first = out.size();
                    const auto* r = static_cast<const shared::Hit2DRecord*>(records);
                    for (uint64_t k = 0; k < n; ++k) {
                        out.push_back(detail::to_public(r[k]));
                    }
                    std::sort(out.begin() + first, out.end(),
                              [](const Hit2D& x, const Hit2D& y) { return x.b < y.b; });
                },
                options);
            detail::report_build(options, bp.build_seconds);
            return out;
        }
        if (gpu_.hits(pair_input(query), kernels.hits, out, options)) {
            std::sort(out.begin(), out.end(), [](const Hit2D& x, const Hit2D& y) {
                return x.a != y.a ? x.a < y.a : x.b < y.b;
            });
        }
        return out;
    }

    std::vector<uint32_t> count(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const detail::Seg2DKernels& kernels = kernels_for(options, "seg2d count");
        std::vector<uint32_t> counts(query.a.size(), 0);
        if (detail::use_broad_phase(name(), query, options)) {
            detail::BroadPhaseBuild built = detail::build_broad_phase(query, 0);
            if (std::optional<GroupedBroadPhase> g = grouped_broad_phase(gpu_ctx_, query, built, options, false)) {
                counts = detail::seg2d_groups_count(gpu_ctx_, g->bvh, g->plan, query, options);
                detail::report_build(options, g->build_seconds);
                return counts;
            }
            BroadPhase bp(gpu_ctx_, query, std::move(built));
            bp.device.per_element(
                bp.elements, kernels.bvh_count, sizeof(uint32_t),
                [&](uint64_t first, uint64_t n, const void* results) {
                    const auto* r = static_cast<const uint32_t*>(results);
                    for (uint64_t k = 0; k < n; ++k) {
                        const uint64_t i = first + k;
                        counts[i] = r[k] != shared::BVH_UNFINISHED
                                        ? r[k]
                                        : detail::bvh2d_count(bp.view, query.a[i], query.a_rays,
                                                              detail::pair_filter(query, options, i, false));
                    }
                },
                options);
            detail::report_build(options, bp.build_seconds);
            return counts;
        }
        gpu_.per_a(pair_input(query), kernels.count, sizeof(uint32_t), counts.data(), options);
        return counts;
    }

    std::vector<Hit2D> closest(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const detail::Seg2DKernels& kernels = kernels_for(options, "seg2d closest");
        if (detail::use_broad_phase(name(), query, options)) {
            return detail::closest_in_spatial_order(query, 0, [&](const Seg2DQuery& q) {
                std::vector<Hit2D> out;
                detail::reserve_huge(out, q.a.size()); // at most one per element; pages untouched stay unbacked
                BroadPhase bp(gpu_ctx_, q, detail::build_broad_phase(q, 0));
                bp.device.per_element(
                    bp.elements, kernels.bvh_closest, sizeof(shared::Hit2DRecord),
                    [&](uint64_t first, uint64_t n, const void* results) {
                        const auto* r = static_cast<const shared::Hit2DRecord*>(results);
                        for (uint64_t k = 0; k < n; ++k) {
                            const uint64_t i = first + k;
                            shared::Hit2DRecord h = r[k];
                            if (h.kind == shared::BVH_UNFINISHED) {
                                h = detail::bvh2d_closest(bp.view, q.a[i], q.a_rays,
                                                          detail::pair_filter(q, options, i, true));
                            }
                            if (shared::seg2d_is_hit(h.kind)) {
                                out.push_back(detail::to_public(h));
                            }
                        }
                    },
                    options);
                detail::report_build(options, bp.build_seconds);
                return out;
            });
        }
        // Every pair: a within() query runs as between(a, a) without the
        // pairs (i, i) (PAIR_FLAG_SELF in the closest kernel).
        detail::PairInput in = pair_input(query);
        if (query.self) {
            in.self = false;
            in.b = query.a.data();
            in.flags |= shared::PAIR_FLAG_SELF;
        }
        std::vector<Hit2D> best(query.a.size());
        gpu_.per_a(in, kernels.closest, sizeof(Hit2D), best.data(), options);
        std::erase_if(best, [](const Hit2D& h) { return !is_hit(h.kind); });
        return best;
    }

    std::vector<Kind2D> pairs(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const detail::Seg2DKernels& kernels = kernels_for(options, "seg2d pairs");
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
        gpu_.pairs(pair_input(query), kernels.pairs, on_tile, options);
        return kinds;
    }

private:
    // The kernels of the options' precision (exact needs shaderFloat64).
    const detail::Seg2DKernels& kernels_for(const QueryOptions& options, const char* what) const
    {
        return detail::seg2d_kernels(options.precision, gpu_ctx_.float64, what);
    }

    Context::Impl& gpu_ctx_;
    detail::PairGpu gpu_;
};

} // namespace

std::unique_ptr<Seg2DBackend> make_gpu_seg2d(Context& context)
{
    return std::make_unique<GpuSeg2D>(context);
}

} // namespace vkisect
