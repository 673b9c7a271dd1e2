// 3D: GPU (on lavapipe in CI) against the C++ reference, pair for pair: the
// same pairs with the same kinds and features, parameters within
// test_support.hpp's ULP bound, in every query.
#include "gpu_fixture.hpp"
#include "segtri_sets.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstring>

namespace vkisect::test {
namespace {

void expect_same_records(std::span<const SegTriHit> got, std::span<const SegTriHit> want, const Set& set,
                         const char* what)
{
    std::string label = std::string(set.name) + ", " + what;
    expect_same_segtri_hits(got, want, set.segments, set.triangles, label.c_str());
}

// The all-pairs kernels against the all-pairs reference (test_segtri_bvh.cpp
// holds the BVH to them).
void expect_gpu_equals_cpu(Context& context, const Set& set, QueryOptions options)
{
    auto gpu = make_gpu_segtri(context);
    auto cpu = make_cpu_segtri();
    SegTriQuery q{set.segments, set.triangles, set.rays};
    options.accel = Accel::all_pairs;
    QueryOptions reference;
    reference.accel = Accel::all_pairs;
    expect_same_elements<SegTriKind>(gpu->pairs(q, options), cpu->pairs(q), set.name);
    std::vector<SegTriHit> cpu_hits = cpu->hits(q, reference);
    expect_same_records(gpu->hits(q, options), cpu_hits, set, "hits");
    expect_same_records(gpu->closest(q, options), cpu->closest(q, reference), set, "closest");
    expect_same_elements<uint32_t>(gpu->count(q, options), cpu->count(q, reference), set.name);
    expect_same_elements<uint32_t>(gpu->any(q, options), cpu->any(q, reference), set.name);
    EXPECT_GT(cpu_hits.size(), 50u) << set.name << ": a set with few hits tests little";
}

class SegTriGpu : public GpuTest {};

TEST_F(SegTriGpu, EqualsCpuOnEverySet)
{
    for (const Set& set : sets()) {
        SCOPED_TRACE(set.name);
        expect_gpu_equals_cpu(context(), set, {});
    }
}

// Tiny limits force many segment tiles, many triangle tiles (closest and any
// combining across them), and hit output split into several fills.
TEST_F(SegTriGpu, EqualsCpuWhenTiledFinely)
{
    QueryOptions tiny;
    tiny.max_pairs_per_dispatch = 4096;
    tiny.max_binding_bytes = 18432; // 288 hits, 512 triangles, 768 segments per binding
    tools::SegTriSet adversarial = tools::adversarial_segtri_scene(7, 9);
    std::vector<Set> tiled;
    tiled.push_back({"adversarial, tiled", adversarial.segments, adversarial.triangles, false});
    tiled.push_back({"aimed, tiled", tools::aimed_segments(8, 900, 10), tools::lattice_cube(8), false});
    tiled.push_back({"uniform rays, tiled", tools::uniform_segments3d(300, 11), tools::uniform_triangles(1700, 12, 0.2f), true});
    for (const Set& set : tiled) {
        SCOPED_TRACE(set.name);
        ASSERT_GT(set.triangles.size(), 512u) << "must need several triangle tiles";
        expect_gpu_equals_cpu(context(), set, tiny);
    }
}

// Several segment tiles (of 64) and triangle tiles (of 2048) with the
// triangles spread over four workgroup rows in each: count and any add
// into per-segment results at a tile's offset, and the hits query's
// scratch counts, reused from tile to tile, must be zeroed before each
// tile's rows add into them.
TEST_F(SegTriGpu, EqualsCpuWithTrianglesSpreadOverRowsInEveryTile)
{
    QueryOptions rows;
    rows.max_binding_bytes = 131072;         // triangle tiles of 2048 (131072 / 64-byte records)
    rows.max_pairs_per_dispatch = 64 * 2048; // segment tiles of 64
    expect_gpu_equals_cpu(context(), {"few long segments x many triangles, tiled", tools::uniform_segments3d(200, 11, 1.5f),
                                      tools::uniform_triangles(7000, 12, 0.2f), false},
                          rows);
}

TEST_F(SegTriGpu, ProgressReachesTheTotal)
{
    std::vector<Segment3D> s = tools::uniform_segments3d(300, 13);
    std::vector<Triangle3D> t = tools::uniform_triangles(700, 14);
    QueryOptions options;
    options.accel = Accel::all_pairs; // the all-pairs tiles report progress (test_segtri_bvh: the scenes)
    options.max_pairs_per_dispatch = 4096;
    ProgressLog log;
    log.install(options);
    make_gpu_segtri(context())->count({s, t, false}, options);
    EXPECT_GT(log.calls, 1u);
    EXPECT_EQ(log.last_done, log.last_total);
    EXPECT_GE(log.last_total, uint64_t(300) * 700);
}

TEST_F(SegTriGpu, RejectsNonFiniteInputBeforeDispatch)
{
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}};
    std::vector<Triangle3D> t = {{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, NAN, 1, 0, 0, 0, 1, 0}};
    try {
        make_gpu_segtri(context())->closest({s, t, false});
        FAIL() << "NaN accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("triangles[1].z0 is NaN"), std::string::npos) << e.what();
    }
}

// As in 2D: a triangle set longer than lavapipe's loop-iteration cap is
// processed completely, with both passes of the per-segment kernels. Every
// other triangle is degenerate (collinear with the segments, so it needs the
// full test), the rest cross the segments; then the same with only the last
// triangle a hit, so that closest and any must reach the end of both passes.
// 2100 segments: more than one workgroup of each kernel (64 x 32 elements
// for count, 64 x 16 for the others), the last partly empty.
TEST_F(SegTriGpu, LongTriangleSetsAreProcessedCompletely)
{
    std::vector<Segment3D> segments(2100, Segment3D{0.25f, 0.25f, -1, 0.25f, 0.25f, 1});
    const Triangle3D crossing{0, 0, 0, 1, 0, 0, 0, 1, 0};
    const Triangle3D collinear{0.25f, 0.25f, -0.5f, 0.25f, 0.25f, 0.5f, 0.25f, 0.25f, 0};
    std::vector<Triangle3D> triangles(70000);
    for (size_t j = 0; j < triangles.size(); ++j) {
        triangles[j] = j % 2 == 0 ? crossing : collinear;
    }
    auto gpu = make_gpu_segtri(context());
    SegTriQuery q{segments, triangles};
    QueryOptions all_pairs;
    all_pairs.accel = Accel::all_pairs; // the all-pairs kernels' loops are what this tests
    // Float precision where every other triangle is degenerate and meets
    // every segment: exact precision leaves such pairs to the host (73.5
    // million of them here, minutes of the C++ exact stage).
    all_pairs.precision = Precision::float32;
    EXPECT_EQ(gpu->count(q, all_pairs), std::vector<uint32_t>(segments.size(), 70000));
    EXPECT_EQ(gpu->any(q, all_pairs), std::vector<uint32_t>(segments.size(), 1));
    // The degenerate triangles meet the segment from r = 0.25; the first of them (index 1) is closest.
    for (const SegTriHit& h : gpu->closest(q, all_pairs)) {
        EXPECT_EQ(h.kind, SegTriKind::degenerate);
        EXPECT_EQ(h.tri, 1u);
        EXPECT_EQ(h.r, 0.25f);
    }

    // Only the last triangle is hit; every other one is degenerate (needing
    // the full test) or away from the segments.
    const Triangle3D away{5, 5, 0, 6, 5, 0, 5, 6, 0};
    const Triangle3D away_degenerate{5, 5, -0.5f, 5, 5, 0.5f, 5, 5, 0};
    for (size_t j = 0; j + 1 < triangles.size(); ++j) {
        triangles[j] = j % 2 == 0 ? away : away_degenerate;
    }
    triangles.back() = crossing;
    all_pairs.precision = Precision::exact; // the boxes settle every degenerate pair on the device
    EXPECT_EQ(gpu->count(q, all_pairs), std::vector<uint32_t>(segments.size(), 1));
    EXPECT_EQ(gpu->any(q, all_pairs), std::vector<uint32_t>(segments.size(), 1));
    for (const SegTriHit& h : gpu->closest(q, all_pairs)) {
        EXPECT_EQ(h.kind, SegTriKind::inside);
        EXPECT_EQ(h.tri, triangles.size() - 1);
    }
    EXPECT_EQ(gpu->hits(q, all_pairs).size(), segments.size());
}

TEST_F(SegTriGpu, EmptyInputs)
{
    auto gpu = make_gpu_segtri(context());
    std::vector<Segment3D> s = {{0, 0, 0, 1, 1, 1}};
    EXPECT_TRUE(gpu->hits({s, {}, false}).empty());
    EXPECT_EQ(gpu->count({s, {}, false}), std::vector<uint32_t>{0});
    EXPECT_EQ(gpu->any({s, {}, false}), std::vector<uint32_t>{0});
    EXPECT_TRUE(gpu->closest({s, {}, false}).empty());
    EXPECT_TRUE(gpu->pairs({{}, {}, false}).empty());
}

} // namespace
} // namespace vkisect::test
