// An exact 2D classification in 64-bit integer arithmetic, written
// independently of shaders/common/seg2d.glsl: segment pairs are decided with
// orientation predicates (the sign of a 2x2 determinant), rays with exact
// rational comparisons. Valid for integer coordinates of magnitude < 2^30.
#pragma once

#include <vkisect/seg2d.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace vkisect::test {

struct IPoint {
    int64_t x, y;
};

inline IPoint operator-(IPoint a, IPoint b) { return {a.x - b.x, a.y - b.y}; }
inline bool operator==(IPoint a, IPoint b) { return a.x == b.x && a.y == b.y; }
inline int64_t cross(IPoint a, IPoint b) { return a.x * b.y - a.y * b.x; }
inline int64_t dot(IPoint a, IPoint b) { return a.x * b.x + a.y * b.y; }
// > 0 if c is left of the directed line a -> b, 0 if on it.
inline int sign_orient(IPoint a, IPoint b, IPoint c)
{
    int64_t v = cross(b - a, c - a);
    return (v > 0) - (v < 0);
}

// Is c on the closed segment [a, b] (a != b), given that it is on its line?
inline bool within_segment(IPoint a, IPoint b, IPoint c)
{
    return std::min(a.x, b.x) <= c.x && c.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= c.y &&
           c.y <= std::max(a.y, b.y);
}

inline IPoint to_int(float x, float y) { return {static_cast<int64_t>(x), static_cast<int64_t>(y)}; }

// Expected kind of A = s (a ray if a_ray) against B = o. Conventions, as
// documented in vkisect/seg2d.hpp: a zero-length segment is a point; two
// distinct points are disjoint; a point off the other's line is disjoint, on
// its line but outside it collinear.
inline Kind2D oracle_kind(const Segment2D& sa, const Segment2D& sb, bool a_ray)
{
    IPoint p0 = to_int(sa.x0, sa.y0), p1 = to_int(sa.x1, sa.y1);
    IPoint q0 = to_int(sb.x0, sb.y0), q1 = to_int(sb.x1, sb.y1);
    bool a_point = p0 == p1;
    bool b_point = q0 == q1;
    if (a_point && b_point) {
        return p0 == q0 ? Kind2D::touch : Kind2D::disjoint;
    }
    if (a_point) {
        if (sign_orient(q0, q1, p0) != 0) {
            return Kind2D::disjoint;
        }
        return within_segment(q0, q1, p0) ? Kind2D::touch : Kind2D::collinear;
    }
    IPoint r = p1 - p0;
    if (b_point) {
        if (sign_orient(p0, p1, q0) != 0) {
            return Kind2D::disjoint;
        }
        bool on = a_ray ? dot(q0 - p0, r) >= 0 : within_segment(p0, p1, q0);
        return on ? Kind2D::touch : Kind2D::collinear;
    }
    IPoint s = q1 - q0;
    if (cross(r, s) == 0) {
        if (sign_orient(p0, p1, q0) != 0) {
            return Kind2D::parallel;
        }
        // On one line: positions along r of B's ends; A is [0, r.r] or [0, inf).
        int64_t e0 = dot(q0 - p0, r), e1 = dot(q1 - p0, r);
        int64_t lo = std::max<int64_t>(0, std::min(e0, e1));
        int64_t hi = std::max(e0, e1);
        if (!a_ray) {
            hi = std::min(hi, dot(r, r));
        }
        return lo > hi ? Kind2D::collinear : (lo == hi ? Kind2D::touch : Kind2D::overlap);
    }
    if (!a_ray) {
        int o1 = sign_orient(p0, p1, q0), o2 = sign_orient(p0, p1, q1);
        int o3 = sign_orient(q0, q1, p0), o4 = sign_orient(q0, q1, p1);
        if (o1 * o2 > 0 || o3 * o4 > 0) {
            return Kind2D::disjoint;
        }
        return (o1 == 0 || o2 == 0 || o3 == 0 || o4 == 0) ? Kind2D::touch : Kind2D::cross;
    }
    // Ray: t = tn / d >= 0 and 0 <= u = un / d <= 1, compared exactly.
    int64_t d = cross(r, s), tn = cross(q0 - p0, s), un = cross(q0 - p0, r);
    if (d < 0) {
        d = -d;
        tn = -tn;
        un = -un;
    }
    if (tn < 0 || un < 0 || un > d) {
        return Kind2D::disjoint;
    }
    return (tn == 0 || un == 0 || un == d) ? Kind2D::touch : Kind2D::cross;
}

} // namespace vkisect::test
