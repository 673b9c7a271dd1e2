#include "gpu_buffer.hpp"
#include "huge_pages.hpp"

#include <vkisect/error.hpp>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

namespace vkisect::detail {
namespace {

uint32_t find_memory_type(const VkPhysicalDeviceMemoryProperties& props, uint32_t allowed, VkDeviceSize bytes)
{
    const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    const VkMemoryPropertyFlags preferred[] = {host | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, host};
    for (VkMemoryPropertyFlags wanted : preferred) {
        for (uint32_t i = 0; i < props.memoryTypeCount; ++i) {
            const VkMemoryType& type = props.memoryTypes[i];
            if ((allowed & (1u << i)) != 0 && (type.propertyFlags & wanted) == wanted &&
                props.memoryHeaps[type.heapIndex].size >= bytes) {
                return i;
            }
        }
    }
    throw Error(ErrorCode::out_of_memory,
                "no host-visible, host-coherent memory type can hold a buffer of " + std::to_string(bytes) + " bytes");
}

} // namespace

GpuBuffer::GpuBuffer(Context::Impl& context, VkDeviceSize bytes) : context_(&context)
{
    context.throw_if_lost();
    size_ = std::max<VkDeviceSize>(16, (bytes + 15) / 16 * 16);
    auto& vk = context.vk;
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.size = size_;
    // Uniform texel buffer too: kernels may read it as one (PairKernel::texel_bindings).
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT |
                 VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
    info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
    // Each handle is stored once its call succeeded: a failed call's outputs
    // are undefined, and release() frees what is stored.
    try {
        VkBuffer buffer = VK_NULL_HANDLE;
        VK_CHECK_ON(context, vk.vkCreateBuffer(context.device, &info, context.allocator, &buffer));
        buffer_ = buffer;
        VkMemoryRequirements req{};
        vk.vkGetBufferMemoryRequirements(context.device, buffer_, &req);
        // A CPU device's (lavapipe's) memory is ordinary host memory, mapped
        // where its allocator put it. A large buffer is placed at the first
        // huge-page boundary of an allocation one huge page larger, so that
        // all of it can be backed by huge pages (huge_pages.hpp): a huge
        // page's first touch costs about 15 times a 4 KiB page's, for 512
        // times the memory, and each unaligned end took up to 512 faults of
        // 4 KiB pages (BENCHMARKS.md, "Huge pages from end to end").
        const bool place_on_huge_pages =
            context.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU && req.size >= huge_placement_min_bytes;
        VkMemoryAllocateInfo alloc{};
        alloc.sType = VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO;
        alloc.allocationSize = place_on_huge_pages ? whole_huge_pages(req.size) + huge_page_bytes : req.size;
        alloc.memoryTypeIndex = find_memory_type(context.memory_properties, req.memoryTypeBits, alloc.allocationSize);
        VkDeviceMemory memory = VK_NULL_HANDLE;
        VK_CHECK_ON(context, vk.vkAllocateMemory(context.device, &alloc, context.allocator, &memory));
        memory_ = memory;
        void* mapped = nullptr;
        VK_CHECK_ON(context, vk.vkMapMemory(context.device, memory_, 0, VK_WHOLE_SIZE, 0, &mapped));
        mapped_ = mapped; // release() unmaps it from here on
        VkDeviceSize offset = 0;
        if (place_on_huge_pages) {
            const auto at = reinterpret_cast<uintptr_t>(mapped);
            offset = whole_huge_pages(at) - at;
            if (offset % req.alignment != 0) {
                offset = 0; // the device's alignment rules the boundary out: the plain placement
            }
        }
        VK_CHECK_ON(context, vk.vkBindBufferMemory(context.device, buffer_, memory_, offset));
        mapped_ = static_cast<char*>(mapped) + offset;
        if (context.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU) {
            advise_huge_pages(mapped_, place_on_huge_pages ? whole_huge_pages(req.size) : req.size);
        }
    } catch (...) {
        release();
        throw;
    }
}

GpuBuffer::~GpuBuffer() { release(); }

GpuBuffer::GpuBuffer(GpuBuffer&& other) noexcept
    : context_(std::exchange(other.context_, nullptr)), buffer_(std::exchange(other.buffer_, VK_NULL_HANDLE)),
      memory_(std::exchange(other.memory_, VK_NULL_HANDLE)), size_(std::exchange(other.size_, 0)),
      mapped_(std::exchange(other.mapped_, nullptr))
{
}

GpuBuffer& GpuBuffer::operator=(GpuBuffer&& other) noexcept
{
    if (this != &other) {
        release();
        context_ = std::exchange(other.context_, nullptr);
        buffer_ = std::exchange(other.buffer_, VK_NULL_HANDLE);
        memory_ = std::exchange(other.memory_, VK_NULL_HANDLE);
        size_ = std::exchange(other.size_, 0);
        mapped_ = std::exchange(other.mapped_, nullptr);
    }
    return *this;
}

void GpuBuffer::release() noexcept
{
    if (context_ == nullptr) {
        return;
    }
    auto& vk = context_->vk;
    if (mapped_ != nullptr) {
        vk.vkUnmapMemory(context_->device, memory_);
    }
    if (buffer_ != VK_NULL_HANDLE) {
        vk.vkDestroyBuffer(context_->device, buffer_, context_->allocator);
    }
    if (memory_ != VK_NULL_HANDLE) {
        vk.vkFreeMemory(context_->device, memory_, context_->allocator);
    }
    context_ = nullptr;
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
    size_ = 0;
}

} // namespace vkisect::detail
