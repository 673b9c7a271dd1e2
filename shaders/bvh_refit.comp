#version 450
// vkisect: a scene's refit from an engine's indexed mesh, on the device.
// Two variants chosen at build time with -D (host/CMakeLists.txt):
//   BVH_REFIT_MODE_GATHER  slots [first, first + count): the scene's triangle
//                          in slot s becomes the engine's triangle
//                          triangle_index[s] (three uint32 indices into float3
//                          positions `vertex_stride` floats apart); an index at
//                          or past vertex_count gives NaN coordinates, which no
//                          segment hits. With pc.in_order, triangle s goes to
//                          position s instead (the device build's input).
//   BVH_REFIT_MODE_LEVEL   the nodes levels[first .. first + count), all of one
//                          depth: a leaf's box from its triangles
//                          (bvh_triangle_box), an inner node's from its two
//                          children (refit before it: the host records the
//                          deepest level first, a barrier after each)
// Bindings: 0 vertex positions (floats), 1 indices (uint), 2 the scene's
// triangles (9 floats a slot), 3 its nodes, 4 its slot -> triangle index, 5
// its nodes ordered by depth.
#extension GL_GOOGLE_include_directive : require

#include "common/bvh_box.glsl"

layout(local_size_x = 64) in;
layout(push_constant) uniform PushConstants { BvhRefitDispatch pc; };

layout(std430, set = 0, binding = 0) readonly buffer Vertices { float vertex_data[]; };
layout(std430, set = 0, binding = 1) readonly buffer Indices { uint index_data[]; };
layout(std430, set = 0, binding = 2) buffer Triangles { float tri_data[]; };
layout(std430, set = 0, binding = 3) buffer Nodes { BvhNode nodes[]; };
layout(std430, set = 0, binding = 4) readonly buffer TriangleIndex { uint triangle_index[]; };
layout(std430, set = 0, binding = 5) readonly buffer Levels { uint levels[]; };

vec3 slot_vertex(uint slot, uint k)
{
    uint o = 9u * slot + 3u * k;
    return vec3(tri_data[o], tri_data[o + 1u], tri_data[o + 2u]);
}

void main()
{
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) {
        return;
    }
#if defined(BVH_REFIT_MODE_GATHER)
    uint slot = pc.first + i;
    uint t = pc.in_order != 0u ? slot : triangle_index[slot];
    for (uint k = 0u; k < 3u; ++k) {
        uint v = index_data[3u * t + k];
        vec3 p = vec3(uintBitsToFloat(0x7fc00000u));
        if (v < pc.vertex_count) {
            uint o = v * pc.vertex_stride;
            p = vec3(vertex_data[o], vertex_data[o + 1u], vertex_data[o + 2u]);
        }
        tri_data[9u * slot + 3u * k] = p.x;
        tri_data[9u * slot + 3u * k + 1u] = p.y;
        tri_data[9u * slot + 3u * k + 2u] = p.z;
    }
#elif defined(BVH_REFIT_MODE_LEVEL)
    uint index = levels[pc.first + i];
    BvhNode n = nodes[index];
    vec3 lo = vec3(BVH_FAR);
    vec3 hi = vec3(-BVH_FAR);
    if (n.count != 0u) {
        for (uint k = 0u; k < n.count; ++k) {
            BvhBox b = bvh_triangle_box(slot_vertex(n.first + k, 0u), slot_vertex(n.first + k, 1u),
                                        slot_vertex(n.first + k, 2u));
            lo = min(lo, b.lo);
            hi = max(hi, b.hi);
        }
    } else {
        lo = min(nodes[n.first].lo, nodes[n.first + 1u].lo);
        hi = max(nodes[n.first].hi, nodes[n.first + 1u].hi);
    }
    nodes[index].lo = lo;
    nodes[index].hi = hi;
#else
#error "define BVH_REFIT_MODE_GATHER or BVH_REFIT_MODE_LEVEL"
#endif
}
