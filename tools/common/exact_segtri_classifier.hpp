// The exact 3D segment / ray x triangle classifier behind the oracles
// (tools/common/exact_segtri.hpp: 128-bit integers; exact_oracle_3d.hpp:
// CGAL's exact rationals), written once for any exact number type T:
// orientation predicates, no rounding, independent of vkisect's float and
// exact methods. Reach supplies ray_reach(p0, d, v0, v1, v2): a factor K >= 1
// such that the ray meets the triangle's hull (where it is degenerate or
// coplanar) only within p0 + [0, K] d.
#pragma once

#include "exact_segtri.hpp"

#include <algorithm>

namespace vkisect::tools::detail {

template <class T, class Reach> struct ExactSegTriClassifier {
    struct V3 {
        T x, y, z;
        friend V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
        friend V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
        friend V3 operator*(V3 a, T k) { return {a.x * k, a.y * k, a.z * k}; }
    };
    struct V2 {
        T x, y;
    };

    static bool is_zero(V3 a) { return a.x == 0 && a.y == 0 && a.z == 0; }
    static T dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
    static V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
    static int sign(T v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }
    static T abs_value(T v) { return v < 0 ? -v : v; }

    // 2D, in the projection dropping axis k.
    static V2 project(V3 p, int k) { return k == 0 ? V2{p.y, p.z} : (k == 1 ? V2{p.x, p.z} : V2{p.x, p.y}); }
    static T orient(V2 a, V2 b, V2 c) { return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x); }

    static bool in_box(V2 a, V2 b, V2 p)
    {
        return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
               p.y <= std::max(a.y, b.y);
    }

    // Closed 2D segments [a, b] and [c, d] share a point.
    static bool segments_meet_2d(V2 a, V2 b, V2 c, V2 d)
    {
        int o1 = sign(orient(a, b, c));
        int o2 = sign(orient(a, b, d));
        int o3 = sign(orient(c, d, a));
        int o4 = sign(orient(c, d, b));
        if (o1 * o2 < 0 && o3 * o4 < 0) {
            return true;
        }
        return (o1 == 0 && in_box(a, b, c)) || (o2 == 0 && in_box(a, b, d)) || (o3 == 0 && in_box(c, d, a)) ||
               (o4 == 0 && in_box(c, d, b));
    }

    // Closed triangle (a, b, c) of non-zero area contains p.
    static bool in_triangle_2d(V2 p, V2 a, V2 b, V2 c)
    {
        int s0 = sign(orient(a, b, p));
        int s1 = sign(orient(b, c, p));
        int s2 = sign(orient(c, a, p));
        return (s0 >= 0 && s1 >= 0 && s2 >= 0) || (s0 <= 0 && s1 <= 0 && s2 <= 0);
    }

    static int largest_axis(V3 n)
    {
        T ax = abs_value(n.x), ay = abs_value(n.y), az = abs_value(n.z);
        return (ax >= ay && ax >= az) ? 0 : (ay >= az ? 1 : 2);
    }

    // Locates the point P = ps / scale (scale > 0) of the plane of (v0, v1, v2)
    // with normal n: the signs of the three edge functions, each proportional to
    // one barycentric coordinate.
    static ExactSegTri locate(V3 ps, T scale, V3 v0, V3 v1, V3 v2, V3 n, SegTriKind miss)
    {
        T e01 = dot(n, cross(v1 - v0, ps - v0 * scale)); // proportional to t
        T e12 = dot(n, cross(v2 - v1, ps - v1 * scale)); // to 1 - s - t
        T e20 = dot(n, cross(v0 - v2, ps - v2 * scale)); // to s
        if (e01 < 0 || e12 < 0 || e20 < 0) {
            return {miss, no_feature};
        }
        int zeros = (e01 == 0) + (e12 == 0) + (e20 == 0);
        if (zeros == 0) {
            return {SegTriKind::inside, no_feature};
        }
        if (zeros == 1) {
            return {SegTriKind::edge, e01 == 0 ? 0u : (e12 == 0 ? 1u : 2u)};
        }
        // Vertex V0 lies on edges V2V0 and V0V1, V1 on V0V1 and V1V2, V2 on V1V2 and V2V0.
        return {SegTriKind::vertex, (e20 == 0 && e01 == 0) ? 0u : (e01 == 0 ? 1u : 2u)};
    }

    // Closed 3D segments [p0, p1] and [qa, qb] (either may be a point) share a point.
    static bool segments_meet_3d(V3 p0, V3 p1, V3 qa, V3 qb)
    {
        V3 d = p1 - p0;
        V3 e = qb - qa;
        V3 w = qa - p0;
        V3 c = cross(d, e);
        if (!is_zero(c)) {
            if (dot(w, c) != 0) {
                return false; // skew
            }
            // p0 + t d = qa + u e: t = (w x e).c / c.c, u = (w x d).c / c.c.
            T cc = dot(c, c);
            T tn = dot(cross(w, e), c);
            T un = dot(cross(w, d), c);
            return tn >= 0 && tn <= cc && un >= 0 && un <= cc;
        }
        if (is_zero(d) && is_zero(e)) {
            return is_zero(w);
        }
        V3 dir = is_zero(d) ? e : d;
        if (!is_zero(cross(w, dir))) {
            return false; // parallel lines, or a point off the other's line
        }
        // On one line: intervals of the positions along dir.
        T a0 = 0, a1 = dot(d, dir), b0 = dot(w, dir), b1 = dot(qb - p0, dir);
        return std::max(std::min(a0, a1), std::min(b0, b1)) <= std::min(std::max(a0, a1), std::max(b0, b1));
    }

    static ExactSegTri classify(V3 p0, V3 p1, V3 v0, V3 v1, V3 v2, bool ray)
    {
        V3 d = p1 - p0;
        // Where only meeting matters, a ray is the segment of its reach.
        V3 far = ray ? p0 + d * Reach::ray_reach(p0, d, v0, v1, v2) : p1;
        V3 n = cross(v1 - v0, v2 - v0);
        if (is_zero(n)) {
            // Degenerate: the hull of three collinear points is its longest edge.
            T l01 = dot(v1 - v0, v1 - v0), l02 = dot(v2 - v0, v2 - v0), l12 = dot(v2 - v1, v2 - v1);
            V3 qa = (l01 >= l02 && l01 >= l12) ? v0 : (l02 >= l12 ? v0 : v1);
            V3 qb = (l01 >= l02 && l01 >= l12) ? v1 : v2;
            bool meet = segments_meet_3d(p0, far, qa, qb);
            return {meet ? SegTriKind::degenerate : SegTriKind::disjoint, no_feature};
        }
        T o0 = dot(n, p0 - v0); // plane function at P0; at P0 + r d it is o0 + r den
        T den = dot(n, d);
        if (den == 0) {
            if (is_zero(d)) {
                return o0 != 0 ? ExactSegTri{SegTriKind::disjoint, no_feature}
                               : locate(p0, 1, v0, v1, v2, n, SegTriKind::coplanar_apart);
            }
            if (o0 != 0) {
                return {SegTriKind::parallel, no_feature};
            }
            int k = largest_axis(n);
            V2 a = project(v0, k), b = project(v1, k), c = project(v2, k);
            V2 s0 = project(p0, k), s1 = project(far, k);
            bool meet = in_triangle_2d(s0, a, b, c) || in_triangle_2d(s1, a, b, c) || segments_meet_2d(s0, s1, a, b) ||
                        segments_meet_2d(s0, s1, b, c) || segments_meet_2d(s0, s1, c, a);
            return {meet ? SegTriKind::coplanar : SegTriKind::coplanar_apart, no_feature};
        }
        // r = num / den with den > 0.
        T num = -o0;
        if (den < 0) {
            den = -den;
            num = -num;
        }
        if (num < 0 || (!ray && num > den)) {
            return {SegTriKind::disjoint, no_feature};
        }
        return locate(p0 * den + d * num, den, v0, v1, v2, n, SegTriKind::disjoint);
    }
};

} // namespace vkisect::tools::detail
