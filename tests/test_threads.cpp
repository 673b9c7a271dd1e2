// Threads: several threads on one Context, with backends and scenes of
// their own and with shared ones, recorders of their own, and one context
// per thread. Every result is compared with the CPU reference, computed
// once before the threads start. The validation layer is on (its
// thread-safety checks report two threads using one externally
// synchronized object at once) and must stay silent. Also run under
// ThreadSanitizer: RELIABILITY.md, "Threads".
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace vkisect::test {
namespace {

constexpr int thread_count = 4;
constexpr int rounds = 3;

QueryOptions with_accel(Accel accel)
{
    QueryOptions o;
    o.accel = accel;
    return o;
}

// The inputs and their CPU answers.
struct Work {
    std::vector<Segment2D> a = tools::uniform_segments(400, 21, 0.15f);
    std::vector<Segment2D> b = tools::uniform_segments(300, 22, 0.15f);
    std::vector<Segment3D> segments = tools::uniform_segments3d(256, 23, 0.4f);
    std::vector<Triangle3D> triangles = tools::uniform_triangles(400, 24, 0.08f);

    Seg2DQuery between() const { return Seg2DQuery::between(a, b); }
    Seg2DQuery within() const { return Seg2DQuery::within(a); }
    SegTriQuery segtri() const { return {segments, triangles, false}; }

    std::vector<Hit2D> hits2d = make_cpu_seg2d()->hits(between());
    std::vector<uint32_t> count2d_between = make_cpu_seg2d()->count(between());
    std::vector<uint32_t> count2d_within = make_cpu_seg2d()->count(within());
    std::vector<SegTriHit> closest3d = make_cpu_segtri()->closest(segtri());
    std::vector<SegTriHit> hits3d = make_cpu_segtri()->hits(segtri());
    std::vector<uint32_t> any3d = make_cpu_segtri()->any(segtri());
};

const Work& work()
{
    static const Work w;
    return w;
}

// What one thread queries through: GPU backends and scene, and the CPU ones.
struct Backends {
    Seg2DBackend& gpu2d;
    SegTriBackend& gpu3d;
    SegTriScene& gpu_scene;
    Seg2DBackend& cpu2d;
    SegTriScene& cpu_scene;
};

// One round of `count` kinds of query (-1: every kind) from kind `first`
// on (-1: the thread's number, so that different kinds overlap).
void query_round(const Backends& b, int thread, int round, int first = -1, int count = -1)
{
    const Work& w = work();
    const std::string label = "thread " + std::to_string(thread) + ", round " + std::to_string(round);
    const std::vector<std::function<void()>> queries = {
        [&] { expect_same_hits(b.gpu2d.hits(w.between(), with_accel(Accel::all_pairs)), w.hits2d, w.a,
                               (label + ": 2D hits").c_str()); },
        [&] { // the broad phase: a BVH built and uploaded for each query
            expect_identical<uint32_t>(b.gpu2d.count(w.within(), with_accel(Accel::bvh)), w.count2d_within,
                                       label + ": 2D count, broad phase");
        },
        [&] { expect_same_segtri_hits(b.gpu3d.closest(w.segtri(), with_accel(Accel::all_pairs)), w.closest3d,
                                      w.segments, w.triangles, (label + ": 3D closest").c_str()); },
        [&] { expect_identical<uint32_t>(b.gpu_scene.any({w.segments, false}), w.any3d, label + ": GPU scene any"); },
        [&] { expect_same_segtri_hits(b.gpu_scene.hits({w.segments, false}), w.hits3d, w.segments, w.triangles,
                                      (label + ": GPU scene hits").c_str()); },
        [&] { expect_identical<Hit2D>(b.cpu2d.hits(w.between()), w.hits2d, label + ": CPU 2D hits"); },
        [&] { expect_identical<SegTriHit>(b.cpu_scene.closest({w.segments, false}), w.closest3d,
                                          label + ": CPU scene closest"); },
    };
    const size_t n = count < 0 ? queries.size() : static_cast<size_t>(count);
    const size_t from = static_cast<size_t>(first < 0 ? thread : first);
    for (size_t k = 0; k < n; ++k) {
        try {
            queries[(from + k) % queries.size()]();
        } catch (const Error& e) {
            ADD_FAILURE() << label << ": " << e.what();
        }
    }
}

ContextOptions validated()
{
    ContextOptions options;
    options.validation = true;
    return options;
}

void run_threads(const std::function<void(int)>& body)
{
    std::vector<std::thread> threads;
    for (int t = 0; t < thread_count; ++t) {
        threads.emplace_back(body, t);
    }
    for (std::thread& t : threads) {
        t.join();
    }
}

void expect_silent(const Context& context)
{
    std::vector<std::string> messages = context.validation_messages();
    EXPECT_TRUE(messages.empty()) << messages.size() << " validation messages; first: " << messages.front();
}

// Each thread makes its own backends and scenes (the scenes built at the
// same time) on one shared context.
TEST(Threads, OneContextEachThreadWithItsOwnBackends)
{
    Context context(validated());
    run_threads([&](int t) {
        try {
            auto gpu2d = make_gpu_seg2d(context);
            auto gpu3d = make_gpu_segtri(context);
            auto gpu_scene = make_gpu_scene(context, work().triangles);
            auto cpu2d = make_cpu_seg2d(1);
            auto cpu_scene = make_cpu_scene(work().triangles, 1);
            for (int r = 0; r < rounds; ++r) {
                query_round({*gpu2d, *gpu3d, *gpu_scene, *cpu2d, *cpu_scene}, t, r);
            }
        } catch (const Error& e) {
            ADD_FAILURE() << "thread " << t << ": " << e.what();
        }
    });
    expect_silent(context);
}

// One backend of each kind and one scene of each kind, shared by every
// thread; one more thread refits the GPU scene (to the same triangles)
// all the while, which must not disturb the queries.
TEST(Threads, OneContextWithSharedBackendsAndScenes)
{
    Context context(validated());
    auto gpu2d = make_gpu_seg2d(context);
    auto gpu3d = make_gpu_segtri(context);
    auto gpu_scene = make_gpu_scene(context, work().triangles);
    auto cpu2d = make_cpu_seg2d(1);
    auto cpu_scene = make_cpu_scene(work().triangles, 1);
    std::atomic<bool> done{false};
    std::atomic<int> refits{0};
    std::thread refitter([&] {
        while (!done) {
            gpu_scene->refit(work().triangles);
            ++refits;
            std::this_thread::yield();
        }
    });
    run_threads([&](int t) {
        for (int r = 0; r < rounds; ++r) {
            query_round({*gpu2d, *gpu3d, *gpu_scene, *cpu2d, *cpu_scene}, t, r);
        }
    });
    done = true;
    refitter.join();
    EXPECT_GT(refits.load(), 0);
    expect_silent(context);
}

// One context per thread, created and destroyed at the same time.
TEST(Threads, OneContextPerThread)
{
    run_threads([&](int t) {
        try {
            Context context(validated());
            auto gpu2d = make_gpu_seg2d(context);
            auto gpu3d = make_gpu_segtri(context);
            auto gpu_scene = make_gpu_scene(context, work().triangles);
            auto cpu2d = make_cpu_seg2d(1);
            auto cpu_scene = make_cpu_scene(work().triangles, 1);
            // Two kinds of query per thread, all seven among the four: each
            // context compiles its own pipelines, which is most of the time here.
            query_round({*gpu2d, *gpu3d, *gpu_scene, *cpu2d, *cpu_scene}, t, 0, 2 * t, 2);
            expect_silent(context);
        } catch (const Error& e) {
            ADD_FAILURE() << "thread " << t << ": " << e.what();
        }
    });
}

// A thread's own command pool, command buffer and fence on the context's device.
class ThreadCommands {
public:
    explicit ThreadCommands(Context::Impl& ctx) : ctx_(ctx)
    {
        VkCommandPoolCreateInfo pool_info{};
        pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
        pool_info.queueFamilyIndex = ctx.queue_family;
        EXPECT_EQ(ctx.vk.vkCreateCommandPool(ctx.device, &pool_info, nullptr, &pool_), VK_SUCCESS);
        VkCommandBufferAllocateInfo cb_info{};
        cb_info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        cb_info.commandPool = pool_;
        cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        cb_info.commandBufferCount = 1;
        EXPECT_EQ(ctx.vk.vkAllocateCommandBuffers(ctx.device, &cb_info, &cb_), VK_SUCCESS);
        VkFenceCreateInfo fence_info{};
        fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        EXPECT_EQ(ctx.vk.vkCreateFence(ctx.device, &fence_info, nullptr, &fence_), VK_SUCCESS);
    }
    ~ThreadCommands()
    {
        ctx_.vk.vkDestroyFence(ctx_.device, fence_, nullptr);
        ctx_.vk.vkDestroyCommandPool(ctx_.device, pool_, nullptr);
    }
    ThreadCommands(const ThreadCommands&) = delete;
    ThreadCommands& operator=(const ThreadCommands&) = delete;

    // Records with `record`, then a compute-to-host barrier; submits on the
    // context's queue under its query lock (vkisect's own submits take it
    // too), and waits outside it.
    void run(const std::function<void(VkCommandBuffer)>& record)
    {
        auto& vk = ctx_.vk;
        EXPECT_EQ(vk.vkResetCommandBuffer(cb_, 0), VK_SUCCESS);
        VkCommandBufferBeginInfo begin{};
        begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        EXPECT_EQ(vk.vkBeginCommandBuffer(cb_, &begin), VK_SUCCESS);
        record(cb_);
        VkMemoryBarrier to_host{};
        to_host.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
        to_host.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        to_host.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vk.vkCmdPipelineBarrier(cb_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &to_host,
                                0, nullptr, 0, nullptr);
        EXPECT_EQ(vk.vkEndCommandBuffer(cb_), VK_SUCCESS);
        EXPECT_EQ(vk.vkResetFences(ctx_.device, 1, &fence_), VK_SUCCESS);
        VkSubmitInfo submit{};
        submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cb_;
        {
            std::lock_guard lock(ctx_.query_mutex);
            EXPECT_EQ(vk.vkQueueSubmit(ctx_.queue, 1, &submit, fence_), VK_SUCCESS);
        }
        EXPECT_EQ(vk.vkWaitForFences(ctx_.device, 1, &fence_, VK_TRUE, UINT64_MAX), VK_SUCCESS);
    }

private:
    Context::Impl& ctx_;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkCommandBuffer cb_ = VK_NULL_HANDLE;
    VkFence fence_ = VK_NULL_HANDLE;
};

detail::GpuBuffer upload(Context& context, const void* data, size_t bytes)
{
    detail::GpuBuffer b(context.impl(), bytes);
    std::memcpy(b.data(), data, bytes);
    return b;
}

BufferSpan span(const detail::GpuBuffer& b) { return {b.handle(), 0, b.size()}; }

// Each thread records with its own Recorder into its own command buffer
// while the others record and submit theirs and one more thread runs host
// API queries on the same context.
TEST(Threads, RecordersOnOneContext)
{
    Context context(validated());
    const Work& w = work();
    std::atomic<bool> done{false};
    std::thread host_queries([&] {
        auto gpu3d = make_gpu_segtri(context);
        for (int r = 0; !done || r < 2; ++r) {
            expect_same_segtri_hits(gpu3d->closest(w.segtri(), with_accel(Accel::all_pairs)), w.closest3d, w.segments,
                                    w.triangles, "host API 3D closest beside the recorders");
        }
    });
    run_threads([&](int t) {
        try {
            ThreadCommands commands(context.impl());
            detail::GpuBuffer a = upload(context, w.a.data(), w.a.size() * sizeof(Segment2D));
            detail::GpuBuffer b = upload(context, w.b.data(), w.b.size() * sizeof(Segment2D));
            detail::GpuBuffer segments = upload(context, w.segments.data(), w.segments.size() * sizeof(Segment3D));
            detail::GpuBuffer triangles = upload(context, w.triangles.data(), w.triangles.size() * sizeof(Triangle3D));
            detail::GpuBuffer counts(context.impl(), w.a.size() * sizeof(uint32_t));
            detail::GpuBuffer closest(context.impl(), w.segments.size() * sizeof(SegTriHit));
            Seg2DBuffers in2d;
            in2d.a = span(a);
            in2d.a_count.max = static_cast<uint32_t>(w.a.size());
            in2d.b = span(b);
            in2d.b_count.max = static_cast<uint32_t>(w.b.size());
            SegTriBuffers in3d;
            in3d.segments = span(segments);
            in3d.segment_count.max = static_cast<uint32_t>(w.segments.size());
            in3d.triangles = span(triangles);
            in3d.triangle_count.max = static_cast<uint32_t>(w.triangles.size());
            for (int r = 0; r < rounds; ++r) {
                const std::string label = "thread " + std::to_string(t) + ", round " + std::to_string(r);
                Recorder recorder(context);
                std::memset(counts.data(), 0xff, counts.size());
                commands.run([&](VkCommandBuffer cb) {
                    recorder.seg2d_count(cb, in2d, span(counts));
                    recorder.segtri_closest(cb, in3d, span(closest));
                });
                const uint32_t* c = counts.as<const uint32_t>();
                expect_identical<uint32_t>(std::vector<uint32_t>(c, c + w.a.size()), w.count2d_between,
                                           label + ": recorded 2D count");
                std::vector<SegTriHit> got;
                const SegTriHit* h = closest.as<const SegTriHit>();
                std::copy_if(h, h + w.segments.size(), std::back_inserter(got),
                             [](const SegTriHit& x) { return is_hit(x.kind); });
                expect_same_segtri_hits(got, w.closest3d, w.segments, w.triangles,
                                        (label + ": recorded 3D closest").c_str());
                recorder.reset();
            }
        } catch (const Error& e) {
            ADD_FAILURE() << "thread " << t << ": " << e.what();
        }
    });
    done = true;
    host_queries.join();
    expect_silent(context);
}

} // namespace
} // namespace vkisect::test
