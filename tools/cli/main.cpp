// vkisect: command-line front end.
//
//   vkisect seg2d A.csv [B.csv] [--rays] [--mode hits|closest|count|pairs] [--backend auto|gpu|cpu]
//                 [--accel auto|on|off] [--precision exact|float] [-o OUT.csv]
//   vkisect segtri SEGS.csv MESH.obj|TRIS.csv [--rays] [--mode hits|closest|any|count|pairs] [--backend auto|gpu|cpu]
//                  [--accel auto|on|off] [--precision exact|float] [-o OUT.csv]
//   vkisect demo [--3d] [--uniform N] [--mode ...] [--backend gpu|cpu|both] [-o OUT.csv]
//   vkisect info
//   vkisect --version
//
// Exit status 0 on success, 1 on an error (message on stderr), 2 on bad usage.
#include "cli_app.hpp"
#include "command_line.hpp"
#include "csv_input.hpp"
#include "csv_output.hpp"
#include "mesh_input.hpp"
#include "scenes.hpp"
#include "scenes3d.hpp"
#include "vulkan_version.hpp"

#include <vkisect/vkisect.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <type_traits>

namespace {

using namespace vkisect;

using tools::cli::CommonOptions;
using tools::cli::seg2d_modes;
using tools::cli::segtri_modes;

// Pairs mode lists every pair; beyond this the output is not useful as CSV.
constexpr uint64_t max_listed_pairs = 100'000'000;

// Progress on stderr, only when it is a terminal, at most every 0.2 s.
ProgressFn terminal_progress(const char* label)
{
    if (isatty(STDERR_FILENO) == 0) {
        return {};
    }
    auto last = std::make_shared<std::chrono::steady_clock::time_point>();
    return [label, last](uint64_t done, uint64_t total) {
        auto now = std::chrono::steady_clock::now();
        if (done < total && now - *last < std::chrono::milliseconds(200)) {
            return;
        }
        *last = now;
        std::fprintf(stderr, "\r%s: %5.1f%% of %.3g pairs%s", label, total ? 100.0 * double(done) / double(total) : 100.0,
                     double(total), done >= total ? "\n" : "");
        std::fflush(stderr);
    };
}

// The CLI's pipeline cache file: $VKISECT_PIPELINE_CACHE if set ("off": none),
// else $XDG_CACHE_HOME/vkisect/pipeline-cache.bin, else
// $HOME/.cache/vkisect/pipeline-cache.bin (none without either).
std::string pipeline_cache_path()
{
    if (const char* p = std::getenv("VKISECT_PIPELINE_CACHE")) {
        return std::string(p) == "off" ? std::string() : std::string(p);
    }
    if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg == '/') {
        return std::string(xdg) + "/vkisect/pipeline-cache.bin";
    }
    if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0') {
        return std::string(home) + "/.cache/vkisect/pipeline-cache.bin";
    }
    return {};
}

// The backends of one command, created on first use (one Vulkan context).
// The context's pipelines go through the pipeline cache file, written back
// when the command ends, where the driver keeps more than the cache's
// header in it (lavapipe of Mesa 22.3 keeps nothing: its compiled shaders
// live in Mesa's own disk cache).
class Backends {
public:
    explicit Backends(const CommonOptions& o) : options_(o) {}
    ~Backends()
    {
        if (!context_ || cache_path_.empty()) {
            return;
        }
        try {
            if (context_->pipeline_cache_data().size() > sizeof(VkPipelineCacheHeaderVersionOne)) {
                std::filesystem::create_directories(std::filesystem::path(cache_path_).parent_path());
                context_->save_pipeline_cache(cache_path_);
            }
        } catch (const std::exception& e) {
            std::fprintf(stderr, "vkisect: warning: the pipeline cache was not saved: %s\n", e.what());
        }
    }
    Backends(const Backends&) = delete;
    Backends& operator=(const Backends&) = delete;
    Seg2DBackend& seg2d(const std::string& name)
    {
        if (name == "cpu") {
            return cpu2d_ ? *cpu2d_ : *(cpu2d_ = make_cpu_seg2d());
        }
        return gpu2d_ ? *gpu2d_ : *(gpu2d_ = make_gpu_seg2d(context()));
    }
    SegTriBackend& segtri(const std::string& name)
    {
        if (name == "cpu") {
            return cpu3d_ ? *cpu3d_ : *(cpu3d_ = make_cpu_segtri());
        }
        return gpu3d_ ? *gpu3d_ : *(gpu3d_ = make_gpu_segtri(context()));
    }
    // A scene (the mesh and its BVH) for `name`'s backend.
    std::unique_ptr<SegTriScene> scene(const std::string& name, std::span<const Triangle3D> triangles)
    {
        return name == "cpu" ? make_cpu_scene(triangles) : make_gpu_scene(context(), triangles);
    }
    std::string device_name(const std::string& name) const
    {
        return name == "cpu" ? "C++ reference" : (context_ ? context_->device().name : "?");
    }

private:
    Context& context()
    {
        if (!context_) {
            ContextOptions c;
            if (!options_.device.empty()) {
                c.device_name = options_.device;
            }
            if (options_.validation) {
                c.validation = true;
            }
            cache_path_ = pipeline_cache_path();
            c.pipeline_cache_file = cache_path_;
            context_ = std::make_unique<Context>(c);
        }
        return *context_;
    }

    const CommonOptions& options_;
    std::string cache_path_;
    std::unique_ptr<Context> context_;
    std::unique_ptr<Seg2DBackend> gpu2d_, cpu2d_;
    std::unique_ptr<SegTriBackend> gpu3d_, cpu3d_;
};

// --backend auto. A query small enough that the CPU backend answers it in
// about the time creating a Vulkan instance takes (0.10 s here, `vkisect
// info`; a GPU backend also creates a device and pipelines before its first
// answer): cpu, without touching Vulkan. Measured with the CPU backend on
// the 2-core machine of BENCHMARKS.md ("First answers and the backend
// choice"): through the broad phase, 3D queries of up to 1e5 segments (0.04
// s of query at 1e5 segments; the BVH is built on the host by either
// backend) and 2D queries of up to 1e4 segments in all, A and B together or
// a self query's once (0.06 s for a self query of 1e4); all pairs, up to 2e6
// pairs (0.04 s in 3D, 0.08 s in 2D).
// Otherwise, on a device that is itself a CPU implementation (lavapipe),
// the CPU backend answers sooner on the same cores: at every 3D size
// measured (up to 1e10 pairs, all pairs and scenes) and for 2D queries
// below 2e9 pairs, beyond which the GPU backend's kernels win. Any other
// device: gpu. No usable device: cpu, and for 2D in exact precision a
// device without shaderFloat64. A device named with --device or
// VKISECT_DEVICE, or --validation: gpu.
constexpr uint64_t cpu_device_gpu_from_pairs_2d = 2000000000ull;
constexpr uint64_t small_query_segments_3d = 100000;
constexpr uint64_t small_query_elements_2d = 10000;
constexpr uint64_t small_query_pairs = 2000000;

// The size of a query, for the choice of backend.
struct QuerySize {
    bool three_d = false;
    uint64_t a = 0;    // segments (3D), elements of A (2D)
    uint64_t b = 0;    // triangles (3D), elements of B (2D; A's own for a self query)
    bool self = false; // 2D: A against itself
    uint64_t pairs = 0;
};

// Whether the CPU backend answers the query before a Vulkan device could
// be ready (the thresholds above), given the pairs --mode and --accel
// make the CPU backend test.
bool cpu_answers_before_vulkan_starts(const CommonOptions& o, const QuerySize& q)
{
    const bool broad_phase =
        o.mode != "pairs" &&
        (o.accel == "on" || (o.accel == "auto" && (q.three_d ? bvh_pays_off("cpu", q.a, q.b)
                                                             : seg2d_broad_phase_pays_off("cpu", q.a, q.b))));
    if (!broad_phase) {
        return q.pairs <= small_query_pairs;
    }
    return q.three_d ? q.a <= small_query_segments_3d : q.a + (q.self ? 0 : q.b) <= small_query_elements_2d;
}

struct BackendChoice {
    std::string backend; // gpu or cpu
    std::string reason;  // for --timing
};

BackendChoice choose_backend(const CommonOptions& o, const QuerySize& q)
{
    if (o.backend != "auto") {
        return {o.backend, "--backend " + o.backend};
    }
    const char* env_device = std::getenv("VKISECT_DEVICE");
    if (!o.device.empty() || (env_device != nullptr && *env_device != '\0')) {
        return {"gpu", "auto: a device was named"};
    }
    if (o.validation) {
        return {"gpu", "auto: --validation asks for the Vulkan device"};
    }
    if (cpu_answers_before_vulkan_starts(o, q)) {
        return {"cpu", "auto: a small query, which the CPU backend answers before a Vulkan device is ready"};
    }
    std::vector<DeviceInfo> devices;
    try {
        devices = Context::list_devices();
    } catch (const Error& e) {
        return {"cpu", std::string("auto: no Vulkan device (") + e.what() + ")"};
    }
    const auto chosen = std::find_if(devices.begin(), devices.end(), [](const DeviceInfo& d) { return d.chosen; });
    if (chosen == devices.end()) {
        return {"cpu", "auto: no usable Vulkan device"};
    }
    if (!q.three_d && o.precision == "exact" && !chosen->shader_float64) {
        return {"cpu", "auto: " + chosen->name + " lacks shaderFloat64, which exact 2D precision needs on the GPU"};
    }
    if (chosen->type != VK_PHYSICAL_DEVICE_TYPE_CPU) {
        return {"gpu", "auto: " + chosen->name + " is a " + to_string(chosen->type) + " device"};
    }
    if (!q.three_d && q.pairs >= cpu_device_gpu_from_pairs_2d) {
        return {"gpu", "auto: " + chosen->name + " is a CPU device, and 2D queries of 2e9 pairs or more answer sooner there"};
    }
    return {"cpu", "auto: " + chosen->name + " is a CPU device, where the CPU backend answers " +
                       (q.three_d ? "3D queries" : "2D queries below 2e9 pairs") + " sooner"};
}

// The options with --backend auto resolved; --timing says what was chosen and why.
CommonOptions with_backend(const CommonOptions& o, const QuerySize& q)
{
    const BackendChoice choice = choose_backend(o, q);
    if (o.timing) {
        std::fprintf(stderr, "vkisect: backend: %s (%s)\n", choice.backend.c_str(), choice.reason.c_str());
    }
    CommonOptions resolved = o;
    resolved.backend = choice.backend;
    return resolved;
}

struct Result {
    std::vector<Hit2D> hits; // hits or closest
    std::vector<uint32_t> counts;
    std::vector<Kind2D> kinds;
    double seconds = 0;
    QueryStats stats;
};

// Runs query(options) with progress on a terminal; returns its wall time in
// seconds. With `stats`, the query fills it in.
template <class QueryFn>
double timed_query(std::string_view backend_name, QueryFn&& query, Accel accel = Accel::automatic,
                   QueryStats* stats = nullptr, Precision precision = Precision::exact)
{
    QueryOptions qo;
    qo.accel = accel;
    qo.precision = precision;
    qo.stats = stats;
    qo.progress = terminal_progress(backend_name == "gpu" ? "vkisect gpu" : "vkisect cpu");
    auto t0 = std::chrono::steady_clock::now();
    query(qo);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Accel accel_of(const std::string& option)
{
    return option == "on" ? Accel::bvh : (option == "off" ? Accel::all_pairs : Accel::automatic);
}

Precision precision_of(const std::string& option)
{
    return option == "float" ? Precision::float32 : Precision::exact;
}

Result run_query(Seg2DBackend& backend, const Seg2DQuery& q, const std::string& mode, Accel accel = Accel::automatic,
                 Precision precision = Precision::exact)
{
    Result r;
    r.seconds = timed_query(
        backend.name(),
        [&](const QueryOptions& qo) {
            if (mode == "hits") {
                r.hits = backend.hits(q, qo);
            } else if (mode == "closest") {
                r.hits = backend.closest(q, qo);
            } else if (mode == "count") {
                r.counts = backend.count(q, qo);
            } else {
                r.kinds = backend.pairs(q, qo);
            }
        },
        accel, &r.stats, precision);
    return r;
}

// Calls write(CsvWriter&) on -o's file, or stdout.
template <class WriteFn>
void with_output(const CommonOptions& o, WriteFn&& write)
{
    std::FILE* file = stdout;
    if (!o.output.empty()) {
        file = std::fopen(o.output.c_str(), "wb");
        if (file == nullptr) {
            throw tools::InputError(o.output + ": cannot open for writing: " + std::strerror(errno));
        }
    }
    {
        tools::CsvWriter out(file, o.output.empty() ? "stdout" : o.output);
        write(out);
        out.flush();
    }
    if (file != stdout && std::fclose(file) != 0) {
        throw tools::InputError(o.output + ": write failed: " + std::strerror(errno));
    }
}

void write_result(const Result& r, const Seg2DQuery& q, const CommonOptions& o)
{
    with_output(o, [&](tools::CsvWriter& out) {
        if (o.mode == "hits" || o.mode == "closest") {
            tools::write_hits(out, r.hits);
        } else if (o.mode == "count") {
            tools::write_counts(out, r.counts, "a,hits");
        } else {
            tools::write_pairs(out, r.kinds, q);
        }
    });
}

void report_timing(const std::string& backend, const std::string& device, uint64_t pair_count, double seconds,
                   const std::string& mode)
{
    double pairs = double(pair_count);
    std::fprintf(stderr, "vkisect: %s (%s) %s: %.4g pairs in %.3f s = %.3g pairs/s\n", backend.c_str(), device.c_str(),
                 mode.c_str(), pairs, seconds, seconds > 0 ? pairs / seconds : 0.0);
}

void check_pair_limit(uint64_t pair_count, const std::string& mode)
{
    if (mode == "pairs" && pair_count > max_listed_pairs) {
        throw tools::InputError("--mode pairs lists every pair, and this query has " + std::to_string(pair_count) +
                                " (limit " + std::to_string(max_listed_pairs) + "); use --mode hits or count");
    }
}

// --mode hits with --hits-per-chunk: the rows of A in ranges of at most
// per_chunk hits by `counts` (a row with more is a range of its own), in
// order; empty for no rows.
std::vector<std::pair<size_t, size_t>> hit_ranges(std::span<const uint32_t> counts, uint64_t per_chunk)
{
    std::vector<std::pair<size_t, size_t>> ranges;
    size_t begin = 0;
    uint64_t in_range = 0;
    for (size_t i = 0; i < counts.size(); ++i) {
        if (i > begin && in_range + counts[i] > per_chunk) {
            ranges.emplace_back(begin, i);
            begin = i;
            in_range = 0;
        }
        in_range += counts[i];
    }
    if (begin < counts.size()) {
        ranges.emplace_back(begin, counts.size());
    }
    return ranges;
}

// Whether --mode hits goes in ranges: where it could hold more hits than
// --hits-per-chunk (more pairs than that).
bool hits_in_ranges(const CommonOptions& o, uint64_t pair_count)
{
    return o.mode == "hits" && pair_count > o.hits_per_chunk;
}

// Runs run(name) on each backend that --backend names (gpu, then cpu for
// "both"), reporting each one's timing; with both, compares the results with
// same(). Returns the first result, or nothing when the backends disagree.
template <class Result, class RunFn, class SameFn>
std::optional<Result> run_demo_backends(const CommonOptions& o, Backends& backends, uint64_t pair_count,
                                        const char* label, RunFn&& run, SameFn&& same)
{
    std::vector<std::string> names = o.backend == "both" ? std::vector<std::string>{"gpu", "cpu"}
                                                           : std::vector<std::string>{o.backend};
    std::vector<Result> results;
    for (const std::string& name : names) {
        results.push_back(run(name));
        report_timing(name, backends.device_name(name), pair_count, results.back().seconds, o.mode);
    }
    if (results.size() == 2) {
        bool agree = same(results[0], results[1]);
        std::fprintf(stderr, "%s: gpu and cpu results %s\n", label, agree ? "agree pair for pair" : "DIFFER");
        if (!agree) {
            return std::nullopt;
        }
    }
    return std::move(results.front());
}

// "label: N what: n1 kind1 n2 kind2 ..." on stderr.
template <class Hit>
void print_hits_by_kind(const char* label, const char* what, const std::vector<Hit>& hits)
{
    std::map<decltype(Hit::kind), size_t> by_kind;
    for (const Hit& h : hits) {
        ++by_kind[h.kind];
    }
    std::fprintf(stderr, "%s: %zu %s:", label, hits.size(), what);
    for (auto [kind, n] : by_kind) {
        std::fprintf(stderr, " %zu %s", n, std::string(to_string(kind)).c_str());
    }
    std::fprintf(stderr, "\n");
}

double seconds_since(std::chrono::steady_clock::time_point t0)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --accel as for segtri (the broad phase is built inside the query: its
// build time comes from QueryStats::build_seconds). --timing: one line per
// phase, reading, the BVH's build (when there is one), the query (its time
// includes the build), writing.
// --mode hits in ranges of rows (hit_ranges): count() first, then hits() of
// each range, written in turn with global indices, so that at most
// --hits-per-chunk hits (plus one row's) are in memory. A range [i0, i1) of A
// against itself is within(A[i0, i1)) and between(A[i0, i1), A[i1, n)) (as
// within() reports a pair, between() does), merged in (a, b) order. Returns
// the rows written and adds the queries' time to `seconds`.
size_t write_seg2d_hits_in_ranges(Seg2DBackend& backend, const Seg2DQuery& q, const CommonOptions& o, double& seconds)
{
    const Accel accel = accel_of(o.accel);
    const Precision precision = precision_of(o.precision);
    auto hits_of = [&](const Seg2DQuery& range) {
        std::vector<Hit2D> hits;
        seconds += timed_query(
            backend.name(), [&](const QueryOptions& qo) { hits = backend.hits(range, qo); }, accel, nullptr, precision);
        return hits;
    };
    std::vector<uint32_t> counts;
    seconds += timed_query(
        backend.name(), [&](const QueryOptions& qo) { counts = backend.count(q, qo); }, accel, nullptr, precision);
    size_t rows = 0;
    with_output(o, [&](tools::CsvWriter& out) {
        tools::write_hits(out, {}, true);
        for (auto [begin, end] : hit_ranges(counts, o.hits_per_chunk)) {
            const std::span<const Segment2D> a = q.a.subspan(begin, end - begin);
            std::vector<Hit2D> hits;
            if (q.self) {
                std::vector<Hit2D> inside = hits_of(Seg2DQuery::within(a, q.a_rays));
                std::vector<Hit2D> after;
                if (end < q.a.size()) {
                    after = hits_of(Seg2DQuery::between(a, q.a.subspan(end), q.a_rays));
                }
                for (Hit2D& h : after) {
                    h.b += uint32_t(end - begin);
                }
                hits.resize(inside.size() + after.size());
                std::merge(inside.begin(), inside.end(), after.begin(), after.end(), hits.begin(),
                           [](const Hit2D& x, const Hit2D& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
            } else {
                hits = hits_of(Seg2DQuery::between(a, q.b, q.a_rays));
            }
            for (Hit2D& h : hits) {
                h.a += uint32_t(begin);
                h.b += q.self ? uint32_t(begin) : 0u;
            }
            tools::write_hits(out, hits, false);
            rows += hits.size();
        }
    });
    return rows;
}

int cmd_seg2d(const std::string& a_path, const std::string& b_path, const CommonOptions& options)
{
    auto t0 = std::chrono::steady_clock::now();
    std::vector<Segment2D> a = tools::read_segments2d(a_path);
    std::vector<Segment2D> b;
    if (!b_path.empty()) {
        b = tools::read_segments2d(b_path);
    }
    const double read_seconds = seconds_since(t0);
    Seg2DQuery q = b_path.empty() ? Seg2DQuery::within(a, options.rays) : Seg2DQuery::between(a, b, options.rays);
    check_pair_limit(q.pair_count(), options.mode);
    const CommonOptions o = with_backend(
        options, QuerySize{false, a.size(), b_path.empty() ? a.size() : b.size(), b_path.empty(), q.pair_count()});
    Backends backends(o);
    if (hits_in_ranges(o, q.pair_count())) {
        double seconds = 0;
        t0 = std::chrono::steady_clock::now();
        const size_t rows = write_seg2d_hits_in_ranges(backends.seg2d(o.backend), q, o, seconds);
        if (o.timing) {
            std::fprintf(stderr, "vkisect: read: %zu + %zu segments in %.3f s\n", a.size(), b.size(), read_seconds);
            report_timing(o.backend, backends.device_name(o.backend), q.pair_count(), seconds,
                          "hits (count, then ranges)");
            std::fprintf(stderr, "vkisect: queries and write: %zu rows in %.3f s\n", rows, seconds_since(t0));
        }
        return 0;
    }
    Result r = run_query(backends.seg2d(o.backend), q, o.mode, accel_of(o.accel), precision_of(o.precision));
    if (o.timing) {
        std::fprintf(stderr, "vkisect: read: %zu + %zu segments in %.3f s\n", a.size(), b.size(), read_seconds);
        if (r.stats.build_seconds > 0) {
            std::fprintf(stderr, "vkisect: %s (%s) build: BVH of %zu segments in %.3f s\n", o.backend.c_str(),
                         backends.device_name(o.backend).c_str(), q.self ? a.size() : b.size(), r.stats.build_seconds);
        }
        report_timing(o.backend, backends.device_name(o.backend), q.pair_count(), r.seconds, o.mode);
    }
    t0 = std::chrono::steady_clock::now();
    write_result(r, q, o);
    if (o.timing) {
        std::fprintf(stderr, "vkisect: write: %zu rows in %.3f s\n",
                     o.mode == "count" ? r.counts.size() : (o.mode == "pairs" ? r.kinds.size() : r.hits.size()),
                     seconds_since(t0));
    }
    return 0;
}

bool same_hit(const Hit2D& x, const Hit2D& y) { return x.a == y.a && x.b == y.b && x.kind == y.kind; }

int cmd_demo2d(const CommonOptions& o, size_t uniform_n)
{
    if (std::find(seg2d_modes.begin(), seg2d_modes.end(), o.mode) == seg2d_modes.end()) {
        throw tools::InputError("--mode " + o.mode + " is a 3D mode: add --3d");
    }
    std::vector<Segment2D> scene;
    std::vector<Segment2D> other;
    Seg2DQuery q;
    if (uniform_n == 0) {
        scene = tools::default_scene();
        q = Seg2DQuery::within(scene, o.rays);
        std::fprintf(stderr, "vkisect demo: built-in scene of %zu segments (uniform, clustered, integer lattice cases), %s, %llu pairs\n",
                     scene.size(), o.rays ? "rows as rays" : "self-intersection", static_cast<unsigned long long>(q.pair_count()));
    } else {
        scene = tools::uniform_segments(uniform_n, 1);
        other = tools::uniform_segments(uniform_n, 2);
        q = Seg2DQuery::between(scene, other, o.rays);
        std::fprintf(stderr, "vkisect demo: %zu x %zu uniform segments (unit square, length <= 0.1), %llu pairs\n",
                     uniform_n, uniform_n, static_cast<unsigned long long>(q.pair_count()));
    }
    check_pair_limit(q.pair_count(), o.mode);
    Backends backends(o);
    std::optional<Result> first = run_demo_backends<Result>(
        o, backends, q.pair_count(), "vkisect demo", [&](const std::string& name) { return run_query(backends.seg2d(name), q, o.mode); },
        [](const Result& x, const Result& y) {
            return x.counts == y.counts && x.kinds == y.kinds &&
                   std::equal(x.hits.begin(), x.hits.end(), y.hits.begin(), y.hits.end(), same_hit);
        });
    if (!first) {
        return 1;
    }
    if (o.mode == "hits" || o.mode == "closest") {
        print_hits_by_kind("vkisect demo", o.mode == "hits" ? "hits" : "closest hits", first->hits);
    }
    if (!o.output.empty()) {
        write_result(*first, q, o);
        std::fprintf(stderr, "vkisect demo: wrote %s\n", o.output.c_str());
    }
    return 0;
}

// ---- 3D: segments x triangles ----

struct SegTriResult {
    std::vector<SegTriHit> hits; // hits or closest
    std::vector<uint32_t> counts; // count or any
    std::vector<SegTriKind> kinds;
    double seconds = 0;
};

// Runs `mode` on a backend or a scene (the same five query names; a scene
// has no pairs()). With a backend, `accel` says how it finds its pairs.
template <class Queries>
SegTriResult run_segtri(Queries& queries, std::string_view backend_name, const SegTriQuery& q, const std::string& mode,
                        Accel accel, Precision precision = Precision::exact)
{
    SegTriResult r;
    auto query = [&]() -> auto {
        if constexpr (std::is_base_of_v<SegTriScene, Queries>) {
            return SceneQuery{q.segments, q.rays};
        } else {
            return q;
        }
    }();
    r.seconds = timed_query(
        backend_name,
        [&](const QueryOptions& qo) {
            if (mode == "hits") {
                r.hits = queries.hits(query, qo);
            } else if (mode == "closest") {
                r.hits = queries.closest(query, qo);
            } else if (mode == "any") {
                r.counts = queries.any(query, qo);
            } else if (mode == "count") {
                r.counts = queries.count(query, qo);
            } else if constexpr (!std::is_base_of_v<SegTriScene, Queries>) {
                r.kinds = queries.pairs(query, qo);
            }
        },
        accel, nullptr, precision);
    return r;
}

SegTriResult run_segtri(SegTriBackend& backend, const SegTriQuery& q, const std::string& mode)
{
    return run_segtri(backend, backend.name(), q, mode, Accel::automatic);
}

void write_segtri_result(const SegTriResult& r, const SegTriQuery& q, const CommonOptions& o)
{
    with_output(o, [&](tools::CsvWriter& out) {
        if (o.mode == "hits" || o.mode == "closest") {
            tools::write_segtri_hits(out, r.hits);
        } else if (o.mode == "any") {
            tools::write_counts(out, r.counts, "seg,hit");
        } else if (o.mode == "count") {
            tools::write_counts(out, r.counts, "seg,hits");
        } else {
            tools::write_segtri_pairs(out, r.kinds, q.triangles.size());
        }
    });
}

// The 3D write_seg2d_hits_in_ranges, on a backend or a scene: count() first,
// then hits() of each range of segments, written in turn with global
// segment indices.
template <class Queries>
size_t write_segtri_hits_in_ranges(Queries& queries, std::string_view backend_name, const SegTriQuery& q,
                                   const CommonOptions& o, Accel accel, double& seconds)
{
    const Precision precision = precision_of(o.precision);
    auto query_of = [&](std::span<const Segment3D> segments) {
        if constexpr (std::is_base_of_v<SegTriScene, Queries>) {
            return SceneQuery{segments, q.rays};
        } else {
            return SegTriQuery{segments, q.triangles, q.rays};
        }
    };
    std::vector<uint32_t> counts;
    seconds += timed_query(
        backend_name, [&](const QueryOptions& qo) { counts = queries.count(query_of(q.segments), qo); }, accel, nullptr,
        precision);
    size_t rows = 0;
    with_output(o, [&](tools::CsvWriter& out) {
        tools::write_segtri_hits(out, {}, true);
        for (auto [begin, end] : hit_ranges(counts, o.hits_per_chunk)) {
            std::vector<SegTriHit> hits;
            seconds += timed_query(
                backend_name,
                [&](const QueryOptions& qo) {
                    hits = queries.hits(query_of(q.segments.subspan(begin, end - begin)), qo);
                },
                accel, nullptr, precision);
            for (SegTriHit& h : hits) {
                h.seg += uint32_t(begin);
            }
            tools::write_segtri_hits(out, hits, false);
            rows += hits.size();
        }
    });
    return rows;
}

// --accel: on builds a scene (a BVH) and queries it, off tests all pairs,
// auto does what vkisect::bvh_pays_off says. --mode pairs always tests all
// pairs. --timing reports the build and the query on a line each.
int cmd_segtri(const std::string& segments_path, const std::string& mesh_path, const CommonOptions& options)
{
    std::vector<Segment3D> segments = tools::read_segments3d(segments_path);
    std::vector<Triangle3D> triangles = tools::read_triangles(mesh_path);
    SegTriQuery q{segments, triangles, options.rays};
    check_pair_limit(q.pair_count(), options.mode);
    const CommonOptions o =
        with_backend(options, QuerySize{true, segments.size(), triangles.size(), false, q.pair_count()});
    Backends backends(o);
    const bool use_bvh =
        o.mode != "pairs" && (o.accel == "on" || (o.accel == "auto" && bvh_pays_off(o.backend, segments.size(), triangles.size())));
    const bool in_ranges = hits_in_ranges(o, q.pair_count());
    SegTriResult r;
    if (use_bvh) {
        auto t0 = std::chrono::steady_clock::now();
        std::unique_ptr<SegTriScene> scene = backends.scene(o.backend, triangles);
        double build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (o.timing) {
            const SceneInfo& info = scene->info();
            std::fprintf(stderr, "vkisect: %s (%s) build: BVH of %llu triangles (%llu nodes, depth %u, %.3g MB) in %.3f s\n",
                         o.backend.c_str(), backends.device_name(o.backend).c_str(),
                         static_cast<unsigned long long>(info.triangles), static_cast<unsigned long long>(info.nodes),
                         info.depth, double(info.bytes) / 1e6, build);
        }
        if (in_ranges) {
            write_segtri_hits_in_ranges(*scene, o.backend, q, o, Accel::bvh, r.seconds);
        } else {
            r = run_segtri(*scene, o.backend, q, o.mode, Accel::bvh, precision_of(o.precision));
        }
    } else if (in_ranges) {
        write_segtri_hits_in_ranges(backends.segtri(o.backend), o.backend, q, o, Accel::all_pairs, r.seconds);
    } else {
        r = run_segtri(backends.segtri(o.backend), o.backend, q, o.mode, Accel::all_pairs, precision_of(o.precision));
    }
    if (o.timing) {
        report_timing(o.backend, backends.device_name(o.backend), q.pair_count(), r.seconds,
                      in_ranges ? "hits (count, then ranges)" : o.mode);
    }
    if (in_ranges) {
        return 0; // written range by range
    }
    write_segtri_result(r, q, o);
    return 0;
}

bool same_segtri_hit(const SegTriHit& x, const SegTriHit& y)
{
    return x.seg == y.seg && x.tri == y.tri && x.kind == y.kind && x.feature == y.feature;
}

int cmd_demo3d(const CommonOptions& o, size_t uniform_n)
{
    std::vector<Segment3D> segments;
    std::vector<Triangle3D> triangles;
    if (uniform_n == 0) {
        tools::SegTriSet scene = tools::adversarial_segtri_scene(6, 1);
        segments = std::move(scene.segments);
        triangles = std::move(scene.triangles);
        std::vector<Segment3D> aimed = tools::aimed_segments(6, 2000, 2);
        segments.insert(segments.end(), aimed.begin(), aimed.end());
        std::fprintf(stderr, "vkisect demo --3d: built-in scene of %zu segments (aimed at edges and vertices, coplanar, "
                     "points) and %zu triangles (a closed lattice cube, degenerate ones)",
                     segments.size(), triangles.size());
    } else {
        segments = tools::uniform_segments3d(uniform_n, 1);
        triangles = tools::uniform_triangles(uniform_n, 2);
        std::fprintf(stderr, "vkisect demo --3d: %zu uniform segments (unit cube, length <= 0.2) x %zu triangles (size 0.05)",
                     uniform_n, uniform_n);
    }
    SegTriQuery q{segments, triangles, o.rays};
    std::fprintf(stderr, "%s, %llu pairs\n", o.rays ? " as rays" : "", static_cast<unsigned long long>(q.pair_count()));
    check_pair_limit(q.pair_count(), o.mode);
    Backends backends(o);
    std::optional<SegTriResult> first = run_demo_backends<SegTriResult>(
        o, backends, q.pair_count(), "vkisect demo --3d",
        [&](const std::string& name) { return run_segtri(backends.segtri(name), q, o.mode); },
        [](const SegTriResult& x, const SegTriResult& y) {
            return x.counts == y.counts && x.kinds == y.kinds &&
                   std::equal(x.hits.begin(), x.hits.end(), y.hits.begin(), y.hits.end(), same_segtri_hit);
        });
    if (!first) {
        return 1;
    }
    if (o.mode == "hits" || o.mode == "closest") {
        print_hits_by_kind("vkisect demo --3d", o.mode == "hits" ? "hits" : "closest hits", first->hits);
    }
    if (!o.output.empty()) {
        write_segtri_result(*first, q, o);
        std::fprintf(stderr, "vkisect demo --3d: wrote %s\n", o.output.c_str());
    }
    return 0;
}

int cmd_info(const std::string& device)
{
    ContextOptions c;
    if (!device.empty()) {
        c.device_name = device;
    }
    std::vector<DeviceInfo> devices = Context::list_devices(c);
    std::printf("vkisect %s\n", std::string(version()).c_str());
    std::printf("Vulkan devices (%zu):\n", devices.size());
    for (size_t i = 0; i < devices.size(); ++i) {
        const DeviceInfo& d = devices[i];
        std::printf("  %zu: %s [%s] Vulkan %s%s%s%s\n", i, d.name.c_str(), to_string(d.type),
                    tools::vulkan_version_string(d.api_version).c_str(),
                    d.shader_float64 ? ", shaderFloat64" : ", no shaderFloat64 (2D exact precision: CPU backend only)",
                    d.usable ? "" : " (unusable: needs Vulkan 1.1 and a compute queue)", d.chosen ? "  <- chosen" : "");
    }
    bool any = std::any_of(devices.begin(), devices.end(), [](const DeviceInfo& d) { return d.chosen; });
    if (!any) {
        std::fprintf(stderr, "vkisect: no usable device%s\n", device.empty() ? "" : (" matches '" + device + "'").c_str());
        return 1;
    }
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    vkisect::tools::cli::CliApp cli(vkisect::version());
    if (std::optional<int> status = vkisect::tools::parse_command_line(cli.app, argc, argv)) {
        return *status;
    }

    try {
        if (cli.seg2d->parsed()) {
            return cmd_seg2d(cli.a_path, cli.b_path, cli.seg2d_options);
        }
        if (cli.segtri->parsed()) {
            return cmd_segtri(cli.segments_path, cli.mesh_path, cli.segtri_options);
        }
        if (cli.demo->parsed()) {
            return cli.demo_3d ? cmd_demo3d(cli.demo_options, cli.uniform_n) : cmd_demo2d(cli.demo_options, cli.uniform_n);
        }
        if (cli.info->parsed()) {
            return cmd_info(cli.info_device);
        }
    } catch (const tools::InputError& e) {
        std::fprintf(stderr, "vkisect: %s\n", e.what());
        return 1;
    } catch (const Error& e) {
        std::fprintf(stderr, "vkisect: %s\n", e.what());
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "vkisect: %s\n", e.what());
        return 1;
    }
    return 2;
}
