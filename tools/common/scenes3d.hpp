// Generated 3D scenes: random sets, a closed lattice mesh and the adversarial
// segments aimed at its edges and vertices. Deterministic for a seed.
#pragma once

#include <vkisect/segtri.hpp>

#include <cstdint>
#include <vector>

namespace vkisect::tools {

// Triangles with vertices within `size` of a centre uniform in the unit cube.
std::vector<Triangle3D> uniform_triangles(size_t n, uint64_t seed, float size = 0.05f);
// Segments from a point uniform in the unit cube, lengths up to `max_length`.
std::vector<Segment3D> uniform_segments3d(size_t n, uint64_t seed, float max_length = 0.2f);

// The surface of the cube [0, 2 cells]^3: each face a grid of cells x cells
// squares of side 2, each split into two triangles along alternating
// diagonals (12 cells^2 triangles, integer coordinates). Closed: every edge
// is shared by exactly two triangles.
std::vector<Triangle3D> lattice_cube(int cells);

// Segments aimed exactly at the lattice cube's vertices and at points of its
// edges (grid lines and diagonals): each starts at an integer point strictly
// inside the cube and ends at P0 + k (T - P0) for an integer k in 3..9, so the
// plane hit r = 1/k does not round to a dyadic and the target T is exactly
// on the segment. Every one of them meets the closed surface.
std::vector<Segment3D> aimed_segments(int cells, size_t n, uint64_t seed);

// A UV sphere: `slices` around the axis (z) x `stacks` from pole to pole,
// 2 slices (stacks - 1) triangles (one per cell at the poles, two elsewhere),
// closed: neighbouring cells share their vertices bit for bit.
std::vector<Triangle3D> uv_sphere(int slices, int stacks, float cx, float cy, float cz, float radius);

// Segments of length `length` from origins uniform in the unit cube, with
// directions uniform on the sphere (the sphere benchmark's workload).
std::vector<Segment3D> sphere_workload_segments(size_t n, uint64_t seed, float length);

// `clusters` dense clumps of small triangles (sizes spread over three orders
// of magnitude) with a few long slivers across the unit cube: boxes that
// overlap heavily, the case a BVH handles worst.
std::vector<Triangle3D> clustered_triangles(size_t n, size_t clusters, uint64_t seed);

// A smooth motion of the point (x, y, z), a function of the point and of
// `phase` alone (so vertices shared by triangles stay shared), by up to 0.12
// along each axis: the moving meshes of the refit tests.
void move_smoothly(float& x, float& y, float& z, float phase);

struct SegTriSet {
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
};

// Integer coordinates of magnitude <= 64, built to hit every case: the
// lattice cube plus degenerate triangles (collinear, two equal vertices, a
// point) and random small triangles; segments aimed at edges and vertices,
// coplanar segments on the faces (along grid lines, across diagonals,
// through vertices, outside), zero-length segments (at vertices, on edges,
// inside faces, off the surface), segments starting or ending on a face, and
// random lattice segments. Every product the method forms before its one
// division is exact in float32.
SegTriSet adversarial_segtri_scene(int cells, uint64_t seed);

// adversarial_segtri_scene at float32 coordinates that are not integers:
// every coordinate mapped by x -> fl(0.1 x + 0.37) (the same value for a
// shared vertex, so the lattice cube stays closed; incidences built on the
// integers become near hits and near misses by a few ulps), followed by
// `through` segments exactly through a vertex of the mapped cube or the
// midpoint of one of its edges: P0 = A - delta and P1 = B + delta (A = B for
// a vertex) with both sums exact in float32, so that the midpoint of P0P1 is
// the vertex or the edge's midpoint, exactly. scene.segments ends with those;
// `first_through` gives where they start. Every one of them meets the closed
// surface.
struct FloatSegTriSet {
    SegTriSet scene;
    size_t first_through = 0;
};
FloatSegTriSet adversarial_float_segtri_scene(int cells, size_t through, uint64_t seed);

} // namespace vkisect::tools
