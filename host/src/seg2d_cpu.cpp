// The C++ reference backend: the shaders' formula source compiled as C++
// (with -ffp-contract=off, the counterpart of `precise`), on every core.
#include "shared_types.hpp"

#include <vkisect/seg2d.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace vkisect::shared {
using glm::max;
using glm::min;
using glm::vec2;
#define precise
// The one translation unit that compiles the formula as C++.
#include "common/seg2d.glsl"
#undef precise
} // namespace vkisect::shared

namespace vkisect {
namespace {

shared::Hit2DRecord intersect(const Segment2D& a, const Segment2D& b, bool a_ray)
{
    return shared::seg2d_intersect(shared::vec2(a.x0, a.y0), shared::vec2(a.x1, a.y1), shared::vec2(b.x0, b.y0),
                                   shared::vec2(b.x1, b.y1), a_ray);
}

// Runs row(i, j_begin) for every A row on `threads` threads, rows handed out
// in chunks; reports progress from the calling thread.
template <class RowFn>
void for_each_row(const Seg2DQuery& q, unsigned threads, const QueryOptions& options, size_t chunk_rows, RowFn&& row)
{
    const size_t n_a = q.a.size();
    const size_t n_b = q.self ? n_a : q.b.size();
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
                size_t j_begin = q.self ? i + 1 : 0;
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
                options.progress(pairs_done.load(), q.pair_count());
            }
        }
    }
    for (std::thread& t : pool) {
        t.join();
    }
    if (options.progress) {
        options.progress(q.pair_count(), q.pair_count());
    }
}

class CpuSeg2D final : public Seg2DBackend {
public:
    explicit CpuSeg2D(unsigned threads)
        : threads_(threads != 0 ? threads : std::max(1u, std::thread::hardware_concurrency()))
    {
    }

    std::string_view name() const override { return "cpu"; }

    std::vector<Hit2D> hits(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const size_t chunk_rows = 64;
        std::vector<std::vector<Hit2D>> per_chunk((query.a.size() + chunk_rows - 1) / chunk_rows);
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        for_each_row(query, threads_, options, chunk_rows, [&](size_t chunk, size_t i, size_t j_begin, size_t n_b) {
            for (size_t j = j_begin; j < n_b; ++j) {
                shared::Hit2DRecord h = intersect(query.a[i], b[j], query.a_rays);
                if (shared::seg2d_is_hit(h.kind)) {
                    h.a = static_cast<uint32_t>(i);
                    h.b = static_cast<uint32_t>(j);
                    per_chunk[chunk].push_back(detail::to_public(h));
                }
            }
        });
        std::vector<Hit2D> out;
        size_t total = 0;
        for (const auto& c : per_chunk) {
            total += c.size();
        }
        out.reserve(total);
        for (const auto& c : per_chunk) {
            out.insert(out.end(), c.begin(), c.end());
        }
        return out;
    }

    std::vector<uint32_t> count(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        std::vector<uint32_t> counts(query.a.size(), 0);
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        for_each_row(query, threads_, options, 64, [&](size_t, size_t i, size_t j_begin, size_t n_b) {
            uint32_t n = 0;
            for (size_t j = j_begin; j < n_b; ++j) {
                const Segment2D& sa = query.a[i];
                const Segment2D& sb = b[j];
                n += shared::seg2d_meets(shared::vec2(sa.x0, sa.y0), shared::vec2(sa.x1, sa.y1),
                                         shared::vec2(sb.x0, sb.y0), shared::vec2(sb.x1, sb.y1), query.a_rays)
                         ? 1u
                         : 0u;
            }
            counts[i] = n;
        });
        return counts;
    }

    std::vector<Kind2D> pairs(const Seg2DQuery& query, const QueryOptions& options) override
    {
        detail::validate(query);
        const uint64_t n = query.a.size();
        std::vector<Kind2D> kinds(query.pair_count());
        std::span<const Segment2D> b = query.self ? query.a : query.b;
        for_each_row(query, threads_, options, 64, [&](size_t, size_t i, size_t j_begin, size_t n_b) {
            // Row i starts at i * n_b (between) or at the pairs of rows < i (within).
            uint64_t row_start = query.self ? i * (2 * n - i - 1) / 2 : i * n_b;
            for (size_t j = j_begin; j < n_b; ++j) {
                kinds[row_start + (j - j_begin)] = static_cast<Kind2D>(intersect(query.a[i], b[j], query.a_rays).kind);
            }
        });
        return kinds;
    }

private:
    unsigned threads_;
};

} // namespace

std::unique_ptr<Seg2DBackend> make_cpu_seg2d(unsigned threads)
{
    return std::make_unique<CpuSeg2D>(threads);
}

} // namespace vkisect
