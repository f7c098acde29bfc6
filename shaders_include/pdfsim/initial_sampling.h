// pdfsim/initial_sampling.h - initial RIS over engine-drawn candidates, with visibility reuse
// and the mean-direction estimator's own sample.
#ifndef PDFSIM_INITIAL_SAMPLING_H
#define PDFSIM_INITIAL_SAMPLING_H
#include "bridge.h"
#include "rng.h"

struct PdfsimInitialResult
{
    PdfsimReservoir reservoir;      // the lighting reservoir (M = 1: one RIS sample, also when it found nothing)
    pdfsim_float3 estimator_dir;    // unit direction to the estimator's sample (0 when none)
    pdfsim_float estimator_weight;  // its resampling weight p^ W, 0 when occluded or none
    pdfsim_uint shadow_rays;        // rays traced here (for ray-budget accounting)
};

// Resampled importance sampling [Talbot 2005; Bitterli 2020] over p.initial_candidates
// candidates (clamped to 1..PDFSIM_MAX_INITIAL_CANDIDATES) drawn by pdfsim_bridge_sample_light.
// RIS weight target / source_pdf; W = weight_sum / (N target); the reservoir leaves with M = 1
// (with no sample and W = 0 when every candidate had zero weight).
// Visibility reuse (p.visibility_reuse != 0): one shadow ray tests the selected sample and an
// occluded sample gets W = 0 (M is kept) [Bitterli 2020].
// The estimator's sample: with PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT a second selection over the
// same candidates uses the similarity stream, so the lobe's noise is not the lighting's [talk];
// it costs one more shadow ray only when the two selections differ. With SHARED it is the
// lighting sample. Its weight is p^ W with the same W formula, times its visibility (the
// estimator always needs visibility, so it traces its ray even without visibility reuse).
PDFSIM_FUNC PdfsimInitialResult pdfsim_initial_sampling(PdfsimBridgeSurface surface, pdfsim_uint2 pixel, PdfsimParams p)
{
    PdfsimRng rng = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_INITIAL);
    PdfsimRng rng_est = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_SIMILARITY);
    pdfsim_uint n = clamp(p.initial_candidates, 1u, PDFSIM_MAX_INITIAL_CANDIDATES);
    PdfsimReservoir r = pdfsim_reservoir_empty();
    PdfsimReservoir e = pdfsim_reservoir_empty();
    for (pdfsim_uint i = 0u; i < PDFSIM_MAX_INITIAL_CANDIDATES; ++i)
    {
        if (i >= n) break;
        pdfsim_float u0 = pdfsim_rng_next(rng);
        pdfsim_float u1 = pdfsim_rng_next(rng);
        pdfsim_float u2 = pdfsim_rng_next(rng);
        pdfsim_float3 u = pdfsim_float3(u0, u1, u2);
        pdfsim_uint id = PDFSIM_INVALID_LIGHT;
        pdfsim_float2 uv = pdfsim_float2(0.0f, 0.0f);
        pdfsim_float pdf = 0.0f;
        pdfsim_float target = 0.0f;
        pdfsim_float w = 0.0f;
        if (pdfsim_bridge_sample_light(surface, u, id, uv, pdf))
        {
            target = pdfsim_sanitize_weight(pdfsim_bridge_target(surface, id, uv, false));
            pdf = pdfsim_sanitize_weight(pdf);
            w = pdf > 0.0f ? target / pdf : 0.0f;
        }
        pdfsim_reservoir_stream(r, id, uv, target, w, 1.0f, pdfsim_rng_next(rng));
        pdfsim_reservoir_stream(e, id, uv, target, w, 1.0f, pdfsim_rng_next(rng_est));
    }
    pdfsim_reservoir_finalize(r, r.M);
    pdfsim_reservoir_finalize(e, e.M);
    // One RIS sample, found or not: an empty result is still one sample (of zero contribution),
    // and dropping it from M would bias the 1/M and MIS merges upwards.
    r.M = 1.0f;

    PdfsimInitialResult res;
    res.shadow_rays = 0u;
    pdfsim_bool lighting_visible = false;
    pdfsim_bool lighting_tested = false;
    if (p.visibility_reuse != 0u && pdfsim_reservoir_has_sample(r))
    {
        lighting_visible = pdfsim_bridge_visible(surface, r.light_id, r.light_uv);
        lighting_tested = true;
        res.shadow_rays += 1u;
        if (!lighting_visible) r.W = 0.0f;
    }
    pdfsim_bool shared_sample = p.estimator_sample == PDFSIM_ESTIMATOR_SAMPLE_SHARED ||
                                (e.light_id == r.light_id && e.light_uv.x == r.light_uv.x && e.light_uv.y == r.light_uv.y);
    if (p.estimator_sample == PDFSIM_ESTIMATOR_SAMPLE_SHARED) e = r;
    pdfsim_bool est_visible = false;
    if (pdfsim_reservoir_has_sample(e))
    {
        if (shared_sample && lighting_tested)
            est_visible = lighting_visible;
        else
        {
            est_visible = pdfsim_bridge_visible(surface, e.light_id, e.light_uv);
            res.shadow_rays += 1u;
        }
    }
    res.estimator_dir = pdfsim_float3(0.0f, 0.0f, 0.0f);
    res.estimator_weight = 0.0f;
    if (est_visible)
    {
        pdfsim_float3 v = pdfsim_bridge_sample_vector(surface, e.light_id, e.light_uv, false);
        res.estimator_dir = pdfsim_safe_normalize(v, pdfsim_float3(0.0f, 0.0f, 0.0f));
        res.estimator_weight = pdfsim_sanitize_weight(e.target * e.W);
    }
    res.reservoir = r;
    return res;
}

#endif  // PDFSIM_INITIAL_SAMPLING_H
