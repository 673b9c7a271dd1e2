// vkisect: 3D segment (or ray) x triangle, parametric plane coordinates.
//
// Source: the project's seed document, after D. Sunday, "Intersections of
// Rays and Triangles (3D)" (geomalgorithms.com, algorithm 6). Segment S runs
// from P0 to P1, triangle T has vertices V0, V1, V2, u = V1 - V0, v = V2 - V0,
// n = u x v:
//  1. plane hit  r = n.(V0 - P0) / n.(P1 - P0),  P = P0 + r (P1 - P0);
//  2. w = P - V0 and, from the five dot products uu, uv, vv, wu, wv over the
//     one shared denominator D = uv^2 - uu vv,
//         s = (uv wv - vv wu) / D,   t = (uv wu - uu wv) / D,
//     so that P = V0 + s u + t v;
//  3. inside when s >= 0, t >= 0, s + t <= 1; on edge V2V0 when s = 0, on
//     V0V1 when t = 0, on V1V2 when s + t = 1; on a vertex when two hold.
// Special cases: a segment parallel to the plane misses unless it lies in
// it; one in the plane is clipped against the triangle (kind coplanar, the
// shared part's start and end). A degenerate triangle (n = 0, or D rounding
// to 0) is the segment or point it collapses to, and the test is a 3D
// segment x segment test against it (kind degenerate). A zero-length segment
// is a point: in the plane it is located like a plane hit with r = 0.
//
// Shared by the compute shaders and the C++ reference (see seg2d_types.glsl
// for the language subset). Contracts:
// - Decisions never divide: r is tested as num against den, s and t as their
//   numerators against D, after normalising the sign of each denominator.
//   Every deciding value is `precise`.
// - The point P is the seed's P0 + r (P1 - P0) with r rounded, so s and t
//   carry that rounding: a segment aimed exactly at an edge or vertex may be
//   classified inside or miss both neighbours (ACCURACY.md measures how
//   often). Where num is 0 or equal to den, r is exactly 0 or 1 and P is the
//   input endpoint bit for bit, so endpoints on the plane are located exactly.
// - GPU division is accurate to 2.5 ULP in Vulkan, so on devices whose
//   division is not correctly rounded, r (hence P, s, t) may differ from the
//   C++ reference in the last bits and a boundary case may change kind.
// - No loops: llvmpipe counts every loop iteration of an invocation against
//   one limit (host/src/pair_tiling.hpp).
// - Inputs must be finite (the host rejects NaN and Inf before dispatch).

#ifndef VKISECT_SEGTRI_GLSL
#define VKISECT_SEGTRI_GLSL

// The 3D decisions are float32 (exact 3D decisions are not built yet), so the
// 3D kernels hold no 2D exact stage and need no shaderFloat64.
#if !defined(__cplusplus) && !defined(SEG2D_PRECISION_FLOAT)
#define SEG2D_PRECISION_FLOAT
#endif
#include "seg2d.glsl"
#include "segtri_types.glsl"

// Written out: built-in dot and cross may be evaluated with fused operations.
float segtri_dot(vec3 a, vec3 b)
{
    precise float c = a.x * b.x + a.y * b.y + a.z * b.z;
    return c;
}

// Component k of this cross product is, operation for operation, the 2D
// cross product of segtri_project(a, k) and segtri_project(b, k).
vec3 segtri_cross(vec3 a, vec3 b)
{
    precise float cx = a.y * b.z - a.z * b.y;
    precise float cy = a.z * b.x - a.x * b.z;
    precise float cz = a.x * b.y - a.y * b.x;
    return vec3(cx, cy, cz);
}

bool segtri_is_zero(vec3 a)
{
    return a.x == 0.0f && a.y == 0.0f && a.z == 0.0f;
}

// Drops axis k, keeping the cyclic order: k = 0 -> (y, z), 1 -> (z, x), 2 -> (x, y).
vec2 segtri_project(vec3 p, uint k)
{
    return k == 0u ? vec2(p.y, p.z) : (k == 1u ? vec2(p.z, p.x) : vec2(p.x, p.y));
}

uint segtri_largest_axis(vec3 a)
{
    vec3 m = abs(a);
    return (m.x >= m.y && m.x >= m.z) ? 0u : (m.y >= m.z ? 1u : 2u);
}

uint segtri_smallest_axis(vec3 a)
{
    vec3 m = abs(a);
    return (m.x <= m.y && m.x <= m.z) ? 0u : (m.y <= m.z ? 1u : 2u);
}

// A triangle's edge vectors, normal, and the dot products that do not depend
// on the point: the shared denominator D is computed once here.
struct SegTriFrame {
    vec3 u;
    vec3 v;
    vec3 n;
    float uu;
    float uv;
    float vv;
    float D;
};

SegTriFrame segtri_frame(vec3 v0, vec3 v1, vec3 v2)
{
    SegTriFrame f;
    precise vec3 u = v1 - v0;
    precise vec3 v = v2 - v0;
    precise float uu = segtri_dot(u, u);
    precise float uv = segtri_dot(u, v);
    precise float vv = segtri_dot(v, v);
    precise float D = uv * uv - uu * vv;
    f.u = u;
    f.v = v;
    f.n = segtri_cross(u, v);
    f.uu = uu;
    f.uv = uv;
    f.vv = vv;
    f.D = D;
    return f;
}

bool segtri_frame_is_degenerate(SegTriFrame f)
{
    return segtri_is_zero(f.n) || f.D == 0.0f;
}

// The barycentric numerators of a point p of the plane (seed step 2), signs
// normalised so that d = |D| >= 0: s = sn / d, t = tn / d, s + t = stn / d.
struct SegTriCoords {
    float sn;
    float tn;
    float stn;
    float d;
};

SegTriCoords segtri_coords(SegTriFrame f, vec3 v0, vec3 p)
{
    precise vec3 w = p - v0;
    precise float wu = segtri_dot(w, f.u);
    precise float wv = segtri_dot(w, f.v);
    precise float sn = f.uv * wv - f.vv * wu;
    precise float tn = f.uv * wu - f.uu * wv;
    float sign_d = f.D < 0.0f ? -1.0f : 1.0f; // exact: a sign flip
    SegTriCoords c;
    c.sn = sn * sign_d;
    c.tn = tn * sign_d;
    precise float stn = c.sn + c.tn;
    c.stn = stn;
    c.d = f.D * sign_d;
    return c;
}

// Whether the point lies in the closed triangle (seed step 3).
bool segtri_coords_inside(SegTriCoords c)
{
    return c.sn >= 0.0f && c.tn >= 0.0f && c.stn <= c.d;
}

// Where a point of the triangle's plane lies (seed steps 2 and 3).
struct SegTriLocation {
    uint kind;    // SEGTRI_KIND_INSIDE, _EDGE, _VERTEX, or _DISJOINT outside
    uint feature; // edge or vertex index, SEGTRI_NO_FEATURE otherwise
    float s;
    float t;
};

SegTriLocation segtri_locate(SegTriFrame f, vec3 v0, vec3 p)
{
    SegTriCoords c = segtri_coords(f, v0, p);
    float sn = c.sn;
    float tn = c.tn;
    float stn = c.stn;
    float d = c.d;
    SegTriLocation loc;
    loc.kind = SEGTRI_KIND_DISJOINT;
    loc.feature = SEGTRI_NO_FEATURE;
    loc.s = seg2d_ratio(sn, d);
    loc.t = seg2d_ratio(tn, d);
    if (!segtri_coords_inside(c)) {
        return loc;
    }
    bool on_v2v0 = sn == 0.0f;
    bool on_v0v1 = tn == 0.0f;
    bool on_v1v2 = stn == d;
    uint on = (on_v2v0 ? 1u : 0u) + (on_v0v1 ? 1u : 0u) + (on_v1v2 ? 1u : 0u);
    if (on == 0u) {
        loc.kind = SEGTRI_KIND_INSIDE;
    } else if (on == 1u) {
        loc.kind = SEGTRI_KIND_EDGE;
        loc.feature = on_v0v1 ? 0u : (on_v1v2 ? 1u : 2u);
    } else {
        // Two of three (three needs D = 0, excluded by the caller).
        loc.kind = SEGTRI_KIND_VERTEX;
        // s and t are then exactly the vertex's (0 or 1): adding tn = 0 or sn = 0 is exact.
        loc.feature = (on_v2v0 && on_v0v1) ? 0u : (on_v0v1 ? 1u : 2u);
    }
    return loc;
}

SegTriRecord segtri_no_hit(uint kind)
{
    SegTriRecord h;
    h.seg = 0u;
    h.tri = 0u;
    h.kind = kind;
    h.feature = SEGTRI_NO_FEATURE;
    h.r = 0.0f;
    h.s = 0.0f;
    h.t = 0.0f;
    h.x = 0.0f;
    h.y = 0.0f;
    h.z = 0.0f;
    h.r_end = 0.0f;
    h.s_end = 0.0f;
    h.t_end = 0.0f;
    h.x_end = 0.0f;
    h.y_end = 0.0f;
    h.z_end = 0.0f;
    return h;
}

// h with the end of its shared part set to (r, s, t, p).
SegTriRecord segtri_with_end(SegTriRecord h, float r, float s, float t, vec3 p)
{
    h.r_end = r;
    h.s_end = s;
    h.t_end = t;
    h.x_end = p.x;
    h.y_end = p.y;
    h.z_end = p.z;
    return h;
}

// A one-point hit: the *_end fields repeat the point.
SegTriRecord segtri_point_hit(uint kind, uint feature, float r, float s, float t, vec3 p)
{
    SegTriRecord h = segtri_no_hit(kind);
    h.feature = feature;
    h.r = r;
    h.s = s;
    h.t = t;
    h.x = p.x;
    h.y = p.y;
    h.z = p.z;
    return segtri_with_end(h, r, s, t, p);
}

// The 3D point of a 2D hit parameter pair (t along P0P1, u along QaQb):
// an input point where the parameter is exactly 0 or 1.
vec3 segtri_point_of(vec3 p0, vec3 p1, vec3 qa, vec3 qb, float t, float u)
{
    precise vec3 d = p1 - p0;
    precise vec3 p = p0 + t * d;
    return t == 0.0f ? p0 : (t == 1.0f ? p1 : (u == 0.0f ? qa : (u == 1.0f ? qb : p)));
}

// The shared part of a segment with a triangle, as the parameter range
// [lo, hi] along the segment and its end points.
struct SegTriSpan {
    bool found;
    float lo;
    float hi;
    vec3 lo_point;
    vec3 hi_point;
};

SegTriSpan segtri_span_add(SegTriSpan span, float r, vec3 p)
{
    if (!span.found || r < span.lo) {
        span.lo = r;
        span.lo_point = p;
    }
    if (!span.found || r > span.hi) {
        span.hi = r;
        span.hi_point = p;
    }
    span.found = true;
    return span;
}

// Adds the hit of the projected segment with the projected edge (qa, qb).
SegTriSpan segtri_span_add_edge(SegTriSpan span, vec3 p0, vec3 p1, vec3 qa, vec3 qb, uint k, bool ray)
{
    Hit2DRecord e = seg2d_intersect(segtri_project(p0, k), segtri_project(p1, k), segtri_project(qa, k),
                                    segtri_project(qb, k), ray, false);
    if (seg2d_is_hit(e.kind)) {
        span = segtri_span_add(span, e.t, segtri_point_of(p0, p1, qa, qb, e.t, e.u));
        span = segtri_span_add(span, e.t_end, segtri_point_of(p0, p1, qa, qb, e.t_end, e.u_end));
    }
    return span;
}

// Whether 2D point p lies in the closed 2D triangle (a, b, c) of non-zero area.
bool segtri_in_triangle_2d(vec2 p, vec2 a, vec2 b, vec2 c)
{
    precise vec2 ab = b - a;
    precise vec2 bc = c - b;
    precise vec2 ca = a - c;
    precise vec2 ap = p - a;
    precise vec2 bp = p - b;
    precise vec2 cp = p - c;
    float o0 = seg2d_cross(ab, ap);
    float o1 = seg2d_cross(bc, bp);
    float o2 = seg2d_cross(ca, cp);
    return (o0 >= 0.0f && o1 >= 0.0f && o2 >= 0.0f) || (o0 <= 0.0f && o1 <= 0.0f && o2 <= 0.0f);
}

// A segment of positive length in the triangle's plane: clipped against the
// triangle in the projection that drops the normal's largest axis (an affine
// bijection of the plane, so parameters along the segment are unchanged).
// The shared part's ends are segment ends inside the triangle or crossings of
// the three edges, found with the 2D test.
SegTriRecord segtri_coplanar(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, bool ray)
{
    uint k = segtri_largest_axis(f.n);
    vec2 a = segtri_project(v0, k);
    vec2 b = segtri_project(v1, k);
    vec2 c = segtri_project(v2, k);
    SegTriSpan span;
    span.found = false;
    span.lo = 0.0f;
    span.hi = 0.0f;
    span.lo_point = p0;
    span.hi_point = p0;
    if (segtri_in_triangle_2d(segtri_project(p0, k), a, b, c)) {
        span = segtri_span_add(span, 0.0f, p0);
    }
    if (!ray && segtri_in_triangle_2d(segtri_project(p1, k), a, b, c)) {
        span = segtri_span_add(span, 1.0f, p1);
    }
    span = segtri_span_add_edge(span, p0, p1, v0, v1, k, ray);
    span = segtri_span_add_edge(span, p0, p1, v1, v2, k, ray);
    span = segtri_span_add_edge(span, p0, p1, v2, v0, k, ray);
    if (!span.found) {
        return segtri_no_hit(SEGTRI_KIND_COPLANAR_APART);
    }
    SegTriLocation lo = segtri_locate(f, v0, span.lo_point);
    SegTriLocation hi = segtri_locate(f, v0, span.hi_point);
    SegTriRecord h = segtri_point_hit(SEGTRI_KIND_COPLANAR, SEGTRI_NO_FEATURE, span.lo, lo.s, lo.t, span.lo_point);
    return segtri_with_end(h, span.hi, hi.s, hi.t, span.hi_point);
}

// 3D segment (or ray, or point) [p0, p1] x segment (or point) [qa, qb],
// reduced to the 2D test in a projection that keeps both: the lines must be
// coplanar (cross products decide, exactly where they are exact); then the
// axis dropped is the largest of d x e, or for parallel lines and points the
// smallest of the common direction. Returns the 2D record (t along p0p1, u
// along qaqb); kind disjoint where they are skew or apart.
Hit2DRecord segtri_segment_segment(vec3 p0, vec3 p1, vec3 qa, vec3 qb, bool ray)
{
    precise vec3 d = p1 - p0;
    precise vec3 e = qb - qa;
    precise vec3 w = qa - p0;
    vec3 c = segtri_cross(d, e);
    bool coplanar;
    uint k;
    if (!segtri_is_zero(c)) {
        coplanar = segtri_dot(w, c) == 0.0f;
        k = segtri_largest_axis(c);
    } else if (segtri_is_zero(d) && segtri_is_zero(e)) {
        coplanar = segtri_is_zero(w);
        k = 2u;
    } else {
        vec3 dir = segtri_is_zero(d) ? e : d;
        coplanar = segtri_is_zero(segtri_cross(w, dir));
        k = segtri_smallest_axis(dir);
    }
    Hit2DRecord h = seg2d_intersect(segtri_project(p0, k), segtri_project(p1, k), segtri_project(qa, k),
                                    segtri_project(qb, k), ray, false);
    if (!coplanar) {
        h.kind = SEG2D_KIND_DISJOINT;
    }
    return h;
}

// A degenerate triangle: the segment between its two farthest vertices (its
// longest edge), or a point. s and t place each reported point on that edge,
// so that P = V0 + s u + t v still holds.
SegTriRecord segtri_degenerate(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, bool ray)
{
    precise vec3 w12 = v2 - v1;
    precise float ww = segtri_dot(w12, w12);
    // Edge 0 = V0V1, 2 = V0V2 (as V0 -> V2), 1 = V1V2.
    uint edge = (f.uu >= f.vv && f.uu >= ww) ? 0u : (f.vv >= ww ? 2u : 1u);
    vec3 qa = edge == 1u ? v1 : v0;
    vec3 qb = edge == 0u ? v1 : v2;
    Hit2DRecord e = segtri_segment_segment(p0, p1, qa, qb, ray);
    if (!seg2d_is_hit(e.kind)) {
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    float s0 = edge == 0u ? e.u : (edge == 1u ? 1.0f - e.u : 0.0f);
    float t0 = edge == 0u ? 0.0f : e.u;
    float s1 = edge == 0u ? e.u_end : (edge == 1u ? 1.0f - e.u_end : 0.0f);
    float t1 = edge == 0u ? 0.0f : e.u_end;
    SegTriRecord h = segtri_point_hit(SEGTRI_KIND_DEGENERATE, SEGTRI_NO_FEATURE, e.t, s0, t0,
                                      segtri_point_of(p0, p1, qa, qb, e.t, e.u));
    return segtri_with_end(h, e.t_end, s1, t1, segtri_point_of(p0, p1, qa, qb, e.t_end, e.u_end));
}

// Seed step 1 for a non-degenerate triangle: the plane hit of S's line with
// den = n.(P1 - P0) and num = n.(V0 - P0), signs normalised so that den >= 0
// (den == 0: S is parallel to the plane, or a point), the parameter r and
// the point P (an input endpoint where num is 0 or den).
struct SegTriCrossing {
    float num;
    float den;
    float r;
    vec3 p;
};

SegTriCrossing segtri_crossing(SegTriFrame f, vec3 v0, vec3 p0, vec3 p1, vec3 d)
{
    precise vec3 pv = v0 - p0;
    precise float num = segtri_dot(f.n, pv);
    precise float den = segtri_dot(f.n, d);
    float sign_den = den < 0.0f ? -1.0f : 1.0f; // exact: a sign flip
    SegTriCrossing c;
    c.num = num * sign_den;
    c.den = den * sign_den;
    c.r = seg2d_ratio(c.num, c.den);
    precise vec3 at = p0 + c.r * d;
    c.p = c.num == 0.0f ? p0 : (c.num == c.den ? p1 : at);
    return c;
}

// Whether the crossing lies on S (a ray: r >= 0); false where den == 0.
bool segtri_crossing_on_segment(SegTriCrossing c, bool ray)
{
    return c.den != 0.0f && c.num >= 0.0f && (ray || c.num <= c.den);
}

// The hit decision without branches, for the kernels' first pass over every
// pair: a non-degenerate triangle whose plane S's line crosses. Equal to
// segtri_is_hit(segtri_intersect(...).kind) for every pair that is not
// segtri_needs_full_test; false for those.
bool segtri_crosses_inside(SegTriFrame f, vec3 v0, SegTriCrossing c, bool ray)
{
    return !segtri_frame_is_degenerate(f) && segtri_crossing_on_segment(c, ray) &&
           segtri_coords_inside(segtri_coords(f, v0, c.p));
}

// The pairs segtri_crosses_inside does not decide: a degenerate triangle, or
// a segment (or point) in the plane (den == 0 and num == 0). A segment
// parallel to the plane and off it (den == 0, num != 0) misses.
bool segtri_needs_full_test(SegTriFrame f, SegTriCrossing c)
{
    return segtri_frame_is_degenerate(f) || (c.den == 0.0f && c.num == 0.0f);
}

// Classifies S = [p0, p1] (when ray: from p0 through p1, r >= 0) against the
// triangle (v0, v1, v2). seg and tri are left 0 for the caller. For kinds
// below SEGTRI_KIND_FIRST_HIT every parameter is 0.
SegTriRecord segtri_intersect(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray)
{
    SegTriFrame f = segtri_frame(v0, v1, v2);
    if (segtri_frame_is_degenerate(f)) {
        return segtri_degenerate(p0, p1, v0, v1, v2, f, ray);
    }
    precise vec3 d = p1 - p0;
    SegTriCrossing c = segtri_crossing(f, v0, p0, p1, d);
    float num = c.num;
    if (c.den != 0.0f) {
        // Seed step 1: the segment's line crosses the plane.
        if (!segtri_crossing_on_segment(c, ray)) {
            return segtri_no_hit(SEGTRI_KIND_DISJOINT);
        }
        SegTriLocation loc = segtri_locate(f, v0, c.p);
        if (loc.kind == SEGTRI_KIND_DISJOINT) {
            return segtri_no_hit(SEGTRI_KIND_DISJOINT);
        }
        return segtri_point_hit(loc.kind, loc.feature, c.r, loc.s, loc.t, c.p);
    }
    if (segtri_is_zero(d)) {
        // A point: off the plane it misses; in it, it is located like a plane hit.
        if (num != 0.0f) {
            return segtri_no_hit(SEGTRI_KIND_DISJOINT);
        }
        SegTriLocation loc = segtri_locate(f, v0, p0);
        if (loc.kind == SEGTRI_KIND_DISJOINT) {
            return segtri_no_hit(SEGTRI_KIND_COPLANAR_APART);
        }
        return segtri_point_hit(loc.kind, loc.feature, 0.0f, loc.s, loc.t, p0);
    }
    if (num != 0.0f) {
        return segtri_no_hit(SEGTRI_KIND_PARALLEL);
    }
    return segtri_coplanar(p0, p1, v0, v1, v2, f, ray);
}

bool segtri_is_hit(uint kind)
{
    return kind >= SEGTRI_KIND_FIRST_HIT;
}

// Whether hit h replaces `best` as the closest: a hit with a smaller r
// (pairs are visited in triangle order, so ties keep the smaller index).
bool segtri_is_closer(SegTriRecord h, SegTriRecord best)
{
    return segtri_is_hit(h.kind) && (!segtri_is_hit(best.kind) || h.r < best.r);
}

// The same order for pairs visited in any order (BVH traversal): a smaller
// r, or an equal r and a smaller triangle index (h.tri and best.tri set).
bool segtri_is_closer_any_order(SegTriRecord h, SegTriRecord best)
{
    return segtri_is_hit(h.kind) &&
           (!segtri_is_hit(best.kind) || h.r < best.r || (h.r == best.r && h.tri < best.tri));
}

#endif
