#include "benchmark_record.hpp"

namespace vkisect::bench {

std::vector<double> BenchmarkRecord::wall_pairs_per_second() const
{
    std::vector<double> rates;
    for (const Timing& t : repetitions) {
        rates.push_back(double(pairs) / t.wall_seconds);
    }
    return rates;
}

std::vector<double> BenchmarkRecord::device_pairs_per_second() const
{
    std::vector<double> rates;
    for (const Timing& t : repetitions) {
        if (!t.device_seconds || *t.device_seconds <= 0) {
            return {};
        }
        rates.push_back(double(pairs) / *t.device_seconds);
    }
    return rates;
}

std::vector<double> BenchmarkRecord::hits_per_second() const
{
    std::vector<double> rates;
    if (!reports_hits) {
        return rates;
    }
    for (size_t i = 0; i < repetitions.size() && i < hits.size(); ++i) {
        rates.push_back(double(hits[i]) / repetitions[i].wall_seconds);
    }
    return rates;
}

} // namespace vkisect::bench
