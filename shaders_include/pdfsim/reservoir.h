// pdfsim/reservoir.h - the ReSTIR reservoir: weighted reservoir sampling over light samples.
//
// A reservoir holds one selected light sample y (an engine-defined light index and a 2D
// position on that light), its target value p^(y) at the owning pixel, the unbiased
// contribution weight W (so f(y) W estimates the pixel's integral) and the confidence M (how
// many candidates it stands for) [Bitterli et al. 2020; Wyman et al. 2023, "A Gentle
// Introduction to ReSTIR"]. All functions keep every field finite and W, M, target >= 0 for
// any input.
#ifndef PDFSIM_RESERVOIR_H
#define PDFSIM_RESERVOIR_H
#include "packing.h"
#include "params.h"

// Light index of an empty reservoir.
PDFSIM_CONST pdfsim_uint PDFSIM_INVALID_LIGHT = 0xffffffffu;
// Largest confidence a reservoir keeps (the packed form stores M as a half float).
PDFSIM_CONST pdfsim_float PDFSIM_RESERVOIR_MAX_M = 65504.0f;

struct PdfsimReservoir
{
    pdfsim_uint light_id;       // engine light index, PDFSIM_INVALID_LIGHT when empty
    pdfsim_float2 light_uv;     // position on the light in [0, 1]^2 (engine-defined meaning)
    pdfsim_float target;        // p^(y) at the owning pixel (>= 0)
    pdfsim_float weight_sum;    // running sum of resampling weights while streaming (>= 0)
    pdfsim_float W;             // unbiased contribution weight (>= 0), 0 when empty or occluded
    pdfsim_float M;             // confidence (>= 0), in candidates
};

// An empty reservoir: no sample, all weights 0.
PDFSIM_FUNC PdfsimReservoir pdfsim_reservoir_empty()
{
    PdfsimReservoir r;
    r.light_id = PDFSIM_INVALID_LIGHT;
    r.light_uv = pdfsim_float2(0.0f, 0.0f);
    r.target = 0.0f;
    r.weight_sum = 0.0f;
    r.W = 0.0f;
    r.M = 0.0f;
    return r;
}

// True when the reservoir holds a sample with a positive contribution weight.
PDFSIM_FUNC pdfsim_bool pdfsim_reservoir_has_sample(PdfsimReservoir r)
{
    return r.light_id != PDFSIM_INVALID_LIGHT && r.W > 0.0f;
}

// Streams one candidate into the reservoir (weighted reservoir sampling, Chao 1982): adds
// `weight` to the running sum and selects the candidate with probability weight / weight_sum,
// using one uniform number u in [0, 1). `confidence` is added to M. Bad weights (NaN,
// negative, zero) and the id PDFSIM_INVALID_LIGHT are never selected and add no weight.
// Returns true when selected.
PDFSIM_FUNC pdfsim_bool pdfsim_reservoir_stream(PDFSIM_INOUT(PdfsimReservoir) r, pdfsim_uint light_id,
                                               pdfsim_float2 light_uv, pdfsim_float target,
                                               pdfsim_float weight, pdfsim_float confidence, pdfsim_float u)
{
    pdfsim_float w = light_id != PDFSIM_INVALID_LIGHT ? pdfsim_sanitize_weight(weight) : 0.0f;
    r.M = min(pdfsim_sanitize_weight(r.M) + pdfsim_sanitize_weight(confidence), PDFSIM_RESERVOIR_MAX_M);
    r.weight_sum = min(pdfsim_sanitize_weight(r.weight_sum) + w, PDFSIM_FLT_MAX);
    pdfsim_bool take = w > 0.0f && pdfsim_clamp_finite(u, 0.0f, 1.0f) * r.weight_sum < w;
    if (take)
    {
        r.light_id = light_id;
        r.light_uv = pdfsim_float2(pdfsim_clamp_finite(light_uv.x, 0.0f, 1.0f), pdfsim_clamp_finite(light_uv.y, 0.0f, 1.0f));
        r.target = pdfsim_sanitize_weight(target);
    }
    return take;
}

// The reservoir with every field forced into its documented range: W, M, target and
// weight_sum finite and >= 0 (M <= PDFSIM_RESERVOIR_MAX_M), light_uv in [0, 1]^2, and W = 0 when
// there is no sample. Stages apply it to every reservoir they receive.
PDFSIM_FUNC PdfsimReservoir pdfsim_reservoir_sanitize(PdfsimReservoir r)
{
    PdfsimReservoir o;
    o.light_id = r.light_id;
    o.light_uv = pdfsim_float2(pdfsim_clamp_finite(r.light_uv.x, 0.0f, 1.0f), pdfsim_clamp_finite(r.light_uv.y, 0.0f, 1.0f));
    o.target = pdfsim_sanitize_weight(r.target);
    o.weight_sum = pdfsim_sanitize_weight(r.weight_sum);
    o.W = r.light_id != PDFSIM_INVALID_LIGHT ? pdfsim_sanitize_weight(r.W) : 0.0f;
    if (o.W >= PDFSIM_FLT_MAX) o.W = 0.0f;
    o.M = min(pdfsim_sanitize_weight(r.M), PDFSIM_RESERVOIR_MAX_M);
    return o;
}

// Merges another reservoir `src` into `r` (the combine step of ReSTIR): src's sample enters
// with resampling weight  weight_scale * target_here * src.W,  where target_here is p^ of
// src's sample re-evaluated at r's pixel and weight_scale is the MIS weight (pairwise) or the
// effective confidence (1/M normalization). `confidence` is added to r.M. Returns true when
// src's sample was selected.
PDFSIM_FUNC pdfsim_bool pdfsim_reservoir_combine(PDFSIM_INOUT(PdfsimReservoir) r, PdfsimReservoir src,
                                                pdfsim_float target_here, pdfsim_float weight_scale,
                                                pdfsim_float confidence, pdfsim_float u)
{
    pdfsim_float t = pdfsim_sanitize_weight(target_here);
    pdfsim_float w = pdfsim_sanitize_weight(weight_scale) * t * pdfsim_sanitize_weight(src.W);
    if (src.light_id == PDFSIM_INVALID_LIGHT) w = 0.0f;
    return pdfsim_reservoir_stream(r, src.light_id, src.light_uv, t, w, confidence, u);
}

// Finishes a resampling pass: W = weight_sum / (target * denominator), where denominator is
// r.M for 1/M normalization (or the candidate count in plain RIS) and 1 when the weights were
// MIS-weighted. A zero target, zero sum or bad denominator gives W = 0 (the sample is dropped).
PDFSIM_FUNC void pdfsim_reservoir_finalize(PDFSIM_INOUT(PdfsimReservoir) r, pdfsim_float denominator)
{
    pdfsim_float d = pdfsim_sanitize_weight(denominator) * r.target;
    pdfsim_float W = d > 0.0f ? r.weight_sum / d : 0.0f;
    r.W = pdfsim_sanitize_weight(W);
    if (r.W >= PDFSIM_FLT_MAX) r.W = 0.0f;  // a sum over a denormal target: treat as degenerate
    if (!(r.W > 0.0f)) r.W = 0.0f;
    r.weight_sum = 0.0f;
}

// Caps the confidence at `cap` (history length control: RTXDI caps at 20 x the current M).
PDFSIM_FUNC void pdfsim_reservoir_cap_m(PDFSIM_INOUT(PdfsimReservoir) r, pdfsim_float cap)
{
    r.M = min(pdfsim_sanitize_weight(r.M), pdfsim_sanitize_weight(cap));
}

// Packed form, 16 bytes per pixel:
//   data.x  light_id (32 bits)
//   data.y  light_uv as 2 x unorm16 (u low, v high): 1.5e-5 steps on the light
//   data.z  W as float32 bits
//   data.w  M as half (low 16 bits; exact for integers up to 2048) and target as half (high;
//           clamped to 65504: informational only, no stage reads it; the stages re-evaluate p^
//           through pdfsim_bridge_target, so HDR targets keep consistent MIS weights).
//           weight_sum is not stored: it is 0 after finalize.
PDFSIM_FUNC PdfsimPackedReservoir pdfsim_reservoir_pack(PdfsimReservoir r)
{
    PdfsimPackedReservoir p;
    pdfsim_uint uv = pdfsim_pack_unorm(r.light_uv.x, 16u) | (pdfsim_pack_unorm(r.light_uv.y, 16u) << 16);
    pdfsim_float W = pdfsim_sanitize_weight(r.W);
    pdfsim_float M = min(pdfsim_sanitize_weight(r.M), PDFSIM_RESERVOIR_MAX_M);
    pdfsim_float t = min(pdfsim_sanitize_weight(r.target), 65504.0f);
    p.data = pdfsim_uint4(r.light_id, uv, pdfsim_asuint(W), pdfsim_pack_half2(M, t));
    return p;
}

// Inverse of pdfsim_reservoir_pack; any bit pattern unpacks to a valid reservoir (NaN or
// negative stored values become 0).
PDFSIM_FUNC PdfsimReservoir pdfsim_reservoir_unpack(PdfsimPackedReservoir p)
{
    PdfsimReservoir r;
    r.light_id = p.data.x;
    r.light_uv = pdfsim_float2(pdfsim_unpack_unorm(p.data.y & 0xffffu, 16u), pdfsim_unpack_unorm(p.data.y >> 16, 16u));
    r.W = pdfsim_sanitize_weight(pdfsim_asfloat(p.data.z));
    if (r.W >= PDFSIM_FLT_MAX) r.W = 0.0f;
    pdfsim_float2 mt = pdfsim_unpack_half2(p.data.w);
    r.M = min(pdfsim_sanitize_weight(mt.x), PDFSIM_RESERVOIR_MAX_M);
    r.target = min(pdfsim_sanitize_weight(mt.y), 65504.0f);
    r.weight_sum = 0.0f;
    return r;
}

#endif  // PDFSIM_RESERVOIR_H
