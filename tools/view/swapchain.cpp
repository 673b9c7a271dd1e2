#include "swapchain.hpp"

#include "example_engine.hpp" // example::check

#include <algorithm>

namespace vkisect::view {

using example::check;

VkSurfaceFormatKHR Swapchain::choose_format(const ViewerDevice& device, VkSurfaceKHR surface)
{
    uint32_t n = 0;
    check(vkGetPhysicalDeviceSurfaceFormatsKHR(device.physical(), surface, &n, nullptr),
          "vkGetPhysicalDeviceSurfaceFormatsKHR");
    std::vector<VkSurfaceFormatKHR> formats(n);
    check(vkGetPhysicalDeviceSurfaceFormatsKHR(device.physical(), surface, &n, formats.data()),
          "vkGetPhysicalDeviceSurfaceFormatsKHR");
    if (formats.empty()) {
        throw std::runtime_error("the window's surface offers no format");
    }
    for (VkFormat wanted : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM}) {
        for (const VkSurfaceFormatKHR& f : formats) {
            if (f.format == wanted && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
                return f;
            }
        }
    }
    return formats.front();
}

Swapchain::Swapchain(ViewerDevice& device, VkSurfaceKHR surface, VkSurfaceFormatKHR format, const Renderer& renderer,
                     VkExtent2D window_size)
    : device_(device), surface_(surface), format_(format), renderer_(renderer)
{
    create(window_size, VK_NULL_HANDLE);
}

Swapchain::~Swapchain()
{
    destroy_images();
    vkDestroySwapchainKHR(device_.device(), swapchain_, nullptr);
}

void Swapchain::recreate(VkExtent2D window_size)
{
    destroy_images();
    VkSwapchainKHR old = swapchain_;
    swapchain_ = VK_NULL_HANDLE;
    try {
        create(window_size, old);
    } catch (...) {
        vkDestroySwapchainKHR(device_.device(), old, nullptr);
        throw;
    }
    vkDestroySwapchainKHR(device_.device(), old, nullptr);
}

void Swapchain::create(VkExtent2D window_size, VkSwapchainKHR old)
{
    VkSurfaceCapabilitiesKHR caps;
    check(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(device_.physical(), surface_, &caps),
          "vkGetPhysicalDeviceSurfaceCapabilitiesKHR");
    extent_ = caps.currentExtent;
    if (extent_.width == UINT32_MAX) { // the surface takes the swapchain's size
        extent_.width = std::clamp(window_size.width, caps.minImageExtent.width, caps.maxImageExtent.width);
        extent_.height = std::clamp(window_size.height, caps.minImageExtent.height, caps.maxImageExtent.height);
    }
    uint32_t images = caps.minImageCount + 1;
    if (caps.maxImageCount != 0) {
        images = std::min(images, caps.maxImageCount);
    }
    VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
    for (VkCompositeAlphaFlagBitsKHR a : {VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR, VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_PRE_MULTIPLIED_BIT_KHR,
                                          VK_COMPOSITE_ALPHA_POST_MULTIPLIED_BIT_KHR}) {
        if ((caps.supportedCompositeAlpha & a) != 0) {
            alpha = a;
            break;
        }
    }
    VkSwapchainCreateInfoKHR info{};
    info.sType = VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR;
    info.surface = surface_;
    info.minImageCount = images;
    info.imageFormat = format_.format;
    info.imageColorSpace = format_.colorSpace;
    info.imageExtent = extent_;
    info.imageArrayLayers = 1;
    info.imageUsage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
    info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
    info.preTransform = caps.currentTransform;
    info.compositeAlpha = alpha;
    info.presentMode = VK_PRESENT_MODE_FIFO_KHR;
    info.clipped = VK_TRUE;
    info.oldSwapchain = old;
    check(vkCreateSwapchainKHR(device_.device(), &info, nullptr, &swapchain_), "vkCreateSwapchainKHR");

    VkDevice d = device_.device();
    uint32_t n = 0;
    check(vkGetSwapchainImagesKHR(d, swapchain_, &n, nullptr), "vkGetSwapchainImagesKHR");
    std::vector<VkImage> swap_images(n);
    check(vkGetSwapchainImagesKHR(d, swapchain_, &n, swap_images.data()), "vkGetSwapchainImagesKHR");
    depth_ = GpuImage(device_, extent_, device_.depth_format(), VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                      VK_IMAGE_ASPECT_DEPTH_BIT);
    for (VkImage image : swap_images) {
        VkImageViewCreateInfo view{};
        view.sType = VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO;
        view.image = image;
        view.viewType = VK_IMAGE_VIEW_TYPE_2D;
        view.format = format_.format;
        view.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
        views_.push_back(VK_NULL_HANDLE);
        check(vkCreateImageView(d, &view, nullptr, &views_.back()), "vkCreateImageView");
        framebuffers_.push_back(renderer_.make_framebuffer(views_.back(), depth_.view(), extent_));
        VkSemaphoreCreateInfo semaphore{};
        semaphore.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
        rendered_.push_back(VK_NULL_HANDLE);
        check(vkCreateSemaphore(d, &semaphore, nullptr, &rendered_.back()), "vkCreateSemaphore");
    }
}

void Swapchain::destroy_images()
{
    VkDevice d = device_.device();
    for (VkFramebuffer f : framebuffers_) {
        vkDestroyFramebuffer(d, f, nullptr);
    }
    for (VkImageView v : views_) {
        vkDestroyImageView(d, v, nullptr);
    }
    for (VkSemaphore s : rendered_) {
        vkDestroySemaphore(d, s, nullptr);
    }
    framebuffers_.clear();
    views_.clear();
    rendered_.clear();
    depth_ = GpuImage();
}

std::optional<uint32_t> Swapchain::acquire(VkSemaphore available)
{
    uint32_t image = 0;
    VkResult r = vkAcquireNextImageKHR(device_.device(), swapchain_, UINT64_MAX, available, VK_NULL_HANDLE, &image);
    if (r == VK_ERROR_OUT_OF_DATE_KHR) {
        return std::nullopt;
    }
    if (r != VK_SUBOPTIMAL_KHR) {
        check(r, "vkAcquireNextImageKHR");
    }
    return image;
}

bool Swapchain::present(uint32_t image)
{
    VkPresentInfoKHR info{};
    info.sType = VK_STRUCTURE_TYPE_PRESENT_INFO_KHR;
    info.waitSemaphoreCount = 1;
    info.pWaitSemaphores = &rendered_[image];
    info.swapchainCount = 1;
    info.pSwapchains = &swapchain_;
    info.pImageIndices = &image;
    VkResult r = device_.present(info);
    if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) {
        return false;
    }
    check(r, "vkQueuePresentKHR");
    return true;
}

} // namespace vkisect::view
