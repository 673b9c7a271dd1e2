#include "vulkan_functions.hpp"

#include <vkisect/error.hpp>

#include <string>

// The loader's export; the only prototype vkisect declares itself.
extern "C" VKAPI_ATTR PFN_vkVoidFunction VKAPI_CALL vkGetInstanceProcAddr(VkInstance instance, const char* name);

namespace vkisect::detail {

void VulkanFunctions::load_global(PFN_vkGetInstanceProcAddr get_instance_proc_addr)
{
    vkGetInstanceProcAddr = get_instance_proc_addr != nullptr ? get_instance_proc_addr : ::vkGetInstanceProcAddr;
#define VKISECT_LOAD(name) name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(VK_NULL_HANDLE, #name));
    VKISECT_GLOBAL_FUNCTIONS(VKISECT_LOAD)
#undef VKISECT_LOAD
    if (vkCreateInstance == nullptr) {
        throw Error(ErrorCode::vulkan_call_failed, "the Vulkan loader does not provide vkCreateInstance",
                    VK_ERROR_INITIALIZATION_FAILED, "vkGetInstanceProcAddr");
    }
}

void VulkanFunctions::load_instance(VkInstance instance, PFN_vkGetDeviceProcAddr get_device_proc_addr)
{
#define VKISECT_LOAD(name) name = reinterpret_cast<PFN_##name>(vkGetInstanceProcAddr(instance, #name));
    VKISECT_INSTANCE_FUNCTIONS(VKISECT_LOAD)
#undef VKISECT_LOAD
    if (get_device_proc_addr != nullptr) {
        vkGetDeviceProcAddr = get_device_proc_addr;
    }
    if (vkGetDeviceProcAddr == nullptr || vkGetPhysicalDeviceProperties == nullptr) {
        throw Error(ErrorCode::vulkan_call_failed, "vkGetInstanceProcAddr does not provide the instance functions",
                    VK_ERROR_INITIALIZATION_FAILED, "vkGetInstanceProcAddr");
    }
}

void VulkanFunctions::load_device(VkDevice device)
{
#define VKISECT_LOAD(name)                                                                              \
    name = reinterpret_cast<PFN_##name>(vkGetDeviceProcAddr(device, #name));                            \
    if (name == nullptr) {                                                                              \
        throw Error(ErrorCode::vulkan_call_failed, "the device does not provide " #name,               \
                    VK_ERROR_INITIALIZATION_FAILED, "vkGetDeviceProcAddr");                             \
    }
    VKISECT_DEVICE_FUNCTIONS(VKISECT_LOAD)
#undef VKISECT_LOAD
}

void check(VkResult result, const char* call, const char* file, int line)
{
    if (result >= 0) {
        return;
    }
    std::string where = std::string(call) + " at " + file + ":" + std::to_string(line);
    if (result == VK_ERROR_DEVICE_LOST) {
        throw Error(ErrorCode::device_lost, "the Vulkan device was lost", result, std::move(where));
    }
    ErrorCode code = (result == VK_ERROR_OUT_OF_HOST_MEMORY || result == VK_ERROR_OUT_OF_DEVICE_MEMORY)
                         ? ErrorCode::out_of_memory
                         : ErrorCode::vulkan_call_failed;
    throw Error(code, "Vulkan call failed", result, std::move(where));
}

} // namespace vkisect::detail
