#include "run_report.hpp"

#include "picking.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace vkisect::view {

bool validation_wanted(const ViewOptions& options)
{
    const char* env = std::getenv("VKISECT_VALIDATION");
    return options.validation || (env != nullptr && std::strcmp(env, "1") == 0);
}

void report_start(const ViewOptions& options, const ViewScene& scene, const ViewerDevice& device,
                  const SceneView& view)
{
    std::printf("vkisect-view: %s, on %s\n", scene.description.c_str(), device.name().c_str());
    if (options.verbose && !scene.three_d) {
        const ViewTransform2D& t = view.transform_2d();
        std::printf("vkisect-view: view: pixel_x = %.17g + %.17g * x, pixel_y = %.17g - %.17g * y (%ux%u)\n",
                    t.offset_x, t.scale, t.offset_y, t.scale, view.extent().width, view.extent().height);
    }
    std::fflush(stdout);
}

void report_hits(const IntersectionPass::Outcome& outcome, const ViewScene& scene)
{
    if (outcome.grown) {
        std::printf("vkisect-view: %u hits, more than the hits buffer's room for %u: computing again with room for "
                    "all\n",
                    outcome.hits, outcome.capacity);
    } else if (outcome.stored < outcome.hits) {
        std::printf("vkisect-view: %u hits, the first %u drawn (the device's largest storage buffer)\n", outcome.hits,
                    outcome.stored);
    } else {
        std::printf("vkisect-view: %u hits\n", outcome.hits);
    }
    if (outcome.closest && !outcome.grown) {
        std::printf("vkisect-view: %u closest hits (of %u %s)\n", *outcome.closest, outcome.elements,
                    scene.rays ? "rays" : "segments");
    }
    std::fflush(stdout);
}

void report_click(const ViewScene& scene, const SceneView& view, IntersectionPass& pass, double x, double y)
{
    FrameView f = view.frame();
    // 2D: the closest hits when computed; with closest hits only, the rows
    // of A are picked as drawn, up to them.
    std::vector<Hit2D> closest_2d;
    if (!scene.three_d && pass.computes_closest()) {
        closest_2d = pass.read_closest_2d();
    }
    std::optional<PickedSegment> picked =
        pick_segment(scene, f.world_to_clip, view.extent().width, view.extent().height, f.ray_reach, x, y,
                     f.layers.closest_only ? std::span<const Hit2D>(closest_2d) : std::span<const Hit2D>());
    if (!picked) {
        std::printf("vkisect-view: no segment within %g pixels of (%g, %g)\n", pick_radius_px, x, y);
    } else if (scene.three_d) {
        std::vector<SegTriHit> closest = pass.read_closest_3d();
        print_hits(stdout, scene, picked->index, pass.read_hits_3d(), closest[picked->index]);
    } else {
        const Hit2D* closest = !picked->in_b && !closest_2d.empty() ? &closest_2d[picked->index] : nullptr;
        print_hits(stdout, scene, *picked, pass.read_hits_2d(), closest);
    }
    std::fflush(stdout);
}

int exit_status(const VulkanInstance& instance)
{
    if (instance.validation_messages() != 0) {
        std::fprintf(stderr, "vkisect-view: the validation layer reported %zu messages\n",
                     instance.validation_messages());
        return 1;
    }
    return 0;
}

} // namespace vkisect::view
