#version 450
#extension GL_GOOGLE_include_directive : require
// One colour: draw.colour.
#include "view_common.glsl"

layout(location = 0) out vec4 colour;

void main() { colour = draw.colour; }
