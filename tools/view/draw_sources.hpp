// The device buffers a frame is drawn from, all written on the device
// (tools/view/intersection_pass.hpp): vkisect's inputs and outputs in the
// layouts of vkisect/record.hpp, and the overlap bands' draw command.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>

namespace vkisect::view {

struct DrawSources {
    bool three_d = false;
    bool rays = false;          // 2D: the rows of A; 3D: the segments
    // 2D: Segment2D arrays; b is unused when `self`.
    VkBuffer a = VK_NULL_HANDLE;
    uint32_t a_count = 0;
    VkBuffer b = VK_NULL_HANDLE;
    uint32_t b_count = 0;
    bool self = true;
    // 3D: Segment3D and Triangle3D arrays.
    VkBuffer segments = VK_NULL_HANDLE;
    uint32_t segment_count = 0;
    VkBuffer triangles = VK_NULL_HANDLE;
    uint32_t triangle_count = 0;
    // The closest hit of each 3D segment (SegTriHit) or row of A (Hit2D, once
    // IntersectionPass computes it); kind disjoint: no hit.
    VkBuffer closest = VK_NULL_HANDLE;
    // Hit2D or SegTriHit records, and the vkisect::HitCounter whose
    // VkDrawIndirectCommand at byte offset 4 draws one vertex per stored hit.
    VkBuffer hits = VK_NULL_HANDLE;
    VkBuffer hit_counter = VK_NULL_HANDLE;
    // 2D: a VkDrawIndirectCommand of 6 vertices (one quad) and one instance per stored hit.
    VkBuffer overlap_draw = VK_NULL_HANDLE;
};

} // namespace vkisect::view
