// renderer.cpp - see renderer.hpp. Reads top to bottom: resources, descriptor sets, pipelines,
// one frame (barriers between the passes), timestamps, read-back, teardown.
#include "renderer.hpp"

#include "interleaved_order.hpp"

#include "scene.hpp"

#include "gbuffer_layout.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <stdexcept>

namespace vgb {

namespace {
constexpr uint32_t kGroup = 8;  // compute workgroups are 8 x 8 pixels (passes.h)
constexpr VkFormat kTargetFormat = VK_FORMAT_R32G32B32A32_SFLOAT;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
static_assert(VGB_GBUFFER_PLANES == 5, "one colour target per G-buffer plane");
}  // namespace

const char* pass_name(int pass) {
    static const char* names[kPassCount] = {"gbuffer", "initial", "temporal", "spatial", "shade", "reference", "presample"};
    return pass >= 0 && pass < kPassCount ? names[pass] : "?";
}

namespace {
// The block of pdfsim parameters each of the sample's passes reads (VgbFrameConstants.params).
// Shading has its own (Pass::shade: the final-ray mask's frame_index, and the vmf_alpha that
// unpacks the lobe states for the debug views, which FrameContext::validate() holds equal to the
// temporal pass's). The G-buffer and reference passes read no pdfsim parameter; they get the
// temporal block.
Pass sdk_pass(int pass) {
    if (pass == kPassInitial) return Pass::initial;
    if (pass == kPassSpatial) return Pass::spatial;
    if (pass == kPassShade) return Pass::shade;
    return Pass::temporal;
}
}  // namespace

// ---- resources ----------------------------------------------------------------------------------

Renderer::Renderer(Context& ctx, const RendererConfig& cfg, const FrameContext& frame) : ctx_(ctx), cfg_(cfg) {
    pixels_ = cfg.width * cfg.height;
    const VkDeviceSize px = pixels_;
    if (frame.width() != cfg.width || frame.height() != cfg.height)
        throw VulkanError("the frame context's viewport differs from the renderer's");
    // One descriptor set serves every pass of a frame, so the binding a pass writes must be the
    // slot the next pass reads: the temporal output is the spatial input, and the spatial pass
    // compares this frame's lobe states (SpatialLobes::current_frame: the temporal pass's write
    // slot, VGB_B_LOBES) or the previous frame's (previous_frame: its read slot, VGB_B_LOBES_PREV;
    // the shaders pick by VgbFrameConstants.options.x).
    for (uint32_t set = 0; set < FrameContext::binding_set_count; ++set) {
        SetSlots& s = set_slots_[set];
        s.initial = frame.slots(Pass::initial, set);
        s.temporal = frame.slots(Pass::temporal, set);
        s.spatial = frame.slots(Pass::spatial, set);
        s.final_reservoir = frame.final_reservoir_slot(set);
        if (!frame.separate_initial_pass() || !frame.spatial_enabled() || s.spatial.reservoir_read != s.temporal.reservoir_write ||
            s.spatial.lobe_read != (frame.spatial_lobes() == SpatialLobes::previous_frame ? s.temporal.lobe_read : s.temporal.lobe_write) ||
            s.final_reservoir != s.spatial.reservoir_write || frame.slots(Pass::shade, set).reservoir_read != s.final_reservoir ||
            frame.slots(Pass::shade, set).lobe_read != s.temporal.lobe_write)
            throw VulkanError("the frame context's pass choices do not fit the sample's bindings (frame_constants.h)");
    }
    // pdfsim's slots, sized by the frame context (bytes per pixel in per_pixel_buffers()).
    for (auto& g : gbuffers_)
        for (uint32_t p = 0; p < VGB_GBUFFER_PLANES; ++p) g[p] = create_storage("G-buffer plane " + std::to_string(p), px * 16);
    for (Buffer& r : reservoirs_) r = create_storage("reservoir slot", frame.reservoir_slot_bytes());
    for (Buffer& l : lobes_) l = create_storage("lobe state slot", frame.lobe_slot_bytes());
    initial_ = create_storage("initial slot (reservoirs)", px * sizeof(PdfsimPackedReservoir));
    estimator_ = create_storage("initial slot (estimator samples)", px * FrameContext::estimator_sample_bytes);
    ensure_buffer(VGB_B_BEAUTY, px * 16);
    ensure_buffer(VGB_B_DEBUG, px * 16 * VGB_DEBUG_PLANES);
    ensure_buffer(VGB_B_REFERENCE, px * 32);
    ensure_buffer(VGB_B_LIGHT_TILES, std::max<VkDeviceSize>(1, VkDeviceSize(cfg.light_tiles) * cfg.light_tile_size) *
                                         sizeof(SceneLightTileEntry));
    // The frame constants are written by the host before every submission: one block per pass
    // (each with its FrameContext::params), bound at a dynamic offset.
    const VkDeviceSize align = std::max<VkDeviceSize>(1, ctx_.props.limits.minStorageBufferOffsetAlignment);
    constants_stride_ = (sizeof(VgbFrameConstants) + align - 1) / align * align;
    // kMaxTimedSets more blocks after the passes' for time_spatial_sets' parameter sets.
    buffers_[VGB_B_FRAME] = ctx_.create_buffer((kPassCount + kMaxTimedSets) * constants_stride_, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
    // History starts empty: zero reservoirs and lobe states unpack as "no sample" (reservoir.h,
    // direction_estimator.h), and the first frame has no valid history anyway.
    VkCommandBuffer cmd = ctx_.begin_commands();
    auto zero = [&](const Buffer& b) {
        if (b.buffer && !b.mapped) vkCmdFillBuffer(cmd, b.buffer, 0, VK_WHOLE_SIZE, 0);
    };
    for (const Buffer& b : buffers_) zero(b);
    for (const auto& g : gbuffers_)
        for (const Buffer& b : g) zero(b);
    for (const Buffer& b : reservoirs_) zero(b);
    for (const Buffer& b : lobes_) zero(b);
    zero(initial_);
    zero(estimator_);
    ctx_.submit_and_wait(cmd);

    for (Image& t : gbuffer_targets_)
        t = ctx_.create_image(cfg.width, cfg.height, kTargetFormat,
                              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT, VK_IMAGE_ASPECT_COLOR_BIT);
    depth_ = ctx_.create_image(cfg.width, cfg.height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                               VK_IMAGE_ASPECT_DEPTH_BIT);

    // ---- one descriptor set layout for every pass; one set per FrameContext binding set ----
    // The frame constants are a dynamic storage buffer (each pass binds its own block).
    // The ray-query build adds the acceleration structure at VGB_B_TLAS (compute passes only).
    std::vector<VkDescriptorSetLayoutBinding> bindings(VGB_BINDING_COUNT);
    for (uint32_t b = 0; b < VGB_BINDING_COUNT; ++b)
        bindings[b] = {b, b == VGB_B_FRAME ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                       VK_SHADER_STAGE_COMPUTE_BIT | VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
    if (cfg_.ray_query) {
        if (!ctx_.ray_query) throw VulkanError("the ray-query build needs a device with VK_KHR_ray_query enabled");
        accel_ = std::make_unique<AccelerationStructure>(ctx_);
        bindings.push_back({VGB_B_TLAS, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    }
    static_assert(VGB_B_TLAS == VGB_BINDING_COUNT, "the acceleration structure follows the buffers");
    VkDescriptorSetLayoutCreateInfo lci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    lci.bindingCount = static_cast<uint32_t>(bindings.size());
    lci.pBindings = bindings.data();
    VGB_VK(vkCreateDescriptorSetLayout(ctx_.device, &lci, nullptr, &set_layout_));
    VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    plci.setLayoutCount = 1;
    plci.pSetLayouts = &set_layout_;
    VGB_VK(vkCreatePipelineLayout(ctx_.device, &plci, nullptr, &pipeline_layout_));
    constexpr uint32_t kSets = FrameContext::binding_set_count;
    VkDescriptorPoolSize ps[3] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kSets * (VGB_BINDING_COUNT - 1)},
                                  {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, kSets},
                                  {VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, kSets}};
    VkDescriptorPoolCreateInfo dpci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpci.maxSets = kSets;
    dpci.poolSizeCount = cfg_.ray_query ? 3 : 2;
    dpci.pPoolSizes = ps;
    VGB_VK(vkCreateDescriptorPool(ctx_.device, &dpci, nullptr, &pool_));
    std::array<VkDescriptorSetLayout, kSets> layouts;
    layouts.fill(set_layout_);
    VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    ai.descriptorPool = pool_;
    ai.descriptorSetCount = kSets;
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
    for (Buffer& b : buffers_) ctx_.destroy(b);
    for (auto& g : gbuffers_)
        for (Buffer& b : g) ctx_.destroy(b);
    for (Buffer& b : reservoirs_) ctx_.destroy(b);
    for (Buffer& b : lobes_) ctx_.destroy(b);
    ctx_.destroy(initial_);
    ctx_.destroy(estimator_);
    accel_.reset();
}

Buffer Renderer::create_storage(const std::string& what, VkDeviceSize bytes) {
    // Every binding covers its whole buffer, which the device must be able to address.
    if (bytes > ctx_.props.limits.maxStorageBufferRange)
        throw VulkanError(what + " needs " + std::to_string(bytes) + " bytes, more than this device's maxStorageBufferRange (" +
                          std::to_string(ctx_.props.limits.maxStorageBufferRange) + "): use a smaller --width/--height or --vpls");
    sets_dirty_ = true;
    return ctx_.create_buffer(bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, false);
}

void Renderer::ensure_buffer(uint32_t binding, VkDeviceSize bytes) {
    Buffer& b = buffers_[binding];
    if (b.buffer && b.size >= bytes) return;
    ctx_.destroy(b);
    b = create_storage("buffer for binding " + std::to_string(binding), bytes);
}

void Renderer::fill(uint32_t binding, const void* data, VkDeviceSize bytes) {
    ensure_buffer(binding, std::max<VkDeviceSize>(bytes, 16));
    ctx_.upload(buffers_[binding], data, bytes);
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
    // The ray-query build: the same triangles into the acceleration structure (rebuilt only when
    // they changed); a new handle means new descriptor writes.
    if (accel_) {
        accel_->build(f.bvh_triangles);
        if (accel_->tlas() != bound_tlas_) sets_dirty_ = true;
    }
}

// The buffer that descriptor set `set` binds at `binding`: for pdfsim's buffers the slot that
// FrameContext::slots(pass, set) names (each binding is read or written by one pass, or the same
// slot for the passes that share it, see the constructor).
const Buffer& Renderer::bound(uint32_t set, uint32_t binding) const {
    const SetSlots& s = set_slots_[set];
    if (binding >= VGB_B_GBUFFER && binding < VGB_B_GBUFFER + VGB_GBUFFER_PLANES)
        return gbuffers_[s.temporal.gbuffer_current][binding - VGB_B_GBUFFER];
    if (binding >= VGB_B_GBUFFER_PREV && binding < VGB_B_GBUFFER_PREV + VGB_GBUFFER_PLANES)
        return gbuffers_[s.temporal.gbuffer_previous][binding - VGB_B_GBUFFER_PREV];
    switch (binding) {
    case VGB_B_INITIAL: return initial_;      // the one initial slot (s.initial.initial_write)
    case VGB_B_ESTIMATOR: return estimator_;  // its estimator samples
    case VGB_B_TEMPORAL: return reservoirs_[s.temporal.reservoir_write];
    case VGB_B_LOBES: return lobes_[s.temporal.lobe_write];
    case VGB_B_LOBES_PREV: return lobes_[s.temporal.lobe_read];
    case VGB_B_RESERVOIRS: return reservoirs_[s.final_reservoir];  // the spatial output, shaded
    case VGB_B_RESERVOIRS_PREV: return reservoirs_[s.temporal.reservoir_read];
    default: return buffers_[binding];
    }
}

void Renderer::update_sets() {
    if (!sets_dirty_) return;
    for (uint32_t b = VGB_B_VERTICES; b <= VGB_B_ALIAS; ++b)
        if (!buffers_[b].buffer) ensure_buffer(b, 16);  // scene arrays not uploaded yet
    for (uint32_t set = 0; set < FrameContext::binding_set_count; ++set) {
        std::array<VkDescriptorBufferInfo, VGB_BINDING_COUNT> infos{};
        std::array<VkWriteDescriptorSet, VGB_BINDING_COUNT> writes{};
        for (uint32_t b = 0; b < VGB_BINDING_COUNT; ++b) {
            const bool dynamic = b == VGB_B_FRAME;  // one pass's block: range one block
            infos[b] = {bound(set, b).buffer, 0, dynamic ? VkDeviceSize(sizeof(VgbFrameConstants)) : VK_WHOLE_SIZE};
            writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            writes[b].dstSet = sets_[set];
            writes[b].dstBinding = b;
            writes[b].descriptorCount = 1;
            writes[b].descriptorType = dynamic ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            writes[b].pBufferInfo = &infos[b];
        }
        vkUpdateDescriptorSets(ctx_.device, VGB_BINDING_COUNT, writes.data(), 0, nullptr);
        if (accel_) {
            if (!accel_->tlas()) throw VulkanError("the acceleration structure is used before upload_frame() built it");
            VkAccelerationStructureKHR tlas = accel_->tlas();
            VkWriteDescriptorSetAccelerationStructureKHR as_info{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR};
            as_info.accelerationStructureCount = 1;
            as_info.pAccelerationStructures = &tlas;
            VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
            w.pNext = &as_info;
            w.dstSet = sets_[set];
            w.dstBinding = VGB_B_TLAS;
            w.descriptorCount = 1;
            w.descriptorType = VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR;
            vkUpdateDescriptorSets(ctx_.device, 1, &w, 0, nullptr);
        }
    }
    bound_tlas_ = accel_ ? accel_->tlas() : VK_NULL_HANDLE;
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
        // The ray-query build of a pass: spirv/<pass>.rq.<lang>.spv (CMakeLists.txt).
        VkShaderModule m = load_module(std::string(pass_name(pass)) + (cfg_.ray_query ? ".rq" : ""));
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

// Binds this frame's descriptor set with `pass`'s block of frame constants.
void Renderer::bind(VkCommandBuffer cmd, VkPipelineBindPoint point, PassId pass) {
    const uint32_t offset = static_cast<uint32_t>(pass * constants_stride_);
    vkCmdBindDescriptorSets(cmd, point, pipeline_layout_, 0, 1, &sets_[last_set_], 1, &offset);
}

void Renderer::begin_frame(VkCommandBuffer cmd, const VgbFrameConstants& c, const FrameContext& frame) {
    last_set_ = frame.binding_set();
    // Every pass's block: the frame's constants with that pass's parameters (frame index and
    // viewport included), visible to the submission (host-coherent).
    for (int pass = 0; pass < kPassCount; ++pass) {
        VgbFrameConstants k = c;
        k.params = frame.params(sdk_pass(pass));
        std::memcpy(static_cast<char*>(buffers_[VGB_B_FRAME].mapped) + pass * constants_stride_, &k, sizeof(k));
    }
    update_sets();
    if (queries_) vkCmdResetQueryPool(cmd, queries_, 0, 2 * kPassCount);
    // Whatever the last submission did to any buffer is finished before this one touches it.
    barrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
            VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
}

void Renderer::record_gbuffer(VkCommandBuffer cmd) {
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
    bind(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, kPassGbuffer);
    vkCmdDraw(cmd, 3 * triangle_count_, 1, 0, 0);  // the vertex shader pulls triangle gl_VertexIndex / 3
    vkCmdEndRendering(cmd);

    // Targets -> transfer source, then each into its plane buffer of this frame's G-buffer slot.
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
                               bound(last_set_, VGB_B_GBUFFER + i).buffer, 1, &region);
    }
    barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
            VK_ACCESS_SHADER_READ_BIT);
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_, 2 * kPassGbuffer + 1);
}

void Renderer::dispatch(VkCommandBuffer cmd, PassId pass) {
    if (queries_) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_, 2 * pass);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, compute_[pass]);
    bind(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pass);
    // The presampling pass runs over (tile entries, tiles), every other pass over the pixels.
    const bool tiles = pass == kPassPresample;
    const uint32_t gx = tiles ? cfg_.light_tile_size : cfg_.width, gy = tiles ? cfg_.light_tiles : cfg_.height;
    vkCmdDispatch(cmd, (gx + kGroup - 1) / kGroup, (gy + kGroup - 1) / kGroup, 1);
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

void Renderer::render(const VgbFrameConstants& c, const FrameContext& frame, bool restir) {
    VkCommandBuffer cmd = ctx_.begin_commands();
    begin_frame(cmd, c, frame);
    record_gbuffer(cmd);
    std::vector<PassId> passes{kPassGbuffer};
    if (restir && cfg_.light_tiles > 0) {
        dispatch(cmd, kPassPresample);
        passes.push_back(kPassPresample);
    }
    if (restir)
        for (PassId p : {kPassInitial, kPassTemporal, kPassSpatial, kPassShade}) {
            dispatch(cmd, p);
            passes.push_back(p);
        }
    finish(cmd, passes);
}

std::vector<std::vector<double>> Renderer::time_spatial_sets(const VgbFrameConstants& c, const FrameContext& frame,
                                                             const std::vector<PdfsimParams>& sets, uint32_t rounds) {
    std::vector<std::vector<double>> out;
    const uint32_t n = static_cast<uint32_t>(sets.size());
    if (!ctx_.timestamps || rounds == 0 || n == 0) return out;
    if (n > kMaxTimedSets) throw std::runtime_error("time_spatial_sets: more than kMaxTimedSets parameter sets");
    const uint32_t dispatches = n * rounds;
    VkQueryPool pool = VK_NULL_HANDLE;
    VkQueryPoolCreateInfo qci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    qci.queryType = VK_QUERY_TYPE_TIMESTAMP;
    qci.queryCount = 2 * dispatches;
    VGB_VK(vkCreateQueryPool(ctx_.device, &qci, nullptr, &pool));
    VkCommandBuffer cmd = ctx_.begin_commands();
    begin_frame(cmd, c, frame);  // the passes' blocks as the last frame had them
    for (uint32_t s = 0; s < n; ++s) {
        VgbFrameConstants k = c;
        k.params = sets[s];
        std::memcpy(static_cast<char*>(buffers_[VGB_B_FRAME].mapped) + (kPassCount + s) * constants_stride_, &k, sizeof(k));
    }
    vkCmdResetQueryPool(cmd, pool, 0, 2 * dispatches);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, compute_[kPassSpatial]);
    for (uint32_t i = 0; i < rounds; ++i)
        for (uint32_t s : interleaved_order(n, i)) {
            const uint32_t offset = static_cast<uint32_t>((kPassCount + s) * constants_stride_);
            const uint32_t q = 2 * (n * i + s);
            vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &sets_[last_set_], 1, &offset);
            vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, pool, q);
            vkCmdDispatch(cmd, (cfg_.width + kGroup - 1) / kGroup, (cfg_.height + kGroup - 1) / kGroup, 1);
            // Each dispatch finishes before the next starts (the same order a frame has).
            barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                    VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
            vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, pool, q + 1);
        }
    ctx_.submit_and_wait(cmd);
    std::vector<uint64_t> t(2 * size_t(dispatches), 0);
    VGB_VK(vkGetQueryPoolResults(ctx_.device, pool, 0, 2 * dispatches, t.size() * sizeof(uint64_t), t.data(),
                                 sizeof(uint64_t), VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    vkDestroyQueryPool(ctx_.device, pool, nullptr);
    for (uint32_t i = 0; i < rounds; ++i) {
        std::vector<double> row(n);
        for (uint32_t s = 0; s < n; ++s) {
            const size_t q = 2 * (size_t(n) * i + s);
            row[s] = double(t[q + 1] - t[q]) * ctx_.timestamp_period_ns * 1e-6;
        }
        out.push_back(std::move(row));
    }
    return out;
}

std::vector<std::array<double, 2>> Renderer::time_spatial_pair(const VgbFrameConstants& c, const FrameContext& frame,
                                                              const PdfsimParams& other, uint32_t pairs) {
    std::vector<std::array<double, 2>> out;
    for (const auto& r : time_spatial_sets(c, frame, {frame.params(Pass::spatial), other}, pairs)) out.push_back({r[0], r[1]});
    return out;
}

void Renderer::reference(const VgbFrameConstants& c, const FrameContext& frame) {
    VkCommandBuffer cmd = ctx_.begin_commands();
    begin_frame(cmd, c, frame);
    dispatch(cmd, kPassReference);
    finish(cmd, {kPassReference});
}

void Renderer::clear_reference() {
    VkCommandBuffer cmd = ctx_.begin_commands();
    barrier(cmd, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_ACCESS_MEMORY_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
            VK_ACCESS_TRANSFER_WRITE_BIT);
    vkCmdFillBuffer(cmd, buffers_[VGB_B_REFERENCE].buffer, 0, VK_WHOLE_SIZE, 0);
    ctx_.submit_and_wait(cmd);
}

std::vector<float> Renderer::read_floats(uint32_t binding) {
    const Buffer& b = bound(last_set_, binding);
    std::vector<float> v(b.size / sizeof(float));
    ctx_.download(b, v.data(), b.size);
    return v;
}

// What the constructor allocated (pdfsim's slots in the sizes FrameContext gave), per pixel.
std::vector<BufferInfo> Renderer::per_pixel_buffers() const {
    const double px = pixels_;
    return {
        {"G-buffer targets (5 x RGBA32F + D32, transient)", 5 * 16 + 4},
        {"G-buffer slots (current + previous, 5 x float4)", 2 * 16 * VGB_GBUFFER_PLANES},
        {"initial slot (reservoir + estimator sample)", double(initial_.size + estimator_.size) / px},
        {"reservoir slots (temporal output, final + history)", double(reservoirs_[0].size + reservoirs_[1].size) / px},
        {"lobe state slots (current + previous)", double(lobes_[0].size + lobes_[1].size) / px},
        {"beauty (float4)", 16},
        {"debug views (" + std::to_string(VGB_DEBUG_PLANES) + " x float4)", 16 * VGB_DEBUG_PLANES},
        {"reference sums (2 x float4)", 32},
    };
}

}  // namespace vgb
