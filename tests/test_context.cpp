// Contexts on lent Vulkan objects (an engine's instance, device and queue,
// its loader, pipeline cache and queue lock), and several threads on one
// context. The engine (tools/examples/example_engine.hpp) creates its objects
// itself, with the validation layer and its own messenger: vkisect must leave
// no message and no object behind when its context goes.
#include "example_engine.hpp"
#include "gpu_buffer.hpp"
#include "huge_pages.hpp"
#include "pair_gpu.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"
#include "temp_dir_test.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

namespace vkisect::test {
namespace {

// An engine's own loader entry point: counts the lookups vkisect makes through it.
std::atomic<int> engine_lookups{0};
VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL engine_get_instance_proc_addr(VkInstance instance, const char* name)
{
    ++engine_lookups;
    return ::vkGetInstanceProcAddr(instance, name);
}

using example::Engine;

TEST(BorrowedContext, QueriesRunOnTheEnginesDeviceAndNothingIsLeftBehind)
{
    Engine engine(true);
    int lookups_before = engine_lookups;
    {
        Context context(engine.lend(engine_get_instance_proc_addr));
        EXPECT_FALSE(context.owns_device());
        EXPECT_FALSE(context.validation_enabled());
        EXPECT_GT(engine_lookups, lookups_before) << "vkisect did not load Vulkan through the engine's loader";

        std::vector<Segment2D> a = tools::uniform_segments(700, 1);
        Seg2DQuery q2 = Seg2DQuery::within(a);
        expect_same_hits(make_gpu_seg2d(context)->hits(q2), make_cpu_seg2d()->hits(q2), a, "2D on a lent device");
        tools::SegTriSet scene = tools::adversarial_segtri_scene(3, 2);
        SegTriQuery q3{scene.segments, scene.triangles, false};
        expect_same_segtri_hits(make_gpu_segtri(context)->closest(q3), make_cpu_segtri()->closest(q3),
                                scene.segments, scene.triangles, "3D on a lent device");
    }
    // The engine's objects are still alive and usable after the context is gone.
    VkCommandBuffer cb = engine.begin();
    engine.submit_and_wait(cb);
    std::vector<std::string> during = engine.messages();
    EXPECT_TRUE(during.empty()) << during.size() << " validation messages; first: " << during.front();
    engine.destroy();
    std::vector<std::string> at_destroy = engine.messages();
    EXPECT_EQ(at_destroy.size(), during.size()) << "at vkDestroyDevice: " << at_destroy.back();
}

TEST(BorrowedContext, InvalidHandlesAreNamed)
{
    try {
        Context context(BorrowedVulkan{});
        FAIL() << "null handles accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("BorrowedVulkan: instance is VK_NULL_HANDLE"), std::string::npos)
            << e.what();
    }
    Engine engine(true);
    BorrowedVulkan b = engine.lend();
    b.queue_family_index = 1000;
    try {
        Context context(b);
        FAIL() << "a queue family that does not exist was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("queue family 1000 does not exist"), std::string::npos) << e.what();
    }
    std::vector<std::string> messages = engine.messages();
    EXPECT_TRUE(messages.empty()) << messages.front();
}

// Two threads share one context and its backends; each checks every result.
// ContextOptions::pipeline_cache_file and Context::save_pipeline_cache:
// the cache's data round-trips through the file (a driver that keeps
// nothing returns its header alone, as lavapipe does), a foreign or
// damaged file is ignored, and a path that cannot be written is named.
class PipelineCacheFile : public TempDirTest {};

TEST_F(PipelineCacheFile, RoundTripsAndIgnoresForeignFiles)
{
    const std::string path = (dir_ / "cache.bin").string();
    std::vector<Segment2D> a = tools::uniform_segments(300, 4);
    const std::vector<Hit2D> want = make_cpu_seg2d()->hits(Seg2DQuery::within(a));
    std::vector<uint8_t> saved;
    {
        ContextOptions o;
        o.pipeline_cache_file = path; // absent: an empty cache
        Context context(o);
        expect_same_hits(make_gpu_seg2d(context)->hits(Seg2DQuery::within(a)), want, a, "with a new cache");
        saved = context.pipeline_cache_data();
        ASSERT_GE(saved.size(), sizeof(VkPipelineCacheHeaderVersionOne));
        VkPipelineCacheHeaderVersionOne header{};
        std::memcpy(&header, saved.data(), sizeof header);
        EXPECT_GE(header.headerSize, sizeof header);
        EXPECT_EQ(header.headerVersion, VK_PIPELINE_CACHE_HEADER_VERSION_ONE);
        EXPECT_EQ(context.save_pipeline_cache(path), saved.size());
        EXPECT_EQ(slurp(path), std::string(saved.begin(), saved.end()));
        EXPECT_TRUE(context.validation_messages().empty());
    }
    {
        ContextOptions o;
        o.pipeline_cache_file = path; // the saved cache
        Context context(o);
        expect_same_hits(make_gpu_seg2d(context)->hits(Seg2DQuery::within(a)), want, a, "with the saved cache");
        const std::vector<uint8_t> again = context.pipeline_cache_data();
        ASSERT_GE(again.size(), sizeof(VkPipelineCacheHeaderVersionOne));
        EXPECT_EQ(std::memcmp(again.data(), saved.data(), sizeof(VkPipelineCacheHeaderVersionOne)), 0);
    }
    // Damaged and foreign files: short, garbage, another device's UUID.
    std::string foreign(saved.begin(), saved.end());
    foreign[16] = static_cast<char>(foreign[16] ^ 0x5a); // pipelineCacheUUID's first byte
    for (const std::string& content : {std::string("vk"), std::string(100, '\x7f'), foreign}) {
        file("cache.bin", content);
        ContextOptions o;
        o.pipeline_cache_file = path;
        Context context(o);
        expect_same_hits(make_gpu_seg2d(context)->hits(Seg2DQuery::within(a)), want, a, "with a foreign file");
        EXPECT_TRUE(context.validation_messages().empty()) << context.validation_messages().front();
    }
}

TEST_F(PipelineCacheFile, WithoutACacheNothingIsWrittenAndBadPathsAreNamed)
{
    {
        Context context;
        EXPECT_TRUE(context.pipeline_cache_data().empty());
        EXPECT_EQ(context.save_pipeline_cache((dir_ / "none.bin").string()), 0u);
        EXPECT_FALSE(std::filesystem::exists(dir_ / "none.bin"));
    }
    ContextOptions o;
    o.pipeline_cache_file = (dir_ / "cache.bin").string();
    Context context(o);
    const std::string bad = (dir_ / "no" / "such" / "dir" / "cache.bin").string();
    try {
        context.save_pipeline_cache(bad);
        ADD_FAILURE() << "no error for " << bad;
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir_)) << "a temporary file was left behind";
}

TEST(ContextThreads, TwoThreadsQueryOneContext)
{
    ContextOptions options;
    options.validation = true;
    Context context(options);
    auto gpu2d = make_gpu_seg2d(context);
    auto gpu3d = make_gpu_segtri(context);
    std::vector<Segment2D> a = tools::clustered_segments(800, 5);
    std::vector<uint32_t> want2d = make_cpu_seg2d()->count(Seg2DQuery::within(a));
    tools::SegTriSet scene = tools::adversarial_segtri_scene(3, 6);
    SegTriQuery q3{scene.segments, scene.triangles, true};
    std::vector<SegTriHit> want3d = make_cpu_segtri()->hits(q3);
    std::atomic<int> wrong{0};
    auto work = [&](int which) {
        for (int k = 0; k < 12; ++k) {
            if ((k + which) % 2 == 0) {
                wrong += gpu2d->count(Seg2DQuery::within(a)) != want2d;
            } else {
                std::vector<SegTriHit> got = gpu3d->hits(q3);
                wrong += got.size() != want3d.size() ||
                         std::memcmp(got.data(), want3d.data(), got.size() * sizeof(SegTriHit)) != 0;
            }
        }
    };
    std::thread t0(work, 0);
    std::thread t1(work, 1);
    t0.join();
    t1.join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_TRUE(context.validation_messages().empty()) << context.validation_messages().front();
}

} // namespace
} // namespace vkisect::test

namespace vkisect::test {
namespace {

// Large arrays of the library's own start on a huge-page boundary, so that
// every byte of them can be backed by huge pages; small ones come from
// operator new. Both hold what is written, through growth.
TEST(HugePages, LargeArraysStartOnHugePageBoundaries)
{
    auto offset_in_huge_page = [](const void* p) { return reinterpret_cast<uintptr_t>(p) % detail::huge_page_bytes; };
    detail::HugeArray<uint32_t> small(100);
    detail::HugeArray<uint32_t> large(detail::huge_placement_min_bytes / sizeof(uint32_t) + 1);
    if (detail::huge_placement_available) {
        EXPECT_EQ(offset_in_huge_page(large.data()), 0u);
    }
    for (size_t k = 0; k < large.size(); ++k) {
        large[k] = static_cast<uint32_t>(k * 7);
    }
    for (uint32_t k = 0; k < small.size(); ++k) {
        small[k] = k;
    }
    large.resize(3 * large.size());                 // moves to a larger allocation
    small.resize(detail::huge_placement_min_bytes); // from operator new's memory to huge pages
    if (detail::huge_placement_available) {
        EXPECT_EQ(offset_in_huge_page(large.data()), 0u);
        EXPECT_EQ(offset_in_huge_page(small.data()), 0u);
    }
    for (size_t k = 0; k < large.size() / 3; ++k) {
        ASSERT_EQ(large[k], static_cast<uint32_t>(k * 7)) << "at " << k;
    }
    for (uint32_t k = 0; k < 100; ++k) {
        ASSERT_EQ(small[k], k);
    }
    EXPECT_EQ(large.back(), 0u);
}

// On a CPU device (lavapipe), a large buffer's mapping starts on a
// huge-page boundary too (other devices map their memory where they map
// it), and the device reads and writes it there: a query whose segment and
// result buffers are of that size equals the CPU reference.
TEST(HugePages, LargeBuffersOfACpuDeviceStartOnHugePageBoundaries)
{
    ContextOptions options;
    options.validation = true;
    Context context(options);
    const detail::GpuBuffer large(context.impl(), detail::huge_placement_min_bytes);
    if (context.impl().properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) {
        EXPECT_EQ(reinterpret_cast<uintptr_t>(large.data()) % detail::huge_page_bytes, 0u);
    }
    const detail::GpuBuffer small(context.impl(), 64);
    EXPECT_NE(small.data(), nullptr);
    // 17,000 segments (272 KB) against themselves: the segments' and the
    // results' buffers past the placement size.
    const std::vector<Segment2D> map = tools::fixed_length_segments(17000, 3, 0.05f);
    auto gpu = make_gpu_seg2d(context);
    auto cpu = make_cpu_seg2d();
    QueryOptions all_pairs;
    all_pairs.accel = Accel::all_pairs;
    const std::vector<Hit2D> got = gpu->hits(Seg2DQuery::within(map), all_pairs);
    const std::vector<Hit2D> want = cpu->hits(Seg2DQuery::within(map), all_pairs);
    ASSERT_GT(want.size(), 1000u);
    expect_same_hits(got, want, map, "all pairs on huge pages");
    EXPECT_EQ(context.validation_messages(), std::vector<std::string>{});
}

// The workgroup rows a tile's B is spread over: only for kernels that take
// it, enough for detail::target_workgroups with the tile's A workgroups,
// never a row shorter than detail::min_b_per_row.
TEST(PairBRows, SpreadOnlyWhereAWorkgroupsAreFewAndBIsLong)
{
    using detail::PairKernel;
    using detail::PairTile;
    const PairKernel spreads{0, {}, 64 * 32, 0, true};
    const PairKernel whole{0, {}, 64 * 32, 0, false};
    auto tile = [](uint64_t a_count, uint64_t b_count) {
        PairTile t{};
        t.a_count = a_count;
        t.b_count = b_count;
        return t;
    };
    EXPECT_EQ(detail::b_rows_for(whole, tile(50, 1000000)), 1u);
    EXPECT_EQ(detail::b_rows_for(spreads, tile(50, 1000000)), detail::target_workgroups);
    EXPECT_EQ(detail::b_rows_for(spreads, tile(50, 6000)), 6000 / detail::min_b_per_row);
    EXPECT_EQ(detail::b_rows_for(spreads, tile(50, 1000)), 1u);
    EXPECT_EQ(detail::b_rows_for(spreads, tile(16384, 16384)), 8u);   // 8 A workgroups x 8 rows
    EXPECT_EQ(detail::b_rows_for(spreads, tile(200000, 16384)), 1u); // 98 A workgroups already
}

} // namespace
} // namespace vkisect::test
