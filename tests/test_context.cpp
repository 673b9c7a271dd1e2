// Contexts on lent Vulkan objects (an engine's instance, device and queue,
// its loader, pipeline cache and queue lock), and several threads on one
// context. The "engine" here creates its objects itself, with the validation
// layer and its own messenger: vkisect must leave no message and no object
// behind when its context goes.
#include "scenes.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"
#include "vulkan_functions.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <mutex>
#include <thread>

namespace vkisect::test {
namespace {

// The loader's export (tests are compiled with VK_NO_PROTOTYPES).
extern "C" VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetInstanceProcAddr(VkInstance instance, const char* name);

// An engine's own loader entry point: counts the lookups vkisect makes through it.
std::atomic<int> engine_lookups{0};
VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL engine_get_instance_proc_addr(VkInstance instance, const char* name)
{
    ++engine_lookups;
    return ::vkisect::test::vkGetInstanceProcAddr(instance, name);
}

struct Engine {
    detail::VulkanFunctions vk;
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    VkPhysicalDevice physical_device = VK_NULL_HANDLE;
    uint32_t family = 0;
    VkDevice device = VK_NULL_HANDLE;
    VkQueue queue = VK_NULL_HANDLE;
    VkPipelineCache cache = VK_NULL_HANDLE;
    PFN_vkCreatePipelineCache create_cache = nullptr;
    PFN_vkDestroyPipelineCache destroy_cache = nullptr;
    std::mutex queue_mutex;
    std::mutex message_mutex;
    std::vector<std::string> messages;

    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
    {
        auto* e = static_cast<Engine*>(user);
        std::lock_guard lock(e->message_mutex);
        e->messages.push_back(data->pMessage != nullptr ? data->pMessage : "?");
        return VK_FALSE;
    }

    Engine()
    {
        vk.load_global(engine_get_instance_proc_addr);
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        VkDebugUtilsMessengerCreateInfoEXT messenger_info{};
        messenger_info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
        messenger_info.messageSeverity =
            VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                     VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
        messenger_info.pfnUserCallback = on_message;
        messenger_info.pUserData = this;
        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.apiVersion = VK_API_VERSION_1_1;
        VkInstanceCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        info.pNext = &messenger_info;
        info.pApplicationInfo = &app;
        info.enabledLayerCount = 1;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = 1;
        info.ppEnabledExtensionNames = &extension;
        VK_CHECK(vk.vkCreateInstance(&info, nullptr, &instance));
        vk.load_instance(instance);
        VK_CHECK(vk.vkCreateDebugUtilsMessengerEXT(instance, &messenger_info, nullptr, &messenger));
        uint32_t count = 1;
        VkResult enumerated = vk.vkEnumeratePhysicalDevices(instance, &count, &physical_device);
        if (enumerated < 0 || count == 0) {
            throw std::runtime_error("no Vulkan device");
        }
        float priority = 1.0f;
        VkDeviceQueueCreateInfo queue_info{};
        queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        queue_info.queueFamilyIndex = family; // family 0 computes on lavapipe and on common GPUs
        queue_info.queueCount = 1;
        queue_info.pQueuePriorities = &priority;
        VkDeviceCreateInfo device_info{};
        device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        device_info.queueCreateInfoCount = 1;
        device_info.pQueueCreateInfos = &queue_info;
        VK_CHECK(vk.vkCreateDevice(physical_device, &device_info, nullptr, &device));
        vk.load_device(device);
        vk.vkGetDeviceQueue(device, family, 0, &queue);
        create_cache = reinterpret_cast<PFN_vkCreatePipelineCache>(vk.vkGetDeviceProcAddr(device, "vkCreatePipelineCache"));
        destroy_cache =
            reinterpret_cast<PFN_vkDestroyPipelineCache>(vk.vkGetDeviceProcAddr(device, "vkDestroyPipelineCache"));
        VkPipelineCacheCreateInfo cache_info{};
        cache_info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
        VK_CHECK(create_cache(device, &cache_info, nullptr, &cache));
    }

    // Destroys everything; the validation layer reports at vkDestroyDevice
    // any object vkisect left on the device (the messenger goes last).
    void destroy()
    {
        if (instance == VK_NULL_HANDLE) {
            return;
        }
        destroy_cache(device, cache, nullptr);
        vk.vkDestroyDevice(device, nullptr);
        vk.vkDestroyDebugUtilsMessengerEXT(instance, messenger, nullptr);
        vk.vkDestroyInstance(instance, nullptr);
        instance = VK_NULL_HANDLE;
    }
    ~Engine() { destroy(); }

    BorrowedVulkan lend()
    {
        BorrowedVulkan b;
        b.instance = instance;
        b.physical_device = physical_device;
        b.device = device;
        b.queue_family_index = family;
        b.queue = queue;
        b.get_instance_proc_addr = engine_get_instance_proc_addr;
        b.pipeline_cache = cache;
        b.queue_mutex = &queue_mutex;
        return b;
    }

    std::vector<std::string> messages_so_far()
    {
        std::lock_guard lock(message_mutex);
        return messages;
    }
};

TEST(BorrowedContext, QueriesRunOnTheEnginesDeviceAndNothingIsLeftBehind)
{
    Engine engine;
    int lookups_before = engine_lookups;
    {
        Context context(engine.lend());
        EXPECT_FALSE(context.owns_device());
        EXPECT_FALSE(context.validation_enabled());
        EXPECT_GT(engine_lookups, lookups_before) << "vkisect did not load Vulkan through the engine's loader";

        std::vector<Segment2D> a = tools::uniform_segments(700, 1);
        Seg2DQuery q2 = Seg2DQuery::within(a);
        expect_same_hits(make_gpu_seg2d(context)->hits(q2), make_cpu_seg2d()->hits(q2), a, "2D on a lent device");
        tools::SegTriScene scene = tools::adversarial_segtri_scene(3, 2);
        SegTriQuery q3{scene.segments, scene.triangles, false};
        expect_same_segtri_hits(make_gpu_segtri(context)->closest(q3), make_cpu_segtri()->closest(q3),
                                scene.segments, scene.triangles, "3D on a lent device");
    }
    // The engine's objects are still alive and usable after the context is gone.
    VkFence fence = VK_NULL_HANDLE;
    VkFenceCreateInfo fence_info{};
    fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    ASSERT_EQ(engine.vk.vkCreateFence(engine.device, &fence_info, nullptr, &fence), VK_SUCCESS);
    VkSubmitInfo submit{};
    submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    EXPECT_EQ(engine.vk.vkQueueSubmit(engine.queue, 1, &submit, fence), VK_SUCCESS);
    EXPECT_EQ(engine.vk.vkWaitForFences(engine.device, 1, &fence, VK_TRUE, UINT64_MAX), VK_SUCCESS);
    engine.vk.vkDestroyFence(engine.device, fence, nullptr);
    std::vector<std::string> during = engine.messages_so_far();
    EXPECT_TRUE(during.empty()) << during.size() << " validation messages; first: " << during.front();
    engine.destroy();
    std::vector<std::string> at_destroy = engine.messages_so_far();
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
    Engine engine;
    BorrowedVulkan b = engine.lend();
    b.queue_family_index = 1000;
    try {
        Context context(b);
        FAIL() << "a queue family that does not exist was accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("queue family 1000 does not exist"), std::string::npos) << e.what();
    }
    std::vector<std::string> messages = engine.messages_so_far();
    EXPECT_TRUE(messages.empty()) << messages.front();
}

// Two threads share one context and its backends; each checks every result.
TEST(ContextThreads, TwoThreadsQueryOneContext)
{
    ContextOptions options;
    options.validation = true;
    Context context(options);
    auto gpu2d = make_gpu_seg2d(context);
    auto gpu3d = make_gpu_segtri(context);
    std::vector<Segment2D> a = tools::clustered_segments(800, 5);
    std::vector<uint32_t> want2d = make_cpu_seg2d()->count(Seg2DQuery::within(a));
    tools::SegTriScene scene = tools::adversarial_segtri_scene(3, 6);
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
