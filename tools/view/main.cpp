// vkisect-view: segments, triangles and their intersections, computed by
// vkisect on the GPU and drawn from its buffers on the same device.
//
//   vkisect-view [--3d] [--rays]                          the built-in 2D (or 3D) scene
//   vkisect-view --visibility                             the built-in 2D ray-casting scene
//   vkisect-view seg2d A.csv [B.csv] [--rays]
//   vkisect-view segtri SEGS.csv MESH.obj|TRIS.csv [--rays]
//   options: --closest, --screenshot OUT.png [--size WxH] | --frames N, --device NAME, --validation, --verbose
//
// Exit status 0 on success, 1 on an error (a bad file: its name and line; no
// display; a validation message), 2 on bad usage.
#include "command_line.hpp"
#include "view_options.hpp"
#include "view_runs.hpp"
#include "view_scene.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <regex>

namespace {

using namespace vkisect::view;

// "WxH" with both sides from 1 to 16384.
std::string parse_size(const std::string& text, VkExtent2D& size)
{
    std::smatch m;
    static const std::regex pattern("([0-9]{1,5})x([0-9]{1,5})");
    if (!std::regex_match(text, m, pattern)) {
        return "--size takes WIDTHxHEIGHT, e.g. 1024x768, not '" + text + "'";
    }
    unsigned long w = std::stoul(m[1]), h = std::stoul(m[2]);
    if (w < 1 || h < 1 || w > 16384 || h > 16384) {
        return "--size " + text + ": each side must be 1 to 16384 pixels";
    }
    size = {uint32_t(w), uint32_t(h)};
    return {};
}

// "X0,Y0,X1,Y1": a rectangle of positive width and height.
std::string parse_region(const std::string& text, std::optional<Bounds2D>& region)
{
    double v[4];
    char tail = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &v[3], &tail) != 4 ||
        !std::all_of(v, v + 4, [](double x) { return std::isfinite(x); }) || v[2] <= v[0] || v[3] <= v[1]) {
        return "--region takes X0,Y0,X1,Y1 with X0 < X1 and Y0 < Y1, e.g. 0,0,1,1, not '" + text + "'";
    }
    Bounds2D box;
    box.add(v[0], v[1]);
    box.add(v[2], v[3]);
    region = box;
    return {};
}

// "X,Y": a pixel position.
std::string parse_click(const std::string& text, std::optional<std::pair<double, double>>& click)
{
    double x = 0, y = 0;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%lf,%lf%c", &x, &y, &tail) != 2 || !std::isfinite(x) || !std::isfinite(y)) {
        return "--click takes the pixel X,Y, e.g. 200,150, not '" + text + "'";
    }
    click = std::make_pair(x, y);
    return {};
}

} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"vkisect-view: segments, triangles and their intersections, computed by vkisect on the GPU and "
                 "drawn from its buffers on the same Vulkan device"};
    app.footer(std::string("Without seg2d or segtri: the built-in 2D scene (the CLI demo's), with --3d a lattice "
                           "cube crossed by segments, or with --visibility 720 rays from one point cast against the "
                           "walls of a room (closest hits only).\nIn the window, ") +
               key_help + ".\n");
    app.fallthrough();

    ViewOptions options;
    bool three_d = false;
    bool visibility = false;
    bool rays = false;
    std::string screenshot, size_text, region_text, click_text, device;
    app.add_flag("--3d", three_d, "the built-in 3D scene instead of the 2D one");
    app.add_flag("--visibility", visibility,
                 "the built-in 2D visibility scene: rays from one point against the walls of a room, each drawn up to "
                 "the first wall it meets");
    app.add_flag("--closest", options.closest_only,
                 "start with closest hits only (key H): each segment's or ray's first hit (2D: the rows of A drawn up "
                 "to it, rays that hit nothing to the view's edge)");
    app.add_flag("--rays", rays, "rows of A (2D) or the segments (3D) are rays: origin, then a point on the ray");
    app.add_option("--screenshot", screenshot, "render one frame off-screen (no window, no display) into this PNG");
    app.add_option("--size", size_text, "the screenshot's (or the window's first) size WxH, default 1024x768");
    app.add_option("--region", region_text, "2D: show this world rectangle X0,Y0,X1,Y1 (default: the whole scene)");
    app.add_option("--click", click_text, "once the hits are computed, print those of the segment drawn at pixel X,Y "
                                          "(as a click does)");
    app.add_option("--frames", options.frames, "window: exit after presenting N frames");
    app.add_option("--device", device, "Vulkan device name substring (default: $VKISECT_DEVICE, then the best GPU)");
    app.add_flag("--validation", options.validation,
                 "enable VK_LAYER_KHRONOS_validation (also VKISECT_VALIDATION=1); any message fails the run");
    app.add_flag("--verbose", options.verbose, "also print the 2D view transform: pixel_x = OX + S x, pixel_y = OY - S y");

    std::string a_path, b_path, segments_path, mesh_path;
    CLI::App* seg2d = app.add_subcommand("seg2d", "2D segments (CSV rows x0,y0,x1,y1) of A against B, or A against itself");
    seg2d->add_option("A", a_path, "CSV of segments (or rays with --rays)")->required();
    seg2d->add_option("B", b_path, "CSV of segments; without it, A against itself");
    CLI::App* segtri = app.add_subcommand("segtri", "3D segments (CSV rows x0,y0,z0,x1,y1,z1) against a triangle mesh");
    segtri->add_option("SEGS", segments_path, "CSV of segments (or rays with --rays)")->required();
    segtri->add_option("MESH", mesh_path, "Wavefront OBJ (.obj) or CSV of triangles (9 numbers a row)")->required();
    app.require_subcommand(0, 1);

    if (std::optional<int> status = vkisect::tools::parse_command_line(app, argc, argv)) {
        return *status;
    }
    if (!size_text.empty()) {
        if (std::string error = parse_size(size_text, options.size); !error.empty()) {
            std::fprintf(stderr, "vkisect-view: %s\n", error.c_str());
            return 2;
        }
    }
    if (!region_text.empty()) {
        if (std::string error = parse_region(region_text, options.region); !error.empty()) {
            std::fprintf(stderr, "vkisect-view: %s\n", error.c_str());
            return 2;
        }
    }
    if (!click_text.empty()) {
        if (std::string error = parse_click(click_text, options.click); !error.empty()) {
            std::fprintf(stderr, "vkisect-view: %s\n", error.c_str());
            return 2;
        }
    }
    if (!screenshot.empty()) {
        options.screenshot = screenshot;
        if (options.frames != 0) {
            std::fprintf(stderr, "vkisect-view: --frames is for the window; --screenshot renders one frame\n");
            return 2;
        }
    }
    if (!device.empty()) {
        options.device = device;
    }
    if (three_d && (seg2d->parsed() || segtri->parsed())) {
        std::fprintf(stderr, "vkisect-view: --3d picks the built-in 3D scene; it takes no files\n");
        return 2;
    }
    if (visibility && (three_d || seg2d->parsed() || segtri->parsed())) {
        std::fprintf(stderr, "vkisect-view: --visibility picks the built-in visibility scene; it takes no files "
                             "and no --3d\n");
        return 2;
    }
    if (visibility) {
        options.closest_only = true;
    }

    try {
        ViewScene scene = seg2d->parsed()    ? load_seg2d_scene(a_path, b_path, rays)
                          : segtri->parsed() ? load_segtri_scene(segments_path, mesh_path, rays)
                          : three_d          ? default_scene_3d(rays)
                          : visibility       ? visibility_scene()
                                             : default_scene_2d(rays);
        return options.screenshot ? run_screenshot(options, scene) : run_window(options, scene);
    } catch (const std::exception& e) {
        // A bad file (tools::InputError: "PATH:LINE: ..."), no display
        // (NoDisplay), a Vulkan failure (vkisect::Error, std::runtime_error).
        std::fprintf(stderr, "vkisect-view: %s\n", e.what());
    }
    return 1;
}
