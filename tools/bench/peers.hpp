// The baselines vkisect-bench measures vkisect against ("peers"):
// - plain loops: vkisect's own arithmetic for the common case (segments whose
//   lines meet in one point; segments that cross a triangle's plane), as a
//   compiler vectorizes it: inputs converted once to structure-of-arrays by
//   prepare_* (not timed), rows of A split over every core with OpenMP, the
//   inner loop over B branch-free. These are the machine's practical CPU limit
//   for the method;
// - CGAL (optional): exact predicates on every 2D pair;
// - Embree (optional): a BVH over the triangles, one ray query per segment;
// - GEOS (optional): its noder over a 2D set (the 2D scene benchmarks).
// The optional peers are compiled in when CMake finds the package; the target
// then defines VKISECT_BENCH_HAVE_CGAL, VKISECT_BENCH_HAVE_EMBREE or
// VKISECT_BENCH_HAVE_GEOS publicly, and have_cgal() / have_embree() /
// have_geos() say so at run time.
#pragma once

#include <vkisect/seg2d.hpp>
#include <vkisect/segtri.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace vkisect::bench {

// --- Plain loops -----------------------------------------------------------
//
// Contract shared by every loop: on pairs in general position the answer is
// vkisect's float precision (shaders/common/seg2d.glsl, segtri.glsl), bit
// for bit, with the same operations in the same order (compiled with
// -ffp-contract=off, the counterpart of `precise`); exact precision's kinds
// agree there, and its parameters where their numerators and denominators
// are far from their error bounds (seg2d_crossing_certainly_crosses,
// segtri_r_from_filter). The special cases vkisect classifies on their own
// paths count as no hit here: 2D pairs with d = cross(r, s) == 0 (parallel,
// collinear, a zero-length segment); 3D pairs with n.(P1 - P0) == 0 (parallel
// to the plane, in it, a zero-length segment) and degenerate triangles
// (normal exactly zero, or D == 0). None of them occurs on random floats.

// 2D A and B as structure-of-arrays. A i runs from p0 = (a_x0[i], a_y0[i]) by
// r = (a_rx[i], a_ry[i]) = p1 - p0; B j from q0 = (b_x0[j], b_y0[j]) by
// s = (b_sx[j], b_sy[j]) = q1 - q0. The differences are rounded exactly as
// seg2d_intersect rounds them.
struct Seg2DLoopData {
    std::vector<float> a_x0, a_y0, a_rx, a_ry;
    std::vector<float> b_x0, b_y0, b_sx, b_sy;
};

Seg2DLoopData prepare_seg2d(std::span<const Segment2D> a, std::span<const Segment2D> b);

// Hits per A element: per_a is resized to |A|, per_a[i] = hits of A i among
// all of B. Returns the total. A pair hits iff d != 0 and, with d, tn =
// cross(q0 - p0, s), un = cross(q0 - p0, r) sign-normalised so that d > 0,
// 0 <= tn <= d and 0 <= un <= d (seg2d_meets: no division decides).
uint64_t loop_seg2d_count(const Seg2DLoopData& data, std::vector<uint32_t>& per_a);

// One hit of loop_seg2d_hits: A(t) = B(u), t and u as vkisect reports them
// (tn / d and un / d, exactly 0 or 1 where the numerator is 0 or d).
struct LoopHit2D {
    uint32_t a, b;
    float t, u;
};

// Every hit (the pairs loop_seg2d_count counts), replacing out's contents,
// ordered by (a, b). Two passes, as vkisect's GPU backend does it: the count,
// then each row writes its hits at its offset (the count's prefix sum).
void loop_seg2d_hits(const Seg2DLoopData& data, std::vector<LoopHit2D>& out);

// Segments and triangles as structure-of-arrays, with what segtri_frame
// computes per triangle done here once. Segment i: P0 = p0*[i], P1 = p1*[i],
// d*[i] = P1 - P0. Triangle j: V0 = v0*[j], u = V1 - V0, v = V2 - V0,
// n = u x v, uu, uv, vv and D = uv^2 - uu vv, kept as |D| (D_abs) and its
// sign (D_sign, +1 or -1) for the sign normalisation. A degenerate triangle
// is stored with n = 0, so that no segment hits it.
struct SegTriLoopData {
    std::vector<float> p0x, p0y, p0z, p1x, p1y, p1z, dx, dy, dz;
    std::vector<float> v0x, v0y, v0z, ux, uy, uz, vx, vy, vz, nx, ny, nz;
    std::vector<float> uu, uv, vv, D_abs, D_sign;
};

SegTriLoopData prepare_segtri(std::span<const Segment3D> segments, std::span<const Triangle3D> triangles);

// Hits per segment (per_segment resized to |segments|); returns the total.
// A pair hits iff, with num = n.(V0 - P0) and den = n.(P1 - P0) sign-
// normalised so that den > 0, 0 <= num <= den; and the plane point
// P = P0 + r (P1 - P0), r = num / den (P0 or P1 exactly where num is 0 or
// den), lies in the closed triangle: with w = P - V0, sn = uv (w.v) - vv (w.u),
// tn = uv (w.u) - uu (w.v) sign-normalised by D, sn >= 0, tn >= 0, sn + tn <= |D|.
uint64_t loop_segtri_count(const SegTriLoopData& data, std::vector<uint32_t>& per_segment);

// Per segment, the hit with the smallest r, ties to the smaller triangle
// index (vkisect's closest()): tri[i] its triangle, r[i] its r; tri[i] =
// UINT32_MAX and r[i] = 0 where segment i hits nothing. Both resized.
void loop_segtri_closest(const SegTriLoopData& data, std::vector<uint32_t>& tri, std::vector<float>& r);

// Per segment, 1 if it hits any triangle, else 0 (resized).
void loop_segtri_any(const SegTriLoopData& data, std::vector<uint8_t>& any);

// --- CGAL --------------------------------------------------------------------

// Whether the CGAL peer is built in.
bool have_cgal();

// Hits per A element against all of B (per_a resized to |A|); returns the
// total. Every pair is decided by CGAL::do_intersect(Segment_2, Segment_2) of
// CGAL::Exact_predicates_inexact_constructions_kernel on the inputs converted
// to double (exactly): the exact answer for the float coordinates, collinear
// and touching pairs included (CGAL 2D and 3D Linear Geometry Kernel manual,
// "Predicates and Constructions"; 2D Intersections manual). Rows of A are
// split over every core with OpenMP. Throws std::runtime_error("built without
// CGAL") when not built in.
uint64_t cgal_seg2d_count(std::span<const Segment2D> a, std::span<const Segment2D> b, std::vector<uint32_t>& per_a);

// The triangles in a CGAL AABB_tree (AABB_traits over
// Exact_predicates_inexact_constructions_kernel triangles, built at
// construction with accelerate_distance_queries off), queried per segment:
// closest with first_intersection of the ray from P0 through P1, kept when
// the hit lies within the segment; any with do_intersect(Segment_3). CGAL's
// predicates are exact on the float inputs (converted to double exactly); its
// constructed points are double (CGAL AABB Tree manual, "Queries"). Queries
// split the segments over every core with OpenMP. Without CGAL the
// constructor throws std::runtime_error("built without CGAL").
class CgalAabbSegTri {
public:
    explicit CgalAabbSegTri(std::span<const Triangle3D> triangles);
    ~CgalAabbSegTri();
    CgalAabbSegTri(CgalAabbSegTri&&) noexcept;
    CgalAabbSegTri& operator=(CgalAabbSegTri&&) noexcept;
    double build_seconds() const;
    // As EmbreeSegTri::closest: tri[i] = UINT32_MAX where segment i hits nothing.
    void closest(std::span<const Segment3D> segments, std::vector<uint32_t>& tri) const;
    void any(std::span<const Segment3D> segments, std::vector<uint8_t>& any) const;

private:
    struct Tree;
    std::unique_ptr<Tree> tree_;
};

// A pair (i, j) of one 2D set, i < j.
using SegmentPair = std::pair<uint32_t, uint32_t>;

// Wall seconds of a peer's two phases: its input converted and any structure
// built (build), then the answer (query).
struct PeerSeconds {
    double build = 0;
    double query = 0;
};

// Every intersecting pair i < j of `segments` (pairs replaced, ordered by
// (i, j)): CGAL::box_self_intersection_d (CGAL Intersecting Sequences of
// d-dimensional Iso-oriented Boxes manual: a streamed segment tree over the
// closed bounding boxes, converted to double exactly) finds the candidate
// pairs; CGAL::do_intersect(Segment_2, Segment_2) of
// Exact_predicates_inexact_constructions_kernel decides each, exactly for
// the float input (touching and collinear pairs included).
// One thread. build: the segments and boxes converted; query: the box
// intersection and the predicates. Throws std::runtime_error("built without
// CGAL") when not built in.
PeerSeconds cgal_seg2d_self_pairs(std::span<const Segment2D> segments, std::vector<SegmentPair>& pairs);

// The intersection points of `segments` by CGAL's surface sweep
// (CGAL::compute_intersection_points with Arr_segment_traits_2 over
// Exact_predicates_exact_constructions_kernel, endpoints not reported: 2D
// Intersection of Curves manual): the distinct points where two or more
// segments meet and which lie inside at least one of them (a point that is
// an endpoint of every segment through it is not counted), constructed
// exactly. Each crossing of two segments is one point; k segments through
// one point, one; `points` is their number. Zero-length segments are left
// out (the sweep's curves must not be degenerate), as `skipped` reports. One
// thread. build: the conversion; query: the sweep. Throws
// std::runtime_error("built without CGAL") when not built in.
PeerSeconds cgal_seg2d_sweep_points(std::span<const Segment2D> segments, uint64_t& points, size_t& skipped);

// 2D walls in a CGAL AABB_tree, extruded into 3D (CGAL 5.5's AABB tree is
// 3D): wall (p0, p1) becomes the rectangle from (p0, -h) to (p1, h), h =
// 2^-16, as two triangles whose sections at z = 0 make up the wall, built at
// construction with Exact_predicates_inexact_constructions_kernel, as
// CgalAabbSegTri. closest_rays casts each ray (origin (x0, y0), direction
// (x1 - x0, y1 - y0)) at z = 0 with first_intersection: wall[i] is the wall
// it meets first, UINT32_MAX where none (or where the direction is zero).
// The predicates are exact on the float input; the distances along the ray
// that pick the first wall are constructed in double, and of walls met at
// one distance CGAL reports one of its choice. Queries split the rays over
// every core with OpenMP. Without CGAL the constructor throws
// std::runtime_error("built without CGAL").
class CgalAabbWalls2D {
public:
    explicit CgalAabbWalls2D(std::span<const Segment2D> walls);
    ~CgalAabbWalls2D();
    CgalAabbWalls2D(CgalAabbWalls2D&&) noexcept;
    CgalAabbWalls2D& operator=(CgalAabbWalls2D&&) noexcept;
    // Wall time of the conversion and the tree's build, measured in the constructor.
    double build_seconds() const;
    void closest_rays(std::span<const Segment2D> rays, std::vector<uint32_t>& wall) const;

private:
    struct Tree;
    std::unique_ptr<Tree> tree_;
};

// --- Embree ------------------------------------------------------------------

// Whether the Embree peer is built in.
bool have_embree();

// The triangles in an Embree 3 scene (one RTC_GEOMETRY_TYPE_TRIANGLE geometry,
// default build quality), queried with one ray per segment: origin P0,
// direction P1 - P0, tnear 0, tfar 1, so that the ray's t is vkisect's r.
// Embree's triangle test is not vkisect's and rounds differently (Embree 3 API
// reference: rtcIntersect1, rtcOccluded1; the scene is built without
// RTC_SCENE_FLAG_ROBUST, which trades accuracy for speed), so a pair within
// rounding of an edge, or a segment ending within rounding of a triangle,
// may be decided the other way. Queries split the segments over every core
// with OpenMP and may run concurrently. When built without Embree the
// constructor throws std::runtime_error("built without Embree").
class EmbreeSegTri {
public:
    // Builds the BVH (rtcCommitScene); throws std::runtime_error when Embree
    // reports an error.
    explicit EmbreeSegTri(std::span<const Triangle3D> triangles);
    ~EmbreeSegTri();
    EmbreeSegTri(EmbreeSegTri&&) noexcept;
    EmbreeSegTri& operator=(EmbreeSegTri&&) noexcept;

    // Wall time of the scene build (geometry upload and BVH), measured in the constructor.
    double build_seconds() const;

    // Per segment, the nearest hit (rtcIntersect1): tri[i] its triangle
    // (primID), r[i] its ray t; tri[i] = UINT32_MAX and r[i] = 0 where there
    // is none. Which of several hits at one t is reported is Embree's choice.
    void closest(std::span<const Segment3D> segments, std::vector<uint32_t>& tri, std::vector<float>& r) const;

    // Per segment, 1 if the ray is occluded within [0, 1] (rtcOccluded1), else 0.
    void any(std::span<const Segment3D> segments, std::vector<uint8_t>& any) const;

private:
    struct Scene;
    std::unique_ptr<Scene> scene_;
};

// --- GEOS --------------------------------------------------------------------

// Whether the GEOS peer is built in.
bool have_geos();

// What GEOS's noder made of a 2D set.
struct GeosNoding {
    PeerSeconds seconds;     // build: the MultiLineString made; query: GEOSNode_r
    size_t input_lines = 0;  // the segments given, one 2-point LineString each
    size_t output_lines = 0; // LineStrings of the noded linework
};

// The segments noded by GEOS (GEOS C API, geos_c.h: one MultiLineString of
// 2-point LineStrings, then GEOSNode_r, whose GeometryNoder runs GEOS's
// IteratedNoder in the input's floating precision: a monotone-chain index
// finds candidate pairs, each intersection is computed in double, and noding
// repeats until it adds no node). The result is linework, not pairs: every
// segment split at each point where it meets another, duplicate pieces
// removed. Each crossing of two segments' interiors splits both, so
// (output_lines - input_lines) / 2 counts the crossings where every meeting
// is such a crossing (random floats). One thread. Throws std::runtime_error
// with GEOS's message when GEOS fails, or "built without GEOS" when not
// built in.
GeosNoding geos_node(std::span<const Segment2D> segments);

} // namespace vkisect::bench
