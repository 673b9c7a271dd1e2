// vkisect: a triangle scene, a mesh with its BVH, built once and queried many
// times (3D segment / ray x triangle).
//
// A query visits only the triangles whose boxes a segment may meet, and
// decides each candidate pair with the same formula as the all-pairs
// backends (shaders/common/segtri.glsl): hits, closest, any and count equal
// SegTriBackend's record for record. The boxes are conservative
// (shaders/common/bvh_types.glsl): a pair the formula accepts is never
// dropped, for degenerate triangles, segments in a triangle's plane,
// zero-length segments and rays too.
#pragma once

#include <vkisect/query_options.hpp>
#include <vkisect/segtri.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace vkisect {

class Context;

// What a scene holds. Memory: each triangle 36 bytes (a copy, in BVH order)
// plus 4 (its index in the caller's array), each node 32 bytes, fewer than
// two nodes per triangle (measured: 1.10 per triangle on the 998,000-triangle
// sphere, 75 bytes per triangle in all; BENCHMARKS.md). A CPU scene also
// keeps the tree collapsed to wide nodes, which its exact queries traverse:
// 8 children per node where the CPU has AVX2, 256 bytes per wide node,
// about one per twelve triangles (22 bytes per triangle on the sphere, 98
// in all); else 4 children, 128 bytes per wide node, about one per seven
// triangles (18 bytes per triangle, 94 in all). A GPU scene keeps
// them in device buffers (host-visible), a CPU scene in host memory; the
// build needs about 50 bytes per triangle more, on the host, while it runs
// (a 32-byte record each, and the nodes of the part of the tree built on
// a second thread until they are appended; then, while a CPU scene's wide
// tree is made, 8 bytes per node). On Linux each of these host
// arrays from 256 KiB on, and on a CPU device (lavapipe) each such buffer,
// is rounded up to whole 2 MiB huge pages (at most 2 MiB more apiece, plus
// 2 MiB of address space for a buffer), so that none of it is faulted in
// 4 KiB pages.
struct SceneInfo {
    uint64_t triangles = 0;
    uint64_t nodes = 0;
    uint32_t depth = 0;      // of the deepest leaf (root: 0)
    uint64_t bytes = 0;      // of the BVH and its triangles, as above
    double build_seconds = 0; // host time of the build (and, on the GPU, the upload)
    uint64_t wide_nodes = 0;  // a CPU scene's wide nodes, of 8 or 4 children (a GPU scene: 0)
};

// An engine's indexed mesh in host memory: vertex v's position is the three
// floats at byte offset v * vertex_stride of `vertices` (a multiple of 4, at
// least 12: positions interleaved with other attributes are fine), and
// triangle t is vertices indices[3 t], indices[3 t + 1], indices[3 t + 2].
// Triangle t of the scene (its index in results) is that triangle.
struct IndexedMesh {
    std::span<const float> vertices;
    uint32_t vertex_stride = 12;
    std::span<const uint32_t> indices;
};

// The segments of one scene query; with rays, each is a ray (r >= 0).
struct SceneQuery {
    std::span<const Segment3D> segments;
    bool rays = false;
};

// A mesh and its BVH. Building copies the triangles: the caller's array may
// go once the scene exists. Results report triangle indices into the array
// the scene was built from. A GPU scene's queries, like the backends', are
// serialized on its context; its context must outlive it. Destroying the
// scene frees its memory. Invalid input (NaN or Inf, more than 2^32 - 1
// elements) throws Error(invalid_input) naming the set and index.
class SegTriScene {
public:
    virtual ~SegTriScene() = default;
    virtual std::string_view backend() const = 0; // "gpu" or "cpu"
    virtual const SceneInfo& info() const = 0;
    // As SegTriBackend::hits, closest, any and count for the scene's
    // triangles. QueryOptions::accel is ignored (the scene is the BVH).
    // On a scene of 32,768 triangles or more, a query traverses its
    // segments in spatial order (the Morton order of their midpoints, of
    // rays' origins: neighbours walk the same nodes, 1.2 to 1.5 times faster
    // on the sphere workload, BENCHMARKS.md) and answers in the caller's
    // order. Its scratch while it runs: 28 bytes per segment
    // (a copy and an index; 32 while it sorts, before the copy), and for hits and
    // closest 8 per segment and a second copy of the records while they are
    // put back in order. Progress counts segments in the order traversed.
    virtual std::vector<SegTriHit> hits(const SceneQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<SegTriHit> closest(const SceneQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<uint32_t> any(const SceneQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<uint32_t> count(const SceneQuery& query, const QueryOptions& options = {}) = 0;

    // Refit after the mesh moved (same triangles, same order, new
    // coordinates: `triangles` has as many as the scene was built from):
    // keeps the tree, refits every box, in O(triangles) on the host, without
    // a new build. Results stay equal to all pairs on the moved mesh; their
    // speed degrades as the motion breaks up the build's clusters (rebuild
    // then). Throws Error(invalid_input) for another triangle count or
    // non-finite coordinates, leaving the scene as it was. Threads: a CPU
    // scene's refit must not overlap a query on it; a GPU scene's waits for
    // the queries on its context (vkisect/context.hpp, "Thread safety").
    virtual void refit(std::span<const Triangle3D> triangles) = 0;
};

// Where a GPU scene's BVH is built.
enum class BvhBuilder : uint32_t {
    // On the host: binned SAH on every core (ranges of up to 16 triangles by
    // a sweep; bvh_types.glsl's layout, leaves of 1 or 2 triangles), then
    // uploaded. The better tree for queries.
    host_sah = 0,
    // On the device: an LBVH (Karras 2012; shaders/lbvh_build.comp): Morton
    // codes of the centroids, a radix sort, the hierarchy from the sorted
    // codes, boxes from a segment tree over the sorted leaves, leaves of 1
    // triangle. The triangles are uploaded once; the host reads back only
    // the tree's shape (its depth and levels, from the mapped nodes). The
    // results are the same as with host_sah, record for record; the tree
    // is of lower quality: queries 1.1 to 1.6 times slower on lavapipe
    // (BENCHMARKS.md: build and query times). Memory during the build:
    // about 80 bytes per triangle of scratch (32 of work buffer, 48 of box
    // tree) and 36 for the triangles in input order, on the device, freed
    // after it.
    device_lbvh = 1,
};

// The BVH is built by `builder`, in device buffers that the traversal
// kernels (shaders/segtri_bvh.comp) read. A scene's triangles must fit one
// storage binding (maxStorageBufferRange / 36: 3.7M triangles on lavapipe;
// for device_lbvh, its nodes too: 2n - 1 of 32 bytes, 2M triangles on
// lavapipe); more throws Error(invalid_input).
std::unique_ptr<SegTriScene> make_gpu_scene(Context& context, std::span<const Triangle3D> triangles,
                                             BvhBuilder builder = BvhBuilder::host_sah);
// The same BVH, traversed in C++ on `threads` threads (0: every core): in
// exact precision (the default) collapsed to 8 children per node where the
// CPU has AVX2 (checked at run time; else 4), whose boxes one step tests
// together (the 4-wide tree 1.3 to 1.8 times faster than the binary one on
// the sphere workload, the 8-wide with AVX2 1.2 to 1.35 times faster
// again, BENCHMARKS.md); in float precision the binary tree, so that
// its results are the GPU scene's (float32 may accept a pair outside the
// boxes, where a broad phase differs from all pairs).
std::unique_ptr<SegTriScene> make_cpu_scene(std::span<const Triangle3D> triangles, unsigned threads = 0);
// From an indexed mesh (an index past the vertices, a bad stride or an index
// count not a multiple of 3 throws Error(invalid_input) naming it). A GPU
// scene built so can be refit on the device from the engine's own vertex
// and index buffers (Recorder::scene_refit, vkisect/record.hpp).
std::unique_ptr<SegTriScene> make_gpu_scene(Context& context, const IndexedMesh& mesh,
                                             BvhBuilder builder = BvhBuilder::host_sah);
std::unique_ptr<SegTriScene> make_cpu_scene(const IndexedMesh& mesh, unsigned threads = 0);

// A GPU scene of `triangle_count` triangles whose BVH an engine builds, and
// builds again after its vertices move, by recording Recorder::scene_build
// (vkisect/record.hpp) into its own command buffer, from its vertex and
// index buffers: the device build (BvhBuilder::device_lbvh). Until a
// recorded build has executed the scene is empty (its queries find no hit);
// queries, host or recorded, must come after the build. info() gives the triangles, nodes and
// bytes; its depth and build_seconds are 0 (nothing is read back). Memory:
// as a device_lbvh scene, plus its build buffers, kept for the next build
// (about 116 bytes per triangle, on the device). Recorder::scene_refit does
// not take such a scene (its tree's levels are not known on the host):
// record scene_build again.
std::unique_ptr<SegTriScene> make_gpu_scene_for_recording(Context& context, uint32_t triangle_count);

// Accel::automatic's choice: whether building a BVH for one query of
// `segments` x `triangles` on `backend` ("gpu" or "cpu", SegTriBackend::name)
// is expected to be faster than testing every pair, from the crossover
// measured on lavapipe and the C++ backend (BENCHMARKS.md, "BVH or all
// pairs"): on the CPU backend from 16 triangles on; on the GPU backend from
// 1024 triangles, from 256 with at most 1024 segments, or from 16 with at
// most 256 segments.
bool bvh_pays_off(std::string_view backend, uint64_t segments, uint64_t triangles);

} // namespace vkisect
