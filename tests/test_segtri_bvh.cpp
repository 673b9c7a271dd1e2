// The BVH against all pairs, record for record: the CPU scene against the
// C++ all-pairs reference bit for bit, the GPU scene against the GPU
// all-pairs kernels bit for bit (and against the C++ reference within
// test_support.hpp's ULP bound), on every 3D test set and on sets built for
// the broad phase: clustered boxes, closed spheres hit at their vertices,
// axis-parallel segments along a lattice's grid lines, points, far from the
// origin; tiled, with the device's traversal cut short, and through the
// backends' Accel choice.
#include "bvh_build.hpp"
#include "bvh_traversal.hpp"
#include "gpu_fixture.hpp"
#include "parallel_rows.hpp"
#include "scenes.hpp"
#include "segtri_scene_common.hpp"
#include "segtri_scene_gpu.hpp"
#include "segtri_sets.hpp"
#include "spatial_order.hpp"
#include "test_support.hpp"

#include <vkisect/scene.hpp>

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>

namespace vkisect::test {
namespace {

// Clusters of 2 to 20 triangles, at 40 points of a grid: equal triangles
// (equal centroids), or triangles stacked along z (centroids equal on x and
// y), among 50 distinct ones; the build splits ranges of up to 16 by a sweep
// over sorted centroids, where ties decide the order.
std::vector<Triangle3D> tied_centroid_triangles()
{
    std::vector<Triangle3D> mesh;
    for (int cluster = 0; cluster < 40; ++cluster) {
        const float x = float(cluster % 7);
        const float y = float(cluster / 7);
        for (int k = 0; k < 2 + cluster % 19; ++k) {
            const float z = cluster % 2 == 0 ? 2.0f : 0.25f * float(k);
            mesh.push_back({x, y, z, x + 1.0f, y, z, x, y + 1.0f, z});
        }
    }
    for (int k = 0; k < 50; ++k) {
        const float a = 0.14f * float(k);
        mesh.push_back({a, 7.0f - a, 1.0f, a + 0.5f, 7.0f - a, 2.0f, a, 8.0f - a, 3.0f});
    }
    return mesh;
}

std::vector<Set> bvh_sets()
{
    std::vector<Set> out = sets();
    out.push_back({"clustered triangles", tools::uniform_segments3d(1500, 21, 0.3f),
                   tools::clustered_triangles(6000, 12, 22), false});
    std::vector<Triangle3D> sphere = tools::uv_sphere(60, 30, 0.5f, 0.5f, 0.5f, 0.35f);
    out.push_back({"sphere", tools::sphere_workload_segments(2000, 23, 0.5f), sphere, false});
    out.push_back({"sphere, rays", tools::sphere_workload_segments(1000, 24, 0.5f), sphere, true});
    // Segments through the sphere's vertices (exactly: from the centre through
    // a vertex and beyond), and points at its vertices.
    std::vector<Segment3D> through;
    for (size_t k = 0; k < sphere.size(); k += 3) {
        const Triangle3D& t = sphere[k];
        through.push_back(
            {0.5f, 0.5f, 0.5f, 0.5f + 2 * (t.x1 - 0.5f), 0.5f + 2 * (t.y1 - 0.5f), 0.5f + 2 * (t.z1 - 0.5f)});
        through.push_back({t.x0, t.y0, t.z0, t.x0, t.y0, t.z0});
    }
    out.push_back({"sphere, through vertices and at them", through, sphere, false});
    // Axis-parallel segments (two zero direction components) along the
    // lattice cube's grid lines and through its faces: flat boxes, slabs
    // entered exactly at their planes.
    std::vector<Segment3D> axis;
    const int cells = 4, max = 2 * cells;
    for (int i = 0; i <= max; ++i) {
        for (int j = 0; j <= max; ++j) {
            axis.push_back({float(i), float(j), -1.0f, float(i), float(j), float(max + 1)});
            axis.push_back({float(i), -1.0f, float(j), float(i), float(max), float(j)});
            axis.push_back({0.0f, float(i), float(j), float(max + 2), float(i), float(j)});
        }
    }
    out.push_back({"axis-parallel on grid lines", axis, tools::lattice_cube(cells), false});
    out.push_back({"axis-parallel rays", axis, tools::lattice_cube(cells), true});
    // Far from the origin: the boxes' and slabs' rounding at magnitude 1e4.
    std::vector<Segment3D> far_segments = tools::sphere_workload_segments(1500, 25, 0.5f);
    std::vector<Triangle3D> far_sphere = sphere;
    for (Segment3D& s : far_segments) {
        s = {s.x0 + 1e4f, s.y0 - 1e4f, s.z0 + 3e3f, s.x1 + 1e4f, s.y1 - 1e4f, s.z1 + 3e3f};
    }
    for (Triangle3D& t : far_sphere) {
        t = {t.x0 + 1e4f, t.y0 - 1e4f, t.z0 + 3e3f, t.x1 + 1e4f, t.y1 - 1e4f,
             t.z1 + 3e3f, t.x2 + 1e4f, t.y2 - 1e4f, t.z2 + 3e3f};
    }
    out.push_back({"sphere far from the origin", far_segments, far_sphere, false});
    std::vector<Segment3D> across = tools::uniform_segments3d(1500, 26, 0.4f);
    for (Segment3D& s : across) {
        s = {8 * s.x0, 8 * s.y0, 5 * s.z0, 8 * s.x1, 8 * s.y1, 5 * s.z1};
    }
    out.push_back({"tied centroids", across, tied_centroid_triangles(), false});
    return out;
}

QueryOptions accel(Accel a, QueryOptions options = {})
{
    options.accel = a;
    return options;
}

// Every scene query against the backend's all-pairs results.
void expect_scene_equals_all_pairs(SegTriScene& scene, SegTriBackend& all_pairs, const Set& set,
                                   const QueryOptions& options = {})
{
    SegTriQuery q{set.segments, set.triangles, set.rays};
    SceneQuery sq{set.segments, set.rays};
    const QueryOptions reference = accel(Accel::all_pairs);
    const std::string name = std::string(set.name) + " (" + std::string(scene.backend()) + " scene)";
    std::vector<SegTriHit> want_hits = all_pairs.hits(q, reference);
    expect_identical<SegTriHit>(scene.hits(sq, options), want_hits, name + ", hits");
    expect_identical<SegTriHit>(scene.closest(sq, options), all_pairs.closest(q, reference), name + ", closest");
    expect_identical<uint32_t>(scene.count(sq, options), all_pairs.count(q, reference), name + ", count");
    expect_identical<uint32_t>(scene.any(sq, options), all_pairs.any(q, reference), name + ", any");
    EXPECT_GT(want_hits.size(), 50u) << name << ": a set with few hits tests little";
}

// The wide trees the CPU scene traverses on this CPU: 4 children, and 8
// (with AVX2) where it has AVX2.
std::vector<uint32_t> cpu_wide_widths()
{
    std::vector<uint32_t> widths = {detail::wide_bvh_narrow};
    if (detail::cpu_has_avx2()) {
        widths.push_back(detail::wide_bvh_avx2);
    }
    return widths;
}

TEST(SegTriBvhCpu, SceneEqualsAllPairsOnEverySet)
{
    auto cpu = make_cpu_segtri();
    for (uint32_t width : cpu_wide_widths()) {
        SCOPED_TRACE("wide tree of " + std::to_string(width));
        for (const Set& set : bvh_sets()) {
            SCOPED_TRACE(set.name);
            auto scene = detail::make_cpu_scene_of_width(set.triangles, 0, width);
            expect_scene_equals_all_pairs(*scene, *cpu, set);
        }
    }
}

// make_cpu_scene takes the width of this CPU: its wide nodes are those of
// that width's collapse, and counted in bytes at 32 per child.
TEST(SegTriBvhCpu, SceneTakesTheWidthOfThisCpu)
{
    const uint32_t width = detail::cpu_wide_width();
    EXPECT_EQ(width, detail::cpu_has_avx2() ? detail::wide_bvh_avx2 : detail::wide_bvh_narrow);
    const std::vector<Triangle3D> mesh = tools::uv_sphere(40, 20, 0.5f, 0.5f, 0.5f, 0.35f);
    const auto scene = make_cpu_scene(mesh);
    const SceneInfo& info = scene->info();
    const detail::BvhData d = detail::build_bvh(mesh, 2);
    const size_t collapsed = width == detail::wide_bvh_avx2
                                 ? detail::collapse_to_wide<detail::wide_bvh_avx2>(d.nodes).size()
                                 : detail::collapse_to_wide<detail::wide_bvh_narrow>(d.nodes).size();
    EXPECT_EQ(info.wide_nodes, collapsed);
    EXPECT_NE(detail::collapse_to_wide<detail::wide_bvh_avx2>(d.nodes).size(),
              detail::collapse_to_wide<detail::wide_bvh_narrow>(d.nodes).size())
        << "the two widths should differ on this mesh";
    EXPECT_EQ(info.bytes, info.triangles * 40 + info.nodes * 32 + info.wide_nodes * 32 * width);
    expect_invalid_input([&] { detail::make_cpu_scene_of_width(mesh, 0, 6); }, "width 6 is not one this CPU traverses");
    if (!detail::cpu_has_avx2()) {
        GTEST_SKIP() << "this CPU has no AVX2: the 8-wide traversal is not tested here";
    }
}

// The build's passes over every triangle run in parts from 65,536 of them
// on (the boxes, the slot order), its subtrees on threads of their own: the
// same tree, slots and triangles on 1 and 3 threads.
TEST(SegTriBvhCpu, BuildIsTheSameOnAnyNumberOfThreads)
{
    const std::vector<Triangle3D> sphere = tools::uv_sphere(260, 130, 0.5f, 0.5f, 0.5f, 0.35f);
    ASSERT_GE(sphere.size(), 65536u);
    const detail::BvhData one = detail::build_bvh(sphere, 1);
    const detail::BvhData three = detail::build_bvh(sphere, 3);
    ASSERT_EQ(three.nodes.size(), one.nodes.size());
    EXPECT_EQ(std::memcmp(three.nodes.data(), one.nodes.data(), one.nodes.size() * sizeof(one.nodes[0])), 0);
    EXPECT_EQ(three.triangle_index, one.triangle_index);
    ASSERT_EQ(three.triangles.size(), sphere.size());
    EXPECT_EQ(std::memcmp(three.triangles.data(), one.triangles.data(), sphere.size() * sizeof(Triangle3D)), 0);
    for (size_t slot = 0; slot < sphere.size(); ++slot) {
        ASSERT_EQ(std::memcmp(&one.triangles[slot], &sphere[one.triangle_index[slot]], sizeof(Triangle3D)), 0)
            << "slot " << slot;
    }
}

// The CPU scene's threads and its spatial order in parts (from 65,536
// segments on a scene of spatial_order_min_primitives triangles or more):
// 1 and 3 threads, and queries of fewer segments (ordered on one thread),
// give the same records, counts and flags, segment for segment.
TEST(SegTriBvhCpu, ThreadsAndOrderInPartsChangeNoResult)
{
    const std::vector<Triangle3D> sphere = tools::uv_sphere(200, 100, 0.5f, 0.5f, 0.5f, 0.35f);
    ASSERT_GE(sphere.size(), detail::spatial_order_min_primitives);
    const std::vector<Segment3D> segments = tools::sphere_workload_segments(70000, 5, 0.5f);
    for (uint32_t width : cpu_wide_widths()) {
        SCOPED_TRACE("wide tree of " + std::to_string(width));
        const auto one = detail::make_cpu_scene_of_width(sphere, 1, width);
        const auto three = detail::make_cpu_scene_of_width(sphere, 3, width);
        const std::vector<SegTriHit> closest = one->closest({segments, false});
        const std::vector<SegTriHit> hits = one->hits({segments, false});
        EXPECT_GT(closest.size(), 10000u);
        expect_identical<SegTriHit>(three->closest({segments, false}), closest, "closest, 3 threads");
        expect_identical<SegTriHit>(three->hits({segments, false}), hits, "hits, 3 threads");
        expect_identical<uint32_t>(three->count({segments, false}), one->count({segments, false}), "count");
        expect_identical<uint32_t>(three->any({segments, false}), one->any({segments, false}), "any");
        // In pieces of 30,000 segments: the same records, seg renumbered.
        std::vector<SegTriHit> pieces;
        for (size_t first = 0; first < segments.size(); first += 30000) {
            const size_t n = std::min<size_t>(30000, segments.size() - first);
            for (SegTriHit h : three->closest({std::span(segments).subspan(first, n), false})) {
                h.seg += static_cast<uint32_t>(first);
                pieces.push_back(h);
            }
        }
        expect_identical<SegTriHit>(pieces, closest, "closest in pieces");
    }
}

// The scenes query their segments in this order (spatial_order.hpp); the
// expected orders follow from the definition: x's bit above y's above z's.
TEST(SpatialOrder, MortonOrderOfPoints)
{
    using glm::vec3;
    // One axis: the order of the coordinate; equal points in index order.
    const std::vector<vec3> line = {{3, 5, 5}, {1, 5, 5}, {2, 5, 5}, {0, 5, 5}, {2, 5, 5}};
    EXPECT_EQ(detail::morton_order(line), (detail::HugeArray<uint32_t>{3, 1, 2, 4, 0}));
    // A 2 x 2 grid in the plane z = 0 (2D elements): (0,0) (0,1) (1,0) (1,1).
    const std::vector<vec3> grid = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
    EXPECT_EQ(detail::morton_order(grid), (detail::HugeArray<uint32_t>{0, 2, 1, 3}));
    // A 2 x 2 x 2 cube, given in reverse Morton order.
    std::vector<vec3> cube;
    for (int code = 7; code >= 0; --code) {
        cube.push_back(vec3(code >> 2 & 1, code >> 1 & 1, code & 1));
    }
    EXPECT_EQ(detail::morton_order(cube), (detail::HugeArray<uint32_t>{7, 6, 5, 4, 3, 2, 1, 0}));
    // Bounds past FLT_MAX in extent, and a NaN (sorted as the low corner).
    const float big = 3e38f;
    const std::vector<vec3> wide = {{big, 0, 0}, {-big, 0, 0}, {std::nanf(""), 0, 0}, {0, 0, 0}};
    EXPECT_EQ(detail::morton_order(wide), (detail::HugeArray<uint32_t>{1, 2, 3, 0}));
    EXPECT_TRUE(detail::morton_order({}).empty());
    // From 65,536 points on the sort runs in parts on threads of their own:
    // the same order on any number of them, equal codes in index order
    // (points on a coarse grid: many equal codes).
    std::vector<vec3> many;
    uint32_t state = 12345;
    for (int k = 0; k < 300000; ++k) {
        state = state * 1664525u + 1013904223u;
        many.push_back(vec3(float(state >> 28), float(state >> 24 & 15), float(state >> 20 & 15)));
    }
    const detail::HugeArray<uint32_t> one = detail::morton_order(many, 1);
    EXPECT_EQ(detail::morton_order(many, 2), one);
    EXPECT_EQ(detail::morton_order(many, 3), one);
    size_t equal_neighbours = 0;
    for (size_t k = 1; k < one.size(); ++k) {
        if (many[one[k]] == many[one[k - 1]]) {
            ASSERT_LT(one[k - 1], one[k]) << "equal points out of index order at " << k;
            ++equal_neighbours;
        }
    }
    EXPECT_GT(equal_neighbours, 290000u);
    // Segments along x by their midpoints 3, 5, 1, rays by their origins
    // 6, 0, 2: neither is the index order, nor the order of p1 (0, 10, 0).
    const std::vector<Segment3D> segments = {{6, 0, 0, 0, 0, 0}, {0, 0, 0, 10, 0, 0}, {2, 0, 0, 0, 0, 0}};
    EXPECT_EQ(detail::spatial_order(segments, false), (detail::HugeArray<uint32_t>{2, 0, 1}));
    EXPECT_EQ(detail::spatial_order(segments, true), (detail::HugeArray<uint32_t>{1, 2, 0}));
    const std::vector<Segment2D> segments_2d = {{6, 0, 0, 0}, {0, 0, 10, 0}, {2, 0, 0, 0}};
    EXPECT_EQ(detail::spatial_order(segments_2d, false), (detail::HugeArray<uint32_t>{2, 0, 1}));
    EXPECT_EQ(detail::spatial_order(segments_2d, true), (detail::HugeArray<uint32_t>{1, 2, 0}));
}

// Results mapped back to the caller's order (SpatiallyOrdered): per
// element, and records, 0 to 3 per element, in position order and out of
// it, against a stable sort by caller index; orders made on 1, 2 and 3
// threads.
TEST(SpatialOrder, ResultsMapBackToTheCallersOrder)
{
    const std::vector<Segment3D> segments = tools::sphere_workload_segments(100000, 9, 0.5f);
    for (unsigned threads : {1u, 2u, 3u}) {
        SCOPED_TRACE(std::to_string(threads) + " threads");
        const detail::SpatiallyOrdered<Segment3D> ordered(segments, false, threads);
        std::vector<uint32_t> by_position(segments.size());
        std::vector<SegTriHit> records;
        for (uint32_t k = 0; k < segments.size(); ++k) {
            by_position[k] = 7 * k + 1;
            for (uint32_t r = 0; r < (k * 2654435761u >> 30); ++r) {
                SegTriHit h{};
                h.seg = k;
                h.tri = r;
                h.r = float(k);
                records.push_back(h);
            }
        }
        const std::vector<uint32_t> per_element = ordered.per_element(by_position);
        for (uint32_t k = 0; k < segments.size(); ++k) {
            ASSERT_EQ(per_element[ordered.order[k]], 7 * k + 1) << "position " << k;
        }
        std::vector<SegTriHit> want = records;
        for (SegTriHit& h : want) {
            h.seg = ordered.order[h.seg];
        }
        std::stable_sort(want.begin(), want.end(),
                         [](const SegTriHit& a, const SegTriHit& b) { return a.seg < b.seg; });
        expect_identical<SegTriHit>(ordered.records<&SegTriHit::seg>(records), want, "records in position order");
        // Out of position order: each element's records still in their
        // order, the odd positions' first and reversed, then the even ones'.
        std::vector<std::pair<size_t, size_t>> odd, even; // each element's records
        for (size_t j = 0; j < records.size();) {
            size_t end = j;
            while (end < records.size() && records[end].seg == records[j].seg) {
                ++end;
            }
            (records[j].seg % 2 == 0 ? even : odd).push_back({j, end});
            j = end;
        }
        std::reverse(odd.begin(), odd.end());
        std::vector<SegTriHit> shuffled;
        for (const auto* groups : {&odd, &even}) {
            for (auto [begin, end] : *groups) {
                shuffled.insert(shuffled.end(), records.begin() + begin, records.begin() + end);
            }
        }
        ASSERT_EQ(shuffled.size(), records.size());
        expect_identical<SegTriHit>(ordered.records<&SegTriHit::seg>(shuffled), want, "records out of order");
        // At most one record per element (a closest query's): every third
        // position has none; in position order, and out of it (the odd
        // positions' first).
        std::vector<SegTriHit> single, single_odd_first, single_want;
        for (uint32_t k = 0; k < segments.size(); ++k) {
            if (k % 3 != 0) {
                SegTriHit h{};
                h.seg = k;
                h.tri = 5 * k;
                h.r = float(k);
                single.push_back(h);
                (k % 2 == 1 ? single_odd_first : single_want).push_back(h);
            }
        }
        single_odd_first.insert(single_odd_first.end(), single_want.begin(), single_want.end());
        single_want = single;
        for (SegTriHit& h : single_want) {
            h.seg = ordered.order[h.seg];
        }
        std::sort(single_want.begin(), single_want.end(),
                  [](const SegTriHit& a, const SegTriHit& b) { return a.seg < b.seg; });
        expect_identical<SegTriHit>(ordered.records<&SegTriHit::seg>(single), single_want, "one record each");
        expect_identical<SegTriHit>(ordered.records<&SegTriHit::seg>(single_odd_first), single_want,
                                    "one record each, out of order");
        EXPECT_TRUE(ordered.records<&SegTriHit::seg>(std::vector<SegTriHit>{}).empty());
    }
}

TEST(SegTriBvhCpu, BuildKeepsItsContract)
{
    for (uint32_t width : cpu_wide_widths()) {
        for (const Set& set : bvh_sets()) {
            SCOPED_TRACE(std::string(set.name) + ", wide tree of " + std::to_string(width));
            auto scene = detail::make_cpu_scene_of_width(set.triangles, 2, width);
            const SceneInfo& info = scene->info();
            EXPECT_EQ(info.triangles, set.triangles.size());
            EXPECT_GE(info.nodes, 1u);
            EXPECT_LT(info.nodes, 2 * set.triangles.size());
            EXPECT_LE(info.depth, 60u);
            EXPECT_GE(info.wide_nodes, 1u);
            EXPECT_LT(info.wide_nodes, info.nodes / 2 + 1);
            EXPECT_EQ(info.bytes, info.triangles * 40 + info.nodes * 32 + info.wide_nodes * 32 * width);
        }
    }
}

// The tree's shape whatever the scale: every leaf holds 1 to BVH_MAX_LEAF
// slots, each slot once; every inner node's children lie after it; and a
// walk by the structure alone (nodes_parents_first, which the refit, the
// scene's node levels and the 2D plan use) visits each node once. At
// subnormal scale the bins' scale overflowed (and past FLT_MAX of extent
// it would vanish): every centroid fell in one bin and the build made empty
// leaves, which a walk by structure took for inner nodes, looping.
void expect_well_formed(std::span<const shared::BvhNode> nodes, size_t primitives, const std::string& name)
{
    SCOPED_TRACE(name);
    ASSERT_FALSE(nodes.empty());
    std::vector<int> slot_seen(primitives, 0);
    for (size_t i = 0; i < nodes.size(); ++i) {
        const shared::BvhNode& n = nodes[i];
        if (n.count != 0) {
            ASSERT_LE(n.count, shared::BVH_MAX_LEAF) << "node " << i;
            ASSERT_LE(uint64_t(n.first) + n.count, primitives) << "node " << i;
            for (uint32_t k = 0; k < n.count; ++k) {
                ++slot_seen[n.first + k];
            }
        } else {
            ASSERT_GT(n.first, i) << "inner node " << i << "'s children";
            ASSERT_LT(uint64_t(n.first) + 1, nodes.size()) << "inner node " << i << "'s children";
        }
    }
    EXPECT_EQ(std::count(slot_seen.begin(), slot_seen.end(), 1), static_cast<std::ptrdiff_t>(primitives));
    const detail::HugeArray<uint32_t> order = detail::nodes_parents_first(nodes);
    ASSERT_EQ(order.size(), nodes.size());
    std::vector<int> node_seen(nodes.size(), 0);
    for (uint32_t i : order) {
        ++node_seen[i];
    }
    EXPECT_EQ(std::count(node_seen.begin(), node_seen.end(), 1), static_cast<std::ptrdiff_t>(nodes.size()));
}

// Every node's box holds what is below it: a leaf's, its slots' padded
// boxes (box_of(slot)) where they are finite; an inner node's, both
// children's boxes (so, by induction, every finite primitive box below it).
// The build takes children's boxes from its bins or from a sweep over a
// small range's primitives. (The scaled sets of
// TreesAreWellFormedAtEveryScale overflow to infinite coordinates at 2^126,
// whose boxes are NaN: the queries validate their input, the build alone
// does not.)
template <class BoxOf>
void expect_boxes_hold(std::span<const shared::BvhNode> nodes, BoxOf&& box_of, const std::string& name)
{
    SCOPED_TRACE(name);
    auto holds = [](const shared::BvhNode& n, glm::vec3 lo, glm::vec3 hi) {
        return n.lo.x <= lo.x && n.lo.y <= lo.y && n.lo.z <= lo.z && hi.x <= n.hi.x && hi.y <= n.hi.y && hi.z <= n.hi.z;
    };
    for (size_t i = 0; i < nodes.size(); ++i) {
        const shared::BvhNode& n = nodes[i];
        if (n.count != 0) {
            for (uint32_t k = 0; k < n.count; ++k) {
                const shared::BvhBox b = box_of(n.first + k);
                const bool finite = std::isfinite(b.lo.x) && std::isfinite(b.lo.y) && std::isfinite(b.lo.z) &&
                                    std::isfinite(b.hi.x) && std::isfinite(b.hi.y) && std::isfinite(b.hi.z);
                EXPECT_TRUE(!finite || holds(n, b.lo, b.hi)) << "leaf " << i << " slot " << n.first + k;
            }
        } else {
            for (uint32_t c : {n.first, n.first + 1}) {
                EXPECT_TRUE(holds(n, nodes[c].lo, nodes[c].hi)) << "node " << i << " child " << c;
            }
        }
    }
}

void expect_boxes_hold(const detail::BvhData& d, const std::string& name)
{
    expect_boxes_hold(
        d.nodes,
        [&](uint32_t slot) {
            const Triangle3D& t = d.triangles[slot];
            return shared::bvh_triangle_box(glm::vec3(t.x0, t.y0, t.z0), glm::vec3(t.x1, t.y1, t.z1),
                                            glm::vec3(t.x2, t.y2, t.z2));
        },
        name);
}

void expect_boxes_hold(const detail::Bvh2D& b, const std::string& name)
{
    expect_boxes_hold(
        b.nodes,
        [&](uint32_t slot) {
            const Segment2D& s = b.segments[slot];
            return shared::bvh_segment2d_box(glm::vec2(s.x0, s.y0), glm::vec2(s.x1, s.y1));
        },
        name);
}

// Small ranges (the build's sweep) with ties: bvh_sets' "tied centroids".
TEST(SegTriBvhCpu, BoxesHoldTheirTrianglesWithTiedCentroids)
{
    const std::vector<Triangle3D> mesh = tied_centroid_triangles();
    const detail::BvhData d = detail::build_bvh(mesh, 2);
    expect_well_formed(d.nodes, mesh.size(), "tied centroids");
    expect_boxes_hold(d, "tied centroids");
}

TEST(SegTriBvhCpu, TreesAreWellFormedAtEveryScale)
{
    for (int exponent : {-149, -140, -130, -126, 0, 100, 126}) {
        std::vector<Segment2D> segments = tools::adversarial_float_segments(300, 70 + exponent);
        for (Segment2D& s : segments) {
            s = {std::ldexp(s.x0, exponent), std::ldexp(s.y0, exponent), std::ldexp(s.x1, exponent),
                 std::ldexp(s.y1, exponent)};
        }
        const detail::Bvh2D b = detail::build_bvh_2d(segments, 2);
        expect_well_formed(b.nodes, segments.size(), "segments x 2^" + std::to_string(exponent));
        expect_boxes_hold(b, "segments x 2^" + std::to_string(exponent));
        std::vector<Triangle3D> mesh = tools::uv_sphere(20, 10, 0.0f, 0.0f, 0.0f, 1.0f);
        for (Triangle3D& t : mesh) {
            t = {std::ldexp(t.x0, exponent), std::ldexp(t.y0, exponent), std::ldexp(t.z0, exponent),
                 std::ldexp(t.x1, exponent), std::ldexp(t.y1, exponent), std::ldexp(t.z1, exponent),
                 std::ldexp(t.x2, exponent), std::ldexp(t.y2, exponent), std::ldexp(t.z2, exponent)};
        }
        const detail::BvhData d = detail::build_bvh(mesh, 2);
        expect_well_formed(d.nodes, mesh.size(), "sphere x 2^" + std::to_string(exponent));
        expect_boxes_hold(d, "sphere x 2^" + std::to_string(exponent));
    }
    // Centroids of both signs near FLT_MAX: an extent past FLT_MAX.
    std::vector<Segment2D> wide;
    for (int k = 0; k < 200; ++k) {
        const float x = (k % 2 == 0 ? 1.0f : -1.0f) * 3.0e38f * (0.5f + 0.0025f * k);
        wide.push_back({x, float(k), x, float(k) + 1.0f});
    }
    const detail::Bvh2D b = detail::build_bvh_2d(wide, 2);
    expect_well_formed(b.nodes, wide.size(), "segments near +-FLT_MAX");
}

// The wide tree of a binary one (bvh_wide.hpp): every slot in exactly one
// leaf of 1 to wide_leaf_max, arities 1 to Width (1 only for a root that is
// a leaf), inner children after their parent, each child's box holding its
// triangles' padded boxes, and no deeper than the binary tree.
template <uint32_t Width>
void expect_wide_well_formed(std::span<const detail::WideBvhNode<Width>> wide, const detail::BvhData& d,
                             const std::string& name)
{
    SCOPED_TRACE(name + ", width " + std::to_string(Width));
    ASSERT_FALSE(wide.empty());
    std::vector<int> slot_seen(d.triangles.size(), 0);
    std::vector<uint32_t> depth(wide.size(), 0);
    uint32_t deepest = 0;
    for (size_t i = 0; i < wide.size(); ++i) {
        const detail::WideBvhNode<Width>& n = wide[i];
        ASSERT_GE(n.arity, i == 0 ? 1u : 2u) << "node " << i;
        ASSERT_LE(n.arity, Width) << "node " << i;
        for (uint32_t k = 0; k < n.arity; ++k) {
            if (n.count[k] == 0) {
                ASSERT_GT(n.child[k], i) << "node " << i << " child " << k;
                ASSERT_LT(n.child[k], wide.size()) << "node " << i << " child " << k;
                depth[n.child[k]] = depth[i] + 1;
                deepest = std::max(deepest, depth[i] + 1);
                continue;
            }
            ASSERT_LE(n.count[k], detail::wide_leaf_max) << "node " << i << " child " << k;
            ASSERT_LE(uint64_t(n.child[k]) + n.count[k], d.triangles.size()) << "node " << i << " child " << k;
            for (uint32_t j = 0; j < n.count[k]; ++j) {
                ++slot_seen[n.child[k] + j];
                const Triangle3D& t = d.triangles[n.child[k] + j];
                const shared::BvhBox b = shared::bvh_triangle_box(
                    glm::vec3(t.x0, t.y0, t.z0), glm::vec3(t.x1, t.y1, t.z1), glm::vec3(t.x2, t.y2, t.z2));
                EXPECT_TRUE(n.lo_x[k] <= b.lo.x && n.lo_y[k] <= b.lo.y && n.lo_z[k] <= b.lo.z && b.hi.x <= n.hi_x[k] &&
                            b.hi.y <= n.hi_y[k] && b.hi.z <= n.hi_z[k])
                    << "node " << i << " child " << k << " slot " << n.child[k] + j;
            }
        }
    }
    EXPECT_EQ(std::count(slot_seen.begin(), slot_seen.end(), 1), static_cast<std::ptrdiff_t>(d.triangles.size()));
    EXPECT_LE(deepest, d.depth);
}

template <uint32_t Width> void expect_wide_trees_well_formed_at_every_scale()
{
    for (int exponent : {-149, -130, 0, 126}) {
        for (size_t triangles : {1, 2, 3, 5, 200, 4000}) {
            std::vector<Triangle3D> mesh = tools::uv_sphere(40, 50, 0.0f, 0.0f, 0.0f, 1.0f);
            mesh.resize(triangles);
            for (Triangle3D& t : mesh) {
                t = {std::ldexp(t.x0, exponent), std::ldexp(t.y0, exponent), std::ldexp(t.z0, exponent),
                     std::ldexp(t.x1, exponent), std::ldexp(t.y1, exponent), std::ldexp(t.z1, exponent),
                     std::ldexp(t.x2, exponent), std::ldexp(t.y2, exponent), std::ldexp(t.z2, exponent)};
            }
            const detail::BvhData d = detail::build_bvh(mesh, 2);
            expect_wide_well_formed<Width>(detail::collapse_to_wide<Width>(d.nodes), d,
                                           std::to_string(triangles) + " triangles x 2^" + std::to_string(exponent));
        }
    }
    const detail::BvhData same =
        detail::build_bvh(std::vector<Triangle3D>(3000, Triangle3D{0, 0, 0, 1, 0, 0, 0, 1, 0}), 2);
    expect_wide_well_formed<Width>(detail::collapse_to_wide<Width>(same.nodes), same, "identical triangles");
    EXPECT_TRUE(detail::collapse_to_wide<Width>({}).empty());
}

TEST(SegTriBvhCpu, WideTreesAreWellFormedAtEveryScale)
{
    expect_wide_trees_well_formed_at_every_scale<detail::wide_bvh_narrow>();
    expect_wide_trees_well_formed_at_every_scale<detail::wide_bvh_avx2>();
}

// From collapse_parallel_min_nodes binary nodes on, the collapse on 2 or
// more threads takes the root's subtrees in two groups: the same tree as on
// one thread, node for node in a walk from the root (only where the nodes
// lie in the array differs), and well formed.
template <uint32_t Width> void expect_wide_tree_the_same_on_two_threads()
{
    SCOPED_TRACE("width " + std::to_string(Width));
    const std::vector<Triangle3D> mesh = tools::uv_sphere(260, 130, 0.5f, 0.5f, 0.5f, 0.35f);
    const detail::BvhData d = detail::build_bvh(mesh, 2);
    ASSERT_GE(d.nodes.size(), detail::collapse_parallel_min_nodes);
    const detail::HugeArray<detail::WideBvhNode<Width>> one = detail::collapse_to_wide<Width>(d.nodes, 1);
    const detail::HugeArray<detail::WideBvhNode<Width>> two = detail::collapse_to_wide<Width>(d.nodes, 2);
    ASSERT_EQ(two.size(), one.size());
    expect_wide_well_formed<Width>(two, d, "collapsed on 2 threads");
    std::vector<std::pair<uint32_t, uint32_t>> stack = {{0, 0}};
    size_t compared = 0, moved = 0;
    while (!stack.empty()) {
        const auto [i, j] = stack.back();
        stack.pop_back();
        ++compared;
        moved += i != j ? 1 : 0;
        const detail::WideBvhNode<Width>& a = one[i];
        const detail::WideBvhNode<Width>& b = two[j];
        ASSERT_EQ(a.arity, b.arity) << "node " << i;
        for (uint32_t k = 0; k < Width; ++k) {
            ASSERT_EQ(std::memcmp(&a.lo_x[k], &b.lo_x[k], 4) | std::memcmp(&a.lo_y[k], &b.lo_y[k], 4) |
                          std::memcmp(&a.lo_z[k], &b.lo_z[k], 4) | std::memcmp(&a.hi_x[k], &b.hi_x[k], 4) |
                          std::memcmp(&a.hi_y[k], &b.hi_y[k], 4) | std::memcmp(&a.hi_z[k], &b.hi_z[k], 4),
                      0)
                << "node " << i << ", child " << k << ": another box";
            if (k >= a.arity) {
                continue;
            }
            ASSERT_EQ(a.count[k], b.count[k]) << "node " << i << ", child " << k;
            if (a.count[k] != 0) {
                ASSERT_EQ(a.child[k], b.child[k]) << "node " << i << ", child " << k << ": another leaf";
            } else {
                stack.push_back({a.child[k], b.child[k]});
            }
        }
    }
    EXPECT_EQ(compared, one.size()) << "every node reached";
    EXPECT_GT(moved, one.size() / 4) << "the second group's nodes lie after the first's";
}

TEST(SegTriBvhCpu, WideTreeIsTheSameOnAnyNumberOfThreads)
{
    expect_wide_tree_the_same_on_two_threads<detail::wide_bvh_narrow>();
    expect_wide_tree_the_same_on_two_threads<detail::wide_bvh_avx2>();
}

// A refit in place (refit_wide after refit_bvh): the same tree, each box
// exactly the union of its subtree's moved triangles' padded boxes.
template <uint32_t Width> void expect_wide_tree_refits_in_place()
{
    SCOPED_TRACE("width " + std::to_string(Width));
    const std::vector<Triangle3D> mesh = tools::uv_sphere(60, 30, 0.5f, 0.5f, 0.5f, 0.35f);
    detail::BvhData d = detail::build_bvh(mesh, 2);
    detail::HugeArray<detail::WideBvhNode<Width>> wide = detail::collapse_to_wide<Width>(d.nodes);
    std::vector<Triangle3D> moved = mesh;
    for (Triangle3D& t : moved) {
        tools::move_smoothly(t.x0, t.y0, t.z0, 0.7f);
        tools::move_smoothly(t.x1, t.y1, t.z1, 0.7f);
        tools::move_smoothly(t.x2, t.y2, t.z2, 0.7f);
    }
    detail::refit_bvh(d.nodes, d.triangles, d.triangle_index, moved);
    const detail::HugeArray<detail::WideBvhNode<Width>> before = wide;
    detail::refit_wide<Width>(wide, d.triangles);
    expect_wide_well_formed<Width>(wide, d, "refit");
    // The union of the padded boxes below child k of node i.
    std::function<shared::BvhBox(size_t, uint32_t)> subtree_box = [&](size_t i, uint32_t k) {
        shared::BvhBox box{glm::vec3(shared::BVH_FAR), glm::vec3(-shared::BVH_FAR)};
        const detail::WideBvhNode<Width>& n = wide[i];
        for (uint32_t j = 0; j < (n.count[k] != 0 ? n.count[k] : wide[n.child[k]].arity); ++j) {
            shared::BvhBox b;
            if (n.count[k] != 0) {
                const Triangle3D& t = d.triangles[n.child[k] + j];
                b = shared::bvh_triangle_box(glm::vec3(t.x0, t.y0, t.z0), glm::vec3(t.x1, t.y1, t.z1),
                                             glm::vec3(t.x2, t.y2, t.z2));
            } else {
                b = subtree_box(n.child[k], j);
            }
            box.lo = glm::min(box.lo, b.lo);
            box.hi = glm::max(box.hi, b.hi);
        }
        return box;
    };
    size_t moved_boxes = 0;
    for (size_t i = 0; i < wide.size(); ++i) {
        ASSERT_EQ(wide[i].arity, before[i].arity);
        for (uint32_t k = 0; k < wide[i].arity; ++k) {
            ASSERT_EQ(wide[i].child[k], before[i].child[k]);
            ASSERT_EQ(wide[i].count[k], before[i].count[k]);
            moved_boxes += wide[i].lo_x[k] != before[i].lo_x[k];
            const shared::BvhBox b = subtree_box(i, k);
            ASSERT_TRUE(b.lo == glm::vec3(wide[i].lo_x[k], wide[i].lo_y[k], wide[i].lo_z[k]) &&
                        b.hi == glm::vec3(wide[i].hi_x[k], wide[i].hi_y[k], wide[i].hi_z[k]))
                << "node " << i << " child " << k;
        }
    }
    EXPECT_GT(moved_boxes, wide.size()) << "the refit should move the boxes";
}

TEST(SegTriBvhCpu, WideTreesRefitInPlace)
{
    expect_wide_tree_refits_in_place<detail::wide_bvh_narrow>();
    expect_wide_tree_refits_in_place<detail::wide_bvh_avx2>();
}

// Bit 0 of leaf_maybe_hits for the one-triangle leaf {t}: the pair may hit.
bool leaf_keeps(const Triangle3D& t, const Segment3D& seg, bool ray)
{
    const detail::BvhView no_tree;
    const detail::bvh_cpu::LeafSegment s =
        detail::bvh_cpu::leaf_segment(detail::bvh_cpu::segment_visit(no_tree, seg, ray, true, 0));
    return (detail::bvh_cpu::leaf_maybe_hits(&t, 1, s) & 1u) != 0;
}

shared::SegTriRecord exact_record(const Segment3D& s, const Triangle3D& t, bool ray)
{
    return shared::segtri_intersect_hit(glm::vec3(s.x0, s.y0, s.z0), glm::vec3(s.x1, s.y1, s.z1),
                                        glm::vec3(t.x0, t.y0, t.z0), glm::vec3(t.x1, t.y1, t.z1),
                                        glm::vec3(t.x2, t.y2, t.z2), ray, true);
}

// The wide traversal's leaf cull (bvh_traversal.hpp, leaf_maybe_hits) keeps
// every pair exact precision calls a hit, and culls certain misses. The
// touching pairs are exact: triangles of float vertices v0 in [1.25, 1.5),
// v1 = v0 + 2 e1, v2 = v0 + 2 e2 (all coordinates multiples of 2^-23 in
// [1, 2), so every sum below is exact), and segments and rays through a
// vertex or an edge's midpoint (v0 + e1, v0 + e2, v0 + e1 + e2): an edge
// volume exactly 0 there, which double's rounding can make a small nonzero
// (the cull's margin); then every pair of every test set (degenerate
// triangles, segments in a triangle's plane, points, rays) against the
// exact record. A margin of 0 fails this test.
TEST(SegTriBvhCpu, LeafCullKeepsEveryHit)
{
    uint64_t state = 77;
    auto grid = [&](int64_t lo, int64_t hi) { // a multiple of 2^-23 in [lo, hi] * 2^-23
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<float>(lo + static_cast<int64_t>((state >> 20) % static_cast<uint64_t>(hi - lo + 1))) *
               0x1p-23f;
    };
    auto offset = [&](int64_t half) { return glm::vec3(grid(-half, half), grid(-half, half), grid(-half, half)); };
    size_t hits = 0, culled_misses = 0, misses = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const glm::vec3 v0 = glm::vec3(1.25f) + glm::vec3(grid(0, 1 << 21), grid(0, 1 << 21), grid(0, 1 << 21));
        const glm::vec3 e1 = offset(1 << 19), e2 = offset(1 << 19); // |e| <= 2^-4
        const glm::vec3 corner[3] = {v0, v0 + 2.0f * e1, v0 + 2.0f * e2};
        const glm::vec3 points[6] = {corner[0], corner[1], corner[2], v0 + e1, v0 + e2, v0 + e1 + e2};
        for (int a = 0; a < 3; ++a) { // the sums are exact: the midpoints lie on their edges
            ASSERT_EQ(double(points[5][a]) - double(corner[1][a]), double(corner[2][a]) - double(points[5][a]));
            ASSERT_EQ(double(points[3][a]) - double(corner[0][a]), double(corner[1][a]) - double(points[3][a]));
        }
        const Triangle3D t{corner[0].x, corner[0].y, corner[0].z, corner[1].x, corner[1].y,
                           corner[1].z, corner[2].x, corner[2].y, corner[2].z};
        // The triangle in lane trial % 4 of a leaf of 4, the others far off.
        std::vector<Triangle3D> leaf(4, Triangle3D{5, 5, 5, 6, 5, 5, 5, 6, 5});
        const uint32_t lane = static_cast<uint32_t>(trial % 4);
        leaf[lane] = t;
        for (const glm::vec3& x : points) {
            const glm::vec3 o = offset(1 << 18); // |o| <= 2^-5
            const glm::vec3 p0 = x + o, p1 = x - o;
            const Segment3D seg{p0.x, p0.y, p0.z, p1.x, p1.y, p1.z};
            for (bool ray : {false, true}) {
                const detail::BvhView no_tree;
                const uint32_t maybe = detail::bvh_cpu::leaf_maybe_hits(
                    leaf.data(), 4,
                    detail::bvh_cpu::leaf_segment(detail::bvh_cpu::segment_visit(no_tree, seg, ray, true, 0)));
                if (!ray) {
                    EXPECT_EQ(maybe & ~(1u << lane), 0u) << "the far triangles (z = 5) are certain misses";
                }
                const shared::SegTriRecord exact = exact_record(seg, t, ray);
                if (shared::segtri_is_hit(exact.kind)) {
                    ++hits;
                    EXPECT_NE(maybe >> lane & 1u, 0u)
                        << "trial " << trial << ": a hit of kind " << exact.kind << " culled";
                }
            }
            // A segment beside the point, parallel to the first: mostly
            // misses, most of them culled.
            const glm::vec3 shift = 3.0f * e1 + offset(1 << 16);
            const Segment3D beside{p0.x + shift.x, p0.y + shift.y, p0.z + shift.z,
                                   p1.x + shift.x, p1.y + shift.y, p1.z + shift.z};
            const bool kept = leaf_keeps(t, beside, false);
            if (shared::segtri_is_hit(exact_record(beside, t, false).kind)) {
                EXPECT_TRUE(kept) << "trial " << trial << ": a hit beside the point culled";
            } else {
                ++misses;
                culled_misses += kept ? 0 : 1;
            }
        }
    }
    EXPECT_GT(hits, 20000u);
    EXPECT_GT(misses, 1000u);
    EXPECT_GT(culled_misses, misses * 9 / 10);
    // Every pair of every set: no exact hit culled, and most misses culled.
    for (const Set& set : bvh_sets()) {
        SCOPED_TRACE(set.name);
        size_t set_hits = 0, set_culled = 0;
        for (size_t i = 0; i < set.segments.size(); i += 3) {
            for (const Triangle3D& tri : set.triangles) {
                const bool kept = leaf_keeps(tri, set.segments[i], set.rays);
                if (shared::segtri_is_hit(exact_record(set.segments[i], tri, set.rays).kind)) {
                    ++set_hits;
                    ASSERT_TRUE(kept) << "segment " << i << ": an exact hit culled";
                } else {
                    set_culled += kept ? 0 : 1;
                }
            }
        }
        EXPECT_GT(set_culled, 0u);
        hits += set_hits;
    }
    // Fewer than 4 triangles: the lanes from count on are clear.
    const std::vector<Triangle3D> one = {Triangle3D{0, 0, 0, 1, 0, 0, 0, 1, 0}};
    const detail::BvhView no_tree;
    const Segment3D through{0.25f, 0.25f, -1.0f, 0.25f, 0.25f, 1.0f};
    EXPECT_EQ(detail::bvh_cpu::leaf_maybe_hits(
                  one.data(), 1,
                  detail::bvh_cpu::leaf_segment(detail::bvh_cpu::segment_visit(no_tree, through, false, true, 0))),
              1u);
}

// A hit the first pass proves (the closest query's best, mostly) is
// reported by segtri_filtered_hit, without the exact path's signs: the same
// record, byte for byte, as segtri_intersect_hit's, for every such pair of
// every set (every other segment, as a segment and as a ray).
TEST(SegTriBvhCpu, FilteredHitRecordsEqualTheFullTest)
{
    size_t filtered = 0;
    for (const Set& set : bvh_sets()) {
        SCOPED_TRACE(set.name);
        for (bool ray : {false, true}) {
            for (size_t i = 0; i < set.segments.size(); i += 2) {
                const Segment3D& s = set.segments[i];
                const glm::vec3 p0(s.x0, s.y0, s.z0), p1(s.x1, s.y1, s.z1);
                const glm::vec3 d = p1 - p0;
                for (const Triangle3D& t : set.triangles) {
                    const glm::vec3 v0(t.x0, t.y0, t.z0), v1(t.x1, t.y1, t.z1), v2(t.x2, t.y2, t.z2);
                    const shared::SegTriFrame f = shared::segtri_frame(v0, v1, v2);
                    const shared::SegTriFiltered q = shared::segtri_first_pass(f, v0, p0, p1, d, ray, true);
                    if (!q.hit) {
                        continue;
                    }
                    ++filtered;
                    const shared::SegTriRecord want = exact_record(s, t, ray);
                    const shared::SegTriRecord got = shared::segtri_filtered_hit(p0, d, v0, v1, v2, f, q.r);
                    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0)
                        << "segment " << i << (ray ? " (ray)" : "") << ": kind " << got.kind << " against " << want.kind
                        << ", r " << got.r << " against " << want.r;
                }
            }
        }
    }
    EXPECT_GT(filtered, 10000u) << filtered;
}

// The wide traversal (the CPU scene's in exact precision) against the
// binary one (the GPU scene's host completion) on the same tree: the same
// closest record, flags, counts and hits, segment for segment, on every
// set. (Float precision's results may depend on the candidates, which
// differ: the CPU scene traverses the binary tree there.)
TEST(SegTriBvhCpu, WideAndBinaryTraversalsAgree)
{
    const bool exact = true;
    // And trees whose root is a leaf or has fewer children than a node's
    // width: the first 1 to 17 triangles of a coarse sphere (48 in all).
    std::vector<Set> all = bvh_sets();
    const std::vector<Triangle3D> sphere = tools::uv_sphere(8, 4, 0.5f, 0.5f, 0.5f, 0.35f);
    const std::vector<Segment3D> segments = tools::sphere_workload_segments(3000, 9, 0.5f);
    for (const auto& [name, count] : {std::pair{"1 triangle", 1},
                                      {"2 triangles", 2},
                                      {"3 triangles", 3},
                                      {"5 triangles", 5},
                                      {"9 triangles", 9},
                                      {"17 triangles", 17}}) {
        all.push_back({name, segments, std::vector<Triangle3D>(sphere.begin(), sphere.begin() + count), false});
        all.push_back({name, segments, std::vector<Triangle3D>(sphere.begin(), sphere.begin() + count), true});
    }
    size_t small_set_hits = 0;
    for (const Set& set : all) {
        for (uint32_t width : cpu_wide_widths()) {
            SCOPED_TRACE(std::string(set.name) + ", wide tree of " + std::to_string(width));
            const detail::BvhData d = detail::build_bvh(set.triangles, 2);
            const detail::BvhView binary_view{d.nodes.data(), d.triangles.data(), d.triangle_index.data(),
                                              static_cast<uint32_t>(d.nodes.size())};
            detail::BvhView wide_view = binary_view;
            const auto wide = detail::collapse_to_wide<detail::wide_bvh_narrow>(d.nodes);
            const auto wide_avx2 = detail::collapse_to_wide<detail::wide_bvh_avx2>(d.nodes);
            if (width == detail::wide_bvh_avx2) {
                wide_view.wide_avx2 = wide_avx2.data();
            } else {
                wide_view.wide = wide.data();
            }
            for (size_t i = 0; i < set.segments.size(); ++i) {
                const Segment3D& seg = set.segments[i];
                const uint32_t index = static_cast<uint32_t>(i);
                const SegTriHit a = detail::to_public(detail::bvh_closest(wide_view, seg, set.rays, exact, index));
                const SegTriHit b = detail::to_public(detail::bvh_closest(binary_view, seg, set.rays, exact, index));
                ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "closest, segment " << i;
                small_set_hits += set.triangles.size() < 20 && a.kind != SegTriKind::disjoint ? 1 : 0;
                ASSERT_EQ(detail::bvh_any(wide_view, seg, set.rays, exact),
                          detail::bvh_any(binary_view, seg, set.rays, exact))
                    << "any, segment " << i;
                ASSERT_EQ(detail::bvh_count(wide_view, seg, set.rays, exact),
                          detail::bvh_count(binary_view, seg, set.rays, exact))
                    << "count, segment " << i;
                std::vector<SegTriHit> wide_hits, binary_hits;
                detail::bvh_hits(wide_view, seg, set.rays, exact, index, wide_hits);
                detail::bvh_hits(binary_view, seg, set.rays, exact, index, binary_hits);
                ASSERT_EQ(wide_hits.size(), binary_hits.size()) << "hits, segment " << i;
                // (memcmp takes no null pointers, which empty vectors may give.)
                ASSERT_TRUE(wide_hits.empty() || std::memcmp(wide_hits.data(), binary_hits.data(),
                                                             wide_hits.size() * sizeof(SegTriHit)) == 0)
                    << "hits, segment " << i;
            }
        }
    }
    EXPECT_GT(small_set_hits, 500u) << "the small trees' sets should hit";
}

// An exception on any thread of a pass reaches the caller once every thread
// has ended (an exception that left a std::thread would end the process),
// and a chunked pass stops taking chunks.
TEST(ParallelRows, ExceptionsReachTheCaller)
{
    std::atomic<int> parts_run{0};
    EXPECT_THROW(detail::for_each_part(1000, 3,
                                       [&](unsigned part, size_t, size_t) {
                                           ++parts_run;
                                           if (part == 1) {
                                               throw std::runtime_error("part 1");
                                           }
                                       }),
                 std::runtime_error);
    EXPECT_EQ(parts_run.load(), 3);
    std::atomic<size_t> chunks_run{0};
    EXPECT_THROW(detail::for_each_chunk(1'000'000, 1'000'000, 2, QueryOptions{}, 64,
                                        [&](unsigned, size_t chunk, size_t, size_t) -> uint64_t {
                                            ++chunks_run;
                                            if (chunk == 3) {
                                                throw std::bad_alloc();
                                            }
                                            return 64;
                                        }),
                 std::bad_alloc);
    EXPECT_LT(chunks_run.load(), size_t(1'000'000 / 64)) << "the pass should stop after the exception";
    QueryOptions throwing_progress;
    throwing_progress.progress = [](uint64_t, uint64_t) { throw std::runtime_error("progress"); };
    EXPECT_THROW(
        detail::for_each_chunk(1000, 1000, 2, throwing_progress, 64,
                               [&](unsigned, size_t, size_t begin, size_t end) -> uint64_t { return end - begin; }),
        std::runtime_error);
    const std::vector<int> gathered =
        detail::gather_rows<int>(100000, 1, 3, QueryOptions{}, 64, [](size_t i, detail::HugeArray<int>& out) {
            for (size_t k = 0; k < i % 3; ++k) {
                out.push_back(static_cast<int>(i));
            }
        });
    std::vector<int> want;
    for (size_t i = 0; i < 100000; ++i) {
        want.insert(want.end(), i % 3, static_cast<int>(i));
    }
    EXPECT_EQ(gathered, want) << "records in row order, on 3 threads";
}

// Every centroid at one point: the build halves by slot; a segment through
// all of them meets each once.
TEST(SegTriBvhCpu, IdenticalTrianglesStayWithinTheDepthBound)
{
    std::vector<Triangle3D> same(5000, Triangle3D{0, 0, 0, 1, 0, 0, 0, 1, 0});
    auto scene = make_cpu_scene(same);
    EXPECT_LE(scene->info().depth, 60u);
    std::vector<Segment3D> s = {{0.25f, 0.25f, -1, 0.25f, 0.25f, 1}, {2, 2, -1, 2, 2, 1}};
    EXPECT_EQ(scene->count({s, false}), (std::vector<uint32_t>{5000, 0}));
    std::vector<SegTriHit> closest = scene->closest({s, false});
    ASSERT_EQ(closest.size(), 1u);
    EXPECT_EQ(closest[0].tri, 0u); // ties go to the smaller index
}

TEST(SegTriBvhCpu, SceneOwnsItsTrianglesAndServesManyQueries)
{
    std::vector<Triangle3D> t = tools::uv_sphere(40, 20, 0.5f, 0.5f, 0.5f, 0.35f);
    const std::vector<Triangle3D> kept = t;
    auto scene = make_cpu_scene(t);
    t.assign(t.size(), Triangle3D{9, 9, 9, 9, 9, 9, 9, 9, 9});
    auto cpu = make_cpu_segtri();
    for (uint64_t seed : {31, 32, 33}) {
        Set set{"reused", tools::sphere_workload_segments(500 * seed % 700 + 100, seed, 0.5f), kept, false};
        expect_scene_equals_all_pairs(*scene, *cpu, set);
    }
}

// A root leaf with an inverted box is an empty tree (a scene made for
// recording before its build executes): nothing in its slots is visited,
// here a triangle every segment and ray below crosses. The slab test alone
// takes an inverted box for the whole space; a query of such a scene once
// read its uninitialized triangle buffer and, now and then, reported a hit.
TEST(SegTriBvhCpu, AnInvertedRootBoxIsAnEmptyTree)
{
    shared::BvhNode root{};
    root.lo = glm::vec3(shared::BVH_FAR);
    root.hi = glm::vec3(-shared::BVH_FAR);
    root.first = 0;
    root.count = 1;
    const Triangle3D crossed{-1, -1, 0, 3, -1, 0, -1, 3, 0};
    const uint32_t index = 0;
    const detail::BvhView view{&root, &crossed, &index, 1};
    // Oblique ones too: an axis the segment does not move along rejects an
    // inverted box by itself.
    for (const Segment3D& seg : {Segment3D{0.25f, 0.25f, -1, 0.25f, 0.25f, 1}, Segment3D{0.1f, 0.2f, -1, 0.3f, 0.4f, 1},
                                 Segment3D{0.5f, 0.25f, -1, 0.55f, 0.3f, -0.5f}}) {
        for (bool ray : {false, true}) {
            EXPECT_EQ(detail::bvh_count(view, seg, ray, true), 0u);
            EXPECT_FALSE(detail::bvh_any(view, seg, ray, true));
        }
    }
    // The same leaf with the triangle's box: they cross it (the last as a ray).
    root.lo = glm::vec3(-1, -1, 0);
    root.hi = glm::vec3(3, 3, 0);
    EXPECT_EQ(detail::bvh_count(view, Segment3D{0.25f, 0.25f, -1, 0.25f, 0.25f, 1}, false, true), 1u);
    EXPECT_EQ(detail::bvh_count(view, Segment3D{0.1f, 0.2f, -1, 0.3f, 0.4f, 1}, false, true), 1u);
    EXPECT_EQ(detail::bvh_count(view, Segment3D{0.5f, 0.25f, -1, 0.55f, 0.3f, -0.5f}, true, true), 1u);
}

TEST(SegTriBvhCpu, EmptyScenesAndQueries)
{
    auto empty = make_cpu_scene(std::span<const Triangle3D>{});
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}};
    EXPECT_TRUE(empty->hits({s, false}).empty());
    EXPECT_TRUE(empty->closest({s, true}).empty());
    EXPECT_EQ(empty->count({s, false}), std::vector<uint32_t>{0});
    EXPECT_EQ(empty->any({s, false}), std::vector<uint32_t>{0});
    auto scene = make_cpu_scene(tools::lattice_cube(2));
    EXPECT_TRUE(scene->hits({{}, false}).empty());
    EXPECT_TRUE(scene->count({{}, false}).empty());
}

TEST(SegTriBvhCpu, RejectsNonFiniteInput)
{
    std::vector<Triangle3D> t = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, NAN, 1, 0, 0, 0, 1, 0}};
    expect_invalid_input([&] { make_cpu_scene(t); }, "triangles[1].z0 is NaN");
    auto scene = make_cpu_scene(tools::lattice_cube(2));
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}, {0, 0, 0, 1, INFINITY, 1}};
    expect_invalid_input([&] { scene->closest({s, false}); }, "segments[1].y1 is infinite");
}

// The crossover as measured (BENCHMARKS.md, "BVH or all pairs").
TEST(SegTriBvhCpu, AutomaticChoiceFollowsTheMeasuredCrossover)
{
    EXPECT_TRUE(bvh_pays_off("cpu", 64, 16));
    EXPECT_FALSE(bvh_pays_off("cpu", 100000, 8));
    EXPECT_TRUE(bvh_pays_off("gpu", 16384, 1024));
    EXPECT_FALSE(bvh_pays_off("gpu", 16384, 256));
    EXPECT_TRUE(bvh_pays_off("gpu", 1024, 256));
    EXPECT_FALSE(bvh_pays_off("gpu", 4096, 64));
    EXPECT_TRUE(bvh_pays_off("gpu", 256, 64));
}

TEST(SegTriBvhCpu, AccelChoicesGiveTheSameResults)
{
    auto cpu = make_cpu_segtri();
    Set set{"sphere", tools::sphere_workload_segments(3000, 41, 0.5f),
            tools::uv_sphere(50, 25, 0.5f, 0.5f, 0.5f, 0.35f), false};
    SegTriQuery q{set.segments, set.triangles, false};
    ASSERT_TRUE(bvh_pays_off("cpu", set.segments.size(), set.triangles.size())); // automatic is the BVH here
    std::vector<SegTriHit> want = cpu->hits(q, accel(Accel::all_pairs));
    for (Accel a : {Accel::automatic, Accel::bvh}) {
        expect_identical<SegTriHit>(cpu->hits(q, accel(a)), want, "hits");
        expect_identical<SegTriHit>(cpu->closest(q, accel(a)), cpu->closest(q, accel(Accel::all_pairs)), "closest");
        expect_identical<uint32_t>(cpu->count(q, accel(a)), cpu->count(q, accel(Accel::all_pairs)), "count");
        expect_identical<uint32_t>(cpu->any(q, accel(a)), cpu->any(q, accel(Accel::all_pairs)), "any");
    }
}

// The sphere under a smooth deformation (each vertex moved by a function of
// its position, so shared vertices stay shared), flattened in places and
// moved by up to a third of its radius.
std::vector<Triangle3D> deformed(std::vector<Triangle3D> t, float phase)
{
    auto move = [phase](float& x, float& y, float& z) {
        const bool capped = z > 0.7f;
        tools::move_smoothly(x, y, z, phase);
        z = capped ? 0.7f : z; // a flat cap: coplanar triangles
    };
    for (Triangle3D& tr : t) {
        move(tr.x0, tr.y0, tr.z0);
        move(tr.x1, tr.y1, tr.z1);
        move(tr.x2, tr.y2, tr.z2);
    }
    return t;
}

// Refit after the mesh moves, twice, against all pairs on the moved mesh;
// a refit with the wrong count or NaN is refused and leaves the scene as it was.
void expect_refit_equals_all_pairs(SegTriScene& scene, SegTriBackend& all_pairs, const std::vector<Triangle3D>& mesh)
{
    const std::vector<Segment3D> segments = tools::sphere_workload_segments(1500, 81, 0.5f);
    for (float phase : {0.5f, 2.0f}) {
        std::vector<Triangle3D> moved = deformed(mesh, phase);
        scene.refit(moved);
        expect_scene_equals_all_pairs(scene, all_pairs, Set{"refit", segments, moved, false});
        expect_scene_equals_all_pairs(scene, all_pairs, Set{"refit, rays", segments, moved, true});
        std::vector<Triangle3D> fewer(moved.begin(), moved.end() - 1);
        expect_invalid_input([&] { scene.refit(fewer); }, "refit: the scene holds " + std::to_string(mesh.size()));
        std::vector<Triangle3D> bad = moved;
        bad[7].y1 = NAN;
        expect_invalid_input([&] { scene.refit(bad); }, "triangles[7].y1 is NaN");
        expect_scene_equals_all_pairs(scene, all_pairs, Set{"after refused refits", segments, moved, false});
    }
}

// On a scene of spatial_order_min_primitives triangles or more, queries
// run in spatial order and answer in the caller's: segments in random
// order (far from the spatial one), segments and rays, every mode, against
// all pairs.
void expect_spatially_ordered_scene_equals_all_pairs(SegTriScene& scene, SegTriBackend& all_pairs,
                                                     const std::vector<Triangle3D>& mesh)
{
    ASSERT_GE(mesh.size(), detail::spatial_order_min_primitives);
    const std::vector<Segment3D> s = tools::sphere_workload_segments(600, 7, 0.5f);
    const detail::HugeArray<uint32_t> order = detail::spatial_order(s, false);
    size_t moved = 0;
    for (size_t k = 0; k < order.size(); ++k) {
        moved += order[k] != k ? 1 : 0;
    }
    ASSERT_GT(moved, s.size() * 9 / 10);
    expect_scene_equals_all_pairs(scene, all_pairs, Set{"spatial order", s, mesh, false});
    expect_scene_equals_all_pairs(scene, all_pairs, Set{"spatial order, rays", s, mesh, true});
}

const std::vector<Triangle3D>& big_sphere()
{
    static const std::vector<Triangle3D> mesh = tools::uv_sphere(200, 100, 0.5f, 0.5f, 0.5f, 0.35f); // 39,600
    return mesh;
}

TEST(SegTriBvhCpu, ResultsComeInTheCallersOrder)
{
    auto cpu = make_cpu_segtri();
    auto scene = make_cpu_scene(big_sphere());
    expect_spatially_ordered_scene_equals_all_pairs(*scene, *cpu, big_sphere());
}

TEST(SegTriBvhCpu, RefitFollowsTheMovedMesh)
{
    const std::vector<Triangle3D> mesh = tools::uv_sphere(50, 25, 0.5f, 0.5f, 0.5f, 0.35f);
    auto scene = make_cpu_scene(mesh);
    auto cpu = make_cpu_segtri();
    expect_refit_equals_all_pairs(*scene, *cpu, mesh);
}

class SegTriBvhGpu : public GpuTest {};

TEST_F(SegTriBvhGpu, RefitFollowsTheMovedMesh)
{
    const std::vector<Triangle3D> mesh = tools::uv_sphere(50, 25, 0.5f, 0.5f, 0.5f, 0.35f);
    auto gpu = make_gpu_segtri(context());
    for (BvhBuilder builder : {BvhBuilder::host_sah, BvhBuilder::device_lbvh}) {
        SCOPED_TRACE(builder == BvhBuilder::host_sah ? "host build" : "device build");
        auto scene = make_gpu_scene(context(), mesh, builder);
        expect_refit_equals_all_pairs(*scene, *gpu, mesh);
    }
}

TEST_F(SegTriBvhGpu, ResultsComeInTheCallersOrder)
{
    auto gpu = make_gpu_segtri(context());
    auto scene = make_gpu_scene(context(), big_sphere());
    expect_spatially_ordered_scene_equals_all_pairs(*scene, *gpu, big_sphere());
}

TEST_F(SegTriBvhGpu, SceneEqualsAllPairsOnEverySet)
{
    auto gpu = make_gpu_segtri(context());
    auto cpu = make_cpu_segtri();
    for (const Set& set : bvh_sets()) {
        SCOPED_TRACE(set.name);
        auto scene = make_gpu_scene(context(), set.triangles);
        expect_scene_equals_all_pairs(*scene, *gpu, set);
        // And the GPU scene against the C++ reference, within the ULP bound.
        SegTriQuery q{set.segments, set.triangles, set.rays};
        expect_same_segtri_hits(scene->hits({set.segments, set.rays}), cpu->hits(q, accel(Accel::all_pairs)),
                                set.segments, set.triangles, set.name);
    }
}

// The BVH built on the device (an LBVH) against all pairs on every set; its
// shape: 2n - 1 nodes of which n leaves of one triangle, every triangle in
// exactly one leaf, every node's box inside its parent's, the root's box
// holding every triangle's (read back from the mapped device buffers).
TEST_F(SegTriBvhGpu, DeviceBuiltSceneEqualsAllPairsOnEverySet)
{
    auto gpu = make_gpu_segtri(context());
    for (const Set& set : bvh_sets()) {
        SCOPED_TRACE(set.name);
        auto scene = make_gpu_scene(context(), set.triangles, BvhBuilder::device_lbvh);
        const SceneInfo& info = scene->info();
        const size_t n = set.triangles.size();
        EXPECT_EQ(info.triangles, n);
        EXPECT_EQ(info.nodes, 2 * n - 1);
        EXPECT_LE(info.depth, 57u);
        expect_scene_equals_all_pairs(*scene, *gpu, set);

        const detail::GpuSceneView v = detail::gpu_scene_view(*scene, context().impl(), "test");
        const auto* all = static_cast<const shared::BvhNode*>(v.mapped_nodes);
        std::vector<uint32_t> seen(n, 0);
        detail::HugeArray<uint32_t> order =
            detail::nodes_parents_first(std::span<const shared::BvhNode>(all, info.nodes));
        EXPECT_EQ(order.size(), info.nodes); // every node reached once from the root
        for (uint32_t i : order) {
            const shared::BvhNode& node = all[i];
            if (node.count != 0) {
                ASSERT_EQ(node.count, 1u);
                ASSERT_LT(node.first, n);
                ++seen[node.first];
                continue;
            }
            for (uint32_t c : {node.first, node.first + 1}) {
                ASSERT_LT(c, info.nodes);
                EXPECT_TRUE(glm::all(glm::lessThanEqual(node.lo, all[c].lo)) &&
                            glm::all(glm::lessThanEqual(all[c].hi, node.hi)))
                    << "node " << i << " child " << c;
            }
        }
        EXPECT_EQ(std::count(seen.begin(), seen.end(), 1u), std::ptrdiff_t(n)) << "each slot in one leaf";
    }
}

// A scene past the device's maxTexelBufferElements is read through the
// kernels' storage twins (QueryOptions::max_texel_buffer_elements lowers
// the limit to one texel): every set, both builds, equal all pairs.
TEST_F(SegTriBvhGpu, ScenesPastTheTexelLimitEqualAllPairs)
{
    auto gpu = make_gpu_segtri(context());
    QueryOptions storage;
    storage.max_texel_buffer_elements = 1;
    for (const Set& set : bvh_sets()) {
        SCOPED_TRACE(set.name);
        for (BvhBuilder builder : {BvhBuilder::host_sah, BvhBuilder::device_lbvh}) {
            auto scene = make_gpu_scene(context(), set.triangles, builder);
            expect_scene_equals_all_pairs(*scene, *gpu, set, storage);
        }
    }
}

// Chunks of 299 segments (64-byte records in a 19,200-byte binding), hit
// output in ranges of at most 300 records; then traversals cut short after
// 1 to 8 node steps, so that the host finishes most segments.
TEST_F(SegTriBvhGpu, SceneEqualsAllPairsTiledAndCutShort)
{
    auto gpu = make_gpu_segtri(context());
    std::vector<Set> tiled;
    tools::SegTriSet adversarial = tools::adversarial_segtri_scene(7, 9);
    tiled.push_back({"adversarial", adversarial.segments, adversarial.triangles, false});
    tiled.push_back({"sphere rays", tools::sphere_workload_segments(1200, 51, 0.5f),
                     tools::uv_sphere(30, 15, 0.5f, 0.5f, 0.5f, 0.35f), true});
    for (const Set& set : tiled) {
        SCOPED_TRACE(set.name);
        auto scene = make_gpu_scene(context(), set.triangles);
        QueryOptions tiny;
        tiny.max_binding_bytes = 19200;
        expect_scene_equals_all_pairs(*scene, *gpu, set, tiny);
        for (uint32_t steps : {1u, 3u, 8u}) {
            QueryOptions cut;
            cut.max_traversal_steps = steps;
            expect_scene_equals_all_pairs(*scene, *gpu, set, cut);
        }
    }
}

// 20,000 triangles at one place: a segment through them needs more node
// steps than lavapipe's loop cap allows, and the host finishes it.
TEST_F(SegTriBvhGpu, TraversalsPastTheDeviceLoopCapAreFinished)
{
    std::vector<Triangle3D> same(20000, Triangle3D{0, 0, 0, 1, 0, 0, 0, 1, 0});
    auto scene = make_gpu_scene(context(), same);
    std::vector<Segment3D> s(70, Segment3D{0.25f, 0.25f, -1, 0.25f, 0.25f, 1});
    s.push_back({2, 2, -1, 2, 2, 1});
    std::vector<uint32_t> want(s.size(), 20000);
    want.back() = 0;
    EXPECT_EQ(scene->count({s, false}), want);
    EXPECT_EQ(scene->hits({s, false}).size(), 70u * 20000);
    std::vector<SegTriHit> closest = scene->closest({s, false});
    ASSERT_EQ(closest.size(), 70u);
    EXPECT_EQ(closest[0].tri, 0u);
}

TEST_F(SegTriBvhGpu, AccelChoicesGiveTheSameResults)
{
    auto gpu = make_gpu_segtri(context());
    Set set{"sphere", tools::sphere_workload_segments(3000, 61, 0.5f),
            tools::uv_sphere(50, 25, 0.5f, 0.5f, 0.5f, 0.35f), false};
    SegTriQuery q{set.segments, set.triangles, false};
    ASSERT_TRUE(bvh_pays_off("gpu", set.segments.size(), set.triangles.size()));
    std::vector<SegTriHit> want = gpu->hits(q, accel(Accel::all_pairs));
    for (Accel a : {Accel::automatic, Accel::bvh}) {
        expect_identical<SegTriHit>(gpu->hits(q, accel(a)), want, "hits");
        expect_identical<SegTriHit>(gpu->closest(q, accel(a)), gpu->closest(q, accel(Accel::all_pairs)), "closest");
        expect_identical<uint32_t>(gpu->count(q, accel(a)), gpu->count(q, accel(Accel::all_pairs)), "count");
        expect_identical<uint32_t>(gpu->any(q, accel(a)), gpu->any(q, accel(Accel::all_pairs)), "any");
    }
}

TEST_F(SegTriBvhGpu, EmptyScenesQueriesAndBadInput)
{
    auto empty = make_gpu_scene(context(), std::span<const Triangle3D>{});
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}};
    EXPECT_TRUE(empty->hits({s, false}).empty());
    EXPECT_TRUE(empty->closest({s, true}).empty());
    EXPECT_EQ(empty->count({s, false}), std::vector<uint32_t>{0});
    EXPECT_EQ(empty->any({s, false}), std::vector<uint32_t>{0});
    auto scene = make_gpu_scene(context(), tools::lattice_cube(2));
    EXPECT_TRUE(scene->hits({{}, false}).empty());
    EXPECT_TRUE(scene->closest({{}, false}).empty());
    std::vector<Triangle3D> bad = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, NAN, 1, 0, 0, 0, 1, 0}};
    expect_invalid_input([&] { make_gpu_scene(context(), bad); }, "triangles[1].z0 is NaN");
    std::vector<Segment3D> bad_s = {{0, 0, 0, 1, 1, 1}, {0, NAN, 0, 1, 1, 1}};
    expect_invalid_input([&] { scene->count({bad_s, false}); }, "segments[1].y0 is NaN");
}

TEST_F(SegTriBvhGpu, ProgressReachesTheTotal)
{
    auto scene = make_gpu_scene(context(), tools::uv_sphere(30, 15, 0.5f, 0.5f, 0.5f, 0.35f));
    std::vector<Segment3D> s = tools::sphere_workload_segments(1000, 71, 0.5f);
    QueryOptions options;
    options.max_binding_bytes = 19200;
    ProgressLog log;
    log.install(options);
    scene->hits({s, false}, options);
    EXPECT_GT(log.calls, 1u);
    EXPECT_EQ(log.last_done, log.last_total);
    EXPECT_EQ(log.last_total, uint64_t(1000) * scene->info().triangles);
}

} // namespace
} // namespace vkisect::test
