// vkisect: options every query takes (2D and 3D, GPU and CPU backends).
#pragma once

#include <cstdint>
#include <functional>

namespace vkisect {

// Called from the calling thread while a query runs: pairs tested so far, of total.
using ProgressFn = std::function<void(uint64_t done, uint64_t total)>;

// What a query did on the device. Every query given a QueryStats (through
// QueryOptions::stats) resets it to zero first, then fills it in.
struct QueryStats {
    // Command buffers submitted (the GPU backends submit one per tile and
    // pass; 0 for the CPU backends and for queries with nothing to test).
    uint32_t submits = 0;
    // Compute dispatches recorded into those submits.
    uint32_t dispatches = 0;
    // Whether device_seconds was measured: true for the GPU backends when the
    // context's queue family has timestamps (timestampValidBits != 0); false,
    // with device_seconds 0, otherwise and for the CPU backends.
    bool device_timed = false;
    // Sum over the query's submits of the GPU timestamp interval from the
    // start of its command buffer to the end (top of pipe to bottom of pipe),
    // in seconds: device time, without the host's upload, recording, waiting
    // and read-back between submits.
    double device_seconds = 0;
    // Host seconds the query spent building its broad phase (the BVH of a
    // 2D query's B side, or of a 3D query's triangles, built for the query;
    // 0 when it tested all pairs or queried a SegTriScene built before).
    double build_seconds = 0;
};

// How a query finds its candidate pairs (the broad phase): SegTriBackend's
// hits, closest, any and count; Seg2DBackend's hits, count and closest;
// pairs() always tests every pair. The results are the same with each,
// record for record (2D in float precision: where float32 judges two
// segments to meet whose boxes are apart, only all pairs reports them).
enum class Accel : uint32_t {
    automatic = 0, // a BVH where it is measured to be faster (vkisect::bvh_pays_off, scene.hpp;
                   // vkisect::seg2d_broad_phase_pays_off, seg2d.hpp)
    all_pairs = 1, // every element of A against every element of B
    bvh = 2,       // a BVH over B (3D: the triangles, SegTriScene keeps one; 2D: B's segments, or
                   // A's in a self query), built for the query
};

// How the kinds of queries are decided (the contracts of
// shaders/common/seg2d.glsl and segtri.glsl; ACCURACY.md has the figures of
// both).
enum class Precision : uint32_t {
    // Every kind (and 3D feature) equals exact arithmetic on the input
    // coordinates, for any finite float32 input: a float32 filter with a
    // static error bound decides almost every pair, an exact stage the rest.
    // 2D: the exact stage runs on the device too, in double-precision
    // expansions, so the GPU backends need the device's shaderFloat64
    // (ErrorCode::unsupported_feature otherwise; Context::has_float64). 3D:
    // watertight (a segment through a shared edge or vertex meets every
    // triangle there); the exact stage runs on the host, for the pairs the
    // GPU kernels leave undecided (no device feature needed).
    exact = 0,
    // The seed's float32 decisions: exact where every product is exact in
    // float32 (integer coordinates of magnitude <= 1000, say); touches and
    // near-parallel pairs of other inputs may be misjudged, and in 3D a
    // segment through a shared edge or vertex may miss both triangles.
    float32 = 1,
};

struct QueryOptions {
    ProgressFn progress;
    // How kinds are decided, 2D and 3D.
    Precision precision = Precision::exact;
    // The broad phase of 2D and 3D queries.
    Accel accel = Accel::automatic;
    // If set, receives the query's QueryStats (reset at its start). Asking for
    // device time adds two timestamp writes to each submit.
    QueryStats* stats = nullptr;
    // GPU tiling limits; 0 = derived from the device. Tests lower them to
    // exercise multi-tile paths on small inputs. The CPU backends ignore them.
    uint64_t max_pairs_per_dispatch = 0;
    uint64_t max_binding_bytes = 0;
    // GPU scenes: node steps a segment's traversal may take on the device
    // before the host finishes it; 0 = the device's default (8,000 on CPU
    // devices, whose llvmpipe caps a shader's loop iterations; unbounded on
    // others). Tests lower it to exercise the host's completion.
    uint32_t max_traversal_steps = 0;
    // GPU BVH queries (scenes, the 2D broad phase): the most texels the
    // library's buffers (nodes, primitives, slot indices) may have for its
    // kernels to read them as texel buffers, faster on lavapipe; larger
    // buffers are read as storage buffers. 0 = the device's
    // maxTexelBufferElements. Tests lower it to exercise the storage reads.
    uint64_t max_texel_buffer_elements = 0;
};

} // namespace vkisect
