// pdfsim/direction_estimator.h - the per-pixel mean-direction estimate behind each vMF lobe.
//
// The lobe of a pixel is fitted to the mean direction v = E_p[w] of its normalized target
// pdf p. One sample per frame is far too few, so v is averaged over time. The talk weights each
// sample by its resampling weight [talk: "weighted importance sampling / ratio estimator"],
//     v = sum_t w_t d_t / sum_t w_t,   w_t = p^(y_t) W_t,
// but the sample y_t is already resampled close to the target (RIS over 32 candidates), so
// p^(y_t) W_t is nearly the same for every visible sample and the ratio reduces to the plain mean
// of the visible samples' directions: here every visible sample has w_t = 1. That is what lets
// the packed state drop its weight sum (4 bytes per pixel); measured on the CPU scene, the unit
// weights change neither the image nor the contact-shadow error beyond seed-to-seed noise
// (docs/math.md, "Lobe state packing"). A sample whose visibility test failed has w_t = 0: it
// adds nothing to the direction sum and nothing to the weight sum. The design model (docs/sources.md) found this detail
// decisive: adding a zero vector with a nonzero weight makes shadowed lobes near-uniform, and
// the light leak and darkening come back. A pixel that has seen no visible sample keeps v = 0,
// the uniform lobe. The state stays per pixel over time (merging lobes spatially blurred them,
// same section) and is reset on disocclusion.
#ifndef PDFSIM_DIRECTION_ESTIMATOR_H
#define PDFSIM_DIRECTION_ESTIMATOR_H
#include "vmf.h"
#include "packing.h"
#include "params.h"

// Largest history count of the state (the 8-byte form holds it in quarter frames; the 4-byte form
// keeps whole frames up to 31). The cap (PdfsimParams.estimator_cap) must be at most
// PDFSIM_LOBE_MAX_COUNT - 1.
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_MAX_COUNT = 31.75f;
// Range of the weight sum the 8-byte form stores (6-bit exponent, so 2^-31..2^32 [chosen here]).
// With unit weights the sum is a count of visible samples (<= 31.75), well inside it.
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_MIN_WEIGHT = 4.656612873e-10f;  // 2^-31
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_MAX_WEIGHT = 4.0e9f;            // below 2^32

struct PdfsimLobeState
{
    pdfsim_float3 mean;    // mean direction of the visible samples, |mean| <= 1; 0 = no visible sample yet
    pdfsim_float weight;   // their (unit) weight sum: visible samples behind `mean` (capped history), >= 0
    pdfsim_float count;    // frames accumulated since the last reset or the first visible sample after a dark
                           // history (capped), >= 0; see pdfsim_lobe_state_update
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

// Shortens a history longer than `cap` frames (clamped to 1 .. PDFSIM_LOBE_MAX_COUNT - 1) to the
// cap, its weight sum by the same factor. pdfsim_lobe_state_update does this first; the temporal
// stage also does it before the moving-light reduction, so the reduction shortens the history
// the update will use: applied to an uncapped count of cap + 1 instead, any factor above
// cap / (cap + 1) was undone by the cap (no effect below about 0.57 degrees per frame at lambda = 1000).
PDFSIM_FUNC void pdfsim_lobe_state_cap(PDFSIM_INOUT(PdfsimLobeState) s, pdfsim_float cap)
{
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_float c = pdfsim_clamp_finite(cap, 1.0f, PDFSIM_LOBE_MAX_COUNT - 1.0f);
    if (s.count > c)
    {
        s.weight = s.weight * (c / s.count);
        s.count = c;
    }
}

// One temporal update with this frame's sample: unit direction `dir` from the pixel to the
// sample and its resampling weight `weight` (0 when the sample was occluded or there is none).
// Only the sign of `weight` is used: a visible sample has weight 1 (unit weights, see the file
// comment). Before adding, a history longer than `cap` frames is shortened to `cap` (its weight
// sum scaled by the same factor, so it keeps its per-frame weight); then, with w = 1 or 0,
//     mean' = (weight_h mean + w dir) / (weight_h + w),  weight' = weight_h + w,  count' = count + 1,
// except that a visible sample arriving at a state with weight_h = 0 (no visible sample in its
// history) restarts the count: count' = 1. So count is the frames since the reset or since the
// lobe's first visible sample, whichever is later; a pixel that stays dark keeps counting.
// cap is clamped into [1, PDFSIM_LOBE_MAX_COUNT - 1]. Works on CPU or GPU.
PDFSIM_FUNC void pdfsim_lobe_state_update(PDFSIM_INOUT(PdfsimLobeState) s, pdfsim_float3 dir, pdfsim_float weight,
                                         pdfsim_float cap)
{
    pdfsim_lobe_state_cap(s, cap);
    // Unit weights: only whether the sample was visible counts (see the file comment).
    pdfsim_float w = pdfsim_sanitize_weight(weight) > 0.0f ? 1.0f : 0.0f;
    pdfsim_float len = pdfsim_safe_length(dir);
    if (!(len > 0.0f)) w = 0.0f;
    if (w > 0.0f)
    {
        // The first visible sample of a lobe that has seen none (weight 0: uniform, "no light
        // here") starts the lobe's shape: its history restarts, so the hybrid's count-driven blend
        // treats the new one-sample lobe as young instead of trusting it with the dark frames'
        // count. This is where a pixel an occluder uncovers shows its change without a ray
        // (docs/math.md s.7, "Visibility changes").
        if (!(s.weight > 0.0f)) s.count = 0.0f;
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

// The 8-byte packed form (the layout before the 4-byte default; kept for engines that want the
// weight sum and the finer axis, and for the bytes-against-error comparison in docs/math.md):
//   data.x  axis of `mean`, octahedral 2 x 16 bits
//   data.y  bits  0..15: 1 - |mean| as half (relative precision 2^-11, so the sharpness of
//                        sharp lobes keeps about 3 digits)
//           bits 16..22: count in quarter frames (0 .. 31.75)
//           bits 23..31: weight sum, see pdfsim_lobe_pack_weight
// Its packing error is measured in tests/core and documented in docs/math.md.
PDFSIM_FUNC PdfsimPackedLobeState8 pdfsim_lobe_state_pack8(PdfsimLobeState s)
{
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_float len = pdfsim_safe_length(s.mean);
    PdfsimPackedLobeState8 p;
    pdfsim_uint axis = pdfsim_pack_oct(len > 0.0f ? s.mean : pdfsim_float3(0.0f, 0.0f, 1.0f), 16u);
    pdfsim_uint q = pdfsim_f32_to_f16(pdfsim_clamp_finite(1.0f - len, 0.0f, 1.0f));
    pdfsim_uint count = pdfsim_uint(floor(min(s.count, PDFSIM_LOBE_MAX_COUNT) * 4.0f + 0.5f));
    p.data = pdfsim_uint2(axis, q | (min(count, 127u) << 16) | (pdfsim_lobe_pack_weight(s.weight) << 23));
    return p;
}

PDFSIM_FUNC PdfsimLobeState pdfsim_lobe_state_unpack8(PdfsimPackedLobeState8 p)
{
    PdfsimLobeState s;
    pdfsim_float3 axis = pdfsim_unpack_oct(p.data.x, 16u);
    pdfsim_float len = 1.0f - pdfsim_clamp_finite(pdfsim_f16_to_f32(p.data.y & 0xffffu), 0.0f, 1.0f);
    s.mean = axis * len;
    s.count = pdfsim_float((p.data.y >> 16) & 127u) * 0.25f;
    s.weight = pdfsim_lobe_unpack_weight(p.data.y >> 23);
    return pdfsim_lobe_state_sanitize(s);
}


// ---- The 4-byte packed form (the default PdfsimPackedLobeState) ----
// It stores what the comparison needs (docs/math.md, "Lobe state packing"):
//   bits  0..19  axis of `mean`, octahedral 2 x 10 bits (pdfsim_pack_oct; about 2.8e-3 rad)
//   bits 20..26  sharpness code c: 0 = no visible sample yet (mean 0, weight 0); c >= 1 holds the
//                smoothed sharpness k' (pdfsim_vmf_smooth with alpha) as
//                k' = K0 expm1((c - 1) h), h = log1p(k'_max / K0) / 126, K0 = 0.5: steps of equal
//                size in log(1 + k' / K0), i.e. absolute steps for broad lobes (where S^beta moves
//                with the absolute difference of the sharpnesses) and relative steps of about
//                4.3 % at alpha = 100 for sharp ones (where it moves with their ratio). k'_max is
//                the smoothed PDFSIM_VMF_MAX_SHARPNESS, just below alpha.
//   bits 27..31  count in whole frames, 0..31 (rounded; counts above 31 store 31)
// The weight sum is not stored: with unit weights it is the number of visible samples in the
// history, and the unpacked state takes it as its count (every frame visible) when c >= 1.
// The estimator's mean length is recovered by undoing the smoothing and the Banerjee fit
// (pdfsim_lobe_mean_length_from_sharpness), so the comparison lobe of an unpacked state is the
// stored one. Pack and unpack take the alpha the comparison uses (PdfsimParams.vmf_alpha).
PDFSIM_CONST pdfsim_uint PDFSIM_LOBE_AXIS_BITS = 10u;
PDFSIM_CONST pdfsim_float PDFSIM_LOBE_SHARPNESS_KNEE = 0.5f;  // K0 above [chosen here: tests/core]

// Banerjee's fit inverted: the mean resultant length r in [0, 1) whose
// pdfsim_vmf_sharpness_from_mean_length is k (k clamped into [0, PDFSIM_VMF_MAX_SHARPNESS]).
// Newton's method on s = 1 - r, k s (2 - s) = 2 - 3 s^2 + s^3, from s = 1 / (1 + k) (exact at
// k = 0, the large-k asymptote 1 / k): four steps keep r within 1e-6 of the root, and s within
// 1e-5 relative for sharp lobes (tests/core).
PDFSIM_FUNC pdfsim_float pdfsim_lobe_mean_length_from_sharpness(pdfsim_float k)
{
    k = pdfsim_vmf_clamp_sharpness(k);
    pdfsim_float s = 1.0f / (1.0f + k);
    for (pdfsim_uint i = 0u; i < 4u; ++i)
    {
        pdfsim_float f = k * s * (2.0f - s) - (2.0f - 3.0f * s * s + s * s * s);
        pdfsim_float df = k * (2.0f - 2.0f * s) + 6.0f * s - 3.0f * s * s;
        s = clamp(s - f / max(df, 1.0e-30f), 0.0f, 1.0f);
    }
    return 1.0f - s;
}

// Step h of the sharpness code for smoothing alpha (alpha <= 0 or non-finite: no smoothing,
// k'_max = PDFSIM_VMF_MAX_SHARPNESS). Internal helper of the 4-byte form.
PDFSIM_FUNC pdfsim_float pdfsim_lobe_code_step(pdfsim_float alpha)
{
    pdfsim_float kmax = PDFSIM_VMF_MAX_SHARPNESS;
    if (pdfsim_is_finite(alpha) && alpha > 0.0f) kmax = kmax / (1.0f + kmax / alpha);
    return pdfsim_log1p(kmax / PDFSIM_LOBE_SHARPNESS_KNEE) / 126.0f;
}

PDFSIM_FUNC PdfsimPackedLobeState pdfsim_lobe_state_pack(PdfsimLobeState s, pdfsim_float alpha)
{
    s = pdfsim_lobe_state_sanitize(s);
    pdfsim_float len = pdfsim_safe_length(s.mean);
    pdfsim_uint axis = pdfsim_pack_oct(len > 0.0f ? s.mean : pdfsim_float3(0.0f, 0.0f, 1.0f), PDFSIM_LOBE_AXIS_BITS);
    pdfsim_uint code = 0u;
    if (s.weight > 0.0f)
    {
        pdfsim_float k = pdfsim_vmf_smooth(pdfsim_vmf_from_mean_direction(s.mean), alpha).sharpness;
        pdfsim_float x = pdfsim_log1p(k / PDFSIM_LOBE_SHARPNESS_KNEE) / pdfsim_lobe_code_step(alpha);
        code = 1u + min(pdfsim_uint(floor(pdfsim_clamp_finite(x, 0.0f, 126.0f) + 0.5f)), 126u);
    }
    pdfsim_uint count = min(pdfsim_uint(floor(s.count + 0.5f)), 31u);
    if (code != 0u) count = max(count, 1u);  // a visible sample needs a history of at least 1
    PdfsimPackedLobeState p;
    p.data = axis | (code << 20) | (count << 27);
    return p;
}

// The stored count (whole frames) without unpacking the rest, e.g. for the hybrid's blend factor.
PDFSIM_FUNC pdfsim_float pdfsim_lobe_state_packed_count(PdfsimPackedLobeState p)
{
    return pdfsim_float(p.data >> 27);
}

// The smoothed sharpness k' of a 4-byte state (0 for code 0 and 1). Internal helper. exp - 1
// rather than pdfsim_expm1: the argument is at least one step (0.042 at alpha = 100), where the
// cancellation costs under 2e-6 relative, far below the 4.3 % step of the code.
PDFSIM_FUNC pdfsim_float pdfsim_lobe_packed_sharpness(pdfsim_uint code, pdfsim_float step)
{
    // (min: the top code may round a little past PDFSIM_VMF_MAX_SHARPNESS with smoothing off.)
    return code > 1u ? min(PDFSIM_LOBE_SHARPNESS_KNEE * (exp(pdfsim_float(code - 1u) * step) - 1.0f), PDFSIM_VMF_MAX_SHARPNESS) : 0.0f;
}

// Every bit pattern unpacks to a valid state (|mean| < 1, weight and count in range).
PDFSIM_FUNC PdfsimLobeState pdfsim_lobe_state_unpack(PdfsimPackedLobeState p, pdfsim_float alpha)
{
    pdfsim_uint code = (p.data >> 20) & 127u;
    pdfsim_float kp = pdfsim_lobe_packed_sharpness(code, pdfsim_lobe_code_step(alpha));
    // Undo the smoothing k' = k / (1 + k / alpha); k' < alpha holds for every code.
    pdfsim_float k = kp;
    if (pdfsim_is_finite(alpha) && alpha > 0.0f) k = kp / max(1.0f - kp / alpha, 1.0f / PDFSIM_VMF_MAX_SHARPNESS);
    PdfsimLobeState s;
    s.count = pdfsim_lobe_state_packed_count(p);
    s.weight = code != 0u ? max(s.count, 1.0f) : 0.0f;
    s.mean = pdfsim_unpack_oct(p.data, PDFSIM_LOBE_AXIS_BITS) * (code > 1u ? pdfsim_lobe_mean_length_from_sharpness(k) : 0.0f);
    return s;
}

#endif  // PDFSIM_DIRECTION_ESTIMATOR_H
