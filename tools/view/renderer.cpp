#include "renderer.hpp"

#include "example_engine.hpp" // example::check
#include "palette.hpp"

#include "view_flat_frag.h"
#include "view_hits2d_vert.h"
#include "view_hits3d_vert.h"
#include "view_marker_frag.h"
#include "view_mesh_frag.h"
#include "view_mesh_vert.h"
#include "view_overlaps_vert.h"
#include "view_segments2d_vert.h"
#include "view_segments3d_vert.h"

#include <vkisect/record.hpp>
#include <vkisect/seg2d.hpp>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <cstddef>
#include <utility>

namespace vkisect::view {

using example::check;

namespace {

// shaders/view_common.glsl's push constants, byte for byte.
struct DrawConstants {
    glm::mat4 world_to_clip;
    glm::vec4 colour;
    glm::vec4 colour2;
    glm::vec2 viewport_px;
    float size_px;
    uint32_t flags;
    float ray_reach;
};
static_assert(sizeof(DrawConstants) == 116, "push constants: shaders/view_common.glsl's layout");

constexpr uint32_t flag_rays = 1;
constexpr uint32_t flag_edges = 2;
constexpr uint32_t flag_to_closest = 4;
uint32_t only_kind(uint32_t kind) { return kind << 8; }

glm::vec4 rgba(Rgba8 c) { return glm::vec4(c.r, c.g, c.b, c.a) / 255.0f; }

VkShaderModule shader_module(VkDevice device, const uint32_t* code, size_t bytes)
{
    VkShaderModuleCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO;
    info.codeSize = bytes;
    info.pCode = code;
    VkShaderModule module = VK_NULL_HANDLE;
    check(vkCreateShaderModule(device, &info, nullptr, &module), "vkCreateShaderModule");
    return module;
}

} // namespace

Renderer::Renderer(const ViewerDevice& device, VkFormat colour_format, VkImageLayout final_layout)
    : device_(device.device())
{
    VkAttachmentDescription attachments[2]{};
    attachments[0].format = colour_format;
    attachments[0].samples = VK_SAMPLE_COUNT_1_BIT;
    attachments[0].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachments[0].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    attachments[0].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[0].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[0].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachments[0].finalLayout = final_layout;
    attachments[1].format = device.depth_format();
    attachments[1].samples = VK_SAMPLE_COUNT_1_BIT;
    attachments[1].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    attachments[1].storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[1].stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
    attachments[1].stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    attachments[1].initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
    attachments[1].finalLayout = VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL;
    VkAttachmentReference colour_ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
    VkAttachmentReference depth_ref{1, VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
    VkSubpassDescription subpass{};
    subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
    subpass.colorAttachmentCount = 1;
    subpass.pColorAttachments = &colour_ref;
    subpass.pDepthStencilAttachment = &depth_ref;
    VkSubpassDependency dependencies[2]{};
    // In: the previous frame's use of the (shared) depth image and of the
    // colour image (a swapchain image's acquire semaphore waits at colour
    // attachment output) before this frame writes them.
    dependencies[0].srcSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[0].dstSubpass = 0;
    dependencies[0].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                   VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    dependencies[0].srcAccessMask = VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    dependencies[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                                   VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                                   VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
    dependencies[0].dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT |
                                    VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT |
                                    VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
    // Out: the colour image to a copy (the screenshot's readback).
    dependencies[1].srcSubpass = 0;
    dependencies[1].dstSubpass = VK_SUBPASS_EXTERNAL;
    dependencies[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
    dependencies[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
    dependencies[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
    dependencies[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
    VkRenderPassCreateInfo pass{};
    pass.sType = VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO;
    pass.attachmentCount = 2;
    pass.pAttachments = attachments;
    pass.subpassCount = 1;
    pass.pSubpasses = &subpass;
    pass.dependencyCount = 2;
    pass.pDependencies = dependencies;
    check(vkCreateRenderPass(device_, &pass, nullptr, &render_pass_), "vkCreateRenderPass");

    VkDescriptorSetLayoutBinding binding{};
    binding.binding = 0;
    binding.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    binding.descriptorCount = 1;
    binding.stageFlags = VK_SHADER_STAGE_VERTEX_BIT;
    VkDescriptorSetLayoutCreateInfo set_info{};
    set_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO;
    set_info.bindingCount = 1;
    set_info.pBindings = &binding;
    check(vkCreateDescriptorSetLayout(device_, &set_info, nullptr, &set_layout_), "vkCreateDescriptorSetLayout");
    VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(DrawConstants)};
    // Set 0: what a draw reads; set 1: the closest records, which the 2D
    // segments read to end each row of A at its closest hit.
    const VkDescriptorSetLayout set_layouts[2] = {set_layout_, set_layout_};
    VkPipelineLayoutCreateInfo layout_info{};
    layout_info.sType = VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO;
    layout_info.setLayoutCount = 2;
    layout_info.pSetLayouts = set_layouts;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    check(vkCreatePipelineLayout(device_, &layout_info, nullptr, &layout_), "vkCreatePipelineLayout");

    VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, set_count};
    VkDescriptorPoolCreateInfo pool_info{};
    pool_info.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO;
    pool_info.maxSets = set_count;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &pool_size;
    check(vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool_), "vkCreateDescriptorPool");
    std::array<VkDescriptorSetLayout, set_count> layouts;
    layouts.fill(set_layout_);
    VkDescriptorSetAllocateInfo alloc{};
    alloc.sType = VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO;
    alloc.descriptorPool = pool_;
    alloc.descriptorSetCount = set_count;
    alloc.pSetLayouts = layouts.data();
    check(vkAllocateDescriptorSets(device_, &alloc, sets_.data()), "vkAllocateDescriptorSets");

    using enum Depth;
    pipelines_[segments_2d] = make_pipeline(view_segments2d_vert, sizeof view_segments2d_vert, view_flat_frag,
                                            sizeof view_flat_frag, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, off);
    pipelines_[overlaps_2d] = make_pipeline(view_overlaps_vert, sizeof view_overlaps_vert, view_flat_frag,
                                            sizeof view_flat_frag, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, off);
    pipelines_[hits_2d] = make_pipeline(view_hits2d_vert, sizeof view_hits2d_vert, view_marker_frag,
                                        sizeof view_marker_frag, VK_PRIMITIVE_TOPOLOGY_POINT_LIST, off);
    pipelines_[mesh_3d] = make_pipeline(view_mesh_vert, sizeof view_mesh_vert, view_mesh_frag, sizeof view_mesh_frag,
                                        VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, tested);
    pipelines_[segments_3d] = make_pipeline(view_segments3d_vert, sizeof view_segments3d_vert, view_flat_frag,
                                            sizeof view_flat_frag, VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST, tested);
    pipelines_[hits_3d] = make_pipeline(view_hits3d_vert, sizeof view_hits3d_vert, view_marker_frag,
                                        sizeof view_marker_frag, VK_PRIMITIVE_TOPOLOGY_POINT_LIST, tested);
}

Renderer::~Renderer()
{
    for (VkPipeline p : pipelines_) {
        vkDestroyPipeline(device_, p, nullptr);
    }
    vkDestroyDescriptorPool(device_, pool_, nullptr);
    vkDestroyPipelineLayout(device_, layout_, nullptr);
    vkDestroyDescriptorSetLayout(device_, set_layout_, nullptr);
    vkDestroyRenderPass(device_, render_pass_, nullptr);
}

VkPipeline Renderer::make_pipeline(const uint32_t* vertex, size_t vertex_bytes, const uint32_t* fragment,
                                   size_t fragment_bytes, VkPrimitiveTopology topology, Depth depth) const
{
    VkShaderModule modules[2] = {shader_module(device_, vertex, vertex_bytes),
                                 shader_module(device_, fragment, fragment_bytes)};
    VkPipelineShaderStageCreateInfo stages[2]{};
    for (int i = 0; i < 2; ++i) {
        stages[i].sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        stages[i].stage = i == 0 ? VK_SHADER_STAGE_VERTEX_BIT : VK_SHADER_STAGE_FRAGMENT_BIT;
        stages[i].module = modules[i];
        stages[i].pName = "main";
    }
    VkPipelineVertexInputStateCreateInfo vertex_input{};
    vertex_input.sType = VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO;
    VkPipelineInputAssemblyStateCreateInfo assembly{};
    assembly.sType = VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO;
    assembly.topology = topology;
    VkPipelineViewportStateCreateInfo viewport{};
    viewport.sType = VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO;
    viewport.viewportCount = 1;
    viewport.scissorCount = 1;
    VkPipelineRasterizationStateCreateInfo raster{};
    raster.sType = VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO;
    raster.polygonMode = VK_POLYGON_MODE_FILL;
    raster.cullMode = VK_CULL_MODE_NONE;
    raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
    raster.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo multisample{};
    multisample.sType = VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO;
    multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo depth_state{};
    depth_state.sType = VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO;
    const bool tested = depth == Depth::tested;
    depth_state.depthTestEnable = tested ? VK_TRUE : VK_FALSE;
    depth_state.depthWriteEnable = tested && topology != VK_PRIMITIVE_TOPOLOGY_POINT_LIST ? VK_TRUE : VK_FALSE;
    depth_state.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
    VkPipelineColorBlendAttachmentState blend_attachment{};
    blend_attachment.colorWriteMask =
        VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
    VkPipelineColorBlendStateCreateInfo blend{};
    blend.sType = VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO;
    blend.attachmentCount = 1;
    blend.pAttachments = &blend_attachment;
    VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
    VkPipelineDynamicStateCreateInfo dynamic{};
    dynamic.sType = VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO;
    dynamic.dynamicStateCount = 2;
    dynamic.pDynamicStates = dynamic_states;
    VkGraphicsPipelineCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO;
    info.stageCount = 2;
    info.pStages = stages;
    info.pVertexInputState = &vertex_input;
    info.pInputAssemblyState = &assembly;
    info.pViewportState = &viewport;
    info.pRasterizationState = &raster;
    info.pMultisampleState = &multisample;
    info.pDepthStencilState = &depth_state;
    info.pColorBlendState = &blend;
    info.pDynamicState = &dynamic;
    info.layout = layout_;
    info.renderPass = render_pass_;
    info.subpass = 0;
    VkPipeline pipeline = VK_NULL_HANDLE;
    VkResult r = vkCreateGraphicsPipelines(device_, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
    vkDestroyShaderModule(device_, modules[0], nullptr);
    vkDestroyShaderModule(device_, modules[1], nullptr);
    check(r, "vkCreateGraphicsPipelines");
    return pipeline;
}

VkFramebuffer Renderer::make_framebuffer(VkImageView colour, VkImageView depth, VkExtent2D extent) const
{
    VkImageView views[2] = {colour, depth};
    VkFramebufferCreateInfo info{};
    info.sType = VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO;
    info.renderPass = render_pass_;
    info.attachmentCount = 2;
    info.pAttachments = views;
    info.width = extent.width;
    info.height = extent.height;
    info.layers = 1;
    VkFramebuffer framebuffer = VK_NULL_HANDLE;
    check(vkCreateFramebuffer(device_, &info, nullptr, &framebuffer), "vkCreateFramebuffer");
    return framebuffer;
}

void Renderer::bind(const DrawSources& sources)
{
    sources_ = sources;
    const VkBuffer buffers[set_count] = {sources.a,         sources.b,         sources.hits,
                                         sources.segments,  sources.triangles, sources.closest};
    std::array<VkDescriptorBufferInfo, set_count> infos{};
    std::array<VkWriteDescriptorSet, set_count> writes{};
    uint32_t n = 0;
    for (uint32_t i = 0; i < set_count; ++i) {
        if (buffers[i] == VK_NULL_HANDLE) {
            continue;
        }
        infos[n] = {buffers[i], 0, VK_WHOLE_SIZE};
        writes[n].sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
        writes[n].dstSet = sets_[i];
        writes[n].dstBinding = 0;
        writes[n].descriptorCount = 1;
        writes[n].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[n].pBufferInfo = &infos[n];
        ++n;
    }
    vkUpdateDescriptorSets(device_, n, writes.data(), 0, nullptr);
}

void Renderer::record(VkCommandBuffer cb, VkFramebuffer framebuffer, VkExtent2D extent, const FrameView& view) const
{
    VkClearValue clears[2]{};
    glm::vec4 bg = rgba(palette::background);
    clears[0].color = {{bg.r, bg.g, bg.b, bg.a}};
    clears[1].depthStencil = {1.0f, 0};
    VkRenderPassBeginInfo begin{};
    begin.sType = VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO;
    begin.renderPass = render_pass_;
    begin.framebuffer = framebuffer;
    begin.renderArea = {{0, 0}, extent};
    begin.clearValueCount = 2;
    begin.pClearValues = clears;
    vkCmdBeginRenderPass(cb, &begin, VK_SUBPASS_CONTENTS_INLINE);
    VkViewport viewport{0, 0, float(extent.width), float(extent.height), 0, 1};
    VkRect2D scissor{{0, 0}, extent};
    vkCmdSetViewport(cb, 0, 1, &viewport);
    vkCmdSetScissor(cb, 0, 1, &scissor);

    // Binds pipeline p and set s with these constants; the caller draws.
    auto use = [&](Pipeline p, Set s, Rgba8 colour, Rgba8 colour2, float size_px, uint32_t flags) {
        DrawConstants c{view.world_to_clip,
                        rgba(colour),
                        rgba(colour2),
                        glm::vec2(extent.width, extent.height),
                        size_px,
                        flags,
                        view.ray_reach};
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, pipelines_[p]);
        const VkDescriptorSet bound[2] = {sets_[s], sets_[set_closest]};
        vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, p == segments_2d ? 2 : 1, bound, 0,
                                nullptr);
        vkCmdPushConstants(cb, layout_, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof c, &c);
    };
    const DrawSources& src = sources_;
    const Layers& on = view.layers;
    const DrawStyle& style = view.style;
    const VkDeviceSize counter_draw = offsetof(HitCounter, vertex_count); // the counter's VkDrawIndirectCommand
    const uint32_t draw_stride = sizeof(VkDrawIndirectCommand);
    if (!src.three_d) {
        // Closest hits only: A's rows end at their closest hit, whose
        // markers (one record per row) replace every hit's.
        const bool closest = on.closest_only;
        if (on.on[0] && src.a_count > 0) {
            use(segments_2d, set_a, palette::segments_a, palette::segments_a, style.line_px,
                (src.rays ? flag_rays : 0u) | (closest ? flag_to_closest : 0u));
            vkCmdDraw(cb, 6 * src.a_count, 1, 0, 0);
        }
        if (on.on[1] && !src.self && src.b_count > 0) {
            use(segments_2d, set_b, palette::segments_b, palette::segments_b, style.line_px, 0u);
            vkCmdDraw(cb, 6 * src.b_count, 1, 0, 0);
        }
        if (on.on[2] && !closest) {
            use(overlaps_2d, set_hits, palette::overlap_band, palette::overlap_band, style.overlap_px, 0u);
            vkCmdDrawIndirect(cb, src.overlap_draw, 0, 1, draw_stride);
        }
        if (on.on[3] && (!closest || src.a_count > 0)) {
            const std::pair<Kind2D, Rgba8> kinds[] = {
                {Kind2D::cross, palette::hit_cross}, {Kind2D::touch, palette::hit_touch},
                {Kind2D::overlap, palette::hit_overlap}};
            for (auto [kind, colour] : kinds) {
                use(hits_2d, closest ? set_closest : set_hits, colour, palette::marker_rim, style.marker_px,
                    only_kind(uint32_t(kind)));
                if (closest) {
                    vkCmdDraw(cb, src.a_count, 1, 0, 0);
                } else {
                    vkCmdDrawIndirect(cb, src.hit_counter, counter_draw, 1, draw_stride);
                }
            }
        }
    } else {
        if (on.on[0] && src.triangle_count > 0) {
            use(mesh_3d, set_triangles, palette::mesh, palette::mesh_edge, 0.0f, on.on[1] ? flag_edges : 0u);
            vkCmdDraw(cb, 3 * src.triangle_count, 1, 0, 0);
        }
        if (on.on[2] && src.segment_count > 0) {
            use(segments_3d, set_segments, palette::segments_3d, palette::segments_3d, style.line_px,
                src.rays ? flag_rays : 0u);
            vkCmdDraw(cb, 6 * src.segment_count, 1, 0, 0);
        }
        if (on.on[3]) {
            if (!on.closest_only) {
                use(hits_3d, set_hits, palette::hit_3d, palette::marker_rim, style.marker_px, 0u);
                vkCmdDrawIndirect(cb, src.hit_counter, counter_draw, 1, draw_stride);
            }
            if (src.segment_count > 0) {
                use(hits_3d, set_closest, palette::closest_hit, palette::marker_rim, style.closest_px, 0u);
                vkCmdDraw(cb, src.segment_count, 1, 0, 0);
            }
        }
    }
    vkCmdEndRenderPass(cb);
}

} // namespace vkisect::view
