#version 450
#extension GL_GOOGLE_include_directive : require
// Segments (or rays) as lines draw.size_px wide: six vertices per segment,
// read from vkisect's input layout (VIEW_3D: Segment3D, 6 floats; else
// Segment2D, 4 floats). A 2D ray is drawn past the view's edge; a 3D ray
// draw.ray_reach far. With FLAG_TO_CLOSEST, a 2D segment or ray with a
// closest hit (its Hit2D record in set 1, kind not disjoint) ends there
// (an overlap: where the shared part starts).
#include "view_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Segments { float v[]; };
#ifndef VIEW_3D
layout(std430, set = 1, binding = 0) readonly buffer Closest { uint c[]; };
#endif

// The parameter past 1 where the 2D clip-space line a + t (b - a) is beyond
// the view's edge (|x| or |y| = 1.5); 1 for a zero direction.
float past_view_edge(vec2 a, vec2 b)
{
    vec2 d = b - a;
    float t = 3.0e38;
    for (int i = 0; i < 2; ++i) {
        if (d[i] != 0.0) {
            t = min(t, ((d[i] > 0.0 ? 1.5 : -1.5) - a[i]) / d[i]);
        }
    }
    return t == 3.0e38 ? 1.0 : max(t, 1.0);
}

void main()
{
    uint seg = uint(gl_VertexIndex) / 6u;
    int corner = gl_VertexIndex % 6;
    bool ray = (draw.flags & FLAG_RAYS) != 0u;
#ifdef VIEW_3D
    uint k = 6u * seg;
    vec3 p0 = vec3(v[k], v[k + 1u], v[k + 2u]);
    vec3 p1 = vec3(v[k + 3u], v[k + 4u], v[k + 5u]);
    if (ray && p1 != p0) {
        p1 = p0 + normalize(p1 - p0) * draw.ray_reach;
    }
    vec4 a = draw.world_to_clip * vec4(p0, 1.0);
    vec4 b = draw.world_to_clip * vec4(p1, 1.0);
#else
    uint k = 4u * seg;
    vec4 a = draw.world_to_clip * vec4(v[k], v[k + 1u], 0.0, 1.0);
    vec4 b = draw.world_to_clip * vec4(v[k + 2u], v[k + 3u], 0.0, 1.0);
    uint hit = seg * hit2d_words;
    if ((draw.flags & FLAG_TO_CLOSEST) != 0u && c[hit + 2u] != 0u) {
        b = draw.world_to_clip * vec4(uintBitsToFloat(c[hit + 5u]), uintBitsToFloat(c[hit + 6u]), 0.0, 1.0);
    } else if (ray) {
        b = a + (b - a) * past_view_edge(a.xy, b.xy);
    }
#endif
    gl_Position = thick_line_corner(a, b, corner);
}
