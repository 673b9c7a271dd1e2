#version 450
#extension GL_GOOGLE_include_directive : require
// The shared part of each 2D overlap as a line draw.size_px wide: one
// instance per Hit2D record (11 words), six vertices each, from (x, y) at
// words 5 and 6 to (x_end, y_end) at words 9 and 10. Records of other kinds
// are culled.
#include "view_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Hits { uint w[]; };

const uint kind_overlap = 5u;

void main()
{
    uint base = uint(gl_InstanceIndex) * hit2d_words;
    if (w[base + 2u] != kind_overlap) {
        gl_Position = culled;
        return;
    }
    vec4 a = draw.world_to_clip * vec4(uintBitsToFloat(w[base + 5u]), uintBitsToFloat(w[base + 6u]), 0.0, 1.0);
    vec4 b = draw.world_to_clip * vec4(uintBitsToFloat(w[base + 9u]), uintBitsToFloat(w[base + 10u]), 0.0, 1.0);
    gl_Position = thick_line_corner(a, b, gl_VertexIndex);
}
