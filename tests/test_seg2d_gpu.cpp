// GPU (on lavapipe in CI) against the C++ reference, element by element:
// the same pairs with the same kinds, parameters within test_support.hpp's
// ULP bound; and against the exact integer oracle on the adversarial set.
#include "context_impl.hpp"
#include "gpu_fixture.hpp"
#include "integer_oracle.hpp"
#include "scenes.hpp"
#include "seg2d_sets.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <numeric>

namespace vkisect::test {
namespace {

// This suite checks the all-pairs kernels (the broad phase has
// test_seg2d_broad_phase.cpp): every query here asks for all pairs.
QueryOptions all_pairs(QueryOptions options = {})
{
    options.accel = Accel::all_pairs;
    return options;
}

void expect_gpu_equals_cpu(Context& context, const Set& set, const QueryOptions& given)
{
    const QueryOptions options = all_pairs(given);
    auto gpu = make_gpu_seg2d(context);
    auto cpu = make_cpu_seg2d();
    Seg2DQuery q = query_of(set);
    std::vector<Kind2D> gpu_kinds = gpu->pairs(q, options);
    std::vector<Kind2D> cpu_kinds = cpu->pairs(q);
    expect_same_elements<Kind2D>(gpu_kinds, cpu_kinds, set.name);
    std::vector<Hit2D> gpu_hits = gpu->hits(q, options);
    std::vector<Hit2D> cpu_hits = cpu->hits(q);
    expect_same_hits(gpu_hits, cpu_hits, set.a, set.name);
    expect_same_elements<uint32_t>(gpu->count(q, options), cpu->count(q), set.name);
    expect_same_hits(gpu->closest(q, options), cpu->closest(q), set.a, set.name);
    EXPECT_FALSE(cpu_hits.empty()) << set.name << ": a set without hits tests little";
}

class Seg2DGpu : public GpuTest {};

TEST_F(Seg2DGpu, EqualsCpuOnEverySet)
{
    for (const Set& set : float_and_integer_sets()) {
        SCOPED_TRACE(set.name);
        expect_gpu_equals_cpu(context(), set, {});
    }
}

// Tiny limits force many A tiles, many B tiles, and hit output split into
// several fill dispatches, on inputs small enough to check completely.
TEST_F(Seg2DGpu, EqualsCpuWhenTiledFinely)
{
    QueryOptions tiny;
    tiny.max_pairs_per_dispatch = 4096;
    tiny.max_binding_bytes = 16384; // 372 hits or 1024 segments per binding
    std::vector<Set> sets;
    sets.push_back({"clustered, tiled", tools::clustered_segments(1000, 31), {}, false});
    sets.push_back({"integer A x B, tiled", tools::adversarial_integer_segments(700, 32),
                    tools::adversarial_integer_segments(1300, 33), false});
    sets.push_back({"rays, tiled", tools::uniform_segments(300, 34), tools::uniform_segments(2100, 35), true});
    for (const Set& set : sets) {
        SCOPED_TRACE(set.name);
        expect_gpu_equals_cpu(context(), set, tiny);
    }
}

// A backend keeps its hits buffer for the next query: later queries with
// fewer hits, with a smaller binding limit, and with more hits again must
// each return exactly their own records, none left over from earlier ones.
TEST_F(Seg2DGpu, HitsBufferKeptAcrossQueriesHoldsOnlyEachQuerysRecords)
{
    auto gpu = make_gpu_seg2d(context());
    auto cpu = make_cpu_seg2d();
    const std::vector<Segment2D> large = tools::uniform_segments(2500, 71);
    const std::vector<Segment2D> small = tools::uniform_segments(300, 72);
    const std::vector<Segment2D> larger = tools::uniform_segments(3500, 73);
    QueryOptions tiny;
    tiny.max_binding_bytes = 16384;
    struct Step {
        const char* name;
        const std::vector<Segment2D>* a;
        QueryOptions options;
    };
    for (const Step& step : {Step{"large", &large, {}}, Step{"small", &small, {}}, Step{"large, small bindings", &large, tiny},
                             Step{"larger", &larger, {}}}) {
        SCOPED_TRACE(step.name);
        const Seg2DQuery q = Seg2DQuery::within(*step.a);
        const std::vector<Hit2D> want = cpu->hits(q);
        ASSERT_FALSE(want.empty());
        expect_same_hits(gpu->hits(q, all_pairs(step.options)), want, *step.a, step.name);
    }
}

// Several A tiles (of 64) and B tiles (of 1472) with B spread over two
// workgroup rows in each: the count kernel's rows add into per-A results
// at a tile's offset, and the hits query's scratch counts, reused from
// tile to tile, must be zeroed before each tile's rows add into them.
TEST_F(Seg2DGpu, EqualsCpuWithBSpreadOverRowsInEveryTile)
{
    QueryOptions rows;
    rows.max_binding_bytes = 65536;             // B tiles of 1472 (65536 / 44-byte records, aligned)
    rows.max_pairs_per_dispatch = 64 * 1472;    // A tiles of 64
    expect_gpu_equals_cpu(context(), {"few A x many B, tiled", tools::uniform_segments(300, 13, 0.5f),
                                      tools::uniform_segments(6000, 14), false},
                          rows);
}

TEST_F(Seg2DGpu, AdversarialIntegerSetMatchesExactOracle)
{
    std::vector<Segment2D> a = tools::adversarial_integer_segments(2500, 41);
    auto gpu = make_gpu_seg2d(context());
    for (bool rays : {false, true}) {
        std::vector<Kind2D> kinds = gpu->pairs(Seg2DQuery::within(a, rays));
        size_t k = 0;
        size_t wrong = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            for (size_t j = i + 1; j < a.size(); ++j, ++k) {
                Kind2D want = oracle_kind(a[i], a[j], rays);
                if (kinds[k] != want && ++wrong <= 10) {
                    ADD_FAILURE() << (rays ? "rays " : "") << "pair (" << i << ", " << j << "): got "
                                  << to_string(kinds[k]) << ", exact " << to_string(want);
                }
            }
        }
        EXPECT_EQ(wrong, 0u);
    }
}

TEST_F(Seg2DGpu, CountsEqualHitTallies)
{
    std::vector<Segment2D> a = tools::clustered_segments(3000, 51);
    auto gpu = make_gpu_seg2d(context());
    std::vector<uint32_t> counts = gpu->count(Seg2DQuery::within(a), all_pairs());
    std::vector<uint32_t> tally(a.size(), 0);
    for (const Hit2D& h : gpu->hits(Seg2DQuery::within(a), all_pairs())) {
        ++tally[h.a];
    }
    EXPECT_EQ(counts, tally);
}

TEST_F(Seg2DGpu, EmptyInputsGiveEmptyResults)
{
    auto gpu = make_gpu_seg2d(context());
    std::vector<Segment2D> none;
    std::vector<Segment2D> one = {{0, 0, 1, 1}};
    EXPECT_TRUE(gpu->hits(Seg2DQuery::within(none)).empty());
    EXPECT_TRUE(gpu->pairs(Seg2DQuery::within(one)).empty());
    EXPECT_TRUE(gpu->hits(Seg2DQuery::within(one)).empty());
    EXPECT_EQ(gpu->count(Seg2DQuery::between(one, none)), std::vector<uint32_t>{0});
    EXPECT_TRUE(gpu->count(Seg2DQuery::between(none, one)).empty());
}

TEST_F(Seg2DGpu, RejectsNonFiniteInputNamingTheElement)
{
    auto gpu = make_gpu_seg2d(context());
    std::vector<Segment2D> a = {{0, 0, 1, 1}, {0, 0, 1, 1}, {0, 0, 1, -INFINITY}};
    try {
        gpu->hits(Seg2DQuery::within(a), all_pairs());
        FAIL() << "Inf accepted";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::invalid_input);
        EXPECT_NE(std::string(e.what()).find("A[2].y1 is infinite"), std::string::npos) << e.what();
    }
}

TEST_F(Seg2DGpu, ProgressReachesTheTotal)
{
    std::vector<Segment2D> a = tools::uniform_segments(1000, 61);
    auto gpu = make_gpu_seg2d(context());
    QueryOptions options;
    options.max_pairs_per_dispatch = 65536;
    ProgressLog log;
    log.install(options);
    gpu->count(Seg2DQuery::within(a), all_pairs(options));
    EXPECT_GT(log.calls, 1u);
    EXPECT_EQ(log.last_done, log.last_total);
}

TEST(Seg2DContext, UnknownDeviceNameIsAClearError)
{
    ContextOptions options;
    options.device_name = "no-such-device-name";
    try {
        Context context(options);
        FAIL() << "a context was created";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::device_not_found);
        EXPECT_NE(std::string(e.what()).find("no-such-device-name"), std::string::npos) << e.what();
    }
}

TEST(Seg2DContext, DeviceChosenByNameSubstring)
{
    std::vector<DeviceInfo> devices = Context::list_devices();
    ASSERT_FALSE(devices.empty());
    ContextOptions options;
    options.device_name = devices.front().name.substr(0, 4);
    options.validation = false;
    Context context(options);
    EXPECT_NE(context.device().name.find(*options.device_name), std::string::npos);
}

// The validation hook itself: a deliberately invalid call must be reported,
// and a query context with new messages must refuse to pass silently.
TEST(Seg2DContext, ValidationMessagesAreCaughtAndFailTheQuery)
{
    ContextOptions options;
    options.validation = true;
    options.print_validation_messages = false;
    Context context(options);
    Context::Impl& impl = context.impl();
    VkBufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
    info.size = 0; // invalid: VUID-VkBufferCreateInfo-size-00912
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    VkResult result = impl.vk.vkCreateBuffer(impl.device, &info, nullptr, &buffer);
    if (result == VK_SUCCESS && buffer != VK_NULL_HANDLE) {
        impl.vk.vkDestroyBuffer(impl.device, buffer, nullptr);
    }
    std::vector<std::string> messages = context.validation_messages();
    ASSERT_FALSE(messages.empty()) << "the validation layer reported nothing";
    EXPECT_NE(messages.front().find("00912"), std::string::npos) << messages.front();
    try {
        impl.throw_if_new_messages(0);
        FAIL() << "messages did not fail the query";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), ErrorCode::validation_message);
    }
}

} // namespace
} // namespace vkisect::test

namespace vkisect::test {
namespace {

// lavapipe stops an invocation's loops after 65535 iterations in all; a B
// set longer than that must still be counted completely (it is tiled). Half
// of B crosses A and half overlaps it (collinear), so the count kernel's
// second pass (d == 0 pairs) runs over every B tile too. 2100 A elements:
// more than one workgroup of the count kernel (64 x 32 elements), the last
// one partly empty.
TEST_F(Seg2DGpu, LongBSetsAreCountedCompletely)
{
    std::vector<Segment2D> a(2100, Segment2D{0, 0, 2, 2});
    std::vector<Segment2D> b(70000);
    for (size_t j = 0; j < b.size(); ++j) {
        b[j] = j % 2 == 0 ? Segment2D{0, 2, 2, 0} : Segment2D{1, 1, 3, 3};
    }
    std::vector<uint32_t> counts = make_gpu_seg2d(context())->count(Seg2DQuery::between(a, b));
    EXPECT_EQ(counts, std::vector<uint32_t>(a.size(), 70000));
}

} // namespace
} // namespace vkisect::test
