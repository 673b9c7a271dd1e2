// vkisect: the Vulkan context that queries run on.
#pragma once

#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace vkisect {

struct ContextOptions {
    // Case-insensitive substring of the device name to use. Unset: the
    // VKISECT_DEVICE environment variable if set, else the first discrete GPU,
    // then integrated, virtual, other, and CPU devices (lavapipe) last.
    std::optional<std::string> device_name;
    // Enable VK_LAYER_KHRONOS_validation. Unset: on iff VKISECT_VALIDATION=1.
    // When on, the layer must be installed (ErrorCode::layer_missing otherwise),
    // and a query during which it reports a warning or error throws
    // ErrorCode::validation_message after the query completes.
    std::optional<bool> validation;
    // Print each validation message to stderr as it arrives.
    bool print_validation_messages = true;
};

struct DeviceInfo {
    std::string name;
    VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
    uint32_t api_version = 0;
    uint32_t driver_version = 0;
    bool usable = false;  // Vulkan 1.1 and a compute queue
    bool chosen = false;  // what a Context with the same options would pick
};

const char* to_string(VkPhysicalDeviceType type);

// A headless Vulkan instance and device (no window system, no surface
// extension) with one compute queue.
//
// Thread safety: a Context may be shared between threads; queries on one
// Context are serialized internally (they share its queue and command buffer).
class Context {
public:
    explicit Context(const ContextOptions& options = {});
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    // Every physical device, in enumeration order, and which would be chosen.
    static std::vector<DeviceInfo> list_devices(const ContextOptions& options = {});

    const DeviceInfo& device() const;
    bool validation_enabled() const;
    // Every validation message (warnings and errors) reported so far.
    std::vector<std::string> validation_messages() const;

    struct Impl;
    Impl& impl() { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace vkisect
