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
#include <chrono>
#include <cstring>

namespace vkisect::test {
namespace {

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
        expect_same_elements<uint32_t>(read<uint32_t>(counts, s.size()), gpu->count(q), "count");
        expect_same_elements<uint32_t>(read<uint32_t>(any, s.size()), gpu->any(q), "any");
        std::vector<SegTriHit> per_segment = read<SegTriHit>(closest, s.size());
        std::erase_if(per_segment, [](const SegTriHit& h) { return !is_hit(h.kind); });
        expect_same_segtri_hits(per_segment, gpu->closest(q), s, t, "closest");
        HitCounter c = read<HitCounter>(counter, 1)[0];
        std::vector<SegTriHit> want = gpu->hits(q);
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
    tools::SegTriScene scene = tools::adversarial_segtri_scene(7, 21);
    const std::vector<Segment3D>& s = scene.segments;
    const std::vector<Triangle3D>& t = scene.triangles;
    ASSERT_GT(t.size(), 512u);
    SegTriQuery q{s, t, false};
    auto gpu = make_gpu_segtri(context());
    std::vector<SegTriHit> want = gpu->hits(q);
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
    expect_same_elements<uint32_t>(read<uint32_t>(counts, s.size()), gpu->count(q), "tiled count");
    std::vector<SegTriHit> per_segment = read<SegTriHit>(closest, s.size());
    std::erase_if(per_segment, [](const SegTriHit& h) { return !is_hit(h.kind); });
    expect_same_segtri_hits(per_segment, gpu->closest(q), s, t, "tiled closest");
    HitCounter c = read<HitCounter>(counter, 1)[0];
    ASSERT_EQ(c.hits, want.size());
    expect_same_segtri_hits(sorted(read<SegTriHit>(hits, c.hits)), want, s, t, "tiled hits");
    // Pairs: blocks of at most 4096 pairs need a binding per row block; one
    // binding must still hold the rows of a tile (limit raised for them).
    QueryOptions pairs_tiling = tiny;
    pairs_tiling.max_binding_bytes = 0;
    run([&](Recorder& r, VkCommandBuffer cb) { r.segtri_pairs(cb, in, span(kinds)); }, pairs_tiling);
    expect_same_elements<SegTriKind>(read<SegTriKind>(kinds, s.size() * t.size()), gpu->pairs(q), "tiled pairs");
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
                                     make_gpu_segtri(context())->pairs({s, t, false}), "3D pairs");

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
        {std::span(s).first(used_segments), std::span(t).first(used_triangles), false});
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
    std::vector<SegTriHit> want3 = make_cpu_segtri()->hits({std::span(s).first(used), t, false});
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
    std::vector<SegTriHit> want = make_cpu_segtri()->hits({s, t, false});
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
        try {
            context().impl().submit_and_wait([&](VkCommandBuffer cb) { recorder.segtri_count(cb, in, counts); });
            ADD_FAILURE() << "accepted; expected: " << text;
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), ErrorCode::invalid_input);
            EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
        }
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

TEST_F(QueryStatsTest, GpuQueriesCountTheirSubmitsAndTimeThemOnTheDevice)
{
    std::vector<Segment2D> a = tools::uniform_segments(3000, 21, 0.35f);
    std::vector<Segment2D> b = tools::uniform_segments(3000, 22, 0.35f);
    Seg2DQuery q = Seg2DQuery::between(a, b);
    QueryStats stats;
    QueryOptions options;
    options.stats = &stats;
    options.max_pairs_per_dispatch = q.pair_count() / 3; // several tiles, one submit each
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
