// Draws a frame of the scene from the device buffers (DrawSources) into a
// framebuffer: the same render pass, pipelines and draw recording serve the
// window's swapchain images and the off-screen screenshot; only the colour
// image's format and final layout differ.
//
// Every draw reads vkisect's layouts (vkisect/record.hpp) from storage
// buffers in its vertex shader (tools/view/shaders): segments as
// screen-space quads, the mesh flat-shaded with edges, hit markers as point
// sprites drawn with vkCmdDrawIndirect from the HitCounter (byte offset 4:
// one vertex per stored hit), 2D overlap bands instanced from the overlap
// draw command, closest hits one vertex per segment (3D) or row of A (2D,
// whose rows then end at that hit: the segments' vertex shader reads the
// closest records too).
#pragma once

#include "draw_sources.hpp"
#include "frame_view.hpp"
#include "viewer_device.hpp"

#include <vulkan/vulkan.h>

#include <array>

namespace vkisect::view {

class Renderer {
public:
    // `final_layout`: the colour image's layout after the pass
    // (PRESENT_SRC_KHR for a swapchain, TRANSFER_SRC_OPTIMAL for a copy).
    Renderer(const ViewerDevice& device, VkFormat colour_format, VkImageLayout final_layout);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    VkRenderPass render_pass() const { return render_pass_; }
    // A framebuffer of this render pass (the caller destroys it).
    VkFramebuffer make_framebuffer(VkImageView colour, VkImageView depth, VkExtent2D extent) const;

    // Points the draws at `sources`. Call before the first record(), and
    // again when the sources change, while no recorded frame is in flight.
    void bind(const DrawSources& sources);

    // The render pass over `framebuffer` (cleared to palette::background)
    // with the draws of `view`'s layers. The sources' writes must be visible
    // to DRAW_INDIRECT and VERTEX_SHADER reads (IntersectionPass::record's
    // last barrier).
    void record(VkCommandBuffer cb, VkFramebuffer framebuffer, VkExtent2D extent, const FrameView& view) const;

private:
    enum Pipeline { segments_2d, overlaps_2d, hits_2d, mesh_3d, segments_3d, hits_3d, pipeline_count };
    enum Set { set_a, set_b, set_hits, set_segments, set_triangles, set_closest, set_count };

    // 3D pipelines test depth (and write it, except for point sprites); 2D ones draw in order.
    enum class Depth { off, tested };
    VkPipeline make_pipeline(const uint32_t* vertex, size_t vertex_bytes, const uint32_t* fragment,
                             size_t fragment_bytes, VkPrimitiveTopology topology, Depth depth) const;

    VkDevice device_ = VK_NULL_HANDLE;
    VkRenderPass render_pass_ = VK_NULL_HANDLE;
    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout layout_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    std::array<VkDescriptorSet, set_count> sets_{};
    std::array<VkPipeline, pipeline_count> pipelines_{};
    DrawSources sources_;
};

} // namespace vkisect::view
