// How a pair query (A elements x B elements, 2D or 3D) is cut into
// dispatches that respect a device's limits.
#pragma once

#include <cstdint>
#include <vector>

namespace vkisect::detail {

struct TilingLimits {
    uint64_t max_binding_bytes;      // maxStorageBufferRange (or lower)
    uint64_t max_workgroups_x;       // maxComputeWorkGroupCount[0]
    uint64_t max_pairs_per_dispatch; // bounds one dispatch's duration
    uint64_t workgroup_size;         // fewest A elements a workgroup processes (64 invocations, one each or more)
    uint64_t max_b_per_dispatch;     // loop iterations of one invocation (see below)
    uint64_t max_texel_elements;     // maxTexelBufferElements (or lower)
};

// Mesa's llvmpipe (lavapipe) ends every loop of an invocation silently after
// 65535 iterations in all (LP_MAX_TGSI_LOOP_ITERATIONS in gallivm, "shared
// between every loop in a shader"; measured here on Mesa 22.3.6: a B range
// of 70000 counted only the first 63551). The kernels run passes of one
// iteration per B element (two, or PairShape::b_iterations), and no loop
// inside a pair test, so B ranges are capped so that they stay below it on
// every device.
constexpr uint64_t default_max_b_per_dispatch = 24576;

// The buffers one query binds, in bytes per element.
struct PairShape {
    uint64_t a_bytes;     // one A element (2D segment 16, 3D segment 24)
    uint64_t b_bytes;     // one B element (2D segment 16, triangle 36)
    uint64_t per_a_bytes; // the per-A output of a tile (counts 4, closest records 64)
    uint64_t hit_bytes;   // hits queries: one hit record; 0 for other queries
    bool dense_pairs;     // pairs queries: one 4-byte kind per pair of a tile
    // Loop iterations of an invocation per B element (the kernels': two
    // passes, or more, PairKernel::b_iterations): B ranges are capped at
    // max_b_per_dispatch * 2 / b_iterations.
    uint64_t b_iterations = 2;
};

// One dispatch: A elements [a_begin, a_begin + a_count) against B elements
// [b_begin, b_begin + b_count). Tiles are ordered by A range, then B range;
// every tile start is a multiple of `alignment_elements`.
struct PairTile {
    uint64_t a_begin, a_count;
    uint64_t b_begin, b_count;
    bool first_b_tile; // the first tile of its A range
};

struct PairTiling {
    uint64_t a_tile = 0; // A elements per tile (the last may be shorter)
    uint64_t b_tile = 0; // B elements per tile
    std::vector<PairTile> tiles;
    uint64_t tested_pairs = 0; // sum of a_count * b_count (the work, for progress)
    bool several_b_tiles = false;
};

// Tile sizes are multiples of alignment_elements (64), so that every bound
// range starts at a multiple of 64 * (a multiple of 4) = 256 bytes, which
// satisfies any minStorageBufferOffsetAlignment (at most 256); element sizes
// must be multiples of 4. Self queries (A against itself, j > i) start each A
// range's B ranges at the A range's start. For hits, one A element's hits in
// one B tile always fit one binding (b_tile * hit_bytes <= max_binding_bytes);
// for dense pairs, one tile's kinds do (a_tile * b_tile * 4 bytes).
// Throws Error(invalid_input) when max_binding_bytes cannot hold 64 elements.
PairTiling plan_pair_tiles(uint64_t n_a, uint64_t n_b, bool self, const PairShape& shape, const TilingLimits& limits);

constexpr uint64_t alignment_elements = 64;
// Hits queries: at most this many A elements a tile, so that the device-side
// scan of a tile's counts (shaders/hit_scan.comp, 9 loop iterations per 256
// elements) stays inside llvmpipe's loop limit.
constexpr uint64_t max_hit_scan_elements = uint64_t(1) << 19;

} // namespace vkisect::detail
