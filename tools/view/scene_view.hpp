// How the user looks at the scene: the 2D view transform (fit_to_view.hpp)
// or the 3D orbit camera (orbit_camera.hpp), which layers are on, and the
// drawing sizes; turns mouse input into view changes and gives each frame
// its FrameView. The window and the screenshot start from the same fitted
// view.
#pragma once

#include "fit_to_view.hpp"
#include "frame_view.hpp"
#include "orbit_camera.hpp"
#include "view_scene.hpp"

#include <vulkan/vulkan.h>

#include <cmath>
#include <optional>

namespace vkisect::view {

class SceneView {
public:
    // `region`: the world rectangle a 2D fit shows (default: the scene's
    // bounds); `closest_only`: start with closest hits only (key H).
    SceneView(const ViewScene& scene, VkExtent2D extent, std::optional<Bounds2D> region = std::nullopt,
              bool closest_only = false)
        : scene_(scene), region_(region)
    {
        layers_.closest_only = closest_only;
        style_ = scene.crowded ? DrawStyle::crowded()
                                : DrawStyle::for_elements(scene.three_d ? scene.segments.size() + scene.triangles.size()
                                                                        : scene.a.size() + scene.b.size());
        fit(extent);
    }

    // The whole scene in view (key F).
    void fit(VkExtent2D extent)
    {
        extent_ = extent;
        if (scene_.three_d) {
            camera_.fit(bounding_sphere(scene_.segments, scene_.triangles));
        } else {
            transform_ = fit_to_view(region_.value_or(bounds_of(scene_.a, scene_.b)), extent.width, extent.height);
        }
    }
    // The window's framebuffer changed size: 2D keeps the view's centre.
    void resize(VkExtent2D extent)
    {
        transform_.pan(0.5 * (double(extent.width) - extent_.width), 0.5 * (double(extent.height) - extent_.height));
        extent_ = extent;
    }

    // 2D: left or right drag pans; 3D: left drag rotates, right drag pans.
    void left_drag(double dx, double dy)
    {
        if (scene_.three_d) {
            camera_.rotate(dx, dy);
        } else {
            transform_.pan(dx, dy);
        }
    }
    void right_drag(double dx, double dy)
    {
        if (scene_.three_d) {
            camera_.pan(dx, dy, extent_.height);
        } else {
            transform_.pan(dx, dy);
        }
    }
    // Zooms in for positive steps (2D: about the cursor; 3D: towards the target).
    void wheel(double steps, double cursor_x, double cursor_y)
    {
        if (scene_.three_d) {
            camera_.zoom(steps);
        } else {
            transform_.zoom_at(cursor_x, cursor_y, std::pow(1.2, steps));
        }
    }

    Layers& layers() { return layers_; }
    const ViewTransform2D& transform_2d() const { return transform_; }

    FrameView frame() const
    {
        FrameView f;
        f.world_to_clip = scene_.three_d ? camera_.world_to_clip(extent_.width, extent_.height)
                                         : transform_.world_to_clip(extent_.width, extent_.height);
        f.ray_reach = camera_.ray_reach();
        f.layers = layers_;
        f.style = style_;
        return f;
    }
    VkExtent2D extent() const { return extent_; }

private:
    const ViewScene& scene_;
    std::optional<Bounds2D> region_;
    VkExtent2D extent_{};
    ViewTransform2D transform_;
    OrbitCamera camera_;
    Layers layers_;
    DrawStyle style_;
};

} // namespace vkisect::view
