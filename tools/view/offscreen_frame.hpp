// The screenshot's target: a colour and a depth image of the requested
// size (no window, no surface, no display), rendered into by the Renderer
// like a swapchain image, and a host buffer the colour image is copied to.
#pragma once

#include "gpu_objects.hpp"
#include "renderer.hpp"

#include <cstdint>
#include <vector>

namespace vkisect::view {

class OffscreenFrame {
public:
    // Exactly representable: the PNG holds the palette's values.
    static constexpr VkFormat colour_format = VK_FORMAT_R8G8B8A8_UNORM;

    // The renderer must be made for colour_format with final layout
    // TRANSFER_SRC_OPTIMAL. Throws std::runtime_error when the size exceeds
    // the device's image or framebuffer limits.
    OffscreenFrame(const ViewerDevice& device, const Renderer& renderer, VkExtent2D extent);
    ~OffscreenFrame();
    OffscreenFrame(const OffscreenFrame&) = delete;
    OffscreenFrame& operator=(const OffscreenFrame&) = delete;

    VkFramebuffer framebuffer() const { return framebuffer_; }
    VkExtent2D extent() const { return extent_; }
    // After the render pass: the colour image's copy into the host buffer.
    void record_readback(VkCommandBuffer cb) const;
    // When those commands completed: the pixels, RGBA, rows top to bottom.
    std::vector<uint8_t> pixels() const;

private:
    VkDevice device_ = VK_NULL_HANDLE;
    VkExtent2D extent_{};
    GpuImage colour_;
    GpuImage depth_;
    GpuBuffer readback_;
    VkFramebuffer framebuffer_ = VK_NULL_HANDLE;
};

} // namespace vkisect::view
