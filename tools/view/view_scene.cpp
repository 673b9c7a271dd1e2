#include "view_scene.hpp"

#include "csv_input.hpp"
#include "mesh_input.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"

#include <cmath>

namespace vkisect::view {

namespace {

std::string rows_as(bool rays) { return rays ? " (rays)" : ""; }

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
