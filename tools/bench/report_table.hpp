// vkisect-bench's report on stdout: a header naming the device, driver, CPU
// and command line, then one row per benchmark, the scenes' hit rates and
// the verification policy.
#pragma once

#include "benchmark_record.hpp"
#include "machine_info.hpp"

#include <vkisect/context.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace vkisect::bench {

// The verification policy, as the report and --help state it.
extern const char* const verification_policy;

void print_header(std::FILE* out, const DeviceInfo& device, const MachineInfo& machine,
                  const std::string& command_line);

// Columns: name; pairs/s from wall time, median, min and max over the
// repetitions; pairs/s from device time (gpu, median); hits/s (hits kernels,
// median); the median's ratio to the loop backend's of the same kernel and
// size; the verification result. A failed benchmark's figures are not shown.
void print_table(std::FILE* out, const std::vector<BenchmarkRecord>& records);

// The columns' meaning, the scenes' hit rates and the verification policy.
void print_notes(std::FILE* out, const std::vector<std::string>& scene_notes);

} // namespace vkisect::bench
