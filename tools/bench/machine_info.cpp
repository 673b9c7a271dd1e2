#include "machine_info.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string_view>
#include <thread>

namespace vkisect::bench {
namespace {

// The value of the first "key : value" line of /proc/cpuinfo whose key is `key`.
std::string cpuinfo_field(std::string_view key)
{
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        const size_t colon = line.find(':');
        if (colon == std::string::npos) {
            continue;
        }
        std::string_view name(line.data(), colon);
        while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) {
            name.remove_suffix(1);
        }
        if (name == key) {
            const size_t value = line.find_first_not_of(' ', colon + 1);
            return value == std::string::npos ? std::string() : line.substr(value);
        }
    }
    return {};
}

bool any_governor_scales(unsigned cores)
{
    for (unsigned cpu = 0; cpu < cores; ++cpu) {
        std::ifstream in("/sys/devices/system/cpu/cpu" + std::to_string(cpu) + "/cpufreq/scaling_governor");
        std::string governor;
        if (in >> governor && governor != "performance") {
            return true;
        }
    }
    return false;
}

} // namespace

MachineInfo describe_machine()
{
    MachineInfo m;
    m.cpu_model = cpuinfo_field("model name");
    if (m.cpu_model.empty()) {
        m.cpu_model = "unknown";
    }
    m.cores = std::max(1u, std::thread::hardware_concurrency());
    m.mhz_per_cpu = std::atof(cpuinfo_field("cpu MHz").c_str());
    m.cpu_scaling_enabled = any_governor_scales(m.cores);
    double load[3] = {};
    if (getloadavg(load, 3) == 3) {
        m.load_avg = {load[0], load[1], load[2]};
    }
    char host[256] = {};
    if (gethostname(host, sizeof host - 1) == 0) {
        m.host_name = host;
    }
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    localtime_r(&now, &local);
    char date[40];
    char offset[8];
    std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%S", &local);
    std::strftime(offset, sizeof offset, "%z", &local);
    m.date = date;
    if (std::strlen(offset) == 5) { // +hhmm, written +hh:mm as Google Benchmark does
        m.date.append(offset, 3).append(":").append(offset + 3);
    }
    return m;
}

} // namespace vkisect::bench
