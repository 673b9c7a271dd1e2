// run_window: the interactive viewer. Each frame waits for its slot (two
// frames in flight), acquires a swapchain image, records the queries when a
// recompute is due, then the frame drawn from their buffers, and presents.
#include "example_engine.hpp" // example::check
#include "glfw_window.hpp"
#include "run_report.hpp"
#include "swapchain.hpp"
#include "view_runs.hpp"

#include <array>
#include <cstdio>
#include <tuple>

namespace vkisect::view {

using example::check;

namespace {

// One frame in flight: its command buffer, the fence its submit signals
// and the semaphore its swapchain image's acquisition signals.
struct FrameSlot {
    VkCommandBuffer cb = VK_NULL_HANDLE;
    VkFence done = VK_NULL_HANDLE;
    VkSemaphore image_available = VK_NULL_HANDLE;
};

class FrameSlots {
public:
    static constexpr size_t count = 2;

    explicit FrameSlots(ViewerDevice& device) : device_(device)
    {
        VkCommandBufferAllocateInfo alloc{};
        alloc.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO;
        alloc.commandPool = device.command_pool();
        alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
        alloc.commandBufferCount = 1;
        VkFenceCreateInfo fence{};
        fence.sType = VK_STRUCTURE_TYPE_FENCE_CREATE_INFO;
        fence.flags = VK_FENCE_CREATE_SIGNALED_BIT;
        VkSemaphoreCreateInfo semaphore{};
        semaphore.sType = VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO;
        for (FrameSlot& s : slots_) {
            check(vkAllocateCommandBuffers(device.device(), &alloc, &s.cb), "vkAllocateCommandBuffers");
            check(vkCreateFence(device.device(), &fence, nullptr, &s.done), "vkCreateFence");
            check(vkCreateSemaphore(device.device(), &semaphore, nullptr, &s.image_available), "vkCreateSemaphore");
        }
    }
    ~FrameSlots()
    {
        for (FrameSlot& s : slots_) {
            vkDestroySemaphore(device_.device(), s.image_available, nullptr);
            vkDestroyFence(device_.device(), s.done, nullptr);
            vkFreeCommandBuffers(device_.device(), device_.command_pool(), 1, &s.cb);
        }
    }
    FrameSlots(const FrameSlots&) = delete;
    FrameSlots& operator=(const FrameSlots&) = delete;

    FrameSlot& operator[](size_t i) { return slots_[i]; }

private:
    ViewerDevice& device_;
    std::array<FrameSlot, count> slots_{};
};

void toggle(SceneView& view, const ViewScene& scene, int layer)
{
    bool& on = view.layers().on[layer];
    on = !on;
    std::printf("vkisect-view: %s %s\n", layer_name(scene.three_d, layer), on ? "on" : "off");
    std::fflush(stdout);
}

} // namespace

int run_window(const ViewOptions& options, const ViewScene& scene)
{
    GlfwSession glfw; // throws NoDisplay first of all
    VulkanInstance instance(validation_wanted(options), glfw.instance_extensions());
    uint32_t presented = 0;
    {
        Window window(glfw, instance.handle(), options.size.width, options.size.height,
                      "vkisect-view: " + scene.description);
        ViewerDevice device(instance, window.surface(), options.device);
        vkisect::Context context(device.lend());
        IntersectionPass pass(device, context, scene, options.closest_only);
        VkSurfaceFormatKHR format = Swapchain::choose_format(device, window.surface());
        Renderer renderer(device, format.format, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR);
        renderer.bind(pass.sources());
        Swapchain swapchain(device, window.surface(), format, renderer, window.framebuffer_size());
        FrameSlots slots(device);
        SceneView view(scene, swapchain.extent(), options.region, options.closest_only);
        report_start(options, scene, device, view);
        std::printf("%s\n", key_help);
        std::fflush(stdout);

        bool compute_due = true;  // record the queries into the next frame
        bool in_flight = false;   // recorded, not yet finished
        bool click_pending = options.click.has_value(); // printed once the queries finished
        double click_x = options.click ? options.click->first : 0, click_y = options.click ? options.click->second : 0;
        size_t slot = 0;
        bool redraw = true; // until --frames are presented, every frame is drawn
        while (!window.should_close() && (options.frames == 0 || presented < options.frames)) {
            InputEvents in = window.poll();
            redraw = redraw || in.any() || options.frames != 0;
            for (int key : in.keys_pressed) {
                if (key == GLFW_KEY_ESCAPE || key == GLFW_KEY_Q) {
                    window.close();
                } else if (key >= GLFW_KEY_1 && key <= GLFW_KEY_4) {
                    toggle(view, scene, key - GLFW_KEY_1);
                } else if (key == GLFW_KEY_H) {
                    bool& closest_only = view.layers().closest_only;
                    closest_only = !closest_only;
                    if (closest_only && !pass.computes_closest()) {
                        // 2D computes the closest hits once they are first
                        // wanted, in the frame that first draws them.
                        pass.compute_closest();
                        compute_due = true;
                    }
                    std::printf("vkisect-view: %s\n", closest_only ? "closest hits only" : "every hit");
                } else if (key == GLFW_KEY_R) {
                    compute_due = true;
                } else if (key == GLFW_KEY_F) {
                    view.fit(view.extent());
                }
            }
            std::fflush(stdout);
            if (window.should_close()) {
                break;
            }
            view.left_drag(in.left_drag_x, in.left_drag_y);
            view.right_drag(in.right_drag_x, in.right_drag_y);
            if (in.wheel_steps != 0) {
                view.wheel(in.wheel_steps, in.cursor_x, in.cursor_y);
            }
            if (in_flight) {
                // The frame that recorded the queries has to complete first
                // (a grown hits buffer replaces the one frames draw from).
                device.wait_idle();
                IntersectionPass::Outcome outcome = pass.finish();
                in_flight = false;
                report_hits(outcome, scene);
                if (outcome.grown) {
                    renderer.bind(pass.sources());
                    compute_due = true;
                }
                redraw = true;
            }
            if (in.click) {
                click_pending = true;
                std::tie(click_x, click_y) = *in.click;
            }
            if (click_pending && !compute_due) {
                device.wait_idle();
                report_click(scene, view, pass, click_x, click_y);
                click_pending = false;
            }

            VkExtent2D size = window.framebuffer_size();
            if (size.width == 0 || size.height == 0 || (!redraw && !compute_due)) {
                window.wait(); // minimized, or nothing changed
                continue;
            }
            redraw = false;
            FrameSlot& f = slots[slot];
            check(vkWaitForFences(device.device(), 1, &f.done, VK_TRUE, UINT64_MAX), "vkWaitForFences");
            std::optional<uint32_t> image = swapchain.acquire(f.image_available);
            if (!image) {
                device.wait_idle();
                swapchain.recreate(size);
                view.resize(swapchain.extent());
                redraw = true; // the frame was not drawn: draw it on the new swapchain
                continue;
            }
            check(vkResetFences(device.device(), 1, &f.done), "vkResetFences");
            check(vkResetCommandBuffer(f.cb, 0), "vkResetCommandBuffer");
            VkCommandBufferBeginInfo begin{};
            begin.sType = VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO;
            begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
            check(vkBeginCommandBuffer(f.cb, &begin), "vkBeginCommandBuffer");
            if (compute_due) {
                pass.record(f.cb);
                compute_due = false;
                in_flight = true;
            }
            renderer.record(f.cb, swapchain.framebuffer(*image), swapchain.extent(), view.frame());
            check(vkEndCommandBuffer(f.cb), "vkEndCommandBuffer");
            const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
            VkSemaphore rendered = swapchain.rendered(*image);
            VkSubmitInfo submit{};
            submit.sType = VK_STRUCTURE_TYPE_SUBMIT_INFO;
            submit.waitSemaphoreCount = 1;
            submit.pWaitSemaphores = &f.image_available;
            submit.pWaitDstStageMask = &wait_stage;
            submit.commandBufferCount = 1;
            submit.pCommandBuffers = &f.cb;
            submit.signalSemaphoreCount = 1;
            submit.pSignalSemaphores = &rendered;
            device.submit(submit, f.done);
            bool current = swapchain.present(*image);
            ++presented;
            slot = (slot + 1) % FrameSlots::count;
            VkExtent2D now = window.framebuffer_size();
            if (!current || now.width != swapchain.extent().width || now.height != swapchain.extent().height) {
                if (now.width != 0 && now.height != 0) {
                    device.wait_idle();
                    swapchain.recreate(now);
                    view.resize(swapchain.extent());
                }
            }
        }
        device.wait_idle();
        if (in_flight) {
            report_hits(pass.finish(), scene);
        }
        std::printf("vkisect-view: presented %u frames\n", presented);
    }
    return exit_status(instance);
}

} // namespace vkisect::view
