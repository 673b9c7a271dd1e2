// Backend-independent parts of the 2D queries.
#include "shared_types.hpp"

namespace vkisect {

std::string_view to_string(Kind2D kind)
{
    switch (kind) {
    case Kind2D::disjoint: return "disjoint";
    case Kind2D::parallel: return "parallel";
    case Kind2D::collinear: return "collinear";
    case Kind2D::cross: return "cross";
    case Kind2D::touch: return "touch";
    case Kind2D::overlap: return "overlap";
    }
    return "unknown";
}

Seg2DQuery Seg2DQuery::between(std::span<const Segment2D> a, std::span<const Segment2D> b, bool a_rays)
{
    return Seg2DQuery{a, b, false, a_rays};
}

Seg2DQuery Seg2DQuery::within(std::span<const Segment2D> a, bool a_rays)
{
    return Seg2DQuery{a, {}, true, a_rays};
}

bool seg2d_broad_phase_pays_off(std::string_view backend, uint64_t a_elements, uint64_t b_elements)
{
    // tools/bench/probes/accel_crossover.cpp --2d (BENCHMARKS.md, "2D broad
    // phase or all pairs"): the C++ traversal beat the C++ all-pairs loop
    // from 16 segments of B on, but for 64 x 16; on lavapipe the broad phase
    // by groups (seg2d_groups.hpp) beat the all-pairs kernels from 256
    // segments of B on, at every size of A measured (64 to 16384), and tied
    // or lost below.
    if (backend == "cpu") {
        return b_elements >= 64 || (b_elements >= 16 && a_elements >= 256);
    }
    return b_elements >= 256;
}

uint64_t Seg2DQuery::pair_count() const
{
    uint64_t n = a.size();
    return self ? (n == 0 ? 0 : n * (n - 1) / 2) : n * static_cast<uint64_t>(b.size());
}

} // namespace vkisect
