#version 450
#extension GL_GOOGLE_include_directive : require
// A round point sprite: draw.colour inside, a ring of draw.colour2 at its
// rim (the outer 30% of the radius).
#include "view_common.glsl"

layout(location = 0) out vec4 colour;

void main()
{
    float r = length(gl_PointCoord * 2.0 - 1.0);
    if (r > 1.0) {
        discard;
    }
    colour = r > 0.7 ? draw.colour2 : draw.colour;
}
