// The CPU scene: the host-built BVH traversed in C++ (bvh_traversal.hpp) on
// every core; in exact precision collapsed to a wide tree (bvh_wide.hpp):
// 8-wide, traversed with AVX2, where the CPU has it, else 4-wide.
// In float precision a query traverses the binary tree, as the GPU scene
// does: the float formula may accept a pair outside the boxes (a broad
// phase can differ from all pairs there, README), so its results depend on
// the candidates, and the binary traversal's are the GPU scene's. Exact
// results do not: every candidate is decided exactly, and a closest query's
// pruning keeps every box that may hold a nearer hit (bvh_wide.hpp says
// why).
#include "bvh_traversal.hpp"
#include "parallel_rows.hpp"
#include "segtri_scene_common.hpp"

#include <vkisect/error.hpp>
#include <vkisect/scene.hpp>

#include <string>

namespace vkisect {
namespace {

constexpr size_t chunk_rows = 64;

class CpuSegTriScene final : public detail::SpatiallyOrderedScene {
public:
    CpuSegTriScene(std::span<const Triangle3D> triangles, unsigned threads, uint32_t wide_width)
        : threads_(detail::cpu_threads(threads))
    {
        detail::SceneTimer timer;
        bvh_ = detail::build_scene_bvh(triangles, threads_);
        collapse(wide_width);
        info_ = detail::scene_info(bvh_, timer.seconds());
        info_.wide_nodes = wide_.size() + wide_avx2_.size();
        info_.bytes += wide_.size() * sizeof(wide_[0]) + wide_avx2_.size() * sizeof(wide_avx2_[0]);
    }

    std::string_view backend() const override { return "cpu"; }
    unsigned host_threads() const override { return threads_; }
    const SceneInfo& info() const override { return info_; }

protected:
    std::vector<SegTriHit> ordered_hits(const SceneQuery& q, const QueryOptions& options) override
    {
        const bool exact = options.precision == Precision::exact;
        return records(q, options, [&](size_t i, detail::HugeArray<SegTriHit>& out) {
            detail::bvh_hits(view(options), q.segments[i], q.rays, exact, static_cast<uint32_t>(i), out);
        });
    }

    std::vector<SegTriHit> ordered_closest(const SceneQuery& q, const QueryOptions& options) override
    {
        const bool exact = options.precision == Precision::exact;
        const detail::BvhView& bvh = view(options);
        // The record of each segment's closest hit, computed once, right
        // after its walk.
        return records(q, options, [&](size_t i, detail::HugeArray<SegTriHit>& out) {
            const detail::BvhClosestHit hit = detail::bvh_closest_hit(bvh, q.segments[i], q.rays, exact);
            if (hit.slot != detail::bvh_no_slot) {
                out.push_back(detail::to_public(
                    detail::bvh_closest_record(bvh, q.segments[i], q.rays, exact, static_cast<uint32_t>(i), hit)));
            }
        });
    }

    std::vector<uint32_t> ordered_any(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<uint32_t> found(q.segments.size(), 0);
        rows(q, options, [&](size_t, size_t i) {
            found[i] =
                detail::bvh_any(view(options), q.segments[i], q.rays, options.precision == Precision::exact) ? 1u : 0u;
        });
        return found;
    }

    std::vector<uint32_t> ordered_count(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<uint32_t> counts(q.segments.size(), 0);
        rows(q, options, [&](size_t, size_t i) {
            counts[i] = detail::bvh_count(view(options), q.segments[i], q.rays, options.precision == Precision::exact);
        });
        return counts;
    }

public:
    void refit(std::span<const Triangle3D> triangles) override
    {
        detail::validate_refit(triangles, bvh_.triangles.size());
        detail::refit_bvh(bvh_.nodes, bvh_.triangles, bvh_.triangle_index, triangles);
        detail::refit_wide<detail::wide_bvh_narrow>(wide_, bvh_.triangles);
        detail::refit_wide<detail::wide_bvh_avx2>(wide_avx2_, bvh_.triangles);
    }

private:
    // The wide tree of the built binary one, of `width` children per node
    // (a refit refits both trees in place).
    void collapse(uint32_t width)
    {
        binary_view_ = detail::BvhView{bvh_.nodes.data(), bvh_.triangles.data(), bvh_.triangle_index.data(),
                                       static_cast<uint32_t>(bvh_.nodes.size())};
        wide_view_ = binary_view_;
        if (width == detail::wide_bvh_avx2) {
            wide_avx2_ = detail::collapse_to_wide<detail::wide_bvh_avx2>(bvh_.nodes, threads_);
            wide_view_.wide_avx2 = wide_avx2_.data();
        } else {
            wide_ = detail::collapse_to_wide<detail::wide_bvh_narrow>(bvh_.nodes, threads_);
            wide_view_.wide = wide_.data();
        }
    }

    // The tree a query traverses (above).
    const detail::BvhView& view(const QueryOptions& options) const
    {
        return options.precision == Precision::exact ? wide_view_ : binary_view_;
    }

    // row(i, out) for every segment i, appending its records, on every
    // thread (gather_rows: the records in segment order); progress counts
    // segments as pairs with every triangle decided.
    template <class RowFn> std::vector<SegTriHit> records(const SceneQuery& q, const QueryOptions& options, RowFn&& row)
    {
        return detail::gather_rows<SegTriHit>(q.segments.size(), bvh_.triangles.size(), threads_, options, chunk_rows,
                                              row);
    }

    // row(chunk, i) for every segment i, on every thread; progress counts
    // segments as pairs with every triangle decided.
    template <class RowFn>
    void rows(const SceneQuery& q, const QueryOptions& options, RowFn&& row)
    {
        detail::for_each_row(q.segments.size(), bvh_.triangles.size(), false, threads_, options, chunk_rows,
                             [&](size_t chunk, size_t i, size_t, size_t) { row(chunk, i); });
    }

    unsigned threads_;
    detail::BvhData bvh_;
    detail::HugeArray<detail::WideBvhNode<detail::wide_bvh_narrow>> wide_; // one of the two is empty
    detail::HugeArray<detail::WideBvhNode<detail::wide_bvh_avx2>> wide_avx2_;
    detail::BvhView binary_view_;
    detail::BvhView wide_view_;
    SceneInfo info_;
};

} // namespace

std::unique_ptr<SegTriScene> make_cpu_scene(std::span<const Triangle3D> triangles, unsigned threads)
{
    return std::make_unique<CpuSegTriScene>(triangles, threads, detail::cpu_wide_width());
}

namespace detail {

std::unique_ptr<SegTriScene> make_cpu_scene_of_width(std::span<const Triangle3D> triangles, unsigned threads,
                                                     uint32_t wide_width)
{
    if (wide_width != wide_bvh_narrow && !(wide_width == wide_bvh_avx2 && cpu_has_avx2())) {
        throw Error(ErrorCode::invalid_input, "make_cpu_scene_of_width: width " + std::to_string(wide_width) +
                                                  " is not one this CPU traverses (4, or 8 with AVX2)");
    }
    return std::make_unique<CpuSegTriScene>(triangles, threads, wide_width);
}

} // namespace detail

std::unique_ptr<SegTriScene> make_cpu_scene(const IndexedMesh& mesh, unsigned threads)
{
    return make_cpu_scene(detail::triangles_of(mesh), threads);
}

} // namespace vkisect
