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
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace vkisect::detail {

inline unsigned cpu_threads(unsigned requested)
{
    return requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

// How many parts a pass over n elements runs in (for_each_part): one per
// 32,768 elements, at most `threads` (0: every core); below 65,536
// elements one, where threads cost more than they save.
inline unsigned parallel_parts(size_t n, unsigned threads)
{
    constexpr size_t per_part = size_t(1) << 15;
    return n < 2 * per_part ? 1u : static_cast<unsigned>(std::min<size_t>(n / per_part, cpu_threads(threads)));
}

// The first exception thrown on any of a pass's threads, rethrown on the
// calling thread once every thread has been joined (an exception that left
// a std::thread would end the process).
class FirstException {
public:
    template <class Fn> void run(Fn&& fn) noexcept
    {
        try {
            fn();
        } catch (...) {
            std::lock_guard lock(mutex_);
            if (!error_) {
                error_ = std::current_exception();
            }
            failed_.store(true);
        }
    }
    bool failed() const { return failed_.load(); }
    void rethrow() const
    {
        if (error_) {
            std::rethrow_exception(error_);
        }
    }

private:
    std::mutex mutex_;
    std::exception_ptr error_;
    std::atomic<bool> failed_{false};
};

// Joins every thread of `threads` when it goes out of scope.
struct JoinAll {
    std::vector<std::thread>& threads;
    ~JoinAll()
    {
        for (std::thread& t : threads) {
            if (t.joinable()) {
                t.join();
            }
        }
    }
};

// fn(part, begin, end) for each of `parts` (at least one) contiguous parts
// of [0, n), each on a thread of its own (the first on the calling thread);
// an exception from any part is rethrown here after all of them end.
template <class Fn> void for_each_part(size_t n, unsigned parts, Fn&& fn)
{
    parts = std::max(parts, 1u);
    FirstException error;
    {
        std::vector<std::thread> others;
        JoinAll join{others};
        error.run([&] {
            for (unsigned k = 1; k < parts; ++k) {
                others.emplace_back([&, k] { error.run([&] { fn(k, n * k / parts, n * (k + 1) / parts); }); });
            }
        });
        error.run([&] { fn(0u, size_t(0), n / parts); });
    }
    error.rethrow();
}

// chunk_fn(worker, chunk, begin, end) for every chunk of rows [begin, end)
// of n_a (chunk = begin / chunk_rows), on `threads` threads (worker: the
// thread's number, 0 to threads - 1; each thread takes its chunks in
// increasing order); chunk_fn returns the pairs it decided, which progress
// reports out of `total`.
template <class ChunkFn>
void for_each_chunk(size_t n_a, uint64_t total, unsigned threads, const QueryOptions& options, size_t chunk_rows,
                    ChunkFn&& chunk_fn)
{
    if (options.stats != nullptr) {
        *options.stats = QueryStats{}; // nothing runs on a device
    }
    std::atomic<size_t> next_chunk{0};
    std::atomic<uint64_t> pairs_done{0};
    std::atomic<unsigned> running{threads};
    std::mutex mutex;
    std::condition_variable finished;
    FirstException error; // a chunk's exception (bad_alloc): the others stop, the caller gets it
    auto worker = [&](unsigned w) {
        error.run([&] {
            while (!error.failed()) {
                size_t chunk = next_chunk.fetch_add(1);
                size_t begin = chunk * chunk_rows;
                if (begin >= n_a) {
                    break;
                }
                const uint64_t pairs = chunk_fn(w, chunk, begin, std::min(n_a, begin + chunk_rows));
                pairs_done.fetch_add(pairs, std::memory_order_relaxed);
            }
        });
        if (running.fetch_sub(1) == 1) {
            std::lock_guard lock(mutex);
            finished.notify_all();
        }
    };
    {
        std::vector<std::thread> pool;
        JoinAll join{pool};
        error.run([&] {
            for (unsigned t = 0; t < threads; ++t) {
                pool.emplace_back(worker, t);
            }
        });
        // Threads that never started never run down the count.
        running.fetch_sub(threads - static_cast<unsigned>(pool.size()));
        error.run([&] {
            std::unique_lock lock(mutex);
            while (!finished.wait_for(lock, std::chrono::milliseconds(200), [&] { return running.load() == 0; })) {
                if (options.progress && !error.failed()) {
                    options.progress(pairs_done.load(), total);
                }
            }
        });
    }
    error.rethrow();
    if (options.progress) {
        options.progress(total, total);
    }
}

// row(chunk, i, j_begin, n_b) for every row i (above).
template <class RowFn>
void for_each_row(size_t n_a, size_t n_b, bool self, unsigned threads, const QueryOptions& options, size_t chunk_rows,
                  RowFn&& row)
{
    const uint64_t total = self ? (n_a == 0 ? 0 : uint64_t(n_a) * (n_a - 1) / 2) : uint64_t(n_a) * n_b;
    for_each_chunk(n_a, total, threads, options, chunk_rows, [&](unsigned, size_t chunk, size_t begin, size_t end) {
        uint64_t pairs = 0;
        for (size_t i = begin; i < end; ++i) {
            size_t j_begin = self ? i + 1 : 0;
            row(chunk, i, j_begin, n_b);
            pairs += n_b - std::min(n_b, j_begin);
        }
        return pairs;
    });
}

// row(i, out) for every row i of n_a, appending its records to `out`, on
// `threads` threads in chunks as above; the records come back in row order
// (each row's in the order it appended them). Each thread appends to a list
// of its own and the lists are joined at the end in chunk order: no list
// per chunk, and a row's records are written while what it read is still
// in cache (computed in a second pass instead, the CPU scene's closest
// records cost 0.045 to 0.06 s of its 0.33 s query; BENCHMARKS.md).
// Progress counts n_b pairs per row.
template <class T, class RowFn>
std::vector<T> gather_rows(size_t n_a, size_t n_b, unsigned threads, const QueryOptions& options, size_t chunk_rows,
                           RowFn&& row)
{
    const size_t chunks = (n_a + chunk_rows - 1) / chunk_rows;
    struct ChunkRecords {
        uint32_t worker;
        size_t first; // in the worker's list
        size_t count;
    };
    HugeArray<ChunkRecords> per_chunk(chunks);
    struct alignas(64) List { // a cache line each: every push_back writes its end
        HugeArray<T> records;
    };
    std::vector<List> lists(threads);
    for_each_chunk(n_a, uint64_t(n_a) * n_b, threads, options, chunk_rows,
                   [&](unsigned w, size_t chunk, size_t begin, size_t end) {
                       HugeArray<T>& list = lists[w].records;
                       const size_t first = list.size();
                       for (size_t i = begin; i < end; ++i) {
                           row(i, list);
                       }
                       per_chunk[chunk] = ChunkRecords{w, first, list.size() - first};
                       return uint64_t(end - begin) * n_b;
                   });
    size_t total = 0;
    for (const List& list : lists) {
        total += list.records.size();
    }
    std::vector<T> out;
    reserve_huge(out, total); // a result of up to gigabytes, faulted in once
    for (const ChunkRecords& c : per_chunk) {
        const HugeArray<T>& list = lists[c.worker].records;
        out.insert(out.end(), list.begin() + static_cast<std::ptrdiff_t>(c.first),
                   list.begin() + static_cast<std::ptrdiff_t>(c.first + c.count));
    }
    return out;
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
