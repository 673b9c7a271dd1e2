// vkisect: the exact stage of the 2D decisions (seg2d.glsl, exact precision).
//
// Every kind of seg2d_intersect is decided by the signs of five cross
// products of differences of the input points (seg2d.glsl's contract lists
// them) and, where they are all 0, by comparisons of coordinates. Here those
// signs are computed exactly, for any finite float32 input:
// - every float32 value is a double, and the product of two float32 values
//   (24-bit significands, exponents in [-149, 127]) is exact in double,
//   without overflow or underflow;
// - a cross product of differences expands into 8 such products; their sum
//   is accumulated exactly as a nonoverlapping expansion (Shewchuk 1997,
//   "Adaptive precision floating-point arithmetic and fast robust geometric
//   predicates": Two-Sum and Grow-Expansion), whose largest component has
//   the sign of the sum.
// Assumes IEEE double addition and multiplication rounded to nearest (what
// devices with shaderFloat64 implement; Vulkan's precision table only
// promises single-precision accuracy for doubles). Every operation of the
// expansion is `precise`: reassociating a Two-Sum would destroy it.
// Needs shaderFloat64 on the device; compiled where SEG2D_HAS_EXACT_STAGE is
// set (seg2d.glsl).

#ifndef VKISECT_SEG2D_EXACT_GLSL
#define VKISECT_SEG2D_EXACT_GLSL

// x as a double, exactly, whatever the device does with float32 subnormals
// (Vulkan lets a device flush them, even on conversion): a subnormal is
// rebuilt from its bits. Inputs are finite.
double seg2d_exact_value(float x)
{
    int bits = floatBitsToInt(x);
    int magnitude = bits & 0x7fffffff;
    double m = ldexp(double(magnitude), -149);
    return magnitude >= 0x00800000 ? double(x) : (bits < 0 ? -m : m);
}

dvec2 seg2d_exact_point(vec2 p)
{
    dvec2 e;
    e.x = seg2d_exact_value(p.x);
    e.y = seg2d_exact_value(p.y);
    return e;
}

// Two-Sum (Knuth) in place: (a, b) becomes (fl(a + b), its rounding error),
// with a + b unchanged, exactly.
#define SEG2D_TWO_SUM(a, b)                                              \
    {                                                                    \
        precise double two_sum_x = (a) + (b);                            \
        precise double two_sum_b_virtual = two_sum_x - (a);              \
        precise double two_sum_a_virtual = two_sum_x - two_sum_b_virtual; \
        precise double two_sum_b_round = (b) - two_sum_b_virtual;        \
        precise double two_sum_a_round = (a) - two_sum_a_virtual;        \
        precise double two_sum_y = two_sum_a_round + two_sum_b_round;    \
        (a) = two_sum_x;                                                 \
        (b) = two_sum_y;                                                 \
    }

// The sum of the 8 exact terms t0..t7, rounded once at the end: its sign is
// the exact sum's sign (0 only when the sum is 0), its value within a few
// units in the last place of double. Grow-Expansion adds each term to the
// expansion e0..e(i-1), which stays nonoverlapping and increasing in
// magnitude (zeros aside), so the smaller components sum to less than an ulp
// of the largest. Written out without loops: llvmpipe caps the loop
// iterations of an invocation, all loops together, and a kernel that runs
// the exact stage for many pairs would reach the cap.
double seg2d_exact_sum8(double t0, double t1, double t2, double t3, double t4, double t5, double t6, double t7)
{
    precise double e0 = t0;
    precise double e1 = t1;
    SEG2D_TWO_SUM(e1, e0)
    precise double e2 = t2;
    SEG2D_TWO_SUM(e2, e0)
    SEG2D_TWO_SUM(e2, e1)
    precise double e3 = t3;
    SEG2D_TWO_SUM(e3, e0)
    SEG2D_TWO_SUM(e3, e1)
    SEG2D_TWO_SUM(e3, e2)
    precise double e4 = t4;
    SEG2D_TWO_SUM(e4, e0)
    SEG2D_TWO_SUM(e4, e1)
    SEG2D_TWO_SUM(e4, e2)
    SEG2D_TWO_SUM(e4, e3)
    precise double e5 = t5;
    SEG2D_TWO_SUM(e5, e0)
    SEG2D_TWO_SUM(e5, e1)
    SEG2D_TWO_SUM(e5, e2)
    SEG2D_TWO_SUM(e5, e3)
    SEG2D_TWO_SUM(e5, e4)
    precise double e6 = t6;
    SEG2D_TWO_SUM(e6, e0)
    SEG2D_TWO_SUM(e6, e1)
    SEG2D_TWO_SUM(e6, e2)
    SEG2D_TWO_SUM(e6, e3)
    SEG2D_TWO_SUM(e6, e4)
    SEG2D_TWO_SUM(e6, e5)
    precise double e7 = t7;
    SEG2D_TWO_SUM(e7, e0)
    SEG2D_TWO_SUM(e7, e1)
    SEG2D_TWO_SUM(e7, e2)
    SEG2D_TWO_SUM(e7, e3)
    SEG2D_TWO_SUM(e7, e4)
    SEG2D_TWO_SUM(e7, e5)
    SEG2D_TWO_SUM(e7, e6)
    precise double sum = ((((((e0 + e1) + e2) + e3) + e4) + e5) + e6) + e7;
    return sum;
}

// cross(a1 - a0, b1 - b0) with an exact sign (seg2d_exact_sum8), from the
// input points; expanded, the differences round nothing.
double seg2d_exact_cross(vec2 a0, vec2 a1, vec2 b0, vec2 b1)
{
    dvec2 A0 = seg2d_exact_point(a0);
    dvec2 A1 = seg2d_exact_point(a1);
    dvec2 B0 = seg2d_exact_point(b0);
    dvec2 B1 = seg2d_exact_point(b1);
    // precise: a product fused into a Two-Sum's addition would break it
    // (glslang does not carry `precise` into a called function's operands).
    precise double t0 = A1.x * B1.y;
    precise double t1 = -(A1.x * B0.y);
    precise double t2 = -(A0.x * B1.y);
    precise double t3 = A0.x * B0.y;
    precise double t4 = -(A1.y * B1.x);
    precise double t5 = A1.y * B0.x;
    precise double t6 = A0.y * B1.x;
    precise double t7 = -(A0.y * B0.x);
    return seg2d_exact_sum8(t0, t1, t2, t3, t4, t5, t6, t7);
}

int seg2d_exact_sign(double v)
{
    return v > 0.0 ? 1 : (v < 0.0 ? -1 : 0);
}

// A coordinate of point X that increases along the line from A0 to A1
// (A0 != A1): X's coordinate on an axis where A0 and A1 differ, negated where
// it decreases. On collinear points it orders them exactly as the line does.
double seg2d_exact_key(dvec2 X, dvec2 A0, dvec2 A1)
{
    bool use_x = A0.x != A1.x;
    double c = use_x ? X.x : X.y;
    bool increasing = use_x ? A1.x > A0.x : A1.y > A0.y;
    return increasing ? c : -c;
}

// n / d rounded to float, strictly inside (0, 1) (a ray: (0, FLT_MAX]): the
// parameter of a point that the exact signs put strictly between the ends.
float seg2d_exact_open_ratio(double n, double d, bool unbounded)
{
    double q = n / d;
    q = max(q, 1.17549435e-38);
    q = min(q, unbounded ? 3.4028234663852886e38 : 0.99999994039535522);
    return float(q);
}

// precise: as the C++ reference computes it (-ffp-contract=off), without a
// fused multiply-add (spirv-opt and drivers may fuse an unmarked a * b + c).
double seg2d_exact_dot(dvec2 v, dvec2 w)
{
    precise double dot = v.x * w.x + v.y * w.y;
    return dot;
}

// The parameter of point X on the line of A0 -> A1 (A0 != A1), X on it:
// exactly 0 at A0 and 1 at A1, strictly inside otherwise (unbounded: a ray
// from A0, any positive value). In double from the exact points (no float
// overflow or underflow).
float seg2d_exact_parameter(dvec2 X, dvec2 A0, dvec2 A1, bool unbounded)
{
    dvec2 a = A1 - A0;
    float t = seg2d_exact_open_ratio(seg2d_exact_dot(X - A0, a), seg2d_exact_dot(a, a), unbounded);
    return X == A0 ? 0.0f : (X == A1 ? 1.0f : t);
}

// seg2d_intersect with every decision exact (seed cases in the same order).
// The signs, with r = p1 - p0, s = q1 - q0 and the seed's t = tn / d,
// u = un / d:
//   d = cross(r, s), tn = cross(q0 - p0, s), tn - d = cross(q0 - p1, s),
//   un = cross(q0 - p0, r), un - d = cross(q1 - p0, r).
// Where d == 0 the point and collinear cases compare coordinates along the
// line (seg2d_exact_key). Parameters are exactly 0 or 1 where the kind puts
// the point at an end, strictly inside otherwise.
Hit2DRecord seg2d_intersect_exact(vec2 p0, vec2 p1, vec2 q0, vec2 q1, bool a_ray)
{
    Hit2DRecord h = seg2d_no_hit();
    double d = seg2d_exact_cross(p0, p1, q0, q1);
    double tn = seg2d_exact_cross(p0, q0, q0, q1);
    int sd = seg2d_exact_sign(d);
    int st0 = seg2d_exact_sign(tn);
    int st1 = seg2d_exact_sign(seg2d_exact_cross(p1, q0, q0, q1));
    double un = seg2d_exact_cross(p0, q0, p0, p1);
    int su0 = seg2d_exact_sign(un);
    int su1 = seg2d_exact_sign(seg2d_exact_cross(p0, q1, p0, p1));
    dvec2 P0 = seg2d_exact_point(p0);
    dvec2 P1 = seg2d_exact_point(p1);
    dvec2 Q0 = seg2d_exact_point(q0);
    dvec2 Q1 = seg2d_exact_point(q1);
    bool interval = false; // an overlap or touch of collinear segments: the *_end fields are its end

    if (sd != 0) {
        // Seed cases 3 and 4: the lines meet in one point.
        bool inside = st0 * sd >= 0 && (a_ray || st1 * sd <= 0) && su0 * sd >= 0 && su1 * sd <= 0;
        if (inside) {
            bool at_p0 = st0 == 0;
            bool at_p1 = st1 == 0;
            bool at_q0 = su0 == 0;
            bool at_q1 = su1 == 0;
            bool a_end = at_p0 || (!a_ray && at_p1);
            h.kind = (a_end || at_q0 || at_q1) ? SEG2D_KIND_TOUCH : SEG2D_KIND_CROSS;
            h.t = at_p0 ? 0.0f : (at_p1 ? 1.0f : seg2d_exact_open_ratio(tn, d, a_ray));
            h.u = at_q0 ? 0.0f : (at_q1 ? 1.0f : seg2d_exact_open_ratio(un, d, false));
            // The point from B's side: u is in (0, 1) where a ray's t may be huge.
            precise vec2 s = q1 - q0;
            vec2 x = seg2d_point_at(q0, s, h.u);
            x = at_p0 ? p0 : (at_p1 ? p1 : x);
            x = at_q0 ? q0 : (at_q1 ? q1 : x);
            h.x = x.x;
            h.y = x.y;
        }
    } else {
        bool a_point = P0 == P1;
        bool b_point = Q0 == Q1;
        if (a_point && b_point) {
            if (P0 == Q0) {
                h.kind = SEG2D_KIND_TOUCH;
                h.x = p0.x;
                h.y = p0.y;
            }
        } else if (a_point) {
            // p0 on B's line iff tn == 0; within B along the line.
            double k = seg2d_exact_key(P0, Q0, Q1);
            if (st0 != 0) {
                h.kind = SEG2D_KIND_DISJOINT;
            } else if (seg2d_exact_key(Q0, Q0, Q1) <= k && k <= seg2d_exact_key(Q1, Q0, Q1)) {
                h.kind = SEG2D_KIND_TOUCH;
                h.u = seg2d_exact_parameter(P0, Q0, Q1, false);
                h.x = p0.x;
                h.y = p0.y;
            } else {
                h.kind = SEG2D_KIND_COLLINEAR;
            }
        } else if (b_point) {
            // q0 on A's line iff un == 0; within A (a ray: from p0 on).
            double k = seg2d_exact_key(Q0, P0, P1);
            if (su0 != 0) {
                h.kind = SEG2D_KIND_DISJOINT;
            } else if (seg2d_exact_key(P0, P0, P1) <= k && (a_ray || k <= seg2d_exact_key(P1, P0, P1))) {
                h.kind = SEG2D_KIND_TOUCH;
                h.t = seg2d_exact_parameter(Q0, P0, P1, a_ray);
                h.x = q0.x;
                h.y = q0.y;
            } else {
                h.kind = SEG2D_KIND_COLLINEAR;
            }
        } else if (su0 != 0) {
            // Seed case 2: parallel, on distinct lines.
            h.kind = SEG2D_KIND_PARALLEL;
        } else {
            // Seed case 1: collinear. Positions along A's line, exact.
            double a0 = seg2d_exact_key(P0, P0, P1);
            double a1 = seg2d_exact_key(P1, P0, P1);
            double b0 = seg2d_exact_key(Q0, P0, P1);
            double b1 = seg2d_exact_key(Q1, P0, P1);
            bool b_reversed = b1 < b0;
            double lo = min(b0, b1);
            double hi = max(b0, b1);
            // As seg2d_intersect: a B endpoint is preferred where both coincide.
            bool start_is_p0 = lo < a0;
            bool end_is_p1 = !a_ray && hi > a1;
            double start = start_is_p0 ? a0 : lo;
            double end = end_is_p1 ? a1 : hi;
            if (start > end) {
                h.kind = SEG2D_KIND_COLLINEAR;
            } else {
                h.kind = start == end ? SEG2D_KIND_TOUCH : SEG2D_KIND_OVERLAP;
                // Each end of the shared part is an input endpoint: its
                // parameters on both segments (seg2d_exact_parameter).
                if (start_is_p0) {
                    h.t = 0.0f;
                    h.u = seg2d_exact_parameter(P0, Q0, Q1, false);
                    h.x = p0.x;
                    h.y = p0.y;
                } else {
                    vec2 q = b_reversed ? q1 : q0;
                    dvec2 Q = b_reversed ? Q1 : Q0;
                    h.t = seg2d_exact_parameter(Q, P0, P1, a_ray);
                    h.u = b_reversed ? 1.0f : 0.0f;
                    h.x = q.x;
                    h.y = q.y;
                }
                if (end_is_p1) {
                    h.t_end = 1.0f;
                    h.u_end = seg2d_exact_parameter(P1, Q0, Q1, false);
                    h.x_end = p1.x;
                    h.y_end = p1.y;
                } else {
                    vec2 q = b_reversed ? q0 : q1;
                    dvec2 Q = b_reversed ? Q0 : Q1;
                    h.t_end = seg2d_exact_parameter(Q, P0, P1, a_ray);
                    h.u_end = b_reversed ? 0.0f : 1.0f;
                    h.x_end = q.x;
                    h.y_end = q.y;
                }
                interval = true;
            }
        }
    }
    if (!interval) {
        h.t_end = h.t;
        h.u_end = h.u;
        h.x_end = h.x;
        h.y_end = h.y;
    }
    return h;
}

#endif
