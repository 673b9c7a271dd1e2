// What the viewer shows: 2D segment sets A and B, or 3D segments and a
// triangle mesh, read from the CLI's file formats (tools/common readers, the
// same rules and file:line errors) or built in.
#pragma once

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <string>
#include <vector>

namespace vkisect::view {

struct ViewScene {
    bool three_d = false;
    // 2D: the rows of A are rays; 3D: the segments are rays.
    bool rays = false;
    // 2D: A against B, or with `self` A against itself (pairs i < j; b empty).
    std::vector<Segment2D> a;
    std::vector<Segment2D> b;
    bool self = true;
    // 3D
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
    // One line for the terminal: what the scene is and its size.
    std::string description;
    // Drawn with thin lines and small markers (DrawStyle's sizes for
    // crowded scenes) whatever its size: the visibility scene's rays all
    // leave one point.
    bool crowded = false;
};

// Throw tools::InputError ("PATH:LINE: ...") for a bad file. An empty
// b_path: A against itself.
ViewScene load_seg2d_scene(const std::string& a_path, const std::string& b_path, bool rays);
ViewScene load_segtri_scene(const std::string& segments_path, const std::string& mesh_path, bool rays);

// The CLI demo's 2D scene (tools::default_scene()), A against itself.
ViewScene default_scene_2d(bool rays);
// Ray casting in 2D: 720 rays from one viewpoint, evenly spread in angle,
// against the walls of a 12 x 9 room with a door and a window (the outline
// [0, 12] x [0, 9] with gaps) and 30 wall pieces 1.2 long inside it
// (tools::fixed_length_segments, seed 7; none within 0.5 of the viewpoint).
// Deterministic. The viewer starts it with closest hits only: each ray
// drawn up to the first wall it meets, the rays through the gaps to the
// view's edge.
ViewScene visibility_scene();
// The lattice cube of 2 cells ([0, 4]^3, 48 triangles, tools::lattice_cube)
// crossed by 32 segments through points near its centre, in directions
// spread over the sphere: every segment enters and leaves the cube, so it
// has a closest hit and a farther one.
ViewScene default_scene_3d(bool rays);

} // namespace vkisect::view
