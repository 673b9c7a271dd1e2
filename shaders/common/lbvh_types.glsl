// vkisect: the device LBVH build's push constants and work-buffer layout
// (shaders/lbvh_build.comp), in the GLSL/C++ subset of seg2d_types.glsl;
// host/src/lbvh_build.cpp sizes and records it.
//
// The work buffer, in uint words, for n triangles and
// blocks = ceil(n / LBVH_BLOCK):
//   keys0 [n], values0 [n], keys1 [n], values1 [n]   the radix sort's ping-pong
//   hist  [LBVH_RADIX * blocks]                      digit counts, then their offsets
//   state [8]                                        the centroids' bounds (6 floats' bits)
//   pos   [2n - 1]                                   where each Karras node is written
//   range [2 (n - 1)]                                each internal node's first and last leaf
// The box tree (its own buffer, 6 floats an entry): level 0 holds n boxes,
// level l + 1 ceil(size(l) / 2), up to a level of one entry.

#ifndef VKISECT_LBVH_TYPES_GLSL
#define VKISECT_LBVH_TYPES_GLSL

const uint LBVH_RADIX = 16u;          // 4-bit digits: eight passes sort 30-bit codes
const uint LBVH_PER_INVOCATION = 16u; // keys per invocation of the sort passes
const uint LBVH_BLOCK = 1024u;        // keys per workgroup of the sort passes (64 invocations)
const uint LBVH_SORT_PASSES = 8u;

// Push constants of every LBVH kernel (std430, 32 bytes).
struct LbvhDispatch {
    uint count; // triangles
    uint shift; // sort passes: the digit's lowest bit
    uint flip;  // sort passes: 0 reads keys0/values0 and writes keys1/values1, 1 the reverse
    uint reserved0;
    uint reserved1;
    uint reserved2;
    uint reserved3;
    uint reserved4;
};

uint lbvh_blocks(uint n)
{
    return (n + LBVH_BLOCK - 1u) / LBVH_BLOCK;
}

uint lbvh_keys(uint which, uint n)
{
    return which == 0u ? 0u : 2u * n;
}

uint lbvh_values(uint which, uint n)
{
    return which == 0u ? n : 3u * n;
}

uint lbvh_hist(uint n)
{
    return 4u * n;
}

uint lbvh_state(uint n)
{
    return lbvh_hist(n) + LBVH_RADIX * lbvh_blocks(n);
}

uint lbvh_pos(uint n)
{
    return lbvh_state(n) + 8u;
}

uint lbvh_range(uint n)
{
    return lbvh_pos(n) + 2u * n - 1u;
}

// Words of the work buffer (n >= 1).
uint lbvh_work_words(uint n)
{
    return lbvh_range(n) + 2u * (n - 1u);
}

uint lbvh_box_level_size(uint n, uint level)
{
    uint size = n;
    for (uint l = 0u; l < level; ++l) {
        size = (size + 1u) / 2u;
    }
    return size;
}

uint lbvh_box_level_offset(uint n, uint level)
{
    uint offset = 0u;
    uint size = n;
    for (uint l = 0u; l < level; ++l) {
        offset += size;
        size = (size + 1u) / 2u;
    }
    return offset;
}

// Levels of the box tree (the top one holds one entry).
uint lbvh_box_levels(uint n)
{
    uint levels = 1u;
    for (uint size = n; size > 1u; size = (size + 1u) / 2u) {
        ++levels;
    }
    return levels;
}

// Entries of the box tree, all levels.
uint lbvh_box_entries(uint n)
{
    return lbvh_box_level_offset(n, lbvh_box_levels(n));
}

#endif
