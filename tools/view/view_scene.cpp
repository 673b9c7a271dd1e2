#include "view_scene.hpp"

#include "csv_input.hpp"
#include "mesh_input.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vkisect::view {

namespace {

std::string rows_as(bool rays) { return rays ? " (rays)" : ""; }

// Distance from (px, py) to the segment s.
double distance_to(const Segment2D& s, double px, double py)
{
    double dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    double len2 = dx * dx + dy * dy;
    double t = len2 > 0 ? std::clamp(((px - s.x0) * dx + (py - s.y0) * dy) / len2, 0.0, 1.0) : 0.0;
    return std::hypot(px - (s.x0 + t * dx), py - (s.y0 + t * dy));
}

} // namespace

ViewScene load_seg2d_scene(const std::string& a_path, const std::string& b_path, bool rays)
{
    ViewScene s;
    s.rays = rays;
    s.a = tools::read_segments2d(a_path);
    s.self = b_path.empty();
    if (!s.self) {
        s.b = tools::read_segments2d(b_path);
    }
    s.description = a_path + ": " + std::to_string(s.a.size()) + " segments" + rows_as(rays) +
                    (s.self ? " against themselves"
                            : " against " + b_path + ": " + std::to_string(s.b.size()) + " segments");
    return s;
}

ViewScene load_segtri_scene(const std::string& segments_path, const std::string& mesh_path, bool rays)
{
    ViewScene s;
    s.three_d = true;
    s.rays = rays;
    s.segments = tools::read_segments3d(segments_path);
    s.triangles = tools::read_triangles(mesh_path);
    s.description = segments_path + ": " + std::to_string(s.segments.size()) + " segments" + rows_as(rays) +
                    " against " + mesh_path + ": " + std::to_string(s.triangles.size()) + " triangles";
    return s;
}

ViewScene default_scene_2d(bool rays)
{
    ViewScene s;
    s.rays = rays;
    s.a = tools::default_scene();
    s.description = "built-in scene: " + std::to_string(s.a.size()) + " segments" + rows_as(rays) +
                    " (uniform, clustered, integer lattice cases) against themselves";
    return s;
}

ViewScene visibility_scene()
{
    const float w = 12, h = 9;            // the room
    const float ox = 4.6f, oy = 3.9f;     // the viewpoint
    const int ray_count = 720;
    const int piece_count = 30;
    const float piece_length = 1.2f;
    ViewScene s;
    s.rays = true;
    s.self = false;
    s.crowded = true;
    // The outline, with a door from x = 6.5 to 8 in the bottom wall and a
    // window from y = 5 to 6.2 in the right one.
    s.b = {{0, 0, 6.5f, 0}, {8, 0, w, 0}, {w, 0, w, 5}, {w, 6.2f, w, h}, {w, h, 0, h}, {0, h, 0, 0}};
    // The pieces: a map of fixed-length segments, its unit square stretched
    // over [1, 11] x [1, 8] (the midpoints; each piece keeps its angle and
    // is scaled to piece_length).
    const float scale = piece_length / 0.1f;
    for (const Segment2D& p : tools::fixed_length_segments(4 * piece_count, 7, 0.1f)) {
        float mx = 1 + 10 * 0.5f * (p.x0 + p.x1), my = 1 + 7 * 0.5f * (p.y0 + p.y1);
        float hx = 0.5f * scale * (p.x1 - p.x0), hy = 0.5f * scale * (p.y1 - p.y0);
        Segment2D piece{mx - hx, my - hy, mx + hx, my + hy};
        if (distance_to(piece, ox, oy) >= 0.5) {
            s.b.push_back(piece);
        }
        if (s.b.size() == 6 + piece_count) {
            break;
        }
    }
    for (int i = 0; i < ray_count; ++i) {
        double angle = 2 * 3.14159265358979323846 * i / ray_count;
        s.a.push_back({ox, oy, ox + float(std::cos(angle)), oy + float(std::sin(angle))});
    }
    char text[160];
    std::snprintf(text, sizeof text,
                  "built-in visibility scene: %zu rays from (%g, %g) against %zu walls (a room with a door and a "
                  "window, %zu wall pieces)",
                  s.a.size(), ox, oy, s.b.size(), s.b.size() - 6);
    s.description = text;
    return s;
}

ViewScene default_scene_3d(bool rays)
{
    const int cells = 2;
    const float side = 2.0f * cells;
    const float c = 0.5f * side;        // the cube's centre, on each axis
    // Each segment passes a point within 0.15 sides of the centre (on each
    // axis), so that they do not all meet in one point, and reaches 1.2
    // sides from it both ways: beyond the cube's farthest corner from there.
    const float offset = 0.15f * side;
    const float reach = 1.2f * side;
    const int count = 32;
    ViewScene s;
    s.three_d = true;
    s.rays = rays;
    s.triangles = tools::lattice_cube(cells);
    for (int i = 0; i < count; ++i) {
        // Directions on a golden-angle spiral over the sphere.
        float y = 1.0f - 2.0f * (float(i) + 0.5f) / float(count);
        float r = std::sqrt(1.0f - y * y);
        float phi = 2.39996323f * float(i);
        float dx = r * std::cos(phi), dy = y, dz = r * std::sin(phi);
        float ox = offset * std::sin(1.7f * float(i)), oy = offset * std::cos(2.3f * float(i)),
              oz = offset * std::sin(0.9f * float(i) + 1.0f);
        s.segments.push_back({c + ox + reach * dx, c + oy + reach * dy, c + oz + reach * dz, c + ox - reach * dx,
                              c + oy - reach * dy, c + oz - reach * dz});
    }
    s.description = "built-in scene: " + std::to_string(s.segments.size()) + " segments" + rows_as(rays) +
                    " through a lattice cube of " + std::to_string(s.triangles.size()) + " triangles";
    return s;
}

} // namespace vkisect::view
