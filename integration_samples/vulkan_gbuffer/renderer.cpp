// renderer.cpp - see renderer.hpp. Reads top to bottom: resources, descriptor sets, pipelines,
// one frame (barriers between the passes), timestamps, read-back, teardown.
#include "renderer.hpp"

#include "scene.hpp"

#include "gbuffer_layout.h"

#include <algorithm>
#include <fstream>
#include <iterator>

namespace vgb {

namespace {
constexpr uint32_t kGroup = 8;  // compute workgroups are 8 x 8 pixels (passes.h)
constexpr VkFormat kTargetFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
static_assert(VGB_GBUFFER_PLANES == 5, "one colour target per G-buffer plane");
}  // namespace

const char* pass_name(int pass) {
    static const char* names[kPassCount] = {"gbuffer", "initial", "temporal", "spatial", "shade", "reference"};
    return pass >= 0 && pass < kPassCount ? names[pass] : "?";
}

bool Renderer::is_ping_pong(uint32_t b) {
    return (b >= VGB_B_GBUFFER && b < VGB_B_GBUFFER + VGB_GBUFFER_PLANES) || b == VGB_B_LOBES || b == VGB_B_RESERVOIRS;
}

// ---- resources ----------------------------------------------------------------------------------

Renderer::Renderer(Context& ctx, const RendererConfig& cfg) : ctx_(ctx), cfg_(cfg) {
    pixels_ = cfg.width * cfg.height;
    const VkDeviceSize px = pixels_;
    // Per-pixel buffers (bytes per pixel in per_pixel_buffers()).
    for (uint32_t p = 0; p < VGB_GBUFFER_PLANES; ++p) ensure_buffer(VGB_B_GBUFFER + p, px * 16);
    ensure_buffer(VGB_B_INITIAL, px * sizeof(PdfsimPackedReservoir));
    ensure_buffer(VGB_B_ESTIMATOR, px * 16);
    ensure_buffer(VGB_B_TEMPORAL, px * sizeof(PdfsimPackedReservoir));
    ensure_buffer(VGB_B_LOBES, px * sizeof(PdfsimPackedLobeState));
    ensure_buffer(VGB_B_RESERVOIRS, px * sizeof(PdfsimPackedReservoir));
    ensure_buffer(VGB_B_BEAUTY, px * 16);
    ensure_buffer(VGB_B_DEBUG, px * 16 * VGB_DEBUG_PLANES);
    ensure_buffer(VGB_B_REFERENCE, px * 32);
    // The frame constants are written by the host before every submission.
    buffers_[VGB_B_FRAME][0] = ctx_.create_buffer(sizeof(VgbFrameConstants), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    // History starts empty: zero reservoirs and lobe states unpack as "no sample" (reservoir.h,
    // direction_estimator.h), and the first frame has no valid history anyway.
    VkCommandBuffer cmd = ctx_.begin_commands();
    for (uint32_t b = 0; b < VGB_BINDING_COUNT; ++b)
        for (Buffer& buf : buffers_[b])
            if (buf.buffer && !buf.mapped) vkCmdFillBuffer(cmd, buf.buffer, 0, VK_WHOLE_SIZE, 0);
    ctx_.submit_and_wait(cmd);

    for (Image& t : gbuffer_targets_)
        t = ctx_.create_image(cfg.width, cfg.height, kTargetFormat,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
    depth_ = ctx_.create_image(cfg.width, cfg.height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                               VK_IMAGE_ASPECT_DEPTH_BIT);

    // ---- one descriptor set layout for every pass; two sets (the ping-pong halves swapped) ----
    std::vector<VkDescriptorSetLayoutBinding> bindings(VGB_BINDING_COUNT);
    for (uint32_t b = 0; b < VGB_BINDING_COUNT; ++b)
        bindings[b] = {b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT | VK_SHADER_STAGE_VERTEX_BIT |
                                                                  VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    VkDescriptorSetLayoutCreateInfo lci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    lci.bindingCount = VGB_BINDING_COUNT;
    lci.pBindings = bindings.data();
    VGB_VK(vkCreateDescriptorSetLayout(ctx_.device, &lci, nullptr, &set_layout_));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    plci.setLayoutCount = 1;
    plci.pSetLayouts = &set_layout_;
    VGB_VK(vkCreatePipelineLayout(ctx_.device, &plci, nullptr, &pipeline_layout_));
    VkDescriptorPoolSize ps{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 2 * VGB_BINDING_COUNT};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpci.maxSets = 2;
    dpci.poolSizeCount = 1;
    dpci.pPoolSizes = &ps;
    VGB_VK(vkCreateDescriptorPool(ctx_.device, &dpci, nullptr, &pool_));
    std::array<VkDescriptorSetLayout, 2> layouts{set_layout_, set_layout_};
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool_;
    ai.descriptorSetCount = 2;
    ai.pSetLayouts = layouts.data();
    VGB_VK(vkAllocateDescriptorSets(ctx_.device, &ai, sets_.data()));

    if (ctx_.timestamps) {
        VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        qci.queryType = VK_QUERY_TYPE_TIMESTAMP;
        qci.queryCount = 2 * kPassCount;
        VGB_VK(vkCreateQueryPool(ctx_.device, &qci, nullptr, &queries_));
    }
    create_pipelines();
    pass_ms.fill(-1.0);
}

Renderer::~Renderer() {
    vkDeviceWaitIdle(ctx_.device);
    for (VkPipeline p : compute_)
        if (p) vkDestroyPipeline(ctx_.device, p, nullptr);
    if (raster_) vkDestroyPipeline(ctx_.device, raster_, nullptr);
    if (queries_) vkDestroyQueryPool(ctx_.device, queries_, nullptr);
    vkDestroyDescriptorPool(ctx_.device, pool_, nullptr);
    vkDestroyPipelineLayout(ctx_.device, pipeline_layout_, nullptr);
    vkDestroyDescriptorSetLayout(ctx_.device, set_layout_, nullptr);
    for (Image& t : gbuffer_targets_) ctx_.destroy(t);
    ctx_.destroy(depth_);
    for (auto& pair : buffers_)
        for (Buffer& b : pair) ctx_.destroy(b);
}

void Renderer::ensure_buffer(uint32_t binding, VkDeviceSize bytes) {
    // Every binding covers its whole buffer, which the device must be able to address.
    if (bytes > ctx_.props.limits.maxStorageBufferRange)
        throw VulkanError("buffer for binding " + std::to_string(binding) + " needs " + std::to_string(bytes) +
                          " bytes, more than this device's maxStorageBufferRange (" +
                          std::to_string(ctx_.props.limits.maxStorageBufferRange) + "): use a smaller --width/--height or --vpls");
    const int halves = is_ping_pong(binding) ? 2 : 1;
    for (int h = 0; h < halves; ++h) {
        Buffer& b = buffers_[binding][h];
        if (b.buffer && b.size >= bytes) continue;
        ctx_.destroy(b);
        b = ctx_.create_buffer(bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
        sets_dirty_ = true;
    }
}

void Renderer::fill(uint32_t binding, const void* data, VkDeviceSize bytes) {
    ensure_buffer(binding, std::max<VkDeviceSize>(bytes, 16));
    ctx_.upload(buffers_[binding][0], data, bytes);
}

void Renderer::upload_static(const SceneStaticData& s) {
    fill(VGB_B_TRIANGLES, s.triangles.data(), s.triangles.size() * sizeof(SceneTriangle));
    fill(VGB_B_MATERIALS, s.materials.data(), s.materials.size() * sizeof(SceneMaterial));
    fill(VGB_B_VPLS, s.vpls.data(), s.vpls.size() * sizeof(SceneVpl));
    fill(VGB_B_ALIAS, s.alias_table.data(), s.alias_table.size() * sizeof(SceneAliasEntry));
    triangle_count_ = static_cast<uint32_t>(s.triangles.size());
}

void Renderer::upload_frame(const SceneFrameData& f) {
    fill(VGB_B_VERTICES, f.vertices.data(), f.vertices.size() * sizeof(SceneVertex));
    fill(VGB_B_BVH_NODES, f.bvh_nodes.data(), f.bvh_nodes.size() * sizeof(SceneBvhNode));
    fill(VGB_B_BVH_TRIANGLES, f.bvh_triangles.data(), f.bvh_triangles.size() * sizeof(SceneBvhTriangle));
    fill(VGB_B_LIGHTS, f.lights.data(), f.lights.size() * sizeof(SceneRectLight));
}

void Renderer::update_sets() {
    if (!sets_dirty_) return;
    for (uint32_t half = 0; half < 2; ++half) {
        std::array<VkDescriptorBufferInfo, VGB_BINDING_COUNT> infos{};
        std::array<VkWriteDescriptorSet, VGB_BINDING_COUNT> writes{};
        for (uint32_t b = 0; b < VGB_BINDING_COUNT; ++b) {
            // Set `half` sees half `half` as the current frame and the other as the previous one.
            uint32_t src = b, h = 0;
            if (is_ping_pong(b)) h = half;
            if (b >= VGB_B_GBUFFER_PREV && b < VGB_B_GBUFFER_PREV + VGB_GBUFFER_PLANES) src = b - VGB_B_GBUFFER_PREV + VGB_B_GBUFFER, h = 1 - half;
            if (b == VGB_B_LOBES_PREV) src = VGB_B_LOBES, h = 1 - half;
            if (b == VGB_B_RESERVOIRS_PREV) src = VGB_B_RESERVOIRS, h = 1 - half;
            if (!buffers_[src][h].buffer) ensure_buffer(src, 16);  // scene arrays not uploaded yet
            infos[b] = {buffers_[src][h].buffer, 0, VK_WHOLE_SIZE};
            writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            writes[b].dstSet = sets_[half];
            writes[b].dstBinding = b;
            writes[b].descriptorCount = 1;
            writes[b].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            writes[b].pBufferInfo = &infos[b];
        }
        vkUpdateDescriptorSets(ctx_.device, VGB_BINDING_COUNT, writes.data(), 0, nullptr);
    }
    sets_dirty_ = false;
}

// ---- pipelines ----------------------------------------------------------------------------------

VkShaderModule Renderer::load_module(const std::string& name) {
    const std::string path = cfg_.spirv_dir + "/" + name + "." + cfg_.lang + ".spv";
    std::ifstream f(path, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (!f.good() && !f.eof()) throw VulkanError("cannot read " + path);
    if (bytes.empty() || bytes.size() % 4 != 0) throw VulkanError("missing or malformed SPIR-V " + path +
                          " (build the sample's shaders; --shader-lang dxc needs a build with DXC, scripts/install-deps.sh)");
    VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    ci.codeSize = bytes.size();
    ci.pCode = reinterpret_cast<const uint32_t*>(bytes.data());
    VkShaderModule m;
    VGB_VK(vkCreateShaderModule(ctx_.device, &ci, nullptr, &m));
    return m;
}

void Renderer::create_pipelines() {
    // Compute: one module per pass (compute.comp / compute.hlsl built with -DVGB_PASS=<pass>).
    for (int pass = kPassInitial; pass < kPassCount; ++pass) {
        VkShaderModule m = load_module(pass_name(pass));
        VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
        ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
        ci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        ci.stage.module = m;
        ci.stage.pName = "main";
        ci.layout = pipeline_layout_;
        VGB_VK(vkCreateComputePipelines(ctx_.device, VK_NULL_HANDLE, 1, &ci, nullptr, &compute_[pass]));
        vkDestroyShaderModule(ctx_.device, m, nullptr);
    }

    // Raster: vertex pulling from the scene buffers (no vertex input state), dynamic rendering.
    VkShaderModule vs = load_module("gbuffer_vert"), fs = load_module("gbuffer_frag");
    VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                                 {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
    stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
    stages[0].module = vs;
    stages[0].pName = "main";
    stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
    stages[1].module = fs;
    stages[1].pName = "main";
    VkPipelineVertexInputStateCreateInfo vi{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
    VkPipelineInputAssemblyStateCreateInfo ia{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
    ia.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
    VkViewport viewport{0, 0, float(cfg_.width), float(cfg_.height), 0, 1};
    VkRect2D scissor{{0, 0}, {cfg_.width, cfg_.height}};
    VkPipelineViewportStateCreateInfo vp{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
    vp.viewportCount = 1;
    vp.pViewports = &viewport;
    vp.scissorCount = 1;
    vp.pScissors = &scissor;
    VkPipelineRasterizationStateCreateInfo rs{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
    rs.polygonMode = VK_POLYGON_MODE_FILL;
    rs.cullMode = VK_CULL_MODE_NONE;  // planes and rectangles are seen from both sides
    rs.lineWidth = 1.0f;
    VkPipelineMultisampleStateCreateInfo ms{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
    ms.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
    VkPipelineDepthStencilStateCreateInfo ds{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
    ds.depthTestEnable = VK_TRUE;
    ds.depthWriteEnable = VK_TRUE;
    ds.depthCompareOp = VK_COMPARE_OP_LESS;
    std::array<VkPipelineColorBlendAttachmentState, VGB_GBUFFER_PLANES> blend{};
    for (auto& b : blend) b.colorWriteMask = 0xf;
    VkPipelineColorBlendStateCreateInfo cb{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
    cb.attachmentCount = VGB_GBUFFER_PLANES;
    cb.pAttachments = blend.data();
    std::array<VkFormat, VGB_GBUFFER_PLANES> formats;
    formats.fill(kTargetFormat);
    VkPipelineRenderingCreateInfo ri{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
    ri.colorAttachmentCount = VGB_GBUFFER_PLANES;
    ri.pColorAttachmentFormats = formats.data();
    ri.depthAttachmentFormat = kDepthFormat;
    VkGraphicsPipelineCreateInfo gci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
    gci.pNext = &ri;
    gci.stageCount = 2;
    gci.pStages = stages;
    gci.pVertexInputState = &vi;
    gci.pInputAssemblyState = &ia;
    gci.pViewportState = &vp;
    gci.pRasterizationState = &rs;
    gci.pMultisampleState = &ms;
    gci.pDepthStencilState = &ds;
    gci.pColorBlendState = &cb;
    gci.layout = pipeline_layout_;
    VGB_VK(vkCreateGraphicsPipelines(ctx_.device, VK_NULL_HANDLE, 1, &gci, nullptr, &raster_));
    vkDestroyShaderModule(ctx_.device, vs, nullptr);
    vkDestroyShaderModule(ctx_.device, fs, nullptr);
}

// ---- one frame ----------------------------------------------------------------------------------

// A global memory barrier: every pass reads what the one before wrote (whole buffers), so a
// per-buffer barrier would say the same at greater length.
void Renderer::barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access, VkPipelineStageFlags dst,
                       VkAccessFlags dst_access) {
    VkMemoryBarrier mb{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    mb.srcAccessMask = src_access;
    mb.dstAccessMask = dst_access;
    vkCmdPipelineBarrier(cmd, src, dst, 0, 1, &mb, 0, nullptr, 0, nullptr);
}

void Renderer::begin_frame(VkCommandBuffer cmd, const VgbFrameConstants& c) {
    std::memcpy(buffers_[VGB_B_FRAME][0].mapped, &c, sizeof(c));  // visible to the submission (host-coherent)
    update_sets();
    if (queries_) vkCmdResetQueryPool(cmd, queries_, 0, 2 * kPassCount);
    // Whatever the last submission did to any buffer is finished before this one touches it.
    barrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
            VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
}

void Renderer::record_gbuffer(VkCommandBuffer cmd, uint32_t half) {
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 2 * kPassGbuffer);
    // Targets: UNDEFINED -> attachment (their old contents are not needed: every pixel is cleared).
    std::array<VkImageMemoryBarrier, VGB_GBUFFER_PLANES + 1> to_attachment{};
    for (uint32_t i = 0; i <= VGB_GBUFFER_PLANES; ++i) {
        bool depth = i == VGB_GBUFFER_PLANES;
        VkImageMemoryBarrier& b = to_attachment[i];
        b = {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
        b.srcAccessMask = 0;
        b.dstAccessMask = depth ? VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT
                                : VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        b.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
        b.newLayout = depth ? VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL : VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        b.srcQueueFamilyIndex = b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
        b.image = depth ? depth_.image : gbuffer_targets_[i].image;
        b.subresourceRange = {VkImageAspectFlags(depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT), 0, 1, 0, 1};
    }
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT,
                         VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT |
                             VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                         0, 0, nullptr, 0, nullptr, static_cast<uint32_t>(to_attachment.size()), to_attachment.data());

    std::array<VkRenderingAttachmentInfo, VGB_GBUFFER_PLANES> colour{};
    for (uint32_t i = 0; i < VGB_GBUFFER_PLANES; ++i) {
        colour[i] = {VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
        colour[i].imageView = gbuffer_targets_[i].view;
        colour[i].imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        colour[i].loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;  // zero = sky in every plane
        colour[i].storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    }
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = depth_.view;
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    depth.clearValue.depthStencil = {1.0f, 0};
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = {{0, 0}, {cfg_.width, cfg_.height}};
    ri.layerCount = 1;
    ri.colorAttachmentCount = VGB_GBUFFER_PLANES;
    ri.pColorAttachments = colour.data();
    ri.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &ri);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, raster_);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_layout_, 0, 1, &sets_[half], 0, nullptr);
    vkCmdDraw(cmd, 3 * triangle_count_, 1, 0, 0);  // the vertex shader pulls triangle gl_VertexIndex / 3
    vkCmdEndRendering(cmd);

    // Targets -> transfer source, then each into its plane buffer of this frame's G-buffer.
    std::array<VkImageMemoryBarrier, VGB_GBUFFER_PLANES> to_copy{};
    for (uint32_t i = 0; i < VGB_GBUFFER_PLANES; ++i) {
        to_copy[i] = to_attachment[i];
        to_copy[i].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
        to_copy[i].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
        to_copy[i].oldLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
        to_copy[i].newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    }
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                         nullptr, VGB_GBUFFER_PLANES, to_copy.data());
    for (uint32_t i = 0; i < VGB_GBUFFER_PLANES; ++i) {
        VkBufferImageCopy region{};
        region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
        region.imageExtent = {cfg_.width, cfg_.height, 1};
        vkCmdCopyImageToBuffer(cmd, gbuffer_targets_[i].image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                               buffers_[VGB_B_GBUFFER + i][half].buffer, 1, &region);
    }
    barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
            VK_ACCESS_SHADER_READ_BIT);
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 2 * kPassGbuffer + 1);
}

void Renderer::dispatch(VkCommandBuffer cmd, PassId pass, uint32_t half) {
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 2 * pass);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, compute_[pass]);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &sets_[half], 0, nullptr);
    vkCmdDispatch(cmd, (cfg_.width + kGroup - 1) / kGroup, (cfg_.height + kGroup - 1) / kGroup, 1);
    // The next pass reads what this one wrote (and may overwrite what it read).
    barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
            VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT);
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 2 * pass + 1);
}

void Renderer::finish(VkCommandBuffer cmd, const std::vector<PassId>& passes) {
    ctx_.submit_and_wait(cmd);
    pass_ms.fill(-1.0);
    if (!queries_) return;
    for (PassId p : passes) {
        uint64_t t[2] = {0, 0};
        VGB_VK(vkGetQueryPoolResults(ctx_.device, queries_, 2 * p, 2, sizeof(t), t, sizeof(uint64_t),
                                     VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
        pass_ms[p] = double(t[1] - t[0]) * ctx_.timestamp_period_ns * 1e-6;
    }
}

void Renderer::render(const VgbFrameConstants& c, uint32_t frame, bool restir) {
    const uint32_t half = frame & 1u;
    VkCommandBuffer cmd = ctx_.begin_commands();
    begin_frame(cmd, c);
    record_gbuffer(cmd, half);
    std::vector<PassId> passes{kPassGbuffer};
    if (restir)
        for (PassId p : {kPassInitial, kPassTemporal, kPassSpatial, kPassShade}) {
            dispatch(cmd, p, half);
            passes.push_back(p);
        }
    finish(cmd, passes);
}

void Renderer::reference(const VgbFrameConstants& c, uint32_t frame) {
    VkCommandBuffer cmd = ctx_.begin_commands();
    begin_frame(cmd, c);
    dispatch(cmd, kPassReference, frame & 1u);
    finish(cmd, {kPassReference});
}

void Renderer::clear_reference() {
    VkCommandBuffer cmd = ctx_.begin_commands();
    barrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
            VK_ACCESS_TRANSFER_WRITE_BIT);
    vkCmdFillBuffer(cmd, buffers_[VGB_B_REFERENCE][0].buffer, 0, VK_WHOLE_SIZE, 0);
    ctx_.submit_and_wait(cmd);
}

std::vector<float> Renderer::read_floats(uint32_t binding, uint32_t frame) {
    const Buffer& b = buffers_[binding][is_ping_pong(binding) ? (frame & 1u) : 0];
    std::vector<float> v(b.size / sizeof(float));
    ctx_.download(b, v.data(), b.size);
    return v;
}

std::vector<BufferInfo> Renderer::per_pixel_buffers() const {
    const double lobe = sizeof(PdfsimPackedLobeState), res = sizeof(PdfsimPackedReservoir);
    return {
        {"G-buffer targets (5 x RGBA32F + D32, transient)", 5 * 16 + 4},
        {"G-buffer copies (current + previous, 5 x float4)", 2 * 16 * VGB_GBUFFER_PLANES},
        {"initial reservoirs", res},
        {"estimator samples (float4)", 16},
        {"temporal reservoirs", res},
        {"lobe states (current + previous)", 2 * lobe},
        {"final reservoirs (current + previous)", 2 * res},
        {"beauty (float4)", 16},
        {"debug views (" + std::to_string(VGB_DEBUG_PLANES) + " x float4)", 16 * VGB_DEBUG_PLANES},
        {"reference sums (2 x float4)", 32},
    };
}

}  // namespace vgb
