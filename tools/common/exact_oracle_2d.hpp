// An exact 2D oracle (header-only, needs CGAL), independent of vkisect's formulas: CGAL's exact
// kernel (Epeck: exact predicates and constructions) intersects the pair as
// given, in float32 coordinates read exactly, and its result is mapped to
// vkisect's kinds (shaders/common/seg2d_types.glsl):
//   no intersection: collinear (all four points on one line), parallel
//     (directions parallel, lines distinct), disjoint otherwise;
//   a point: touch if it is an endpoint of A or of B, cross otherwise;
//   a segment: overlap.
// A zero-length segment (or a ray with a zero direction) is a point: touch
// where it lies on the other, collinear where it lies on the other's line
// only, disjoint otherwise.
#pragma once

#include <vkisect/seg2d.hpp>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <limits>
#include <optional>

namespace vkisect::tools {

struct OracleAnswer {
    Kind2D kind = Kind2D::disjoint;
    // For cross and touch: the point, and which endpoints it is.
    std::optional<CGAL::Exact_predicates_exact_constructions_kernel::Point_2> point;
    bool at_p0 = false, at_p1 = false, at_q0 = false, at_q1 = false;
};

inline OracleAnswer exact_oracle_2d(const Segment2D& a, const Segment2D& b, bool a_ray)
{
    using K = CGAL::Exact_predicates_exact_constructions_kernel;
    const K::Point_2 p0(a.x0, a.y0), p1(a.x1, a.y1), q0(b.x0, b.y0), q1(b.x1, b.y1);
    OracleAnswer answer;
    auto at_point = [&](const K::Point_2& x, Kind2D interior) {
        answer.point = x;
        answer.at_p0 = x == p0;
        answer.at_p1 = !a_ray && x == p1;
        answer.at_q0 = x == q0;
        answer.at_q1 = x == q1;
        answer.kind = (answer.at_p0 || answer.at_p1 || answer.at_q0 || answer.at_q1) ? Kind2D::touch : interior;
    };
    const bool a_point = p0 == p1;
    const bool b_point = q0 == q1;
    if (a_point && b_point) {
        if (p0 == q0) {
            at_point(p0, Kind2D::touch);
        }
        return answer;
    }
    if (a_point || b_point) {
        const K::Point_2 x = a_point ? p0 : q0;
        const K::Point_2 l0 = a_point ? q0 : p0;
        const K::Point_2 l1 = a_point ? q1 : p1;
        if (!CGAL::collinear(l0, l1, x)) {
            return answer;
        }
        const bool on = (b_point && a_ray) ? K::Ray_2(l0, l1).has_on(x) : K::Segment_2(l0, l1).has_on(x);
        if (on) {
            at_point(x, Kind2D::touch);
        } else {
            answer.kind = Kind2D::collinear;
        }
        return answer;
    }
    const K::Segment_2 sb(q0, q1);
    auto result = a_ray ? CGAL::intersection(K::Ray_2(p0, p1), sb) : CGAL::intersection(K::Segment_2(p0, p1), sb);
    if (result) {
        if (const K::Point_2* x = boost::get<K::Point_2>(&*result)) {
            at_point(*x, Kind2D::cross);
        } else {
            answer.kind = Kind2D::overlap;
        }
        return answer;
    }
    if (CGAL::collinear(p0, p1, q0) && CGAL::collinear(p0, p1, q1)) {
        answer.kind = Kind2D::collinear;
    } else if (CGAL::determinant(p1 - p0, q1 - q0) == 0) {
        answer.kind = Kind2D::parallel;
    }
    return answer;
}

// The exact parameter along A of the point where the lines of A and B meet,
// t = cross(q0 - p0, s) / cross(r, s) with r = p1 - p0, s = q1 - q0, on the
// rationals, rounded to double; NaN where the lines are parallel or one
// (cross(r, s) == 0).
inline double exact_parameter_2d(const Segment2D& a, const Segment2D& b)
{
    using FT = CGAL::Exact_predicates_exact_constructions_kernel::FT;
    const FT rx = FT(a.x1) - FT(a.x0), ry = FT(a.y1) - FT(a.y0);
    const FT sx = FT(b.x1) - FT(b.x0), sy = FT(b.y1) - FT(b.y0);
    const FT qx = FT(b.x0) - FT(a.x0), qy = FT(b.y0) - FT(a.y0);
    const FT d = rx * sy - ry * sx;
    if (d == 0) {
        return std::numeric_limits<double>::quiet_NaN();
    }
    return CGAL::to_double((qx * sy - qy * sx) / d);
}

} // namespace vkisect::tools
