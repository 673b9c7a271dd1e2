// The CGAL peers: every 2D pair decided by CGAL's filtered exact predicates;
// a 2D set's intersecting pairs through CGAL's box intersection, and its
// intersection points through CGAL's surface sweep; segments and 2D walls in
// CGAL's AABB tree. Without CGAL (CMake did not find it), the definitions at
// the end only report that: have_cgal() is false, the functions and the
// constructors throw.
#include "peers.hpp"
#include "peers_parallel.hpp"

#include <chrono>
#include <stdexcept>

#ifdef VKISECT_BENCH_HAVE_CGAL
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_sweep_2_algorithms.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <iterator>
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

namespace {

double seconds_since(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Counts what an output iterator is given.
struct CountingOutput {
    using iterator_category = std::output_iterator_tag;
    using value_type = void;
    using difference_type = std::ptrdiff_t;
    using pointer = void;
    using reference = void;
    uint64_t* count;
    CountingOutput& operator*() { return *this; }
    CountingOutput& operator++() { return *this; }
    CountingOutput operator++(int) { return *this; }
    template <class T>
    CountingOutput& operator=(const T&)
    {
        ++*count;
        return *this;
    }
};

} // namespace

PeerSeconds cgal_seg2d_self_pairs(std::span<const Segment2D> segments, std::vector<SegmentPair>& pairs)
{
    using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Segment = Kernel::Segment_2;
    using Point = Kernel::Point_2;
    // ID_EXPLICIT: box_self_intersection_d works on a copy of the boxes, so
    // a box's identity cannot be its address (the manual's Box_d).
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, uint32_t, CGAL::Box_intersection_d::ID_EXPLICIT>;
    PeerSeconds seconds;
    auto start = std::chrono::steady_clock::now();
    std::vector<Segment> cgal_segments;
    std::vector<Box> boxes;
    cgal_segments.reserve(segments.size());
    boxes.reserve(segments.size());
    for (size_t i = 0; i < segments.size(); ++i) {
        const Segment2D& s = segments[i];
        cgal_segments.emplace_back(Point(s.x0, s.y0), Point(s.x1, s.y1));
        boxes.emplace_back(cgal_segments.back().bbox(), static_cast<uint32_t>(i));
    }
    seconds.build = seconds_since(start);

    start = std::chrono::steady_clock::now();
    pairs.clear();
    // Closed boxes (the default topology): touching boxes are candidates.
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& p, const Box& q) {
        const uint32_t i = p.info(), j = q.info();
        if (CGAL::do_intersect(cgal_segments[i], cgal_segments[j])) {
            pairs.emplace_back(std::min(i, j), std::max(i, j));
        }
    });
    std::sort(pairs.begin(), pairs.end());
    seconds.query = seconds_since(start);
    return seconds;
}

PeerSeconds cgal_seg2d_sweep_points(std::span<const Segment2D> segments, uint64_t& points, size_t& skipped)
{
    using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
    using Traits = CGAL::Arr_segment_traits_2<Kernel>;
    using Curve = Traits::Curve_2;
    using Point = Kernel::Point_2;
    PeerSeconds seconds;
    auto start = std::chrono::steady_clock::now();
    std::vector<Curve> curves;
    curves.reserve(segments.size());
    skipped = 0;
    for (const Segment2D& s : segments) {
        if (s.x0 == s.x1 && s.y0 == s.y1) {
            ++skipped;
            continue;
        }
        curves.emplace_back(Point(s.x0, s.y0), Point(s.x1, s.y1));
    }
    seconds.build = seconds_since(start);

    start = std::chrono::steady_clock::now();
    points = 0;
    CGAL::compute_intersection_points(curves.begin(), curves.end(), CountingOutput{&points}, false);
    seconds.query = seconds_since(start);
    return seconds;
}

// Wall (p0, p1) as the rectangle from (p0, -h) to (p1, h), two triangles:
// (p0, -h), (p1, -h), (p1, h) and (p0, -h), (p1, h), (p0, h), whose sections
// at z = 0 are the wall's halves, from p1 and from p0 to the midpoint (the
// shared diagonal's point at z = 0). h is small (a power of two), so that the
// tree's splits, along each node's longest side, are in x and y: with walls
// as tall as the map is wide, every node's longest side would be z, along
// which every primitive's reference point (its first vertex) is the same.
constexpr double wall_half_height = 1.0 / 65536;

struct CgalAabbWalls2D::Tree {
    std::vector<CgalTriangle> walls;
    CGAL::AABB_tree<Traits> tree;
    double build_seconds = 0.0;
};

CgalAabbWalls2D::CgalAabbWalls2D(std::span<const Segment2D> walls) : tree_(std::make_unique<Tree>())
{
    const auto start = std::chrono::steady_clock::now();
    tree_->walls.reserve(2 * walls.size());
    for (const Segment2D& w : walls) {
        const double h = wall_half_height;
        const CgalPoint p0_low(w.x0, w.y0, -h), p1_low(w.x1, w.y1, -h), p1_high(w.x1, w.y1, h),
            p0_high(w.x0, w.y0, h);
        tree_->walls.emplace_back(p0_low, p1_low, p1_high);
        tree_->walls.emplace_back(p0_low, p1_high, p0_high);
    }
    tree_->tree.insert(tree_->walls.begin(), tree_->walls.end());
    tree_->tree.build();
    tree_->build_seconds = seconds_since(start);
}

CgalAabbWalls2D::~CgalAabbWalls2D() = default;
CgalAabbWalls2D::CgalAabbWalls2D(CgalAabbWalls2D&&) noexcept = default;
CgalAabbWalls2D& CgalAabbWalls2D::operator=(CgalAabbWalls2D&&) noexcept = default;
double CgalAabbWalls2D::build_seconds() const { return tree_->build_seconds; }

void CgalAabbWalls2D::closest_rays(std::span<const Segment2D> rays, std::vector<uint32_t>& wall) const
{
    wall.assign(rays.size(), UINT32_MAX);
    detail::for_each_row(rays.size(), [&](size_t i) {
        const Segment2D& r = rays[i];
        const CgalPoint origin(r.x0, r.y0, 0.0), through(r.x1, r.y1, 0.0);
        if (origin == through || tree_->walls.empty()) {
            return; // a point: no ray
        }
        if (auto hit = tree_->tree.first_intersection(Kernel::Ray_3(origin, through))) {
            wall[i] = static_cast<uint32_t>((hit->second - tree_->walls.begin()) / 2);
        }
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

PeerSeconds cgal_seg2d_self_pairs(std::span<const Segment2D>, std::vector<SegmentPair>&)
{
    throw std::runtime_error("built without CGAL");
}

PeerSeconds cgal_seg2d_sweep_points(std::span<const Segment2D>, uint64_t&, size_t&)
{
    throw std::runtime_error("built without CGAL");
}

struct CgalAabbWalls2D::Tree {};
CgalAabbWalls2D::CgalAabbWalls2D(std::span<const Segment2D>) { throw std::runtime_error("built without CGAL"); }
CgalAabbWalls2D::~CgalAabbWalls2D() = default;
CgalAabbWalls2D::CgalAabbWalls2D(CgalAabbWalls2D&&) noexcept = default;
CgalAabbWalls2D& CgalAabbWalls2D::operator=(CgalAabbWalls2D&&) noexcept = default;
double CgalAabbWalls2D::build_seconds() const { return 0.0; }
void CgalAabbWalls2D::closest_rays(std::span<const Segment2D>, std::vector<uint32_t>&) const {}

#endif

} // namespace vkisect::bench
