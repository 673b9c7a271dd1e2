// The viewer's command line: what it shows and how, and the key help.
#pragma once

#include "fit_to_view.hpp"

#include <vulkan/vulkan.h>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

namespace vkisect::view {

struct ViewOptions {
    // Render one frame off-screen into this PNG instead of opening a window.
    std::optional<std::string> screenshot;
    // The screenshot's size, and the window's first size.
    VkExtent2D size{1024, 768};
    // 2D: fit this world rectangle instead of the scene's bounds.
    std::optional<Bounds2D> region;
    // Once the first queries finished, act as if this pixel were clicked:
    // print the hits of the segment drawn there.
    std::optional<std::pair<double, double>> click;
    // Window: exit after presenting this many frames (0: when closed).
    uint32_t frames = 0;
    // Vulkan device name substring (default: $VKISECT_DEVICE, then the best GPU).
    std::optional<std::string> device;
    // VK_LAYER_KHRONOS_validation (also VKISECT_VALIDATION=1); any message fails the run.
    bool validation = false;
    // Print the device, the 2D view transform and each query's counts.
    bool verbose = false;
    // Start with closest hits only (key H): each segment's or ray's first
    // hit, 2D rows of A drawn up to it (--closest, and the visibility scene).
    bool closest_only = false;
};

inline constexpr const char* key_help =
    "keys: 1-4 toggle layers (2D: segments A, segments B, overlap bands, hit markers; 3D: mesh, mesh edges, "
    "segments, hit markers), H every hit or closest hits only (2D: each row of A drawn up to its first hit), "
    "R recompute, F fit the view, Q or Esc quit; "
    "click a segment to print its hits; drag: pan (2D) or rotate (3D); right-drag: pan; wheel: zoom";

} // namespace vkisect::view
