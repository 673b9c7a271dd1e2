// An exact 3D oracle for any finite float32 input (header-only, needs CGAL):
// the classifier of exact_segtri_classifier.hpp (orientation predicates,
// independent of vkisect's formulas) on CGAL's exact rationals, every float32
// coordinate read exactly. Same kinds and features as exact_segtri.hpp,
// without its integer limit.
#pragma once

#include "exact_segtri_classifier.hpp"

#include <CGAL/Exact_rational.h>

#include <limits>

namespace vkisect::tools {

namespace detail {

struct RationalReach;
using RationalClassifier = ExactSegTriClassifier<CGAL::Exact_rational, RationalReach>;

// K = max(1, the largest parameter along d of a triangle vertex): the hull
// of the vertices lies at parameters <= K, so a ray meets it within [0, K].
struct RationalReach {
    using V3 = RationalClassifier::V3;
    static CGAL::Exact_rational ray_reach(V3 p0, V3 d, V3 v0, V3 v1, V3 v2)
    {
        CGAL::Exact_rational dd = RationalClassifier::dot(d, d);
        if (dd == 0) {
            return 1;
        }
        CGAL::Exact_rational k = 1;
        for (V3 v : {v0, v1, v2}) {
            CGAL::Exact_rational t = RationalClassifier::dot(v - p0, d) / dd;
            k = t > k ? t : k;
        }
        return k;
    }
};

inline RationalClassifier::V3 rational_point(float x, float y, float z)
{
    return {CGAL::Exact_rational(static_cast<double>(x)), CGAL::Exact_rational(static_cast<double>(y)),
            CGAL::Exact_rational(static_cast<double>(z))};
}

} // namespace detail

// The exact kind and feature of the pair (coordinates finite).
inline ExactSegTri exact_oracle_3d(const Segment3D& segment, const Triangle3D& triangle, bool ray)
{
    using detail::rational_point;
    return detail::RationalClassifier::classify(
        rational_point(segment.x0, segment.y0, segment.z0), rational_point(segment.x1, segment.y1, segment.z1),
        rational_point(triangle.x0, triangle.y0, triangle.z0), rational_point(triangle.x1, triangle.y1, triangle.z1),
        rational_point(triangle.x2, triangle.y2, triangle.z2), ray);
}

// The exact parameter at which the segment's line crosses the triangle's
// plane, r = n.(V0 - P0) / n.(P1 - P0) with n = (V1 - V0) x (V2 - V0), on the
// rationals, rounded to double; NaN where the line does not cross the
// plane at one point (n.(P1 - P0) == 0).
inline double exact_plane_parameter_3d(const Segment3D& segment, const Triangle3D& triangle)
{
    using detail::rational_point;
    using C = detail::RationalClassifier;
    const C::V3 p0 = rational_point(segment.x0, segment.y0, segment.z0);
    const C::V3 p1 = rational_point(segment.x1, segment.y1, segment.z1);
    const C::V3 v0 = rational_point(triangle.x0, triangle.y0, triangle.z0);
    const C::V3 n = C::cross(rational_point(triangle.x1, triangle.y1, triangle.z1) - v0,
                             rational_point(triangle.x2, triangle.y2, triangle.z2) - v0);
    const CGAL::Exact_rational den = C::dot(n, p1 - p0);
    if (den == 0) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return CGAL::to_double(C::dot(n, v0 - p0) / den);
}

} // namespace vkisect::tools
