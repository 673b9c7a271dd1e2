// vkisect: how a BVH kernel reads its nodes (GLSL only; the scene kernels,
// shaders/segtri_bvh.comp and shaders/seg2d_bvh.comp), bound at binding 4:
// as a uniform texel buffer of RGBA32UI texels, two per node, (lo, first)
// and (hi, count) (PairKernel::texel_bindings in host/src/pair_gpu.hpp:
// llvmpipe fetches a texel for all lanes at once, where it loads from a
// storage buffer lane by lane; BENCHMARKS.md, "Texel buffers"), or with
// VKISECT_STORAGE_READS (the kernels' storage twins, for buffers past the
// device's maxTexelBufferElements) as a storage buffer of bvh_types.glsl's
// 32-byte BvhNode.

#ifndef VKISECT_BVH_NODE_READS_GLSL
#define VKISECT_BVH_NODE_READS_GLSL

#if defined(VKISECT_STORAGE_READS)
layout(std430, set = 0, binding = 4) readonly buffer Nodes { BvhNode nodes[]; };

BvhNode bvh_node(uint i)
{
    return nodes[i];
}
#else
layout(set = 0, binding = 4) uniform usamplerBuffer bvh_node_texels;

BvhNode bvh_node(uint i)
{
    uvec4 lo_first = texelFetch(bvh_node_texels, int(2u * i));
    uvec4 hi_count = texelFetch(bvh_node_texels, int(2u * i + 1u));
    BvhNode n;
    n.lo = uintBitsToFloat(lo_first.xyz);
    n.first = lo_first.w;
    n.hi = uintBitsToFloat(hi_count.xyz);
    n.count = hi_count.w;
    return n;
}
#endif

#endif
