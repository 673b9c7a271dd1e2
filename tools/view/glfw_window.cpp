#include "glfw_window.hpp"

#include <algorithm>
#include <cmath>

namespace vkisect::view {

namespace {

// GLFW reports errors through a callback; the last one explains a failure.
int last_error_code = 0;
std::string last_error;

void on_glfw_error(int code, const char* description)
{
    last_error_code = code;
    last_error = description != nullptr ? description : "";
}

std::string glfw_error_text()
{
    return last_error_code != 0 ? "GLFW error " + std::to_string(last_error_code) + ": " + last_error
                                : "GLFW reported no reason";
}

// Pointer travel, in framebuffer pixels, below which a press and release is a click.
constexpr double click_slop_px = 4.0;

} // namespace

GlfwSession::GlfwSession()
{
    glfwSetErrorCallback(on_glfw_error);
    if (glfwInit() != GLFW_TRUE) {
        throw NoDisplay("no display (" + glfw_error_text() + "); set DISPLAY, or use --screenshot");
    }
    if (glfwVulkanSupported() != GLFW_TRUE) {
        std::string why = glfw_error_text();
        glfwTerminate();
        throw std::runtime_error("GLFW finds no Vulkan loader with window surfaces (" + why + ")");
    }
}

GlfwSession::~GlfwSession() { glfwTerminate(); }

std::vector<const char*> GlfwSession::instance_extensions() const
{
    uint32_t count = 0;
    const char** names = glfwGetRequiredInstanceExtensions(&count);
    if (names == nullptr) {
        throw std::runtime_error("no Vulkan surface extensions for this window system (" + glfw_error_text() + ")");
    }
    return std::vector<const char*>(names, names + count);
}

Window::Window(const GlfwSession&, VkInstance instance, uint32_t width, uint32_t height, const std::string& title)
    : instance_(instance)
{
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    glfwWindowHint(GLFW_RESIZABLE, GLFW_TRUE);
    window_ = glfwCreateWindow(int(width), int(height), title.c_str(), nullptr, nullptr);
    if (window_ == nullptr) {
        throw std::runtime_error("cannot open a window (" + glfw_error_text() + ")");
    }
    VkResult r = glfwCreateWindowSurface(instance_, window_, nullptr, &surface_);
    if (r != VK_SUCCESS) {
        glfwDestroyWindow(window_);
        throw std::runtime_error("cannot create a Vulkan surface for the window (" + glfw_error_text() +
                                 ", VkResult " + std::to_string(r) + ")");
    }
    glfwSetWindowUserPointer(window_, this);
    glfwSetKeyCallback(window_, [](GLFWwindow* w, int key, int, int action, int) {
        if (action == GLFW_PRESS) {
            of(w).events_.keys_pressed.push_back(key);
        }
    });
    glfwSetMouseButtonCallback(window_, [](GLFWwindow* w, int button, int action, int) {
        Window& self = of(w);
        double x = 0, y = 0;
        glfwGetCursorPos(w, &x, &y);
        x *= self.to_framebuffer();
        y *= self.to_framebuffer();
        if (button == GLFW_MOUSE_BUTTON_LEFT) {
            if (action == GLFW_PRESS) {
                self.left_down_ = true;
                self.dragged_ = false;
                self.press_x_ = x;
                self.press_y_ = y;
            } else if (self.left_down_) {
                self.left_down_ = false;
                if (!self.dragged_) {
                    self.events_.click = std::make_pair(x, y);
                }
            }
        } else if (button == GLFW_MOUSE_BUTTON_RIGHT) {
            self.right_down_ = action == GLFW_PRESS;
        }
        self.last_x_ = x;
        self.last_y_ = y;
    });
    glfwSetCursorPosCallback(window_, [](GLFWwindow* w, double wx, double wy) {
        Window& self = of(w);
        double x = wx * self.to_framebuffer(), y = wy * self.to_framebuffer();
        if (self.left_down_) {
            self.dragged_ = self.dragged_ || std::hypot(x - self.press_x_, y - self.press_y_) > click_slop_px;
            if (self.dragged_) {
                self.events_.left_drag_x += x - self.last_x_;
                self.events_.left_drag_y += y - self.last_y_;
            }
        }
        if (self.right_down_) {
            self.events_.right_drag_x += x - self.last_x_;
            self.events_.right_drag_y += y - self.last_y_;
        }
        self.last_x_ = x;
        self.last_y_ = y;
    });
    glfwSetScrollCallback(window_, [](GLFWwindow* w, double, double dy) { of(w).events_.wheel_steps += dy; });
    glfwSetWindowRefreshCallback(window_, [](GLFWwindow* w) { of(w).events_.refresh = true; });
    glfwSetFramebufferSizeCallback(window_, [](GLFWwindow* w, int, int) { of(w).events_.refresh = true; });
}

Window::~Window()
{
    vkDestroySurfaceKHR(instance_, surface_, nullptr);
    glfwDestroyWindow(window_);
}

Window& Window::of(GLFWwindow* w) { return *static_cast<Window*>(glfwGetWindowUserPointer(w)); }

double Window::to_framebuffer() const
{
    int ww = 0, wh = 0, fw = 0, fh = 0;
    glfwGetWindowSize(window_, &ww, &wh);
    glfwGetFramebufferSize(window_, &fw, &fh);
    return ww > 0 ? double(fw) / double(ww) : 1.0;
}

bool Window::should_close() const { return glfwWindowShouldClose(window_) == GLFW_TRUE; }

void Window::close() { glfwSetWindowShouldClose(window_, GLFW_TRUE); }

VkExtent2D Window::framebuffer_size() const
{
    int w = 0, h = 0;
    glfwGetFramebufferSize(window_, &w, &h);
    return {uint32_t(std::max(w, 0)), uint32_t(std::max(h, 0))};
}

InputEvents Window::poll()
{
    glfwPollEvents();
    InputEvents out = std::move(events_);
    events_ = {};
    double x = 0, y = 0;
    glfwGetCursorPos(window_, &x, &y);
    out.cursor_x = x * to_framebuffer();
    out.cursor_y = y * to_framebuffer();
    return out;
}

void Window::wait() const { glfwWaitEvents(); }

} // namespace vkisect::view
