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
        Timing t;
        time_query(t, [&] { return gpu.count(Seg2DQuery::between(a, b)); });
        return t.wall_seconds;
    }
    double segtri_closest(SegTriBackend& gpu) const
    {
        Timing t;
        time_query(t, [&] { return gpu.closest(SegTriQuery{segments, triangles, false}); });
        return t.wall_seconds;
    }
};

// A fresh context's first and second query of each kernel: {2D first, 2D
// second, 3D first, 3D second}.
std::array<double, 4> first_and_second(const ContextOptions& options, const TinyQueries& queries)
{
    Context context(options);
    auto gpu2d = make_gpu_seg2d(context);
    auto gpu3d = make_gpu_segtri(context);
    std::array<double, 4> t{};
    t[0] = queries.seg2d_count(*gpu2d);
    t[1] = queries.seg2d_count(*gpu2d);
    t[2] = queries.segtri_closest(*gpu3d);
    t[3] = queries.segtri_closest(*gpu3d);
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
    std::array<double, 4> off{};
    std::array<double, 4> on{};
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
    return {
        {"seg2d_count", off[0], on[0], off[1]},
        {"segtri_closest", off[2], on[2], off[3]},
    };
}

} // namespace vkisect::bench
