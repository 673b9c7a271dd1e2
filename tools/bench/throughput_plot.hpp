// --plot: throughput against size, log-log, one panel per kernel and one line
// per backend (plus the GPU's device-time throughput), drawn by gnuplot.
#pragma once

#include "benchmark_record.hpp"

#include <string>
#include <vector>

namespace vkisect::bench {

// Writes BASE.dat (the median pairs/s of every benchmark that did not fail,
// one gnuplot data block per kernel and backend) and BASE.gp (a script that
// draws BASE.png at 1000 x 600), BASE being png_path without ".png"; then
// runs gnuplot on the script. Returns what happened, for the report: the
// image written, or why not (gnuplot missing: the script is kept). Throws
// std::runtime_error if a file cannot be written.
std::string write_throughput_plot(const std::string& png_path, const std::vector<BenchmarkRecord>& records,
                                  const std::string& title);

} // namespace vkisect::bench
