// Text for the version numbers Vulkan packs into 32 bits, and for a device's
// driver and API versions.
#pragma once

#include <vkisect/context.hpp>

#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <cstdio>
#include <string>

namespace vkisect::tools {

// "major.minor.patch" of a VK_MAKE_API_VERSION value: a device's apiVersion,
// and the driverVersion of drivers that pack it the same way (Mesa's do;
// some vendors, NVIDIA's among them, use their own layout).
inline std::string vulkan_version_string(uint32_t packed)
{
    return std::to_string(VK_API_VERSION_MAJOR(packed)) + "." + std::to_string(VK_API_VERSION_MINOR(packed)) + "." +
           std::to_string(VK_API_VERSION_PATCH(packed));
}

// "driver 22.3.6 (0x5803006), Vulkan 1.3.230": the driver version decoded as
// above and raw (its packing is the vendor's), and the device's API version.
inline std::string driver_and_api_text(const DeviceInfo& device)
{
    char raw[16];
    std::snprintf(raw, sizeof raw, "0x%x", device.driver_version);
    return "driver " + vulkan_version_string(device.driver_version) + " (" + raw + "), Vulkan " +
           vulkan_version_string(device.api_version);
}

} // namespace vkisect::tools
