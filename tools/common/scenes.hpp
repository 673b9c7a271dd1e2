// Generated 2D scenes: the CLI's built-in default scene, and the random and
// adversarial sets the tests and benchmarks use. Deterministic for a seed.
#pragma once

#include <vkisect/seg2d.hpp>

#include <cstdint>
#include <vector>

namespace vkisect::tools {

// Endpoints uniform in the unit square, lengths up to `max_length`.
std::vector<Segment2D> uniform_segments(size_t n, uint64_t seed, float max_length = 0.1f);
// Segments around a few Gaussian centres: dense, many hits per segment.
std::vector<Segment2D> clustered_segments(size_t n, uint64_t seed);
// A map: midpoints uniform in the unit square, angles uniform, every
// segment `length` long (the 2D broad-phase benchmark's 100k-segment set).
std::vector<Segment2D> fixed_length_segments(size_t n, uint64_t seed, float length = 0.05f);
// Hard for a broad phase: 1 in 100 long segments across the unit square
// (lengths 0.5 to 1.4) among short ones (up to 0.01), a tenth of the short
// ones packed into three 0.01-wide clusters, and zero-length segments.
std::vector<Segment2D> mixed_length_segments(size_t n, uint64_t seed);
// Rays from uniform origins in the unit square in uniform directions, unit
// direction vectors (x1 - x0, y1 - y0).
std::vector<Segment2D> uniform_rays(size_t n, uint64_t seed);
// Coordinates around 1e4 with lengths 0.01 to 1: products that round in float32.
std::vector<Segment2D> offset_segments(size_t n, uint64_t seed);
// Integer coordinates of magnitude <= 1000, built to hit every case exactly:
// shared endpoints, fans, T-junctions, collinear families (overlapping,
// touching end to end, disjoint), parallel strips, points on segments, and
// random lattice segments. Every cross product of two differences of such
// coordinates is exact in float32.
std::vector<Segment2D> adversarial_integer_segments(size_t n, uint64_t seed);
// Float32 coordinates that are not integers, built so that float32 cross
// products misjudge: the integer set above mapped by x -> 0.1 x + 0.37 (so
// that its T-junctions, collinear families and points on segments become
// near misses or near hits by a few ulps, with shared endpoints kept), fans
// of near-parallel segments from one shared point (angles 2^-20 apart),
// exactly collinear chains and points on y = 0.5 x + 0.25 at x = m / 1024,
// points one ulp off those lines, and tiny segments near them. Decided by
// exact arithmetic only.
std::vector<Segment2D> adversarial_float_segments(size_t n, uint64_t seed);

// The CLI's built-in default scene: a mix of the above.
std::vector<Segment2D> default_scene();

} // namespace vkisect::tools
