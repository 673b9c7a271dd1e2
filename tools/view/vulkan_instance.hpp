// The viewer's Vulkan instance: Vulkan 1.1, the window system's surface
// extensions when it shows a window (none for a screenshot), and with
// validation VK_LAYER_KHRONOS_validation and a messenger that prints every
// warning and error to stderr and counts them.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstddef>
#include <vector>

namespace vkisect::view {

class VulkanInstance {
public:
    // Throws std::runtime_error when the instance cannot be created or the
    // validation layer is not installed.
    VulkanInstance(bool validation, const std::vector<const char*>& extensions);
    ~VulkanInstance();
    VulkanInstance(const VulkanInstance&) = delete;
    VulkanInstance& operator=(const VulkanInstance&) = delete;

    VkInstance handle() const { return instance_; }
    bool validation() const { return messenger_ != VK_NULL_HANDLE; }
    // Warnings and errors the validation layer reported so far.
    size_t validation_messages() const { return messages_; }

private:
    static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                     VkDebugUtilsMessageTypeFlagsEXT,
                                                     const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

    VkInstance instance_ = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
    std::atomic<size_t> messages_{0};
};

} // namespace vkisect::view
