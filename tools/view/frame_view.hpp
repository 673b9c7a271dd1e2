// What one frame shows: the world-to-clip transform, which layers are on
// (the keys 1 to 4 and H toggle them), and the sizes things are drawn at.
#pragma once

#include <glm/mat4x4.hpp>

#include <array>
#include <cstdint>

namespace vkisect::view {

struct Layers {
    // 2D: segments A, segments B, overlap bands, hit markers.
    // 3D: mesh, mesh edges, segments, hit markers.
    std::array<bool, 4> on{true, true, true, true};
    // Each segment's closest hit only, not every hit (3D: the closest
    // markers alone; 2D: the rows of A drawn up to their closest hit, its
    // marker, no overlap bands).
    bool closest_only = false;
};

// The name of layer `i` (0 to 3), as --help and the key messages say it.
inline const char* layer_name(bool three_d, int i)
{
    static const char* const names2d[] = {"segments A", "segments B", "overlap bands", "hit markers"};
    static const char* const names3d[] = {"mesh", "mesh edges", "segments", "hit markers"};
    return (three_d ? names3d : names2d)[i];
}

// Pixel sizes, by how crowded the scene is (element counts).
struct DrawStyle {
    float line_px = 2.0f;      // segments and rays
    float overlap_px = 7.0f;   // 2D overlap bands
    float marker_px = 11.0f;   // hit markers (3D: every hit)
    float closest_px = 13.0f;  // 3D closest-hit markers

    static DrawStyle crowded() { return {1.0f, 4.0f, 4.0f, 6.0f}; }
    static DrawStyle for_elements(uint64_t elements) { return elements <= 2000 ? DrawStyle{} : crowded(); }
};

struct FrameView {
    glm::mat4 world_to_clip{1.0f};
    float ray_reach = 1.0f; // 3D: how far rays are drawn (world units)
    Layers layers;
    DrawStyle style;
};

} // namespace vkisect::view
