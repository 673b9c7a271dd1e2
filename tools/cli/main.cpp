// vkisect: command-line front end.
//
//   vkisect seg2d A.csv [B.csv] [--rays] [--mode hits|count|pairs] [--backend gpu|cpu] [-o OUT.csv]
//   vkisect demo [--mode ...] [--backend gpu|cpu|both] [-o OUT.csv]
//   vkisect info
//
// Exit status 0 on success, 1 on an error (message on stderr), 2 on bad usage.
#include "csv_input.hpp"
#include "csv_output.hpp"
#include "scenes.hpp"

#include <vkisect/vkisect.hpp>

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>

namespace {

using namespace vkisect;

struct CommonOptions {
    std::string mode = "hits";
    std::string backend = "gpu";
    std::string output;
    std::string device;
    bool rays = false;
    bool validation = false;
    bool timing = false;
};

// Pairs mode lists every pair; beyond this the output is not useful as CSV.
constexpr uint64_t max_listed_pairs = 100'000'000;

void add_common(CLI::App& cmd, CommonOptions& o, bool allow_both)
{
    cmd.add_option("--mode", o.mode, "hits (every intersecting pair), count (hits per A row), pairs (kind of every pair)")
        ->check(CLI::IsMember({"hits", "count", "pairs"}));
    cmd.add_option("--backend", o.backend, allow_both ? "gpu, cpu, or both (compared pair for pair)" : "gpu or cpu")
        ->check(allow_both ? CLI::IsMember({"gpu", "cpu", "both"}) : CLI::IsMember({"gpu", "cpu"}));
    cmd.add_option("-o,--output", o.output, "write the CSV here instead of stdout");
    cmd.add_option("--device", o.device, "Vulkan device name substring (default: $VKISECT_DEVICE, then the best GPU, then lavapipe)");
    cmd.add_flag("--validation", o.validation, "enable VK_LAYER_KHRONOS_validation (also VKISECT_VALIDATION=1)");
    cmd.add_flag("--timing", o.timing, "print the query time and pairs/s to stderr");
}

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

class Backends {
public:
    explicit Backends(const CommonOptions& o) : options_(o) {}
    Seg2DBackend& get(const std::string& name)
    {
        if (name == "cpu") {
            if (!cpu_) {
                cpu_ = make_cpu_seg2d();
            }
            return *cpu_;
        }
        if (!gpu_) {
            ContextOptions c;
            if (!options_.device.empty()) {
                c.device_name = options_.device;
            }
            if (options_.validation) {
                c.validation = true;
            }
            context_ = std::make_unique<Context>(c);
            gpu_ = make_gpu_seg2d(*context_);
        }
        return *gpu_;
    }
    std::string device_name(const std::string& name) const
    {
        return name == "cpu" ? "C++ reference" : (context_ ? context_->device().name : "?");
    }

private:
    const CommonOptions& options_;
    std::unique_ptr<Context> context_;
    std::unique_ptr<Seg2DBackend> gpu_;
    std::unique_ptr<Seg2DBackend> cpu_;
};

struct Result {
    std::vector<Hit2D> hits;
    std::vector<uint32_t> counts;
    std::vector<Kind2D> kinds;
    double seconds = 0;
};

Result run_query(Seg2DBackend& backend, const Seg2DQuery& q, const std::string& mode)
{
    QueryOptions qo;
    qo.progress = terminal_progress(backend.name() == "gpu" ? "vkisect gpu" : "vkisect cpu");
    Result r;
    auto t0 = std::chrono::steady_clock::now();
    if (mode == "hits") {
        r.hits = backend.hits(q, qo);
    } else if (mode == "count") {
        r.counts = backend.count(q, qo);
    } else {
        r.kinds = backend.pairs(q, qo);
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

void write_result(const Result& r, const Seg2DQuery& q, const CommonOptions& o)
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
        if (o.mode == "hits") {
            tools::write_hits(out, r.hits);
        } else if (o.mode == "count") {
            tools::write_counts(out, r.counts);
        } else {
            tools::write_pairs(out, r.kinds, q);
        }
        out.flush();
    }
    if (file != stdout && std::fclose(file) != 0) {
        throw tools::InputError(o.output + ": write failed: " + std::strerror(errno));
    }
}

void report_timing(const std::string& backend, const std::string& device, const Seg2DQuery& q, const Result& r,
                   const std::string& mode)
{
    double pairs = double(q.pair_count());
    std::fprintf(stderr, "vkisect: %s (%s) %s: %.4g pairs in %.3f s = %.3g pairs/s\n", backend.c_str(), device.c_str(),
                 mode.c_str(), pairs, r.seconds, r.seconds > 0 ? pairs / r.seconds : 0.0);
}

void check_pair_limit(const Seg2DQuery& q, const std::string& mode)
{
    if (mode == "pairs" && q.pair_count() > max_listed_pairs) {
        throw tools::InputError("--mode pairs lists every pair, and this query has " + std::to_string(q.pair_count()) +
                                " (limit " + std::to_string(max_listed_pairs) + "); use --mode hits or count");
    }
}

int cmd_seg2d(const std::string& a_path, const std::string& b_path, const CommonOptions& o)
{
    std::vector<Segment2D> a = tools::read_segments2d(a_path);
    std::vector<Segment2D> b;
    if (!b_path.empty()) {
        b = tools::read_segments2d(b_path);
    }
    Seg2DQuery q = b_path.empty() ? Seg2DQuery::within(a, o.rays) : Seg2DQuery::between(a, b, o.rays);
    check_pair_limit(q, o.mode);
    Backends backends(o);
    Result r = run_query(backends.get(o.backend), q, o.mode);
    if (o.timing) {
        report_timing(o.backend, backends.device_name(o.backend), q, r, o.mode);
    }
    write_result(r, q, o);
    return 0;
}

bool same_hit(const Hit2D& x, const Hit2D& y) { return x.a == y.a && x.b == y.b && x.kind == y.kind; }

int cmd_demo(const CommonOptions& o, size_t uniform_n)
{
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
    check_pair_limit(q, o.mode);
    Backends backends(o);
    std::vector<std::string> names = o.backend == "both" ? std::vector<std::string>{"gpu", "cpu"}
                                                           : std::vector<std::string>{o.backend};
    std::vector<Result> results;
    for (const std::string& name : names) {
        Seg2DBackend& backend = backends.get(name);
        results.push_back(run_query(backend, q, o.mode));
        report_timing(name, backends.device_name(name), q, results.back(), o.mode);
    }
    const Result& first = results.front();
    if (o.mode == "hits") {
        std::map<Kind2D, size_t> by_kind;
        for (const Hit2D& h : first.hits) {
            ++by_kind[h.kind];
        }
        std::fprintf(stderr, "vkisect demo: %zu hits:", first.hits.size());
        for (auto [kind, n] : by_kind) {
            std::fprintf(stderr, " %zu %s", n, std::string(to_string(kind)).c_str());
        }
        std::fprintf(stderr, "\n");
    }
    if (results.size() == 2) {
        const Result& second = results[1];
        bool same = first.counts == second.counts && first.kinds == second.kinds &&
                    std::equal(first.hits.begin(), first.hits.end(), second.hits.begin(), second.hits.end(), same_hit);
        std::fprintf(stderr, "vkisect demo: gpu and cpu results %s\n", same ? "agree pair for pair" : "DIFFER");
        if (!same) {
            return 1;
        }
    }
    if (!o.output.empty()) {
        write_result(first, q, o);
        std::fprintf(stderr, "vkisect demo: wrote %s\n", o.output.c_str());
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
    std::printf("Vulkan devices (%zu):\n", devices.size());
    for (size_t i = 0; i < devices.size(); ++i) {
        const DeviceInfo& d = devices[i];
        std::printf("  %zu: %s [%s] Vulkan %u.%u.%u%s%s\n", i, d.name.c_str(), to_string(d.type),
                    VK_API_VERSION_MAJOR(d.api_version), VK_API_VERSION_MINOR(d.api_version),
                    VK_API_VERSION_PATCH(d.api_version), d.usable ? "" : " (unusable: needs Vulkan 1.1 and a compute queue)",
                    d.chosen ? "  <- chosen" : "");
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
    CLI::App app{"vkisect: segment and ray intersections on Vulkan compute shaders"};
    app.require_subcommand(1);

    CommonOptions seg2d_options;
    std::string a_path;
    std::string b_path;
    CLI::App* seg2d = app.add_subcommand("seg2d", "2D segments (rows x0,y0,x1,y1) of A against B, or A against itself");
    seg2d->add_option("A", a_path, "CSV of segments (or rays with --rays)")->required();
    seg2d->add_option("B", b_path, "CSV of segments; without it, A against itself (pairs i < j)");
    seg2d->add_flag("--rays", seg2d_options.rays, "rows of A are rays: origin, then a point giving the direction");
    add_common(*seg2d, seg2d_options, false);

    CommonOptions demo_options;
    demo_options.backend = "both";
    CLI::App* demo = app.add_subcommand("demo", "run the built-in default scene on GPU and CPU and compare them");
    demo->add_flag("--rays", demo_options.rays, "treat the scene's rows as rays");
    size_t uniform_n = 0;
    demo->add_option("--uniform", uniform_n, "instead of the default scene: N uniform segments against N others (a benchmark)");
    add_common(*demo, demo_options, true);

    std::string info_device;
    CLI::App* info = app.add_subcommand("info", "list the Vulkan devices and which one is chosen");
    info->add_option("--device", info_device, "device name substring to choose");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }

    try {
        if (seg2d->parsed()) {
            return cmd_seg2d(a_path, b_path, seg2d_options);
        }
        if (demo->parsed()) {
            return cmd_demo(demo_options, uniform_n);
        }
        if (info->parsed()) {
            return cmd_info(info_device);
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
