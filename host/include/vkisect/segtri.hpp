// vkisect: 3D segment / ray x triangle intersection queries.
//
// Method: Sunday's parametric plane coordinates, as the project's seed states
// it (see shaders/common/segtri.glsl for the formula, its source and its
// numerical contract): the plane hit r = n.(V0 - P0) / n.(P1 - P0), the point
// P = P0 + r (P1 - P0), then s and t with P = V0 + s (V1 - V0) + t (V2 - V0)
// from five dot products over one shared denominator. The GPU and CPU
// backends evaluate the same formula source and return identical kinds.
#pragma once

#include <vkisect/query_options.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

namespace vkisect {

class Context;

// Segment from P0 = (x0, y0, z0) to P1 = (x1, y1, z1); as a ray: origin P0,
// direction P1 - P0. Coordinates must be finite. A zero-length segment (or
// zero-direction ray) is a point. Tightly packed: 6 floats, 24 bytes.
struct Segment3D {
    float x0, y0, z0, x1, y1, z1;
};

// Triangle V0, V1, V2. Coordinates must be finite. A triangle whose normal
// (V1 - V0) x (V2 - V0) is exactly zero is degenerate (a segment or a point).
// Tightly packed: 9 floats, 36 bytes.
struct Triangle3D {
    float x0, y0, z0, x1, y1, z1, x2, y2, z2;
};

enum class SegTriKind : uint32_t {
    disjoint = 0,       // no common point (the plane is not reached, or is met outside the triangle)
    parallel = 1,       // parallel to the triangle's plane, off it
    coplanar_apart = 2, // in the triangle's plane, no common point
    inside = 3,         // meets the triangle's interior (0 < s, 0 < t, s + t < 1)
    edge = 4,           // meets one edge, not at a vertex (feature: the edge)
    vertex = 5,         // meets a vertex (feature: the vertex)
    coplanar = 6,       // in the plane, shares a part with the triangle (start and end reported)
    degenerate = 7,     // the triangle is a segment or a point, and the segment meets it
};

std::string_view to_string(SegTriKind kind);
constexpr bool is_hit(SegTriKind kind) { return kind >= SegTriKind::inside; }

// Edge indices: 0 = V0V1 (t = 0), 1 = V1V2 (s + t = 1), 2 = V2V0 (s = 0).
// Vertex indices: 0 = V0 (s = t = 0), 1 = V1 (s = 1), 2 = V2 (t = 1).
constexpr uint32_t no_feature = 0xffffffffu;

// One intersecting pair. The point is P0 + r (P1 - P0) = V0 + s (V1 - V0) +
// t (V2 - V0). For kind coplanar, (r, s, t, x, y, z) is the start of the
// shared part (smaller r) and the *_end fields its end; otherwise the *_end
// fields repeat the point. r is exactly 0 or 1 where the point is P0 or P1,
// and the point is then that endpoint's input coordinates. For kind
// degenerate, s and t place the point on the segment the triangle collapses
// to (0 for a point triangle). `feature` is an edge or vertex index for kinds
// edge and vertex, no_feature otherwise. Layout: 64 bytes, std430-compatible.
struct SegTriHit {
    uint32_t seg;
    uint32_t tri;
    SegTriKind kind;
    uint32_t feature;
    float r, s, t, x, y, z;
    float r_end, s_end, t_end, x_end, y_end, z_end;
};

// Every pair (i, j) of segments x triangles. With rays, every segment is a
// ray (r >= 0, unbounded).
struct SegTriQuery {
    std::span<const Segment3D> segments;
    std::span<const Triangle3D> triangles;
    bool rays = false;

    uint64_t pair_count() const { return uint64_t(segments.size()) * triangles.size(); }
};

// A 3D backend. Results are deterministic and equal across backends:
// - hits(): every intersecting pair, ordered by (seg, tri), never truncated;
// - closest(): per segment that hits anything, its hit with the smallest r
//   (ties: the smaller triangle index), ordered by seg;
// - any(): per segment, 1 if it hits any triangle, else 0;
// - count(): hits per segment;
// - pairs(): the kind of every pair, row-major |segments| x |triangles|;
//   memory grows with pair_count().
// Invalid input (NaN or Inf, more than 2^32 - 1 elements) throws
// Error(ErrorCode::invalid_input) naming the set and index.
class SegTriBackend {
public:
    virtual ~SegTriBackend() = default;
    virtual std::string_view name() const = 0;
    virtual std::vector<SegTriHit> hits(const SegTriQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<SegTriHit> closest(const SegTriQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<uint32_t> any(const SegTriQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<uint32_t> count(const SegTriQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<SegTriKind> pairs(const SegTriQuery& query, const QueryOptions& options = {}) = 0;
};

// Compute shaders on the context's device. The context must outlive the backend.
// The backend keeps the device buffer its hits() queries write their records
// into for its later queries: grown by doubling as outputs need, up to one
// storage binding (maxStorageBufferRange, or QueryOptions::max_binding_bytes),
// never shrunk; destroying the backend frees it.
std::unique_ptr<SegTriBackend> make_gpu_segtri(Context& context);
// The C++ reference on `threads` threads (0: every core).
std::unique_ptr<SegTriBackend> make_cpu_segtri(unsigned threads = 0);

} // namespace vkisect
