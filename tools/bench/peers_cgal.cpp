// The CGAL peer: every 2D pair decided by CGAL's filtered exact predicates.
// Without CGAL (CMake did not find it), the definitions at the end only
// report that: have_cgal() is false and cgal_seg2d_count throws.
#include "peers.hpp"
#include "peers_parallel.hpp"

#include <stdexcept>

#ifdef VKISECT_BENCH_HAVE_CGAL
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>
#endif

namespace vkisect::bench {

#ifdef VKISECT_BENCH_HAVE_CGAL

bool have_cgal() { return true; }

uint64_t cgal_seg2d_count(std::span<const Segment2D> a, std::span<const Segment2D> b, std::vector<uint32_t>& per_a)
{
    // Exact_predicates_inexact_constructions_kernel: double coordinates,
    // predicates evaluated with interval arithmetic and redone exactly when
    // the interval cannot decide (CGAL Kernel manual, "Predicates and
    // Constructions"; the kernel's reference page). Floats convert to double
    // exactly, so the answer is exact for the input as given.
    using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Segment = Kernel::Segment_2;
    using Point = Kernel::Point_2;
    auto convert = [](std::span<const Segment2D> in) {
        std::vector<Segment> out;
        out.reserve(in.size());
        for (const Segment2D& s : in) {
            out.emplace_back(Point(s.x0, s.y0), Point(s.x1, s.y1));
        }
        return out;
    };
    const std::vector<Segment> sa = convert(a), sb = convert(b);
    per_a.assign(sa.size(), 0);
    detail::for_each_row(sa.size(), [&](size_t i) {
        uint32_t hits = 0;
        for (const Segment& s : sb) {
            hits += CGAL::do_intersect(sa[i], s) ? 1u : 0u;
        }
        per_a[i] = hits;
    });
    uint64_t total = 0;
    for (uint32_t n : per_a) {
        total += n;
    }
    return total;
}

#else

bool have_cgal() { return false; }

uint64_t cgal_seg2d_count(std::span<const Segment2D>, std::span<const Segment2D>, std::vector<uint32_t>&)
{
    throw std::runtime_error("built without CGAL");
}

#endif

} // namespace vkisect::bench
