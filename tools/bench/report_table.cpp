#include "report_table.hpp"

#include "vulkan_version.hpp"

#include <vkisect/version.hpp>

#include <algorithm>

namespace vkisect::bench {
namespace {

std::string rate_text(double rate)
{
    char text[32];
    std::snprintf(text, sizeof text, "%.3g", rate);
    return text;
}

// The loop benchmark of r's kernel and size, if it ran and did not fail.
const BenchmarkRecord* loop_of(const std::vector<BenchmarkRecord>& records, const BenchmarkRecord& r)
{
    auto it = std::find_if(records.begin(), records.end(), [&](const BenchmarkRecord& x) {
        return x.kernel == r.kernel && x.size == r.size && x.backend == "loop" && !x.repetitions.empty();
    });
    return it == records.end() ? nullptr : &*it;
}

std::string verification_text(const BenchmarkRecord& r)
{
    if (r.failed()) {
        return "FAILED: " + r.agreement.summary();
    }
    std::string text = (r.must_agree ? "" : "peer, ") + r.agreement.summary();
    if (!r.note.empty()) {
        text += "; " + r.note;
    }
    return text;
}

} // namespace

const char* const verification_policy =
    "Verification: every run is compared with vkisect's CPU reference for its kernel and size. "
    "vkisect's gpu and cpu backends must equal it (per-element counts and any flags; hits as sets of (a, b) "
    "with t, u within 4 ULP and the same kind; closest: the same triangle and kind per segment): a benchmark "
    "that differs is marked failed with its first differing index, its figures are withheld, and vkisect-bench "
    "exits with status 1. The peers (loop, "
    "cgal, embree) are compared the same way (without kinds, which they do not report) and their agreement is "
    "shown, but a difference does not fail the run: the loops count parallel, collinear, zero-length, in-plane "
    "and degenerate pairs as misses, CGAL decides exactly where vkisect rounds, and Embree's triangle test is "
    "not exact at edges.";

void print_header(std::FILE* out, const DeviceInfo& device, const MachineInfo& machine,
                  const std::string& command_line)
{
    std::fprintf(out, "vkisect-bench, vkisect %s\n", std::string(version()).c_str());
    std::fprintf(out, "device:  %s [%s], %s\n", device.name.c_str(), to_string(device.type),
                 tools::driver_and_api_text(device).c_str());
    std::fprintf(out, "CPU:     %s, %u cores\n", machine.cpu_model.c_str(), machine.cores);
    std::fprintf(out, "command: %s\n\n", command_line.c_str());
}

void print_table(std::FILE* out, const std::vector<BenchmarkRecord>& records)
{
    size_t name_width = 9;
    for (const BenchmarkRecord& r : records) {
        name_width = std::max(name_width, r.name().size());
    }
    const int w = static_cast<int>(name_width);
    std::fprintf(out, "%-*s  %10s %10s %10s  %11s  %10s  %8s  %s\n", w, "benchmark", "pairs/s", "min", "max",
                 "dev pairs/s", "hits/s", "vs loop", "verification");
    for (const BenchmarkRecord& r : records) {
        if (r.failed() || r.repetitions.empty()) {
            std::fprintf(out, "%-*s  %10s %10s %10s  %11s  %10s  %8s  %s\n", w, r.name().c_str(), "-", "-", "-", "-",
                         "-", "-", verification_text(r).c_str());
            continue;
        }
        const Spread wall = spread_of(r.wall_pairs_per_second());
        const std::vector<double> device = r.device_pairs_per_second();
        const std::vector<double> hits = r.hits_per_second();
        std::string ratio = "-";
        if (const BenchmarkRecord* loop = loop_of(records, r)) {
            char text[32];
            std::snprintf(text, sizeof text, "%.3gx", wall.median / spread_of(loop->wall_pairs_per_second()).median);
            ratio = text;
        }
        std::fprintf(out, "%-*s  %10s %10s %10s  %11s  %10s  %8s  %s\n", w, r.name().c_str(),
                     rate_text(wall.median).c_str(), rate_text(wall.min).c_str(), rate_text(wall.max).c_str(),
                     device.empty() ? "-" : rate_text(spread_of(device).median).c_str(),
                     hits.empty() ? "-" : rate_text(spread_of(hits).median).c_str(), ratio.c_str(),
                     verification_text(r).c_str());
    }
}

void print_notes(std::FILE* out, const std::vector<std::string>& scene_notes)
{
    std::fprintf(out, "\npairs/s: N * N / wall time of the query call, median, min and max over the timed "
                      "repetitions; dev pairs/s: N * N / device time (QueryStats::device_seconds), median; "
                      "hits/s: hits / wall time, median; vs loop: median pairs/s over the loop backend's.\n");
    std::fprintf(out, "\nScenes (measured on the reference):\n");
    for (const std::string& note : scene_notes) {
        std::fprintf(out, "  %s\n", note.c_str());
    }
    std::fprintf(out, "\n%s\n", verification_policy);
}

} // namespace vkisect::bench
