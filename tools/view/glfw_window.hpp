// The viewer's window: GLFW with no client API (Vulkan presents into it
// through a surface), and what the user did in it between two frames.
#pragma once

#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace vkisect::view {

// GLFW could not start: no display (DISPLAY unset, no X server), most often.
// what() is a complete message, e.g. "no display (GLFW error 65544: X11: The
// DISPLAY environment variable is missing); set DISPLAY, or use --screenshot".
class NoDisplay : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// GLFW for the process's lifetime: initialized here, terminated at
// destruction. Throws NoDisplay when glfwInit fails, std::runtime_error when
// GLFW finds no Vulkan loader or surface extensions.
class GlfwSession {
public:
    GlfwSession();
    ~GlfwSession();
    GlfwSession(const GlfwSession&) = delete;
    GlfwSession& operator=(const GlfwSession&) = delete;

    // The instance extensions a window surface needs (VK_KHR_surface and the
    // platform's, e.g. VK_KHR_xcb_surface).
    std::vector<const char*> instance_extensions() const;
};

// Everything the user did since the previous Window::poll(), in framebuffer pixels.
struct InputEvents {
    std::vector<int> keys_pressed; // GLFW_KEY_*
    double left_drag_x = 0, left_drag_y = 0;
    double right_drag_x = 0, right_drag_y = 0;
    double wheel_steps = 0;        // up (away from the user) is positive
    double cursor_x = 0, cursor_y = 0;
    // Where the left button was pressed and released without dragging.
    std::optional<std::pair<double, double>> click;
    // The window needs drawing again (uncovered, resized).
    bool refresh = false;

    // Whether anything happened that changes what the window shows.
    bool any() const
    {
        return !keys_pressed.empty() || left_drag_x != 0 || left_drag_y != 0 || right_drag_x != 0 ||
               right_drag_y != 0 || wheel_steps != 0 || click || refresh;
    }
};

class Window {
public:
    // A resizable window and its surface on `instance` (created with
    // GlfwSession::instance_extensions()). The session must outlive it.
    Window(const GlfwSession& session, VkInstance instance, uint32_t width, uint32_t height, const std::string& title);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    VkSurfaceKHR surface() const { return surface_; }
    bool should_close() const;
    void close();
    // The framebuffer's size now (0 x 0 while minimized).
    VkExtent2D framebuffer_size() const;
    // Processes the window system's events; returns those since the last call.
    InputEvents poll();
    // Blocks until an event arrives (nothing to draw, or minimized).
    void wait() const;

private:
    static Window& of(GLFWwindow* w);
    double to_framebuffer() const; // framebuffer pixels per window coordinate

    VkInstance instance_ = VK_NULL_HANDLE;
    GLFWwindow* window_ = nullptr;
    VkSurfaceKHR surface_ = VK_NULL_HANDLE;
    InputEvents events_;
    bool left_down_ = false, right_down_ = false, dragged_ = false;
    double press_x_ = 0, press_y_ = 0, last_x_ = 0, last_y_ = 0;
};

} // namespace vkisect::view
