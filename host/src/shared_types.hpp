// The GLSL record layouts and constants (shaders/common/*_types.glsl),
// compiled as C++, and their correspondence with the public types.
#pragma once

#include <vkisect/seg2d.hpp>
#include <vkisect/record.hpp>
#include <vkisect/segtri.hpp>

#include <glm/glm.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace vkisect::shared {
using uint = std::uint32_t;
#include "common/seg2d_types.glsl"
#include "common/segtri_types.glsl"
} // namespace vkisect::shared

namespace vkisect::detail {

// std430 of a struct of 32-bit scalars is the C layout; the public Hit2D is
// the same record with a typed kind, so results are copied bit for bit.
static_assert(sizeof(shared::PairDispatch) == 32);
static_assert(sizeof(shared::HitCounter) == 32 && sizeof(HitCounter) == 32);
static_assert(offsetof(HitCounter, vertex_count) == 4 && offsetof(HitCounter, groups_x) == 20);
static_assert(sizeof(shared::Hit2DRecord) == 44);
static_assert(sizeof(shared::Seg2DGroupsDispatch) == 32);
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

// The 3D record is the public SegTriHit bit for bit; the kernels read
// Segment3D and Triangle3D as tightly packed floats.
static_assert(sizeof(shared::SegTriRecord) == 64);
static_assert(sizeof(SegTriHit) == sizeof(shared::SegTriRecord));
static_assert(offsetof(SegTriHit, seg) == offsetof(shared::SegTriRecord, seg));
static_assert(offsetof(SegTriHit, tri) == offsetof(shared::SegTriRecord, tri));
static_assert(offsetof(SegTriHit, kind) == offsetof(shared::SegTriRecord, kind));
static_assert(offsetof(SegTriHit, feature) == offsetof(shared::SegTriRecord, feature));
static_assert(offsetof(SegTriHit, r) == offsetof(shared::SegTriRecord, r));
static_assert(offsetof(SegTriHit, s) == offsetof(shared::SegTriRecord, s));
static_assert(offsetof(SegTriHit, t) == offsetof(shared::SegTriRecord, t));
static_assert(offsetof(SegTriHit, x) == offsetof(shared::SegTriRecord, x));
static_assert(offsetof(SegTriHit, z) == offsetof(shared::SegTriRecord, z));
static_assert(offsetof(SegTriHit, r_end) == offsetof(shared::SegTriRecord, r_end));
static_assert(offsetof(SegTriHit, z_end) == offsetof(shared::SegTriRecord, z_end));
static_assert(sizeof(Segment3D) == 24 && offsetof(Segment3D, x1) == 12);
static_assert(sizeof(Triangle3D) == 36 && offsetof(Triangle3D, x1) == 12 && offsetof(Triangle3D, x2) == 24);
static_assert(static_cast<uint32_t>(SegTriKind::inside) == shared::SEGTRI_KIND_FIRST_HIT);
static_assert(static_cast<uint32_t>(SegTriKind::degenerate) == shared::SEGTRI_KIND_DEGENERATE);
static_assert(static_cast<uint32_t>(SegTriKind::coplanar_apart) == shared::SEGTRI_KIND_COPLANAR_APART);
static_assert(no_feature == shared::SEGTRI_NO_FEATURE);

inline SegTriHit to_public(const shared::SegTriRecord& record)
{
    SegTriHit hit;
    std::memcpy(&hit, &record, sizeof hit);
    return hit;
}

inline Hit2D to_public(const shared::Hit2DRecord& record)
{
    Hit2D hit;
    std::memcpy(&hit, &record, sizeof hit);
    return hit;
}

// Throws Error(invalid_input) for NaN or Inf coordinates ("A[12].y1 is NaN")
// or more than 2^32 - 1 elements in a set.
void validate(const Seg2DQuery& query);
// The same for 3D: "segments[3].z1 is NaN", "triangles[7].y2 is infinite".
void validate(const SegTriQuery& query);

} // namespace vkisect::detail
