#version 450
#extension GL_GOOGLE_include_directive : require
// Hit points as point sprites draw.size_px across, one vertex per record of
// vkisect's output layout (VIEW_3D: SegTriHit, 16 words, the point at words
// 7 to 9; else Hit2D, 11 words, the point at words 5 and 6; the kind at word
// 2). Records of kind 0 (disjoint: a closest-hit slot with no hit) and, with
// a kind filter, records of other kinds are culled. 3D points are pulled a
// little towards the camera so that the surface they lie on does not hide
// them.
#include "view_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Hits { uint w[]; };

#ifdef VIEW_3D
const uint record_words = 16u;
#else
const uint record_words = hit2d_words;
#endif

void main()
{
    uint base = uint(gl_VertexIndex) * record_words;
    uint kind = w[base + 2u];
    uint only = kind_filter();
    gl_PointSize = draw.size_px;
    if (kind == 0u || (only != 0u && kind != only)) {
        gl_Position = culled;
        return;
    }
#ifdef VIEW_3D
    vec3 p = vec3(uintBitsToFloat(w[base + 7u]), uintBitsToFloat(w[base + 8u]), uintBitsToFloat(w[base + 9u]));
    vec4 c = draw.world_to_clip * vec4(p, 1.0);
    c.z = max(c.z - 0.0005 * c.w, 0.0);
#else
    vec4 c = draw.world_to_clip * vec4(uintBitsToFloat(w[base + 5u]), uintBitsToFloat(w[base + 6u]), 0.0, 1.0);
#endif
    gl_Position = c;
}
