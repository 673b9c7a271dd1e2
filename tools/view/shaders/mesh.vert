#version 450
#extension GL_GOOGLE_include_directive : require
// The mesh: three vertices per triangle, read from vkisect's input layout
// (Triangle3D, 9 floats). Passes the triangle's normal (flat shading) and
// the vertex's barycentric coordinates (edges).
#include "view_common.glsl"

layout(std430, set = 0, binding = 0) readonly buffer Triangles { float v[]; };

layout(location = 0) flat out vec3 normal;
layout(location = 1) out vec3 barycentric;

void main()
{
    uint tri = uint(gl_VertexIndex) / 3u;
    uint corner = uint(gl_VertexIndex) % 3u;
    uint k = 9u * tri;
    vec3 v0 = vec3(v[k], v[k + 1u], v[k + 2u]);
    vec3 v1 = vec3(v[k + 3u], v[k + 4u], v[k + 5u]);
    vec3 v2 = vec3(v[k + 6u], v[k + 7u], v[k + 8u]);
    normal = cross(v1 - v0, v2 - v0);
    barycentric = vec3(corner == 0u ? 1.0 : 0.0, corner == 1u ? 1.0 : 0.0, corner == 2u ? 1.0 : 0.0);
    vec3 p = corner == 0u ? v0 : (corner == 1u ? v1 : v2);
    gl_Position = draw.world_to_clip * vec4(p, 1.0);
}
