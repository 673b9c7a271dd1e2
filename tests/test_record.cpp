// The record API: queries recorded into a command buffer on the caller's
// buffers equal the host API (and so the C++ reference), element counts read
// from a buffer, hit output overflow reported by the counter, and every
// invalid argument named; the host API's query stats. Validation on and
// silent.
#include "context_impl.hpp"
#include "gpu_buffer.hpp"
#include "gpu_fixture.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>

namespace vkisect::test {
namespace {

// Recorded all-pairs 3D queries decide in float precision (SegTriBuffers's
// default, the only one they take): the host API's answers to compare with.
const QueryOptions recorded_3d = [] {
    QueryOptions o;
    o.precision = Precision::float32;
    return o;
}();

using detail::GpuBuffer;

class RecordTest : public GpuTest {
protected:
    // A host-visible buffer on the context's device holding `data`.
    template <class T>
    GpuBuffer buffer_of(std::span<const T> data, size_t min_bytes = 0)
    {
        GpuBuffer b(context().impl(), std::max(data.size_bytes(), min_bytes));
        if (!data.empty()) {
            std::memcpy(b.data(), data.data(), data.size_bytes());
        }
        return b;
    }
    GpuBuffer filled(size_t bytes, unsigned char value)
    {
        GpuBuffer b(context().impl(), bytes);
        std::memset(b.data(), value, bytes);
        return b;
    }
    static BufferSpan span(const GpuBuffer& b) { return {b.handle(), 0, b.size()}; }
    static BufferSpan span(const GpuBuffer& b, VkDeviceSize bytes) { return {b.handle(), 0, bytes}; }

    // Records with `record` into the context's command buffer, submits, waits.
    template <class Fn>
    void run(Fn&& record, const QueryOptions& tiling = {})
    {
        Recorder recorder(context(), tiling);
        context().impl().submit_and_wait([&](VkCommandBuffer cb) { record(recorder, cb); });
        recorder.reset();
    }

    template <class T>
    static std::vector<T> read(const GpuBuffer& b, size_t n)
    {
        const T* p = b.as<const T>();
        return std::vector<T>(p, p + n);
    }
};

std::vector<SegTriHit> sorted(std::vector<SegTriHit> h)
{
    std::sort(h.begin(), h.end(), [](const SegTriHit& a, const SegTriHit& b) {
        return a.seg != b.seg ? a.seg < b.seg : a.tri < b.tri;
    });
    return h;
}

TEST_F(RecordTest, SegTriQueriesEqualTheHostApi)
{
    // 40000 triangles: two triangle tiles, so per-A results combine across
    // tiles and the hit scan carries its running total.
    std::vector<Segment3D> s = tools::uniform_segments3d(200, 1, 0.5f);
    std::vector<Triangle3D> t = tools::uniform_triangles(40000, 2, 0.05f);
    for (bool rays : {false, true}) {
        SCOPED_TRACE(rays ? "rays" : "segments");
        SegTriQuery q{s, t, rays};
        auto gpu = make_gpu_segtri(context());
        GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t);
        GpuBuffer counts = filled(s.size() * 4, 0), any = filled(s.size() * 4, 0);
        GpuBuffer closest = filled(s.size() * sizeof(SegTriHit), 0);
        const uint32_t capacity = 20000;
        GpuBuffer hits = filled(capacity * sizeof(SegTriHit), 0), counter = filled(sizeof(HitCounter), 0);
        SegTriBuffers in{span(sb), {uint32_t(s.size()), std::nullopt}, span(tb), {uint32_t(t.size()), std::nullopt}, rays};
        run([&](Recorder& r, VkCommandBuffer cb) {
            r.segtri_count(cb, in, span(counts));
            r.segtri_any(cb, in, span(any));
            r.segtri_closest(cb, in, span(closest));
            r.segtri_hits(cb, in, span(hits), capacity, span(counter));
        });
        expect_same_elements<uint32_t>(read<uint32_t>(counts, s.size()), gpu->count(q, recorded_3d), "count");
        expect_same_elements<uint32_t>(read<uint32_t>(any, s.size()), gpu->any(q, recorded_3d), "any");
        std::vector<SegTriHit> per_segment = read<SegTriHit>(closest, s.size());
        std::erase_if(per_segment, [](const SegTriHit& h) { return !is_hit(h.kind); });
        expect_same_segtri_hits(per_segment, gpu->closest(q, recorded_3d), s, t, "closest");
        HitCounter c = read<HitCounter>(counter, 1)[0];
        std::vector<SegTriHit> want = gpu->hits(q, recorded_3d);
        ASSERT_GT(want.size(), 100u);
        ASSERT_LT(want.size(), capacity);
        EXPECT_EQ(c.hits, want.size());
        EXPECT_EQ(c.vertex_count, want.size());
        EXPECT_EQ(c.instance_count, 1u);
        EXPECT_EQ(c.groups_x, (want.size() + 63) / 64);
        expect_same_segtri_hits(sorted(read<SegTriHit>(hits, c.hits)), want, s, t, "hits");
    }
}

// Tiny limits: many segment tiles and many triangle tiles, so per-A results
// combine across tiles, the hit scan carries its total across A and B tiles,
// and pairs write many blocks of the matrix.
TEST_F(RecordTest, FinelyTiledRecordingEqualsTheHostApi)
{
    QueryOptions tiny;
    tiny.max_pairs_per_dispatch = 4096;
    tiny.max_binding_bytes = 18432; // 288 hits, 512 triangles, 768 segments per binding
    tools::SegTriSet scene = tools::adversarial_segtri_scene(7, 21);
    const std::vector<Segment3D>& s = scene.segments;
    const std::vector<Triangle3D>& t = scene.triangles;
    ASSERT_GT(t.size(), 512u);
    SegTriQuery q{s, t, false};
    auto gpu = make_gpu_segtri(context());
    std::vector<SegTriHit> want = gpu->hits(q, recorded_3d);
    const uint32_t capacity = static_cast<uint32_t>(want.size());
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t);
    GpuBuffer counts = filled(s.size() * 4, 0), closest = filled(s.size() * sizeof(SegTriHit), 0);
    GpuBuffer hits = filled(std::max<size_t>(capacity, 1) * sizeof(SegTriHit), 0), counter = filled(sizeof(HitCounter), 0);
    GpuBuffer kinds = filled(s.size() * t.size() * 4, 0xff);
    SegTriBuffers in{span(sb), {uint32_t(s.size()), std::nullopt}, span(tb), {uint32_t(t.size()), std::nullopt}, false};
    run(
        [&](Recorder& r, VkCommandBuffer cb) {
            r.segtri_count(cb, in, span(counts));
            r.segtri_closest(cb, in, span(closest));
            r.segtri_hits(cb, in, span(hits), capacity, span(counter));
        },
        tiny);
    expect_same_elements<uint32_t>(read<uint32_t>(counts, s.size()), gpu->count(q, recorded_3d), "tiled count");
    std::vector<SegTriHit> per_segment = read<SegTriHit>(closest, s.size());
    std::erase_if(per_segment, [](const SegTriHit& h) { return !is_hit(h.kind); });
    expect_same_segtri_hits(per_segment, gpu->closest(q, recorded_3d), s, t, "tiled closest");
    HitCounter c = read<HitCounter>(counter, 1)[0];
    ASSERT_EQ(c.hits, want.size());
    expect_same_segtri_hits(sorted(read<SegTriHit>(hits, c.hits)), want, s, t, "tiled hits");
    // Pairs: blocks of at most 4096 pairs need a binding per row block; one
    // binding must still hold the rows of a tile (limit raised for them).
    QueryOptions pairs_tiling = tiny;
    pairs_tiling.max_binding_bytes = 0;
    run([&](Recorder& r, VkCommandBuffer cb) { r.segtri_pairs(cb, in, span(kinds)); }, pairs_tiling);
    expect_same_elements<SegTriKind>(read<SegTriKind>(kinds, s.size() * t.size()), gpu->pairs(q, recorded_3d),
                                     "tiled pairs");
}

TEST_F(RecordTest, PairsEqualTheHostApi)
{
    // Two triangle tiles: each writes its own columns of the whole matrix.
    std::vector<Segment3D> s = tools::uniform_segments3d(150, 11, 0.5f);
    std::vector<Triangle3D> t = tools::uniform_triangles(40000, 12, 0.05f);
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t);
    GpuBuffer kinds = filled(s.size() * t.size() * 4, 0xff);
    SegTriBuffers in{span(sb), {uint32_t(s.size()), std::nullopt}, span(tb), {uint32_t(t.size()), std::nullopt}, false};
    run([&](Recorder& r, VkCommandBuffer cb) { r.segtri_pairs(cb, in, span(kinds)); });
    expect_same_elements<SegTriKind>(read<SegTriKind>(kinds, s.size() * t.size()),
                                     make_gpu_segtri(context())->pairs({s, t, false}, recorded_3d), "3D pairs");

    std::vector<Segment2D> a = tools::uniform_segments(300, 13, 0.3f), b = tools::uniform_segments(500, 14, 0.3f);
    GpuBuffer ab = buffer_of<Segment2D>(a), bb = buffer_of<Segment2D>(b);
    GpuBuffer kinds2 = filled(a.size() * b.size() * 4, 0xff);
    Seg2DBuffers in2{span(ab), {uint32_t(a.size()), std::nullopt}, span(bb), {uint32_t(b.size()), std::nullopt}, false, false};
    run([&](Recorder& r, VkCommandBuffer cb) { r.seg2d_pairs(cb, in2, span(kinds2)); });
    expect_same_elements<Kind2D>(read<Kind2D>(kinds2, a.size() * b.size()),
                                 make_gpu_seg2d(context())->pairs(Seg2DQuery::between(a, b)), "2D pairs");
}

TEST_F(RecordTest, Seg2DCountAndHitsEqualTheHostApi)
{
    std::vector<Segment2D> a = tools::clustered_segments(1500, 3);
    Seg2DQuery q = Seg2DQuery::within(a);
    auto gpu = make_gpu_seg2d(context());
    std::vector<Hit2D> want = gpu->hits(q);
    GpuBuffer ab = buffer_of<Segment2D>(a);
    GpuBuffer counts = filled(a.size() * 4, 0);
    const uint32_t capacity = static_cast<uint32_t>(want.size() + 10);
    GpuBuffer hits = filled(capacity * sizeof(Hit2D), 0), counter = filled(sizeof(HitCounter), 0);
    Seg2DBuffers in{span(ab), {uint32_t(a.size()), std::nullopt}, {}, {}, true, false};
    run([&](Recorder& r, VkCommandBuffer cb) {
        r.seg2d_count(cb, in, span(counts));
        r.seg2d_hits(cb, in, span(hits), capacity, span(counter));
    });
    expect_same_elements<uint32_t>(read<uint32_t>(counts, a.size()), gpu->count(q), "2D count");
    HitCounter c = read<HitCounter>(counter, 1)[0];
    ASSERT_EQ(c.hits, want.size());
    std::vector<Hit2D> got = read<Hit2D>(hits, c.hits);
    std::sort(got.begin(), got.end(), [](const Hit2D& x, const Hit2D& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
    expect_same_hits(got, want, a, "2D hits");
}

// Recorded 2D closest (all pairs, tiled finely so that B tiles accumulate)
// against the host API's broad phase: A x B rays, and a self query (every
// j != i). Records of A elements without a hit have kind disjoint.
TEST_F(RecordTest, Seg2DClosestEqualsTheHostApi)
{
    auto gpu = make_gpu_seg2d(context());
    QueryOptions tiling;
    tiling.max_pairs_per_dispatch = 4096;
    std::vector<Segment2D> rays = tools::uniform_rays(300, 5);
    std::vector<Segment2D> walls = tools::fixed_length_segments(1200, 6);
    std::vector<Segment2D> cluster = tools::clustered_segments(500, 7);
    struct Case {
        const char* name;
        Seg2DQuery q;
        Seg2DBuffers in;
    };
    GpuBuffer rb = buffer_of<Segment2D>(rays), wb = buffer_of<Segment2D>(walls), cb_ = buffer_of<Segment2D>(cluster);
    std::vector<Case> cases;
    cases.push_back({"rays x walls", Seg2DQuery::between(rays, walls, true),
                     Seg2DBuffers{span(rb), {uint32_t(rays.size()), std::nullopt}, span(wb),
                                  {uint32_t(walls.size()), std::nullopt}, false, true}});
    cases.push_back({"clustered, self", Seg2DQuery::within(cluster),
                     Seg2DBuffers{span(cb_), {uint32_t(cluster.size()), std::nullopt}, {}, {}, true, false}});
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        QueryOptions bvh;
        bvh.accel = Accel::bvh;
        std::vector<Hit2D> want = gpu->closest(c.q, bvh);
        ASSERT_FALSE(want.empty());
        GpuBuffer out = filled(c.q.a.size() * sizeof(Hit2D), 0xff);
        run([&](Recorder& r, VkCommandBuffer cb) { r.seg2d_closest(cb, c.in, span(out)); }, tiling);
        std::vector<Hit2D> got = read<Hit2D>(out, c.q.a.size());
        EXPECT_EQ(std::count_if(got.begin(), got.end(), [](const Hit2D& h) { return h.kind == Kind2D::disjoint; }),
                  std::ptrdiff_t(c.q.a.size() - want.size()));
        std::erase_if(got, [](const Hit2D& h) { return !is_hit(h.kind); });
        expect_identical<Hit2D>(got, want, c.name);
    }
}

TEST_F(RecordTest, ElementCountsComeFromABufferAtExecution)
{
    std::vector<Segment3D> s = tools::uniform_segments3d(300, 4, 0.5f);
    std::vector<Triangle3D> t = tools::uniform_triangles(500, 5, 0.1f);
    const uint32_t used_segments = 170, used_triangles = 333;
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t);
    GpuBuffer ns = filled(4, 0), nt = filled(4, 0);
    GpuBuffer counts = filled(s.size() * 4, 0xff);
    SegTriBuffers in{span(sb), {uint32_t(s.size()), span(ns)}, span(tb), {uint32_t(t.size()), span(nt)}, false};
    Recorder recorder(context());
    context().impl().submit_and_wait([&](VkCommandBuffer cb) { recorder.segtri_count(cb, in, span(counts)); });
    // Written after recording, before execution: what an engine pass would do on the device.
    *ns.as<uint32_t>() = used_segments;
    *nt.as<uint32_t>() = used_triangles;
    std::fill_n(counts.as<uint32_t>(), s.size(), 0xffffffffu);
    // (Recorded commands are re-run by recording again: the command buffer is one-time submit.)
    context().impl().submit_and_wait([&](VkCommandBuffer cb) { recorder.segtri_count(cb, in, span(counts)); });
    recorder.reset();
    std::vector<uint32_t> got = read<uint32_t>(counts, s.size());
    std::vector<uint32_t> want = make_cpu_segtri()->count(
        {std::span(s).first(used_segments), std::span(t).first(used_triangles), false}, recorded_3d);
    expect_same_elements<uint32_t>(std::span(got).first(used_segments), want, "counted part");
    for (size_t i = used_segments; i < s.size(); ++i) {
        EXPECT_EQ(got[i], 0xffffffffu) << "segment " << i << " past the count was written";
    }
    EXPECT_GT(std::count_if(want.begin(), want.end(), [](uint32_t n) { return n > 0; }), 10);
}

// Hits with the A count read from a buffer, smaller than the recorded
// maximum, and tiles of 64 A elements: the tiles past the count have no A
// element, and their finish pass must leave the earlier tiles' records alone.
TEST_F(RecordTest, HitsOfTilesPastACountFromABufferLeaveEarlierRecordsAlone)
{
    QueryOptions tiling;
    tiling.max_pairs_per_dispatch = 64 * 64; // 64 A x 64 B per tile
    const uint32_t used = 100;

    std::vector<Segment3D> s = tools::uniform_segments3d(300, 8, 0.5f);
    std::vector<Triangle3D> t = tools::uniform_triangles(200, 9, 0.3f);
    std::vector<SegTriHit> want3 = make_cpu_segtri()->hits({std::span(s).first(used), t, false}, recorded_3d);
    ASSERT_GT(want3.size(), 20u);
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t), ns = filled(4, 0);
    *ns.as<uint32_t>() = used;
    const uint32_t capacity3 = static_cast<uint32_t>(want3.size() + 10);
    GpuBuffer hits3 = filled(capacity3 * sizeof(SegTriHit), 0), counter3 = filled(sizeof(HitCounter), 0);
    SegTriBuffers in3{span(sb), {uint32_t(s.size()), span(ns)}, span(tb), {uint32_t(t.size()), std::nullopt}, false};

    std::vector<Segment2D> a = tools::uniform_segments(300, 10, 0.35f);
    std::vector<Segment2D> b = tools::uniform_segments(200, 11, 0.35f);
    std::vector<Hit2D> want2 = make_cpu_seg2d()->hits(Seg2DQuery::between(std::span(a).first(used), b));
    ASSERT_GT(want2.size(), 20u);
    GpuBuffer ab = buffer_of<Segment2D>(a), bb = buffer_of<Segment2D>(b), na = filled(4, 0);
    *na.as<uint32_t>() = used;
    const uint32_t capacity2 = static_cast<uint32_t>(want2.size() + 10);
    GpuBuffer hits2 = filled(capacity2 * sizeof(Hit2D), 0), counter2 = filled(sizeof(HitCounter), 0);
    Seg2DBuffers in2{span(ab), {uint32_t(a.size()), span(na)}, span(bb), {uint32_t(b.size()), std::nullopt}, false, false};

    Recorder recorder(context(), tiling);
    context().impl().submit_and_wait([&](VkCommandBuffer cb) {
        recorder.segtri_hits(cb, in3, span(hits3), capacity3, span(counter3));
        recorder.seg2d_hits(cb, in2, span(hits2), capacity2, span(counter2));
    });
    recorder.reset();

    ASSERT_EQ(read<HitCounter>(counter3, 1)[0].hits, want3.size());
    std::vector<SegTriHit> got3 = read<SegTriHit>(hits3, want3.size());
    std::sort(got3.begin(), got3.end(),
              [](const SegTriHit& x, const SegTriHit& y) { return x.seg != y.seg ? x.seg < y.seg : x.tri < y.tri; });
    expect_same_segtri_hits(got3, want3, s, t, "3D hits");
    ASSERT_EQ(read<HitCounter>(counter2, 1)[0].hits, want2.size());
    std::vector<Hit2D> got2 = read<Hit2D>(hits2, want2.size());
    std::sort(got2.begin(), got2.end(), [](const Hit2D& x, const Hit2D& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
    expect_same_hits(got2, want2, a, "2D hits");
}

TEST_F(RecordTest, HitOverflowIsCountedNotWrittenPastTheCapacity)
{
    std::vector<Segment3D> s = tools::uniform_segments3d(400, 6, 0.5f);
    std::vector<Triangle3D> t = tools::uniform_triangles(800, 7, 0.1f);
    std::vector<SegTriHit> want = make_cpu_segtri()->hits({s, t, false}, recorded_3d);
    const uint32_t capacity = 100;
    ASSERT_GT(want.size(), capacity + 50u);
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t);
    GpuBuffer hits = filled((capacity + 8) * sizeof(SegTriHit), 0xab), counter = filled(sizeof(HitCounter), 0);
    SegTriBuffers in{span(sb), {uint32_t(s.size()), std::nullopt}, span(tb), {uint32_t(t.size()), std::nullopt}, false};
    run([&](Recorder& r, VkCommandBuffer cb) {
        r.segtri_hits(cb, in, span(hits, capacity * sizeof(SegTriHit)), capacity, span(counter));
    });
    HitCounter c = read<HitCounter>(counter, 1)[0];
    EXPECT_EQ(c.hits, want.size());
    EXPECT_EQ(c.vertex_count, capacity);
    EXPECT_EQ(c.groups_x, (capacity + 63) / 64);
    // The stored ones are the first hits in tile order: here one tile, so the first by (seg, tri).
    expect_same_segtri_hits(read<SegTriHit>(hits, capacity), std::span(want).first(capacity), s, t, "stored hits");
    const unsigned char* past = hits.as<const unsigned char>() + capacity * sizeof(SegTriHit);
    EXPECT_TRUE(std::all_of(past, past + 8 * sizeof(SegTriHit), [](unsigned char b) { return b == 0xab; }))
        << "a hit was written past the capacity";
}

TEST_F(RecordTest, EmptyInputsGiveEmptyResults)
{
    std::vector<Segment3D> s = tools::uniform_segments3d(100, 15);
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = filled(64, 0);
    GpuBuffer counts = filled(s.size() * 4, 0xff), closest = filled(s.size() * sizeof(SegTriHit), 0xff);
    GpuBuffer hits = filled(sizeof(SegTriHit), 0), counter = filled(sizeof(HitCounter), 0xff);
    // No triangle: every segment counts 0 and has no closest hit; the counter says 0.
    SegTriBuffers in{span(sb), {uint32_t(s.size()), std::nullopt}, span(tb), {0, std::nullopt}, false};
    run([&](Recorder& r, VkCommandBuffer cb) {
        r.segtri_count(cb, in, span(counts));
        r.segtri_closest(cb, in, span(closest));
        r.segtri_hits(cb, in, span(hits), 1, span(counter));
    });
    std::vector<uint32_t> c = read<uint32_t>(counts, s.size());
    EXPECT_TRUE(std::all_of(c.begin(), c.end(), [](uint32_t n) { return n == 0; }));
    std::vector<SegTriHit> best = read<SegTriHit>(closest, s.size());
    EXPECT_TRUE(std::none_of(best.begin(), best.end(), [](const SegTriHit& h) { return is_hit(h.kind); }));
    HitCounter hc = read<HitCounter>(counter, 1)[0];
    EXPECT_EQ(hc.hits, 0u);
    EXPECT_EQ(hc.vertex_count, 0u);
    EXPECT_EQ(hc.groups_x, 0u);
}

TEST_F(RecordTest, InvalidArgumentsAreNamed)
{
    std::vector<Segment3D> s = tools::uniform_segments3d(64, 8);
    std::vector<Triangle3D> t = tools::uniform_triangles(64, 9);
    GpuBuffer sb = buffer_of<Segment3D>(s), tb = buffer_of<Triangle3D>(t), out = filled(64 * 4, 0);
    Recorder recorder(context());
    auto expect_error = [&](SegTriBuffers in, BufferSpan counts, const std::string& text) {
        expect_invalid_input(
            [&] { context().impl().submit_and_wait([&](VkCommandBuffer cb) { recorder.segtri_count(cb, in, counts); }); },
            text);
    };
    SegTriBuffers good{span(sb), {64, std::nullopt}, span(tb), {64, std::nullopt}, false};
    SegTriBuffers null_segments = good;
    null_segments.segments.buffer = VK_NULL_HANDLE;
    expect_error(null_segments, span(out), "Recorder::segtri_count: segments.buffer is VK_NULL_HANDLE");
    SegTriBuffers short_triangles = good;
    short_triangles.triangles.range = 100;
    expect_error(short_triangles, span(out), "triangles.range is 100 bytes; 2304 are needed");
    expect_error(good, BufferSpan{out.handle(), 4, 64 * 4}, "output.offset 4 is not a multiple of minStorageBufferOffsetAlignment");
    expect_error(good, span(out, 10), "output.range is 10 bytes; 256 are needed");
    recorder.reset();
}

// QueryStats of the host API: submits and dispatches counted, device time
// from the timestamps of each submit (lavapipe has them), reset by every
// query that gets it; the CPU backends report no device work.
using QueryStatsTest = GpuTest;

// An indexed mesh from triangles whose shared vertices are equal bit for bit
// (the UV sphere's): each distinct position once, at a 16-byte stride (an
// engine's position plus one more attribute).
struct IndexedSphere {
    std::vector<float> vertices; // x, y, z, w per vertex
    std::vector<uint32_t> indices;
    uint32_t vertex_count() const { return static_cast<uint32_t>(vertices.size() / 4); }
};

IndexedSphere indexed(const std::vector<Triangle3D>& triangles)
{
    IndexedSphere m;
    std::map<std::array<float, 3>, uint32_t> ids;
    for (const Triangle3D& t : triangles) {
        const float* f = &t.x0;
        for (int k = 0; k < 3; ++k) {
            std::array<float, 3> p{f[3 * k], f[3 * k + 1], f[3 * k + 2]};
            auto [it, added] = ids.emplace(p, static_cast<uint32_t>(ids.size()));
            if (added) {
                m.vertices.insert(m.vertices.end(), {p[0], p[1], p[2], 1.0f});
            }
            m.indices.push_back(it->second);
        }
    }
    return m;
}

std::vector<Triangle3D> triangles_of(const IndexedSphere& m)
{
    std::vector<Triangle3D> out;
    for (size_t k = 0; k < m.indices.size(); k += 3) {
        const float* a = &m.vertices[4 * m.indices[k]];
        const float* b = &m.vertices[4 * m.indices[k + 1]];
        const float* c = &m.vertices[4 * m.indices[k + 2]];
        out.push_back({a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]});
    }
    return out;
}

// Each vertex moved by a smooth function of its position (shared vertices stay shared).
void move_vertices(IndexedSphere& m, float phase)
{
    for (size_t v = 0; v < m.vertices.size(); v += 4) {
        tools::move_smoothly(m.vertices[v], m.vertices[v + 1], m.vertices[v + 2], phase);
    }
}

// An engine's loop: a scene from its indexed mesh; each frame it moves the
// vertices in its own buffer and records a refit (or, for a scene made for
// recording, a whole build on the device) and the queries; then the
// scene's host queries and the recorded ones equal all pairs on the moved
// mesh, and the recorded ones stop at the count in the engine's buffer.
TEST_F(RecordTest, SceneBuiltOrRefitFromTheEngineMeshAndRecordedQueriesEqualAllPairs)
{
    // Both builds, refit after each move (the device's tree is not in
    // depth-first order, which the refit's levels must not assume); and a
    // scene built by recording, rebuilt by recording each frame.
    enum class Variant { host_build, device_build, recorded_build };
    for (Variant variant : {Variant::host_build, Variant::device_build, Variant::recorded_build}) {
        SCOPED_TRACE(int(variant));
        const BvhBuilder builder = variant == Variant::host_build ? BvhBuilder::host_sah : BvhBuilder::device_lbvh;
        IndexedSphere mesh = indexed(tools::uv_sphere(40, 20, 0.5f, 0.5f, 0.5f, 0.35f));
        ASSERT_LT(mesh.vertex_count(), mesh.indices.size() / 3); // shared vertices
        std::unique_ptr<SegTriScene> scene =
            variant == Variant::recorded_build
                ? make_gpu_scene_for_recording(context(), static_cast<uint32_t>(mesh.indices.size() / 3))
                : make_gpu_scene(context(), IndexedMesh{mesh.vertices, 16, mesh.indices}, builder);
        if (variant == Variant::recorded_build) {
            // Not built yet: empty.
            EXPECT_EQ(scene->count({tools::sphere_workload_segments(50, 90, 0.5f), false}),
                      std::vector<uint32_t>(50, 0));
        }
        auto gpu = make_gpu_segtri(context());
        QueryOptions all_pairs;
        all_pairs.accel = Accel::all_pairs;
        const std::vector<Segment3D> s = tools::sphere_workload_segments(700, 91, 0.5f);
        const uint32_t counted = 650; // the engine's count of segments this frame
        GpuBuffer vertices = buffer_of<float>(mesh.vertices);
        GpuBuffer indices = buffer_of<uint32_t>(mesh.indices);
        GpuBuffer segments = buffer_of<Segment3D>(s);
        GpuBuffer count = buffer_of<uint32_t>(std::vector<uint32_t>{counted});
        for (float phase : {0.0f, 0.7f, 2.0f}) {
            SCOPED_TRACE(phase);
            if (phase != 0.0f) {
                move_vertices(mesh, phase);
                std::memcpy(vertices.data(), mesh.vertices.data(), mesh.vertices.size() * sizeof(float));
            }
            const std::vector<Triangle3D> t = triangles_of(mesh);
            GpuBuffer closest = filled(s.size() * sizeof(SegTriHit), 0xab);
            GpuBuffer counts = filled(s.size() * sizeof(uint32_t), 0xab);
            GpuBuffer any = filled(s.size() * sizeof(uint32_t), 0xab);
            run([&](Recorder& r, VkCommandBuffer cb) {
                const IndexedMeshBuffers engine_mesh{span(vertices), mesh.vertex_count(), 16, span(indices)};
                if (variant == Variant::recorded_build) {
                    r.scene_build(cb, *scene, engine_mesh);
                } else if (phase != 0.0f) {
                    r.scene_refit(cb, *scene, engine_mesh);
                }
                SceneBuffers in{span(segments), {static_cast<uint32_t>(s.size()), span(count)}, false};
                r.scene_closest(cb, *scene, in, span(closest));
                r.scene_count(cb, *scene, in, span(counts));
                r.scene_any(cb, *scene, in, span(any));
            });
            SegTriQuery q{s, t, false};
            expect_identical<SegTriHit>(scene->hits({s, false}), gpu->hits(q, all_pairs), "hits after refit");
            std::vector<uint32_t> want_counts = gpu->count(q, all_pairs);
            std::vector<uint32_t> want_any = gpu->any(q, all_pairs);
            EXPECT_EQ(scene->count({s, false}), want_counts);
            std::vector<uint32_t> got_counts = read<uint32_t>(counts, s.size());
            std::vector<uint32_t> got_any = read<uint32_t>(any, s.size());
            const std::vector<SegTriHit> got_closest = read<SegTriHit>(closest, s.size());
            std::vector<SegTriHit> want_closest(s.size());
            for (const SegTriHit& h : gpu->closest(q, all_pairs)) {
                want_closest[h.seg] = h;
            }
            for (size_t i = 0; i < s.size(); ++i) {
                if (i < counted) {
                    EXPECT_EQ(got_counts[i], want_counts[i]) << i;
                    EXPECT_EQ(got_any[i], want_any[i]) << i;
                    if (is_hit(got_closest[i].kind) || is_hit(want_closest[i].kind)) {
                        EXPECT_EQ(std::memcmp(&got_closest[i], &want_closest[i], sizeof(SegTriHit)), 0)
                            << i << ": " << describe(got_closest[i]) << " want " << describe(want_closest[i]);
                    } else {
                        EXPECT_EQ(got_closest[i].kind, SegTriKind::disjoint) << i;
                    }
                } else {
                    EXPECT_EQ(got_counts[i], 0xabababab) << i << ": past the count, left as it was";
                    EXPECT_EQ(got_closest[i].seg, 0xabababab) << i;
                }
            }
            EXPECT_GT(std::count_if(want_counts.begin(), want_counts.end(), [](uint32_t n) { return n > 0; }), 100);
        }
    }
}

// Recorded scene hits against the host API's, for both builds: the count
// from the engine's buffer (650 of 700 segments), room for every hit, room
// for fewer (counted, not stored past the capacity); and with traversals cut
// short after one node step, the counter marks the query unfinished.
TEST_F(RecordTest, SceneHitsEqualTheHostApi)
{
    const std::vector<Triangle3D> sphere = tools::uv_sphere(40, 20, 0.5f, 0.5f, 0.5f, 0.35f);
    const std::vector<Segment3D> s = tools::sphere_workload_segments(700, 93, 0.5f);
    const uint32_t counted = 650;
    GpuBuffer segments = buffer_of<Segment3D>(s);
    GpuBuffer count = buffer_of<uint32_t>(std::vector<uint32_t>{counted});
    const std::vector<Segment3D> first(s.begin(), s.begin() + counted);
    for (BvhBuilder builder : {BvhBuilder::host_sah, BvhBuilder::device_lbvh}) {
        SCOPED_TRACE(int(builder));
        auto scene = make_gpu_scene(context(), sphere, builder);
        const std::vector<SegTriHit> want = scene->hits({first, false});
        ASSERT_GT(want.size(), 150u);
        SceneBuffers in{span(segments), {static_cast<uint32_t>(s.size()), span(count)}, false};
        for (uint32_t capacity : {static_cast<uint32_t>(want.size()), 100u}) {
            SCOPED_TRACE(capacity);
            GpuBuffer hits = filled(uint64_t(capacity) * sizeof(SegTriHit), 0xab);
            GpuBuffer counter = filled(sizeof(HitCounter), 0xab);
            run([&](Recorder& r, VkCommandBuffer cb) { r.scene_hits(cb, *scene, in, span(hits), capacity, span(counter)); });
            const HitCounter c = read<HitCounter>(counter, 1)[0];
            EXPECT_EQ(c.hits, want.size());
            EXPECT_EQ(c.vertex_count, std::min<uint32_t>(capacity, c.hits));
            std::vector<SegTriHit> got = sorted(read<SegTriHit>(hits, c.vertex_count));
            if (capacity >= want.size()) {
                expect_identical<SegTriHit>(got, want, "recorded scene hits");
            } else {
                for (const SegTriHit& h : got) { // each stored record is one of the query's
                    EXPECT_TRUE(std::any_of(want.begin(), want.end(), [&](const SegTriHit& w) {
                        return std::memcmp(&w, &h, sizeof h) == 0;
                    })) << describe(h);
                }
            }
        }
        // Recorded scene hits of capacity want.size() with `options`: the
        // counter and the records it says are stored.
        auto recorded = [&](const QueryOptions& options) {
            GpuBuffer hits = filled(want.size() * sizeof(SegTriHit), 0);
            GpuBuffer counter = filled(sizeof(HitCounter), 0);
            run([&](Recorder& r, VkCommandBuffer cb) {
                r.scene_hits(cb, *scene, in, span(hits), static_cast<uint32_t>(want.size()), span(counter));
            }, options);
            const HitCounter c = read<HitCounter>(counter, 1)[0];
            return std::make_pair(c, read<SegTriHit>(hits, std::min<uint64_t>(c.vertex_count, want.size())));
        };
        QueryOptions cut;
        cut.max_traversal_steps = 1;
        EXPECT_EQ(recorded(cut).first.hits, scene_unfinished);
        // The scene read through the kernels' storage twins, as past the
        // device's maxTexelBufferElements (lowered to one texel).
        QueryOptions storage;
        storage.max_texel_buffer_elements = 1;
        const auto [stored, got] = recorded(storage);
        EXPECT_EQ(stored.hits, want.size());
        expect_identical<SegTriHit>(sorted(got), want, "recorded scene hits, storage reads");
    }
}

TEST_F(RecordTest, SceneArgumentsAreChecked)
{
    std::vector<Triangle3D> t = tools::lattice_cube(2);
    auto cpu_scene = make_cpu_scene(t);
    auto scene = make_gpu_scene(context(), t);
    GpuBuffer vertices = filled(4096, 0);
    GpuBuffer indices = filled(t.size() * 12, 0);
    GpuBuffer out = filled(4096, 0);
    std::vector<Segment3D> s(10, Segment3D{0, 0, 0, 1, 1, 1});
    GpuBuffer segments = buffer_of<Segment3D>(s);
    Recorder r(context());
    VkCommandBuffer cb = VK_NULL_HANDLE; // refused before anything is recorded
    SceneBuffers in{span(segments), {10, std::nullopt}, false};
    expect_invalid_input([&] { r.scene_count(cb, *cpu_scene, in, span(out)); }, "Recorder::scene_count: the scene is not a GPU scene");
    expect_invalid_input([&] { r.scene_refit(cb, *scene, {span(vertices), 100, 8, span(indices)}); },
                 "vertex_stride is 8 bytes");
    expect_invalid_input([&] { r.scene_refit(cb, *scene, {span(vertices), 100, 12, span(indices, 12)}); },
                 "Recorder::scene_refit: indices.range is 12 bytes; " + std::to_string(t.size() * 12) + " are needed");
    expect_invalid_input([&] { r.scene_refit(cb, *scene, {span(vertices), 1000, 12, span(indices)}); },
                 "vertices.range is 4096 bytes; 12000 are needed");
    expect_invalid_input([&] { r.scene_closest(cb, *scene, in, span(out, 64)); }, "output.range is 64 bytes; 640 are needed");
    std::vector<float> v = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    std::vector<uint32_t> bad = {0, 1, 3};
    expect_invalid_input([&] { make_gpu_scene(context(), IndexedMesh{v, 12, bad}); }, "indices[2] is 3, past the 3 vertices");
    std::vector<uint32_t> two = {0, 1};
    expect_invalid_input([&] { make_cpu_scene(IndexedMesh{v, 12, two}); }, "2 indices are not a whole number of triangles");
    // Recorded builds take only scenes made for them, and such scenes no refit.
    auto recorded = make_gpu_scene_for_recording(context(), static_cast<uint32_t>(t.size()));
    expect_invalid_input([&] { r.scene_build(cb, *scene, {span(vertices), 100, 12, span(indices)}); },
                         "Recorder::scene_build: the scene was not made by make_gpu_scene_for_recording");
    expect_invalid_input([&] { r.scene_refit(cb, *recorded, {span(vertices), 100, 12, span(indices)}); },
                         "record scene_build again");
    expect_invalid_input([&] { r.scene_build(cb, *recorded, {span(vertices), 100, 12, span(indices, 12)}); },
                         "Recorder::scene_build: indices.range is 12 bytes");
}

TEST_F(QueryStatsTest, GpuQueriesCountTheirSubmitsAndTimeThemOnTheDevice)
{
    std::vector<Segment2D> a = tools::uniform_segments(3000, 21, 0.35f);
    std::vector<Segment2D> b = tools::uniform_segments(3000, 22, 0.35f);
    Seg2DQuery q = Seg2DQuery::between(a, b);
    QueryStats stats;
    QueryOptions options;
    options.stats = &stats;
    options.max_pairs_per_dispatch = q.pair_count() / 3; // several tiles, one submit each
    options.accel = Accel::all_pairs;
    auto gpu = make_gpu_seg2d(context());

    auto t0 = std::chrono::steady_clock::now();
    std::vector<uint32_t> counts = gpu->count(q, options);
    double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(counts, make_cpu_seg2d()->count(q));
    EXPECT_GE(stats.submits, 3u);
    EXPECT_EQ(stats.dispatches, stats.submits); // count: one dispatch a tile
    EXPECT_TRUE(stats.device_timed);
    EXPECT_GT(stats.device_seconds, 0.0);
    EXPECT_LT(stats.device_seconds, wall);

    // A second query starts from zero; hits submit per tile a count, then a
    // fill and a finish (one submit, two dispatches).
    const QueryStats count_stats = stats;
    gpu->hits(q, options);
    EXPECT_GE(stats.submits, 2 * count_stats.submits);
    EXPECT_EQ(2 * stats.dispatches, 3 * stats.submits);
    gpu->count(q, options);
    EXPECT_EQ(stats.submits, count_stats.submits);
    EXPECT_EQ(stats.build_seconds, 0.0); // all pairs: no broad phase built

    // The broad phase reports its build, and runs each chunk of A in one
    // submit of one dispatch.
    QueryOptions broad_phase = options;
    broad_phase.accel = Accel::bvh;
    EXPECT_EQ(gpu->count(q, broad_phase), counts);
    EXPECT_GT(stats.build_seconds, 0.0);
    EXPECT_EQ(stats.dispatches, stats.submits);
    EXPECT_GE(stats.submits, 1u);

    std::vector<Segment3D> segments = tools::uniform_segments3d(500, 23);
    std::vector<Triangle3D> triangles = tools::uniform_triangles(500, 24);
    make_gpu_segtri(context())->closest({segments, triangles, false}, options);
    EXPECT_GE(stats.submits, 1u);
    EXPECT_GE(stats.dispatches, 1u);
    EXPECT_TRUE(stats.device_timed);
    EXPECT_GT(stats.device_seconds, 0.0);
}

TEST_F(QueryStatsTest, CpuQueriesReportNoDeviceWork)
{
    std::vector<Segment2D> a = tools::uniform_segments(200, 25);
    QueryStats stats{7, 7, true, 1.0}; // left over from an earlier query
    QueryOptions options;
    options.stats = &stats;
    make_cpu_seg2d()->count(Seg2DQuery::within(a), options);
    EXPECT_EQ(stats.submits, 0u);
    EXPECT_EQ(stats.dispatches, 0u);
    EXPECT_FALSE(stats.device_timed);
    EXPECT_EQ(stats.device_seconds, 0.0);

    std::vector<Segment3D> segments = tools::uniform_segments3d(100, 26);
    std::vector<Triangle3D> triangles = tools::uniform_triangles(100, 27);
    stats = QueryStats{7, 7, true, 1.0};
    make_cpu_segtri()->any({segments, triangles, false}, options);
    EXPECT_FALSE(stats.device_timed);
    EXPECT_EQ(stats.submits, 0u);
}

} // namespace
} // namespace vkisect::test
