// vkisect: how the 2D broad phase's kernels (shaders/seg2d_bvh.comp,
// shaders/seg2d_groups.comp) read B in BVH slot order (binding 1) and each
// slot's B index (binding SEG2D_SLOT_INDEX_BINDING, which the includer
// defines): as uniform texel buffers of 16-byte texels and of words
// (PairKernel::texel_bindings in host/src/pair_gpu.hpp: llvmpipe fetches a
// texel for all lanes at once, where it loads from a storage buffer lane by
// lane; BENCHMARKS.md, "Texel buffers"), or with VKISECT_STORAGE_READS (the
// kernels' storage twins, for B past the device's maxTexelBufferElements)
// as storage buffers. GLSL only.

#ifndef VKISECT_SEG2D_SLOT_READS_GLSL
#define VKISECT_SEG2D_SLOT_READS_GLSL

#if defined(VKISECT_STORAGE_READS)
layout(std430, set = 0, binding = 1) readonly buffer SegmentsB { vec4 seg_b[]; };
layout(std430, set = 0, binding = SEG2D_SLOT_INDEX_BINDING) readonly buffer SegmentIndex { uint segment_indices[]; };
#else
layout(set = 0, binding = 1) uniform usamplerBuffer seg_b_texels;
layout(set = 0, binding = SEG2D_SLOT_INDEX_BINDING) uniform usamplerBuffer segment_index_texels;
#endif

// B's segment in `slot`, (x0, y0, x1, y1).
vec4 segment_b(uint slot)
{
#if defined(VKISECT_STORAGE_READS)
    return seg_b[slot];
#else
    return uintBitsToFloat(texelFetch(seg_b_texels, int(slot)));
#endif
}

// The B index of the segment in `slot`.
uint segment_index(uint slot)
{
#if defined(VKISECT_STORAGE_READS)
    return segment_indices[slot];
#else
    return texelFetch(segment_index_texels, int(slot)).x;
#endif
}

#endif
