// The viewer's two ways of showing a scene, on one renderer: a window
// presenting frames until closed, or one frame off-screen written as PNG.
// Both return the process's exit status: 0, or 1 after an error or any
// validation message.
#pragma once

#include "view_options.hpp"
#include "view_scene.hpp"

namespace vkisect::view {

// Throws NoDisplay (glfw_window.hpp) when there is no display to open the
// window on, std::runtime_error or vkisect::Error on a Vulkan failure.
int run_window(const ViewOptions& options, const ViewScene& scene);
// Needs no display. Throws std::runtime_error or vkisect::Error.
int run_screenshot(const ViewOptions& options, const ViewScene& scene);

} // namespace vkisect::view
