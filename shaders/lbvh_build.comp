#version 450
// vkisect: a scene's BVH built on the device, an LBVH (Karras 2012,
// "Maximizing Parallelism in the Construction of BVHs, Octrees, and k-d
// Trees"): Morton codes of the triangles' centroids, a stable radix sort,
// the hierarchy from the sorted codes, boxes fitted bottom-up. One source,
// nine variants chosen at build time with -D (host/CMakeLists.txt), run in
// this order with a compute-to-compute barrier after each
// (host/src/lbvh_build.cpp):
//   LBVH_MODE_BOUNDS        one workgroup: the bounds of the centroids (state)
//   LBVH_MODE_MORTON        per triangle i: keys0[i] = its 30-bit Morton code,
//                           values0[i] = i
//   LBVH_MODE_SORT_COUNT    per block of 1024 keys: the histogram of the digit
//                           (4 bits from pc.shift) into hist[digit * blocks + block]
//   LBVH_MODE_SORT_SCAN     one workgroup: hist becomes its exclusive prefix sum
//   LBVH_MODE_SORT_SCATTER  per block: each key (and value) to its place, stably
//   (count, scan, scatter eight times, shifts 0 to 28, ping-ponging between
//   keys0/values0 and keys1/values1: the sorted keys end in keys0)
//   LBVH_MODE_HIERARCHY     per internal node i < n - 1: its two children and
//                           the range of sorted leaves it covers
//   LBVH_MODE_LEAVES        per leaf: its triangle to its slot, its box (node
//                           and level 0 of the box tree)
//   LBVH_MODE_BOX_LEVEL     the box tree's level pc.shift from the one below
//                           (levels 1 .. while above one entry)
//   LBVH_MODE_FIT           per internal node: the union of its leaves' boxes,
//                           O(log n) box-tree entries
// The boxes are fitted without any communication between invocations of
// one dispatch: a bottom-up pass with atomic arrival flags, the paper's,
// needs a memory barrier inside a loop, and Mesa 22.3's llvmpipe ends such
// a loop after its first iteration (measured; BENCHMARKS.md).
//
// The tree in bvh_types.glsl's layout: node 0 is the root (internal node 0,
// or the leaf when n == 1); the children of internal node k are nodes
// 2k + 1 and 2k + 2 (adjacent); a leaf holds one triangle, slot = its rank
// in Morton order. Karras's internal nodes are 0 .. n - 2, its leaves
// n - 1 .. 2n - 2 (leaf k: sorted position k); pos[c] is where node c is
// written. The box tree is a segment tree over the leaves' boxes in sorted
// order: level 0 the n leaf boxes, each level above the unions of pairs. Equal codes are ordered by sorted position (the paper's
// tie-break), so every level splits on a distinct bit of (code, position):
// depth <= 30 + 27 for the 2^27 triangles a binding can hold at most, within
// BVH_STACK_SIZE. Boxes are bvh_triangle_box's, conservative as the host
// build's; only the tree's shape differs.
//
// Bindings: 0 triangles in input order (9 floats each), 1 the work buffer
// (uint; layout in lbvh_types.glsl), 2 the nodes (BvhNode, 2n - 1), 3 the
// triangles in slot order (9 floats each), 4 each slot's triangle index, 5
// the box tree (6 floats an entry; lbvh_types.glsl).
#extension GL_GOOGLE_include_directive : require

#include "common/bvh_box.glsl"
#include "common/lbvh_types.glsl"

layout(local_size_x = 64) in;
layout(push_constant) uniform PushConstants { LbvhDispatch pc; };

layout(std430, set = 0, binding = 0) readonly buffer Triangles { float tri_data[]; };
layout(std430, set = 0, binding = 1) buffer Work { uint work[]; };
layout(std430, set = 0, binding = 2) buffer Nodes { BvhNode nodes[]; };
layout(std430, set = 0, binding = 3) writeonly buffer SlotTriangles { float slot_data[]; };
layout(std430, set = 0, binding = 4) writeonly buffer TriangleIndex { uint triangle_index[]; };
layout(std430, set = 0, binding = 5) buffer BoxTree { float box_data[]; };

BvhBox load_box(uint e)
{
    BvhBox b;
    b.lo = vec3(box_data[6u * e], box_data[6u * e + 1u], box_data[6u * e + 2u]);
    b.hi = vec3(box_data[6u * e + 3u], box_data[6u * e + 4u], box_data[6u * e + 5u]);
    return b;
}

void store_box(uint e, BvhBox b)
{
    box_data[6u * e] = b.lo.x;
    box_data[6u * e + 1u] = b.lo.y;
    box_data[6u * e + 2u] = b.lo.z;
    box_data[6u * e + 3u] = b.hi.x;
    box_data[6u * e + 4u] = b.hi.y;
    box_data[6u * e + 5u] = b.hi.z;
}

vec3 tri_vertex(uint t, uint k)
{
    uint o = 9u * t + 3u * k;
    return vec3(tri_data[o], tri_data[o + 1u], tri_data[o + 2u]);
}

// The centre of the triangle's exact bounds (the host build's centroid).
vec3 centroid_of(uint t)
{
    vec3 a = tri_vertex(t, 0u);
    vec3 b = tri_vertex(t, 1u);
    vec3 c = tri_vertex(t, 2u);
    return (min(a, min(b, c)) + max(a, max(b, c))) * 0.5f;
}

uint n_triangles()
{
    return pc.count;
}

#if defined(LBVH_MODE_BOUNDS)
shared vec3 s_lo[64];
shared vec3 s_hi[64];

void main()
{
    uint n = n_triangles();
    uint l = gl_LocalInvocationID.x;
    vec3 lo = vec3(BVH_FAR);
    vec3 hi = vec3(-BVH_FAR);
    for (uint t = l; t < n; t += 64u) {
        vec3 c = centroid_of(t);
        lo = min(lo, c);
        hi = max(hi, c);
    }
    s_lo[l] = lo;
    s_hi[l] = hi;
    barrier();
    if (l == 0u) {
        for (uint k = 1u; k < 64u; ++k) {
            lo = min(lo, s_lo[k]);
            hi = max(hi, s_hi[k]);
        }
        uint state = lbvh_state(n);
        work[state] = floatBitsToUint(lo.x);
        work[state + 1u] = floatBitsToUint(lo.y);
        work[state + 2u] = floatBitsToUint(lo.z);
        work[state + 3u] = floatBitsToUint(hi.x);
        work[state + 4u] = floatBitsToUint(hi.y);
        work[state + 5u] = floatBitsToUint(hi.z);
    }
}

#elif defined(LBVH_MODE_MORTON)
// The 10 low bits of v spread to every third bit.
uint spread_bits(uint v)
{
    v = (v * 0x00010001u) & 0xFF0000FFu;
    v = (v * 0x00000101u) & 0x0F00F00Fu;
    v = (v * 0x00000011u) & 0xC30C30C3u;
    v = (v * 0x00000005u) & 0x49249249u;
    return v;
}

void main()
{
    uint n = n_triangles();
    uint i = gl_GlobalInvocationID.x;
    if (i >= n) {
        return;
    }
    uint state = lbvh_state(n);
    vec3 lo = vec3(uintBitsToFloat(work[state]), uintBitsToFloat(work[state + 1u]), uintBitsToFloat(work[state + 2u]));
    vec3 hi = vec3(uintBitsToFloat(work[state + 3u]), uintBitsToFloat(work[state + 4u]), uintBitsToFloat(work[state + 5u]));
    vec3 extent = hi - lo;
    vec3 c = centroid_of(i) - lo;
    // Each axis quantised to 10 bits over the centroids' extent (0 where it is empty).
    vec3 q = vec3(extent.x > 0.0f ? c.x / extent.x : 0.0f, extent.y > 0.0f ? c.y / extent.y : 0.0f,
                  extent.z > 0.0f ? c.z / extent.z : 0.0f);
    uvec3 cell = uvec3(clamp(q * 1024.0f, vec3(0.0f), vec3(1023.0f)));
    work[lbvh_keys(0u, n) + i] = (spread_bits(cell.x) << 2) | (spread_bits(cell.y) << 1) | spread_bits(cell.z);
    work[lbvh_values(0u, n) + i] = i;
    if (n == 1u) {
        work[lbvh_pos(n)] = 0u; // the leaf is the root
    }
}

#elif defined(LBVH_MODE_SORT_COUNT) || defined(LBVH_MODE_SORT_SCATTER)
// Invocation l of block g holds the keys g * 1024 + l * 16 .. + 16, in
// order: the scatter's ranks follow key order, so the sort is stable.
shared uint s_count[LBVH_RADIX * 64u]; // [digit * 64 + invocation]

void main()
{
    uint n = n_triangles();
    uint l = gl_LocalInvocationID.x;
    uint block = gl_WorkGroupID.x;
    uint blocks = lbvh_blocks(n);
    uint in_keys = lbvh_keys(pc.flip, n);
    uint first = block * LBVH_BLOCK + l * LBVH_PER_INVOCATION;
    uint counts[LBVH_RADIX];
    for (uint d = 0u; d < LBVH_RADIX; ++d) {
        counts[d] = 0u;
    }
    for (uint k = 0u; k < LBVH_PER_INVOCATION; ++k) {
        if (first + k < n) {
            ++counts[(work[in_keys + first + k] >> pc.shift) & (LBVH_RADIX - 1u)];
        }
    }
    for (uint d = 0u; d < LBVH_RADIX; ++d) {
        s_count[d * 64u + l] = counts[d];
    }
    barrier();
#if defined(LBVH_MODE_SORT_COUNT)
    if (l < LBVH_RADIX) {
        uint total = 0u;
        for (uint k = 0u; k < 64u; ++k) {
            total += s_count[l * 64u + k];
        }
        work[lbvh_hist(n) + l * blocks + block] = total;
    }
#else
    // Each digit's counts become exclusive prefix sums over the invocations.
    if (l < LBVH_RADIX) {
        uint running = 0u;
        for (uint k = 0u; k < 64u; ++k) {
            uint c = s_count[l * 64u + k];
            s_count[l * 64u + k] = running;
            running += c;
        }
    }
    barrier();
    uint in_values = lbvh_values(pc.flip, n);
    uint out_keys = lbvh_keys(1u - pc.flip, n);
    uint out_values = lbvh_values(1u - pc.flip, n);
    uint base[LBVH_RADIX];
    for (uint d = 0u; d < LBVH_RADIX; ++d) {
        base[d] = work[lbvh_hist(n) + d * blocks + block] + s_count[d * 64u + l];
    }
    for (uint k = 0u; k < LBVH_PER_INVOCATION; ++k) {
        if (first + k < n) {
            uint key = work[in_keys + first + k];
            uint d = (key >> pc.shift) & (LBVH_RADIX - 1u);
            uint to = base[d]++;
            work[out_keys + to] = key;
            work[out_values + to] = work[in_values + first + k];
        }
    }
#endif
}

#elif defined(LBVH_MODE_SORT_SCAN)
shared uint s_total[64];

void main()
{
    uint n = n_triangles();
    uint l = gl_LocalInvocationID.x;
    uint hist = lbvh_hist(n);
    uint size = LBVH_RADIX * lbvh_blocks(n);
    uint per = (size + 63u) / 64u;
    uint begin = min(size, l * per);
    uint end = min(size, begin + per);
    uint total = 0u;
    for (uint k = begin; k < end; ++k) {
        total += work[hist + k];
    }
    s_total[l] = total;
    barrier();
    uint offset = 0u;
    for (uint k = 0u; k < l; ++k) {
        offset += s_total[k];
    }
    for (uint k = begin; k < end; ++k) {
        uint c = work[hist + k];
        work[hist + k] = offset;
        offset += c;
    }
}

#elif defined(LBVH_MODE_HIERARCHY)
// Karras's delta: the length of the common prefix of the (code, position)
// keys of sorted positions i and j, or -1 for j outside the leaves.
int delta(int i, int j, int n, uint keys)
{
    if (j < 0 || j >= n) {
        return -1;
    }
    uint a = work[keys + uint(i)];
    uint b = work[keys + uint(j)];
    if (a != b) {
        return 31 - findMSB(a ^ b);
    }
    return 32 + 31 - findMSB(uint(i) ^ uint(j));
}

// Writes the node descriptor of child `c` (Karras id) of internal node k at
// node 2k + 1 + side: a leaf's slot is written by the boxes pass.
void link(uint k, uint side, uint c, uint n)
{
    uint at = 2u * k + 1u + side;
    work[lbvh_pos(n) + c] = at;
    if (c < n - 1u) {
        nodes[at].first = 2u * c + 1u;
        nodes[at].count = 0u;
    }
}

void main()
{
    uint n = n_triangles();
    uint gi = gl_GlobalInvocationID.x;
    if (gi + 1u >= n) {
        return;
    }
    int i = int(gi);
    int ni = int(n);
    uint keys = lbvh_keys(0u, n);
    int d = delta(i, i + 1, ni, keys) - delta(i, i - 1, ni, keys) >= 0 ? 1 : -1;
    int delta_min = delta(i, i - d, ni, keys);
    int lmax = 2;
    while (delta(i, i + lmax * d, ni, keys) > delta_min) {
        lmax *= 2;
    }
    int l = 0;
    for (int t = lmax / 2; t >= 1; t /= 2) {
        if (delta(i, i + (l + t) * d, ni, keys) > delta_min) {
            l += t;
        }
    }
    int j = i + l * d;
    int delta_node = delta(i, j, ni, keys);
    int s = 0;
    int t = l;
    do {
        t = (t + 1) / 2;
        if (delta(i, i + (s + t) * d, ni, keys) > delta_node) {
            s += t;
        }
    } while (t > 1);
    int gamma = i + s * d + min(d, 0);
    uint left = min(i, j) == gamma ? n - 1u + uint(gamma) : uint(gamma);
    uint right = max(i, j) == gamma + 1 ? n - 1u + uint(gamma + 1) : uint(gamma + 1);
    link(gi, 0u, left, n);
    link(gi, 1u, right, n);
    work[lbvh_range(n) + 2u * gi] = uint(min(i, j));
    work[lbvh_range(n) + 2u * gi + 1u] = uint(max(i, j));
    if (gi == 0u) {
        work[lbvh_pos(n)] = 0u; // the root
        nodes[0].first = 1u;
        nodes[0].count = 0u;
    }
}

#elif defined(LBVH_MODE_LEAVES)
void main()
{
    uint n = n_triangles();
    uint k = gl_GlobalInvocationID.x;
    if (k >= n) {
        return;
    }
    uint t = work[lbvh_values(0u, n) + k];
    vec3 a = tri_vertex(t, 0u);
    vec3 b = tri_vertex(t, 1u);
    vec3 c = tri_vertex(t, 2u);
    for (uint m = 0u; m < 3u; ++m) {
        vec3 v = m == 0u ? a : (m == 1u ? b : c);
        slot_data[9u * k + 3u * m] = v.x;
        slot_data[9u * k + 3u * m + 1u] = v.y;
        slot_data[9u * k + 3u * m + 2u] = v.z;
    }
    triangle_index[k] = t;
    BvhBox box = bvh_triangle_box(a, b, c);
    store_box(k, box);
    uint at = work[lbvh_pos(n) + n - 1u + k];
    nodes[at].lo = box.lo;
    nodes[at].hi = box.hi;
    nodes[at].first = k;
    nodes[at].count = 1u;
}

#elif defined(LBVH_MODE_BOX_LEVEL)
// Level pc.shift of the box tree: entry e is the union of entries 2e and
// 2e + 1 (if any) of the level below.
void main()
{
    uint n = n_triangles();
    uint e = gl_GlobalInvocationID.x;
    uint below = lbvh_box_level_offset(n, pc.shift - 1u);
    uint below_size = lbvh_box_level_size(n, pc.shift - 1u);
    if (e >= lbvh_box_level_size(n, pc.shift)) {
        return;
    }
    BvhBox box = load_box(below + 2u * e);
    if (2u * e + 1u < below_size) {
        BvhBox other = load_box(below + 2u * e + 1u);
        box.lo = min(box.lo, other.lo);
        box.hi = max(box.hi, other.hi);
    }
    store_box(lbvh_box_level_offset(n, pc.shift) + e, box);
}

#elif defined(LBVH_MODE_FIT)
// Internal node k's box: the union of its leaves' (the sorted positions
// first .. last, from the hierarchy pass), from the box tree in O(log n).
void main()
{
    uint n = n_triangles();
    uint k = gl_GlobalInvocationID.x;
    if (k + 1u >= n) {
        return;
    }
    uint lo_i = work[lbvh_range(n) + 2u * k];
    uint hi_i = work[lbvh_range(n) + 2u * k + 1u] + 1u; // exclusive
    vec3 lo = vec3(BVH_FAR);
    vec3 hi = vec3(-BVH_FAR);
    uint level = 0u;
    while (lo_i < hi_i) {
        uint offset = lbvh_box_level_offset(n, level);
        if ((lo_i & 1u) != 0u) {
            BvhBox b = load_box(offset + lo_i);
            lo = min(lo, b.lo);
            hi = max(hi, b.hi);
            ++lo_i;
        }
        if ((hi_i & 1u) != 0u) {
            --hi_i;
            BvhBox b = load_box(offset + hi_i);
            lo = min(lo, b.lo);
            hi = max(hi, b.hi);
        }
        lo_i >>= 1u;
        hi_i >>= 1u;
        ++level;
    }
    uint at = work[lbvh_pos(n) + k];
    nodes[at].lo = lo;
    nodes[at].hi = hi;
}

#else
#error "define one of LBVH_MODE_BOUNDS, _MORTON, _SORT_COUNT, _SORT_SCAN, _SORT_SCATTER, _HIERARCHY, _LEAVES, _BOX_LEVEL, _FIT"
#endif
