// The GPU 3D backend: shaders/segtri.comp in its five variants, run through
// the shared pair machinery (pair_gpu.hpp). In exact precision the kernels
// leave the pairs within the filter's bound undecided (shaders/common/
// segtri.glsl), and the host decides them with the C++ formula: undecided
// hit records and pair kinds one by one, closest and any per segment.
#include "context_impl.hpp"
#include "kernels.hpp"
#include "pair_gpu.hpp"
#include "segtri_scene_common.hpp"
#include "shared_formulas.hpp"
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
        bool several_tiles = gpu_.hits(pair_input(q), kernels_for(options).hits, out, options);
        // Undecided candidates: decided here; the misses among them dropped.
        std::erase_if(out, [&](SegTriHit& h) {
            if (!undecided(h.kind)) {
                return false;
            }
            shared::SegTriRecord r = decide_on_host(q, h.seg, h.tri, false);
            r.seg = h.seg;
            r.tri = h.tri;
            h = detail::to_public(r);
            return !is_hit(h.kind);
        });
        if (several_tiles) {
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
        gpu_.per_a(pair_input(q), kernels_for(options).closest, sizeof(SegTriHit), best.data(), options);
        on_host(
            q, options, [&](size_t i) { return undecided(best[i].kind); },
            [&](const SegTriQuery& sub, const std::vector<uint32_t>& seg, const QueryOptions& host) {
                for (size_t k = 0; k < seg.size(); ++k) {
                    best[seg[k]].kind = SegTriKind::disjoint;
                }
                for (SegTriHit h : cpu_->closest(sub, host)) {
                    h.seg = seg[h.seg];
                    best[h.seg] = h;
                }
            });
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
        gpu_.per_a(pair_input(q), kernels_for(options).any, sizeof(uint32_t), found.data(), options);
        // 1: a hit; 2 (exact precision): none found, and a pair left to the host.
        on_host(
            q, options, [&](size_t i) { return found[i] == 2u; },
            [&](const SegTriQuery& sub, const std::vector<uint32_t>& seg, const QueryOptions& host) {
                std::vector<uint32_t> any = cpu_->any(sub, host);
                for (size_t k = 0; k < seg.size(); ++k) {
                    found[seg[k]] = any[k];
                }
            });
        for (uint32_t& f : found) {
            f &= 1u;
        }
        return found;
    }

    std::vector<uint32_t> count(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_gpu_scene(context_, q.triangles)->count({q.segments, q.rays}, options);
        }
        std::vector<uint32_t> counts(q.segments.size(), 0);
        detail::PairInput in = pair_input(q);
        in.flags |= shared::PAIR_FLAG_MARK_UNDECIDED; // exact precision: bit 31 marks a segment for the host
        gpu_.per_a(in, kernels_for(options).count, sizeof(uint32_t), counts.data(), options);
        constexpr uint32_t marked = 0x80000000u;
        on_host(q, options, [&](size_t i) { return (counts[i] & marked) != 0; },
                [&](const SegTriQuery& sub, const std::vector<uint32_t>& seg, const QueryOptions& host) {
                    std::vector<uint32_t> n = cpu_->count(sub, host);
                    for (size_t k = 0; k < seg.size(); ++k) {
                        counts[seg[k]] = n[k];
                    }
                });
        return counts;
    }

    std::vector<SegTriKind> pairs(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        std::vector<SegTriKind> kinds(q.pair_count());
        const uint64_t n_b = q.triangles.size();
        gpu_.pairs(
            pair_input(q), kernels_for(options).pairs,
            [&](const PairTile& tile, const uint32_t* tile_kinds) {
                for (uint64_t i = 0; i < tile.a_count; ++i) {
                    std::memcpy(&kinds[(tile.a_begin + i) * n_b + tile.b_begin], tile_kinds + i * tile.b_count,
                                tile.b_count * sizeof(uint32_t));
                }
            },
            options);
        for (size_t k = 0; k < kinds.size(); ++k) {
            if (undecided(kinds[k])) {
                kinds[k] = static_cast<SegTriKind>(decide_on_host(q, k / n_b, k % n_b, true).kind);
            }
        }
        return kinds;
    }

private:
    static const detail::SegTriKernels& kernels_for(const QueryOptions& options)
    {
        return detail::segtri_kernels(options.precision);
    }

    static bool undecided(SegTriKind kind) { return static_cast<uint32_t>(kind) == shared::SEGTRI_KIND_UNDECIDED; }

    // Pair (i, j) in exact precision, by the C++ formula; with miss_kinds
    // the kind of a miss too (pairs()).
    static shared::SegTriRecord decide_on_host(const SegTriQuery& q, size_t i, size_t j, bool miss_kinds)
    {
        using shared::vec3;
        const Segment3D& s = q.segments[i];
        const Triangle3D& t = q.triangles[j];
        const vec3 p0(s.x0, s.y0, s.z0), p1(s.x1, s.y1, s.z1);
        const vec3 v0(t.x0, t.y0, t.z0), v1(t.x1, t.y1, t.z1), v2(t.x2, t.y2, t.z2);
        return miss_kinds ? shared::segtri_intersect(p0, p1, v0, v1, v2, q.rays, true)
                          : shared::segtri_intersect_hit(p0, p1, v0, v1, v2, q.rays, true);
    }

    // The segments for which `flagged` holds, queried again on the CPU
    // backend (all their pairs, exact): answer(sub_query, their indices,
    // the options for it).
    template <class Flagged, class Answer>
    void on_host(const SegTriQuery& q, const QueryOptions& options, Flagged flagged, Answer answer)
    {
        std::vector<uint32_t> seg;
        std::vector<Segment3D> segments;
        for (size_t i = 0; i < q.segments.size(); ++i) {
            if (flagged(i)) {
                seg.push_back(static_cast<uint32_t>(i));
                segments.push_back(q.segments[i]);
            }
        }
        if (!seg.empty()) {
            // The GPU query's own stats and progress stay the GPU's.
            QueryOptions host = options;
            host.stats = nullptr;
            host.progress = nullptr;
            answer(SegTriQuery{segments, q.triangles, q.rays}, seg, host);
        }
    }

    Context& context_;
    detail::PairGpu gpu_;
    std::unique_ptr<SegTriBackend> cpu_ = make_cpu_segtri();
};

} // namespace

std::unique_ptr<SegTriBackend> make_gpu_segtri(Context& context)
{
    return std::make_unique<GpuSegTri>(context);
}

} // namespace vkisect
