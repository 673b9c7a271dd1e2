// vkisect-bench's baselines (tools/bench/peers.hpp) against vkisect's C++
// reference on random scenes: per-A hit counts, every hit's parameters,
// closest and any; the CGAL and Embree peers where they are built in.
#include "peers.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"

#include <vkisect/vkisect.hpp>

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

namespace vkisect::test {
namespace {

constexpr uint32_t no_triangle = std::numeric_limits<uint32_t>::max();

struct Scene2D {
    std::vector<Segment2D> a = tools::uniform_segments(300, 71, 0.35f);
    std::vector<Segment2D> b = tools::uniform_segments(400, 72, 0.35f);
};

// Larger triangles and longer segments than the defaults, so that several
// hundred of each give about a thousand hits.
struct Scene3D {
    std::vector<Segment3D> segments = tools::uniform_segments3d(600, 81, 0.5f);
    std::vector<Triangle3D> triangles = tools::uniform_triangles(800, 82, 0.2f);
};

std::vector<uint32_t> reference_count(const Scene2D& s)
{
    return make_cpu_seg2d()->count(Seg2DQuery::between(s.a, s.b));
}

// vkisect's closest() as one (triangle, r) per segment.
// In float precision, the loops' method: exact precision's closest hits
// are the same triangles here, but its r is the exact ratio where num or
// den is small against its error bound (segtri_r_from_filter), a few ulps
// from the float ratio on this scene.
void reference_closest(const Scene3D& s, std::vector<uint32_t>& tri, std::vector<float>& r)
{
    tri.assign(s.segments.size(), no_triangle);
    r.assign(s.segments.size(), 0.0f);
    QueryOptions float_precision;
    float_precision.precision = Precision::float32;
    for (const SegTriHit& h : make_cpu_segtri()->closest({s.segments, s.triangles}, float_precision)) {
        tri[h.seg] = h.tri;
        r[h.seg] = h.r;
    }
}

TEST(BenchPeers, Seg2DLoopCountEqualsReference)
{
    Scene2D s;
    const std::vector<uint32_t> want = reference_count(s);
    std::vector<uint32_t> got;
    const uint64_t total = bench::loop_seg2d_count(bench::prepare_seg2d(s.a, s.b), got);
    EXPECT_EQ(got, want);
    uint64_t want_total = 0;
    for (uint32_t n : want) {
        want_total += n;
    }
    EXPECT_EQ(total, want_total);
    EXPECT_GT(total, 1000u); // the scene is not trivially empty
}

// In float precision, the loops' method: exact precision's hits are the
// same pairs here (Seg2DLoopCountEqualsReference), but its t and u come from
// the exact stage where d or tn is small against its error bound.
TEST(BenchPeers, Seg2DLoopHitsEqualReferenceBitForBit)
{
    Scene2D s;
    QueryOptions float_precision;
    float_precision.precision = Precision::float32;
    const std::vector<Hit2D> want = make_cpu_seg2d()->hits(Seg2DQuery::between(s.a, s.b), float_precision);
    std::vector<bench::LoopHit2D> got;
    bench::loop_seg2d_hits(bench::prepare_seg2d(s.a, s.b), got);
    ASSERT_EQ(got.size(), want.size());
    for (size_t k = 0; k < got.size(); ++k) {
        SCOPED_TRACE(k);
        EXPECT_EQ(got[k].a, want[k].a);
        EXPECT_EQ(got[k].b, want[k].b);
        EXPECT_EQ(std::bit_cast<uint32_t>(got[k].t), std::bit_cast<uint32_t>(want[k].t));
        EXPECT_EQ(std::bit_cast<uint32_t>(got[k].u), std::bit_cast<uint32_t>(want[k].u));
    }
    const std::vector<Hit2D> exact = make_cpu_seg2d()->hits(Seg2DQuery::between(s.a, s.b)); // the default
    ASSERT_EQ(exact.size(), got.size());
    for (size_t k = 0; k < got.size(); ++k) {
        EXPECT_TRUE(exact[k].a == got[k].a && exact[k].b == got[k].b) << "hit " << k;
    }
}

// The documented limit of the loops: vkisect's d == 0 cases count as no hit.
TEST(BenchPeers, Seg2DLoopCountsParallelAndCollinearPairsAsNoHit)
{
    const std::vector<Segment2D> a = {{0, 0, 2, 0}, {1, 1, 1, 1}};
    const std::vector<Segment2D> b = {{1, 0, 3, 0}, {0, 0, 2, 2}, {0, 2, 2, 0}};
    std::vector<uint32_t> got;
    bench::loop_seg2d_count(bench::prepare_seg2d(a, b), got);
    // A 0 overlaps B 0 (collinear, d == 0), touches B 1 at (0, 0) and B 2 at
    // (2, 0) (both d != 0); the point A 1 lies on B 1 and B 2 (d == 0).
    EXPECT_EQ(got, (std::vector<uint32_t>{2, 0}));
    EXPECT_EQ(make_cpu_seg2d()->count(Seg2DQuery::between(a, b)), (std::vector<uint32_t>{3, 2}));
}

TEST(BenchPeers, SegTriLoopsEqualReference)
{
    Scene3D s;
    const auto cpu = make_cpu_segtri();
    const SegTriQuery q{s.segments, s.triangles};
    const bench::SegTriLoopData data = bench::prepare_segtri(s.segments, s.triangles);

    std::vector<uint32_t> count;
    const uint64_t total = bench::loop_segtri_count(data, count);
    EXPECT_EQ(count, cpu->count(q));
    EXPECT_GT(total, 500u);

    std::vector<uint32_t> tri, want_tri;
    std::vector<float> r, want_r;
    bench::loop_segtri_closest(data, tri, r);
    reference_closest(s, want_tri, want_r);
    EXPECT_EQ(tri, want_tri);
    std::vector<uint32_t> exact_tri(s.segments.size(), no_triangle);
    for (const SegTriHit& h : cpu->closest(q)) { // exact precision, the default
        exact_tri[h.seg] = h.tri;
    }
    EXPECT_EQ(tri, exact_tri);
    for (size_t i = 0; i < r.size(); ++i) {
        EXPECT_EQ(std::bit_cast<uint32_t>(r[i]), std::bit_cast<uint32_t>(want_r[i])) << "segment " << i;
    }

    std::vector<uint8_t> any;
    bench::loop_segtri_any(data, any);
    const std::vector<uint32_t> want_any = cpu->any(q);
    ASSERT_EQ(any.size(), want_any.size());
    for (size_t i = 0; i < any.size(); ++i) {
        EXPECT_EQ(any[i], want_any[i]) << "segment " << i;
    }
}

TEST(BenchPeers, SegTriLoopsSkipDegenerateTriangles)
{
    const std::vector<Segment3D> segments = {{1, 0, -1, 1, 0, 1}};
    const std::vector<Triangle3D> triangles = {{0, 0, 0, 2, 0, 0, 4, 0, 0}, {0, -1, 0, 4, -1, 0, 0, 3, 0}};
    std::vector<uint32_t> count;
    bench::loop_segtri_count(bench::prepare_segtri(segments, triangles), count);
    // The segment meets the collinear triangle 0 (kind degenerate) and crosses triangle 1.
    EXPECT_EQ(count, (std::vector<uint32_t>{1}));
    EXPECT_EQ(make_cpu_segtri()->count({segments, triangles}), (std::vector<uint32_t>{2}));
}

TEST(BenchPeers, CgalCountEqualsReference)
{
    if (!bench::have_cgal()) {
        GTEST_SKIP() << "built without CGAL";
    }
    // CGAL decides exactly; vkisect's float decisions could only differ for a
    // pair within rounding of touching, which this random scene does not hold.
    Scene2D s;
    std::vector<uint32_t> got;
    bench::cgal_seg2d_count(s.a, s.b, got);
    EXPECT_EQ(got, reference_count(s));
}

TEST(BenchPeers, EmbreeClosestAndAnyEqualReference)
{
    if (!bench::have_embree()) {
        EXPECT_THROW(bench::EmbreeSegTri{std::vector<Triangle3D>{}}, std::runtime_error);
        GTEST_SKIP() << "built without Embree";
    }
    Scene3D s;
    const bench::EmbreeSegTri embree(s.triangles);

    std::vector<uint32_t> tri, want_tri;
    std::vector<float> r, want_r;
    embree.closest(s.segments, tri, r);
    reference_closest(s, want_tri, want_r);
    std::vector<uint8_t> any;
    embree.any(s.segments, any);
    const std::vector<uint32_t> want_any = make_cpu_segtri()->any({s.segments, s.triangles});

    // Embree's triangle test differs from vkisect's in rounding: a segment
    // passing within rounding of an edge or ending within rounding of a
    // triangle may be decided the other way. On this random scene none is;
    // where both find the same triangle, r agrees to float rounding.
    size_t closest_differ = 0, any_differ = 0;
    for (size_t i = 0; i < tri.size(); ++i) {
        if (tri[i] != want_tri[i]) {
            ++closest_differ;
        } else if (tri[i] != no_triangle) {
            EXPECT_NEAR(r[i], want_r[i], 1e-5f) << "segment " << i;
        }
        any_differ += any[i] != want_any[i] ? 1 : 0;
    }
    EXPECT_EQ(closest_differ, 0u);
    EXPECT_EQ(any_differ, 0u);
}

} // namespace
} // namespace vkisect::test
