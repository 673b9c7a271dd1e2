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
};

// Throw tools::InputError ("PATH:LINE: ...") for a bad file. An empty
// b_path: A against itself.
ViewScene load_seg2d_scene(const std::string& a_path, const std::string& b_path, bool rays);
ViewScene load_segtri_scene(const std::string& segments_path, const std::string& mesh_path, bool rays);

// The CLI demo's 2D scene (tools::default_scene()), A against itself.
ViewScene default_scene_2d(bool rays);
// The lattice cube of 2 cells ([0, 4]^3, 48 triangles, tools::lattice_cube)
// crossed by 32 segments through points near its centre, in directions
// spread over the sphere: every segment enters and leaves the cube, so it
// has a closest hit and a farther one.
ViewScene default_scene_3d(bool rays);

} // namespace vkisect::view
