// The machine a benchmark runs on, as its reports describe it.
#pragma once

#include <array>
#include <string>

namespace vkisect::bench {

struct MachineInfo {
    std::string cpu_model;            // /proc/cpuinfo "model name", "unknown" where absent
    unsigned cores = 0;               // logical CPUs (std::thread::hardware_concurrency)
    double mhz_per_cpu = 0;           // /proc/cpuinfo "cpu MHz" of the first CPU, 0 where absent
    bool cpu_scaling_enabled = false; // a cpufreq governor other than "performance" (Google Benchmark's test)
    std::array<double, 3> load_avg{}; // getloadavg: 1, 5 and 15 minutes
    std::string host_name;
    std::string date;                 // now, local time, ISO 8601 with the UTC offset
};

MachineInfo describe_machine();

} // namespace vkisect::bench
