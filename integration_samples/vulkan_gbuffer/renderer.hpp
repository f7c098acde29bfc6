// renderer.hpp - the GPU side of one frame: resources, the G-buffer raster pipeline, the
// compute passes on the pdfsim stages, their barriers and per-pass GPU timestamps.
//
// Pass order of a frame (renderer.cpp records it in this order, one command buffer):
//   gbuffer    raster the scene into 5 RGBA32F targets + depth, copy them into this frame's
//              G-buffer storage buffer (the previous frame's stays in the other half)
//   initial    pdfsim_initial_sampling: RIS over M candidates, visibility reuse
//   temporal   pdfsim_temporal_resampling with the history at the reprojected pixel
//   spatial    pdfsim_spatial_resampling over k neighbours (the heuristic under test)
//   shade      radiance of the final reservoir, the final shadow ray (--rpp), debug views
// --reference replaces initial..shade by one pass that accumulates independent light samples.
#pragma once

#include "vk_context.hpp"

#include <pdfsim/pdfsim.hpp>

#include <array>
#include <string>
#include <vector>

namespace vgb {
using namespace pdfsim;  // the portable structs (PdfsimParams, pdfsim_float4 ...) live there
#include "frame_constants.h"
}  // namespace vgb

namespace vgb {

struct SceneStaticData;
struct SceneFrameData;

enum PassId { kPassGbuffer, kPassInitial, kPassTemporal, kPassSpatial, kPassShade, kPassReference, kPassCount };
const char* pass_name(int pass);

struct RendererConfig {
    uint32_t width = 0, height = 0;
    std::string spirv_dir;  // where the build put the .spv files
    std::string lang;       // glsl | hlsl
};

// One per-pixel buffer in the memory report.
struct BufferInfo {
    std::string name;
    double bytes_per_pixel;
};

class Renderer {
public:
    Renderer(Context& ctx, const RendererConfig& cfg);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    void upload_static(const SceneStaticData& s);
    void upload_frame(const SceneFrameData& f);

    // Records, submits and waits for one frame. `frame` picks the ping-pong half (frame & 1).
    // restir = false renders only the G-buffer (the reference mode then calls reference()).
    void render(const VgbFrameConstants& c, uint32_t frame, bool restir);
    // One reference dispatch (c.reference.x/y: sample range) at the G-buffer of render(frame).
    void reference(const VgbFrameConstants& c, uint32_t frame);
    // Zeroes the reference sums.
    void clear_reference();

    // GPU milliseconds of each pass in the last submission (-1: not run or no timestamps).
    std::array<double, kPassCount> pass_ms{};

    // Device-to-host copies of whole buffers (binding = VGB_B_*; ping-pong ones: frame's half).
    std::vector<float> read_floats(uint32_t binding, uint32_t frame);

    std::vector<BufferInfo> per_pixel_buffers() const;

private:
    Context& ctx_;
    RendererConfig cfg_;
    uint32_t pixels_ = 0;

    // Buffers by binding; ping-pong pairs hold both halves in [0] and [1].
    std::array<std::array<Buffer, 2>, VGB_BINDING_COUNT> buffers_{};
    std::array<Image, 5> gbuffer_targets_{};
    Image depth_{};

    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    std::array<VkDescriptorSet, 2> sets_{};
    bool sets_dirty_ = true;
    VkPipeline raster_ = VK_NULL_HANDLE;
    std::array<VkPipeline, kPassCount> compute_{};
    VkQueryPool queries_ = VK_NULL_HANDLE;
    uint32_t triangle_count_ = 0;

    static bool is_ping_pong(uint32_t binding);
    void ensure_buffer(uint32_t binding, VkDeviceSize bytes);
    void fill(uint32_t binding, const void* data, VkDeviceSize bytes);
    void update_sets();
    VkShaderModule load_module(const std::string& name);
    void create_pipelines();
    void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access, VkPipelineStageFlags dst,
                 VkAccessFlags dst_access);
    void record_gbuffer(VkCommandBuffer cmd, uint32_t half);
    void dispatch(VkCommandBuffer cmd, PassId pass, uint32_t half);
    void begin_frame(VkCommandBuffer cmd, const VgbFrameConstants& c);
    void finish(VkCommandBuffer cmd, const std::vector<PassId>& passes);
};

}  // namespace vgb
