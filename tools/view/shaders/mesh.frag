#version 450
#extension GL_GOOGLE_include_directive : require
// Flat shading with a fixed light in world space, lit from either side;
// with FLAG_EDGES, the last pixel and a half inside each edge in draw.colour2.
#include "view_common.glsl"

layout(location = 0) flat in vec3 normal;
layout(location = 1) in vec3 barycentric;
layout(location = 0) out vec4 colour;

const vec3 light = vec3(0.4082, 0.8165, 0.4082); // normalize(1, 2, 1)

void main()
{
    float n = length(normal);
    float lambert = n > 0.0 ? abs(dot(normal / n, light)) : 1.0;
    vec3 lit = draw.colour.rgb * (0.35 + 0.65 * lambert);
    if ((draw.flags & FLAG_EDGES) != 0u) {
        vec3 px = barycentric / max(fwidth(barycentric), vec3(1e-6));
        if (min(px.x, min(px.y, px.z)) < 1.5) {
            lit = draw.colour2.rgb;
        }
    }
    colour = vec4(lit, 1.0);
}
