// The viewer's Vulkan device, the one vkisect computes on and the viewer
// draws with: a queue family with graphics and compute (and presentation to
// the window's surface, when there is one), the largePoints feature (hit
// markers are point sprites), VK_KHR_swapchain with a surface. lend() gives
// vkisect the instance, device and queue, as tools/examples/example_engine.hpp
// does; vkisect creates only its own objects on them.
#pragma once

#include "vulkan_instance.hpp"

#include <vkisect/context.hpp>

#include <vulkan/vulkan.h>

#include <mutex>
#include <optional>
#include <string>

namespace vkisect::view {

class ViewerDevice {
public:
    // Picks the first discrete GPU, then integrated, virtual, other and CPU
    // devices (lavapipe), among those that can draw and compute (and present
    // to `surface`, unless null); `device_name` (a case-insensitive
    // substring; default: $VKISECT_DEVICE) narrows the choice. Throws
    // std::runtime_error naming what no device offers.
    ViewerDevice(const VulkanInstance& instance, VkSurfaceKHR surface, const std::optional<std::string>& device_name);
    ~ViewerDevice();
    ViewerDevice(const ViewerDevice&) = delete;
    ViewerDevice& operator=(const ViewerDevice&) = delete;

    vkisect::BorrowedVulkan lend();

    VkInstance instance() const { return instance_; }
    VkPhysicalDevice physical() const { return physical_; }
    VkDevice device() const { return device_; }
    VkQueue queue() const { return queue_; }
    uint32_t queue_family() const { return family_; }
    VkCommandPool command_pool() const { return pool_; }
    const VkPhysicalDeviceProperties& properties() const { return properties_; }
    std::string name() const { return properties_.deviceName; }
    // D32_SFLOAT, X8_D24 or D16, whichever comes first as an optimal-tiling depth attachment.
    VkFormat depth_format() const { return depth_format_; }

    // A memory type allowed by `type_bits` with all of `wanted`; throws if none.
    uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags wanted) const;
    // Device-local when there is such a type, any allowed type otherwise.
    uint32_t device_local_type(uint32_t type_bits) const;

    // A primary command buffer from the pool, begun for one submit.
    VkCommandBuffer begin_commands();
    // Ends, submits and waits for `cb`, then frees it.
    void submit_and_wait(VkCommandBuffer cb);
    // vkQueueSubmit under the queue lock vkisect also takes.
    void submit(const VkSubmitInfo& submit, VkFence fence);
    // vkQueuePresentKHR under the same lock; returns its result.
    VkResult present(const VkPresentInfoKHR& info);
    // Waits until the queue has finished everything submitted.
    void wait_idle();

private:
    VkInstance instance_ = VK_NULL_HANDLE;
    VkPhysicalDevice physical_ = VK_NULL_HANDLE;
    VkPhysicalDeviceProperties properties_{};
    VkPhysicalDeviceMemoryProperties memory_{};
    uint32_t family_ = 0;
    VkDevice device_ = VK_NULL_HANDLE;
    VkQueue queue_ = VK_NULL_HANDLE;
    VkCommandPool pool_ = VK_NULL_HANDLE;
    VkPipelineCache cache_ = VK_NULL_HANDLE;
    VkFormat depth_format_ = VK_FORMAT_UNDEFINED;
    std::mutex queue_mutex_;
    bool float64_ = false; // shaderFloat64 enabled on device_
};

} // namespace vkisect::view
