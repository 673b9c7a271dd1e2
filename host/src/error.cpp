#include <vkisect/error.hpp>

#include <string>

namespace vkisect {

std::string_view to_string(ErrorCode code)
{
    switch (code) {
    case ErrorCode::vulkan_call_failed: return "vulkan_call_failed";
    case ErrorCode::no_suitable_device: return "no_suitable_device";
    case ErrorCode::device_not_found: return "device_not_found";
    case ErrorCode::layer_missing: return "layer_missing";
    case ErrorCode::validation_message: return "validation_message";
    case ErrorCode::invalid_input: return "invalid_input";
    case ErrorCode::out_of_memory: return "out_of_memory";
    case ErrorCode::device_lost: return "device_lost";
    case ErrorCode::unsupported_feature: return "unsupported_feature";
    }
    return "unknown_error";
}

std::string_view to_string(VkResult result)
{
    switch (result) {
#define VKISECT_RESULT(name) \
    case name: return #name;
        VKISECT_RESULT(VK_SUCCESS)
        VKISECT_RESULT(VK_NOT_READY)
        VKISECT_RESULT(VK_TIMEOUT)
        VKISECT_RESULT(VK_EVENT_SET)
        VKISECT_RESULT(VK_EVENT_RESET)
        VKISECT_RESULT(VK_INCOMPLETE)
        VKISECT_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
        VKISECT_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
        VKISECT_RESULT(VK_ERROR_INITIALIZATION_FAILED)
        VKISECT_RESULT(VK_ERROR_DEVICE_LOST)
        VKISECT_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
        VKISECT_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
        VKISECT_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
        VKISECT_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
        VKISECT_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
        VKISECT_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
        VKISECT_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
        VKISECT_RESULT(VK_ERROR_FRAGMENTED_POOL)
        VKISECT_RESULT(VK_ERROR_UNKNOWN)
        VKISECT_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
        VKISECT_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
        VKISECT_RESULT(VK_ERROR_FRAGMENTATION)
        VKISECT_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
        VKISECT_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
#undef VKISECT_RESULT
    default: break;
    }
    return {};
}

namespace {
std::string compose(ErrorCode code, const std::string& message, VkResult result, const std::string& where)
{
    std::string text = std::string(to_string(code)) + ": " + message;
    if (result != VK_SUCCESS) {
        std::string_view name = to_string(result);
        text += " (" + (name.empty() ? "VkResult(" + std::to_string(static_cast<int>(result)) + ")" : std::string(name)) + ")";
    }
    if (!where.empty()) {
        text += " in " + where;
    }
    return text;
}
} // namespace

Error::Error(ErrorCode code, std::string message, VkResult result, std::string where)
    : std::runtime_error(compose(code, message, result, where)), code_(code), result_(result),
      message_(std::move(message)), where_(std::move(where))
{
}

} // namespace vkisect
