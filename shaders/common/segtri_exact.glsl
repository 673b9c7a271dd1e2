// vkisect: the exact stage of the 3D decisions (segtri.glsl, exact precision).
//
// Every kind of segtri_intersect in exact precision is decided by the signs
// of orientations of four input points,
//     orient3d(a, b, c, d) = det[a - d, b - d, c - d],
// a polynomial of degree 3 in the coordinates, or of a sum of two (the plane
// hit's denominator), and by the 2D exact stage (seg2d_exact.glsl) in a
// coordinate plane. Here those signs are computed exactly, for any finite
// float32 input:
// - orient3d = [a,b,c] - [b,c,d] + [c,d,a] - [d,a,b], with
//   [x,y,z] = x . (y x z), expands into 24 signed products of three float32
//   values. x*y is exact in double (48 bits); the double is split (Veltkamp,
//   Dekker 1971) into two halves of at most 26 bits, each of whose products
//   with z (24 bits) is exact in double. Every term lies in [2^-447, 2^384).
// - The terms are summed exactly in a long accumulator (Kulisch's exact dot
//   product, in floating-point digits): 32 integer-valued doubles, digit j
//   in units of 2^(SEGTRI_EXACT_LOW + 28 j). A term of 53 bits falls on at
//   most three digits, each part below 2^28; a sum here has at most 96
//   terms (den: two orient3d), so a digit stays an integer below 2^35,
//   exact in double, and so do the carries. The sign is read after carrying
//   from the lowest digit up.
// - The accumulator is a thread's own array; one sum is live at a time.
// C++ only (the CPU backend, and the host's decisions for the pairs the GPU
// kernels leave undecided): written out for the GPU, the stage made the 3D
// kernels take minutes and gigabytes to compile on lavapipe.
// Assumes IEEE double addition and multiplication rounded to nearest, as
// seg2d_exact.glsl does. Included by segtri.glsl where
// SEGTRI_HAS_EXACT_STAGE is set.

#ifndef VKISECT_SEGTRI_EXACT_GLSL
#define VKISECT_SEGTRI_EXACT_GLSL

const int SEGTRI_EXACT_LOW = -448; // the unit of digit 0, at or below every term's last bit
const int SEGTRI_EXACT_DIGIT_BITS = 28;
const double SEGTRI_EXACT_DIGIT_BASE = 268435456.0; // 2^28

// Digits 0..31: 30 where a term's leading bit may fall (below 2^384: digit
// 29 starts at 2^364) and two for carries (a sum of up to 96 terms stays
// below 2^391; digit 31's unit is 2^420).
thread_local double segtri_exact_digits[32];
#define SEGTRI_EXACT_DIGIT(j) segtri_exact_digits[j]

// floor(log2 |t|) of a normal double t != 0.
int segtri_exact_exponent(double t)
{
    int e = 0;
    std::frexp(t, &e);
    return e - 1;
}

#define SEGTRI_EXACT_CLEAR4(j)                                                                                 \
    SEGTRI_EXACT_DIGIT(j) = 0.0;                                                                               \
    SEGTRI_EXACT_DIGIT((j) + 1) = 0.0;                                                                         \
    SEGTRI_EXACT_DIGIT((j) + 2) = 0.0;                                                                         \
    SEGTRI_EXACT_DIGIT((j) + 3) = 0.0;

void segtri_exact_clear()
{
#if defined(SEGTRI_EXACT_PROBE)
    SEGTRI_EXACT_PROBE(); // a probe's count of exact evaluations (tools/bench/probes/exact3d.cpp)
#endif
    SEGTRI_EXACT_CLEAR4(0)
    SEGTRI_EXACT_CLEAR4(4)
    SEGTRI_EXACT_CLEAR4(8)
    SEGTRI_EXACT_CLEAR4(12)
    SEGTRI_EXACT_CLEAR4(16)
    SEGTRI_EXACT_CLEAR4(20)
    SEGTRI_EXACT_CLEAR4(24)
    SEGTRI_EXACT_CLEAR4(28)
}

// Adds term t to the sum, exactly: t != 0 is a double whose last bit is at
// or above 2^SEGTRI_EXACT_LOW and |t| < 2^384. Its leading digit j holds
// |t| / 2^(low + 28 j) < 2^28; the rest of its 53 bits falls on digits j - 1
// and j - 2 (or lower digits are 0 where j < 2). Scalings by powers of two,
// truncations and the subtraction of a number's own leading bits are exact.
void segtri_exact_add(double t)
{
    int j = (segtri_exact_exponent(t) - SEGTRI_EXACT_LOW) / SEGTRI_EXACT_DIGIT_BITS;
    int unit = SEGTRI_EXACT_LOW + SEGTRI_EXACT_DIGIT_BITS * j;
    precise double c2 = trunc(ldexp(t, -unit));
    precise double rest1 = t - ldexp(c2, unit);
    precise double c1 = trunc(ldexp(rest1, SEGTRI_EXACT_DIGIT_BITS - unit));
    precise double rest2 = rest1 - ldexp(c1, unit - SEGTRI_EXACT_DIGIT_BITS);
    precise double c0 = ldexp(rest2, 2 * SEGTRI_EXACT_DIGIT_BITS - unit);
    SEGTRI_EXACT_DIGIT(j) += c2;
    if (j >= 1) {
        SEGTRI_EXACT_DIGIT(j - 1) += c1;
    }
    if (j >= 2) {
        SEGTRI_EXACT_DIGIT(j - 2) += c0;
    }
}

// Adds sign * x * y * z (x, y, z float32 values as doubles, sign +-1).
void segtri_exact_add_product(double x, double y, double z, double sign)
{
    precise double p = sign * (x * y);
    if (p != 0.0 && z != 0.0) {
        // Veltkamp's split with 2^27 + 1: hi has at most 26 bits, lo = p - hi at most 26.
        precise double c = 134217729.0 * p;
        precise double hi = c - (c - p);
        precise double lo = p - hi;
        precise double t_hi = hi * z;
        precise double t_lo = lo * z;
        segtri_exact_add(t_hi);
        if (t_lo != 0.0) {
            segtri_exact_add(t_lo);
        }
    }
}

dvec3 segtri_exact_point(vec3 p)
{
    dvec3 e;
    e.x = seg2d_exact_value(p.x);
    e.y = seg2d_exact_value(p.y);
    e.z = seg2d_exact_value(p.z);
    return e;
}

// Adds sign * [x, y, z] = sign * x . (y x z).
void segtri_exact_add_det(dvec3 x, dvec3 y, dvec3 z, double sign)
{
    segtri_exact_add_product(x.x, y.y, z.z, sign);
    segtri_exact_add_product(x.x, y.z, z.y, -sign);
    segtri_exact_add_product(x.y, y.z, z.x, sign);
    segtri_exact_add_product(x.y, y.x, z.z, -sign);
    segtri_exact_add_product(x.z, y.x, z.y, sign);
    segtri_exact_add_product(x.z, y.y, z.x, -sign);
}

// Adds sign * orient3d(a, b, c, d) = sign * det[a - d, b - d, c - d].
void segtri_exact_add_orient3d(vec3 a, vec3 b, vec3 c, vec3 d, double sign)
{
    dvec3 A = segtri_exact_point(a);
    dvec3 B = segtri_exact_point(b);
    dvec3 C = segtri_exact_point(c);
    dvec3 D = segtri_exact_point(d);
    segtri_exact_add_det(A, B, C, sign);
    segtri_exact_add_det(B, C, D, -sign);
    segtri_exact_add_det(C, D, A, sign);
    segtri_exact_add_det(D, A, B, -sign);
}

// One carry step: digit j into [0, 2^28), the rest into digit j + 1 (all
// integers below 2^36: exact).
#define SEGTRI_EXACT_CARRY(j)                                                                                  \
    {                                                                                                          \
        double carry_q = floor(SEGTRI_EXACT_DIGIT(j) * (1.0 / SEGTRI_EXACT_DIGIT_BASE));                       \
        SEGTRI_EXACT_DIGIT(j) -= carry_q * SEGTRI_EXACT_DIGIT_BASE;                                            \
        SEGTRI_EXACT_DIGIT((j) + 1) += carry_q;                                                                \
    }
#define SEGTRI_EXACT_CARRY4(j)                                                                                 \
    SEGTRI_EXACT_CARRY(j) SEGTRI_EXACT_CARRY((j) + 1) SEGTRI_EXACT_CARRY((j) + 2) SEGTRI_EXACT_CARRY((j) + 3)

// The sum with digits 0..30 in [0, 2^28) and the sign in digit 31: the same sum.
void segtri_exact_normalize()
{
    SEGTRI_EXACT_CARRY4(0)
    SEGTRI_EXACT_CARRY4(4)
    SEGTRI_EXACT_CARRY4(8)
    SEGTRI_EXACT_CARRY4(12)
    SEGTRI_EXACT_CARRY4(16)
    SEGTRI_EXACT_CARRY4(20)
    SEGTRI_EXACT_CARRY4(24)
    SEGTRI_EXACT_CARRY(28)
    SEGTRI_EXACT_CARRY(29)
    SEGTRI_EXACT_CARRY(30)
}

#define SEGTRI_EXACT_SUM4(j)                                                                                   \
    (SEGTRI_EXACT_DIGIT(j) + SEGTRI_EXACT_DIGIT((j) + 1) + SEGTRI_EXACT_DIGIT((j) + 2) + SEGTRI_EXACT_DIGIT((j) + 3))

// The sign of the normalized sum: digit 31's where it is not 0 (the lower
// digits add up to less than its unit), otherwise 1 where a lower digit is
// not 0 (they are all >= 0).
int segtri_exact_sign()
{
    double low = SEGTRI_EXACT_SUM4(0) + SEGTRI_EXACT_SUM4(4) + SEGTRI_EXACT_SUM4(8) + SEGTRI_EXACT_SUM4(12) +
                 SEGTRI_EXACT_SUM4(16) + SEGTRI_EXACT_SUM4(20) + SEGTRI_EXACT_SUM4(24) + SEGTRI_EXACT_DIGIT(28) +
                 SEGTRI_EXACT_DIGIT(29) + SEGTRI_EXACT_DIGIT(30);
    double top = SEGTRI_EXACT_DIGIT(31);
    return top > 0.0 ? 1 : (top < 0.0 ? -1 : (low > 0.0 ? 1 : 0));
}

// The normalized sum's value, rounded (for reported parameters, never for
// decisions), summed from the highest digit down: a negative sum has every
// digit above its value at 2^28 - 1 and digit 31 at -1, which cancel exactly
// there (each partial sum is a short multiple of its digit's unit) before
// the digits that carry the value are added.
#define SEGTRI_EXACT_ADD_VALUE(v, j) v += ldexp(SEGTRI_EXACT_DIGIT(j), SEGTRI_EXACT_LOW + SEGTRI_EXACT_DIGIT_BITS * (j));
#define SEGTRI_EXACT_ADD_VALUE4(v, j)                                                                          \
    SEGTRI_EXACT_ADD_VALUE(v, (j) + 3)                                                                         \
    SEGTRI_EXACT_ADD_VALUE(v, (j) + 2) SEGTRI_EXACT_ADD_VALUE(v, (j) + 1) SEGTRI_EXACT_ADD_VALUE(v, j)
double segtri_exact_value()
{
    double v = 0.0;
    SEGTRI_EXACT_ADD_VALUE4(v, 28)
    SEGTRI_EXACT_ADD_VALUE4(v, 24)
    SEGTRI_EXACT_ADD_VALUE4(v, 20)
    SEGTRI_EXACT_ADD_VALUE4(v, 16)
    SEGTRI_EXACT_ADD_VALUE4(v, 12)
    SEGTRI_EXACT_ADD_VALUE4(v, 8)
    SEGTRI_EXACT_ADD_VALUE4(v, 4)
    SEGTRI_EXACT_ADD_VALUE4(v, 0)
    return v;
}

// orient3d(a, b, c, d) exactly, left normalized in the accumulator
// (segtri_exact_sign, segtri_exact_value).
void segtri_exact_orient3d(vec3 a, vec3 b, vec3 c, vec3 d)
{
    segtri_exact_clear();
    segtri_exact_add_orient3d(a, b, c, d, 1.0);
    segtri_exact_normalize();
}

// The sign of orient3d(a, b, c, d), exactly.
int segtri_exact_orient3d_sign(vec3 a, vec3 b, vec3 c, vec3 d)
{
    segtri_exact_orient3d(a, b, c, d);
    return segtri_exact_sign();
}

#endif
