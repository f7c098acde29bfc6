// pdfsim/temporal_resampling.h - finds the pixel's surface in the previous frame (reprojection
// through the engine's motion vector, a bounded search, the disocclusion decision), merges that
// history into the current reservoir and advances the pixel's mean-direction estimate.
//
// What the temporal pass reads through the bridge: this pixel's motion vector
// (pdfsim_bridge_motion_vector), the previous frame's G-buffer (pdfsim_bridge_load_surface(.., true,
// ..)) at up to 1 + 8 r (r + 1) pixels (r = p.temporal_search_radius), and the previous frame's
// final reservoir and lobe state at the one pixel it chose (pdfsim_bridge_load_history).
#ifndef PDFSIM_TEMPORAL_RESAMPLING_H
#define PDFSIM_TEMPORAL_RESAMPLING_H
#include "bridge.h"
#include "rng.h"

// What the engine passes to the temporal stage.
struct PdfsimTemporalInput
{
    pdfsim_bool history_valid;        // false: the previous frame is unusable as a whole (first frame,
                                      // camera cut, resize): every pixel restarts, nothing is loaded
    pdfsim_float3 estimator_dir;      // from PdfsimInitialResult
    pdfsim_float estimator_weight;    // from PdfsimInitialResult
};

// The previous frame's data for one pixel: what pdfsim_temporal_reproject found, or what an engine
// with its own reprojection hands to pdfsim_temporal_merge.
struct PdfsimTemporalHistory
{
    pdfsim_bool found;                // a previous surface passed the temporal test and its history loaded
    pdfsim_int2 pixel;                // the previous-frame pixel used; (-1, -1) when not found
    PdfsimBridgeSurface surface;      // the previous frame's surface there (the current one when not found)
    PdfsimReservoir reservoir;        // the previous frame's final reservoir there (empty when not found)
    PdfsimLobeState lobe;             // the previous frame's lobe state there (reset when not found)
    pdfsim_uint surfaces_loaded;      // previous-frame surfaces the search loaded, 0 .. 1 + 8 r (r + 1)
};

struct PdfsimTemporalResult
{
    PdfsimReservoir reservoir;  // merged reservoir
    PdfsimLobeState lobe;       // updated lobe state (store it for the next frame)
    pdfsim_bool disoccluded;    // no history was used: reservoir and lobe restarted
    pdfsim_int2 previous_pixel; // the previous-frame pixel whose history was merged; (-1, -1) if none
    pdfsim_uint shadow_rays;    // rays traced here (pdfsim_bridge_visible_conservative; 0 without bias correction)
};

// The previous-frame pixel under the point seen through `pixel`: floor(pixel + 0.5 + motion.xy),
// the pixel whose square contains the point's previous position (motion from
// pdfsim_bridge_motion_vector). Writes (-1, -1) and returns false when motion.xy is not finite or
// the position lies farther than p.temporal_search_radius + 1 pixels outside the viewport (nothing
// the search could reach). Pixel coordinates and viewport sizes are clamped to 2^22 first (exact
// in float with the +0.5), so no float-to-int conversion or offset overflows.
PDFSIM_FUNC pdfsim_bool pdfsim_reprojected_pixel(pdfsim_uint2 pixel, pdfsim_float3 motion, PdfsimParams p,
                                                PDFSIM_OUT(pdfsim_int2) previous_pixel)
{
    previous_pixel = pdfsim_int2(-1, -1);
    if (!(pdfsim_is_finite(motion.x) && pdfsim_is_finite(motion.y))) return false;
    pdfsim_float reach = pdfsim_float(min(p.temporal_search_radius, PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS)) + 1.0f;
    pdfsim_float w = pdfsim_float(min(p.viewport_width, 4194304u));
    pdfsim_float h = pdfsim_float(min(p.viewport_height, 4194304u));
    pdfsim_float x = floor(pdfsim_float(min(pixel.x, 4194304u)) + 0.5f + motion.x);
    pdfsim_float y = floor(pdfsim_float(min(pixel.y, 4194304u)) + 0.5f + motion.y);
    if (!(x >= -reach && y >= -reach && x < w + reach && y < h + reach)) return false;
    previous_pixel = pdfsim_int2(pdfsim_int(x), pdfsim_int(y));
    return true;
}

// The temporal test [RTXDI's temporal pass]: does the previous frame's surface `previous` (its
// G-buffer at a candidate pixel) show the point that `current` shows now? The expected previous
// depth is current.linear_depth + motion.z (pdfsim_bridge_motion_vector), so a camera moving
// towards the surface does not read as a disocclusion; then pdfsim_accept_geometric with
// p.temporal_normal_threshold and p.temporal_depth_threshold (relative to the larger depth).
PDFSIM_FUNC pdfsim_bool pdfsim_temporal_surface_match(PdfsimSurfaceInfo current, pdfsim_float3 motion,
                                                     PdfsimSurfaceInfo previous, PdfsimParams p)
{
    PdfsimSurfaceInfo expected = current;
    expected.linear_depth = current.linear_depth + motion.z;  // non-finite or <= 0 rejects
    return pdfsim_accept_geometric(expected, previous, p.temporal_normal_threshold, p.temporal_depth_threshold) >= 0.5f;
}

// Offset of the search's candidate `index` from the reprojected pixel: 0 -> (0, 0); then the 8
// pixels of ring 1 (Chebyshev distance 1), then the 16 of ring 2; within a ring the walk starts at
// position `rotation` (mod the ring's size), so a random rotation prefers no direction. Indices
// beyond ring PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS give (0, 0).
PDFSIM_FUNC pdfsim_int2 pdfsim_temporal_search_offset(pdfsim_uint index, pdfsim_uint rotation)
{
    pdfsim_uint outer = 2u * PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS + 1u;
    if (index == 0u || index >= outer * outer) return pdfsim_int2(0, 0);
    pdfsim_uint ring = 1u;
    for (pdfsim_uint r = 1u; r < PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS; ++r)
        if (index >= (2u * r + 1u) * (2u * r + 1u)) ring = r + 1u;
    pdfsim_uint inner = 2u * ring - 1u;
    pdfsim_uint k = (index - inner * inner + rotation % (8u * ring)) % (8u * ring);  // position on the ring
    pdfsim_uint side = k / (2u * ring);
    pdfsim_int t = pdfsim_int(k % (2u * ring));
    pdfsim_int rr = pdfsim_int(ring);
    // The four sides of the square ring, each 2 r long, counter-clockwise from (-r, -r).
    if (side == 0u) return pdfsim_int2(-rr + t, -rr);
    if (side == 1u) return pdfsim_int2(rr, -rr + t);
    if (side == 2u) return pdfsim_int2(rr - t, rr);
    return pdfsim_int2(-rr, rr - t);
}

// Finds the pixel's history in the previous frame, through the bridge:
//  1. motion = pdfsim_bridge_motion_vector(pixel, surface); the reprojected pixel
//     (pdfsim_reprojected_pixel);
//  2. the previous G-buffer there (pdfsim_bridge_load_surface(.., true, ..)) against the expected
//     previous depth and the normal (pdfsim_temporal_surface_match);
//  3. when it fails: the (2r+1)^2 - 1 pixels around it, ring by ring (pdfsim_temporal_search_offset,
//     r = p.temporal_search_radius, rotation from the reprojection random stream), until one passes:
//     at most 1 + 8 r (r + 1) surfaces (9 at the default r = 1). The search is what keeps a pixel
//     whose reprojection lands one pixel across an edge (rounding, sub-pixel motion) from reading
//     as a disocclusion;
//  4. the history (pdfsim_bridge_load_history) at the pixel that passed.
// Not found (a disocclusion): no candidate passed, the motion was not finite or off screen, or the
// history could not be loaded. Uses the reprojection random stream.
PDFSIM_FUNC PdfsimTemporalHistory pdfsim_temporal_reproject(PdfsimBridgeSurface surface, pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimTemporalHistory hist;
    hist.found = false;
    hist.pixel = pdfsim_int2(-1, -1);
    hist.surface = surface;
    hist.reservoir = pdfsim_reservoir_empty();
    hist.lobe = pdfsim_lobe_state_reset();
    hist.surfaces_loaded = 0u;
    pdfsim_float3 motion = pdfsim_bridge_motion_vector(pdfsim_int2(pixel), surface);
    pdfsim_int2 centre = pdfsim_int2(-1, -1);
    if (!pdfsim_reprojected_pixel(pixel, motion, p, centre)) return hist;
    PdfsimSurfaceInfo info = pdfsim_bridge_surface_info(surface);
    pdfsim_uint radius = min(p.temporal_search_radius, PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS);
    pdfsim_uint candidates = (2u * radius + 1u) * (2u * radius + 1u);
    PdfsimRng rng = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_REPROJECTION);
    pdfsim_uint rotation = pdfsim_rng_next_u32(rng);
    pdfsim_int w = pdfsim_int(min(p.viewport_width, 4194304u));
    pdfsim_int h = pdfsim_int(min(p.viewport_height, 4194304u));
    pdfsim_uint limit = (2u * PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS + 1u) * (2u * PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS + 1u);
    for (pdfsim_uint i = 0u; i < limit; ++i)
    {
        if (i >= candidates) break;
        pdfsim_int2 q = centre + pdfsim_temporal_search_offset(i, rotation);
        if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h) continue;
        PdfsimBridgeSurface prev = surface;
        hist.surfaces_loaded += 1u;
        if (!pdfsim_bridge_load_surface(q, true, prev)) continue;
        if (!pdfsim_temporal_surface_match(info, motion, pdfsim_bridge_surface_info(prev), p)) continue;
        PdfsimReservoir r = pdfsim_reservoir_empty();
        PdfsimLobeState l = pdfsim_lobe_state_reset();
        if (!pdfsim_bridge_load_history(q, r, l)) return hist;  // the surface matches but its history is gone
        hist.found = true;
        hist.pixel = q;
        hist.surface = prev;
        hist.reservoir = pdfsim_reservoir_sanitize(r);
        hist.lobe = pdfsim_lobe_state_sanitize(l);
        return hist;
    }
    return hist;
}

// Merges a history into `current` (from initial sampling) [Bitterli 2020]. The engine decides
// nothing here: `history` comes from pdfsim_temporal_reproject (or the engine's own reprojection);
// history_input.history_valid = false or history.found = false is a disocclusion: the reservoir is the
// current one and the lobe state restarts from pdfsim_lobe_state_reset(). Otherwise:
//  - the history's M is capped at p.history_cap * max(current M, 1) [RTXDI];
//  - history rise (p.history_rise_ratio >= 1; visibility reuse, 1/M, bias correction off): where
//    this frame's sample contributes more than r times what the history's does, the history's M
//    is capped at r * max(current M, 1);
//  - the moving-light reduction exp(lambda (dot - 1)) of the history lobe compares the direction
//    from the previous surface to the history's light sample in the previous and the current
//    pose (so camera motion does not count as light motion) [talk];
//  - normalization 1/M (p.normalization == PDFSIM_NORMALIZATION_INV_M) or the balance heuristic
//    with confidence weights (both pairwise modes; the history is the one "neighbour"), which is
//    unbiased; the history's target is evaluated at the previous surface with the previous
//    light pose;
//  - with bias correction (pdfsim_bias_correction_active) the weights see the conservative
//    visibility of the samples they evaluate, at most 2 rays, counted in shadow_rays;
//  - dark-history test (pdfsim_dark_history_test_active): where the lobe has seen no light and this
//    frame's estimator sample was occluded, the history's sample (W > 0) is shadow-tested at the
//    current surface and, occluded, gets W = 0 before the merge; one ray, counted in shadow_rays;
//  - visibility change (p.visibility_change_factor < 1 with visibility reuse): where the lobe has
//    seen light but this frame's estimator sample was occluded, the history's sample (W > 0) is
//    shadow-tested at the current surface; occluded, it scales the lobe history by the factor
//    (pdfsim_lobe_state_reduce, after the cap and the moving-light reduction); one ray, counted in
//    shadow_rays, shared with the bias correction's when that one already tests the same sample;
//  - the lobe state advances with this frame's estimator sample (pdfsim_lobe_state_update).
// Uses the temporal random stream.
PDFSIM_FUNC PdfsimTemporalResult pdfsim_temporal_merge(PdfsimReservoir current, PdfsimBridgeSurface surface,
                                                      PdfsimTemporalHistory history, PdfsimTemporalInput history_input,
                                                      pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimRng rng = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_TEMPORAL);
    PdfsimTemporalResult res;
    current = pdfsim_reservoir_sanitize(current);
    res.reservoir = current;
    res.lobe = pdfsim_lobe_state_sanitize(history.lobe);
    res.disoccluded = !(history_input.history_valid && history.found);
    res.previous_pixel = res.disoccluded ? pdfsim_int2(-1, -1) : history.pixel;
    res.shadow_rays = 0u;
    if (res.disoccluded)
    {
        res.lobe = pdfsim_lobe_state_reset();
        pdfsim_lobe_state_update(res.lobe, history_input.estimator_dir, history_input.estimator_weight, p.estimator_cap);
        return res;
    }
    PdfsimBridgeSurface previous_surface = history.surface;

    PdfsimReservoir h = pdfsim_reservoir_sanitize(history.reservoir);
    pdfsim_reservoir_cap_m(h, pdfsim_sanitize_weight(p.history_cap) * max(current.M, 1.0f));
    pdfsim_bool h_has = h.light_id != PDFSIM_INVALID_LIGHT;
    if (h_has)
    {
        pdfsim_float3 before = pdfsim_bridge_sample_vector(previous_surface, h.light_id, h.light_uv, true);
        pdfsim_float3 now = pdfsim_bridge_sample_vector(previous_surface, h.light_id, h.light_uv, false);
        // Cap first, then reduce: the reduction then always shortens what the update averages over.
        pdfsim_lobe_state_cap(res.lobe, p.estimator_cap);
        pdfsim_lobe_state_reduce(res.lobe, pdfsim_moving_light_factor(before, now, p.moving_light_lambda));
    }

    // Targets of both samples at the current surface (and, for MIS, at the previous one).
    pdfsim_bool c_has = current.light_id != PDFSIM_INVALID_LIGHT;
    pdfsim_float tc_c = c_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(surface, current.light_id, current.light_uv, false)) : 0.0f;
    pdfsim_float th_c = h_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(surface, h.light_id, h.light_uv, false)) : 0.0f;
    // History rise (p.history_rise_ratio = r >= 1; visibility reuse on, 1/M, bias correction off): p^ W
    // of this frame's sample estimates the pixel's light now (its visibility traced by the initial
    // pass; 0 when occluded), p^ W of the history's sample at this surface what the history holds.
    // Under visibility reuse a pixel that was in shadow keeps a history its occluded frames
    // darkened, and with 1/M it brightens by only about 1 / history_cap per frame after an
    // occluder uncovers it: visible samples against a history r times darker cap the history at
    // r times the current M, so it is replaced within a few frames. A static penumbra also draws
    // visible samples against a darker history; the cap then shortens its history for that frame,
    // which brightens it a little (measured in docs/math.md s.7). The pairwise normalizations and
    // the bias correction leave it off: they are the unbiased modes, and a cap chosen from the
    // samples' own weights makes the confidence weights depend on the samples they weigh (measured:
    // +6 % on tests/statistics' temporal supports). Without visibility reuse an occluded sample
    // keeps its weight, so there is no darkened history to replace.
    pdfsim_bool corrected = pdfsim_bias_correction_active(p);
    pdfsim_bool inv_m = p.normalization == PDFSIM_NORMALIZATION_INV_M;
    // Dark-history test. Under visibility reuse a pixel's history can hold a light sample it never
    // tested itself: one the spatial pass brought from a lit neighbour, with the neighbour's
    // visibility (a young pixel's geometric fallback does this at a shadow edge). At 1 rpp no ray
    // tests it again, and where every fresh sample is occluded nothing replaces it: it fades only as
    // the merges dilute it (about 0.89x per frame on the detail scene). A lobe that has seen no light
    // (weight 0) and an occluded own sample this frame are the evidence that the pixel may be in
    // shadow; only then is the history's sample tested here. Occluded, it contributes nothing to
    // this pixel's integral, so W = 0 is its true value, not a darkening; the merge still counts its
    // M. A pixel that sees light again fails the gate by its own visible sample.
    pdfsim_bool own_sample_occluded = !(pdfsim_sanitize_weight(history_input.estimator_weight) > 0.0f);
    if (pdfsim_dark_history_test_active(p) && h_has && h.W > 0.0f && th_c > 0.0f && !(res.lobe.weight > 0.0f) &&
        own_sample_occluded)
    {
        res.shadow_rays += 1u;
        if (!pdfsim_bridge_visible_conservative(surface, h.light_id, h.light_uv, false)) h.W = 0.0f;
    }
    pdfsim_float rise = p.history_rise_ratio;
    if (p.visibility_reuse != 0u && inv_m && !corrected && pdfsim_is_finite(rise) && rise >= 1.0f &&
        tc_c * current.W > rise * (th_c * h.W))
        pdfsim_reservoir_cap_m(h, rise * max(current.M, 1.0f));
    pdfsim_float mc = pdfsim_sanitize_weight(current.M);
    pdfsim_float mh = pdfsim_sanitize_weight(h.M);
    PdfsimReservoir r = pdfsim_reservoir_empty();
    pdfsim_bool took_current = false;
    pdfsim_bool took_history = false;
    if (inv_m)
    {
        took_current = pdfsim_reservoir_combine(r, current, tc_c, mc, mc, pdfsim_rng_next(rng));
        took_history = pdfsim_reservoir_combine(r, h, th_c, mh, mh, pdfsim_rng_next(rng));
        pdfsim_float z = r.M;
        if (corrected && took_current && !took_history && mh > 0.0f)
        {
            // 1/Z: the history counts only if it could have produced the current sample.
            pdfsim_float tc_p = pdfsim_sanitize_weight(pdfsim_bridge_target(previous_surface, current.light_id, current.light_uv, true));
            pdfsim_bool reachable = tc_p > 0.0f;
            if (reachable)
            {
                res.shadow_rays += 1u;
                reachable = pdfsim_bridge_visible_conservative(previous_surface, current.light_id, current.light_uv, true);
            }
            if (!reachable) z = mc;
        }
        pdfsim_reservoir_finalize(r, z);
    }
    else
    {
        pdfsim_float tc_p = c_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(previous_surface, current.light_id, current.light_uv, true))
                                  : 0.0f;
        pdfsim_float th_p = h_has ? pdfsim_sanitize_weight(pdfsim_bridge_target(previous_surface, h.light_id, h.light_uv, true)) : 0.0f;
        if (corrected && current.W > 0.0f && tc_c > 0.0f && tc_p > 0.0f && mh > 0.0f)
        {
            res.shadow_rays += 1u;
            if (!pdfsim_bridge_visible_conservative(previous_surface, current.light_id, current.light_uv, true)) tc_p = 0.0f;
        }
        pdfsim_float dc = mc * tc_c + mh * tc_p;
        pdfsim_float dh = mh * th_p + mc * th_c;
        pdfsim_float wc = dc > 0.0f ? mc * tc_c / dc : 0.0f;
        pdfsim_float wh = dh > 0.0f ? mh * th_p / dh : 0.0f;
        took_current = pdfsim_reservoir_combine(r, current, tc_c, wc, mc, pdfsim_rng_next(rng));
        took_history = pdfsim_reservoir_combine(r, h, th_c, wh, mh, pdfsim_rng_next(rng));
        pdfsim_reservoir_finalize(r, 1.0f);
    }
    // Visibility change (p.visibility_change_factor < 1, visibility reuse on): the history's sample
    // was visible for the previous frame (W > 0: visibility reuse zeroes occluded samples) and could
    // light this surface (th_c > 0), so whether it is occluded here now tells whether the pixel's
    // visibility changed. The ray is the same one the bias correction below traces when it keeps
    // the history's sample, so it is traced once and shared.
    // Two gates trace the ray only where this frame's own evidence contradicts the lobe: the lobe
    // has seen light (weight > 0; a uniform lobe says "no light here" and restarts by itself at
    // its first visible sample, pdfsim_lobe_state_update) and this frame's estimator sample, traced
    // at this pixel by the initial pass, was occluded. A pixel that keeps seeing light needs no
    // test. Measured on the sample's moving occluder (docs/math.md s.7): the gates take the test
    // from 0.94 to 0.02 extra rays per pixel and keep most of its gain.
    pdfsim_bool lit_lobe_own_sample_occluded = res.lobe.weight > 0.0f && own_sample_occluded;
    pdfsim_float vis_factor = pdfsim_clamp_finite(p.visibility_change_factor, 0.0f, 1.0f);
    pdfsim_bool vis_test = vis_factor < 1.0f && p.visibility_reuse != 0u && h_has && h.W > 0.0f && th_c > 0.0f &&
                           lit_lobe_own_sample_occluded;
    pdfsim_bool history_visible = true;
    pdfsim_bool history_traced = false;
    // Bias correction: the output holds a sample visible here (the history's may not be).
    if (corrected && took_history && pdfsim_reservoir_has_sample(r))
    {
        res.shadow_rays += 1u;
        history_visible = pdfsim_bridge_visible_conservative(surface, r.light_id, r.light_uv, false);
        history_traced = true;
        if (!history_visible) r.W = 0.0f;
    }
    if (vis_test && !history_traced)
    {
        res.shadow_rays += 1u;
        history_visible = pdfsim_bridge_visible_conservative(surface, h.light_id, h.light_uv, false);
    }
    // Reduce before the update (as the moving-light factor): this frame's sample then counts in full.
    if (vis_test && !history_visible) pdfsim_lobe_state_reduce(res.lobe, vis_factor);
    res.reservoir = r;
    pdfsim_lobe_state_update(res.lobe, history_input.estimator_dir, history_input.estimator_weight, p.estimator_cap);
    return res;
}

// The temporal stage: pdfsim_temporal_reproject (skipped when temporal_input.history_valid is false), then
// pdfsim_temporal_merge. The engine supplies only the motion vectors, the previous G-buffer and
// the previous frame's reservoirs and lobe states through the bridge; the disocclusion decision
// and the lobe reset happen here.
PDFSIM_FUNC PdfsimTemporalResult pdfsim_temporal_resampling(PdfsimReservoir current, PdfsimBridgeSurface surface,
                                                           PdfsimTemporalInput temporal_input, pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimTemporalHistory history;
    history.found = false;
    history.pixel = pdfsim_int2(-1, -1);
    history.surface = surface;
    history.reservoir = pdfsim_reservoir_empty();
    history.lobe = pdfsim_lobe_state_reset();
    history.surfaces_loaded = 0u;
    if (temporal_input.history_valid) history = pdfsim_temporal_reproject(surface, pixel, p);
    return pdfsim_temporal_merge(current, surface, history, temporal_input, pixel, p);
}

#endif  // PDFSIM_TEMPORAL_RESAMPLING_H
