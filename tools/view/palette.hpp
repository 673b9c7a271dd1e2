// The viewer's colours, one per layer and hit kind, as 8-bit RGBA. The
// off-screen image is R8G8B8A8_UNORM, so a screenshot holds these values
// exactly where a layer is drawn (tests/test_view.cpp reads them back).
#pragma once

#include <cstdint>

namespace vkisect::view {

struct Rgba8 {
    uint8_t r, g, b, a;
    friend bool operator==(const Rgba8&, const Rgba8&) = default;
};

namespace palette {

inline constexpr Rgba8 background{18, 20, 26, 255};

// 2D
inline constexpr Rgba8 segments_a{80, 150, 255, 255};   // A, or its rays
inline constexpr Rgba8 segments_b{110, 210, 110, 255};  // B
inline constexpr Rgba8 overlap_band{255, 90, 210, 255}; // the shared part of an overlap
inline constexpr Rgba8 hit_cross{255, 215, 40, 255};
inline constexpr Rgba8 hit_touch{40, 235, 235, 255};
inline constexpr Rgba8 hit_overlap{255, 255, 255, 255}; // the start of an overlap's shared part
inline constexpr Rgba8 marker_rim{0, 0, 0, 255};

// 3D
inline constexpr Rgba8 mesh{165, 170, 182, 255};        // lit: scaled by 0.35 to 1
inline constexpr Rgba8 mesh_edge{55, 58, 70, 255};
inline constexpr Rgba8 segments_3d{80, 150, 255, 255};
inline constexpr Rgba8 hit_3d{255, 165, 40, 255};       // every hit
inline constexpr Rgba8 closest_hit{255, 40, 70, 255};   // each segment's closest hit

} // namespace palette

} // namespace vkisect::view
