// vkisect: 2D segment / ray x segment intersection queries.
//
// Method: the cross-product test p + t r = q + u s (see shaders/common/seg2d.glsl
// for the formula, its source and its numerical contract). The GPU and CPU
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

// Segment from (x0, y0) to (x1, y1); as a ray: origin (x0, y0), direction
// (x1 - x0, y1 - y0). Coordinates must be finite. A zero-length segment (or
// zero-direction ray) is a point.
struct Segment2D {
    float x0, y0, x1, y1;
};

enum class Kind2D : uint32_t {
    disjoint = 0,   // not parallel and not meeting; or a point off the other's line
    parallel = 1,   // parallel, on distinct lines
    collinear = 2,  // on one line, nothing shared
    cross = 3,      // one point, interior to both
    touch = 4,      // one point that is an endpoint of A or of B (a point on a segment too)
    overlap = 5,    // collinear with a shared part of positive length
};

std::string_view to_string(Kind2D kind);
constexpr bool is_hit(Kind2D kind) { return kind >= Kind2D::cross; }

// One intersecting pair. The point is A(t) = a0 + t (a1 - a0) = B(u). For an
// overlap, (t, u, x, y) is the start of the shared part (the smaller t) and
// the *_end fields its end; otherwise the *_end fields repeat the point.
// t or u is exactly 0 or 1 where the point is an endpoint, and the point is
// then that endpoint's input coordinates.
struct Hit2D {
    uint32_t a;
    uint32_t b;
    Kind2D kind;
    float t, u, x, y;
    float t_end, u_end, x_end, y_end;
};

// What to intersect. between(a, b): every pair (i, j) of A x B. within(a):
// A against itself, every pair i < j (b is empty). With a_rays, every row of
// A is a ray (t >= 0, unbounded).
struct Seg2DQuery {
    std::span<const Segment2D> a;
    std::span<const Segment2D> b;
    bool self = false;
    bool a_rays = false;

    static Seg2DQuery between(std::span<const Segment2D> a, std::span<const Segment2D> b, bool a_rays = false);
    static Seg2DQuery within(std::span<const Segment2D> a, bool a_rays = false);

    // Number of pairs the query tests: |A| |B|, or |A| (|A| - 1) / 2.
    uint64_t pair_count() const;
};

// A 2D backend. Results are deterministic and equal across backends:
// - hits(): every intersecting pair, ordered by (a, b), never truncated
//   (the GPU counts, then fills at known offsets);
// - count(): hits per element of A (for within(): pairs i < j counted once, at i);
// - closest(): per element of A that hits anything, its hit with the
//   smallest t, ties to the smaller b (the first wall a ray meets), ordered
//   by a; an overlap's t is the start of the shared part. For within(),
//   element i's closest among every other element j != i (the pair (i, j)
//   as between(a, a) would report it);
// - pairs(): the kind of every tested pair, in order: row-major |A| x |B|,
//   or for within() (0,1), (0,2), ..., (1,2), ...; memory grows with pair_count().
// hits(), count() and closest() find their candidate pairs through a broad
// phase (QueryOptions::accel): a BVH over B's segments (over A for
// within()), built for the query, or every pair; the results are the same
// with each, record for record. pairs() tests every pair.
// Invalid input (NaN or Inf, more than 2^32 - 1 elements) throws
// Error(ErrorCode::invalid_input) naming the set and index.
class Seg2DBackend {
public:
    virtual ~Seg2DBackend() = default;
    virtual std::string_view name() const = 0;
    virtual std::vector<Hit2D> hits(const Seg2DQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<uint32_t> count(const Seg2DQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<Hit2D> closest(const Seg2DQuery& query, const QueryOptions& options = {}) = 0;
    virtual std::vector<Kind2D> pairs(const Seg2DQuery& query, const QueryOptions& options = {}) = 0;
};

// Compute shaders on the context's device. The context must outlive the backend.
// The backend keeps the device buffer its hits() queries write their records
// into for its later queries: grown by doubling as outputs need, up to one
// storage binding (maxStorageBufferRange, or QueryOptions::max_binding_bytes),
// never shrunk; destroying the backend frees it.
std::unique_ptr<Seg2DBackend> make_gpu_seg2d(Context& context);
// The C++ reference on `threads` threads (0: every core).
std::unique_ptr<Seg2DBackend> make_cpu_seg2d(unsigned threads = 0);

// Whether the broad phase (a BVH over the b_elements segments of B, or of A
// in a within() query) is expected to answer a_elements x b_elements on
// `backend` ("gpu" or "cpu", Seg2DBackend::name) faster than testing every
// pair: Accel::automatic's choice, from the crossover measured on lavapipe
// and the C++ backend (BENCHMARKS.md, "2D broad phase or all pairs"): on
// the CPU backend from 64 segments of B, or from 16 with at least 256 of A;
// on the GPU backend from 1024 of B, or from 16 with at most 4096 of A.
bool seg2d_broad_phase_pays_off(std::string_view backend, uint64_t a_elements, uint64_t b_elements);

} // namespace vkisect
