// A storage buffer in host-visible, host-coherent memory, persistently mapped.
// Device-local memory is preferred where it is also host-visible (integrated
// GPUs, lavapipe, resizable BAR); otherwise plain host memory is used.
#pragma once

#include "context_impl.hpp"

#include <cstddef>

namespace vkisect::detail {

class GpuBuffer {
public:
    GpuBuffer() = default;
    // `bytes` is rounded up to at least 16; never 0.
    GpuBuffer(Context::Impl& context, VkDeviceSize bytes);
    ~GpuBuffer();
    GpuBuffer(GpuBuffer&& other) noexcept;
    GpuBuffer& operator=(GpuBuffer&& other) noexcept;
    GpuBuffer(const GpuBuffer&) = delete;
    GpuBuffer& operator=(const GpuBuffer&) = delete;

    VkBuffer handle() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    void* data() const { return mapped_; }
    template <class T>
    T* as() const { return static_cast<T*>(mapped_); }
    // Descriptor range [offset, offset + range).
    VkDescriptorBufferInfo range(VkDeviceSize offset, VkDeviceSize bytes) const { return {buffer_, offset, bytes}; }

private:
    void release() noexcept;
    Context::Impl* context_ = nullptr;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    void* mapped_ = nullptr;
};

} // namespace vkisect::detail
