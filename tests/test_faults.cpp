// Injected device faults. The context loads Vulkan through a wrapper of
// vkGetInstanceProcAddr (ContextOptions::get_instance_proc_addr) that can
// fail the n-th call of a kind with a chosen VkResult, without passing it on
// (so the driver and the validation layer below never see the failed call),
// and counts every object created and destroyed. For each query below and
// each call it makes, every n from the first call to the last:
// - VK_ERROR_OUT_OF_HOST_MEMORY and VK_ERROR_OUT_OF_DEVICE_MEMORY come back
//   as Error(out_of_memory) naming the call and the VkResult; the query's
//   buffers, memory and descriptor pools are freed; the same context then
//   answers the query again, equal to the CPU reference;
// - VK_ERROR_DEVICE_LOST comes back as Error(device_lost) naming the call;
//   the context is lost and refuses the next query with Error(device_lost)
//   naming the same call, before any Vulkan call; after a lost wait or
//   submit the wrapper keeps reporting the loss, as a lost device would;
// and once the context is destroyed, every object it created is destroyed,
// none that a failed call's undefined output could have named. A failed
// create call writes a poison handle into its output (where Vulkan leaves it
// undefined): destroying one counts as a failure. The validation layer is on, and stays silent.
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace vkisect::test {
namespace {

// ---------------------------------------------------------------------------
// The interposer

// The plan and the tallies, shared by every hook.
struct Faults {
    std::mutex mutex;
    // Fail the `at`-th call of `call` counted from arm(), with `result`.
    std::string call;
    uint64_t at = 0;
    VkResult result = VK_SUCCESS;
    bool fired = false;
    // A VK_ERROR_DEVICE_LOST was injected: submits and waits report it from then on.
    bool lost = false;
    std::map<std::string, uint64_t> calls;  // since arm()
    std::map<std::string, int64_t> live;    // objects created minus destroyed, by type
    uint64_t poisoned_destroys = 0;         // handles a failed call wrote, destroyed
    std::map<std::string, PFN_vkVoidFunction> real;
};

Faults& faults()
{
    static Faults f;
    return f;
}

void arm(const std::string& call = {}, uint64_t at = 0, VkResult result = VK_SUCCESS)
{
    Faults& f = faults();
    std::lock_guard lock(f.mutex);
    f.call = call;
    f.at = at;
    f.result = result;
    f.fired = false;
    f.lost = false;
    f.calls.clear();
}

std::map<std::string, uint64_t> calls_since_arm()
{
    std::lock_guard lock(faults().mutex);
    return faults().calls;
}

std::map<std::string, int64_t> live_objects()
{
    std::lock_guard lock(faults().mutex);
    std::map<std::string, int64_t> live;
    for (const auto& [type, n] : faults().live) {
        if (n != 0) {
            live[type] = n;
        }
    }
    return live;
}

bool fired()
{
    std::lock_guard lock(faults().mutex);
    return faults().fired;
}

// Counts the call; its injected result, if it is to fail.
std::optional<VkResult> intercept(const char* name, bool reports_loss)
{
    Faults& f = faults();
    std::lock_guard lock(f.mutex);
    const uint64_t n = ++f.calls[name];
    if (f.lost && reports_loss) {
        return VK_ERROR_DEVICE_LOST;
    }
    if (!f.fired && f.call == name && n == f.at) {
        f.fired = true;
        f.lost = f.result == VK_ERROR_DEVICE_LOST;
        return f.result;
    }
    return std::nullopt;
}

void count_object(const char* type, int64_t delta)
{
    std::lock_guard lock(faults().mutex);
    faults().live[type] += delta;
}

template <class Pfn>
Pfn real(const char* name)
{
    std::lock_guard lock(faults().mutex);
    return reinterpret_cast<Pfn>(faults().real.at(name));
}

// What a failed call leaves in its outputs: Vulkan leaves them undefined,
// except that a failed vkAllocateCommandBuffers, vkAllocateDescriptorSets or
// pipeline creation sets them to VK_NULL_HANDLE (the hooks below do so).
template <class Handle>
Handle poison()
{
    return reinterpret_cast<Handle>(uintptr_t(0xbad0bad0bad0));
}

template <class Handle>
bool destroying_poison(Handle h)
{
    if (h != poison<Handle>()) {
        return false;
    }
    std::lock_guard lock(faults().mutex);
    ++faults().poisoned_destroys;
    return true;
}

// A call's name as a template argument.
template <size_t N>
struct Name {
    char s[N];
    constexpr Name(const char (&v)[N]) { std::copy_n(v, N, s); }
};

// vkCreateX(parent, info, allocator, &handle), vkAllocateMemory likewise.
template <Name N, Name Type, class Parent, class Info, class Handle>
VKAPI_ATTR VkResult VKAPI_CALL create_hook(Parent parent, const Info* info, const VkAllocationCallbacks* allocator,
                                           Handle* out)
{
    if (std::optional<VkResult> r = intercept(N.s, false)) {
        *out = poison<Handle>();
        return *r;
    }
    using Pfn = VkResult(VKAPI_PTR*)(Parent, const Info*, const VkAllocationCallbacks*, Handle*);
    VkResult r = real<Pfn>(N.s)(parent, info, allocator, out);
    if (r == VK_SUCCESS) {
        count_object(Type.s, 1);
    }
    return r;
}

// vkDestroyX(parent, handle, allocator), vkFreeMemory likewise.
template <Name N, Name Type, class Parent, class Handle>
VKAPI_ATTR void VKAPI_CALL destroy_hook(Parent parent, Handle handle, const VkAllocationCallbacks* allocator)
{
    if (destroying_poison(handle)) {
        return;
    }
    if (handle != VK_NULL_HANDLE) {
        count_object(Type.s, -1);
    }
    using Pfn = void(VKAPI_PTR*)(Parent, Handle, const VkAllocationCallbacks*);
    real<Pfn>(N.s)(parent, handle, allocator);
}

// A call with no output to poison; `reports_loss`: it keeps returning
// VK_ERROR_DEVICE_LOST once a loss was injected.
template <Name N, bool ReportsLoss, class Pfn>
struct Plain;
template <Name N, bool ReportsLoss, class... Args>
struct Plain<N, ReportsLoss, VkResult(VKAPI_PTR*)(Args...)> {
    static VKAPI_ATTR VkResult VKAPI_CALL call(Args... args)
    {
        if (std::optional<VkResult> r = intercept(N.s, ReportsLoss)) {
            return *r;
        }
        return real<VkResult(VKAPI_PTR*)(Args...)>(N.s)(args...);
    }
};

VKAPI_ATTR VkResult VKAPI_CALL hook_vkCreateInstance(const VkInstanceCreateInfo* info,
                                                     const VkAllocationCallbacks* allocator, VkInstance* out)
{
    if (std::optional<VkResult> r = intercept("vkCreateInstance", false)) {
        *out = poison<VkInstance>();
        return *r;
    }
    VkResult r = real<PFN_vkCreateInstance>("vkCreateInstance")(info, allocator, out);
    if (r == VK_SUCCESS) {
        count_object("VkInstance", 1);
    }
    return r;
}

VKAPI_ATTR void VKAPI_CALL hook_vkDestroyInstance(VkInstance instance, const VkAllocationCallbacks* allocator)
{
    if (destroying_poison(instance)) {
        return;
    }
    if (instance != VK_NULL_HANDLE) {
        count_object("VkInstance", -1);
    }
    real<PFN_vkDestroyInstance>("vkDestroyInstance")(instance, allocator);
}

VKAPI_ATTR void VKAPI_CALL hook_vkDestroyDevice(VkDevice device, const VkAllocationCallbacks* allocator)
{
    if (destroying_poison(device)) {
        return;
    }
    if (device != VK_NULL_HANDLE) {
        count_object("VkDevice", -1);
    }
    real<PFN_vkDestroyDevice>("vkDestroyDevice")(device, allocator);
}

// Injected OOM: returns at once, the submit still running (the caller must
// wait again before freeing its buffers). Injected loss: the real wait
// first, as a lost device runs nothing more.
VKAPI_ATTR VkResult VKAPI_CALL hook_vkWaitForFences(VkDevice device, uint32_t count, const VkFence* fences,
                                                    VkBool32 wait_all, uint64_t timeout)
{
    if (std::optional<VkResult> r = intercept("vkWaitForFences", true)) {
        if (*r == VK_ERROR_DEVICE_LOST) {
            real<PFN_vkWaitForFences>("vkWaitForFences")(device, count, fences, wait_all, timeout);
        }
        return *r;
    }
    return real<PFN_vkWaitForFences>("vkWaitForFences")(device, count, fences, wait_all, timeout);
}

VKAPI_ATTR VkResult VKAPI_CALL hook_vkDeviceWaitIdle(VkDevice device)
{
    VkResult r = real<PFN_vkDeviceWaitIdle>("vkDeviceWaitIdle")(device);
    std::optional<VkResult> injected = intercept("vkDeviceWaitIdle", true);
    return injected ? *injected : r;
}

VKAPI_ATTR VkResult VKAPI_CALL hook_vkMapMemory(VkDevice device, VkDeviceMemory memory, VkDeviceSize offset,
                                                VkDeviceSize size, VkMemoryMapFlags flags, void** data)
{
    if (std::optional<VkResult> r = intercept("vkMapMemory", false)) {
        *data = reinterpret_cast<void*>(uintptr_t(0xbad0bad0bad0));
        return *r;
    }
    VkResult r = real<PFN_vkMapMemory>("vkMapMemory")(device, memory, offset, size, flags, data);
    if (r == VK_SUCCESS) {
        count_object("mapping", 1);
    }
    return r;
}

VKAPI_ATTR void VKAPI_CALL hook_vkUnmapMemory(VkDevice device, VkDeviceMemory memory)
{
    if (destroying_poison(memory)) {
        return;
    }
    count_object("mapping", -1);
    real<PFN_vkUnmapMemory>("vkUnmapMemory")(device, memory);
}

VKAPI_ATTR VkResult VKAPI_CALL hook_vkAllocateDescriptorSets(VkDevice device, const VkDescriptorSetAllocateInfo* info,
                                                             VkDescriptorSet* sets)
{
    if (std::optional<VkResult> r = intercept("vkAllocateDescriptorSets", false)) {
        std::fill_n(sets, info->descriptorSetCount, VkDescriptorSet(VK_NULL_HANDLE)); // as Vulkan requires
        return *r;
    }
    return real<PFN_vkAllocateDescriptorSets>("vkAllocateDescriptorSets")(device, info, sets);
}

VKAPI_ATTR VkResult VKAPI_CALL hook_vkAllocateCommandBuffers(VkDevice device, const VkCommandBufferAllocateInfo* info,
                                                             VkCommandBuffer* buffers)
{
    if (std::optional<VkResult> r = intercept("vkAllocateCommandBuffers", false)) {
        std::fill_n(buffers, info->commandBufferCount, VkCommandBuffer(VK_NULL_HANDLE)); // as Vulkan requires
        return *r;
    }
    return real<PFN_vkAllocateCommandBuffers>("vkAllocateCommandBuffers")(device, info, buffers);
}

VKAPI_ATTR VkResult VKAPI_CALL hook_vkCreateComputePipelines(VkDevice device, VkPipelineCache cache, uint32_t count,
                                                             const VkComputePipelineCreateInfo* infos,
                                                             const VkAllocationCallbacks* allocator,
                                                             VkPipeline* pipelines)
{
    if (std::optional<VkResult> r = intercept("vkCreateComputePipelines", false)) {
        std::fill_n(pipelines, count, VkPipeline(VK_NULL_HANDLE)); // as Vulkan requires of a failed pipeline
        return *r;
    }
    VkResult r = real<PFN_vkCreateComputePipelines>("vkCreateComputePipelines")(device, cache, count, infos,
                                                                                allocator, pipelines);
    if (r == VK_SUCCESS) {
        count_object("VkPipeline", count);
    }
    return r;
}

using Hooks = std::map<std::string, PFN_vkVoidFunction>;

template <class F>
PFN_vkVoidFunction as_void(F f)
{
    return reinterpret_cast<PFN_vkVoidFunction>(f);
}

const Hooks& hooks()
{
    static const Hooks table = {
        {"vkCreateInstance", as_void(&hook_vkCreateInstance)},
        {"vkDestroyInstance", as_void(&hook_vkDestroyInstance)},
        {"vkCreateDevice",
         as_void(&create_hook<"vkCreateDevice", "VkDevice", VkPhysicalDevice, VkDeviceCreateInfo, VkDevice>)},
        {"vkDestroyDevice", as_void(&hook_vkDestroyDevice)},
        {"vkCreateDebugUtilsMessengerEXT",
         as_void(&create_hook<"vkCreateDebugUtilsMessengerEXT", "VkDebugUtilsMessengerEXT", VkInstance,
                              VkDebugUtilsMessengerCreateInfoEXT, VkDebugUtilsMessengerEXT>)},
        {"vkDestroyDebugUtilsMessengerEXT",
         as_void(&destroy_hook<"vkDestroyDebugUtilsMessengerEXT", "VkDebugUtilsMessengerEXT", VkInstance,
                               VkDebugUtilsMessengerEXT>)},
        {"vkCreateBuffer", as_void(&create_hook<"vkCreateBuffer", "VkBuffer", VkDevice, VkBufferCreateInfo, VkBuffer>)},
        {"vkDestroyBuffer", as_void(&destroy_hook<"vkDestroyBuffer", "VkBuffer", VkDevice, VkBuffer>)},
        {"vkAllocateMemory",
         as_void(&create_hook<"vkAllocateMemory", "VkDeviceMemory", VkDevice, VkMemoryAllocateInfo, VkDeviceMemory>)},
        {"vkFreeMemory", as_void(&destroy_hook<"vkFreeMemory", "VkDeviceMemory", VkDevice, VkDeviceMemory>)},
        {"vkBindBufferMemory", as_void(&Plain<"vkBindBufferMemory", false, PFN_vkBindBufferMemory>::call)},
        {"vkMapMemory", as_void(&hook_vkMapMemory)},
        {"vkUnmapMemory", as_void(&hook_vkUnmapMemory)},
        {"vkCreateDescriptorPool", as_void(&create_hook<"vkCreateDescriptorPool", "VkDescriptorPool", VkDevice,
                                                        VkDescriptorPoolCreateInfo, VkDescriptorPool>)},
        {"vkDestroyDescriptorPool",
         as_void(&destroy_hook<"vkDestroyDescriptorPool", "VkDescriptorPool", VkDevice, VkDescriptorPool>)},
        {"vkAllocateDescriptorSets", as_void(&hook_vkAllocateDescriptorSets)},
        {"vkCreateDescriptorSetLayout",
         as_void(&create_hook<"vkCreateDescriptorSetLayout", "VkDescriptorSetLayout", VkDevice,
                              VkDescriptorSetLayoutCreateInfo, VkDescriptorSetLayout>)},
        {"vkDestroyDescriptorSetLayout", as_void(&destroy_hook<"vkDestroyDescriptorSetLayout", "VkDescriptorSetLayout",
                                                               VkDevice, VkDescriptorSetLayout>)},
        {"vkCreatePipelineLayout", as_void(&create_hook<"vkCreatePipelineLayout", "VkPipelineLayout", VkDevice,
                                                        VkPipelineLayoutCreateInfo, VkPipelineLayout>)},
        {"vkDestroyPipelineLayout",
         as_void(&destroy_hook<"vkDestroyPipelineLayout", "VkPipelineLayout", VkDevice, VkPipelineLayout>)},
        {"vkCreateShaderModule", as_void(&create_hook<"vkCreateShaderModule", "VkShaderModule", VkDevice,
                                                      VkShaderModuleCreateInfo, VkShaderModule>)},
        {"vkDestroyShaderModule",
         as_void(&destroy_hook<"vkDestroyShaderModule", "VkShaderModule", VkDevice, VkShaderModule>)},
        {"vkCreateComputePipelines", as_void(&hook_vkCreateComputePipelines)},
        {"vkDestroyPipeline", as_void(&destroy_hook<"vkDestroyPipeline", "VkPipeline", VkDevice, VkPipeline>)},
        {"vkCreateCommandPool", as_void(&create_hook<"vkCreateCommandPool", "VkCommandPool", VkDevice,
                                                     VkCommandPoolCreateInfo, VkCommandPool>)},
        {"vkDestroyCommandPool",
         as_void(&destroy_hook<"vkDestroyCommandPool", "VkCommandPool", VkDevice, VkCommandPool>)},
        {"vkAllocateCommandBuffers", as_void(&hook_vkAllocateCommandBuffers)},
        {"vkCreateFence", as_void(&create_hook<"vkCreateFence", "VkFence", VkDevice, VkFenceCreateInfo, VkFence>)},
        {"vkDestroyFence", as_void(&destroy_hook<"vkDestroyFence", "VkFence", VkDevice, VkFence>)},
        {"vkCreateQueryPool",
         as_void(&create_hook<"vkCreateQueryPool", "VkQueryPool", VkDevice, VkQueryPoolCreateInfo, VkQueryPool>)},
        {"vkDestroyQueryPool", as_void(&destroy_hook<"vkDestroyQueryPool", "VkQueryPool", VkDevice, VkQueryPool>)},
        {"vkResetCommandBuffer", as_void(&Plain<"vkResetCommandBuffer", false, PFN_vkResetCommandBuffer>::call)},
        {"vkBeginCommandBuffer", as_void(&Plain<"vkBeginCommandBuffer", false, PFN_vkBeginCommandBuffer>::call)},
        {"vkEndCommandBuffer", as_void(&Plain<"vkEndCommandBuffer", false, PFN_vkEndCommandBuffer>::call)},
        {"vkResetFences", as_void(&Plain<"vkResetFences", false, PFN_vkResetFences>::call)},
        {"vkQueueSubmit", as_void(&Plain<"vkQueueSubmit", true, PFN_vkQueueSubmit>::call)},
        {"vkWaitForFences", as_void(&hook_vkWaitForFences)},
        {"vkGetQueryPoolResults", as_void(&Plain<"vkGetQueryPoolResults", true, PFN_vkGetQueryPoolResults>::call)},
        {"vkDeviceWaitIdle", as_void(&hook_vkDeviceWaitIdle)},
    };
    return table;
}

PFN_vkVoidFunction hook_or_real(const char* name, PFN_vkVoidFunction real_function)
{
    auto it = hooks().find(name);
    if (it == hooks().end() || real_function == nullptr) {
        return real_function;
    }
    std::lock_guard lock(faults().mutex);
    faults().real[name] = real_function; // one context at a time: its device's function
    return it->second;
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL hooked_get_device_proc_addr(VkDevice device, const char* name)
{
    return hook_or_real(name, real<PFN_vkGetDeviceProcAddr>("vkGetDeviceProcAddr")(device, name));
}

VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL hooked_get_instance_proc_addr(VkInstance instance, const char* name)
{
    PFN_vkVoidFunction real_function = ::vkGetInstanceProcAddr(instance, name);
    if (std::strcmp(name, "vkGetDeviceProcAddr") == 0) {
        std::lock_guard lock(faults().mutex);
        faults().real[name] = real_function;
        return as_void(&hooked_get_device_proc_addr);
    }
    return hook_or_real(name, real_function);
}

ContextOptions hooked_options()
{
    ContextOptions options;
    options.validation = true;
    options.get_instance_proc_addr = hooked_get_instance_proc_addr;
    return options;
}

// ---------------------------------------------------------------------------
// The queries

// One query: run() throws vkisect::Error when an injected call fails, and
// otherwise checks its results against the CPU reference.
class Scenario {
public:
    virtual ~Scenario() = default;
    // Before the injection: what the query needs that is not its own.
    virtual void prepare(Context&) {}
    virtual void run(Context& context) = 0;
    virtual void release() {}
};

QueryOptions all_pairs()
{
    QueryOptions o;
    o.accel = Accel::all_pairs;
    return o;
}

// A 2D hits query, timed (timestamps: a query pool and its results), in
// two tiles of A.
class Seg2DHits : public Scenario {
public:
    void run(Context& context) override
    {
        QueryOptions options = all_pairs();
        QueryStats stats;
        options.stats = &stats;
        options.max_pairs_per_dispatch = 64 * 3 * b_.size();
        std::vector<Hit2D> got = make_gpu_seg2d(context)->hits(Seg2DQuery::between(a_, b_), options);
        expect_same_hits(got, want_, a_, "2D hits");
    }

private:
    std::vector<Segment2D> a_ = tools::uniform_segments(300, 11, 0.2f);
    std::vector<Segment2D> b_ = tools::uniform_segments(200, 12, 0.2f);
    std::vector<Hit2D> want_ = make_cpu_seg2d()->hits(Seg2DQuery::between(a_, b_));
};

// A 3D closest query, every pair.
class SegTriClosest : public Scenario {
public:
    void run(Context& context) override
    {
        std::vector<SegTriHit> got = make_gpu_segtri(context)->closest(query(), all_pairs());
        expect_same_segtri_hits(got, want_, segments_, triangles_, "3D closest");
    }

private:
    SegTriQuery query() const { return {segments_, triangles_, false}; }
    std::vector<Segment3D> segments_ = tools::uniform_segments3d(200, 13, 0.5f);
    std::vector<Triangle3D> triangles_ = tools::uniform_triangles(300, 14, 0.1f);
    std::vector<SegTriHit> want_ = make_cpu_segtri()->closest(query());
};

// A GPU scene built (on the host, or on the device: submits of its own),
// then queried for the closest hits and every hit.
template <BvhBuilder Builder>
class SceneBuildAndQuery : public Scenario {
public:
    void run(Context& context) override
    {
        std::unique_ptr<SegTriScene> scene = make_gpu_scene(context, triangles_, Builder);
        expect_same_segtri_hits(scene->closest({segments_, false}), want_closest_, segments_, triangles_,
                                "scene closest");
        expect_same_segtri_hits(scene->hits({segments_, false}), want_hits_, segments_, triangles_, "scene hits");
    }

private:
    std::vector<Segment3D> segments_ = tools::uniform_segments3d(200, 15, 0.4f);
    std::vector<Triangle3D> triangles_ = tools::uniform_triangles(500, 16, 0.08f);
    std::vector<SegTriHit> want_closest_ = make_cpu_segtri()->closest({segments_, triangles_, false});
    std::vector<SegTriHit> want_hits_ = make_cpu_segtri()->hits({segments_, triangles_, false});
};

// 2D hits recorded by a Recorder into the context's command buffer, on
// buffers made before the injection, then submitted and waited for.
class RecordedSeg2DHits : public Scenario {
public:
    void prepare(Context& context) override
    {
        a_buffer_ = upload(context, a_.data(), a_.size() * sizeof(Segment2D));
        b_buffer_ = upload(context, b_.data(), b_.size() * sizeof(Segment2D));
        hits_ = detail::GpuBuffer(context.impl(), capacity() * sizeof(Hit2D));
        counter_ = detail::GpuBuffer(context.impl(), sizeof(HitCounter));
    }
    void run(Context& context) override
    {
        Recorder recorder(context);
        Seg2DBuffers in;
        in.a = span(a_buffer_);
        in.a_count.max = static_cast<uint32_t>(a_.size());
        in.b = span(b_buffer_);
        in.b_count.max = static_cast<uint32_t>(b_.size());
        std::memset(counter_.data(), 0xff, sizeof(HitCounter));
        context.impl().submit_and_wait(
            [&](VkCommandBuffer cb) { recorder.seg2d_hits(cb, in, span(hits_), capacity(), span(counter_)); });
        const uint32_t n = counter_.as<const HitCounter>()->hits;
        ASSERT_EQ(n, want_.size()) << "recorded 2D hits: the counter";
        std::vector<Hit2D> got(hits_.as<const Hit2D>(), hits_.as<const Hit2D>() + n);
        std::sort(got.begin(), got.end(),
                  [](const Hit2D& x, const Hit2D& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
        expect_same_hits(got, want_, a_, "recorded 2D hits");
    }
    void release() override
    {
        a_buffer_ = {};
        b_buffer_ = {};
        hits_ = {};
        counter_ = {};
    }

private:
    static detail::GpuBuffer upload(Context& context, const void* data, size_t bytes)
    {
        detail::GpuBuffer b(context.impl(), bytes);
        std::memcpy(b.data(), data, bytes);
        return b;
    }
    static BufferSpan span(const detail::GpuBuffer& b) { return {b.handle(), 0, b.size()}; }
    uint32_t capacity() const { return static_cast<uint32_t>(want_.size() + 16); }

    std::vector<Segment2D> a_ = tools::uniform_segments(250, 17, 0.2f);
    std::vector<Segment2D> b_ = tools::uniform_segments(150, 18, 0.2f);
    std::vector<Hit2D> want_ = make_cpu_seg2d()->hits(Seg2DQuery::between(a_, b_));
    detail::GpuBuffer a_buffer_, b_buffer_, hits_, counter_;
};

struct ScenarioCase {
    const char* name;
    std::unique_ptr<Scenario> (*make)();
};

template <class S>
std::unique_ptr<Scenario> make_scenario()
{
    return std::make_unique<S>();
}

const ScenarioCase scenarios[] = {
    {"seg2d_hits", &make_scenario<Seg2DHits>},
    {"segtri_closest", &make_scenario<SegTriClosest>},
    {"scene_build_and_query", &make_scenario<SceneBuildAndQuery<BvhBuilder::host_sah>>},
    {"scene_device_build_and_query", &make_scenario<SceneBuildAndQuery<BvhBuilder::device_lbvh>>},
    {"recorded_seg2d_hits", &make_scenario<RecordedSeg2DHits>},
};

// The calls a query makes that an out-of-memory error may fail: allocation
// (buffers, memory, binding and mapping, descriptor pools and sets), command
// buffer recording, fences, submit, fence waits and timestamp results.
const char* const query_calls[] = {
    "vkCreateBuffer",       "vkAllocateMemory",   "vkBindBufferMemory", "vkMapMemory",
    "vkCreateDescriptorPool", "vkAllocateDescriptorSets", "vkCreateQueryPool", "vkResetCommandBuffer",
    "vkBeginCommandBuffer", "vkEndCommandBuffer", "vkResetFences",      "vkQueueSubmit",
    "vkWaitForFences",      "vkGetQueryPoolResults",
};
// The calls a device loss is injected into: allocation, submit, fence
// waits, timestamp results.
const char* const loss_calls[] = {"vkCreateBuffer", "vkAllocateMemory", "vkQueueSubmit", "vkWaitForFences",
                                  "vkGetQueryPoolResults"};
// Pipeline creation, on the first query that needs each kernel.
const char* const pipeline_calls[] = {"vkCreateDescriptorSetLayout", "vkCreatePipelineLayout", "vkCreateShaderModule",
                                      "vkCreateComputePipelines"};
// Context creation.
const char* const context_calls[] = {"vkCreateInstance",    "vkCreateDebugUtilsMessengerEXT", "vkCreateDevice",
                                     "vkCreateCommandPool", "vkAllocateCommandBuffers",       "vkCreateFence"};

ErrorCode code_of(VkResult result)
{
    return result == VK_ERROR_DEVICE_LOST ? ErrorCode::device_lost : ErrorCode::out_of_memory;
}

// The error names the failed call and its result.
void expect_error_names(const Error& e, const std::string& call, VkResult result, const std::string& label)
{
    EXPECT_EQ(e.code(), code_of(result)) << label << ": " << e.what();
    EXPECT_EQ(e.vk_result(), result) << label << ": " << e.what();
    EXPECT_NE(e.where().find(call), std::string::npos) << label << ": " << e.what();
    const std::string what = e.what();
    EXPECT_NE(what.find(call), std::string::npos) << label << ": " << what;
    EXPECT_NE(what.find(std::string(to_string(result))), std::string::npos) << label << ": " << what;
}

// Runs the scenario expecting the injected failure.
void expect_failure(Scenario& s, Context& context, const std::string& call, VkResult result, const std::string& label)
{
    try {
        s.run(context);
        ADD_FAILURE() << label << ": no error";
    } catch (const Error& e) {
        expect_error_names(e, call, result, label);
    }
    EXPECT_TRUE(fired()) << label << ": the call was not made";
}

// Runs the scenario expecting success (and its checks against the reference).
void expect_success(Scenario& s, Context& context, const std::string& label)
{
    try {
        s.run(context);
    } catch (const Error& e) {
        ADD_FAILURE() << label << ": " << e.what();
    }
}

void expect_no_messages(const Context& context, const std::string& label)
{
    std::vector<std::string> messages = context.validation_messages();
    EXPECT_TRUE(messages.empty()) << label << ": " << messages.size() << " validation messages; first: "
                                  << messages.front();
}

// Nothing the contexts created is left, and no handle a failed call wrote was destroyed.
void expect_nothing_left(const std::string& label)
{
    std::map<std::string, int64_t> live = live_objects();
    for (const auto& [type, n] : live) {
        ADD_FAILURE() << label << ": " << n << " " << type << " left (created minus destroyed)";
    }
    std::lock_guard lock(faults().mutex);
    EXPECT_EQ(faults().poisoned_destroys, 0u) << label << ": handles a failed call wrote were destroyed";
    faults().poisoned_destroys = 0;
    faults().live.clear();
}

// The calls of one run of the scenario on a fresh context (pipelines and the
// timestamp pool included), and on a context that already ran it.
struct CallCounts {
    std::map<std::string, uint64_t> cold, warm;
};

const CallCounts& call_counts(const ScenarioCase& sc)
{
    static std::map<std::string, CallCounts> cache;
    auto it = cache.find(sc.name);
    if (it != cache.end()) {
        return it->second;
    }
    CallCounts counts;
    {
        Context context(hooked_options());
        std::unique_ptr<Scenario> s = sc.make();
        s->prepare(context);
        arm();
        expect_success(*s, context, std::string(sc.name) + " (cold)");
        counts.cold = calls_since_arm();
        arm();
        expect_success(*s, context, std::string(sc.name) + " (warm)");
        counts.warm = calls_since_arm();
        expect_no_messages(context, sc.name);
        s->release();
    }
    expect_nothing_left(sc.name);
    for (const auto& [which, c] : {std::pair{"first run", &counts.cold}, std::pair{"later runs", &counts.warm}}) {
        std::string text;
        for (const auto& [call, n] : *c) {
            text += " " + call + " " + std::to_string(n);
        }
        std::printf("%s, calls of the %s:%s\n", sc.name, which, text.c_str());
    }
    return cache.emplace(sc.name, std::move(counts)).first->second;
}

uint64_t count_of(const std::map<std::string, uint64_t>& counts, const std::string& call)
{
    auto it = counts.find(call);
    return it == counts.end() ? 0 : it->second;
}

std::map<std::string, int64_t> query_objects()
{
    std::map<std::string, int64_t> live = live_objects();
    std::map<std::string, int64_t> some;
    for (const char* type : {"VkBuffer", "VkDeviceMemory", "mapping", "VkDescriptorPool"}) {
        some[type] = live.count(type) ? live[type] : 0;
    }
    return some;
}

std::string describe(const std::map<std::string, int64_t>& objects)
{
    std::string text;
    for (const auto& [type, n] : objects) {
        text += type + " " + std::to_string(n) + "  ";
    }
    return text;
}

// ---------------------------------------------------------------------------
// The tests

struct OomCase {
    const ScenarioCase* scenario;
    VkResult result;
};

class FaultsOutOfMemory : public ::testing::TestWithParam<OomCase> {};

// Every call of the query, each n: the error, nothing of the query's left,
// and the same context answers the query again.
TEST_P(FaultsOutOfMemory, EachCallFailsCleanlyAndTheContextAnswersAgain)
{
    const ScenarioCase& sc = *GetParam().scenario;
    const VkResult result = GetParam().result;
    const CallCounts& counts = call_counts(sc);
    uint64_t injections = 0;
    {
        Context context(hooked_options());
        std::unique_ptr<Scenario> s = sc.make();
        s->prepare(context);
        expect_success(*s, context, "first run"); // pipelines, the timestamp pool
        for (const char* call : query_calls) {
            const uint64_t n_calls = count_of(counts.warm, call);
            for (uint64_t n = 1; n <= n_calls; ++n) {
                const std::string label = std::string(sc.name) + ", " + call + " #" + std::to_string(n) + " of " +
                                          std::to_string(n_calls) + ", " + std::string(to_string(result));
                const std::map<std::string, int64_t> before = query_objects();
                arm(call, n, result);
                expect_failure(*s, context, call, result, label);
                arm();
                EXPECT_EQ(describe(query_objects()), describe(before)) << label << ": objects left by the failed query";
                EXPECT_FALSE(context.device_lost()) << label;
                expect_success(*s, context, label + ", then again");
                ++injections;
            }
        }
        expect_no_messages(context, sc.name);
        s->release();
    }
    expect_nothing_left(sc.name);
    std::printf("%s, %s: %llu injections\n", sc.name, std::string(to_string(result)).c_str(),
                static_cast<unsigned long long>(injections));
    EXPECT_GT(injections, 0u);
}

std::vector<OomCase> oom_cases()
{
    std::vector<OomCase> cases;
    for (const ScenarioCase& sc : scenarios) {
        for (VkResult r : {VK_ERROR_OUT_OF_HOST_MEMORY, VK_ERROR_OUT_OF_DEVICE_MEMORY}) {
            cases.push_back({&sc, r});
        }
    }
    return cases;
}

INSTANTIATE_TEST_SUITE_P(Queries, FaultsOutOfMemory, ::testing::ValuesIn(oom_cases()),
                         [](const ::testing::TestParamInfo<OomCase>& p) {
                             return std::string(p.param.scenario->name) + "_" +
                                    (p.param.result == VK_ERROR_OUT_OF_HOST_MEMORY ? "host" : "device");
                         });

class FaultsDeviceLost : public ::testing::TestWithParam<const ScenarioCase*> {};

// Every allocation, submit, wait and timestamp read of the query, each n, on
// a fresh context: the error, then the next query refused without a
// Vulkan call, and nothing left once the context is gone.
TEST_P(FaultsDeviceLost, EachCallLosesTheContextWhichThenRefusesWork)
{
    const ScenarioCase& sc = *GetParam();
    const CallCounts& counts = call_counts(sc);
    uint64_t injections = 0;
    for (const char* call : loss_calls) {
        const uint64_t n_calls = count_of(counts.cold, call);
        for (uint64_t n = 1; n <= n_calls; ++n) {
            const std::string label = std::string(sc.name) + ", " + call + " #" + std::to_string(n) + " of " +
                                      std::to_string(n_calls) + ", VK_ERROR_DEVICE_LOST";
            arm();
            {
                Context context(hooked_options());
                std::unique_ptr<Scenario> s = sc.make();
                s->prepare(context);
                arm(call, n, VK_ERROR_DEVICE_LOST);
                expect_failure(*s, context, call, VK_ERROR_DEVICE_LOST, label);
                EXPECT_TRUE(context.device_lost()) << label;
                // Refused: the error names the call that lost the device; no
                // Vulkan call was made (the wrapper still reports the loss).
                {
                    std::lock_guard lock(faults().mutex);
                    faults().calls.clear();
                }
                try {
                    s->run(context);
                    ADD_FAILURE() << label << ": a query ran on a lost context";
                } catch (const Error& e) {
                    expect_error_names(e, call, VK_ERROR_DEVICE_LOST, label + ", the next query");
                }
                std::map<std::string, uint64_t> refused = calls_since_arm();
                EXPECT_TRUE(refused.empty()) << label << ": the refused query called " << refused.begin()->first;
                expect_no_messages(context, label);
                s->release();
            }
            expect_nothing_left(label);
            ++injections;
        }
    }
    std::printf("%s, VK_ERROR_DEVICE_LOST: %llu injections\n", sc.name, static_cast<unsigned long long>(injections));
    EXPECT_GT(injections, 0u);
}

INSTANTIATE_TEST_SUITE_P(Queries, FaultsDeviceLost,
                         ::testing::Values(&scenarios[0], &scenarios[1], &scenarios[2], &scenarios[3],
                                           &scenarios[4]),
                         [](const ::testing::TestParamInfo<const ScenarioCase*>& p) {
                             return std::string(p.param->name);
                         });

// Pipeline creation (each kernel's set layout, layout, shader module and
// pipeline, on its first query): the error, nothing half-made kept, and the
// next query on the same context creates the pipeline and answers.
TEST(FaultsPipelines, EachCreationCallFailsCleanlyAndIsRetried)
{
    const ScenarioCase& sc = scenarios[0];
    const CallCounts& counts = call_counts(sc);
    uint64_t injections = 0;
    for (const char* call : pipeline_calls) {
        const uint64_t n_calls = count_of(counts.cold, call);
        EXPECT_GT(n_calls, 0u) << call;
        for (uint64_t n = 1; n <= n_calls; ++n) {
            const std::string label = std::string(sc.name) + ", " + call + " #" + std::to_string(n);
            arm();
            {
                Context context(hooked_options());
                std::unique_ptr<Scenario> s = sc.make();
                s->prepare(context);
                arm(call, n, VK_ERROR_OUT_OF_HOST_MEMORY);
                expect_failure(*s, context, call, VK_ERROR_OUT_OF_HOST_MEMORY, label);
                arm();
                expect_success(*s, context, label + ", then again");
                expect_no_messages(context, label);
                s->release();
            }
            expect_nothing_left(label);
            ++injections;
        }
    }
    std::printf("pipelines: %llu injections\n", static_cast<unsigned long long>(injections));
}

// Context creation: the error names the call, and nothing is left.
TEST(FaultsContext, EachCreationCallFailsCleanly)
{
    for (const char* call : context_calls) {
        for (VkResult result : {VK_ERROR_OUT_OF_HOST_MEMORY, VK_ERROR_OUT_OF_DEVICE_MEMORY, VK_ERROR_DEVICE_LOST}) {
            if (result == VK_ERROR_DEVICE_LOST && std::strcmp(call, "vkCreateDevice") != 0) {
                continue; // of these, only vkCreateDevice may report a loss
            }
            const std::string label = std::string(call) + ", " + std::string(to_string(result));
            arm(call, 1, result);
            try {
                Context context(hooked_options());
                ADD_FAILURE() << label << ": the context was created";
            } catch (const Error& e) {
                expect_error_names(e, call, result, label);
            }
            EXPECT_TRUE(fired()) << label << ": the call was not made";
            arm();
            expect_nothing_left(label);
        }
    }
    // And then a context is made as usual.
    {
        Context context(hooked_options());
        expect_success(*make_scenario<SegTriClosest>(), context, "after the failed creations");
        expect_no_messages(context, "after the failed creations");
    }
    expect_nothing_left("after the failed creations");
}

} // namespace
} // namespace vkisect::test
