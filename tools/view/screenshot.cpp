// run_screenshot: one frame off-screen, written as PNG.
#include "offscreen_frame.hpp"
#include "png_file.hpp"
#include "run_report.hpp"
#include "view_runs.hpp"

#include <cstdio>

namespace vkisect::view {

int run_screenshot(const ViewOptions& options, const ViewScene& scene)
{
    VulkanInstance instance(validation_wanted(options), {}); // no window system: no surface extension
    {
        ViewerDevice device(instance, VK_NULL_HANDLE, options.device);
        vkisect::Context context(device.lend());
        IntersectionPass pass(device, context, scene, options.closest_only);
        Renderer renderer(device, OffscreenFrame::colour_format, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
        OffscreenFrame target(device, renderer, options.size);
        SceneView view(scene, options.size, options.region, options.closest_only);
        report_start(options, scene, device, view);
        // One submit: the queries, the frame drawn from their buffers, the
        // image's copy to the host. Again when the hits did not fit.
        for (;;) {
            renderer.bind(pass.sources());
            VkCommandBuffer cb = device.begin_commands();
            pass.record(cb);
            renderer.record(cb, target.framebuffer(), target.extent(), view.frame());
            target.record_readback(cb);
            device.submit_and_wait(cb);
            IntersectionPass::Outcome outcome = pass.finish();
            report_hits(outcome, scene);
            if (!outcome.grown) {
                break;
            }
        }
        if (options.click) {
            report_click(scene, view, pass, options.click->first, options.click->second);
        }
        write_png(*options.screenshot, target.extent().width, target.extent().height, target.pixels());
        std::printf("vkisect-view: wrote %s (%ux%u)\n", options.screenshot->c_str(), target.extent().width,
                    target.extent().height);
    }
    return exit_status(instance);
}

} // namespace vkisect::view
