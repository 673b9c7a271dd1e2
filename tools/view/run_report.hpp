// What both runs (view_runs.hpp) print and decide alike: whether validation
// is on, the scene and device, the 2D view transform (--verbose), each
// query's hit count, a clicked segment's hits, and the exit status once
// Vulkan is shut down.
#pragma once

#include "intersection_pass.hpp"
#include "scene_view.hpp"
#include "view_options.hpp"
#include "vulkan_instance.hpp"

namespace vkisect::view {

// --validation, or VKISECT_VALIDATION=1.
bool validation_wanted(const ViewOptions& options);

// "vkisect-view: SCENE on DEVICE", and with --verbose the first frame's 2D
// transform: "vkisect-view: view: pixel_x = OX + S * x, pixel_y = OY - S * y".
void report_start(const ViewOptions& options, const ViewScene& scene, const ViewerDevice& device,
                  const SceneView& view);
// "vkisect-view: N hits", or that they did not fit: computed again with
// more room, or (past the device's largest storage buffer) only some drawn;
// then, when the closest query ran (and the hits fit),
// "vkisect-view: M closest hits (of K rays)" (or "segments"): the rows of A
// (3D: segments) that hit anything.
void report_hits(const IntersectionPass::Outcome& outcome, const ViewScene& scene);
// The hits of the segment drawn nearest pixel (x, y) of `view`'s frame on
// stdout (picking.hpp), or that there is none; reads the hits back (and
// the closest hits, when computed).
void report_click(const ViewScene& scene, const SceneView& view, IntersectionPass& pass, double x, double y);
// 0, or 1 (with a line on stderr) when the validation layer reported anything.
int exit_status(const VulkanInstance& instance);

} // namespace vkisect::view
