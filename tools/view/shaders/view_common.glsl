// Shared by the viewer's shaders: the per-draw push constants (renderer.cpp's
// DrawConstants, byte for byte), culling a vertex, and the screen-space quad
// that draws a line of a given width in pixels.

layout(push_constant) uniform DrawConstants {
    mat4 world_to_clip;
    vec4 colour;
    vec4 colour2;     // marker outline, mesh edges
    vec2 viewport_px; // the framebuffer's size in pixels
    float size_px;    // line width or point diameter, pixels
    uint flags;       // FLAG_* bits; bits 8 to 15: a hit kind to draw alone (0: every kind)
    float ray_reach;  // 3D: how far a ray is drawn from its origin (world units)
} draw;

const uint FLAG_RAYS = 1u;  // segments are rays: origin, then a point giving the direction
const uint FLAG_EDGES = 2u; // mesh: darken the triangles' edges
const uint FLAG_TO_CLOSEST = 4u; // 2D segments: end at their closest hit (set 1), if any

// vkisect's Hit2D record: 11 words, the kind at word 2, the point (x, y) at
// words 5 and 6, (x_end, y_end) at words 9 and 10.
const uint hit2d_words = 11u;

uint kind_filter() { return (draw.flags >> 8) & 0xffu; }

// A position outside the clip volume: the point, or a triangle made only of
// such vertices, is discarded.
const vec4 culled = vec4(2.0, 2.0, 2.0, 1.0);

// Corner `corner` (0 to 5: two triangles) of a quad draw.size_px pixels wide
// around the line from a to b (clip space), with square caps of half the
// width, so that a zero-length line is a square. The part behind the near
// plane (clip z < 0) is cut off first.
vec4 thick_line_corner(vec4 a, vec4 b, int corner)
{
    if (a.z < 0.0 && b.z < 0.0) {
        return culled;
    }
    if (a.z < 0.0) {
        a = mix(a, b, a.z / (a.z - b.z));
    } else if (b.z < 0.0) {
        b = mix(b, a, b.z / (b.z - a.z));
    }
    vec2 na = a.xy / a.w;
    vec2 nb = b.xy / b.w;
    vec2 d = (nb - na) * draw.viewport_px; // proportional to the line in pixels
    float len = length(d);
    vec2 along = len > 1e-6 ? d / len : vec2(1.0, 0.0);
    vec2 across = vec2(-along.y, along.x);
    vec2 half_width_ndc = vec2(draw.size_px) / draw.viewport_px; // (size / 2) px * (2 / viewport) NDC per px
    bool at_b = corner == 2 || corner == 4 || corner == 5;
    float side = (corner == 1 || corner == 2 || corner == 4) ? 1.0 : -1.0;
    vec4 p = at_b ? b : a;
    vec2 ndc = (at_b ? nb : na) + (across * side + along * (at_b ? 1.0 : -1.0)) * half_width_ndc;
    return vec4(ndc * p.w, p.z, p.w);
}
