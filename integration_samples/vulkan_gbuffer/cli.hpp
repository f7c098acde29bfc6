// cli.hpp - the sample's command line: every option, its default and its allowed values.
// parse_command_line() throws UsageError naming the option for anything unknown or invalid;
// main() prints it and exits 2.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace vgb {

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Options {
    std::string scene = "contact";     // built-in scene name or a path to a .json file
    std::string method = "hybrid";     // none|geometric|material|lin|pdfsim|hybrid
    std::string normalization = "inv_m";  // inv_m|pairwise|pairwise_soft (PDFSIM_NORMALIZATION_*)
    std::string bias_correction = "off";  // off|ray_traced (PDFSIM_BIAS_CORRECTION_*)
    float rpp = 1.0f;                  // rays per pixel: 1, 1.25, 1.5, 1.75 or 2
    bool adaptive = false;             // final rays first to pixels with a short history
    bool visibility_reuse = true;      // --no-visibility-reuse: visibility in every resampled target
    bool writeback = false;            // final visibility written back into the stored reservoir
    uint32_t frames = 8;               // frames rendered; outputs are of the last one
    uint32_t warmup = 2;               // frames left out of the timing medians
    uint32_t width = 640, height = 360;
    uint32_t seed = 1;                 // offsets the SDK's frame_index (its random streams)
    uint32_t candidates = 32;          // M: initial RIS candidates (PdfsimParams.initial_candidates)
    uint32_t neighbors = 4;            // k: spatial neighbours (PdfsimParams.spatial_samples)
    float radius = 30.0f;              // spatial radius in pixels (PdfsimParams.spatial_radius)
    int64_t vpls = -1;                 // VPLs per scene (-1: the scene's own count, default 1M)
    // Presampled light tiles (scene_lights.h "Light tiles"): tiles drawn per frame (0 = off: the
    // initial pass samples the alias table itself) and VPLs per tile. 128 x 1024 are the defaults
    // of the method's authors' code (docs/sources.md).
    uint32_t light_tiles = 0;
    uint32_t light_tile_size = 1024;
    std::string out = "pdfsim_vgb_out";  // output folder, relative to the working directory
    bool reference = false;            // render the converged reference instead of ReSTIR
    uint32_t reference_samples = 1024; // light samples per pixel of --reference
    std::string shader_lang = "glsl";  // glsl|hlsl|dxc (HLSL through glslang or DXC)
    // Shadow rays: auto (ray queries where the device has them and the language has a ray-query
    // build: glsl, dxc), bvh (the shader BVH, scene_bvh.h) or ray-query (required).
    std::string shadow_rays = "auto";
    bool validate = false;             // Khronos validation + synchronization validation
    std::string device;                // index or name substring; "" = first suitable device
    std::string export_dir;            // --export DIR: write the scene as seen at the last frame
    // Variant knobs: each sets one PdfsimParams field when given; unset keeps
    // pdfsim_params_default() (units and sources: the field comments in pdfsim/params.h).
    std::optional<std::string> hybrid_count;      // lobe|reservoir -> hybrid_count
    std::optional<float> n0;                      // > 0 -> hybrid_count_scale
    std::optional<float> moving_light_lambda;     // >= 0 (0: the count reduction off) -> moving_light_lambda
    std::optional<float> visibility_change_factor;  // 0 .. 1 (1: off) -> visibility_change_factor
    std::optional<float> history_rise_ratio;        // 0 (off) or 1 .. 1e6 -> history_rise_ratio
    std::optional<std::string> dark_history_test;   // off|lobes|all -> visibility_reuse ON, DARK_HISTORY, DARK_HISTORY_ALL
    std::string spatial_lobes = "current";       // current|previous -> FrameContext::set_spatial_lobes
    std::optional<float> estimator_cap;           // 1 .. 30.75 frames -> estimator_cap
    std::optional<float> history_cap;             // > 0, in units of the current M -> history_cap
    std::optional<float> alpha;                   // >= 0 (0: no smoothing lobe) -> vmf_alpha
    std::optional<float> beta;                    // >= 0 -> vmf_beta
    std::optional<std::string> acceptance;        // soft|hard -> acceptance
    std::optional<std::string> estimator_sample;  // shared|independent -> estimator_sample
    // Error trace (trace_metrics.hpp): 0 = off; N > 0 reference samples per pixel every frame.
    uint32_t trace_reference = 0;
    std::string reference_cache;             // --reference-cache DIR: the trace's references ("" = none)
    // --paired-spatial-timing N: 0 = off; N pairs of spatial-pass dispatches (the run's parameters,
    // the geometric heuristic) after the last frame (Renderer::time_spatial_pair).
    uint32_t paired_spatial_timing = 0;
    // --neighbor-scaling-timing R: 0 = off; R rounds of the spatial pass at k = 0..8 neighbours
    // after the last frame (Renderer::time_spatial_sets, neighbor_scaling.hpp).
    uint32_t neighbor_scaling_timing = 0;
    bool help = false;
};

// argv as given to main(). Throws UsageError.
Options parse_command_line(int argc, char** argv);
const char* usage_text();

}  // namespace vgb
