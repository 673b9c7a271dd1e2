#include "viewer_device.hpp"

#include "example_engine.hpp" // example::check, begin_one_time_commands

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace vkisect::view {

using example::check;

namespace {

bool contains_ignoring_case(std::string text, std::string part)
{
    auto lower = [](std::string s) {
        std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        return s;
    };
    return lower(std::move(text)).find(lower(std::move(part))) != std::string::npos;
}

// The first queue family of `d` with graphics, compute and (with a surface)
// presentation; why there is none otherwise.
std::optional<uint32_t> usable_family(VkPhysicalDevice d, VkSurfaceKHR surface, std::string& why_not)
{
    uint32_t n = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
    std::vector<VkQueueFamilyProperties> families(n);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &n, families.data());
    bool draws = false;
    for (uint32_t f = 0; f < n; ++f) {
        const VkQueueFlags both = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
        if ((families[f].queueFlags & both) != both) {
            continue;
        }
        draws = true;
        VkBool32 presents = VK_TRUE;
        if (surface != VK_NULL_HANDLE) {
            check(vkGetPhysicalDeviceSurfaceSupportKHR(d, f, surface, &presents), "vkGetPhysicalDeviceSurfaceSupportKHR");
        }
        if (presents == VK_TRUE) {
            return f;
        }
    }
    why_not = draws ? "cannot present to the window" : "no queue family with graphics and compute";
    return std::nullopt;
}

} // namespace

ViewerDevice::ViewerDevice(const VulkanInstance& instance, VkSurfaceKHR surface,
                           const std::optional<std::string>& device_name)
    : instance_(instance.handle())
{
    std::optional<std::string> name = device_name;
    if (!name) {
        if (const char* env = std::getenv("VKISECT_DEVICE"); env != nullptr && *env != '\0') {
            name = env;
        }
    }
    uint32_t count = 0;
    check(vkEnumeratePhysicalDevices(instance_, &count, nullptr), "vkEnumeratePhysicalDevices");
    std::vector<VkPhysicalDevice> devices(count);
    check(vkEnumeratePhysicalDevices(instance_, &count, devices.data()), "vkEnumeratePhysicalDevices");
    std::string rejected;
    int best_rank = 99;
    for (VkPhysicalDevice d : devices) {
        VkPhysicalDeviceProperties p;
        vkGetPhysicalDeviceProperties(d, &p);
        VkPhysicalDeviceFeatures features;
        vkGetPhysicalDeviceFeatures(d, &features);
        std::string why_not;
        std::optional<uint32_t> family;
        if (name && !contains_ignoring_case(p.deviceName, *name)) {
            why_not = "name does not contain '" + *name + "'";
        } else if (p.apiVersion < VK_API_VERSION_1_1) {
            why_not = "Vulkan 1.0 only";
        } else if (features.largePoints != VK_TRUE) {
            why_not = "no largePoints feature";
        } else {
            family = usable_family(d, surface, why_not);
        }
        if (!family) {
            rejected += std::string(rejected.empty() ? "" : "; ") + p.deviceName + ": " + why_not;
            continue;
        }
        if (vkisect::device_type_preference(p.deviceType) < best_rank) {
            best_rank = vkisect::device_type_preference(p.deviceType);
            physical_ = d;
            properties_ = p;
            family_ = *family;
        }
    }
    if (physical_ == VK_NULL_HANDLE) {
        throw std::runtime_error("no Vulkan device can draw and compute" +
                                 std::string(surface != VK_NULL_HANDLE ? " and present to the window" : "") +
                                 (rejected.empty() ? std::string(" (no device found)") : " (" + rejected + ")"));
    }
    vkGetPhysicalDeviceMemoryProperties(physical_, &memory_);
    for (VkFormat f : {VK_FORMAT_D32_SFLOAT, VK_FORMAT_X8_D24_UNORM_PACK32, VK_FORMAT_D16_UNORM}) {
        VkFormatProperties fp;
        vkGetPhysicalDeviceFormatProperties(physical_, f, &fp);
        if ((fp.optimalTilingFeatures & VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT) != 0) {
            depth_format_ = f;
            break;
        }
    }
    if (depth_format_ == VK_FORMAT_UNDEFINED) {
        throw std::runtime_error(std::string(properties_.deviceName) + " has no depth attachment format");
    }

    float priority = 1.0f;
    VkDeviceQueueCreateInfo queue_info{};
    queue_info.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
    queue_info.queueFamilyIndex = family_;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(physical_, &supported);
    VkPhysicalDeviceFeatures enabled{};
    enabled.largePoints = VK_TRUE;
    enabled.shaderFloat64 = supported.shaderFloat64; // vkisect's exact 2D precision
    float64_ = enabled.shaderFloat64 == VK_TRUE;
    const char* swapchain_extension = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
    VkDeviceCreateInfo device_info{};
    device_info.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    device_info.enabledExtensionCount = surface != VK_NULL_HANDLE ? 1 : 0;
    device_info.ppEnabledExtensionNames = &swapchain_extension;
    device_info.pEnabledFeatures = &enabled;
    check(vkCreateDevice(physical_, &device_info, nullptr, &device_), "vkCreateDevice");
    vkGetDeviceQueue(device_, family_, 0, &queue_);
    VkCommandPoolCreateInfo pool_info{};
    pool_info.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
    pool_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pool_info.queueFamilyIndex = family_;
    check(vkCreateCommandPool(device_, &pool_info, nullptr, &pool_), "vkCreateCommandPool");
    VkPipelineCacheCreateInfo cache_info{};
    cache_info.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
    check(vkCreatePipelineCache(device_, &cache_info, nullptr, &cache_), "vkCreatePipelineCache");
}

ViewerDevice::~ViewerDevice()
{
    vkDestroyPipelineCache(device_, cache_, nullptr);
    vkDestroyCommandPool(device_, pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
}

vkisect::BorrowedVulkan ViewerDevice::lend()
{
    vkisect::BorrowedVulkan b;
    b.instance = instance_;
    b.physical_device = physical_;
    b.device = device_;
    b.queue_family_index = family_;
    b.queue = queue_;
    b.get_instance_proc_addr = vkGetInstanceProcAddr;
    b.pipeline_cache = cache_;
    b.queue_mutex = &queue_mutex_;
    b.shader_float64_enabled = float64_;
    return b;
}

uint32_t ViewerDevice::memory_type(uint32_t type_bits, VkMemoryPropertyFlags wanted) const
{
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        if ((type_bits & (1u << i)) != 0 && (memory_.memoryTypes[i].propertyFlags & wanted) == wanted) {
            return i;
        }
    }
    throw std::runtime_error("no Vulkan memory type with properties " + std::to_string(wanted) +
                             " for a resource of memory type bits " + std::to_string(type_bits));
}

uint32_t ViewerDevice::device_local_type(uint32_t type_bits) const
{
    for (uint32_t i = 0; i < memory_.memoryTypeCount; ++i) {
        if ((type_bits & (1u << i)) != 0 &&
            (memory_.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) != 0) {
            return i;
        }
    }
    return memory_type(type_bits, 0);
}

VkCommandBuffer ViewerDevice::begin_commands()
{
    return example::begin_one_time_commands(device_, pool_);
}

void ViewerDevice::submit_and_wait(VkCommandBuffer cb)
{
    check(vkEndCommandBuffer(cb), "vkEndCommandBuffer");
    VkFenceCreateInfo fence_info{};
    fence_info.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
    VkFence fence = VK_NULL_HANDLE;
    check(vkCreateFence(device_, &fence_info, nullptr, &fence), "vkCreateFence");
    VkSubmitInfo info{};
    info.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
    info.commandBufferCount = 1;
    info.pCommandBuffers = &cb;
    VkResult waited = VK_SUCCESS;
    try {
        submit(info, fence);
        waited = vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
    } catch (...) {
        vkDestroyFence(device_, fence, nullptr);
        vkFreeCommandBuffers(device_, pool_, 1, &cb);
        throw;
    }
    vkDestroyFence(device_, fence, nullptr);
    vkFreeCommandBuffers(device_, pool_, 1, &cb);
    check(waited, "vkWaitForFences");
}

void ViewerDevice::submit(const VkSubmitInfo& info, VkFence fence)
{
    std::lock_guard lock(queue_mutex_);
    check(vkQueueSubmit(queue_, 1, &info, fence), "vkQueueSubmit");
}

VkResult ViewerDevice::present(const VkPresentInfoKHR& info)
{
    std::lock_guard lock(queue_mutex_);
    return vkQueuePresentKHR(queue_, &info);
}

void ViewerDevice::wait_idle()
{
    std::lock_guard lock(queue_mutex_);
    check(vkQueueWaitIdle(queue_), "vkQueueWaitIdle");
}

} // namespace vkisect::view
