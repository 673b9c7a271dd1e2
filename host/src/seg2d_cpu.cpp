// The C++ 2D reference backend: the shaders' formula source compiled as C++
// (shared_formulas.hpp), on every core; every pair, or the broad phase's
// candidates (a BVH over B, seg2d_broad_phase.hpp).
#include "parallel_rows.hpp"
#include "seg2d_broad_phase.hpp"
#include "shared_formulas.hpp"

#include <vkisect/seg2d.hpp>

namespace vkisect {
namespace {

shared::Hit2DRecord intersect(const Segment2D& a, const Segment2D& b, bool a_ray, const QueryOptions& options)
{
    return shared::seg2d_intersect(shared::vec2(a.x0, a.y0), shared::vec2(a.x1, a.y1), shared::vec2(b.x0, b.y0),
                                   shared::vec2(b.x1, b.y1), a_ray, options.precision == Precision::exact);
}

class CpuSeg2D final : public Seg2DBackend {
public:
    explicit CpuSeg2D(unsigned threads)
        : threads_(detail::cpu_threads(threads))
    {
    }

    std::string_view name() const override { return "cpu"; }

    std::vector<Hit2D> hits(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        std::vector<std::vector<Hit2D>> per_chunk((query.a.size() + chunk_rows - 1) / chunk_rows);
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        if (broad_phase_rows(query, options, [&](const detail::Bvh2DView& view, size_t chunk, size_t i) {
                detail::bvh2d_hits(view, query.a[i], query.a_rays, detail::pair_filter(query, options, i, false),
                                   per_chunk[chunk]);
            })) {
            return detail::concatenate(per_chunk);
        }
        detail::for_each_row(query.a.size(), query.self ? query.a.size() : query.b.size(), query.self, threads_, options, chunk_rows, [&](size_t chunk, size_t i, size_t j_begin, size_t n_b) {
            for (size_t j = j_begin; j < n_b; ++j) {
                shared::Hit2DRecord h = intersect(query.a[i], b[j], query.a_rays, options);
                if (shared::seg2d_is_hit(h.kind)) {
                    h.a = static_cast<uint32_t>(i);
                    h.b = static_cast<uint32_t>(j);
                    per_chunk[chunk].push_back(detail::to_public(h));
                }
            }
        });
        return detail::concatenate(per_chunk);
    }

    std::vector<uint32_t> count(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        std::vector<uint32_t> counts(query.a.size(), 0);
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        if (broad_phase_rows(query, options, [&](const detail::Bvh2DView& view, size_t, size_t i) {
                counts[i] = detail::bvh2d_count(view, query.a[i], query.a_rays,
                                                detail::pair_filter(query, options, i, false));
            })) {
            return counts;
        }
        detail::for_each_row(query.a.size(), query.self ? query.a.size() : query.b.size(), query.self, threads_, options, 64, [&](size_t, size_t i, size_t j_begin, size_t n_b) {
            uint32_t n = 0;
            const bool exact = options.precision == Precision::exact;
            for (size_t j = j_begin; j < n_b; ++j) {
                const Segment2D& sa = query.a[i];
                const Segment2D& sb = b[j];
                n += shared::seg2d_meets(shared::vec2(sa.x0, sa.y0), shared::vec2(sa.x1, sa.y1),
                                         shared::vec2(sb.x0, sb.y0), shared::vec2(sb.x1, sb.y1), query.a_rays,
                                         exact)
                         ? 1u
                         : 0u;
            }
            counts[i] = n;
        });
        return counts;
    }

    std::vector<Hit2D> closest(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        if (detail::use_broad_phase(name(), query, options)) {
            return detail::closest_in_spatial_order(
                query, threads_, [&](const Seg2DQuery& q) { return closest_through_bvh(q, options); });
        }
        std::vector<std::vector<Hit2D>> per_chunk((query.a.size() + chunk_rows - 1) / chunk_rows);
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        rows(query, options, [&](size_t chunk, size_t i) {
            shared::Hit2DRecord best{};
            best.kind = shared::SEG2D_KIND_DISJOINT;
            const detail::Seg2DPairFilter filter = detail::pair_filter(query, options, i, true);
            for (size_t j = 0; j < b.size(); ++j) {
                if (!filter.wanted(static_cast<uint32_t>(j))) {
                    continue;
                }
                shared::Hit2DRecord h = intersect(query.a[i], b[j], query.a_rays, options);
                h.a = static_cast<uint32_t>(i);
                h.b = static_cast<uint32_t>(j);
                if (shared::seg2d_is_closer(h, best)) {
                    best = h;
                }
            }
            if (shared::seg2d_is_hit(best.kind)) {
                per_chunk[chunk].push_back(detail::to_public(best));
            }
        });
        return detail::concatenate(per_chunk);
    }

    std::vector<Kind2D> pairs(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const uint64_t n = query.a.size();
        std::vector<Kind2D> kinds(query.pair_count());
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        detail::for_each_row(query.a.size(), query.self ? query.a.size() : query.b.size(), query.self, threads_, options, 64, [&](size_t, size_t i, size_t j_begin, size_t n_b) {
            // Row i starts at i * n_b (between) or at the pairs of rows < i (within).
            uint64_t row_start = query.self ? i * (2 * n - i - 1) / 2 : i * n_b;
            for (size_t j = j_begin; j < n_b; ++j) {
                kinds[row_start + (j - j_begin)] =
                    static_cast<Kind2D>(intersect(query.a[i], b[j], query.a_rays, options).kind);
            }
        });
        return kinds;
    }

private:
    static constexpr size_t chunk_rows = 64;

    // row(chunk, i) for every A element i, on every thread; progress counts
    // the query's pairs (pair_count()) as each row's are decided.
    template <class RowFn>
    void rows(const Seg2DQuery& query, const QueryOptions& options, RowFn&& row)
    {
        detail::for_each_row(query.a.size(), detail::b_side(query).size(), query.self, threads_, options, chunk_rows,
                             [&](size_t chunk, size_t i, size_t, size_t) { row(chunk, i); });
    }

    // With the broad phase (QueryOptions::accel): builds the BVH of the
    // query's B side, runs row(view, chunk, i) for every A element as rows()
    // does, reports the build (QueryStats::build_seconds) and returns true;
    // otherwise returns false and runs nothing.
    template <class RowFn>
    bool broad_phase_rows(const Seg2DQuery& query, const QueryOptions& options, RowFn&& row)
    {
        if (!detail::use_broad_phase(name(), query, options)) {
            return false;
        }
        traverse_rows(query, options, row);
        return true;
    }

    // The broad phase's rows, whatever options.accel says.
    template <class RowFn>
    void traverse_rows(const Seg2DQuery& query, const QueryOptions& options, RowFn&& row)
    {
        const detail::BroadPhaseBuild build = detail::build_broad_phase(query, threads_);
        const detail::Bvh2DView view = detail::view_of(build.bvh);
        rows(query, options, [&](size_t chunk, size_t i) { row(view, chunk, i); });
        detail::report_build(options, build.seconds);
    }

    std::vector<Hit2D> closest_through_bvh(const Seg2DQuery& query, const QueryOptions& options)
    {
        std::vector<std::vector<Hit2D>> per_chunk((query.a.size() + chunk_rows - 1) / chunk_rows);
        traverse_rows(query, options, [&](const detail::Bvh2DView& view, size_t chunk, size_t i) {
            shared::Hit2DRecord best =
                detail::bvh2d_closest(view, query.a[i], query.a_rays, detail::pair_filter(query, options, i, true));
            if (shared::seg2d_is_hit(best.kind)) {
                per_chunk[chunk].push_back(detail::to_public(best));
            }
        });
        return detail::concatenate(per_chunk);
    }

    unsigned threads_;
};

} // namespace

std::unique_ptr<Seg2DBackend> make_cpu_seg2d(unsigned threads)
{
    return std::make_unique<CpuSeg2D>(threads);
}

} // namespace vkisect
