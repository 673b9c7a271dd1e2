// vkisect: a triangle's conservative box (bvh_types.glsl states the
// padding), shared by the host build (host/src/bvh_build.cpp) and the
// device refit (shaders/bvh_refit.comp), in the GLSL/C++ subset of
// seg2d_types.glsl. min and max round nothing; the padding's own rounding
// only changes a margin.

#ifndef VKISECT_BVH_BOX_GLSL
#define VKISECT_BVH_BOX_GLSL

#include "bvh_types.glsl"

struct BvhBox {
    vec3 lo;
    vec3 hi;
};

BvhBox bvh_triangle_box(vec3 a, vec3 b, vec3 c)
{
    vec3 lo = min(a, min(b, c));
    vec3 hi = max(a, max(b, c));
    vec3 e = hi - lo;
    vec3 m = max(abs(lo), abs(hi));
    float pad = max(e.x, max(e.y, e.z)) * BVH_TRIANGLE_PAD_EXTENT + max(m.x, max(m.y, m.z)) * BVH_TRIANGLE_PAD_MAGNITUDE;
    BvhBox box;
    box.lo = lo - vec3(pad);
    box.hi = hi + vec3(pad);
    return box;
}

// A 2D segment's box in the plane z = 0 (the 2D broad phase, which runs
// the 3D traversal at z = 0): its exact bounds, min and max of its
// endpoints, widened outward as a triangle's (a segment is the triangle
// p0 p1 p1). The margin keeps the pairs the float formula accepts a little
// off the exact segments (ACCURACY.md) among the candidates, so that the
// broad phase reports what all pairs do; pairs meeting exactly at the
// exact bounds' edge are inside it.
BvhBox bvh_segment2d_box(vec2 p0, vec2 p1)
{
    return bvh_triangle_box(vec3(p0.x, p0.y, 0.0f), vec3(p1.x, p1.y, 0.0f), vec3(p1.x, p1.y, 0.0f));
}

#endif
