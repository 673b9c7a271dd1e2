// The CPU scene: the host-built BVH traversed in C++ (bvh_traversal.hpp) on
// every core.
#include "bvh_traversal.hpp"
#include "parallel_rows.hpp"
#include "segtri_scene_common.hpp"

#include <vkisect/scene.hpp>

namespace vkisect {
namespace {

constexpr size_t chunk_rows = 64;

class CpuSegTriScene final : public detail::SpatiallyOrderedScene {
public:
    CpuSegTriScene(std::span<const Triangle3D> triangles, unsigned threads) : threads_(detail::cpu_threads(threads))
    {
        detail::SceneTimer timer;
        bvh_ = detail::build_scene_bvh(triangles, threads_);
        view_ = detail::BvhView{bvh_.nodes.data(), bvh_.triangles.data(), bvh_.triangle_index.data(),
                                static_cast<uint32_t>(bvh_.nodes.size())};
        info_ = detail::scene_info(bvh_, timer.seconds());
    }

    std::string_view backend() const override { return "cpu"; }
    const SceneInfo& info() const override { return info_; }

protected:
    std::vector<SegTriHit> ordered_hits(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<std::vector<SegTriHit>> per_chunk((q.segments.size() + chunk_rows - 1) / chunk_rows);
        rows(q, options, [&](size_t chunk, size_t i) {
            detail::bvh_hits(view_, q.segments[i], q.rays, options.precision == Precision::exact,
                             static_cast<uint32_t>(i), per_chunk[chunk]);
        });
        return detail::concatenate(per_chunk);
    }

    std::vector<SegTriHit> ordered_closest(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<std::vector<SegTriHit>> per_chunk((q.segments.size() + chunk_rows - 1) / chunk_rows);
        rows(q, options, [&](size_t chunk, size_t i) {
            shared::SegTriRecord best = detail::bvh_closest(
                view_, q.segments[i], q.rays, options.precision == Precision::exact, static_cast<uint32_t>(i));
            if (shared::segtri_is_hit(best.kind)) {
                per_chunk[chunk].push_back(detail::to_public(best));
            }
        });
        return detail::concatenate(per_chunk);
    }

    std::vector<uint32_t> ordered_any(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<uint32_t> found(q.segments.size(), 0);
        rows(q, options, [&](size_t, size_t i) {
            found[i] = detail::bvh_any(view_, q.segments[i], q.rays, options.precision == Precision::exact) ? 1u : 0u;
        });
        return found;
    }

    std::vector<uint32_t> ordered_count(const SceneQuery& q, const QueryOptions& options) override
    {
        std::vector<uint32_t> counts(q.segments.size(), 0);
        rows(q, options, [&](size_t, size_t i) {
            counts[i] = detail::bvh_count(view_, q.segments[i], q.rays, options.precision == Precision::exact);
        });
        return counts;
    }

public:
    void refit(std::span<const Triangle3D> triangles) override
    {
        detail::validate_refit(triangles, bvh_.triangles.size());
        detail::refit_bvh(bvh_.nodes, bvh_.triangles, bvh_.triangle_index, triangles);
    }

private:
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
    detail::BvhView view_;
    SceneInfo info_;
};

} // namespace

std::unique_ptr<SegTriScene> make_cpu_scene(std::span<const Triangle3D> triangles, unsigned threads)
{
    return std::make_unique<CpuSegTriScene>(triangles, threads);
}

std::unique_ptr<SegTriScene> make_cpu_scene(const IndexedMesh& mesh, unsigned threads)
{
    return make_cpu_scene(detail::triangles_of(mesh), threads);
}

} // namespace vkisect
