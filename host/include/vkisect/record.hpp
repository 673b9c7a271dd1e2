// vkisect: recording queries into an engine's command buffer, on the
// engine's buffers.
//
// A Recorder records the same kernels the host API runs (the host API is
// built from the same tile recording, host/src/pair_gpu.hpp) into a
// VkCommandBuffer the caller owns, reading and writing VkBuffers the caller
// owns. Nothing is submitted; the caller submits and synchronizes.
//
// Layouts (std430, tightly packed, little-endian, as the public structs):
//   2D segments  Segment2D:   4 floats (x0, y0, x1, y1), 16 bytes
//   3D segments  Segment3D:   6 floats, 24 bytes
//   triangles    Triangle3D:  9 floats, 36 bytes
//   counts, any  uint32 per A element
//   pairs        uint32 kind per pair, row-major |A| x |B|
//   closest      SegTriHit, 64 bytes per segment, or Hit2D, 44 bytes per A element (kind disjoint: no hit)
//   hits         Hit2D (44 bytes) or SegTriHit (64 bytes) per hit
//   hit counter  HitCounter, 32 bytes (see below)
// Every BufferSpan offset must be a multiple of the device's
// minStorageBufferOffsetAlignment (256 is always enough), and the buffers
// need VK_BUFFER_USAGE_STORAGE_BUFFER_BIT (the hit counter also
// VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT to feed an indirect draw or dispatch).
//
// Barriers. Before: the caller makes its writes to the inputs (and to the
// element counts, when they come from a buffer) visible to
// VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT / VK_ACCESS_SHADER_READ_BIT, and
// finishes any use of the outputs. During: vkisect records
// compute-to-compute barriers between its own dispatches. After: the outputs
// were written by VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT with
// VK_ACCESS_SHADER_WRITE_BIT; the caller records the barrier from there to
// its use (e.g. VK_PIPELINE_STAGE_DRAW_INDIRECT_BIT /
// VK_ACCESS_INDIRECT_COMMAND_READ_BIT for the hit counter's draw command).
//
// Threads: one Recorder per thread; a Recorder's methods lock its Context
// while they create pipelines, so recorders on one Context may record at once.
#pragma once

#include <vkisect/query_options.hpp>

#include <vulkan/vulkan_core.h>

#include <cstdint>
#include <memory>
#include <optional>

namespace vkisect {

class Context;

// A range of a caller's buffer: [offset, offset + range).
struct BufferSpan {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0;
    VkDeviceSize range = 0; // bytes; must hold what the query reads or writes
};

// How many elements a recorded query reads: commands are recorded for `max`,
// and when `count` is set, the uint32 it holds when the commands execute
// (written by an earlier pass of the engine, no CPU round trip) cuts that
// short; a value above `max` is treated as `max`. Per-A outputs of elements
// at or past the count are left as they were.
struct ElementCount {
    uint32_t max = 0;
    std::optional<BufferSpan> count; // 4 bytes
};

// The running total of a recorded hits query and two indirect commands
// derived from it, written by the query (std430, 32 bytes).
struct HitCounter {
    uint32_t hits;           // every hit; more than the capacity means the output overflowed
    uint32_t vertex_count;   // VkDrawIndirectCommand at byte offset 4: min(hits, capacity) vertices,
    uint32_t instance_count; //   1 instance,
    uint32_t first_vertex;   //   0,
    uint32_t first_instance; //   0
    uint32_t groups_x;       // VkDispatchIndirectCommand at byte offset 20: ceil(min(hits, capacity) / 64),
    uint32_t groups_y;       //   1,
    uint32_t groups_z;       //   1
};

// 3D: segments (or rays) x triangles.
struct SegTriBuffers {
    BufferSpan segments;
    ElementCount segment_count;
    BufferSpan triangles;
    ElementCount triangle_count;
    bool rays = false;
    // How kinds are decided (query_options.hpp): float32 only, and so the
    // default here. In exact precision the device leaves the pairs within
    // its filter's bound to the host, which a recorded all-pairs query
    // cannot reach: exact throws ErrorCode::unsupported_feature (record a
    // scene query, which marks such segments scene_unfinished, or use the
    // host API, for exact 3D kinds).
    Precision precision = Precision::float32;
};

// 2D: A x B (or A against itself with self: pairs i < j; b is then unused).
struct Seg2DBuffers {
    BufferSpan a;
    ElementCount a_count;
    BufferSpan b;
    ElementCount b_count;
    bool self = false;
    bool a_rays = false;
    // How kinds are decided (query_options.hpp): exact needs the context's
    // shaderFloat64 (ErrorCode::unsupported_feature when recording without it).
    Precision precision = Precision::exact;
};

class SegTriScene;

// The segments of a recorded scene query (a GPU scene, vkisect/scene.hpp).
struct SceneBuffers {
    BufferSpan segments;
    ElementCount segment_count;
    bool rays = false;
    // Exact (the default): a segment that meets a pair the device cannot
    // decide exactly (within its filter's bound, about 1 in a million pairs
    // on random input), or a hit whose r needs the exact num and den (a
    // segment nearly parallel to the plane or starting nearly in it: 6
    // pairs for 200,000 segments of the sphere workload), is marked
    // scene_unfinished, for the host API.
    Precision precision = Precision::exact;
};

// An engine's indexed mesh in its device buffers: vertex v's position is
// the three floats at byte offset v * vertex_stride of `vertices` (a
// multiple of 4, at least 12), `vertex_count` vertices; triangle t is
// vertices indices[3 t .. 3 t + 2] (uint32). The index buffer holds as many
// triangles as the scene, in the scene's triangle order.
struct IndexedMeshBuffers {
    BufferSpan vertices;
    uint32_t vertex_count = 0;
    uint32_t vertex_stride = 12;
    BufferSpan indices;
};

// A recorded scene query marks a segment whose traversal took more node
// steps than the device allows (8000 on CPU devices, whose llvmpipe caps a
// shader's loop iterations; unbounded on GPUs), or, in exact precision, that
// met a pair the device leaves to the host, with this value instead of its
// result: as its count or any flag, or as its closest record's kind. The
// host API finishes such segments on the host; recorded queries cannot.
inline constexpr uint32_t scene_unfinished = 0xffffffffu;

class Recorder {
public:
    // The context must outlive the recorder, and the recorder every command
    // buffer it recorded into until that has completed. `tiling`: only its
    // tiling limits are used (0: the device's); tests lower them to record
    // many tiles on small inputs.
    explicit Recorder(Context& context, const QueryOptions& tiling = {});
    ~Recorder();
    Recorder(const Recorder&) = delete;
    Recorder& operator=(const Recorder&) = delete;

    // Per-A results, as the host API's count(), closest() and any().
    void segtri_count(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan counts);
    void segtri_closest(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan closest);
    void segtri_any(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan any);
    void seg2d_count(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan counts);
    // 2D closest tests every pair (the broad phase is built on the host, for
    // the host API's queries only); a self query takes every j != i.
    void seg2d_closest(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan closest);

    // The 4-byte kind of every pair into `kinds`, row-major
    // |A| x |B| for the `max` counts (pairs past the element counts are left
    // as they were). The whole matrix must fit one binding
    // (maxStorageBufferRange); dense output is for small inputs. seg2d_pairs
    // takes no self query (pass the same buffer as a and b).
    void segtri_pairs(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan kinds);
    void seg2d_pairs(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan kinds);

    // Every hit, into `hits` (room for `capacity` records; the rest are
    // counted, not stored), and the HitCounter into `counter`. Hits are
    // grouped by tile (A range, then B range) and within a tile ordered by
    // (a, b); the host API sorts, this does not.
    void segtri_hits(VkCommandBuffer cb, const SegTriBuffers& in, BufferSpan hits, uint32_t capacity,
                     BufferSpan counter);
    void seg2d_hits(VkCommandBuffer cb, const Seg2DBuffers& in, BufferSpan hits, uint32_t capacity,
                    BufferSpan counter);

    // Scenes (a GPU scene of this recorder's context).
    //
    // Refit after the engine moved the mesh's vertices (same topology): the
    // scene's triangles are gathered from `mesh` and every box refit from
    // them, one dispatch for the triangles and one per tree level, with
    // compute-to-compute barriers between them. The recorded commands write
    // the scene's own buffers when they execute: no query on the scene (host
    // or recorded) may run meanwhile, and the scene must outlive them. The
    // coordinates must be finite (the device cannot check them); an index at
    // or past vertex_count makes its triangle NaN, which nothing hits.
    void scene_refit(VkCommandBuffer cb, SegTriScene& scene, const IndexedMeshBuffers& mesh);
    // Build a scene made by make_gpu_scene_for_recording (vkisect/scene.hpp)
    // from the engine's indexed mesh, on the device (an LBVH: about 30
    // dispatches and one per level of its box tree, a compute-to-compute
    // barrier after each), as often as the mesh moves or changes. The mesh
    // holds the scene's triangle count; the same rules as scene_refit apply
    // to the buffers and to queries meanwhile.
    void scene_build(VkCommandBuffer cb, SegTriScene& scene, const IndexedMeshBuffers& mesh);
    // Per-segment results of the scene, as its host API's, into `out`
    // (closest: SegTriHit per segment, kind disjoint for no hit; any, count:
    // uint32 per segment); see scene_unfinished. Segments are traversed in
    // the buffer's order (the host API sorts them spatially first, 1.2 to
    // 1.5 times faster on random input: an engine whose segments are in
    // no spatial order gains from sorting them, BENCHMARKS.md).
    void scene_closest(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan closest);
    void scene_any(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan any);
    void scene_count(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan counts);
    // Every hit of the scene's segments, into `hits` (room for `capacity`
    // SegTriHit records; the rest are counted, not stored) and the
    // HitCounter into `counter`, as segtri_hits: grouped by segment in
    // segment order, each segment's in traversal order (the host API sorts
    // them by triangle, this does not). A count pass, the offsets on the
    // device, a fill pass. If a segment is left unfinished (see
    // scene_unfinished) the counter's hits is scene_unfinished and the
    // records are incomplete: use the host API for that query. In exact
    // precision a record may also come back with kind undecided (its s
    // and t overflow float32 and need the host's double: possible only for
    // a very thin triangle), which the host API completes.
    void scene_hits(VkCommandBuffer cb, SegTriScene& scene, const SceneBuffers& in, BufferSpan hits,
                    uint32_t capacity, BufferSpan counter);

    // Releases the descriptor sets (with their buffer views) and scratch
    // buffers of everything recorded so far. Call when those command buffers have completed (or were never
    // submitted), before recording into them again.
    void reset();

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

} // namespace vkisect
