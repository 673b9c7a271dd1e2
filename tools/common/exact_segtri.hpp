// An exact classifier for 3D segment / ray x triangle pairs with integer
// coordinates, written independently of the float method (orientation
// predicates in 128-bit integers, no division), as the oracle that tests and
// the accuracy tool measure vkisect against.
#pragma once

#include <vkisect/segtri.hpp>

#include <cstdint>

namespace vkisect::tools {

// Coordinates must be integers of magnitude <= exact_coordinate_limit; then
// every intermediate value fits in 128 bits and the answer is exact.
constexpr float exact_coordinate_limit = 16384.0f;

struct ExactSegTri {
    SegTriKind kind;
    uint32_t feature; // edge or vertex index (same numbering as SegTriHit), no_feature otherwise
};

// The exact kind of the pair, with the same definitions as vkisect's
// (inside, edge, vertex, coplanar, degenerate; misses as disjoint, parallel,
// coplanar_apart). Throws std::invalid_argument if a coordinate is not an
// integer within the limit.
ExactSegTri exact_segtri(const Segment3D& segment, const Triangle3D& triangle, bool ray);

} // namespace vkisect::tools
