// The Vulkan entry points vkisect uses, loaded through vkGetInstanceProcAddr
// and vkGetDeviceProcAddr (the library is compiled with VK_NO_PROTOTYPES, so
// no call bypasses this table).
#pragma once

#include <vulkan/vulkan_core.h>

namespace vkisect::detail {

#define VKISECT_GLOBAL_FUNCTIONS(X)      \
    X(vkCreateInstance)                  \
    X(vkEnumerateInstanceLayerProperties) \
    X(vkEnumerateInstanceExtensionProperties)

#define VKISECT_INSTANCE_FUNCTIONS(X)           \
    X(vkDestroyInstance)                        \
    X(vkEnumeratePhysicalDevices)               \
    X(vkGetPhysicalDeviceFeatures)              \
    X(vkGetPhysicalDeviceProperties)            \
    X(vkGetPhysicalDeviceProperties2)           \
    X(vkGetPhysicalDeviceQueueFamilyProperties) \
    X(vkGetPhysicalDeviceMemoryProperties)      \
    X(vkCreateDevice)                           \
    X(vkGetDeviceProcAddr)                      \
    X(vkCreateDebugUtilsMessengerEXT)           \
    X(vkDestroyDebugUtilsMessengerEXT)

#define VKISECT_DEVICE_FUNCTIONS(X)     \
    X(vkDestroyDevice)                  \
    X(vkGetDeviceQueue)                 \
    X(vkDeviceWaitIdle)                 \
    X(vkCreateBuffer)                   \
    X(vkDestroyBuffer)                  \
    X(vkCreateBufferView)               \
    X(vkDestroyBufferView)              \
    X(vkGetBufferMemoryRequirements)    \
    X(vkAllocateMemory)                 \
    X(vkFreeMemory)                     \
    X(vkBindBufferMemory)               \
    X(vkMapMemory)                      \
    X(vkUnmapMemory)                    \
    X(vkCreateShaderModule)             \
    X(vkDestroyShaderModule)            \
    X(vkCreateDescriptorSetLayout)      \
    X(vkDestroyDescriptorSetLayout)     \
    X(vkCreatePipelineLayout)           \
    X(vkDestroyPipelineLayout)          \
    X(vkCreateComputePipelines)         \
    X(vkCreatePipelineCache)            \
    X(vkDestroyPipelineCache)           \
    X(vkGetPipelineCacheData)           \
    X(vkDestroyPipeline)                \
    X(vkCreateDescriptorPool)           \
    X(vkDestroyDescriptorPool)          \
    X(vkAllocateDescriptorSets)         \
    X(vkResetDescriptorPool)            \
    X(vkUpdateDescriptorSets)           \
    X(vkCreateCommandPool)              \
    X(vkDestroyCommandPool)             \
    X(vkAllocateCommandBuffers)         \
    X(vkBeginCommandBuffer)             \
    X(vkEndCommandBuffer)               \
    X(vkResetCommandBuffer)             \
    X(vkCmdBindPipeline)                \
    X(vkCmdBindDescriptorSets)          \
    X(vkCmdPushConstants)               \
    X(vkCmdDispatch)                    \
    X(vkCmdPipelineBarrier)             \
    X(vkCmdFillBuffer)                  \
    X(vkQueueSubmit)                    \
    X(vkCreateFence)                    \
    X(vkDestroyFence)                   \
    X(vkWaitForFences)                  \
    X(vkResetFences)                    \
    X(vkCreateQueryPool)                \
    X(vkDestroyQueryPool)               \
    X(vkCmdResetQueryPool)              \
    X(vkCmdWriteTimestamp)              \
    X(vkGetQueryPoolResults)

struct VulkanFunctions {
    PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
#define VKISECT_DECLARE(name) PFN_##name name = nullptr;
    VKISECT_GLOBAL_FUNCTIONS(VKISECT_DECLARE)
    VKISECT_INSTANCE_FUNCTIONS(VKISECT_DECLARE)
    VKISECT_DEVICE_FUNCTIONS(VKISECT_DECLARE)
#undef VKISECT_DECLARE

    // `get_instance_proc_addr` (null: the loader's), then the global functions.
    void load_global(PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr);
    // Instance functions; vkCreateDebugUtilsMessengerEXT may stay null.
    // `get_device_proc_addr`, if given, replaces the instance's.
    void load_instance(VkInstance instance, PFN_vkGetDeviceProcAddr get_device_proc_addr = nullptr);
    // Device functions; throws Error if one is missing.
    void load_device(VkDevice device);
};

// Throws Error naming the call and the source line when `result` is an
// error: code out_of_memory for VK_ERROR_OUT_OF_HOST_MEMORY and
// VK_ERROR_OUT_OF_DEVICE_MEMORY, device_lost for VK_ERROR_DEVICE_LOST,
// vulkan_call_failed otherwise. Active in every build type. Calls on a
// context's device go through Context::Impl::check (VK_CHECK_ON), which also
// marks the context lost.
void check(VkResult result, const char* call, const char* file, int line);

} // namespace vkisect::detail

#define VK_CHECK(call) ::vkisect::detail::check((call), #call, __FILE__, __LINE__)
