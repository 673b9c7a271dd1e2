// vkisect-bench's results as Google Benchmark (1.7) writes JSON
// (--benchmark_format=json), so that Google Benchmark's tools/compare.py and
// other readers of that format take them:
//
// {
//   "context": {"date", "host_name", "executable", "num_cpus", "mhz_per_cpu",
//               "cpu_scaling_enabled", "caches": [], "load_avg": [3],
//               "library_build_type": "release" | "debug",
//               "vkisect_version": vkisect::version(), "vkisect_device": name, "vkisect_driver": "driver x.y.z (0x...), Vulkan x.y.z"},
//   "benchmarks": [
//     per timed repetition:
//     {"name": "kernel/backend/N", "family_index": (kernel, backend) index,
//      "per_family_instance_index": size index, "run_name": name,
//      "run_type": "iteration", "repetitions": R, "repetition_index": i,
//      "threads": 1, "iterations": 1, "real_time": wall ms, "cpu_time": process CPU ms,
//      "time_unit": "ms", "items_per_second": pairs / wall s, "pairs": N * N,
//      "hits": hits (hit kernels), "device_time_ms": device ms (gpu)},
//     then per benchmark three aggregates, "name": name + "_median", "_min", "_max":
//     {..., "run_type": "aggregate", "aggregate_name": "median" | "min" | "max",
//      "aggregate_unit": "time", "iterations": R, and every number above
//      aggregated on its own (as Google Benchmark does: in "_min", real_time is
//      the fastest repetition's and items_per_second the lowest rate)}
//   ]
// }
//
// A failed benchmark (vkisect's result differs from the reference) has one
// entry with "error_occurred": true and "error_message", and no figures.
#pragma once

#include "benchmark_record.hpp"
#include "machine_info.hpp"

#include <vkisect/context.hpp>

#include <string>
#include <vector>

namespace vkisect::bench {

// Writes the JSON to `path`; throws std::runtime_error if it cannot.
void write_gbench_json(const std::string& path, const std::vector<BenchmarkRecord>& records,
                       const MachineInfo& machine, const DeviceInfo& device, const std::string& executable);

} // namespace vkisect::bench
