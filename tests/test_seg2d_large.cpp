// Size: a self-intersection count over 100,000 random segments (5e9 pairs)
// completes on the GPU backend's all-pairs kernels through their tiling,
// and through its broad phase, and both equal the C++ reference (through
// its broad phase, which test_seg2d_broad_phase holds to all pairs) for
// every segment.
#include "gpu_fixture.hpp"
#include "scenes.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace vkisect::test {
namespace {

class Seg2DLarge : public GpuTest {};

TEST_F(Seg2DLarge, SelfCountOf100kSegmentsEqualsCpu)
{
    std::vector<Segment2D> a = tools::uniform_segments(100000, 77, 0.02f);
    Seg2DQuery q = Seg2DQuery::within(a);
    ASSERT_EQ(q.pair_count(), 4999950000u);
    QueryOptions all_pairs, broad_phase;
    all_pairs.accel = Accel::all_pairs;
    broad_phase.accel = Accel::bvh;
    auto gpu = make_gpu_seg2d(context());
    std::vector<uint32_t> cpu = make_cpu_seg2d()->count(q, broad_phase);
    expect_same_elements<uint32_t>(gpu->count(q, all_pairs), cpu, "100k self count, all pairs");
    expect_same_elements<uint32_t>(gpu->count(q, broad_phase), cpu, "100k self count, broad phase");
    uint64_t total = std::accumulate(cpu.begin(), cpu.end(), uint64_t{0});
    EXPECT_GT(total, 100000u);
    std::printf("100k self count: %llu hits\n", static_cast<unsigned long long>(total));
}

} // namespace
} // namespace vkisect::test
