#include "pair_tiling.hpp"

#include <vkisect/error.hpp>

#include <algorithm>
#include <string>

namespace vkisect::detail {
namespace {
uint64_t align_down(uint64_t v) { return v / alignment_elements * alignment_elements; }
uint64_t align_up(uint64_t v) { return (v + alignment_elements - 1) / alignment_elements * alignment_elements; }
} // namespace

PairTiling plan_pair_tiles(uint64_t n_a, uint64_t n_b, bool self, const PairShape& shape, const TilingLimits& limits)
{
    PairTiling plan;
    if (self) {
        n_b = n_a;
    }
    if (n_a == 0 || n_b == 0) {
        return plan;
    }
    const uint64_t binding = limits.max_binding_bytes;
    uint64_t b_limit = binding / shape.b_bytes;
    if (shape.hit_bytes != 0) {
        b_limit = std::min(b_limit, binding / shape.hit_bytes);
    }
    if (shape.dense_pairs) {
        b_limit = std::min(b_limit, binding / 4 / alignment_elements);
    }
    b_limit = align_down(std::min(b_limit, limits.max_b_per_dispatch * 2 / std::max<uint64_t>(shape.b_iterations, 2)));
    uint64_t a_limit = std::min({binding / shape.a_bytes, binding / shape.per_a_bytes,
                                 limits.max_workgroups_x * limits.workgroup_size});
    if (b_limit == 0 || align_down(a_limit) == 0) {
        throw Error(ErrorCode::invalid_input,
                    "max_binding_bytes " + std::to_string(binding) + " is too small for one tile of 64 elements");
    }
    plan.b_tile = std::min(b_limit, align_up(n_b));

    a_limit = std::min(a_limit, std::max(alignment_elements, limits.max_pairs_per_dispatch / plan.b_tile));
    if (shape.hit_bytes != 0) {
        a_limit = std::min(a_limit, max_hit_scan_elements);
    }
    if (shape.dense_pairs) {
        a_limit = std::min(a_limit, binding / 4 / plan.b_tile);
    }
    a_limit = std::max(alignment_elements, align_down(a_limit));
    plan.a_tile = std::min(a_limit, align_up(n_a));

    for (uint64_t a0 = 0; a0 < n_a; a0 += plan.a_tile) {
        uint64_t a_count = std::min(plan.a_tile, n_a - a0);
        // Self: only j > i is tested, so B starts at this A range (an aligned index).
        uint64_t b_start = self ? a0 : 0;
        bool first = true;
        for (uint64_t b0 = b_start; b0 < n_b; b0 += plan.b_tile) {
            uint64_t b_count = std::min(plan.b_tile, n_b - b0);
            plan.tiles.push_back({a0, a_count, b0, b_count, first});
            plan.tested_pairs += a_count * b_count;
            plan.several_b_tiles = plan.several_b_tiles || !first;
            first = false;
        }
    }
    return plan;
}

} // namespace vkisect::detail
