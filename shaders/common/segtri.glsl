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
// for the language subset). Two precisions (QueryOptions::precision):
//
// Exact precision (segtri_intersect_exact). The seed's quantities are
// orientations of the input points: with n = u x v,
//     num = n.(V0 - P0) = orient3d(V0, V1, V2, P0)   (seed step 1's numerator),
//     den = n.(P1 - P0) = num + dn,  dn = n.(P1 - V0) = -orient3d(V0, V1, V2, P1),
// so r = num / den lies in [0, 1] where num and dn have den's sign or are 0
// (r = 0 or 1 exactly where one is 0). For the line of S and edge e = (Va, Vb)
// (V0V1, V1V2, V2V0), the signed volume
//     w_e = (P1 - P0).((Va - P0) x (Vb - P0)) = orient3d(Va, Vb, P1, P0)
// sums with the other two to den, and the plane hit's barycentric coordinates
// are w_e / den: the seed's t = w_0 / den (t = 0 on V0V1), s = w_2 / den,
// 1 - s - t = w_1 / den. So the hit lies in the closed triangle where every
// w_e has den's sign or is 0, and the w_e that are 0 name its edge (one) or
// vertex (two): the seed's step 3 decided on the input points. w_e depends
// only on the edge and S, and the triangle across the edge sees it with the
// opposite sign (Woop, Benthin and Wald 2013), so a segment through a shared
// edge or vertex meets every triangle there, and a closed mesh has no gap.
// Each sign is decided in float32 against a semi-static error bound (the filter,
// segtri_sides) and, within it, exactly (segtri_exact.glsl, C++ only;
// the GPU kernels return kind SEGTRI_KIND_UNDECIDED and the host decides).
// Where den is exactly 0 the segment is parallel, in the plane (clipped with
// the exact 2D test in a coordinate plane where the exact normal is not 0),
// a point, or the triangle degenerate (its exact normal 0: the exact 3D
// segment x segment test). Reported r, s, t are Sunday's (r = num / den and
// the seed's s, t of P), snapped to the kind (segtri_snap_coordinates).
//
// Float precision (segtri_intersect_float), the seed's method in float32:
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

#include "seg2d.glsl"
#include "segtri_types.glsl"
// The exact stage of the 3D decisions is C++ only (segtri_exact.glsl): the
// GPU kernels decide what exact precision's filter decides and return kind
// SEGTRI_KIND_UNDECIDED for the rest, which the host decides. GPU kernels
// pass SEGTRI_EXACT: compiled with -DSEGTRI_PRECISION_EXACT (and always
// without the 2D exact stage, -DSEG2D_PRECISION_FLOAT) they take exact
// precision's decisions, otherwise float precision's.
#if defined(__cplusplus)
#define SEGTRI_HAS_EXACT_STAGE
#include "segtri_exact.glsl"
#else
#if defined(SEGTRI_PRECISION_EXACT)
const bool SEGTRI_EXACT = true;
#else
const bool SEGTRI_EXACT = false;
#endif
#endif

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
    // For exact precision's filter (segtri_sides): the L1 norms of u, v and
    // of n's permanent (segtri_abs_cross(u, v)).
    float u_l1;
    float v_l1;
    float n_l1;
    float uu;
    float uv;
    float vv;
    float D;
};

// (|a.y b.z| + |a.z b.y|, ...): bounds |a x b| componentwise, and the error
// of a determinant with a x b in it (segtri_sides).
vec3 segtri_abs_cross(vec3 a, vec3 b)
{
    precise float cx = abs(a.y * b.z) + abs(a.z * b.y);
    precise float cy = abs(a.z * b.x) + abs(a.x * b.z);
    precise float cz = abs(a.x * b.y) + abs(a.y * b.x);
    return vec3(cx, cy, cz);
}

float segtri_l1(vec3 a)
{
    precise float l = abs(a.x) + abs(a.y) + abs(a.z);
    return l;
}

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
    f.u_l1 = segtri_l1(u);
    f.v_l1 = segtri_l1(v);
    f.n_l1 = segtri_l1(segtri_abs_cross(u, v));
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

// Whether segtri_locate's s and t for reporting need double: where D
// rounds to 0 (a triangle that exact precision keeps, however thin), or in
// exact precision where the frame's float32 products overflow (coordinates
// about 2^32 apart or more: D infinite or NaN, which may leave s or t a
// finite 0, or s or t infinite or NaN; float precision reports those as
// the GPU kernels compute them).
bool segtri_location_needs_double(SegTriFrame f, SegTriLocation loc, bool exact)
{
    const float largest = 3.40282347e38f;
    bool finite = abs(f.D) <= largest && abs(loc.s) <= largest && abs(loc.t) <= largest;
    return f.D == 0.0f || (exact && !finite);
}

// segtri_locate's s and t for a point p of the plane, for reporting: the
// seed's, or where segtri_location_needs_double the barycentric
// coordinates of p's projection along axis k (where the exact normal is
// not 0), computed in double.
SegTriLocation segtri_locate_reported(SegTriFrame f, vec3 v0, vec3 v1, vec3 v2, vec3 p, uint k, bool exact)
{
    SegTriLocation loc = segtri_locate(f, v0, p);
#if defined(SEGTRI_HAS_EXACT_STAGE)
    if (segtri_location_needs_double(f, loc, exact)) {
        dvec2 a = seg2d_exact_point(segtri_project(v0, k));
        dvec2 b = seg2d_exact_point(segtri_project(v1, k));
        dvec2 c = seg2d_exact_point(segtri_project(v2, k));
        dvec2 x = seg2d_exact_point(segtri_project(p, k));
        dvec2 ab = b - a;
        dvec2 ac = c - a;
        dvec2 ax = x - a;
        double area = ab.x * ac.y - ab.y * ac.x;
        double s_area = ax.x * ac.y - ax.y * ac.x;
        double t_area = ab.x * ax.y - ab.y * ax.x;
        loc.s = area == 0.0 ? 0.0f : float(s_area / area);
        loc.t = area == 0.0 ? 0.0f : float(t_area / area);
    }
#endif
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
SegTriSpan segtri_span_add_edge(SegTriSpan span, vec3 p0, vec3 p1, vec3 qa, vec3 qb, uint k, bool ray, bool exact)
{
    Hit2DRecord e = seg2d_intersect(segtri_project(p0, k), segtri_project(p1, k), segtri_project(qa, k),
                                    segtri_project(qb, k), ray, exact);
    if (seg2d_is_hit(e.kind)) {
        span = segtri_span_add(span, e.t, segtri_point_of(p0, p1, qa, qb, e.t, e.u));
        span = segtri_span_add(span, e.t_end, segtri_point_of(p0, p1, qa, qb, e.t_end, e.u_end));
    }
    return span;
}

// The sign of cross(b - a, c - a) (orient2d): in float32 (exact where its
// products are), or exactly (seg2d_exact.glsl).
int segtri_orient2d_sign(vec2 a, vec2 b, vec2 c, bool exact)
{
    int sign;
#if defined(SEGTRI_HAS_EXACT_STAGE)
    if (exact) {
        sign = seg2d_exact_sign(seg2d_exact_cross(a, b, a, c));
    } else
#endif
    {
        precise vec2 ab = b - a;
        precise vec2 ac = c - a;
        float o = seg2d_cross(ab, ac);
        sign = o > 0.0f ? 1 : (o < 0.0f ? -1 : 0);
    }
    return sign;
}

// Whether 2D point p lies in the closed 2D triangle (a, b, c) of non-zero area.
bool segtri_in_triangle_2d(vec2 p, vec2 a, vec2 b, vec2 c, bool exact)
{
    int o0 = segtri_orient2d_sign(a, b, p, exact);
    int o1 = segtri_orient2d_sign(b, c, p, exact);
    int o2 = segtri_orient2d_sign(c, a, p, exact);
    return (o0 >= 0 && o1 >= 0 && o2 >= 0) || (o0 <= 0 && o1 <= 0 && o2 <= 0);
}

// A segment of positive length in the triangle's plane: clipped against the
// triangle in the projection that drops axis k, where the normal is not 0
// (an affine bijection of the plane, so parameters along the segment are
// unchanged). The shared part's ends are segment ends inside the triangle or
// crossings of the three edges, found with the 2D test (exact: with exact
// 2D decisions, on the input coordinates, which the projection keeps).
SegTriRecord segtri_coplanar(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, uint k, bool ray, bool exact)
{
    vec2 a = segtri_project(v0, k);
    vec2 b = segtri_project(v1, k);
    vec2 c = segtri_project(v2, k);
    SegTriSpan span;
    span.found = false;
    span.lo = 0.0f;
    span.hi = 0.0f;
    span.lo_point = p0;
    span.hi_point = p0;
    if (segtri_in_triangle_2d(segtri_project(p0, k), a, b, c, exact)) {
        span = segtri_span_add(span, 0.0f, p0);
    }
    if (!ray && segtri_in_triangle_2d(segtri_project(p1, k), a, b, c, exact)) {
        span = segtri_span_add(span, 1.0f, p1);
    }
    span = segtri_span_add_edge(span, p0, p1, v0, v1, k, ray, exact);
    span = segtri_span_add_edge(span, p0, p1, v1, v2, k, ray, exact);
    span = segtri_span_add_edge(span, p0, p1, v2, v0, k, ray, exact);
    if (!span.found) {
        return segtri_no_hit(SEGTRI_KIND_COPLANAR_APART);
    }
    SegTriLocation lo = segtri_locate_reported(f, v0, v1, v2, span.lo_point, k, exact);
    SegTriLocation hi = segtri_locate_reported(f, v0, v1, v2, span.hi_point, k, exact);
    SegTriRecord h = segtri_point_hit(SEGTRI_KIND_COPLANAR, SEGTRI_NO_FEATURE, span.lo, lo.s, lo.t, span.lo_point);
    return segtri_with_end(h, span.hi, hi.s, hi.t, span.hi_point);
}

#if defined(SEGTRI_HAS_EXACT_STAGE)
// Whether input points a and b are equal, exactly (whatever a device does
// with subnormals in a float comparison).
bool segtri_exact_equal(vec3 a, vec3 b)
{
    return segtri_exact_point(a) == segtri_exact_point(b);
}

// The exact sign of component k of (a1 - a0) x (b1 - b0): the 2D cross
// product of the projections that drop axis k (segtri_cross's contract).
int segtri_exact_cross_sign(vec3 a0, vec3 a1, vec3 b0, vec3 b1, uint k)
{
    return seg2d_exact_sign(seg2d_exact_cross(segtri_project(a0, k), segtri_project(a1, k), segtri_project(b0, k),
                                              segtri_project(b1, k)));
}

// An axis where (a1 - a0) x (b1 - b0) is exactly not 0, preferring the
// largest of its float value c; 3 where the exact cross product is 0.
uint segtri_exact_cross_axis(vec3 a0, vec3 a1, vec3 b0, vec3 b1, vec3 c)
{
    uint k = segtri_largest_axis(c);
    uint k1 = k == 2u ? 0u : k + 1u;
    uint k2 = k1 == 2u ? 0u : k1 + 1u;
    return segtri_exact_cross_sign(a0, a1, b0, b1, k) != 0
               ? k
               : (segtri_exact_cross_sign(a0, a1, b0, b1, k1) != 0
                      ? k1
                      : (segtri_exact_cross_sign(a0, a1, b0, b1, k2) != 0 ? k2 : 3u));
}
#endif

// 3D segment (or ray, or point) [p0, p1] x segment (or point) [qa, qb],
// reduced to the 2D test in a projection that keeps both: the lines must be
// coplanar; then the axis dropped is one where d x e is not 0 (float: its
// largest), or for parallel lines and points one that keeps the common
// direction (float: its smallest). Float precision decides with float32
// cross products (exact where they are exact), exact precision with exact
// signs (a coplanarity is an orient3d of the four points) and the exact 2D
// test. Returns the 2D record (t along p0p1, u along qaqb); kind disjoint
// where they are skew or apart.
Hit2DRecord segtri_segment_segment(vec3 p0, vec3 p1, vec3 qa, vec3 qb, bool ray, bool exact)
{
    precise vec3 d = p1 - p0;
    precise vec3 e = qb - qa;
    precise vec3 w = qa - p0;
    vec3 c = segtri_cross(d, e);
    bool coplanar;
    uint k;
#if defined(SEGTRI_HAS_EXACT_STAGE)
    if (exact) {
        uint axis = segtri_exact_cross_axis(p0, p1, qa, qb, c);
        bool d_zero = segtri_exact_equal(p0, p1);
        bool e_zero = segtri_exact_equal(qa, qb);
        if (axis != 3u) {
            coplanar = segtri_exact_orient3d_sign(p1, qa, qb, p0) == 0;
            k = axis;
        } else if (d_zero && e_zero) {
            coplanar = segtri_exact_equal(p0, qa);
            k = 2u;
        } else {
            // On one line: the other segment's first point on the line of the
            // direction (a0, a1); drop an axis where a0 and a1 agree, if any.
            vec3 a0 = d_zero ? qa : p0;
            vec3 a1 = d_zero ? qb : p1;
            vec3 x = d_zero ? p0 : qa;
            coplanar = segtri_exact_cross_axis(a0, a1, a0, x, segtri_cross(a1 - a0, x - a0)) == 3u;
            dvec3 A0 = segtri_exact_point(a0);
            dvec3 A1 = segtri_exact_point(a1);
            k = A0.x == A1.x ? 0u : (A0.y == A1.y ? 1u : 2u);
        }
    } else
#endif
    {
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
    }
    Hit2DRecord h = seg2d_intersect(segtri_project(p0, k), segtri_project(p1, k), segtri_project(qa, k),
                                    segtri_project(qb, k), ray, exact);
    if (!coplanar) {
        h.kind = SEG2D_KIND_DISJOINT;
    }
    return h;
}

// The edge a degenerate triangle collapses to (0 = V0V1, 2 = V0V2 as
// V0 -> V2, 1 = V1V2): float precision, the longest; exact precision, the
// one between the two extreme vertices along the line (an axis where the
// vertices differ orders them exactly), which contains the third.
uint segtri_degenerate_edge(SegTriFrame f, vec3 v0, vec3 v1, vec3 v2, bool exact)
{
    uint edge;
#if defined(SEGTRI_HAS_EXACT_STAGE)
    if (exact) {
        dvec3 A = segtri_exact_point(v0);
        dvec3 B = segtri_exact_point(v1);
        dvec3 C = segtri_exact_point(v2);
        uint k = (A.x != B.x || A.x != C.x) ? 0u : ((A.y != B.y || A.y != C.y) ? 1u : 2u);
        double a = k == 0u ? A.x : (k == 1u ? A.y : A.z);
        double b = k == 0u ? B.x : (k == 1u ? B.y : B.z);
        double c = k == 0u ? C.x : (k == 1u ? C.y : C.z);
        // The middle vertex's opposite edge: b between a and c -> edge 2, and so on.
        bool b_middle = (a <= b && b <= c) || (c <= b && b <= a);
        bool c_middle = (a <= c && c <= b) || (b <= c && c <= a);
        edge = b_middle ? 2u : (c_middle ? 0u : 1u);
    } else
#endif
    {
        precise vec3 w12 = v2 - v1;
        precise float ww = segtri_dot(w12, w12);
        edge = (f.uu >= f.vv && f.uu >= ww) ? 0u : (f.vv >= ww ? 2u : 1u);
    }
    return edge;
}

// A degenerate triangle: the segment it collapses to (segtri_degenerate_edge),
// or a point. s and t place each reported point on that edge, so that
// P = V0 + s u + t v still holds.
SegTriRecord segtri_degenerate(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, bool ray, bool exact)
{
    uint edge = segtri_degenerate_edge(f, v0, v1, v2, exact);
    vec3 qa = edge == 1u ? v1 : v0;
    vec3 qb = edge == 0u ? v1 : v2;
    Hit2DRecord e = segtri_segment_segment(p0, p1, qa, qb, ray, exact);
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

// segtri_intersect in float precision.
SegTriRecord segtri_intersect_float(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray)
{
    SegTriFrame f = segtri_frame(v0, v1, v2);
    if (segtri_frame_is_degenerate(f)) {
        return segtri_degenerate(p0, p1, v0, v1, v2, f, ray, false);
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
    return segtri_coplanar(p0, p1, v0, v1, v2, f, segtri_largest_axis(f.n), ray, false);
}

// Exact precision's filter (the contract at the top). With n = u x v from
// the frame, a = V0 - P0 and d = P1 - P0, the plane side values
//     num = n.a          = orient3d(V0, V1, V2, P0),
//     den = n.d          = orient3d(V0, V1, V2, P0) - orient3d(V0, V1, V2, P1),
//     dn  = den - num    = n.(P1 - V0) = -orient3d(V0, V1, V2, P1),
// and, for edge e = (Va, Vb) of (V0V1, V1V2, V2V0), the signed volume of the
// segment's line with the edge
//     w_e = d.((Va - P0) x (Vb - P0)) = orient3d(Va, Vb, P1, P0),
// whose sum is den: with m = d x a (Moller and Trumbore's cross product),
// w_0 = d.(a x u) = u.m, w_2 = d.(v x a) = -v.m and w_1 = den - w_0 - w_2.
// Each is computed in float32 with a bound on its error against the exact
// value (segtri_sides).
struct SegTriSides {
    float num;
    float dn;
    float den;
    float err_num;
    float err_dn;
    float err_den;
    vec3 a;            // V0 - P0, for segtri_edge_volumes
    float err_product; // 2 RELATIVE |d|_inf |a|_inf: w_0's relative term per unit of |u|_1, w_2's of |v|_1
    float absolute;    // the underflow term of every value of the pair
};

struct SegTriEdgeVolumes {
    vec3 w;   // (w_0, w_1, w_2)
    vec3 err; // their bounds
};

// The bounds. num, den, w_0 and w_2 are 3 x 3 determinants of rounded
// differences of input coordinates, in the shape of Shewchuk's orient3d:
// each one's float error is at most gamma_8 = 8 eps / (1 - 8 eps) times its
// permanent (the same expansion with every term's magnitude: three
// differences, two products and three sums or differences on each term's
// path; Shewchuk proves (7 + 56 eps) eps), eps = 2^-24. dn = den - num and
// w_1 = den - w_0 - w_2 add one and two roundings: within gamma_10 of the sum
// of their parts' permanents, which the sum of their parts' bounds covers.
// The permanents are bounded with norms that the frame (per triangle) and
// the segment hold, and one per pair (semi-static, as in CGAL's filters):
//     perm(num) = |n|.|a| <= |n|_1 |a|_inf,   perm(den) <= |n|_1 |d|_inf,
//     perm(w_0) = |u|.|m| <= 2 |u|_1 |d|_inf |a|_inf, and |v|_1 for w_2,
// with |n| = segtri_abs_cross(u, v) and |m| = segtri_abs_cross(d, a)
// componentwise. 16 eps times them covers gamma_10 and the rounding of the
// bounds themselves (at most eight roundings each). The absolute term covers
// underflow where a device flushes float32 subnormals (inputs included): a
// difference, a product of two or the result may lose up to 2^-124 times the
// magnitude of its cofactor, at most (1 + size)^2 with size the sum of the L1
// norms of the differences: 2^-110 (1 + size)^2 for one determinant. Every
// value of the pair gets four times that (2^-108, which also covers dn's and
// w_1's subtractions flushing to 0), with size |u|_1 + |v|_1 + 3 (|a|_inf +
// |d|_inf), at least every value's. Every value and every intermediate
// result is at most size^3 in magnitude (|n_i| <= |u|_1 |v|_1 <= size^2 / 4,
// for one), and the frame's D and a hit's location numerators
// (segtri_coords, products of four differences, w = P - V0 within
// |w|_1 <= 3 size) at most 1.5 size^4, below float32's 2^128 while
// size < 2^31; from size 2^31 on (coordinates about 10^9 apart) a value
// may overflow where its bound would not, so every bound is infinite (or
// NaN) there, and the exact stage decides (its s and t in double:
// segtri_location_needs_double). So a hit the filter decides has a finite
// D and finite location numerators (its s and t = sn / D may still
// overflow for a very thin triangle, whose D is tiny: segtri_located_hit
// leaves such a record to the host).
const float SEGTRI_FILTER_RELATIVE = 9.53674316e-7f;  // 16 * 2^-24
const float SEGTRI_FILTER_ABSOLUTE = 3.08148791e-33f; // 2^-108
const float SEGTRI_FILTER_SIZE_LIMIT = 2147483648.0f; // 2^31

float segtri_inf_norm(vec3 a)
{
    vec3 m = abs(a);
    return max(m.x, max(m.y, m.z));
}

SegTriSides segtri_sides(SegTriFrame f, vec3 v0, vec3 p0, vec3 d)
{
    precise vec3 a = v0 - p0;
    precise float num = segtri_dot(f.n, a);
    precise float den = segtri_dot(f.n, d);
    precise float dn = den - num;
    float a_inf = segtri_inf_norm(a);
    float d_inf = segtri_inf_norm(d); // per segment: hoisted out of a kernel's loop over triangles
    precise float size = (f.u_l1 + f.v_l1) + 3.0f * (a_inf + d_inf);
    precise float grown = 1.0f + size;
    precise float in_range = (grown * grown) * SEGTRI_FILTER_ABSOLUTE;
    float absolute = size < SEGTRI_FILTER_SIZE_LIMIT ? in_range : uintBitsToFloat(0x7f800000u); // +inf
    precise float n_relative = f.n_l1 * SEGTRI_FILTER_RELATIVE;
    precise float err_num = n_relative * a_inf + absolute;
    precise float err_den = n_relative * d_inf + absolute;
    precise float err_dn = err_num + err_den;
    precise float err_product = ((2.0f * SEGTRI_FILTER_RELATIVE) * d_inf) * a_inf;
    SegTriSides c;
    c.num = num;
    c.den = den;
    c.dn = dn;
    c.err_num = err_num;
    c.err_den = err_den;
    c.err_dn = err_dn;
    c.a = a;
    c.err_product = err_product;
    c.absolute = absolute;
    return c;
}

SegTriEdgeVolumes segtri_edge_volumes(SegTriFrame f, SegTriSides c, vec3 d)
{
    precise vec3 m = segtri_cross(d, c.a);
    precise float w0 = segtri_dot(f.u, m);
    precise float w2 = -segtri_dot(f.v, m);
    precise float w1 = (c.den - w0) - w2;
    precise float err0 = f.u_l1 * c.err_product + c.absolute;
    precise float err2 = f.v_l1 * c.err_product + c.absolute;
    precise float err1 = (c.err_den + err0) + err2;
    SegTriEdgeVolumes e;
    e.w = vec3(w0, w1, w2);
    e.err = vec3(err0, err1, err2);
    return e;
}

// A filtered sign: value's where |value| > err, otherwise 2 (undecided).
int segtri_filter_sign(float value, float err)
{
    return value > err ? 1 : (value < -err ? -1 : 2);
}

// The plane hit's r = num / den (den != 0 of num's sign or num == 0 never
// reaches here), strictly inside (0, 1) (a ray: (0, FLT_MAX]): where the
// exact signs put the hit strictly between the ends.
float segtri_open_r(float num, float den, bool ray)
{
    precise float r = num / den;
    return ray ? max(r, 1.17549435e-38f) : clamp(r, 1.17549435e-38f, 0.99999994f);
}

// Whether exact precision reports r as the float ratio of num and den
// (segtri_open_r): where each is more than SEGTRI_R_CONDITION times its
// error bound, each is within 2^-12 of its exact value, so the ratio is
// within 2^-11 + 2^-23 of the exact r, relatively, before the division
// (correctly rounded it adds 2^-24; Vulkan's 2.5 ulp, 2^-21.6; the clamp
// to the open interval moves r toward the exact one, and a clamp at the
// smallest normal float only raises an r below it). Elsewhere (a segment
// nearly parallel to the plane, or starting nearly in it: 6 more pairs
// left undecided by the first pass for 200,000 segments of the sphere
// workload, 56,648 of which hit; 10 of 600 random segments' closest hits
// among 800 random triangles, tests/test_bench_peers.cpp) the float ratio
// may have no correct digit, and the host computes r from the exact num
// and den (segtri_intersect_exact; the GPU kernels leave the pair
// undecided). So every exact-precision r is within SEGTRI_R_RELATIVE of
// the exact one, or 2^-126 absolutely below 2^-126 (ACCURACY.md), which the
// BVH's pruning relies on (segtri_closest_end). An infinite or NaN bound
// (segtri_sides beyond its size limit, where num and den may be infinite
// too) fails the strict test: the exact stage decides. (A ray's exact r
// beyond FLT_MAX is reported as FLT_MAX.)
const float SEGTRI_R_CONDITION = 4096.0f;      // 2^12
const float SEGTRI_R_RELATIVE = 9.765625e-4f;  // 2^-10
bool segtri_r_from_filter(SegTriSides c)
{
    return abs(c.num) > SEGTRI_R_CONDITION * c.err_num && abs(c.den) > SEGTRI_R_CONDITION * c.err_den;
}

// Exact precision's decision for the kernels' first pass over every pair:
// whether the filter alone proves a hit of kind inside (den, num, dn for a
// segment, and every w_e certainly of one sign, so that r and the
// barycentric coordinates are strictly inside), with its r; and whether it
// leaves the pair undecided (neither that nor a certain miss: both ends
// certainly strictly on one side, the hit certainly behind or beyond, or two
// w_e certainly of opposite signs, where the line passes outside the
// triangle).
struct SegTriFiltered {
    bool hit;
    bool undecided;
    float r;
};

// The plane side values' part of segtri_filter: whether they alone prove a
// miss (both ends certainly strictly on one side, or the hit certainly
// behind or beyond).
bool segtri_sides_miss(SegTriSides c, bool ray)
{
    float sd = c.den < 0.0f ? -1.0f : 1.0f; // exact: a sign flip
    bool den_certain = abs(c.den) > c.err_den;
    float num = c.num * sd;
    float dn = c.dn * sd;
    bool same_side = !ray && ((c.num > c.err_num && c.dn < -c.err_dn) || (c.num < -c.err_num && c.dn > c.err_dn));
    bool off_segment = den_certain && (num < -c.err_num || (!ray && dn < -c.err_dn));
    return same_side || off_segment;
}

// Whether the boxes of S (a ray: of its half-line) and of the triangle are
// apart: a certain miss, from comparisons of input coordinates alone (exact;
// a device that flushes subnormals maps them to 0 on both sides, which keeps
// every strict inequality it then sees).
bool segtri_boxes_apart(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray)
{
    const float far = 3.40282347e38f;
    vec3 t_lo = min(v0, min(v1, v2));
    vec3 t_hi = max(v0, max(v1, v2));
    vec3 s_lo = min(p0, p1);
    vec3 s_hi = max(p0, p1);
    if (ray) {
        s_lo = vec3(p1.x < p0.x ? -far : p0.x, p1.y < p0.y ? -far : p0.y, p1.z < p0.z ? -far : p0.z);
        s_hi = vec3(p1.x > p0.x ? far : p0.x, p1.y > p0.y ? far : p0.y, p1.z > p0.z ? far : p0.z);
    }
    return s_hi.x < t_lo.x || s_hi.y < t_lo.y || s_hi.z < t_lo.z || s_lo.x > t_hi.x || s_lo.y > t_hi.y ||
           s_lo.z > t_hi.z;
}

SegTriFiltered segtri_filter(SegTriFrame f, vec3 v0, vec3 p0, vec3 d, bool ray)
{
    SegTriSides c = segtri_sides(f, v0, p0, d);
    bool sides_miss = segtri_sides_miss(c, ray);
    // The edge volumes for every pair: the first pass is branch-free (a
    // branch here, taken where the sides leave the pair open, cost lavapipe
    // time: BENCHMARKS.md, "Exact 3D precision").
    SegTriEdgeVolumes e = segtri_edge_volumes(f, c, d);
    float sd = c.den < 0.0f ? -1.0f : 1.0f; // exact: a sign flip
    float num = c.num * sd;
    float dn = c.dn * sd;
    vec3 w = e.w * sd;
    // den certain and num certainly positive, both far enough from their
    // bounds for r = num / den (segtri_r_from_filter, with num's sign).
    bool r_certain = abs(c.den) > SEGTRI_R_CONDITION * c.err_den && num > SEGTRI_R_CONDITION * c.err_num;
    bool dn_positive = ray || dn > c.err_dn;
    bool inside = w.x > e.err.x && w.y > e.err.y && w.z > e.err.z;
    bool any_positive = e.w.x > e.err.x || e.w.y > e.err.y || e.w.z > e.err.z;
    bool any_negative = e.w.x < -e.err.x || e.w.y < -e.err.y || e.w.z < -e.err.z;
    SegTriFiltered q;
    // (A triangle whose D rounds to 0 is left undecided: segtri_located_hit
    // reports its s and t from the host's double. So is a hit whose r the
    // float ratio may get wrong.)
    q.hit = r_certain && dn_positive && inside && f.D != 0.0f;
    // (No box test: branch-free or in a branch it cost lavapipe as much as
    // the rest of the filter, BENCHMARKS.md. The pairs only boxes settle, a
    // segment in the plane or along a degenerate triangle, go to
    // segtri_intersect_hit, which tests them.)
    q.undecided = !q.hit && !sides_miss && !(any_positive && any_negative);
    q.r = segtri_open_r(num, abs(c.den), ray);
    return q;
}

// The kernels' first pass over every pair, without branches (segtri.comp,
// segtri_bvh.comp): whether the pair certainly hits, with its r (equal to
// segtri_intersect's), and whether the pass leaves it to segtri_intersect
// (undecided; then hit is false). Float precision: segtri_crosses_inside and
// segtri_needs_full_test on the seed's crossing; exact: segtri_filter.
SegTriFiltered segtri_first_pass(SegTriFrame f, vec3 v0, vec3 p0, vec3 p1, vec3 d, bool ray, bool exact)
{
    SegTriFiltered q;
    if (exact) {
        q = segtri_filter(f, v0, p0, d, ray);
    } else {
        SegTriCrossing c = segtri_crossing(f, v0, p0, p1, d);
        q.undecided = segtri_needs_full_test(f, c);
        q.hit = !q.undecided && segtri_crosses_inside(f, v0, c, ray);
        q.r = c.r;
    }
    return q;
}

// sign = the filtered sign of value, or where undecided exact_sign (an
// expression, evaluated only then); on the GPU, which has no 3D exact
// stage, the pair is then undecided (segtri_intersect_exact returns).
#if defined(SEGTRI_HAS_EXACT_STAGE)
#define SEGTRI_DECIDE(sign, value, err, exact_sign)                                                         \
    {                                                                                                      \
        sign = segtri_filter_sign(value, err);                                                             \
        if (sign == 2) {                                                                                   \
            sign = exact_sign;                                                                             \
        }                                                                                                  \
    }
#else
#define SEGTRI_DECIDE(sign, value, err, exact_sign)                                                         \
    {                                                                                                      \
        sign = segtri_filter_sign(value, err);                                                             \
        if (sign == 2) {                                                                                   \
            return segtri_no_hit(SEGTRI_KIND_UNDECIDED);                                                   \
        }                                                                                                  \
    }
#endif

#if defined(SEGTRI_HAS_EXACT_STAGE)
// The exact den = orient3d(V0, V1, V2, P0) - orient3d(V0, V1, V2, P1), left
// normalized in the accumulator (segtri_exact_sign, segtri_exact_value).
void segtri_exact_den(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2)
{
    segtri_exact_clear();
    segtri_exact_add_orient3d(v0, v1, v2, p0, 1.0);
    segtri_exact_add_orient3d(v0, v1, v2, p1, -1.0);
    segtri_exact_normalize();
}
#endif

// s and t of a plane hit, agreeing with its kind: vertex -> the vertex's;
// edge -> exactly 0 on it (s + t exactly 1 on V1V2), the other strictly
// inside (0, 1); inside -> both at least the smallest normal float, s + t
// at most 1 (a float sum that rounds may reach 1).
vec2 segtri_snap_coordinates(float s, float t, uint kind, uint feature)
{
    const float tiny = 1.17549435e-38f;
    const float below_one = 0.99999994f;
    vec2 st = vec2(s, t);
    if (kind == SEGTRI_KIND_VERTEX) {
        st = feature == 0u ? vec2(0.0f, 0.0f) : (feature == 1u ? vec2(1.0f, 0.0f) : vec2(0.0f, 1.0f));
    } else if (kind == SEGTRI_KIND_EDGE && feature == 0u) {
        st = vec2(clamp(s, tiny, below_one), 0.0f);
    } else if (kind == SEGTRI_KIND_EDGE && feature == 2u) {
        st = vec2(0.0f, clamp(t, tiny, below_one));
    } else {
        // Inside, or edge V1V2: the larger of the two in [1/2, 1), the other
        // 1 minus it, exactly (Sterbenz), so that s + t == 1.
        bool s_larger = s >= t;
        float a = clamp(s_larger ? s : t, 0.5f, below_one);
        precise float b = 1.0f - a;
        vec2 on_edge = s_larger ? vec2(a, b) : vec2(b, a);
        vec2 inside = max(st, vec2(tiny));
        precise float sum = inside.x + inside.y;
        st = (kind == SEGTRI_KIND_EDGE || sum > 1.0f) ? on_edge : inside;
    }
    return st;
}

// The record of a hit at point p (parameter r) of a non-degenerate
// triangle that the exact signs put on the edges on0 (V0V1), on1 (V1V2) and
// on2 (V2V0): none -> inside; one -> that edge; two -> the vertex they share,
// whose input point the record reports. s and t are the seed's for the point
// (segtri_locate_reported, projection k where it needs double), snapped to the
// kind (segtri_snap_coordinates).
SegTriRecord segtri_located_hit(vec3 p, float r, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, uint k, bool on0, bool on1,
                                bool on2)
{
    uint on = (on0 ? 1u : 0u) + (on1 ? 1u : 0u) + (on2 ? 1u : 0u);
    uint kind = on == 0u ? SEGTRI_KIND_INSIDE : (on == 1u ? SEGTRI_KIND_EDGE : SEGTRI_KIND_VERTEX);
    // At a vertex, the edge not through it is the one p is off: V1V2 -> V0, V2V0 -> V1, V0V1 -> V2.
    uint feature = on == 1u ? (on0 ? 0u : (on1 ? 1u : 2u)) : (on == 2u ? (!on1 ? 0u : (!on2 ? 1u : 2u)) : SEGTRI_NO_FEATURE);
    vec3 x = kind == SEGTRI_KIND_VERTEX ? (feature == 0u ? v0 : (feature == 1u ? v1 : v2)) : p;
    SegTriLocation loc = segtri_locate_reported(f, v0, v1, v2, x, k, true);
#if !defined(SEGTRI_HAS_EXACT_STAGE)
    if (segtri_location_needs_double(f, loc, true)) {
        return segtri_no_hit(SEGTRI_KIND_UNDECIDED); // s and t need segtri_locate_reported's double
    }
#endif
    vec2 st = segtri_snap_coordinates(loc.s, loc.t, kind, feature);
    return segtri_point_hit(kind, feature, r, st.x, st.y, x);
}

#if defined(SEGTRI_HAS_EXACT_STAGE)
// A point (or zero-length segment) p of the plane of a non-degenerate
// triangle, exactly located in the projection along axis k (where the exact
// normal is not 0): the signs of the three edges' orient2d, which share the
// sign of the triangle's where p is inside.
SegTriRecord segtri_exact_point_in_plane(vec3 p, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, uint k)
{
    vec2 a = segtri_project(v0, k);
    vec2 b = segtri_project(v1, k);
    vec2 c = segtri_project(v2, k);
    vec2 x = segtri_project(p, k);
    int area = segtri_orient2d_sign(a, b, c, true);
    int o0 = segtri_orient2d_sign(a, b, x, true) * area; // edge V0V1
    int o1 = segtri_orient2d_sign(b, c, x, true) * area; // edge V1V2
    int o2 = segtri_orient2d_sign(c, a, x, true) * area; // edge V2V0
    if (o0 < 0 || o1 < 0 || o2 < 0) {
        return segtri_no_hit(SEGTRI_KIND_COPLANAR_APART);
    }
    return segtri_located_hit(p, 0.0f, v0, v1, v2, f, k, o0 == 0, o1 == 0, o2 == 0);
}

// A segment, ray or point whose den is exactly 0, num's sign s_num: the
// triangle degenerate (its exact normal 0: the 3D segment x segment test,
// exact), a point (in the plane: located exactly, r = 0), parallel off the
// plane, or in it (clipped with exact 2D decisions).
SegTriRecord segtri_exact_in_plane(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, int s_num, bool ray)
{
    uint k = segtri_exact_cross_axis(v0, v1, v0, v2, f.n);
    if (k == 3u) {
        return segtri_degenerate(p0, p1, v0, v1, v2, f, ray, true);
    }
    if (segtri_exact_equal(p0, p1)) {
        return s_num != 0 ? segtri_no_hit(SEGTRI_KIND_DISJOINT) : segtri_exact_point_in_plane(p0, v0, v1, v2, f, k);
    }
    if (s_num != 0) {
        return segtri_no_hit(SEGTRI_KIND_PARALLEL);
    }
    return segtri_coplanar(p0, p1, v0, v1, v2, f, k, ray, true);
}
#endif

// segtri_intersect in exact precision: every sign from the filter where it
// decides, from the exact stage where it does not (on the GPU: kind
// SEGTRI_KIND_UNDECIDED, for the host). The segment's line
// crosses the plane where den != 0; the hit lies on the segment where num
// (and, for a segment, dn) has den's sign or is 0 (r = 0, r = 1 there); it
// lies in the closed triangle where every w_e has den's sign or is 0, and
// the w_e that are 0 name its edge or vertex.
SegTriRecord segtri_intersect_exact(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray, bool miss_kinds)
{
    SegTriFrame f = segtri_frame(v0, v1, v2);
    precise vec3 d = p1 - p0;
    SegTriSides c = segtri_sides(f, v0, p0, d);
    // The filter's certain misses, without an exact sign: disjoint where den
    // is certainly not 0 (or the miss's kind is not asked for).
    bool miss_is_disjoint = abs(c.den) > c.err_den || !miss_kinds;
    if (segtri_sides_miss(c, ray) && miss_is_disjoint) {
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    SegTriEdgeVolumes e = segtri_edge_volumes(f, c, d);
    bool w_mixed = (e.w.x > e.err.x || e.w.y > e.err.y || e.w.z > e.err.z) &&
                   (e.w.x < -e.err.x || e.w.y < -e.err.y || e.w.z < -e.err.z);
    if (w_mixed && miss_is_disjoint) {
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    if (!miss_kinds && segtri_boxes_apart(p0, p1, v0, v1, v2, ray)) {
        // Apart boxes settle what the signs cannot (a segment in the plane,
        // a degenerate triangle) where the miss's kind is not asked for.
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    int s_num;
    SEGTRI_DECIDE(s_num, c.num, c.err_num, segtri_exact_orient3d_sign(v0, v1, v2, p0))
    int s_den = segtri_filter_sign(c.den, c.err_den);
    bool den_filtered = s_den != 2;
#if defined(SEGTRI_HAS_EXACT_STAGE)
    double den_value = 0.0; // the exact den's, where computed
    if (!den_filtered && segtri_exact_cross_axis(v0, v1, v0, v2, f.n) == 3u) {
        // A degenerate triangle (exact normal 0, so den is exactly 0): the
        // exact 2D cross products decide it for less than den's expansion.
        return segtri_degenerate(p0, p1, v0, v1, v2, f, ray, true);
    }
    if (!den_filtered) {
        segtri_exact_den(p0, p1, v0, v1, v2);
        s_den = segtri_exact_sign();
        den_value = segtri_exact_value();
    }
    if (s_den == 0) {
        return segtri_exact_in_plane(p0, p1, v0, v1, v2, f, s_num, ray);
    }
#else
    if (!den_filtered) {
        return segtri_no_hit(SEGTRI_KIND_UNDECIDED);
    }
#endif
    if (s_num * s_den < 0) {
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    int s_dn = s_den;
    if (!ray) {
        SEGTRI_DECIDE(s_dn, c.dn, c.err_dn, -segtri_exact_orient3d_sign(v0, v1, v2, p1))
        if (s_dn * s_den < 0) {
            return segtri_no_hit(SEGTRI_KIND_DISJOINT);
        }
    }
    int s0 = segtri_filter_sign(e.w.x, e.err.x);
    int s1 = segtri_filter_sign(e.w.y, e.err.y);
    int s2 = segtri_filter_sign(e.w.z, e.err.z);
    if (s0 == -s_den || s1 == -s_den || s2 == -s_den) {
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    SEGTRI_DECIDE(s0, e.w.x, e.err.x, segtri_exact_orient3d_sign(v0, v1, p1, p0))
    SEGTRI_DECIDE(s1, e.w.y, e.err.y, segtri_exact_orient3d_sign(v1, v2, p1, p0))
    SEGTRI_DECIDE(s2, e.w.z, e.err.z, segtri_exact_orient3d_sign(v2, v0, p1, p0))
    if (s0 == -s_den || s1 == -s_den || s2 == -s_den) {
        return segtri_no_hit(SEGTRI_KIND_DISJOINT);
    }
    // r: exactly 0 or 1 where the hit is an end; otherwise num / den as the
    // first pass computes it (segtri_filter) where both are far enough from
    // their error bounds for the ratio to be close (segtri_r_from_filter),
    // and the exact num over the exact den, in double, where they are not.
    // (A float value within its error bound may have no correct digit: a
    // segment nearly parallel to the plane once had num and den both
    // there, and r came out 2^-126 for a vertex hit at 1/6 of the segment,
    // which a BVH's pruning by r then could not reproduce. The GPU kernels
    // leave such pairs undecided, to this code on the host.)
    bool r_exact = false;
    float exact_ratio = 0.0f;
    if (s_num != 0 && s_dn != 0 && !segtri_r_from_filter(c)) {
#if defined(SEGTRI_HAS_EXACT_STAGE)
        if (den_filtered) {
            segtri_exact_den(p0, p1, v0, v1, v2);
            den_value = segtri_exact_value();
        }
        segtri_exact_orient3d(v0, v1, v2, p0); // num
        exact_ratio = seg2d_exact_open_ratio(segtri_exact_value() * double(s_den), den_value * double(s_den), ray);
        r_exact = true;
#else
        return segtri_no_hit(SEGTRI_KIND_UNDECIDED);
#endif
    }
    float r_open = r_exact ? exact_ratio : segtri_open_r(c.num * float(s_den), abs(c.den), ray);
    float r = s_num == 0 ? 0.0f : (s_dn == 0 ? 1.0f : r_open);
    precise vec3 at = p0 + r * d;
    vec3 p = s_num == 0 ? p0 : (s_dn == 0 ? p1 : at);
    return segtri_located_hit(p, r, v0, v1, v2, f, segtri_largest_axis(f.n), s0 == 0, s1 == 0, s2 == 0);
}

// The record segtri_intersect_exact returns for a pair that segtri_filter
// proves a hit (q.hit), from the triangle's frame and the filter's r, with
// none of the signs it would recompute: there num, den, dn (for a segment)
// and every w_e are certain and of den's sign, so no miss is returned (nor
// are the boxes apart: the hit is certain), num and den pass
// segtri_r_from_filter (past SEGTRI_R_CONDITION times their bounds), so r
// is the filter's segtri_open_r, and the hit is inside at p0 + r d. d is
// p1 - p0 as segtri_intersect_exact rounds it. (The BVH queries report a
// hit this way where their first pass proved it: the C++ traversal's
// closest, segtri_bvh.comp's closest and hits;
// FilteredHitRecordsEqualTheFullTest compares the two records.)
SegTriRecord segtri_filtered_hit(vec3 p0, vec3 d, vec3 v0, vec3 v1, vec3 v2, SegTriFrame f, float r)
{
    precise vec3 at = p0 + r * d;
    return segtri_located_hit(at, r, v0, v1, v2, f, segtri_largest_axis(f.n), false, false, false);
}

// Classifies S = [p0, p1] (when ray: from p0 through p1, r >= 0) against the
// triangle (v0, v1, v2), in float or exact precision (the contract above).
// seg and tri are left 0 for the caller. For kinds below
// SEGTRI_KIND_FIRST_HIT every parameter is 0.
SegTriRecord segtri_intersect(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray, bool exact)
{
    SegTriRecord h;
    if (exact) {
        h = segtri_intersect_exact(p0, p1, v0, v1, v2, ray, true);
    } else {
        h = segtri_intersect_float(p0, p1, v0, v1, v2, ray);
    }
    return h;
}

// segtri_intersect for the queries that keep hits only (hits, closest, any,
// count): the same record where the pair meets; a miss may come back as
// disjoint whatever its kind, which spares exact precision the exact signs
// that only name a miss's kind (parallel against disjoint).
SegTriRecord segtri_intersect_hit(vec3 p0, vec3 p1, vec3 v0, vec3 v1, vec3 v2, bool ray, bool exact)
{
    SegTriRecord h;
    if (exact) {
        h = segtri_intersect_exact(p0, p1, v0, v1, v2, ray, false);
    } else {
        h = segtri_intersect_float(p0, p1, v0, v1, v2, ray);
    }
    return h;
}

// Whether a GPU kernel left the pair to the host (exact precision).
bool segtri_is_undecided(uint kind)
{
    return kind == SEGTRI_KIND_UNDECIDED;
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

// The largest parameter a closest query's traversal still needs to enter,
// its best hit's r so far widened by 2^-9: a hit whose r is at most best_r
// has its exact r at most best_r / (1 - 2^-10) (SEGTRI_R_RELATIVE, in
// exact precision), below the widened end, and the conservative box test
// enters every box around that exact point by then (bvh_traverse.glsl).
// So pruning drops no hit that all pairs would pick. Float precision's r
// has no such bound, and its end stays best_r. Infinite for a ray's r near
// FLT_MAX, which the traversal caps at BVH_FAR.
float segtri_closest_end(float best_r, bool exact)
{
    precise float end = best_r * 1.00195312f; // 1 + 2^-9
    return exact ? end : best_r;
}

// The same order for pairs visited in any order (BVH traversal): a smaller
// r, or an equal r and a smaller triangle index (h.tri and best.tri set).
bool segtri_is_closer_any_order(SegTriRecord h, SegTriRecord best)
{
    return segtri_is_hit(h.kind) &&
           (!segtri_is_hit(best.kind) || h.r < best.r || (h.r == best.r && h.tri < best.tri));
}

#endif
