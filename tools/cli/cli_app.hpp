// vkisect's command line (the CLI11 app of tools/cli/main.cpp): its
// subcommands, arguments and options, without running anything, so that the
// parsing can be tested and fuzzed on its own (tools/fuzz/fuzz_cli.cpp).
// Header-only, like command_line.hpp: it needs CLI11 and nothing of the
// library.
#pragma once

#include "command_line.hpp"

#include <CLI/CLI.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace vkisect::tools::cli {

struct CommonOptions {
    std::string mode = "hits";
    std::string backend = "auto"; // seg2d, segtri: auto, gpu, cpu; demo: gpu, cpu, both
    std::string output;
    std::string device;
    bool rays = false;
    bool validation = false;
    bool timing = false;
    std::string accel = "auto"; // seg2d, segtri: auto, on (a BVH), off (all pairs)
    std::string precision = "exact"; // seg2d, segtri: exact, float (QueryOptions::precision)
    uint64_t hits_per_chunk = uint64_t(1) << 24; // seg2d, segtri: --mode hits holds at most this many at a time
};

inline const std::vector<std::string> seg2d_modes = {"hits", "closest", "count", "pairs"};
inline const std::vector<std::string> segtri_modes = {"hits", "closest", "any", "count", "pairs"};

inline void add_common(CLI::App& cmd, CommonOptions& o, bool allow_both, const std::vector<std::string>& modes,
                       const char* mode_help)
{
    cmd.add_option("--mode", o.mode, mode_help)->check(CLI::IsMember(modes));
    cmd.add_option("--backend", o.backend,
                   allow_both ? "gpu, cpu, or both (compared pair for pair)"
                              : "auto (the CPU backend where the chosen Vulkan device is itself a CPU implementation, "
                                "such as lavapipe, and the query was measured to answer sooner there, or where no "
                                "device is usable; gpu otherwise), gpu or cpu")
        ->check(allow_both ? CLI::IsMember({"gpu", "cpu", "both"}) : CLI::IsMember({"auto", "gpu", "cpu"}))
        ->capture_default_str();
    cmd.add_option("-o,--output", o.output, "write the CSV here instead of stdout");
    cmd.add_option("--device", o.device, "Vulkan device name substring (default: $VKISECT_DEVICE, then the best GPU, then lavapipe)");
    cmd.add_flag("--validation", o.validation, "enable VK_LAYER_KHRONOS_validation (also VKISECT_VALIDATION=1)");
    cmd.add_flag("--timing", o.timing, "print each phase's time to stderr: the query's with pairs/s, the BVH's build on a line of its own (seg2d: also reading and writing)");
}

// --accel of seg2d and segtri.
inline void add_precision(CLI::App& cmd, CommonOptions& o, const char* notes)
{
    cmd.add_option("--precision", o.precision,
                   std::string("how kinds are decided: exact (equal to exact arithmetic on the input coordinates) "
                               "or float (the float32 formulas alone); ") +
                       notes)
        ->check(CLI::IsMember({"exact", "float"}))
        ->capture_default_str();
}

// --hits-per-chunk of seg2d and segtri.
inline void add_hits_per_chunk(CLI::App& cmd, CommonOptions& o)
{
    cmd.add_option("--hits-per-chunk", o.hits_per_chunk,
                   "--mode hits: at most this many hits in memory at a time (a count query first splits the rows "
                   "of A into ranges of at most this many hits, each queried and written in turn; a row with "
                   "more is a range of its own); the output is the same with any value")
        ->check(CLI::Range(uint64_t(1), uint64_t(1) << 40))
        ->capture_default_str();
}

inline void add_accel(CLI::App& cmd, CommonOptions& o, const char* what)
{
    cmd.add_option("--accel", o.accel,
                   std::string("how pairs are found: on (a BVH over ") + what +
                       ", built first), off (every pair), auto (the BVH where it is measured to pay off); the "
                       "output is the same with each; pairs mode tests every pair")
        ->check(CLI::IsMember({"auto", "on", "off"}))
        ->capture_default_str();
}

// What a parse fills in, with the defaults it starts from.
struct CliValues {
    CommonOptions seg2d_options;
    std::string a_path;
    std::string b_path;

    CommonOptions segtri_options;
    std::string segments_path;
    std::string mesh_path;

    CommonOptions demo_options = demo_defaults();
    bool demo_3d = false;
    size_t uniform_n = 0;

    std::string info_device;

private:
    static CommonOptions demo_defaults()
    {
        CommonOptions o;
        o.backend = "both";
        return o;
    }
};

// The app and the values its parse fills in. `version` is what --version
// prints after "vkisect ". Neither copyable nor movable (the app holds
// pointers to the values).
struct CliApp : CliValues {
    explicit CliApp(std::string_view version)
    {
        app.set_version_flag("--version", "vkisect " + std::string(version));
        app.require_subcommand(1);

        seg2d = app.add_subcommand("seg2d", "2D segments (rows x0,y0,x1,y1) of A against B, or A against itself");
        seg2d->add_option("A", a_path, "CSV of segments (or rays with --rays)")->required();
        seg2d->add_option("B", b_path, "CSV of segments; without it, A against itself (pairs i < j)");
        seg2d->add_flag("--rays", seg2d_options.rays, "rows of A are rays: origin, then a point giving the direction");
        add_common(*seg2d, seg2d_options, false, seg2d_modes,
                   "hits (every intersecting pair), closest (per A row its hit with the smallest t, ties to the "
                   "smaller b; A against itself: among every other row), count (hits per A row), pairs (kind of "
                   "every pair)");
        add_accel(*seg2d, seg2d_options, "B, or A against itself");
        add_precision(*seg2d, seg2d_options,
                      "the GPU backend needs shaderFloat64; float misjudges touches and near-parallel pairs of "
                      "non-integer input");
        add_hits_per_chunk(*seg2d, seg2d_options);

        segtri = app.add_subcommand("segtri", "3D segments (rows x0,y0,z0,x1,y1,z1) against a triangle mesh");
        segtri->add_option("SEGS", segments_path, "CSV of segments (or rays with --rays)")->required();
        segtri->add_option("MESH", mesh_path, "Wavefront OBJ (.obj: v and f, polygons fan-triangulated) or CSV of triangles (9 numbers a row)")
            ->required();
        segtri->add_flag("--rays", segtri_options.rays, "rows are rays: origin, then a point giving the direction");
        add_common(*segtri, segtri_options, false, segtri_modes,
                   "hits (every intersecting pair), closest (smallest r per segment), any (0 or 1 per segment), "
                   "count (hits per segment), pairs (kind of every pair)");
        add_accel(*segtri, segtri_options, "the mesh");
        add_precision(*segtri, segtri_options,
                      "the GPU leaves the rare pairs within its filter's bound to the host; float misses touches "
                      "and can let a segment through a closed mesh at a shared edge or vertex");
        add_hits_per_chunk(*segtri, segtri_options);

        demo = app.add_subcommand("demo", "run a built-in default scene on GPU and CPU and compare them");
        demo->add_flag("--rays", demo_options.rays, "treat the scene's rows as rays");
        demo->add_flag("--3d", demo_3d, "the 3D scene (segments x triangles) instead of the 2D one");
        demo->add_option("--uniform", uniform_n, "instead of the default scene: N uniform segments against N others "
                                                 "(with --3d: N triangles) (a benchmark)");
        add_common(*demo, demo_options, true, segtri_modes, "as for seg2d, or with --3d as for segtri");

        info = app.add_subcommand("info", "list the Vulkan devices and which one is chosen");
        info->add_option("--device", info_device, "device name substring to choose");
    }
    CliApp(const CliApp&) = delete;
    CliApp& operator=(const CliApp&) = delete;

    // Back to the state just after construction, for another parse: the
    // defaults, and nothing parsed (fuzz_cli parses many argv with one app).
    void reset()
    {
        static_cast<CliValues&>(*this) = CliValues{};
        app.clear();
    }

    CLI::App app{"vkisect: segment and ray intersections on Vulkan compute shaders"};
    CLI::App* seg2d = nullptr;
    CLI::App* segtri = nullptr;
    CLI::App* demo = nullptr;
    CLI::App* info = nullptr;
};

} // namespace vkisect::tools::cli
