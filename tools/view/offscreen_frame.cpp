#include "offscreen_frame.hpp"

#include "example_engine.hpp" // example::Engine::barrier

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace vkisect::view {

namespace {

VkExtent2D checked(const ViewerDevice& device, VkExtent2D extent)
{
    const VkPhysicalDeviceLimits& l = device.properties().limits;
    uint32_t most_w = std::min(l.maxImageDimension2D, l.maxFramebufferWidth);
    uint32_t most_h = std::min(l.maxImageDimension2D, l.maxFramebufferHeight);
    if (extent.width == 0 || extent.height == 0 || extent.width > most_w || extent.height > most_h) {
        throw std::runtime_error("image size " + std::to_string(extent.width) + "x" + std::to_string(extent.height) +
                                 " is outside 1x1 to " + std::to_string(most_w) + "x" + std::to_string(most_h) +
                                 " on " + device.name());
    }
    return extent;
}

} // namespace

OffscreenFrame::OffscreenFrame(const ViewerDevice& device, const Renderer& renderer, VkExtent2D extent)
    : device_(device.device()), extent_(checked(device, extent)),
      colour_(device, extent, colour_format, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT,
              VK_IMAGE_ASPECT_COLOR_BIT),
      depth_(device, extent, device.depth_format(), VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
             VK_IMAGE_ASPECT_DEPTH_BIT),
      readback_(device, VkDeviceSize(extent.width) * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                GpuBuffer::Memory::host_visible),
      framebuffer_(renderer.make_framebuffer(colour_.view(), depth_.view(), extent))
{
}

OffscreenFrame::~OffscreenFrame() { vkDestroyFramebuffer(device_, framebuffer_, nullptr); }

void OffscreenFrame::record_readback(VkCommandBuffer cb) const
{
    // The render pass left the image in TRANSFER_SRC_OPTIMAL, its writes
    // visible to transfer reads (its outgoing dependency).
    VkBufferImageCopy copy{};
    copy.bufferOffset = 0;
    copy.bufferRowLength = 0; // tightly packed
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {extent_.width, extent_.height, 1};
    vkCmdCopyImageToBuffer(cb, colour_.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.handle(), 1, &copy);
    example::Engine::barrier(cb, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                             VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
}

std::vector<uint8_t> OffscreenFrame::pixels() const
{
    const auto* data = static_cast<const uint8_t*>(readback_.mapped());
    return std::vector<uint8_t>(data, data + readback_.size());
}

} // namespace vkisect::view
