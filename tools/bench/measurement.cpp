#include "measurement.hpp"

#include <algorithm>
#include <vector>

namespace vkisect::bench {

Spread spread_of(std::span<const double> values)
{
    std::vector<double> sorted(values.begin(), values.end());
    std::sort(sorted.begin(), sorted.end());
    const size_t n = sorted.size();
    const double median = n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    return {median, sorted.front(), sorted.back()};
}

} // namespace vkisect::bench
