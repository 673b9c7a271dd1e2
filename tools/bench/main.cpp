// vkisect-bench: throughput of vkisect's kernels on the GPU backend (the
// context's device) and the CPU backend, against plain C++ loops and, where
// built in, CGAL and Embree (peers.hpp); every result checked against the
// CPU reference (benchmark_suite.hpp). Output: a table on stdout, optionally
// Google Benchmark JSON (gbench_json.hpp) and a gnuplot chart
// (throughput_plot.hpp).
//
//   vkisect-bench [--sizes 1024,4096,16384] [--repeat R] [--filter REGEX] [--device NAME]
//                 [--json OUT.json] [--plot OUT.png] [--latency] [--lavapipe-bits 128|256|512] [--list]
//   vkisect-bench --scenes [--scene-segments N] [--scene-runs K] [--sphere-slices S] [--sphere-stacks S] [--no-cgal]
//   vkisect-bench --scenes-2d [--map-segments N] [--rays R] [--geos-segments G] [--no-cgal] [--no-geos] [--no-loop]
//                 [--no-all-pairs]
//
// Exit status 0 when every vkisect result equals the reference, 1 when one
// differs or a query fails (validation messages included), 2 on bad usage.
#include "benchmark_suite.hpp"
#include "command_line.hpp"
#include "first_query_latency.hpp"
#include "gbench_json.hpp"
#include "lavapipe_vector_width.hpp"
#include "machine_info.hpp"
#include "peers.hpp"
#include "report_table.hpp"
#include "scene2d_benchmarks.hpp"
#include "scene_benchmarks.hpp"
#include "throughput_plot.hpp"

#include <vkisect/vkisect.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace vkisect;
using namespace vkisect::bench;

std::string command_line(int argc, char** argv)
{
    std::string text;
    for (int i = 0; i < argc; ++i) {
        std::string arg = argv[i];
        if (arg.empty() || arg.find_first_of(" \t'\"\\$") != std::string::npos) {
            std::string quoted = "'";
            for (char c : arg) {
                quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
            }
            arg = quoted + "'";
        }
        text += (i == 0 ? "" : " ") + arg;
    }
    return text;
}

void print_latency(const std::vector<FirstQueryLatency>& latencies)
{
    std::printf("\nFirst-query latency (fresh Context, 64 x 64, GPU backend; Mesa disk shader cache via "
                "MESA_SHADER_CACHE_DISABLE):\n");
    for (const FirstQueryLatency& l : latencies) {
        std::printf("  %-15s first query, cache off: %.1f ms, cache on: %.1f ms, later queries: %.2f ms\n",
                    l.kernel.c_str(), 1e3 * l.first_cache_off, 1e3 * l.first_cache_on, 1e3 * l.later);
    }
}

const char* const json_help =
    "--json writes Google Benchmark 1.7's JSON format (compare.py reads it): \"context\" (date, host_name, "
    "executable, num_cpus, mhz_per_cpu, cpu_scaling_enabled, caches, load_avg, library_build_type, vkisect_version, "
    "vkisect_device, vkisect_driver) and \"benchmarks\": one entry per timed repetition (run_type \"iteration\", "
    "real_time = wall and cpu_time = process CPU time in ms, items_per_second = pairs/s, pairs, hits for hit kernels, "
    "device_time_ms for gpu), then the aggregates NAME_median, NAME_min and NAME_max (run_type \"aggregate\", each "
    "number aggregated on its own). A failed benchmark has error_occurred and error_message instead of figures "
    "(tools/bench/gbench_json.hpp).";

// The end of a --scenes or --scenes-2d run: its duration, then exit status
// 1 if a GPU row differed from `reference` or the validation layer spoke.
template <class Row>
int scene_run_status(vkisect::Context& context, const std::vector<Row>& rows, const char* what, const char* reference,
                     std::chrono::steady_clock::time_point start)
{
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("\n%zu %s in %.1f s\n", rows.size(), what, seconds);
    for (const Row& r : rows) {
        if (r.failed) {
            std::fprintf(stderr, "vkisect-bench: FAILED: %s/%s differs from %s\n", r.benchmark.c_str(),
                         r.backend.c_str(), reference);
            return 1;
        }
    }
    if (!context.validation_messages().empty()) {
        std::fprintf(stderr, "vkisect-bench: the validation layer reported: %s\n",
                     context.validation_messages().front().c_str());
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"vkisect-bench: pairs/s of vkisect's kernels (2D segment x segment, 3D segment x triangle) on the "
                 "GPU and CPU backends, against plain C++ loops, CGAL and Embree, every result verified"};
    std::vector<size_t> sizes = {1024, 4096, 16384};
    int repeat = 0;
    std::string filter;
    std::string device;
    std::string json_path;
    std::string plot_path;
    bool latency = false;
    bool list = false;
    unsigned lavapipe_bits = 0;
    app.add_option("--sizes", sizes, "N for N x N pairs, comma-separated")
        ->delimiter(',')
        ->check(CLI::Range(size_t(1), size_t(1) << 20))
        ->capture_default_str();
    app.add_option("--repeat", repeat,
                   "timed repetitions per benchmark, after one untimed warm-up (none for cpu, whose first timed run "
                   "is the reference); default: 5, fewer (at least 1) where the first timed run takes over 0.2 s, "
                   "so that the timed runs take about 1 s")
        ->check(CLI::Range(1, 10000));
    app.add_option("--filter", filter, "run only the benchmarks whose name (kernel/backend/N) matches this regex "
                                       "(std::regex_search), e.g. 'seg2d_count/(gpu|loop)'");
    app.add_option("--device", device, "Vulkan device name substring (default: $VKISECT_DEVICE, then the best GPU, "
                                       "then lavapipe)");
    app.add_option("--json", json_path, "also write the results as Google Benchmark JSON to this file");
    app.add_option("--plot", plot_path, "also draw throughput against N (log-log) into this PNG with gnuplot "
                                        "(its .dat and .gp are written next to it)");
    app.add_flag("--latency", latency, "also measure the first query of a fresh context, Mesa's shader cache off "
                                       "and on (seg2d_count, segtri_count and segtri_closest, 64 x 64)");
    app.add_option("--lavapipe-bits", lavapipe_bits,
                   "SIMD width lavapipe compiles for (sets LP_NATIVE_VECTOR_WIDTH; lavapipe's default is 256 on "
                   "AVX2 and AVX-512 CPUs alike), with a shader cache directory of its own unless "
                   "MESA_SHADER_CACHE_DIR is set (Mesa 22.3's cache does not tell widths apart)")
        ->check(CLI::IsMember(std::vector<unsigned>(std::begin(lavapipe_vector_widths),
                                                    std::end(lavapipe_vector_widths))));
    app.add_flag("--list", list, "list the selected benchmarks' names and exit");
    bool scenes = false;
    SceneBenchOptions scene_options;
    bool no_cgal = false;
    app.add_flag("--scenes", scenes, "run the 3D scene benchmarks instead (a BVH over a UV sphere: build + "
                                     "closest, build + any, few segments; against Embree and CGAL's AABB_tree)");
    app.add_option("--scene-segments", scene_options.segments, "segments of the scene benchmarks")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();
    app.add_option("--sphere-slices", scene_options.slices, "the sphere's slices")
        ->check(CLI::Range(3, 100000))
        ->capture_default_str();
    app.add_option("--sphere-stacks", scene_options.stacks, "the sphere's stacks")
        ->check(CLI::Range(2, 100000))
        ->capture_default_str();
    app.add_flag("--no-cgal", no_cgal, "scene benchmarks without CGAL (its queries take minutes at 1M segments)");
    app.add_option("--scene-runs", scene_options.runs,
                   "build + query runs of each scene benchmark per backend, each a structure of its own; the table "
                   "shows the run of least build + query and the first run's total (a process's first touch of "
                   "memory is slow on some machines, so a backend timed once pays for the memory it is the first "
                   "to use)")
        ->check(CLI::Range(1, 100))
        ->capture_default_str();
    bool scenes_2d = false;
    Scene2DBenchOptions scene2d_options;
    bool no_geos = false;
    bool no_loop = false;
    bool no_all_pairs = false;
    app.add_flag("--scenes-2d", scenes_2d, "run the 2D scene benchmarks instead (the 2D broad phase: every crossing "
                                           "of a 100k-segment map and of a mixed-length set, the closest walls of "
                                           "1M rays; against the plain loop, CGAL and GEOS)");
    app.add_option("--map-segments", scene2d_options.map_segments,
                   "segments of the 2D crossing benchmarks (the map and the mixed set)")
        ->check(CLI::Range(size_t(2), size_t(1) << 24))
        ->capture_default_str();
    app.add_option("--rays", scene2d_options.rays, "rays of the 2D ray benchmark (against 100k walls)")
        ->check(CLI::Range(size_t(1), size_t(1) << 28))
        ->capture_default_str();
    app.add_flag("--no-geos", no_geos, "2D scene benchmarks without GEOS's noder");
    app.add_option("--geos-segments", scene2d_options.geos_segments,
                   "GEOS nodes the 2D sets whole up to this size, else their first this many segments (its noder "
                   "took 11 minutes and 14 GB on the whole 100000-segment map)")
        ->check(CLI::Range(size_t(2), size_t(1) << 24))
        ->capture_default_str();
    app.add_flag("--no-loop", no_loop, "2D scene benchmarks without the plain loop (all pairs of A x A)");
    app.add_flag("--no-all-pairs", no_all_pairs,
                 "2D scene benchmarks without the map's GPU query with Accel::all_pairs (20 to 30 s on lavapipe)");
    app.footer(std::string("Kernels: seg2d_count, seg2d_hits, segtri_count, segtri_closest, segtri_any; "
                           "backends: gpu, cpu, loop, cgal (seg2d_count), embree (segtri_closest, segtri_any) where "
                           "built in.\n\n") +
               verification_policy + "\n\n" + json_help);
    if (std::optional<int> status = vkisect::tools::parse_command_line(app, argc, argv)) {
        return *status;
    }

    SuiteOptions options;
    options.sizes = sizes;
    if (repeat > 0) {
        options.repetitions = repeat;
    }
    if (!filter.empty()) {
        try {
            options.filter = std::regex(filter);
        } catch (const std::regex_error& e) {
            std::fprintf(stderr, "vkisect-bench: --filter '%s' is not a regular expression: %s\n", filter.c_str(),
                         e.what());
            return 2;
        }
    }
    if (list) {
        for (const std::string& name : benchmark_names(options)) {
            std::printf("%s\n", name.c_str());
        }
        return 0;
    }

    std::string lavapipe_cache;
    if (lavapipe_bits != 0) {
        lavapipe_cache = use_lavapipe_vector_width(lavapipe_bits); // before the first Vulkan instance
    }
    try {
        const auto start = std::chrono::steady_clock::now();
        ContextOptions context_options;
        if (!device.empty()) {
            context_options.device_name = device;
        }
        Context context(context_options);
        const MachineInfo machine = describe_machine();
        print_header(stdout, context.device(), machine, command_line(argc, argv));
        // The optional peers are found at build time; say which this build lacks.
        if (!have_cgal()) {
            std::printf("peers:   cgal skipped (built without CGAL: install libcgal-dev and rebuild)\n");
        }
        if (!have_embree()) {
            std::printf("peers:   embree skipped (built without Embree 3: install libembree-dev and rebuild)\n");
        }
        if (lavapipe_bits != 0) {
            std::printf("lavapipe: LP_NATIVE_VECTOR_WIDTH=%u, shader cache %s%s\n", lavapipe_bits,
                        lavapipe_cache.empty() ? "$MESA_SHADER_CACHE_DIR (kept)" : lavapipe_cache.c_str(),
                        context.device().name.find("llvmpipe") == std::string::npos
                            ? " (the device is not lavapipe: no effect on it)"
                            : "");
        }
        std::fflush(stdout);

        if (scenes_2d) {
            scene2d_options.cgal = !no_cgal;
            scene2d_options.geos = !no_geos;
            scene2d_options.loop = !no_loop;
            scene2d_options.gpu_all_pairs = !no_all_pairs;
            if (!have_geos()) {
                std::printf("peers:   geos skipped (built without GEOS: install libgeos-dev and rebuild)\n");
            }
            const Scene2DBenchResults results = run_scene2d_benchmarks(context, scene2d_options, stderr);
            print_scene2d_table(stdout, results);
            return scene_run_status(context, results.rows, "2D scene benchmarks", "the CPU backend", start);
        }
        if (scenes) {
            scene_options.cgal = !no_cgal;
            const std::vector<SceneBenchRow> rows = run_scene_benchmarks(context, scene_options, stderr);
            print_scene_table(stdout, rows);
            return scene_run_status(context, rows, "scene benchmarks", "the CPU scene", start);
        }
        const SuiteResults results = run_suite(context, options, stderr);
        print_table(stdout, results.records);
        print_notes(stdout, results.scene_notes);
        if (!json_path.empty()) {
            write_gbench_json(json_path, results.records, machine, context.device(), argv[0]);
            std::printf("\nwrote %s\n", json_path.c_str());
        }
        if (!plot_path.empty()) {
            const std::string title = "vkisect-bench on " + context.device().name + " (median pairs/s)";
            std::printf("\n%s\n", write_throughput_plot(plot_path, results.records, title).c_str());
        }
        if (latency) {
            print_latency(measure_first_query_latency(context_options));
        }
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("\n%zu benchmarks in %.1f s\n", results.records.size(), seconds);

        if (std::vector<std::string> messages = context.validation_messages(); !messages.empty()) {
            std::fprintf(stderr, "vkisect-bench: the validation layer reported %zu message(s); first: %s\n",
                         messages.size(), messages.front().c_str());
            return 1;
        }
        size_t failed = 0;
        for (const BenchmarkRecord& r : results.records) {
            failed += r.failed() ? 1 : 0;
        }
        if (failed > 0) {
            std::fprintf(stderr, "vkisect-bench: FAILED: %zu benchmark(s) differ from the CPU reference; their figures "
                                 "are withheld\n", failed);
            return 1;
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "vkisect-bench: FAILED: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vkisect-bench: FAILED: %s\n", e.what());
        return 1;
    }
    return 0;
}
