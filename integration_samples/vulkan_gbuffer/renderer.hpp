// renderer.hpp - the GPU side of one frame: resources, the G-buffer raster pipeline, the
// compute passes on the pdfsim stages, their barriers and per-pass GPU timestamps.
//
// Pass order of a frame (renderer.cpp records it in this order, one command buffer):
//   gbuffer    raster the scene into 5 RGBA32F targets + depth, copy them into this frame's
//              G-buffer slot (the previous frame's stays in the other slot)
//   presample  with --light-tiles only: fill the light tiles with this frame's alias-table draws
//   initial    pdfsim_initial_sampling: RIS over M candidates, visibility reuse
//   temporal   pdfsim_temporal_resampling with the history at the reprojected pixel
//   spatial    pdfsim_spatial_resampling over k neighbours (the heuristic under test)
//   shade      radiance of the final reservoir, the final shadow ray (--rpp), debug views
// --reference replaces initial..shade by one pass that accumulates independent light samples.
// Which slot of pdfsim's ping-pong buffers each binding sees, and the parameter block of each
// pass, come from pdfsim::FrameContext (include/pdfsim/frame_context.hpp): the host's only frame
// bookkeeping is run.cpp's ctx.end_frame().
#pragma once

#include "acceleration_structure.hpp"
#include "gbuffer_layout.h"
#include "vk_context.hpp"

#include <pdfsim/frame_context.hpp>
#include <pdfsim/pdfsim.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace vgb {
using namespace pdfsim;  // the portable structs (PdfsimParams, pdfsim_float4 ...) live there
#include "frame_constants.h"
}  // namespace vgb

namespace vgb {

struct SceneStaticData;
struct SceneFrameData;

// kPassPresample comes last so the older passes keep their numbers (records name passes, pass_name()).
enum PassId { kPassGbuffer, kPassInitial, kPassTemporal, kPassSpatial, kPassShade, kPassReference, kPassPresample, kPassCount };

// Parameter sets one Renderer::time_spatial_sets call can time (a constants block each; the
// neighbour series times 9: k = 0..8).
constexpr uint32_t kMaxTimedSets = 16;

const char* pass_name(int pass);

struct RendererConfig {
    uint32_t width = 0, height = 0;
    std::string spirv_dir;  // where the build put the .spv files
    std::string lang;       // glsl | hlsl
    // Shadow rays through the device's acceleration structure (spirv/<pass>.rq.<lang>.spv and
    // binding VGB_B_TLAS) instead of the shader BVH; needs Context::ray_query.
    bool ray_query = false;
    // Presampled light tiles (--light-tiles; 0 = off) and entries per tile (--light-tile-size):
    // the light-tile buffer holds light_tiles * light_tile_size entries (one when off).
    uint32_t light_tiles = 0, light_tile_size = 0;
};

// One per-pixel buffer in the memory report.
struct BufferInfo {
    std::string name;
    double bytes_per_pixel;
};

// The slots one of pdfsim::FrameContext's binding sets binds (FrameContext::slots(pass, set)):
// the sample's descriptor set number `set` serves every pass of those frames.
struct SetSlots {
    PassSlots initial, temporal, spatial;
    uint32_t final_reservoir = 0;  // what shading reads
};

class Renderer {
public:
    // `frame` (its viewport and pass choices, before the first frame) sizes pdfsim's slots and
    // says which slots each of its FrameContext::binding_set_count descriptor sets binds.
    Renderer(Context& ctx, const RendererConfig& cfg, const FrameContext& frame);
    ~Renderer();
    Renderer(const Renderer&) = delete;
    Renderer& operator=(const Renderer&) = delete;

    void upload_static(const SceneStaticData& s);
    void upload_frame(const SceneFrameData& f);

    // Records, submits and waits for one frame: `frame` gives the descriptor set
    // (frame.binding_set()) and each pass's parameter block (frame.params(pass)).
    // restir = false renders only the G-buffer (the reference mode then calls reference()).
    void render(const VgbFrameConstants& c, const FrameContext& frame, bool restir);
    // One reference dispatch (c.reference.x/y: sample range) at the G-buffer of the last render().
    void reference(const VgbFrameConstants& c, const FrameContext& frame);
    // Interleaved timing of the spatial pass: after the last render(), with its inputs unchanged,
    // dispatches the spatial pass once per parameter set in each of `rounds` rounds, all in one
    // submission, the sets' order per round from interleaved_order() (interleaved_order.hpp), and returns each round's
    // milliseconds per set (out[round][set], from timestamps). What slows a shared device down
    // during a round then falls on every set of it. At most kMaxTimedSets sets. It overwrites the
    // final reservoirs and the debug views: call it after the outputs are read. Empty without
    // timestamp support.
    std::vector<std::vector<double>> time_spatial_sets(const VgbFrameConstants& c, const FrameContext& frame,
                                                       const std::vector<PdfsimParams>& sets, uint32_t rounds);
    // --paired-spatial-timing: time_spatial_sets with the frame's spatial parameters and `other`
    // (their order swapped every pair); each pair's {frame's ms, other's ms}.
    std::vector<std::array<double, 2>> time_spatial_pair(const VgbFrameConstants& c, const FrameContext& frame,
                                                         const PdfsimParams& other, uint32_t pairs);
    // Zeroes the reference sums.
    void clear_reference();

    // GPU milliseconds of each pass in the last submission (-1: not run or no timestamps).
    std::array<double, kPassCount> pass_ms{};

    // Device-to-host copy of the whole buffer at `binding` (VGB_B_*) in the last submission's set.
    std::vector<float> read_floats(uint32_t binding);

    std::vector<BufferInfo> per_pixel_buffers() const;

    // The ray-query build's acceleration structure (null when tracing through the BVH).
    const AccelerationStructure* acceleration_structure() const { return accel_.get(); }

private:
    Context& ctx_;
    RendererConfig cfg_;
    uint32_t pixels_ = 0;

    // The bindings with one buffer (scene arrays, outputs, frame constants), by binding.
    std::array<Buffer, VGB_BINDING_COUNT> buffers_{};
    // pdfsim's slots (FrameContext): reservoirs R[0..1], lobe states L[0..1], G-buffers G[0..1]
    // (one buffer per plane) and the initial slot (reservoir + estimator sample).
    std::array<Buffer, FrameContext::reservoir_slot_count> reservoirs_{};
    std::array<Buffer, FrameContext::lobe_slot_count> lobes_{};
    std::array<std::array<Buffer, VGB_GBUFFER_PLANES>, FrameContext::gbuffer_slot_count> gbuffers_{};
    Buffer initial_{}, estimator_{};
    std::array<Image, VGB_GBUFFER_PLANES> gbuffer_targets_{};
    Image depth_{};

    VkDescriptorSetLayout set_layout_ = VK_NULL_HANDLE;
    VkPipelineLayout pipeline_layout_ = VK_NULL_HANDLE;
    VkDescriptorPool pool_ = VK_NULL_HANDLE;
    std::array<VkDescriptorSet, FrameContext::binding_set_count> sets_{};
    std::array<SetSlots, FrameContext::binding_set_count> set_slots_{};
    uint32_t last_set_ = 0;  // the set of the last render() (read_floats, reference)
    bool sets_dirty_ = true;
    VkDeviceSize constants_stride_ = 0;  // VGB_B_FRAME holds one VgbFrameConstants per pass, this far apart
    VkPipeline raster_ = VK_NULL_HANDLE;
    std::array<VkPipeline, kPassCount> compute_{};
    VkQueryPool queries_ = VK_NULL_HANDLE;
    uint32_t triangle_count_ = 0;
    std::unique_ptr<AccelerationStructure> accel_;  // cfg_.ray_query only
    VkAccelerationStructureKHR bound_tlas_ = VK_NULL_HANDLE;  // the handle the sets were written with

    Buffer create_storage(const std::string& what, VkDeviceSize bytes);
    void ensure_buffer(uint32_t binding, VkDeviceSize bytes);
    void fill(uint32_t binding, const void* data, VkDeviceSize bytes);
    const Buffer& bound(uint32_t set, uint32_t binding) const;
    void update_sets();
    VkShaderModule load_module(const std::string& name);
    void create_pipelines();
    void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkAccessFlags src_access, VkPipelineStageFlags dst,
                 VkAccessFlags dst_access);
    void bind(VkCommandBuffer cmd, VkPipelineBindPoint point, PassId pass);
    void record_gbuffer(VkCommandBuffer cmd);
    void dispatch(VkCommandBuffer cmd, PassId pass);
    void begin_frame(VkCommandBuffer cmd, const VgbFrameConstants& c, const FrameContext& frame);
    void finish(VkCommandBuffer cmd, const std::vector<PassId>& passes);
};

}  // namespace vgb
