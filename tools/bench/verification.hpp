// Comparing a benchmark's result with the CPU reference of its kernel and
// size. Results are brought to one form per kernel first (the backends and
// peers return different types): per-element values, hit lists, closest hits.
//
// What "equal" means:
// - per element (counts, any): the same value for every element;
// - 2D hits: the same set of pairs (a, b), each with t and u within
//   max_ulps ULP of the reference's, and the same kind where both sides
//   report one;
// - closest: per segment the same triangle (or none) and, where both sides
//   report one, the same kind. r is not compared (the triangle decides it).
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace vkisect::bench {

// The ULP bound of t and u between backends (vkisect's GPU/CPU contract).
constexpr int max_ulps = 4;

// Marks a kind that the backend does not report (the peers).
constexpr uint32_t kind_not_reported = UINT32_MAX;
// Marks a segment without a hit in a closest result.
constexpr uint32_t no_triangle = UINT32_MAX;

// One intersecting 2D pair: A(t) = B(u). `kind` is a vkisect::Kind2D value.
struct PairHit {
    uint32_t a = 0;
    uint32_t b = 0;
    float t = 0;
    float u = 0;
    uint32_t kind = kind_not_reported;
};

// A segment's closest hit: `triangle` no_triangle when it hits nothing;
// `kind` a vkisect::SegTriKind value.
struct ClosestHit {
    uint32_t triangle = no_triangle;
    uint32_t kind = kind_not_reported;
    float r = 0;
};

// How a result compares with its reference.
struct Agreement {
    std::string unit;          // what is compared: "A elements", "segments", "hits"
    uint64_t compared = 0;     // reference elements
    uint64_t differing = 0;    // reference elements missing or different, plus extra ones in the result
    std::optional<uint64_t> first_difference; // reference index of the first difference
    std::string first_detail;  // what differs there, e.g. "result 3, reference 4"

    bool agrees() const { return differing == 0; }
    // "agree on 16384/16384 segments", or "12 of 16384 segments differ; first at 7 (result 3, reference 4)".
    std::string summary() const;
};

// Whether |x - y| <= ulps ULP of the larger magnitude (ULP of the smallest
// normal float below it).
bool within_ulps(float x, float y, int ulps);

Agreement compare_per_element(std::span<const uint32_t> reference, std::span<const uint32_t> result,
                              std::string unit);
// Both lists ordered by (a, b), as every backend returns them.
Agreement compare_hits(std::span<const PairHit> reference, std::span<const PairHit> result);
Agreement compare_closest(std::span<const ClosestHit> reference, std::span<const ClosestHit> result);

} // namespace vkisect::bench
