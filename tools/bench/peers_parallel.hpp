// The peers' one way of spreading rows over the cores (internal to the
// peers' sources, which are all compiled with OpenMP).
#pragma once

#include <cstddef>
#include <cstdint>

namespace vkisect::bench::detail {

// Rows handed to a thread at a time. Dynamic scheduling: a thread that is
// preempted, or rows that stop early, leave their share to the others; 64
// rows keep the scheduling cost negligible.
constexpr int rows_per_chunk = 64;

// Runs row(i) for every i in [0, n), concurrently, on every core.
template <class RowFn>
void for_each_row(size_t n, RowFn&& row)
{
    const auto rows = static_cast<int64_t>(n);
#pragma omp parallel for schedule(dynamic, rows_per_chunk)
    for (int64_t i = 0; i < rows; ++i) {
        row(static_cast<size_t>(i));
    }
}

} // namespace vkisect::bench::detail
