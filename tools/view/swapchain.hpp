// The window's swapchain: its images with framebuffers of the Renderer's
// render pass (one depth image shared by all), a "rendering done" semaphore
// per image, and FIFO presentation (always supported, lavapipe under Xvfb
// included). Recreated when the window's size changes or presentation
// reports it out of date.
#pragma once

#include "gpu_objects.hpp"
#include "renderer.hpp"

#include <optional>
#include <vector>

namespace vkisect::view {

class Swapchain {
public:
    // B8G8R8A8_UNORM or R8G8B8A8_UNORM (the screenshot's colours) when the
    // surface offers one with sRGB-nonlinear colour space, else its first format.
    static VkSurfaceFormatKHR choose_format(const ViewerDevice& device, VkSurfaceKHR surface);

    // `renderer` must be made for `format` with final layout PRESENT_SRC_KHR.
    Swapchain(ViewerDevice& device, VkSurfaceKHR surface, VkSurfaceFormatKHR format, const Renderer& renderer,
              VkExtent2D window_size);
    ~Swapchain();
    Swapchain(const Swapchain&) = delete;
    Swapchain& operator=(const Swapchain&) = delete;

    // Call when no frame is in flight (after ViewerDevice::wait_idle()).
    void recreate(VkExtent2D window_size);

    VkExtent2D extent() const { return extent_; }
    // The next image, `available` signalled when it may be written;
    // nothing when the swapchain is out of date (recreate it).
    std::optional<uint32_t> acquire(VkSemaphore available);
    VkFramebuffer framebuffer(uint32_t image) const { return framebuffers_[image]; }
    VkSemaphore rendered(uint32_t image) const { return rendered_[image]; }
    // Presents `image` once rendered(image) is signalled. False when the
    // swapchain is out of date or suboptimal (recreate it).
    bool present(uint32_t image);

private:
    void create(VkExtent2D window_size, VkSwapchainKHR old);
    void destroy_images();

    ViewerDevice& device_;
    VkSurfaceKHR surface_;
    VkSurfaceFormatKHR format_;
    const Renderer& renderer_;
    VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
    VkExtent2D extent_{};
    std::vector<VkImageView> views_;
    std::vector<VkFramebuffer> framebuffers_;
    std::vector<VkSemaphore> rendered_;
    GpuImage depth_;
};

} // namespace vkisect::view
