// The CGAL peer: every 2D pair decided by CGAL's filtered exact predicates.
// Without CGAL (CMake did not find it), the definitions at the end only
// report that: have_cgal() is false and cgal_seg2d_count throws.
#include "peers.hpp"
#include "peers_parallel.hpp"

#include <chrono>
#include <stdexcept>

#ifdef VKISECT_BENCH_HAVE_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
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

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalTriangle = Kernel::Triangle_3;
using CgalPoint = Kernel::Point_3;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<CgalTriangle>::const_iterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
} // namespace

struct CgalAabbSegTri::Tree {
    std::vector<CgalTriangle> triangles;
    CGAL::AABB_tree<Traits> tree;
    double build_seconds = 0.0;
};

CgalAabbSegTri::CgalAabbSegTri(std::span<const Triangle3D> triangles) : tree_(std::make_unique<Tree>())
{
    const auto start = std::chrono::steady_clock::now();
    tree_->triangles.reserve(triangles.size());
    for (const Triangle3D& t : triangles) {
        tree_->triangles.emplace_back(CgalPoint(t.x0, t.y0, t.z0), CgalPoint(t.x1, t.y1, t.z1),
                                      CgalPoint(t.x2, t.y2, t.z2));
    }
    tree_->tree.insert(tree_->triangles.begin(), tree_->triangles.end());
    tree_->tree.build();
    tree_->build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

CgalAabbSegTri::~CgalAabbSegTri() = default;
CgalAabbSegTri::CgalAabbSegTri(CgalAabbSegTri&&) noexcept = default;
CgalAabbSegTri& CgalAabbSegTri::operator=(CgalAabbSegTri&&) noexcept = default;
double CgalAabbSegTri::build_seconds() const { return tree_->build_seconds; }

void CgalAabbSegTri::closest(std::span<const Segment3D> segments, std::vector<uint32_t>& tri) const
{
    tri.assign(segments.size(), UINT32_MAX);
    detail::for_each_row(segments.size(), [&](size_t i) {
        const Segment3D& s = segments[i];
        CgalPoint p0(s.x0, s.y0, s.z0), p1(s.x1, s.y1, s.z1);
        if (p0 == p1) {
            return; // a point: no ray
        }
        auto hit = tree_->tree.first_intersection(Kernel::Ray_3(p0, p1));
        if (!hit) {
            return;
        }
        const CgalPoint* at = boost::get<CgalPoint>(&hit->first);
        const Kernel::Segment_3* along = boost::get<Kernel::Segment_3>(&hit->first);
        CgalPoint point = at != nullptr ? *at : along->source();
        if (CGAL::squared_distance(p0, point) <= CGAL::squared_distance(p0, p1)) {
            tri[i] = static_cast<uint32_t>(hit->second - tree_->triangles.begin());
        }
    });
}

void CgalAabbSegTri::any(std::span<const Segment3D> segments, std::vector<uint8_t>& any) const
{
    any.assign(segments.size(), 0);
    detail::for_each_row(segments.size(), [&](size_t i) {
        const Segment3D& s = segments[i];
        CgalPoint p0(s.x0, s.y0, s.z0), p1(s.x1, s.y1, s.z1);
        any[i] = p0 == p1 ? 0 : (tree_->tree.do_intersect(Kernel::Segment_3(p0, p1)) ? 1 : 0);
    });
}

#else

bool have_cgal() { return false; }

struct CgalAabbSegTri::Tree {};
CgalAabbSegTri::CgalAabbSegTri(std::span<const Triangle3D>) { throw std::runtime_error("built without CGAL"); }
CgalAabbSegTri::~CgalAabbSegTri() = default;
CgalAabbSegTri::CgalAabbSegTri(CgalAabbSegTri&&) noexcept = default;
CgalAabbSegTri& CgalAabbSegTri::operator=(CgalAabbSegTri&&) noexcept = default;
double CgalAabbSegTri::build_seconds() const { return 0.0; }
void CgalAabbSegTri::closest(std::span<const Segment3D>, std::vector<uint32_t>&) const {}
void CgalAabbSegTri::any(std::span<const Segment3D>, std::vector<uint8_t>&) const {}

uint64_t cgal_seg2d_count(std::span<const Segment2D>, std::span<const Segment2D>, std::vector<uint32_t>&)
{
    throw std::runtime_error("built without CGAL");
}

#endif

} // namespace vkisect::bench
