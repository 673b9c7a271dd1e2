// Buffers and images with their own memory, destroyed with them (move-only).
#pragma once

#include "viewer_device.hpp"

#include <vulkan/vulkan.h>

namespace vkisect::view {

class GpuBuffer {
public:
    enum class Memory {
        device_local, // for the GPU's use; device-local where the device has such memory
        host_visible, // mapped, host-coherent: uploads and readbacks
    };

    GpuBuffer() = default;
    // At least 4 bytes (Vulkan has no empty buffer); `size` is what was asked.
    GpuBuffer(const ViewerDevice& device, VkDeviceSize size, VkBufferUsageFlags usage, Memory memory);
    ~GpuBuffer();
    GpuBuffer(GpuBuffer&& other) noexcept;
    GpuBuffer& operator=(GpuBuffer&& other) noexcept;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    // Host-visible buffers only.
    void* mapped() const { return mapped_; }

private:
    void release();

    VkDevice device_ = VK_NULL_HANDLE;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
};

// A 2D image in device-local memory with one view of all of it.
class GpuImage {
public:
    GpuImage() = default;
    GpuImage(const ViewerDevice& device, VkExtent2D extent, VkFormat format, VkImageUsageFlags usage,
             VkImageAspectFlags aspect);
    ~GpuImage();
    GpuImage(GpuImage&& other) noexcept;
    GpuImage& operator=(GpuImage&& other) noexcept;

    VkImage handle() const { return image_; }
    VkImageView view() const { return view_; }

private:
    void release();

    VkDevice device_ = VK_NULL_HANDLE;
    VkImage image_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkImageView view_ = VK_NULL_HANDLE;
};

} // namespace vkisect::view
