// The CPU backends' thread pool: runs row(chunk, i, j_begin, n_b) for every
// A row i of a pair query on `threads` threads, rows handed out in chunks of
// `chunk_rows` (chunk = i / chunk_rows), and reports progress from the calling
// thread every 200 ms. For self queries row i tests j in [i + 1, n_b). The
// query's QueryStats, if asked for, are zero.
#pragma once

#include "huge_pages.hpp"

#include <vkisect/query_options.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

namespace vkisect::detail {

inline unsigned cpu_threads(unsigned requested)
{
    return requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

template <class RowFn>
void for_each_row(size_t n_a, size_t n_b, bool self, unsigned threads, const QueryOptions& options, size_t chunk_rows,
                  RowFn&& row)
{
    if (options.stats != nullptr) {
        *options.stats = QueryStats{}; // nothing runs on a device
    }
    const uint64_t total = self ? (n_a == 0 ? 0 : uint64_t(n_a) * (n_a - 1) / 2) : uint64_t(n_a) * n_b;
    std::atomic<size_t> next_chunk{0};
    std::atomic<uint64_t> pairs_done{0};
    std::atomic<unsigned> running{threads};
    std::mutex mutex;
    std::condition_variable finished;
    auto worker = [&] {
        for (;;) {
            size_t chunk = next_chunk.fetch_add(1);
            size_t begin = chunk * chunk_rows;
            if (begin >= n_a) {
                break;
            }
            size_t end = std::min(n_a, begin + chunk_rows);
            uint64_t pairs = 0;
            for (size_t i = begin; i < end; ++i) {
                size_t j_begin = self ? i + 1 : 0;
                row(chunk, i, j_begin, n_b);
                pairs += n_b - std::min(n_b, j_begin);
            }
            pairs_done.fetch_add(pairs, std::memory_order_relaxed);
        }
        if (running.fetch_sub(1) == 1) {
            std::lock_guard lock(mutex);
            finished.notify_all();
        }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t) {
        pool.emplace_back(worker);
    }
    {
        std::unique_lock lock(mutex);
        while (!finished.wait_for(lock, std::chrono::milliseconds(200), [&] { return running.load() == 0; })) {
            if (options.progress) {
                options.progress(pairs_done.load(), total);
            }
        }
    }
    for (std::thread& t : pool) {
        t.join();
    }
    if (options.progress) {
        options.progress(total, total);
    }
}

// Concatenates per-chunk result lists in chunk order.
template <class T>
std::vector<T> concatenate(const std::vector<std::vector<T>>& parts)
{
    size_t total = 0;
    for (const auto& p : parts) {
        total += p.size();
    }
    std::vector<T> out;
    reserve_huge(out, total); // a result of up to gigabytes, faulted in once
    for (const auto& p : parts) {
        out.insert(out.end(), p.begin(), p.end());
    }
    return out;
}

} // namespace vkisect::detail
