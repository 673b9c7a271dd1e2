// The 2D view: how world coordinates map to image pixels.
//
//   pixel_x = offset_x + scale * x,   pixel_y = offset_y - scale * y
//
// in pixel units with (0, 0) the image's top-left corner, so pixel (i, j)
// covers [i, i + 1) x [j, j + 1) and y points up in the world. The first
// frame (and the screenshot) uses fit_to_view(): the bounds of every
// segment's endpoints (a ray's origin and its direction point) centred in
// the image, the larger extent filling `fit_fraction` of the image along its
// axis (with --region X0,Y0,X1,Y1, that rectangle instead of the bounds).
// Zooming and panning in the window change scale and offsets.
// `vkisect-view --verbose` prints the transform of the first frame.
#pragma once

#include <vkisect/seg2d.hpp>

#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>

namespace vkisect::view {

struct Bounds2D {
    double min_x = std::numeric_limits<double>::infinity();
    double min_y = std::numeric_limits<double>::infinity();
    double max_x = -std::numeric_limits<double>::infinity();
    double max_y = -std::numeric_limits<double>::infinity();

    bool empty() const { return min_x > max_x; }
    void add(double x, double y)
    {
        min_x = std::min(min_x, x);
        max_x = std::max(max_x, x);
        min_y = std::min(min_y, y);
        max_y = std::max(max_y, y);
    }
};

// Both endpoints of every row of a and b.
inline Bounds2D bounds_of(std::span<const Segment2D> a, std::span<const Segment2D> b)
{
    Bounds2D box;
    for (std::span<const Segment2D> set : {a, b}) {
        for (const Segment2D& s : set) {
            box.add(s.x0, s.y0);
            box.add(s.x1, s.y1);
        }
    }
    return box;
}

inline constexpr double fit_fraction = 0.9;

struct ViewTransform2D {
    double scale = 1;
    double offset_x = 0;
    double offset_y = 0;

    double pixel_x(double x) const { return offset_x + scale * x; }
    double pixel_y(double y) const { return offset_y - scale * y; }
    double world_x(double px) const { return (px - offset_x) / scale; }
    double world_y(double py) const { return (offset_y - py) / scale; }

    // Keeps the world point under pixel (px, py) there while scaling by `factor`.
    void zoom_at(double px, double py, double factor)
    {
        scale *= factor;
        offset_x = px - (px - offset_x) * factor;
        offset_y = py - (py - offset_y) * factor;
    }
    void pan(double dx_px, double dy_px)
    {
        offset_x += dx_px;
        offset_y += dy_px;
    }

    // World (x, y, 0, 1) to Vulkan clip space (x right, y down, depth 0) for
    // an image of width x height pixels.
    glm::mat4 world_to_clip(uint32_t width, uint32_t height) const
    {
        glm::mat4 m(1.0f); // column-major: m[column][row]
        m[0][0] = float(2.0 * scale / width);
        m[1][1] = float(-2.0 * scale / height);
        m[2][2] = 0.0f;
        m[3][0] = float(2.0 * offset_x / width - 1.0);
        m[3][1] = float(2.0 * offset_y / height - 1.0);
        return m;
    }
};

// The bounds centred in a width x height image, the larger extent (relative
// to the image's side) filling fit_fraction of it. An extent of 0 counts as
// 1 when both are 0 (a point), and is ignored when only one is; empty
// bounds are taken as [0, 1]^2.
inline ViewTransform2D fit_to_view(Bounds2D box, uint32_t width, uint32_t height)
{
    if (box.empty()) {
        box = {0, 0, 1, 1};
    }
    double dx = box.max_x - box.min_x;
    double dy = box.max_y - box.min_y;
    if (dx == 0 && dy == 0) {
        dx = dy = 1;
    }
    double sx = dx > 0 ? fit_fraction * width / dx : std::numeric_limits<double>::infinity();
    double sy = dy > 0 ? fit_fraction * height / dy : std::numeric_limits<double>::infinity();
    ViewTransform2D t;
    t.scale = std::min(sx, sy);
    t.offset_x = 0.5 * width - t.scale * 0.5 * (box.min_x + box.max_x);
    t.offset_y = 0.5 * height + t.scale * 0.5 * (box.min_y + box.max_y);
    return t;
}

} // namespace vkisect::view
