#include "vulkan_instance.hpp"

#include "example_engine.hpp" // example::check, validation_messenger_info

#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace vkisect::view {

namespace {

const char* const validation_layer = "VK_LAYER_KHRONOS_validation";

bool layer_installed(const char* name)
{
    uint32_t count = 0;
    example::check(vkEnumerateInstanceLayerProperties(&count, nullptr), "vkEnumerateInstanceLayerProperties");
    std::vector<VkLayerProperties> layers(count);
    example::check(vkEnumerateInstanceLayerProperties(&count, layers.data()), "vkEnumerateInstanceLayerProperties");
    for (const VkLayerProperties& l : layers) {
        if (std::strcmp(l.layerName, name) == 0) {
            return true;
        }
    }
    return false;
}

} // namespace

VulkanInstance::VulkanInstance(bool validation, const std::vector<const char*>& extensions)
{
    if (validation && !layer_installed(validation_layer)) {
        throw std::runtime_error(std::string(validation_layer) +
                                 " is not installed (Debian: vulkan-validationlayers); run without validation");
    }
    std::vector<const char*> wanted = extensions;
    if (validation) {
        wanted.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    }
    VkApplicationInfo app{};
    app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
    app.pApplicationName = "vkisect-view";
    app.apiVersion = VK_API_VERSION_1_1;
    VkDebugUtilsMessengerCreateInfoEXT messenger_info = example::validation_messenger_info(on_message, this);
    VkInstanceCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
    info.pNext = validation ? &messenger_info : nullptr; // also covers vkCreateInstance and vkDestroyInstance
    info.pApplicationInfo = &app;
    info.enabledLayerCount = validation ? 1 : 0;
    info.ppEnabledLayerNames = &validation_layer;
    info.enabledExtensionCount = static_cast<uint32_t>(wanted.size());
    info.ppEnabledExtensionNames = wanted.data();
    example::check(vkCreateInstance(&info, nullptr, &instance_), "vkCreateInstance");
    if (validation) {
        auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
        VkResult r = create != nullptr ? create(instance_, &messenger_info, nullptr, &messenger_)
                                       : VK_ERROR_EXTENSION_NOT_PRESENT;
        if (r != VK_SUCCESS) {
            vkDestroyInstance(instance_, nullptr);
            example::check(r, "vkCreateDebugUtilsMessengerEXT");
        }
    }
}

VulkanInstance::~VulkanInstance()
{
    if (messenger_ != VK_NULL_HANDLE) {
        auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
        destroy(instance_, messenger_, nullptr);
    }
    vkDestroyInstance(instance_, nullptr);
}

VKAPI_ATTR VkBool32 VKAPI_CALL VulkanInstance::on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                          VkDebugUtilsMessageTypeFlagsEXT,
                                                          const VkDebugUtilsMessengerCallbackDataEXT* data, void* user)
{
    auto* self = static_cast<VulkanInstance*>(user);
    ++self->messages_;
    std::fprintf(stderr, "vkisect-view: validation: %s\n", data->pMessage != nullptr ? data->pMessage : "?");
    return VK_FALSE;
}

} // namespace vkisect::view
