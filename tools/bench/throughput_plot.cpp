#include "throughput_plot.hpp"

#include "benchmark_suite.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace vkisect::bench {
namespace {

// One line of a panel: a backend's median pairs/s against N.
struct Series {
    std::string kernel;
    std::string label;
    std::vector<std::pair<size_t, double>> points;
};

std::vector<Series> series_of(const std::vector<BenchmarkRecord>& records)
{
    std::vector<Series> series;
    auto add = [&](const BenchmarkRecord& r, const std::string& label, double rate) {
        for (Series& s : series) {
            if (s.kernel == r.kernel && s.label == label) {
                s.points.emplace_back(r.size, rate);
                return;
            }
        }
        series.push_back({r.kernel, label, {{r.size, rate}}});
    };
    for (const BenchmarkRecord& r : records) {
        if (r.failed() || r.repetitions.empty()) {
            continue;
        }
        add(r, r.backend, spread_of(r.wall_pairs_per_second()).median);
        if (std::vector<double> device = r.device_pairs_per_second(); !device.empty()) {
            add(r, r.backend + " (device time)", spread_of(device).median);
        }
    }
    return series;
}

// A file name as a gnuplot string: single quotes, with '' for a quote.
std::string gnuplot_string(const std::string& text)
{
    std::string out = "'";
    for (char c : text) {
        out += c == '\'' ? std::string("''") : std::string(1, c);
    }
    return out + "'";
}

std::string shell_quoted(const std::string& text)
{
    std::string out = "'";
    for (char c : text) {
        out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    }
    return out + "'";
}

void write_file(const std::string& path, const std::string& content)
{
    std::ofstream out(path, std::ios::binary);
    out << content;
    out.close();
    if (!out) {
        throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
    }
}

} // namespace

std::string write_throughput_plot(const std::string& png_path, const std::vector<BenchmarkRecord>& records,
                                  const std::string& title)
{
    const bool has_extension = png_path.size() > 4 && png_path.compare(png_path.size() - 4, 4, ".png") == 0;
    const std::string base = has_extension ? png_path.substr(0, png_path.size() - 4) : png_path;
    const std::string dat_path = base + ".dat";
    const std::string gp_path = base + ".gp";
    const std::vector<Series> series = series_of(records);

    std::string dat = "# vkisect-bench: median pairs/s (wall or device time) against N, N x N pairs\n";
    for (size_t i = 0; i < series.size(); ++i) {
        dat += "# block " + std::to_string(i) + ": " + series[i].kernel + " " + series[i].label + "\n";
        for (const auto& [n, rate] : series[i].points) {
            char line[64];
            std::snprintf(line, sizeof line, "%zu %.6g\n", n, rate);
            dat += line;
        }
        dat += "\n\n";
    }
    write_file(dat_path, dat);

    std::vector<std::string> kernels;
    for (const std::string& kernel : kernel_names()) {
        for (const Series& s : series) {
            if (s.kernel == kernel) {
                kernels.push_back(kernel);
                break;
            }
        }
    }
    const size_t columns = kernels.size() <= 1 ? 1 : kernels.size() <= 4 ? 2 : 3;
    const size_t rows = kernels.empty() ? 1 : (kernels.size() + columns - 1) / columns;
    std::string gp = "# Drawn from " + dat_path + " by vkisect-bench --plot; run: gnuplot " + gp_path + "\n";
    gp += "set terminal png size 1000,600\nset termoption noenhanced\n";
    gp += "set output " + gnuplot_string(png_path) + "\n";
    gp += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) + " title " +
          gnuplot_string(title) + "\n";
    gp += "set logscale xy\nset format y '%.0e'\nset grid\nset key top left font ',8'\n";
    size_t smallest = SIZE_MAX;
    size_t largest = 0;
    for (const Series& s : series) {
        for (const auto& point : s.points) {
            smallest = std::min(smallest, point.first);
            largest = std::max(largest, point.first);
        }
    }
    if (!series.empty()) { // room around the sizes (also when there is only one)
        // (at least 1: the axis is logarithmic)
        gp += "set xrange [" + std::to_string(std::max<size_t>(1, smallest / 2)) + ":" + std::to_string(2 * largest) + "]\n";
    }
    gp += "set xlabel 'N (N x N pairs)'\nset ylabel 'pairs/s'\n";
    for (const std::string& kernel : kernels) {
        gp += "set title " + gnuplot_string(kernel) + "\nplot ";
        bool first = true;
        for (size_t i = 0; i < series.size(); ++i) {
            if (series[i].kernel != kernel) {
                continue;
            }
            gp += std::string(first ? "" : ", \\\n     ") + gnuplot_string(dat_path) + " index " + std::to_string(i) +
                  " using 1:2 with linespoints title " + gnuplot_string(series[i].label);
            first = false;
        }
        gp += "\n";
    }
    gp += "unset multiplot\n";
    write_file(gp_path, gp);

    if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
        return "gnuplot is not installed (Debian package gnuplot-nox): wrote " + gp_path + " and " + dat_path +
               "; run gnuplot " + gp_path + " to draw " + png_path;
    }
    if (std::system(("gnuplot " + shell_quoted(gp_path)).c_str()) != 0) {
        throw std::runtime_error("gnuplot " + gp_path + " failed");
    }
    return "wrote " + png_path + " (from " + gp_path + " and " + dat_path + ")";
}

} // namespace vkisect::bench
