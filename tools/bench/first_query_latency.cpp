#include "first_query_latency.hpp"

#include "measurement.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"

#include <vkisect/vkisect.hpp>

#include <array>
#include <cstdlib>
#include <optional>

namespace vkisect::bench {
namespace {

constexpr const char* cache_variable = "MESA_SHADER_CACHE_DISABLE";
constexpr size_t tiny = 64;

// The tiny scenes, and one timed query of each kernel on a context.
struct TinyQueries {
    std::vector<Segment2D> a = tools::uniform_segments(tiny, 1, 0.35f);
    std::vector<Segment2D> b = tools::uniform_segments(tiny, 2, 0.35f);
    std::vector<Segment3D> segments = tools::uniform_segments3d(tiny, 1);
    std::vector<Triangle3D> triangles = tools::uniform_triangles(tiny, 2);

    double seg2d_count(Seg2DBackend& gpu) const
    {
        return timed([&] { return gpu.count(Seg2DQuery::between(a, b)); });
    }
    double segtri_count(SegTriBackend& gpu) const
    {
        return timed([&] { return gpu.count(SegTriQuery{segments, triangles, false}); });
    }
    double segtri_closest(SegTriBackend& gpu) const
    {
        return timed([&] { return gpu.closest(SegTriQuery{segments, triangles, false}); });
    }

private:
    template <class Query>
    static double timed(Query&& query)
    {
        Timing t;
        time_query(t, query);
        return t.wall_seconds;
    }
};

// The kernels probed, in order: each has a first and a second query below.
constexpr std::array<const char*, 3> probed_kernels = {"seg2d_count", "segtri_count", "segtri_closest"};
using KernelTimes = std::array<double, probed_kernels.size()>;

struct FirstAndSecond {
    KernelTimes first{};
    KernelTimes second{};
};

// A fresh context's first and second query of each probed kernel.
FirstAndSecond first_and_second(const ContextOptions& options, const TinyQueries& queries)
{
    Context context(options);
    auto gpu2d = make_gpu_seg2d(context);
    auto gpu3d = make_gpu_segtri(context);
    FirstAndSecond t;
    t.first[0] = queries.seg2d_count(*gpu2d);
    t.second[0] = queries.seg2d_count(*gpu2d);
    t.first[1] = queries.segtri_count(*gpu3d);
    t.second[1] = queries.segtri_count(*gpu3d);
    t.first[2] = queries.segtri_closest(*gpu3d);
    t.second[2] = queries.segtri_closest(*gpu3d);
    return t;
}

} // namespace

std::vector<FirstQueryLatency> measure_first_query_latency(const ContextOptions& options)
{
    const char* previous = std::getenv(cache_variable);
    const std::optional<std::string> saved = previous ? std::optional<std::string>(previous) : std::nullopt;
    auto restore = [&] {
        if (saved) {
            setenv(cache_variable, saved->c_str(), 1);
        } else {
            unsetenv(cache_variable);
        }
    };
    const TinyQueries queries;
    FirstAndSecond off;
    FirstAndSecond on;
    try {
        setenv(cache_variable, "true", 1);
        off = first_and_second(options, queries);
        unsetenv(cache_variable);
        first_and_second(options, queries); // fills the disk cache
        on = first_and_second(options, queries);
    } catch (...) {
        restore();
        throw;
    }
    restore();
    std::vector<FirstQueryLatency> latencies;
    for (size_t k = 0; k < probed_kernels.size(); ++k) {
        latencies.push_back({probed_kernels[k], off.first[k], on.first[k], off.second[k]});
    }
    return latencies;
}

} // namespace vkisect::bench
