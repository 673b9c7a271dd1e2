// vkisect: the one exception type of the library.
#pragma once

#include <vulkan/vulkan_core.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace vkisect {

enum class ErrorCode {
    vulkan_call_failed,   // a Vulkan call returned an error; vk_result() says which
    no_suitable_device,   // no physical device with a compute queue and Vulkan 1.1
    device_not_found,     // the requested device name matches no device
    layer_missing,        // validation was requested but VK_LAYER_KHRONOS_validation is absent
    validation_message,   // the validation layer reported a message during a query
    invalid_input,        // NaN/Inf coordinates, too many elements, a bad argument
    out_of_memory,        // no memory type can hold a buffer the query needs, or a Vulkan call returned
                          // VK_ERROR_OUT_OF_HOST_MEMORY or VK_ERROR_OUT_OF_DEVICE_MEMORY (vk_result() says which);
                          // the context stays usable
    device_lost,          // a Vulkan call returned VK_ERROR_DEVICE_LOST, or an earlier one did: the context
                          // refuses every later query with this code (Context::device_lost); make a new one
    unsupported_feature,  // the query needs a device feature the context lacks (exact 2D precision: shaderFloat64)
};

std::string_view to_string(ErrorCode code);

// Name of a VkResult ("VK_ERROR_DEVICE_LOST"); empty if vkisect does not know it.
std::string_view to_string(VkResult result);

// Thrown by every vkisect function that fails; nothing in the library aborts,
// exits or asserts. what() reads "<code>: <message>[ (<VkResult>)] [in <where>]".
class Error : public std::runtime_error {
public:
    Error(ErrorCode code, std::string message, VkResult result = VK_SUCCESS, std::string where = {});

    ErrorCode code() const noexcept { return code_; }
    // VK_SUCCESS unless code() is vulkan_call_failed (or a Vulkan call caused it).
    VkResult vk_result() const noexcept { return result_; }
    // What was being done: the Vulkan call and the source location.
    const std::string& where() const noexcept { return where_; }
    // The message alone, without code, result or location.
    const std::string& message() const noexcept { return message_; }

private:
    ErrorCode code_;
    VkResult result_;
    std::string message_;
    std::string where_;
};

} // namespace vkisect
