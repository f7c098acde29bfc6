// pdfsim/pdfsim.hpp - C++17 entry point: the same portable text as the shaders, with GLM
// types, inside namespace pdfsim. Nothing here is a second copy of a formula: the functions
// are the ones in shaders_include/pdfsim/, compiled as C++.
//
//   #include <pdfsim/pdfsim.hpp>
//   pdfsim::PdfsimVmf a = pdfsim::pdfsim_vmf_make(glm::vec3(0, 0, 1), 10.0f);
//   float s = pdfsim::pdfsim_vmf_similarity(a, a);  // 1
//
// For the resampling stages, see include/pdfsim/stages.hpp.
#ifndef PDFSIM_PDFSIM_HPP
#define PDFSIM_PDFSIM_HPP

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include <glm/glm.hpp>

#ifndef PDFSIM_LANG_CPP
#define PDFSIM_LANG_CPP 1
#endif

namespace pdfsim {
#include <pdfsim/core.h>

// The host/shader structs: sizes and offsets are part of the GPU contract (params.h).
static_assert(sizeof(PdfsimParams) == 128, "PdfsimParams must be 128 bytes (32 x 32-bit): the Vulkan push-constant minimum");
static_assert(sizeof(PdfsimParams) % 16 == 0, "PdfsimParams must be a multiple of 16 bytes");
static_assert(offsetof(PdfsimParams, heuristic) == 0, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, normal_threshold) == 16, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, lin_min_roughness) == 32, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, hard_threshold) == 48, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, moving_light_lambda) == 64, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, spatial_radius) == 80, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, viewport_width) == 96, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, bias_correction) == 104, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, temporal_search_radius) == 108, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, temporal_normal_threshold) == 112, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, temporal_depth_threshold) == 116, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, visibility_change_factor) == 120, "PdfsimParams layout");
static_assert(offsetof(PdfsimParams, history_rise_ratio) == 124, "PdfsimParams layout");
static_assert(sizeof(PdfsimPackedReservoir) == 16, "PdfsimPackedReservoir is 16 bytes per pixel");
static_assert(sizeof(PdfsimPackedLobeState) == 4, "PdfsimPackedLobeState is 4 bytes per pixel");
static_assert(sizeof(PdfsimPackedLobeState8) == 8, "PdfsimPackedLobeState8 is 8 bytes per pixel");
static_assert(alignof(PdfsimPackedReservoir) <= 16 && alignof(PdfsimPackedLobeState) <= 4 &&
                  alignof(PdfsimPackedLobeState8) <= 8,
              "packed alignment");
}  // namespace pdfsim

#endif  // PDFSIM_PDFSIM_HPP
