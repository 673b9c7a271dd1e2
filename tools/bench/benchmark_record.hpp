// What one benchmark (a kernel on one backend at one size) measured: the
// input every report (table, JSON, plot) is written from.
#pragma once

#include "measurement.hpp"
#include "verification.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace vkisect::bench {

// "kernel/backend/N", the name a benchmark is listed, filtered and reported by.
inline std::string benchmark_name(const std::string& kernel, const std::string& backend, size_t size)
{
    return kernel + "/" + backend + "/" + std::to_string(size);
}

struct BenchmarkRecord {
    std::string kernel;  // seg2d_count, seg2d_hits, segtri_count, segtri_closest, segtri_any
    std::string backend; // gpu, cpu, loop, cgal, embree
    size_t size = 0;     // N = M
    uint64_t pairs = 0;  // N * M, the pairs each repetition tests
    bool reports_hits = false;             // a hits kernel: hits/s reported
    bool must_agree = false;               // vkisect's own backends: a difference fails the run
    std::vector<Timing> repetitions;       // the timed ones (not the warm-up)
    std::vector<uint64_t> hits;            // per repetition, for hits kernels
    Agreement agreement;                   // the first differing repetition's, else the last one's
    std::string note;                      // e.g. the Embree BVH's build time

    std::string name() const { return benchmark_name(kernel, backend, size); }
    bool failed() const { return must_agree && !agreement.agrees(); }
    // pairs / wall time of each repetition.
    std::vector<double> wall_pairs_per_second() const;
    // pairs / device time of each repetition; empty without device time.
    std::vector<double> device_pairs_per_second() const;
    // hits / wall time of each repetition; empty for kernels without hits.
    std::vector<double> hits_per_second() const;
};

} // namespace vkisect::bench
