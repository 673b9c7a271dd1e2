// The C++ 3D reference backend: the shaders' formula source compiled as C++
// (shared_formulas.hpp), on every core.
#include "parallel_rows.hpp"
#include "segtri_scene_common.hpp"
#include "shared_formulas.hpp"

#include <vkisect/segtri.hpp>

namespace vkisect {
namespace {

// The pair's record; with miss_kinds the kind of a miss too (pairs()),
// otherwise a miss may be reported disjoint (shared::segtri_intersect_hit).
shared::SegTriRecord intersect(const Segment3D& s, const Triangle3D& t, bool ray, const QueryOptions& options,
                               bool miss_kinds = false)
{
    using shared::vec3;
    const vec3 p0(s.x0, s.y0, s.z0), p1(s.x1, s.y1, s.z1);
    const vec3 v0(t.x0, t.y0, t.z0), v1(t.x1, t.y1, t.z1), v2(t.x2, t.y2, t.z2);
    const bool exact = options.precision == Precision::exact;
    return miss_kinds ? shared::segtri_intersect(p0, p1, v0, v1, v2, ray, exact)
                      : shared::segtri_intersect_hit(p0, p1, v0, v1, v2, ray, exact);
}

constexpr size_t chunk_rows = 16;

class CpuSegTri final : public SegTriBackend {
public:
    explicit CpuSegTri(unsigned threads) : threads_(detail::cpu_threads(threads)) {}

    std::string_view name() const override { return "cpu"; }

    std::vector<SegTriHit> hits(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_cpu_scene(q.triangles, threads_)->hits({q.segments, q.rays}, options);
        }
        std::vector<std::vector<SegTriHit>> per_chunk((q.segments.size() + chunk_rows - 1) / chunk_rows);
        rows(q, options, [&](size_t chunk, size_t i, size_t n_b) {
            for (size_t j = 0; j < n_b; ++j) {
                shared::SegTriRecord h = intersect(q.segments[i], q.triangles[j], q.rays, options);
                if (shared::segtri_is_hit(h.kind)) {
                    h.seg = static_cast<uint32_t>(i);
                    h.tri = static_cast<uint32_t>(j);
                    per_chunk[chunk].push_back(detail::to_public(h));
                }
            }
        });
        return detail::concatenate(per_chunk);
    }

    std::vector<SegTriHit> closest(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_cpu_scene(q.triangles, threads_)->closest({q.segments, q.rays}, options);
        }
        std::vector<std::vector<SegTriHit>> per_chunk((q.segments.size() + chunk_rows - 1) / chunk_rows);
        rows(q, options, [&](size_t chunk, size_t i, size_t n_b) {
            shared::SegTriRecord best = shared::segtri_no_hit(shared::SEGTRI_KIND_DISJOINT);
            for (size_t j = 0; j < n_b; ++j) {
                shared::SegTriRecord h = intersect(q.segments[i], q.triangles[j], q.rays, options);
                if (shared::segtri_is_closer(h, best)) {
                    h.seg = static_cast<uint32_t>(i);
                    h.tri = static_cast<uint32_t>(j);
                    best = h;
                }
            }
            if (shared::segtri_is_hit(best.kind)) {
                per_chunk[chunk].push_back(detail::to_public(best));
            }
        });
        return detail::concatenate(per_chunk);
    }

    std::vector<uint32_t> any(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_cpu_scene(q.triangles, threads_)->any({q.segments, q.rays}, options);
        }
        std::vector<uint32_t> found(q.segments.size(), 0);
        rows(q, options, [&](size_t, size_t i, size_t n_b) {
            for (size_t j = 0; j < n_b && found[i] == 0; ++j) {
                found[i] =
                    shared::segtri_is_hit(intersect(q.segments[i], q.triangles[j], q.rays, options).kind) ? 1u : 0u;
            }
        });
        return found;
    }

    std::vector<uint32_t> count(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        if (detail::use_bvh(name(), q, options)) {
            return make_cpu_scene(q.triangles, threads_)->count({q.segments, q.rays}, options);
        }
        std::vector<uint32_t> counts(q.segments.size(), 0);
        rows(q, options, [&](size_t, size_t i, size_t n_b) {
            uint32_t n = 0;
            for (size_t j = 0; j < n_b; ++j) {
                n += shared::segtri_is_hit(intersect(q.segments[i], q.triangles[j], q.rays, options).kind) ? 1u : 0u;
            }
            counts[i] = n;
        });
        return counts;
    }

    std::vector<SegTriKind> pairs(const SegTriQuery& q, const QueryOptions& options) override
    {
        detail::validate(q);
        std::vector<SegTriKind> kinds(q.pair_count());
        rows(q, options, [&](size_t, size_t i, size_t n_b) {
            for (size_t j = 0; j < n_b; ++j) {
                kinds[i * n_b + j] =
                    static_cast<SegTriKind>(intersect(q.segments[i], q.triangles[j], q.rays, options, true).kind);
            }
        });
        return kinds;
    }

private:
    // row(chunk, i, n_triangles) for every segment i, on every thread.
    template <class RowFn>
    void rows(const SegTriQuery& q, const QueryOptions& options, RowFn&& row)
    {
        detail::for_each_row(q.segments.size(), q.triangles.size(), false, threads_, options, chunk_rows,
                             [&](size_t chunk, size_t i, size_t, size_t n_b) { row(chunk, i, n_b); });
    }

    unsigned threads_;
};

} // namespace

std::unique_ptr<SegTriBackend> make_cpu_segtri(unsigned threads)
{
    return std::make_unique<CpuSegTri>(threads);
}

} // namespace vkisect
