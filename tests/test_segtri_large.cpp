// Size: 100,000 segments x 100,000 triangles (1e10 pairs) in count and
// closest mode complete on the GPU backend's all-pairs kernels through their
// tiling, and so does the GPU scene (BVH); both equal the C++ reference for
// every segment. The reference is the CPU scene, which answers these queries
// bit for bit as the C++ all-pairs loop does (test_segtri_bvh holds it to
// that on every 3D set) in seconds instead of the loop's ten minutes.
#include "gpu_fixture.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

namespace vkisect::test {
namespace {

class SegTriLarge : public GpuTest {};

TEST_F(SegTriLarge, CountAndClosestOf100kBy100kEqualCpu)
{
    std::vector<Segment3D> s = tools::uniform_segments3d(100000, 91, 0.05f);
    std::vector<Triangle3D> t = tools::uniform_triangles(100000, 92, 0.02f);
    SegTriQuery q{s, t, false};
    ASSERT_EQ(q.pair_count(), 10000000000u);
    auto gpu = make_gpu_segtri(context());
    auto cpu = make_cpu_scene(t);
    QueryOptions all_pairs;
    all_pairs.accel = Accel::all_pairs;
    auto scene = make_gpu_scene(context(), t);

    std::vector<uint32_t> gpu_counts = gpu->count(q, all_pairs);
    std::vector<uint32_t> cpu_counts = cpu->count({s, false});
    expect_same_elements<uint32_t>(scene->count({s, false}), cpu_counts, "1e5 x 1e5 count, GPU scene");
    expect_same_elements<uint32_t>(gpu_counts, cpu_counts, "1e5 x 1e5 count");
    uint64_t total = std::accumulate(cpu_counts.begin(), cpu_counts.end(), uint64_t{0});
    EXPECT_GT(total, 1000u);

    std::vector<SegTriHit> gpu_closest = gpu->closest(q, all_pairs);
    std::vector<SegTriHit> cpu_closest = cpu->closest({s, false});
    expect_same_segtri_hits(gpu_closest, cpu_closest, s, t, "1e5 x 1e5 closest");
    expect_same_segtri_hits(scene->closest({s, false}), cpu_closest, s, t, "1e5 x 1e5 closest, GPU scene");
    size_t hitting = std::count_if(cpu_counts.begin(), cpu_counts.end(), [](uint32_t n) { return n > 0; });
    EXPECT_EQ(cpu_closest.size(), hitting);
    std::printf("1e5 x 1e5: %llu hits, %zu segments with a closest hit\n", static_cast<unsigned long long>(total),
                cpu_closest.size());
}

} // namespace
} // namespace vkisect::test
