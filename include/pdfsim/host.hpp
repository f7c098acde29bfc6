// pdfsim/host.hpp - host-only helpers: buffer sizes and parameter checks for engines.
#ifndef PDFSIM_HOST_HPP
#define PDFSIM_HOST_HPP

#include <pdfsim/pdfsim.hpp>

#include <string>

namespace pdfsim {

// Bytes of ONE reservoir buffer for `width` x `height` pixels (16 bytes per pixel). An
// integration keeps two (history and temporal output, pdfsim::FrameContext in frame_context.hpp):
// FrameContext::total_bytes() is the whole.
inline std::size_t reservoir_buffer_bytes(std::uint32_t width, std::uint32_t height)
{
    return std::size_t(width) * height * sizeof(PdfsimPackedReservoir);
}
// Bytes of ONE lobe-state buffer for `width` x `height` pixels; an integration keeps two
// (history and this frame's).
inline std::size_t lobe_buffer_bytes(std::uint32_t width, std::uint32_t height)
{
    return std::size_t(width) * height * sizeof(PdfsimPackedLobeState);
}

// Checks a parameter block before it is uploaded; returns an empty string when valid, or a
// message naming the first bad field and its allowed range.
inline std::string validate_params(const PdfsimParams& p)
{
    auto finite = [](float x) { return std::isfinite(x); };
    if (p.heuristic > PDFSIM_HEURISTIC_HYBRID) return "heuristic must be one of PDFSIM_HEURISTIC_* (0..5)";
    if (p.normalization > PDFSIM_NORMALIZATION_PAIRWISE_SOFT) return "normalization must be one of PDFSIM_NORMALIZATION_* (0..2)";
    if (p.acceptance > PDFSIM_ACCEPTANCE_HARD) return "acceptance must be PDFSIM_ACCEPTANCE_SOFT or _HARD";
    if (p.hybrid_count > PDFSIM_HYBRID_COUNT_RESERVOIR) return "hybrid_count must be PDFSIM_HYBRID_COUNT_LOBE or _RESERVOIR";
    if (!finite(p.normal_threshold) || p.normal_threshold < -1.0f || p.normal_threshold > 1.0f) return "normal_threshold must be a cosine in [-1, 1]";
    if (!finite(p.depth_threshold) || p.depth_threshold < 0.0f) return "depth_threshold must be finite and >= 0 (0 turns the depth test off)";
    if (!finite(p.roughness_threshold) || p.roughness_threshold < 0.0f) return "roughness_threshold must be finite and >= 0";
    if (!finite(p.albedo_threshold) || p.albedo_threshold < 0.0f) return "albedo_threshold must be finite and >= 0";
    if (!finite(p.lin_min_roughness) || p.lin_min_roughness < 0.0f || p.lin_min_roughness > 1.0f) return "lin_min_roughness must be in [0, 1]";
    if (!finite(p.lin_min_distance) || p.lin_min_distance < 0.0f) return "lin_min_distance must be finite and >= 0 (scene units)";
    if (!finite(p.vmf_beta) || p.vmf_beta < 0.0f) return "vmf_beta must be finite and >= 0";
    if (!finite(p.hard_threshold) || p.hard_threshold < 0.0f || p.hard_threshold > 1.0f) return "hard_threshold must be in [0, 1]";
    if (p.large_sharpness_approx > 1u) return "large_sharpness_approx must be 0 or 1";
    if (!finite(p.hybrid_count_scale) || p.hybrid_count_scale < 0.0f) return "hybrid_count_scale must be finite and >= 0 (frames)";
    if (!finite(p.moving_light_lambda) || p.moving_light_lambda < 0.0f) return "moving_light_lambda must be finite and >= 0 (0 turns it off)";
    if (p.visibility_reuse > PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL)
        return "visibility_reuse must be 0 (off), 1 (on), 2 (dark-history test, lobe heuristics) or 3 (dark-history test, every heuristic)";
    if (!finite(p.vmf_alpha)) return "vmf_alpha must be finite (<= 0 turns smoothing off)";
    if (!finite(p.estimator_cap) || p.estimator_cap < 1.0f || p.estimator_cap > PDFSIM_LOBE_MAX_COUNT - 1.0f)
        return "estimator_cap must be in [1, 30.75] frames (the packed lobe state holds counts up to 31.75)";
    if (!finite(p.history_cap) || p.history_cap < 0.0f) return "history_cap must be finite and >= 0";
    if (p.initial_candidates < 1 || p.initial_candidates > PDFSIM_MAX_INITIAL_CANDIDATES) return "initial_candidates must be in [1, 64]";
    if (p.spatial_samples > PDFSIM_MAX_SPATIAL_SAMPLES) return "spatial_samples must be in [0, 16]";
    if (!finite(p.spatial_radius) || p.spatial_radius < 1.0f) return "spatial_radius must be >= 1 pixel";
    // A forgotten viewport (0, the pdfsim_params_default() value) would make every neighbour
    // "outside the viewport" and silently turn spatial reuse off.
    if (p.viewport_width == 0u || p.viewport_height == 0u)
        return "viewport_width and viewport_height must be set (> 0 pixels) every frame; pdfsim_params_default() leaves them 0";
    if (p.estimator_sample > PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT) return "estimator_sample must be PDFSIM_ESTIMATOR_SAMPLE_SHARED or _INDEPENDENT";
    if (p.bias_correction > PDFSIM_BIAS_CORRECTION_RAY_TRACED) return "bias_correction must be PDFSIM_BIAS_CORRECTION_OFF or _RAY_TRACED";
    if (p.temporal_search_radius > PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS) return "temporal_search_radius must be in [0, 2] pixels";
    if (!finite(p.temporal_normal_threshold) || p.temporal_normal_threshold < -1.0f || p.temporal_normal_threshold > 1.0f)
        return "temporal_normal_threshold must be a cosine in [-1, 1]";
    if (!finite(p.temporal_depth_threshold)) return "temporal_depth_threshold must be finite (<= 0 turns the depth test off)";
    if (!finite(p.visibility_change_factor) || p.visibility_change_factor < 0.0f || p.visibility_change_factor > 1.0f)
        return "visibility_change_factor must be in [0, 1] (1 turns the visibility-change reduction off)";
    if (!finite(p.history_rise_ratio) || (p.history_rise_ratio != 0.0f && p.history_rise_ratio < 1.0f))
        return "history_rise_ratio must be 0 (off) or a finite ratio >= 1";
    return std::string();
}

}  // namespace pdfsim

#endif  // PDFSIM_HOST_HPP
