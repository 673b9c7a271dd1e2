// The GLSL record layouts and constants (shaders/common/seg2d_types.glsl),
// compiled as C++, and their correspondence with the public types.
#pragma once

#include <vkisect/seg2d.hpp>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace vkisect::shared {
using uint = std::uint32_t;
#include "common/seg2d_types.glsl"
} // namespace vkisect::shared

namespace vkisect::detail {

// std430 of a struct of 32-bit scalars is the C layout; the public Hit2D is
// the same record with a typed kind, so results are copied bit for bit.
static_assert(sizeof(shared::PairDispatch) == 32);
static_assert(sizeof(shared::Hit2DRecord) == 44);
static_assert(sizeof(Hit2D) == sizeof(shared::Hit2DRecord));
static_assert(offsetof(Hit2D, a) == offsetof(shared::Hit2DRecord, a));
static_assert(offsetof(Hit2D, b) == offsetof(shared::Hit2DRecord, b));
static_assert(offsetof(Hit2D, kind) == offsetof(shared::Hit2DRecord, kind));
static_assert(offsetof(Hit2D, t) == offsetof(shared::Hit2DRecord, t));
static_assert(offsetof(Hit2D, u) == offsetof(shared::Hit2DRecord, u));
static_assert(offsetof(Hit2D, x) == offsetof(shared::Hit2DRecord, x));
static_assert(offsetof(Hit2D, y) == offsetof(shared::Hit2DRecord, y));
static_assert(offsetof(Hit2D, t_end) == offsetof(shared::Hit2DRecord, t_end));
static_assert(offsetof(Hit2D, u_end) == offsetof(shared::Hit2DRecord, u_end));
static_assert(offsetof(Hit2D, x_end) == offsetof(shared::Hit2DRecord, x_end));
static_assert(offsetof(Hit2D, y_end) == offsetof(shared::Hit2DRecord, y_end));
// Segments are uploaded as vec4 (x0, y0, x1, y1).
static_assert(sizeof(Segment2D) == 16 && offsetof(Segment2D, x1) == 8);
static_assert(static_cast<uint32_t>(Kind2D::overlap) == shared::SEG2D_KIND_OVERLAP);
static_assert(static_cast<uint32_t>(Kind2D::cross) == shared::SEG2D_KIND_FIRST_HIT);

inline Hit2D to_public(const shared::Hit2DRecord& record)
{
    Hit2D hit;
    std::memcpy(&hit, &record, sizeof hit);
    return hit;
}

// Throws Error(invalid_input) for NaN or Inf coordinates ("A[12].y1 is NaN")
// or more than 2^32 - 1 elements in a set.
void validate(const Seg2DQuery& query);

} // namespace vkisect::detail
