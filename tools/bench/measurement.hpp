// Measuring one benchmark: the time of each query, and the spread over its
// repetitions.
#pragma once

#include <chrono>
#include <ctime>
#include <optional>
#include <span>

namespace vkisect::bench {

// What one query cost. Wall time is std::chrono::steady_clock around the
// query call alone (inputs prepared before, results checked after); CPU time
// is the process's (every thread, lavapipe's included) over the same span;
// device time is QueryStats::device_seconds, for the GPU backend on a queue
// with timestamps.
struct Timing {
    double wall_seconds = 0;
    double cpu_seconds = 0;
    std::optional<double> device_seconds;
};

inline double process_cpu_seconds()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// Runs query() and returns what it returns; `timing` receives its wall and
// CPU time (device time is the caller's to fill in).
template <class QueryFn>
auto time_query(Timing& timing, QueryFn&& query)
{
    const double cpu0 = process_cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    auto result = query();
    const auto t1 = std::chrono::steady_clock::now();
    timing.cpu_seconds = process_cpu_seconds() - cpu0;
    timing.wall_seconds = std::chrono::duration<double>(t1 - t0).count();
    return result;
}

// Median, minimum and maximum of a benchmark's repetitions; the median of an
// even count is the mean of the middle two (as Google Benchmark computes it).
struct Spread {
    double median = 0;
    double min = 0;
    double max = 0;
};

// `values` must not be empty.
Spread spread_of(std::span<const double> values);

} // namespace vkisect::bench
