// Clicking a segment: which one is under the cursor, and its hits printed
// to the terminal (read back from the device on demand).
#pragma once

#include "view_scene.hpp"

#include <glm/mat4x4.hpp>

#include <cstdint>
#include <cstdio>
#include <optional>
#include <span>
#include <vector>

namespace vkisect::view {

// A segment of the scene: of A (2D; the 3D segments) or of B.
struct PickedSegment {
    bool in_b = false;
    uint32_t index = 0;
};

// How near the cursor a segment must be drawn to be picked.
inline constexpr double pick_radius_px = 6.0;

// The segment drawn nearest the pixel (x, y) of a width x height frame
// drawn with `world_to_clip`, if one is within pick_radius_px. Rays count
// to the frame's edge (2D) or `ray_reach` far (3D), as they are drawn;
// given `closest_2d` (2D, closest hits only: one record per row of A), a
// row of A with a closest hit ends there.
std::optional<PickedSegment> pick_segment(const ViewScene& scene, const glm::mat4& world_to_clip, uint32_t width,
                                          uint32_t height, float ray_reach, double x, double y,
                                          std::span<const Hit2D> closest_2d = {});

// The picked segment and every hit it takes part in, one a line:
// "A 3 (0, 0)-(2, 2): 2 hits" then "  A 3 x B 1: cross at (1, 1), t = 0.5, u = 0.5".
// Given the closest hit of a picked row of A: "A 3 (0, 0)-(2, 2) (ray): 2
// hits, the closest B 1 at t = 0.5" (nothing added when it has none).
void print_hits(std::FILE* out, const ViewScene& scene, PickedSegment picked, const std::vector<Hit2D>& hits,
                const Hit2D* closest = nullptr);
// 3D: "segment 5 (...)-(...): 2 hits, the closest triangle 7 at r = 0.25" then
// "  triangle 7: inside at (x, y, z), r = ..., s = ..., t = ...", along the segment.
void print_hits(std::FILE* out, const ViewScene& scene, uint32_t segment, const std::vector<SegTriHit>& hits,
                const SegTriHit& closest);

} // namespace vkisect::view
