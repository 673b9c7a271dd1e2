// vkisect: 2D segment (or ray) x segment, cross-product method.
//
// Source: the project's seed document (after the classic derivation, "How do
// you detect where two line segments intersect?", Stack Overflow 563198).
// Segment A runs from p0 to p0 + r, segment B from q0 to q0 + s; their points
// are p0 + t r and q0 + u s, and with cross(v, w) = v.x w.y - v.y w.x:
//     d = cross(r, s),  t = cross(q0 - p0, s) / d,  u = cross(q0 - p0, r) / d.
//
// Shared by the compute shaders and the C++ reference (see seg2d_types.glsl
// for the language subset). Contracts:
// - Every classification is decided without division, on numerators compared
//   with their denominator after normalising its sign, and every value that
//   decides is `precise` (no contraction into FMA, no reassociation). Where
//   every product is exact in float32 (e.g. integer coordinates of magnitude
//   <= 1000) the kind is exact.
// - Parameters t, u are numerator / denominator, except that a numerator equal
//   to 0 or to its denominator gives exactly 0 or 1; a reported endpoint is
//   the input endpoint itself, bit for bit.
// - A zero-length segment is a point; a ray with a zero direction is a point.
// - Inputs must be finite (the host rejects NaN and Inf before dispatch).
//
// Precision. The functions that decide take `exact`:
// - false (float precision): the seed's float32 decisions above.
// - true (exact precision): every kind equals exact arithmetic on the input
//   coordinates, for any finite float32 input. Every decision is the sign of
//   one of five cross products of differences of the input points (with
//   r = p1 - p0, s = q1 - q0, t = tn / d, u = un / d):
//       d = cross(r, s),  tn = cross(q0 - p0, s),  tn - d = cross(q0 - p1, s),
//       un = cross(q0 - p0, r),  un - d = cross(q1 - p0, r),
//   (0 <= t <= 1 is tn, d - tn of d's sign), or, where d == 0, of
//   comparisons of coordinates along the line. A filter first: d, tn and un
//   in float32 with a static forward error bound (Seg2DCrossing.err), from
//   which the float values decide most pairs (a certain crossing, or a
//   certain miss); a pair within the bound is decided by the exact stage
//   (seg2d_exact.glsl: double-precision expansions, shaderFloat64). The
//   parameters are then 0 or 1 exactly where the kind puts the point at an
//   end, and strictly inside (0, 1) otherwise.
//   GPU kernels pass SEG2D_EXACT: compiled with -DSEG2D_PRECISION_FLOAT they
//   hold no exact stage (and need no shaderFloat64); the C++ reference holds
//   both.

#ifndef VKISECT_SEG2D_GLSL
#define VKISECT_SEG2D_GLSL

#include "seg2d_types.glsl"

#if defined(__cplusplus) || !defined(SEG2D_PRECISION_FLOAT)
#define SEG2D_HAS_EXACT_STAGE
#endif
#if !defined(__cplusplus)
#if defined(SEG2D_PRECISION_FLOAT)
const bool SEG2D_EXACT = false;
#else
const bool SEG2D_EXACT = true;
#endif
#endif

float seg2d_cross(vec2 v, vec2 w)
{
    precise float c = v.x * w.y - v.y * w.x;
    return c;
}

// dot() is written out: a built-in dot may be evaluated with fused operations.
float seg2d_dot(vec2 v, vec2 w)
{
    precise float c = v.x * w.x + v.y * w.y;
    return c;
}

// n / d with exact 0 and 1 at the ends (d != 0).
float seg2d_ratio(float n, float d)
{
    precise float q = n / d;
    return n == 0.0f ? 0.0f : (n == d ? 1.0f : q);
}

vec2 seg2d_point_at(vec2 p0, vec2 r, float t)
{
    precise vec2 x = p0 + t * r;
    return x;
}

// Seed case 3 with the sign of d normalised (d > 0): A(t) = B(u) with
// 0 <= t <= 1 (a ray: t >= 0) and 0 <= u <= 1, as t = tn / d and u = un / d.
bool seg2d_meet_inside(float d, float tn, float un, bool a_ray)
{
    return tn >= 0.0f && (a_ray || tn <= d) && un >= 0.0f && un <= d;
}

// The cross products of seed case 3 from the differences r = p1 - p0,
// s = q1 - q0 and qp = q0 - p0, signs normalised so that d = |cross(r, s)|:
// t = tn / d, u = un / d. err bounds the error of each of d, tn, un, of
// d - tn and d - un, and of |tn| - d and |un| - d, against their values on
// the exact differences (the filter of exact precision; float precision
// never reads it).
//
// The bound. Each of d, tn, un is a 2 x 2 determinant of differences of input
// coordinates, the shape of Shewchuk's orient2d, whose float error is at most
// (3 + 16 eps) eps (|left product| + |right product|), eps = 2^-24 (round to
// nearest). err = 8 eps (the sum over the three) covers the sum of two such
// errors and the rounding of the difference taken from them. The absolute
// term covers underflow, where a device may flush float32 subnormals (its
// inputs too: each coordinate then moves by up to 2^-126, each difference by
// 2^-125, so a determinant by 2^-124 times the magnitudes of its factors):
// 2^-118 (1 + |r|_1 + |s|_1 + |qp|_1). An overflow makes err infinite or NaN,
// and a decision against it fails, i.e. goes to the exact stage.
struct Seg2DCrossing {
    float d;
    float tn;
    float un;
    float err;
};

const float SEG2D_FILTER_RELATIVE = 4.76837158e-7f; // 8 * 2^-24
const float SEG2D_FILTER_ABSOLUTE = 3.00926554e-36f; // 2^-118

Seg2DCrossing seg2d_crossing(vec2 r, vec2 s, vec2 qp)
{
    precise float d_left = r.x * s.y;
    precise float d_right = r.y * s.x;
    precise float d = d_left - d_right;
    float sign_d = d < 0.0f ? -1.0f : 1.0f; // exact: a sign flip
    precise float t_left = qp.x * s.y;
    precise float t_right = qp.y * s.x;
    precise float tn = t_left - t_right;
    precise float u_left = qp.x * r.y;
    precise float u_right = qp.y * r.x;
    precise float un = u_left - u_right;
    // precise: the count and hits kernels decide a pair twice (their two
    // passes), and both must see the same bound.
    precise float magnitude =
        (abs(d_left) + abs(d_right)) + (abs(t_left) + abs(t_right)) + (abs(u_left) + abs(u_right));
    precise float lengths = (abs(r.x) + abs(r.y)) + (abs(s.x) + abs(s.y)) + (abs(qp.x) + abs(qp.y));
    precise float err = magnitude * SEG2D_FILTER_RELATIVE + (1.0f + lengths) * SEG2D_FILTER_ABSOLUTE;
    Seg2DCrossing c;
    c.d = d * sign_d;
    c.tn = tn * sign_d;
    c.un = un * sign_d;
    c.err = err;
    return c;
}

// Exact precision's filter on a crossing (seed cases 3 and 4), with
// c.d >= 0: certainly a crossing (the exact d, tn, d - tn, un, d - un all
// positive: a cross, never a touch), or certainly no hit of any kind. Neither
// (a pair within the bound, d == 0 included): the exact stage decides.
//
// A certain crossing also has d more than SEG2D_T_CONDITION times err: d
// and tn are then within d / 2^12 of their exact values, so t = tn / d is
// within 2^-12 (1 + t) (1 + 2^-11) of the exact t before the division
// (correctly rounded it adds 2^-24 t; Vulkan's 2.5 ulp, 2^-21.6 t; the
// clamps of seg2d_certain_crossing_record move t toward the exact one or,
// below 2^-126, up): within SEG2D_T_BOUND of max(1, t), the exact t's.
// Elsewhere (segments nearly parallel: 133 of the 17.5M pairs the 100k
// map's broad phase tests, where 91 were undecided before; BENCHMARKS.md)
// the float ratio may have no correct digit and the exact stage decides,
// t from the exact tn and d. (Conditioning tn too, for a relative bound on
// t, sent 36,136 of the map's pairs there, crossings near A's start, and
// tripled the map's hits time on lavapipe.) The BVH's closest pruning
// allows for the bound (seg2d_closest_end). An infinite or NaN err fails
// the strict test.
const float SEG2D_T_CONDITION = 4096.0f;  // 2^12
const float SEG2D_T_BOUND = 9.765625e-4f; // 2^-10
float seg2d_crossing_margin(Seg2DCrossing c, bool a_ray)
{
    precise float t_margin = c.d - c.tn;
    precise float u_margin = c.d - c.un;
    float m = min(c.un, u_margin);
    return min(m, a_ray ? c.tn : min(c.tn, t_margin));
}

bool seg2d_crossing_certainly_crosses(Seg2DCrossing c, bool a_ray)
{
    precise float d_needed = SEG2D_T_CONDITION * c.err;
    return c.d > d_needed && seg2d_crossing_margin(c, a_ray) > c.err;
}

// The largest parameter a closest query's traversal still needs to enter:
// its best hit's t so far, widened by 2^-9 of it and by 2^-9. A hit whose
// t is at most best_t has its exact t at most best_t + 2^-10 (an exact t
// up to 1) or best_t / (1 - 2^-10) (beyond 1) in exact precision
// (SEG2D_T_BOUND), below the widened end, and the conservative box test
// enters B's box around that exact point by then (bvh_traverse.glsl). So
// pruning drops no hit that all pairs would pick. Float precision's t has
// no such bound, and its end stays best_t (widened, it made 200,000 rays'
// closest walls 1.05 times slower, BENCHMARKS.md). Infinite for a ray's t
// near FLT_MAX, which the traversal caps at BVH_FAR.
float seg2d_closest_end(float best_t, bool exact)
{
    precise float end = best_t * 1.00195312f + 0.001953125f; // (1 + 2^-9) best_t + 2^-9
    return exact ? end : best_t;
}

// A miss where d is certain and a margin certainly negative, or where
// |un| > |d| (|tn| > |d| for a segment A): then |u| > 1 if d != 0, and if
// d == 0 the lines are distinct parallels (un != 0) or A, a point, is off
// B's line (tn != 0).
bool seg2d_crossing_certainly_misses(Seg2DCrossing c, bool a_ray)
{
    float far = a_ray ? abs(c.un) : max(abs(c.tn), abs(c.un));
    precise float near_bound = c.d + c.err;
    return (c.d > c.err && seg2d_crossing_margin(c, a_ray) < -c.err) || far > near_bound;
}

// A pair's record with no hit: kind disjoint, every parameter 0.
Hit2DRecord seg2d_no_hit()
{
    Hit2DRecord h;
    h.a = 0u;
    h.b = 0u;
    h.kind = SEG2D_KIND_DISJOINT;
    h.t = 0.0f;
    h.u = 0.0f;
    h.x = 0.0f;
    h.y = 0.0f;
    h.t_end = 0.0f;
    h.u_end = 0.0f;
    h.x_end = 0.0f;
    h.y_end = 0.0f;
    return h;
}

#if defined(SEG2D_HAS_EXACT_STAGE)
#include "seg2d_exact.glsl"
#endif

// The record of a pair whose lines meet inside both (seed cases 3 and 4:
// seg2d_meet_inside with d > 0), without branches: kind cross, or touch at an
// endpoint, where the point is that endpoint's input coordinates.
Hit2DRecord seg2d_meeting_record(vec2 p0, vec2 p1, vec2 q0, vec2 q1, vec2 r, float d, float tn, float un, bool a_ray)
{
    Hit2DRecord h;
    h.a = 0u;
    h.b = 0u;
    bool a_end = tn == 0.0f || (!a_ray && tn == d);
    bool b_end = un == 0.0f || un == d;
    h.kind = (a_end || b_end) ? SEG2D_KIND_TOUCH : SEG2D_KIND_CROSS;
    h.t = seg2d_ratio(tn, d);
    h.u = seg2d_ratio(un, d);
    vec2 x = seg2d_point_at(p0, r, h.t);
    x = a_end ? (tn == 0.0f ? p0 : p1) : x;
    x = b_end ? (un == 0.0f ? q0 : q1) : x;
    h.x = x.x;
    h.y = x.y;
    h.t_end = h.t;
    h.u_end = h.u;
    h.x_end = h.x;
    h.y_end = h.y;
    return h;
}

// Seed cases 3 and 4 in float precision: the record of a pair whose lines
// meet in one point (d != 0, either sign), or no hit if that point is
// outside A or B.
Hit2DRecord seg2d_float_meeting(vec2 p0, vec2 p1, vec2 q0, vec2 q1, vec2 r, float d, float tn, float un, bool a_ray)
{
    if (d < 0.0f) {
        d = -d;
        tn = -tn;
        un = -un;
    }
    Hit2DRecord h = seg2d_no_hit();
    if (seg2d_meet_inside(d, tn, un, a_ray)) {
        h = seg2d_meeting_record(p0, p1, q0, q1, r, d, tn, un, a_ray);
    }
    return h;
}

// seg2d_intersect in float precision.
Hit2DRecord seg2d_intersect_float(vec2 p0, vec2 p1, vec2 q0, vec2 q1, bool a_ray)
{
    Hit2DRecord h = seg2d_no_hit();
    precise vec2 r = p1 - p0;
    precise vec2 s = q1 - q0;
    precise vec2 qp = q0 - p0;
    bool a_point = r.x == 0.0f && r.y == 0.0f;
    bool b_point = s.x == 0.0f && s.y == 0.0f;
    precise float d = seg2d_cross(r, s);
    precise float tn = seg2d_cross(qp, s); // t = tn / d
    precise float un = seg2d_cross(qp, r); // u = un / d

    if (d != 0.0f) {
        h = seg2d_float_meeting(p0, p1, q0, q1, r, d, tn, un, a_ray);
    } else if (a_point && b_point) {
        if (p0.x == q0.x && p0.y == q0.y) {
            h.kind = SEG2D_KIND_TOUCH;
            h.x = p0.x;
            h.y = p0.y;
        }
    } else if (a_point) {
        // p0 lies on B's line iff cross(q0 - p0, s) == 0.
        precise float f = -seg2d_dot(qp, s); // u = f / (s.s)
        precise float ss = seg2d_dot(s, s);
        if (tn != 0.0f) {
            h.kind = SEG2D_KIND_DISJOINT;
        } else if (f >= 0.0f && f <= ss) {
            h.kind = SEG2D_KIND_TOUCH;
            h.u = seg2d_ratio(f, ss);
            h.x = p0.x;
            h.y = p0.y;
        } else {
            h.kind = SEG2D_KIND_COLLINEAR;
        }
    } else if (b_point) {
        // q0 lies on A's line iff cross(q0 - p0, r) == 0.
        precise float e = seg2d_dot(qp, r); // t = e / (r.r)
        precise float rr = seg2d_dot(r, r);
        if (un != 0.0f) {
            h.kind = SEG2D_KIND_DISJOINT;
        } else if (e >= 0.0f && (a_ray || e <= rr)) {
            h.kind = SEG2D_KIND_TOUCH;
            h.t = seg2d_ratio(e, rr);
            h.x = q0.x;
            h.y = q0.y;
        } else {
            h.kind = SEG2D_KIND_COLLINEAR;
        }
    } else if (un != 0.0f) {
        // Seed case 2: parallel, on distinct lines.
        h.kind = SEG2D_KIND_PARALLEL;
    } else {
        // Seed case 1: collinear. In units of r.r along A, A covers [0, rr]
        // (a ray: [0, inf)) and B covers [lo, hi].
        precise float rr = seg2d_dot(r, r);
        precise float ss = seg2d_dot(s, s);
        precise float e0 = seg2d_dot(qp, r);
        precise vec2 q1p = q1 - p0;
        precise float e1 = seg2d_dot(q1p, r);
        bool b_reversed = e1 < e0;
        float lo = min(e0, e1);
        float hi = max(e0, e1);
        // Each end of the shared part is an input endpoint; a B endpoint is
        // preferred where both coincide, so that its u is exactly 0 or 1.
        bool start_is_p0 = lo < 0.0f;
        bool end_is_p1 = !a_ray && hi > rr;
        float start = start_is_p0 ? 0.0f : lo;
        float end = end_is_p1 ? rr : hi;
        if (start > end) {
            h.kind = SEG2D_KIND_COLLINEAR;
        } else {
            h.kind = start == end ? SEG2D_KIND_TOUCH : SEG2D_KIND_OVERLAP;
            if (start_is_p0) {
                precise vec2 pq = p0 - q0;
                h.t = 0.0f;
                h.u = seg2d_ratio(seg2d_dot(pq, s), ss);
                h.x = p0.x;
                h.y = p0.y;
            } else {
                vec2 q = b_reversed ? q1 : q0;
                h.t = seg2d_ratio(lo, rr);
                h.u = b_reversed ? 1.0f : 0.0f;
                h.x = q.x;
                h.y = q.y;
            }
            if (end_is_p1) {
                precise vec2 pq = p1 - q0;
                h.t_end = 1.0f;
                h.u_end = seg2d_ratio(seg2d_dot(pq, s), ss);
                h.x_end = p1.x;
                h.y_end = p1.y;
            } else {
                vec2 q = b_reversed ? q0 : q1;
                h.t_end = seg2d_ratio(hi, rr);
                h.u_end = b_reversed ? 0.0f : 1.0f;
                h.x_end = q.x;
                h.y_end = q.y;
            }
            return h;
        }
    }
    h.t_end = h.t;
    h.u_end = h.u;
    h.x_end = h.x;
    h.y_end = h.y;
    return h;
}

#if defined(SEG2D_HAS_EXACT_STAGE)
// The record of a pair that seg2d_crossing_certainly_crosses: a cross (no
// numerator is 0 or d), the float record, its t and u kept strictly inside
// where the quotient rounds to an end.
Hit2DRecord seg2d_certain_crossing_record(vec2 p0, vec2 p1, vec2 q0, vec2 q1, vec2 r, Seg2DCrossing c, bool a_ray)
{
    Hit2DRecord h = seg2d_meeting_record(p0, p1, q0, q1, r, c.d, c.tn, c.un, a_ray);
    h.t = a_ray ? max(h.t, 1.17549435e-38f) : clamp(h.t, 1.17549435e-38f, 0.99999994f);
    h.u = clamp(h.u, 1.17549435e-38f, 0.99999994f);
    h.t_end = h.t;
    h.u_end = h.u;
    return h;
}

// seg2d_intersect in exact precision: the filter decides a certain crossing
// and a certain miss; the exact stage the rest. A certain miss is disjoint
// where d is certainly not 0, and where A or B is a point (off the other's
// line); otherwise parallel if d is exactly 0 (then un or tn is not 0: the
// lines are distinct), which one exact sign decides.
Hit2DRecord seg2d_intersect_filtered(vec2 p0, vec2 p1, vec2 q0, vec2 q1, bool a_ray)
{
    Hit2DRecord h = seg2d_no_hit();
    precise vec2 r = p1 - p0;
    precise vec2 s = q1 - q0;
    precise vec2 qp = q0 - p0;
    Seg2DCrossing c = seg2d_crossing(r, s, qp);
    if (seg2d_crossing_certainly_crosses(c, a_ray)) {
        h = seg2d_certain_crossing_record(p0, p1, q0, q1, r, c, a_ray);
    } else if (seg2d_crossing_certainly_misses(c, a_ray)) {
        bool point = seg2d_exact_point(p0) == seg2d_exact_point(p1) || seg2d_exact_point(q0) == seg2d_exact_point(q1);
        if (!(c.d > c.err) && !point && seg2d_exact_sign(seg2d_exact_cross(p0, p1, q0, q1)) == 0) {
            h.kind = SEG2D_KIND_PARALLEL;
        }
    } else {
        h = seg2d_intersect_exact(p0, p1, q0, q1, a_ray);
    }
    return h;
}
#endif

// Classifies A = [p0, p1] (when a_ray: the ray from p0 through p1, t >= 0)
// against B = [q0, q1], in float or exact precision (the contract above).
// Fills kind, t, u, x, y and the *_end fields; a and b are left 0 for the
// caller. For kinds below SEG2D_KIND_FIRST_HIT every parameter is 0.
Hit2DRecord seg2d_intersect(vec2 p0, vec2 p1, vec2 q0, vec2 q1, bool a_ray, bool exact)
{
    Hit2DRecord h;
#if defined(SEG2D_HAS_EXACT_STAGE)
    if (exact) {
        h = seg2d_intersect_filtered(p0, p1, q0, q1, a_ray);
    } else {
        h = seg2d_intersect_float(p0, p1, q0, q1, a_ray);
    }
#else
    h = seg2d_intersect_float(p0, p1, q0, q1, a_ray);
#endif
    return h;
}

// seg2d_intersect where one branch-free computation settles the pair, for
// kernels that leave the other pairs to a second pass (seg2d.comp's finish
// with SEG2D_FINISH_SETTLED): in exact precision a pair that certainly crosses,
// in float precision a pair with d != 0. `settled` says whether `h` is
// seg2d_intersect's record; the two agree wherever it is set, bit for bit,
// as they compute it by the same functions. A settled record is a point:
// its end fields equal its start's (t_end == t, u_end == u, x_end == x,
// y_end == y), which the settled finish relies on.
struct Seg2DSettled {
    Hit2DRecord h;
    bool settled;
};

Seg2DSettled seg2d_intersect_settled(vec2 p0, vec2 p1, vec2 q0, vec2 q1, bool a_ray, bool exact)
{
    precise vec2 r = p1 - p0;
    precise vec2 s = q1 - q0;
    precise vec2 qp = q0 - p0;
    Seg2DCrossing c = seg2d_crossing(r, s, qp);
    Seg2DSettled out_;
#if defined(SEG2D_HAS_EXACT_STAGE)
    if (exact) {
        out_.settled = seg2d_crossing_certainly_crosses(c, a_ray);
        out_.h = seg2d_certain_crossing_record(p0, p1, q0, q1, r, c, a_ray);
        return out_;
    }
#endif
    // seg2d_intersect_float's d, tn and un, with its sign.
    precise float d = seg2d_cross(r, s);
    precise float tn = seg2d_cross(qp, s);
    precise float un = seg2d_cross(qp, r);
    out_.settled = d != 0.0f;
    out_.h = seg2d_float_meeting(p0, p1, q0, q1, r, d, tn, un, a_ray);
    return out_;
}

bool seg2d_is_hit(uint kind)
{
    return kind >= SEG2D_KIND_FIRST_HIT;
}

// Whether hit h comes before `best` along A (the closest queries): the
// smaller t, ties to the smaller b; `best` may be no hit (any kind below
// SEG2D_KIND_FIRST_HIT), which every hit comes before. An overlap's t is
// the start of its shared part.
bool seg2d_is_closer(Hit2DRecord h, Hit2DRecord best)
{
    return seg2d_is_hit(h.kind) &&
           (!seg2d_is_hit(best.kind) || h.t < best.t || (h.t == best.t && h.b < best.b));
}

// The common case of seg2d_meets, branch-free: whether the pair certainly
// meets, from its crossing alone. Float precision: the lines meet (d != 0)
// inside both. Exact precision: certainly a cross (the filter). The pairs
// this leaves undecided (seg2d_crossing_undecided) are decided by
// seg2d_undecided_meets.
bool seg2d_crossing_meets(Seg2DCrossing c, bool a_ray, bool exact)
{
    return exact ? seg2d_crossing_certainly_crosses(c, a_ray) : c.d != 0.0f && seg2d_meet_inside(c.d, c.tn, c.un, a_ray);
}

// Whether seg2d_crossing_meets leaves the pair undecided: float precision,
// d == 0 (parallel, collinear, points); exact precision, the filter decides
// neither a crossing nor a miss.
bool seg2d_crossing_undecided(Seg2DCrossing c, bool a_ray, bool exact)
{
    return exact ? !seg2d_crossing_certainly_crosses(c, a_ray) && !seg2d_crossing_certainly_misses(c, a_ray)
                 : c.d == 0.0f;
}

// seg2d_is_hit(seg2d_intersect(...).kind) where d = cross(r, s) == 0
// (parallel, collinear, points), branch-free: the same values and tests as
// seg2d_intersect's d == 0 branches, from r = p1 - p0, s = q1 - q0,
// qp = q0 - p0, rr = r.r and ss = s.s.
bool seg2d_parallel_meet(vec2 p0, vec2 r, float rr, vec2 q0, vec2 q1, vec2 s, float ss, vec2 qp, bool a_ray)
{
    bool a_point = r.x == 0.0f && r.y == 0.0f;
    bool b_point = s.x == 0.0f && s.y == 0.0f;
    precise float tn = seg2d_cross(qp, s);
    precise float un = seg2d_cross(qp, r);
    precise float e0 = seg2d_dot(qp, r);
    precise vec2 q1p = q1 - p0;
    precise float e1 = seg2d_dot(q1p, r);
    precise float f = -seg2d_dot(qp, s);
    // Both points: equal. A a point: on B's line, within B.
    bool points_meet = p0.x == q0.x && p0.y == q0.y;
    bool a_point_on_b = tn == 0.0f && f >= 0.0f && f <= ss;
    // B a point: on A's line, within A.
    bool b_point_on_a = un == 0.0f && e0 >= 0.0f && (a_ray || e0 <= rr);
    // Collinear segments: B's span [lo, hi] along A (units of r.r) meets A's [0, rr].
    float lo = min(e0, e1);
    float hi = max(e0, e1);
    float start = lo < 0.0f ? 0.0f : lo;
    float end = (!a_ray && hi > rr) ? rr : hi;
    bool collinear_meet = un == 0.0f && !(start > end);
    return a_point ? (b_point ? points_meet : a_point_on_b) : (b_point ? b_point_on_a : collinear_meet);
}

// seg2d_is_hit(seg2d_intersect(...).kind) for a pair that
// seg2d_crossing_meets leaves undecided (seg2d_crossing_undecided), from
// r = p1 - p0, s = q1 - q0, qp = q0 - p0, rr = r.r and ss = s.s: float
// precision, seg2d_parallel_meet; exact precision, the exact stage.
bool seg2d_undecided_meets(vec2 p0, vec2 p1, vec2 r, float rr, vec2 q0, vec2 q1, vec2 s, float ss, vec2 qp,
                           bool a_ray, bool exact)
{
    bool meets;
#if defined(SEG2D_HAS_EXACT_STAGE)
    if (exact) {
        meets = seg2d_is_hit(seg2d_intersect_exact(p0, p1, q0, q1, a_ray).kind);
    } else {
        meets = seg2d_parallel_meet(p0, r, rr, q0, q1, s, ss, qp, a_ray);
    }
#else
    meets = seg2d_parallel_meet(p0, r, rr, q0, q1, s, ss, qp, a_ray);
#endif
    return meets;
}

// seg2d_is_hit(seg2d_intersect(...).kind), for counting: the common case
// decided without parameters or branches (seg2d_crossing_meets), the rest by
// seg2d_undecided_meets.
bool seg2d_meets(vec2 p0, vec2 p1, vec2 q0, vec2 q1, bool a_ray, bool exact)
{
    precise vec2 r = p1 - p0;
    precise vec2 s = q1 - q0;
    precise vec2 qp = q0 - p0;
    Seg2DCrossing c = seg2d_crossing(r, s, qp);
    bool meets;
    if (seg2d_crossing_undecided(c, a_ray, exact)) {
        meets = seg2d_undecided_meets(p0, p1, r, seg2d_dot(r, r), q0, q1, s, seg2d_dot(s, s), qp, a_ray, exact);
    } else {
        meets = seg2d_crossing_meets(c, a_ray, exact);
    }
    return meets;
}

#endif