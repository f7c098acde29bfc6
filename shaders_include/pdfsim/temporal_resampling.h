// pdfsim/temporal_resampling.h - merges the reprojected history into the current reservoir and
// advances the pixel's mean-direction estimate.
#ifndef PDFSIM_TEMPORAL_RESAMPLING_H
#define PDFSIM_TEMPORAL_RESAMPLING_H
#include "bridge.h"
#include "rng.h"

// Inputs the engine gathers by reprojection (motion vectors are the engine's business).
struct PdfsimTemporalInput
{
    PdfsimReservoir history;          // last frame's final reservoir at the reprojected pixel
    PdfsimLobeState history_lobe;     // last frame's lobe state at the reprojected pixel
    pdfsim_bool history_valid;        // false: no reprojection (off screen, first frame)
    pdfsim_float3 estimator_dir;      // from PdfsimInitialResult
    pdfsim_float estimator_weight;    // from PdfsimInitialResult
};

struct PdfsimTemporalResult
{
    PdfsimReservoir reservoir;  // merged reservoir
    PdfsimLobeState lobe;       // updated lobe state (store it for the next frame)
    pdfsim_bool disoccluded;    // the history was rejected: reservoir and lobe restarted
};

// Temporal resampling [Bitterli 2020] of `current` (from initial sampling) with the history:
//  - the history is rejected (a disocclusion) when it is invalid or fails the geometric test
//    between this frame's and the previous frame's surface (p.normal_threshold,
//    p.depth_threshold); the lobe state then restarts from pdfsim_lobe_state_reset();
//  - the history's M is capped at p.history_cap * max(current M, 1) [RTXDI];
//  - the moving-light reduction exp(lambda (dot - 1)) of the history lobe compares the direction
//    from the previous surface to the history's light sample in the previous and the current
//    pose (so camera motion does not count as light motion) [talk];
//  - normalization 1/M (p.normalization == PDFSIM_NORMALIZATION_INV_M) or the balance heuristic
//    with confidence weights (both pairwise modes; the history is the one "neighbour"), which is
//    unbiased; the history's target is evaluated at the previous surface with the previous
//    light pose;
//  - the lobe state advances with this frame's estimator sample (pdfsim_lobe_state_update).
// Uses the temporal random stream.
PDFSIM_FUNC PdfsimTemporalResult pdfsim_temporal_resampling(PdfsimReservoir current, PdfsimBridgeSurface surface,
                                                           PdfsimBridgeSurface previous_surface, PdfsimTemporalInput history_input,
                                                           pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimRng rng = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_TEMPORAL);
    PdfsimTemporalResult res;
    current = pdfsim_reservoir_sanitize(current);
    res.reservoir = current;
    res.lobe = pdfsim_lobe_state_sanitize(history_input.history_lobe);
    res.disoccluded = !history_input.history_valid;
    if (history_input.history_valid)
    {
        PdfsimSurfaceInfo a = pdfsim_bridge_surface_info(surface);
        PdfsimSurfaceInfo b = pdfsim_bridge_surface_info(previous_surface);
        res.disoccluded = pdfsim_accept_geometric(a, b, p.normal_threshold, p.depth_threshold) < 0.5f;
    }
    if (res.disoccluded)
    {
        res.lobe = pdfsim_lobe_state_reset();
        pdfsim_lobe_state_update(res.lobe, history_input.estimator_dir, history_input.estimator_weight, p.estimator_cap);
        return res;
    }

    PdfsimReservoir h = pdfsim_reservoir_sanitize(history_input.history);
    pdfsim_reservoir_cap_m(h, pdfsim_sanitize_weight(p.history_cap) * max(current.M, 1.0f));
    pdfsim_bool h_has = h.light_id != PDFSIM_INVALID_LIGHT;
    if (h_has)
    {
        pdfsim_float3 before = pdfsim_bridge_sample_vector(previous_surface, h.light_id, h.light_uv, true);
        pdfsim_float3 now = pdfsim_bridge_sample_vector(previous_surface, h.light_id, h.light_uv, false);
        pdfsim_lobe_state_reduce(res.lobe, pdfsim_moving_light_factor(before, now, p.moving_light_lambda));
    }

    // Targets of both samples at the current surface (and, for MIS, at the previous one).
    pdfsim_float tc_c = pdfsim_sanitize_weight(current.target);
    pdfsim_float th_c = h_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(surface, h.light_id, h.light_uv, false)) : 0.0f;
    pdfsim_float mc = pdfsim_sanitize_weight(current.M);
    pdfsim_float mh = pdfsim_sanitize_weight(h.M);
    PdfsimReservoir r = pdfsim_reservoir_empty();
    if (p.normalization == PDFSIM_NORMALIZATION_INV_M)
    {
        pdfsim_reservoir_combine(r, current, tc_c, mc, mc, pdfsim_rng_next(rng));
        pdfsim_reservoir_combine(r, h, th_c, mh, mh, pdfsim_rng_next(rng));
        pdfsim_reservoir_finalize(r, r.M);
    }
    else
    {
        pdfsim_float tc_p = current.light_id != PDFSIM_INVALID_LIGHT
                                ? pdfsim_sanitize_weight(pdfsim_bridge_target(previous_surface, current.light_id, current.light_uv, true))
                                : 0.0f;
        pdfsim_float th_p = h_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(previous_surface, h.light_id, h.light_uv, true)) : 0.0f;
        pdfsim_float dc = mc * tc_c + mh * tc_p;
        pdfsim_float dh = mh * th_p + mc * th_c;
        pdfsim_float wc = dc > 0.0f ? mc * tc_c / dc : 0.0f;
        pdfsim_float wh = dh > 0.0f ? mh * th_p / dh : 0.0f;
        pdfsim_reservoir_combine(r, current, tc_c, wc, mc, pdfsim_rng_next(rng));
        pdfsim_reservoir_combine(r, h, th_c, wh, mh, pdfsim_rng_next(rng));
        pdfsim_reservoir_finalize(r, 1.0f);
    }
    res.reservoir = r;
    pdfsim_lobe_state_update(res.lobe, history_input.estimator_dir, history_input.estimator_weight, p.estimator_cap);
    return res;
}

#endif  // PDFSIM_TEMPORAL_RESAMPLING_H
