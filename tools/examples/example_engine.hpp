// A minimal engine of the kind vkisect embeds in: its own Vulkan instance
// (with the validation layer and its own messenger when asked), device,
// queue, command pool, pipeline cache, queue lock and buffers, lent to
// vkisect through vkisect::BorrowedVulkan. Used by tools/examples/engine.cpp
// and by tests/test_context.cpp. Calls Vulkan through the loader's
// prototypes, as an engine linking the loader does.
#pragma once

#include <vkisect/vkisect.hpp>

#include <vulkan/vulkan.h>

#include <cstdio>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace example {

inline void check(VkResult result, const char* what)
{
    if (result != VK_SUCCESS) {
        throw std::runtime_error(std::string(what) + " failed: VkResult " + std::to_string(result));
    }
}

// A primary command buffer from `pool`, begun for one submit.
inline VkCommandBuffer begin_one_time_commands(VkDevice device, VkCommandPool pool)
{
    VkCommandBufferAllocateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
    info.commandPool = pool;
    info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    info.commandBufferCount = 1;
    VkCommandBuffer cb = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(device, &info, &cb), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vkBeginCommandBuffer(cb, &begin), "vkBeginCommandBuffer");
    return cb;
}

// A debug messenger for the validation layer's warnings and errors, sent to
// `callback` with `user`.
inline VkDebugUtilsMessengerCreateInfoEXT validation_messenger_info(PFN_vkDebugUtilsMessengerCallbackEXT callback,
                                                                    void* user)
{
    VkDebugUtilsMessengerCreateInfoEXT info{};
    info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT;
    info.pfnUserCallback = callback;
    info.pUserData = user;
    return info;
}

// A buffer with its own memory of the wanted properties.
struct Buffer {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    VkDeviceSize size = 0;
    void* mapped = nullptr;
};

class Engine {
public:
    // With `validation`, the instance enables VK_LAYER_KHRONOS_validation and
    // the engine's own messenger collects its messages (messages()).
    explicit Engine(bool validation) : validation_(validation)
    {
        VkApplicationInfo app{};
        app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
        app.pApplicationName = "vkisect example engine";
        app.apiVersion = VK_API_VERSION_1_1;
        const char* layer = "VK_LAYER_KHRONOS_validation";
        const char* extension = VK_EXT_DEBUG_UTILS_EXTENSION_NAME;
        VkDebugUtilsMessengerCreateInfoEXT messenger_info = validation_messenger_info(on_message, this);
        VkInstanceCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
        info.pNext = validation_ ? &messenger_info : nullptr;
        info.pApplicationInfo = &app;
        info.enabledLayerCount = validation_ ? 1 : 0;
        info.ppEnabledLayerNames = &layer;
        info.enabledExtensionCount = validation_ ? 1 : 0;
        info.ppEnabledExtensionNames = &extension;
        check(vkCreateInstance(&info, nullptr, &instance_), "vkCreateInstance");
        if (validation_) {
            auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
            check(create(instance_, &messenger_info, nullptr, &messenger_), "vkCreateDebugUtilsMessengerEXT");
        }

        uint32_t count = 0;
        check(vkEnumeratePhysicalDevices(instance_, &count, nullptr), "vkEnumeratePhysicalDevices");
        std::vector<VkPhysicalDevice> devices(count);
        check(vkEnumeratePhysicalDevices(instance_, &count, devices.data()), "vkEnumeratePhysicalDevices");
        for (VkPhysicalDevice d : devices) {
            uint32_t n = 0;
            vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
            std::vector<VkQueueFamilyProperties> families(n);
            vkGetPhysicalDeviceQueueFamilyProperties(d, &n, families.data());
            for (uint32_t f = 0; f < n && physical_ == VK_NULL_HANDLE; ++f) {
                if ((families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) != 0) {
                    physical_ = d;
                    family_ = f;
                }
            }
        }
        if (physical_ == VK_NULL_HANDLE) {
            throw std::runtime_error("no Vulkan device with a compute queue");
        }
        vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
        float priority = 1.0f;
        VkDeviceQueueCreateInfo queue_info{};
        queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
        queue_info.queueFamilyIndex = family_;
        queue_info.queueCount = 1;
        queue_info.pQueuePriorities = &priority;
        // shaderFloat64 where the device has it: vkisect's exact 2D precision needs it.
        VkPhysicalDeviceFeatures supported{};
        vkGetPhysicalDeviceFeatures(physical_, &supported);
        VkPhysicalDeviceFeatures enabled{};
        enabled.shaderFloat64 = supported.shaderFloat64;
        float64_ = enabled.shaderFloat64 == VK_TRUE;
        VkDeviceCreateInfo device_info{};
        device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
        device_info.queueCreateInfoCount = 1;
        device_info.pQueueCreateInfos = &queue_info;
        device_info.pEnabledFeatures = &enabled;
        check(vkCreateDevice(physical_, &device_info, nullptr, &device_), "vkCreateDevice");
        vkGetDeviceQueue(device_, family_, 0, &queue_);
        VkCommandPoolCreateInfo pool_info{};
        pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
        pool_info.queueFamilyIndex = family_;
        check(vkCreateCommandPool(device_, &pool_info, nullptr, &pool_), "vkCreateCommandPool");
        VkPipelineCacheCreateInfo cache_info{};
        cache_info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
        check(vkCreatePipelineCache(device_, &cache_info, nullptr, &cache_), "vkCreatePipelineCache");
    }

    ~Engine() { destroy(); }
    Engine(const Engine&) = delete;
    Engine& operator=(const Engine&) = delete;

    // Destroys everything; the validation layer reports at vkDestroyDevice
    // any object left on the device (the messenger goes last).
    void destroy()
    {
        if (instance_ == VK_NULL_HANDLE) {
            return;
        }
        for (Buffer& b : buffers_) {
            vkDestroyBuffer(device_, b.buffer, nullptr);
            vkFreeMemory(device_, b.memory, nullptr);
        }
        buffers_.clear();
        vkDestroyPipelineCache(device_, cache_, nullptr);
        vkDestroyCommandPool(device_, pool_, nullptr);
        vkDestroyDevice(device_, nullptr);
        if (messenger_ != VK_NULL_HANDLE) {
            auto destroy_messenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
                vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
            destroy_messenger(instance_, messenger_, nullptr);
        }
        vkDestroyInstance(instance_, nullptr);
        instance_ = VK_NULL_HANDLE;
    }

    // Every validation message so far (empty without validation).
    std::vector<std::string> messages() const
    {
        std::lock_guard lock(message_mutex_);
        return messages_;
    }

    // What vkisect needs to run on this engine's device. `loader`: how vkisect
    // reaches Vulkan (an engine using volk passes vkGetInstanceProcAddr as volk
    // loaded it).
    vkisect::BorrowedVulkan lend(PFN_vkGetInstanceProcAddr loader = vkGetInstanceProcAddr)
    {
        vkisect::BorrowedVulkan b;
        b.instance = instance_;
        b.physical_device = physical_;
        b.device = device_;
        b.queue_family_index = family_;
        b.queue = queue_;
        b.get_instance_proc_addr = loader;
        b.pipeline_cache = cache_;      // vkisect's pipelines join the engine's cache
        b.queue_mutex = &queue_mutex_;  // the engine's submits from other threads take it too
        b.shader_float64_enabled = float64_;
        return b;
    }

    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }

    // A buffer in device-local memory (host-visible: staging and readback).
    Buffer& buffer(VkDeviceSize size, VkBufferUsageFlags usage, bool host_visible)
    {
        Buffer b;
        b.size = size;
        VkBufferCreateInfo info{};
        info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
        info.size = size;
        info.usage = usage;
        info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        check(vkCreateBuffer(device_, &info, nullptr, &b.buffer), "vkCreateBuffer");
        VkMemoryRequirements req;
        vkGetBufferMemoryRequirements(device_, b.buffer, &req);
        VkMemoryPropertyFlags wanted = host_visible
                                           ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                                           : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
        uint32_t type = UINT32_MAX;
        for (uint32_t i = 0; i < memory_.memoryTypeCount && type == UINT32_MAX; ++i) {
            if ((req.memoryTypeBits & (1u << i)) != 0 && (memory_.memoryTypes[i].propertyFlags & wanted) == wanted) {
                type = i;
            }
        }
        if (type == UINT32_MAX) {
            throw std::runtime_error("no memory type for a buffer");
        }
        VkMemoryAllocateInfo alloc{};
        alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        alloc.allocationSize = req.size;
        alloc.memoryTypeIndex = type;
        check(vkAllocateMemory(device_, &alloc, nullptr, &b.memory), "vkAllocateMemory");
        check(vkBindBufferMemory(device_, b.buffer, b.memory, 0), "vkBindBufferMemory");
        if (host_visible) {
            check(vkMapMemory(device_, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
        }
        buffers_.push_back(b);
        return buffers_.back();
    }

    VkCommandBuffer begin() { return begin_one_time_commands(device_, pool_); }

    void submit_and_wait(VkCommandBuffer cb)
    {
        check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
        VkFenceCreateInfo fence_info{};
        fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        VkFence fence = VK_NULL_HANDLE;
        check(vkCreateFence(device_, &fence_info, nullptr, &fence), "vkCreateFence");
        VkSubmitInfo submit{};
        submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
        submit.commandBufferCount = 1;
        submit.pCommandBuffers = &cb;
        {
            std::lock_guard lock(queue_mutex_);
            check(vkQueueSubmit(queue_, 1, &submit, fence), "vkQueueSubmit");
        }
        check(vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
        vkDestroyFence(device_, fence, nullptr);
        vkFreeCommandBuffers(device_, pool_, 1, &cb);
    }

    static void barrier(VkCommandBuffer cb, VkPipelineStageFlags src_stage, VkAccessFlags src_access,
                        VkPipelineStageFlags dst_stage, VkAccessFlags dst_access)
    {
        VkMemoryBarrier b{};
        b.sType = VK_STRUCTURE_TYPE_MEMORY_BARRIER;
        b.srcAccessMask = src_access;
        b.dstAccessMask = dst_access;
        vkCmdPipelineBarrier(cb, src_stage, dst_stage, 0, 1, &b, 0, nullptr, 0, nullptr);
    }

private:
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
    {
        auto* e = static_cast<Engine*>(user);
        std::lock_guard lock(e->message_mutex_);
        e->messages_.emplace_back(data->pMessage != nullptr ? data->pMessage : "?");
        std::fprintf(stderr, "engine: validation: %s\n", e->messages_.back().c_str());
        return VK_FALSE;
    }

    bool validation_ = false;
    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkPhysicalDeviceMemoryProperties memory_{};
    uint32_t family_ = 0;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkPipelineCache cache_ = VK_NULL_HANDLE;
    std::mutex queue_mutex_;
    bool float64_ = false; // shaderFloat64 enabled on device_
    mutable std::mutex message_mutex_;
    std::vector<std::string> messages_;
    std::deque<Buffer> buffers_; // stable references
};

} // namespace example
