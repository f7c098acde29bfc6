// pdfsim/direction_estimator.h - the per-pixel mean-direction estimate behind each vMF lobe.
//
// The lobe of a pixel is fitted to the mean direction v = E_p[w] of its normalized target
// pdf p. One sample per frame is far too few, so v is averaged over time with the resampling
// weights [talk: "weighted importance sampling / ratio estimator"]:
//     v = sum_t w_t d_t / sum_t w_t,   w_t = p^(y_t) W_t  (the sample's resampling weight)
// A sample whose visibility test failed has w_t = 0: it adds nothing to the direction sum and
// nothing to the weight sum. The design model (docs/sources.md) found this detail
// decisive: adding a zero vector with a nonzero weight makes shadowed lobes near-uniform, and
// the light leak and darkening come back. A pixel that has seen no visible sample keeps v = 0,
// the uniform lobe. The state stays per pixel over time (merging lobes spatially blurred them,
// same section) and is reset on disocclusion.
#ifndef PDFSIM_DIRECTION_ESTIMATOR_H
#define PDFSIM_DIRECTION_ESTIMATOR_H
#include "vmf.h"
#include "packing.h"
#include "params.h"

// Largest history count the packed form can hold (7 bits in quarter frames). The cap
// (PdfsimParams.estimator_cap) must be at most PDFSIM_LOBE_MAX_COUNT - 1.
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_MAX_COUNT = 31.75f;
// Range of the stored weight sum (packed with a 6-bit exponent, so 2^-31..2^32 [chosen here]).
// Incoming weights are clamped into it too, so the ratio between history and a new sample is kept
// for weights inside the range; weights below 2^-31 (or above 4e9) all count as the bound, so
// keep p^ W of a typical sample in that range (scale the target function if needed).
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_MIN_WEIGHT = 4.656612873e-10f;  // 2^-31
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_MAX_WEIGHT = 4.0e9f;            // below 2^32

struct PdfsimLobeState
{
    pdfsim_float3 mean;    // ratio estimate of E[w], |mean| <= 1; 0 = no visible sample yet
    pdfsim_float weight;   // sum of the resampling weights behind `mean` (capped history), >= 0
    pdfsim_float count;    // frames accumulated since the last reset (capped), >= 0
};

// The state of a pixel with no history (after a disocclusion): uniform lobe, count 0.
PDFSIM_FUNC PdfsimLobeState pdfsim_lobe_state_reset()
{
    PdfsimLobeState s;
    s.mean = pdfsim_float3(0.0f, 0.0f, 0.0f);
    s.weight = 0.0f;
    s.count = 0.0f;
    return s;
}

// A state with every field forced into its documented range.
PDFSIM_FUNC PdfsimLobeState pdfsim_lobe_state_sanitize(PdfsimLobeState s)
{
    PdfsimLobeState o;
    pdfsim_float len = pdfsim_safe_length(s.mean);
    o.mean = len > 1.0f ? pdfsim_safe_normalize(s.mean, pdfsim_float3(0.0f, 0.0f, 0.0f))
                        : (len > 0.0f ? s.mean : pdfsim_float3(0.0f, 0.0f, 0.0f));
    o.weight = min(pdfsim_sanitize_weight(s.weight), PDFSIM_LOBE_MAX_WEIGHT);
    o.count = min(pdfsim_sanitize_weight(s.count), PDFSIM_LOBE_MAX_COUNT);
    if (!(o.weight > 0.0f)) o.mean = pdfsim_float3(0.0f, 0.0f, 0.0f);
    return o;
}

// One temporal update with this frame's sample: unit direction `dir` from the pixel to the
// sample and its resampling weight `weight` (0 when the sample was occluded or there is none).
// Before adding, a history longer than `cap` frames is shortened to `cap` (its weight sum
// scaled by the same factor, so it keeps its per-frame weight); then
//     mean' = (weight_h mean + weight dir) / (weight_h + weight),  count' = count + 1.
// cap is clamped into [1, PDFSIM_LOBE_MAX_COUNT - 1]. Works on CPU or GPU.
PDFSIM_FUNC void pdfsim_lobe_state_update(PDFSIM_INOUT(PdfsimLobeState) s, pdfsim_float3 dir, pdfsim_float weight,
                                         pdfsim_float cap)
{
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_float c = pdfsim_clamp_finite(cap, 1.0f, PDFSIM_LOBE_MAX_COUNT - 1.0f);
    if (s.count > c)
    {
        s.weight = s.weight * (c / s.count);
        s.count = c;
    }
    pdfsim_float w = pdfsim_sanitize_weight(weight);
    pdfsim_float len = pdfsim_safe_length(dir);
    if (!(len > 0.0f)) w = 0.0f;
    if (w > 0.0f)
    {
        w = clamp(w, PDFSIM_LOBE_MIN_WEIGHT, PDFSIM_LOBE_MAX_WEIGHT);
        pdfsim_float3 d = pdfsim_safe_normalize(dir, pdfsim_float3(0.0f, 0.0f, 1.0f));
        // t = w / (weight_h + w) without overflow (both are below 2^32).
        pdfsim_float t = w / (s.weight + w);
        s.mean = s.mean + (d - s.mean) * t;
        s.weight = min(s.weight + w, PDFSIM_LOBE_MAX_WEIGHT);
    }
    s.count = min(s.count + 1.0f, PDFSIM_LOBE_MAX_COUNT);
    s = pdfsim_lobe_state_sanitize(s);
}

// Moving-light reduction factor exp(lambda (dot(d_before, d_now) - 1)) for the direction to the
// reused light sample as seen last frame and now [talk, slide "Reduction of Delay for Moving
// Lights"; lambda = 1000 2nd-hand, docs/sources.md]. 1 for a static light; lambda <= 0 or NaN gives 1.
// The dot is formed as 1 - |a - b|^2 / 2 so tiny motions are not lost to rounding.
PDFSIM_FUNC pdfsim_float pdfsim_moving_light_factor(pdfsim_float3 dir_before, pdfsim_float3 dir_now, pdfsim_float lambda)
{
    if (!(pdfsim_is_finite(lambda) && lambda > 0.0f)) return 1.0f;
    pdfsim_float3 a = pdfsim_safe_normalize(dir_before, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float3 b = pdfsim_safe_normalize(dir_now, pdfsim_float3(0.0f, 0.0f, 1.0f));
    return pdfsim_saturate(exp(-min(lambda, 1.0e30f) * pdfsim_one_minus_cos(a, b)));
}

// Shortens the history by `factor` in [0, 1] (count and weight sum alike), e.g. by
// pdfsim_moving_light_factor: the lobe then follows a moving light faster and the hybrid's
// count-based blend leans on the previous heuristic.
PDFSIM_FUNC void pdfsim_lobe_state_reduce(PDFSIM_INOUT(PdfsimLobeState) s, pdfsim_float factor)
{
    pdfsim_float f = pdfsim_clamp_finite(factor, 0.0f, 1.0f);
    s = pdfsim_lobe_state_sanitize(s);
    s.count = s.count * f;
    s.weight = s.weight * f;
    if (!(s.weight > 0.0f)) s.mean = pdfsim_float3(0.0f, 0.0f, 0.0f);
}

// The vMF lobe of a state (Banerjee fit of its mean; uniform when mean = 0).
PDFSIM_FUNC PdfsimVmf pdfsim_lobe_state_to_vmf(PdfsimLobeState s)
{
    return pdfsim_vmf_from_mean_direction(pdfsim_lobe_state_sanitize(s).mean);
}

// Weight sum <-> 9-bit code: 6-bit exponent (2^-31 .. 2^31) and 3-bit mantissa (rounded,
// relative error <= 6.3 %); code 0 is weight 0.
PDFSIM_FUNC pdfsim_uint pdfsim_lobe_pack_weight(pdfsim_float w)
{
    w = pdfsim_sanitize_weight(w);
    if (!(w > 0.0f)) return 0u;
    w = clamp(w, PDFSIM_LOBE_MIN_WEIGHT, PDFSIM_LOBE_MAX_WEIGHT);
    pdfsim_uint b = pdfsim_asuint(w) + 0x80000u;  // round the mantissa to 3 bits
    pdfsim_uint e = min(max(b >> 23, 96u), 158u);
    pdfsim_uint m = (b >> 20) & 7u;
    if ((b >> 23) > 158u) m = 7u;
    return ((e - 95u) << 3) | m;
}
PDFSIM_FUNC pdfsim_float pdfsim_lobe_unpack_weight(pdfsim_uint code)
{
    code = code & 0x1ffu;
    if (code == 0u) return 0.0f;
    pdfsim_uint e = (code >> 3) + 95u;
    return pdfsim_asfloat((e << 23) | ((code & 7u) << 20));
}

// Packed form, 8 bytes per pixel (the talk used 16):
//   data.x  axis of `mean`, octahedral 2 x 16 bits
//   data.y  bits  0..15: 1 - |mean| as half (relative precision 2^-11, so the sharpness of
//                        sharp lobes keeps about 3 digits)
//           bits 16..22: count in quarter frames (0 .. 31.75)
//           bits 23..31: weight sum, see pdfsim_lobe_pack_weight
// The packing error of the similarity is measured in tests/ and documented in docs/math.md.
PDFSIM_FUNC PdfsimPackedLobeState pdfsim_lobe_state_pack(PdfsimLobeState s)
{
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_float len = pdfsim_safe_length(s.mean);
    PdfsimPackedLobeState p;
    pdfsim_uint axis = pdfsim_pack_oct(len > 0.0f ? s.mean : pdfsim_float3(0.0f, 0.0f, 1.0f), 16u);
    pdfsim_uint q = pdfsim_f32_to_f16(pdfsim_clamp_finite(1.0f - len, 0.0f, 1.0f));
    pdfsim_uint count = pdfsim_uint(floor(min(s.count, PDFSIM_LOBE_MAX_COUNT) * 4.0f + 0.5f));
    p.data = pdfsim_uint2(axis, q | (min(count, 127u) << 16) | (pdfsim_lobe_pack_weight(s.weight) << 23));
    return p;
}

PDFSIM_FUNC PdfsimLobeState pdfsim_lobe_state_unpack(PdfsimPackedLobeState p)
{
    PdfsimLobeState s;
    pdfsim_float3 axis = pdfsim_unpack_oct(p.data.x, 16u);
    pdfsim_float len = 1.0f - pdfsim_clamp_finite(pdfsim_f16_to_f32(p.data.y & 0xffffu), 0.0f, 1.0f);
    s.mean = axis * len;
    s.count = pdfsim_float((p.data.y >> 16) & 127u) * 0.25f;
    s.weight = pdfsim_lobe_unpack_weight(p.data.y >> 23);
    return pdfsim_lobe_state_sanitize(s);
}

#endif  // PDFSIM_DIRECTION_ESTIMATOR_H
