// pdfsim/vmf.h - von Mises-Fisher lobes: fit, evaluation, product integral, similarity,
// smoothing and sampling, in forms that stay finite in float32 for every sharpness.
//
// V(w; mu, k) = C(k) exp(k dot(mu, w)),  C(k) = k / (4 pi sinh k),  C(0) = 1 / (4 pi).
// Every formula goes through A(k) = k / (1 - exp(-2k)) (A(0) = 1/2), so that
// C(k) = A(k) exp(-k) / (2 pi) and no sinh or exp(+k) is ever formed: the naive form
// overflows past k ~ 88 in float32. Derivations and sources: docs/math.md.
#ifndef PDFSIM_VMF_H
#define PDFSIM_VMF_H
#include "math.h"

// Sharpness range. Inputs above PDFSIM_VMF_MAX_SHARPNESS (and +Inf) are clamped to it; NaN
// and negative values become 0 (uniform). 1e6 keeps every product below float32 overflow;
// accuracy is specified (and tested) for 0..1e4.
PDFSIM_CONST pdfsim_float PDFSIM_VMF_MAX_SHARPNESS = 1.0e6f;
// Below this sharpness the lobe is treated with the series of A(k) (relative error < 1e-8).
PDFSIM_CONST pdfsim_float PDFSIM_VMF_SMALL_SHARPNESS = 1.0e-4f;

struct PdfsimVmf
{
    pdfsim_float3 axis;       // unit mean direction
    pdfsim_float sharpness;   // k >= 0 (0 = uniform over the sphere), dimensionless
};

// Sharpness sanitized into [0, PDFSIM_VMF_MAX_SHARPNESS].
PDFSIM_FUNC pdfsim_float pdfsim_vmf_clamp_sharpness(pdfsim_float k)
{
    return pdfsim_clamp_finite(k, 0.0f, PDFSIM_VMF_MAX_SHARPNESS);
}

// A lobe from any axis and sharpness: the axis is normalized (zero or non-finite axis gives
// +z with sharpness 0, i.e. the uniform lobe), the sharpness is clamped as above.
PDFSIM_FUNC PdfsimVmf pdfsim_vmf_make(pdfsim_float3 axis, pdfsim_float sharpness)
{
    PdfsimVmf l;
    pdfsim_float len = pdfsim_safe_length(axis);
    l.axis = pdfsim_safe_normalize(axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    l.sharpness = len > 0.0f ? pdfsim_vmf_clamp_sharpness(sharpness) : 0.0f;
    return l;
}

// The uniform lobe (density 1 / (4 pi) everywhere).
PDFSIM_FUNC PdfsimVmf pdfsim_vmf_uniform()
{
    return pdfsim_vmf_make(pdfsim_float3(0.0f, 0.0f, 1.0f), 0.0f);
}

// A(k) = k / (1 - exp(-2k)) for k in [0, 4 PDFSIM_VMF_MAX_SHARPNESS] (the similarity needs
// A(2k) and A(|k_a mu_a + k_b mu_b|)); outside that range k is clamped. A(0) = 1/2; A(k) ~ k.
PDFSIM_FUNC pdfsim_float pdfsim_vmf_a(pdfsim_float k)
{
    k = pdfsim_clamp_finite(k, 0.0f, 4.0f * PDFSIM_VMF_MAX_SHARPNESS);
    if (k < PDFSIM_VMF_SMALL_SHARPNESS) return 0.5f * (1.0f + k);  // series: 1/2 + k/2 + k^2/6
    return k / (-pdfsim_expm1(-2.0f * k));
}

// A(k) for a k already known to be finite and >= 0 (no clamp): the series
// 1/2 + k/2 + k^2/6 - k^4/90 + k^6/945 below k = 1/4 (truncation below 2e-9 relative), k / (1 -
// exp(-2k)) above (no cancellation there: 1 - exp(-1/2) = 0.39). One exp and no second
// polynomial, for the comparison's inner loop; within 3e-7 relative of A (tests/core).
PDFSIM_FUNC pdfsim_float pdfsim_vmf_a_trusted(pdfsim_float k)
{
    pdfsim_float k2 = k * k;
    pdfsim_float series = 0.5f + k * 0.5f + k2 * (1.0f / 6.0f + k2 * (-1.0f / 90.0f + k2 * (1.0f / 945.0f)));
    return k < 0.25f ? series : k / (1.0f - exp(-2.0f * k));
}

// log C(k) = log A(k) - k - log(2 pi): the log of the normalization, finite for every k.
PDFSIM_FUNC pdfsim_float pdfsim_vmf_log_normalization(pdfsim_float k)
{
    k = pdfsim_vmf_clamp_sharpness(k);
    return log(pdfsim_vmf_a(k)) - k - 1.83787706640935f;
}

// C(k) = k / (4 pi sinh k); underflows to 0 (correctly rounded towards it) past k ~ 100.
PDFSIM_FUNC pdfsim_float pdfsim_vmf_normalization(pdfsim_float k)
{
    k = pdfsim_vmf_clamp_sharpness(k);
    return pdfsim_vmf_a(k) * exp(-k) * PDFSIM_INV_TWO_PI;
}

// 1 - dot(a, b) for unit vectors, as |a - b|^2 / 2: exact near 0, where 1 - dot cancels.
PDFSIM_FUNC pdfsim_float pdfsim_one_minus_cos(pdfsim_float3 a, pdfsim_float3 b)
{
    pdfsim_float3 d = a - b;
    return 0.5f * dot(d, d);
}

// Density V(w) in 1/sr; w need not be unit (it is normalized; zero gives +z). Finite for
// every input: A(k) / (2 pi) * exp(-k (1 - dot(mu, w))).
PDFSIM_FUNC pdfsim_float pdfsim_vmf_eval(PdfsimVmf lobe, pdfsim_float3 w)
{
    pdfsim_float k = pdfsim_vmf_clamp_sharpness(lobe.sharpness);
    pdfsim_float3 mu = pdfsim_safe_normalize(lobe.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float3 d = pdfsim_safe_normalize(w, pdfsim_float3(0.0f, 0.0f, 1.0f));
    return pdfsim_vmf_a(k) * PDFSIM_INV_TWO_PI * exp(-k * pdfsim_one_minus_cos(mu, d));
}

// Banerjee et al. (2005) sharpness from the mean resultant length r = |E[w]|:
// k = (3 r - r^3) / (1 - r^2) = r (3 - r^2) / ((1 - r) (1 + r)). r is clamped into [0, 1];
// r -> 1 gives PDFSIM_VMF_MAX_SHARPNESS instead of a division by zero. Over-estimates the
// maximum-likelihood k (coth k - 1/k = r) by at most 4.94 % (near r = 0.80; 4.3 % at r = 0.7)
// and never under-estimates it (tests/vmf).
PDFSIM_FUNC pdfsim_float pdfsim_vmf_sharpness_from_mean_length(pdfsim_float r)
{
    r = pdfsim_clamp_finite(r, 0.0f, 1.0f);
    pdfsim_float one_minus_r = 1.0f - r;
    pdfsim_float num = r * (3.0f - r * r);
    pdfsim_float den = one_minus_r * (1.0f + r);
    if (!(den * PDFSIM_VMF_MAX_SHARPNESS > num)) return PDFSIM_VMF_MAX_SHARPNESS;
    return num / den;
}

// The lobe fitted to a mean direction v = E[w] (|v| <= 1; larger lengths are clamped to 1).
// v = 0 (or non-finite) gives the uniform lobe.
PDFSIM_FUNC PdfsimVmf pdfsim_vmf_from_mean_direction(pdfsim_float3 v)
{
    pdfsim_float r = pdfsim_safe_length(v);
    return pdfsim_vmf_make(v, pdfsim_vmf_sharpness_from_mean_length(r));
}

// Mean cosine of a lobe, E[dot(mu, w)] = coth k - 1/k (the exact ML relation's left side), in
// [0, 1). Below k = 1 the two terms cancel, so the Laurent series of coth is used there,
// k/3 - k^3/45 + 2k^5/945 - k^7/4725 + 2k^9/93555 - 1382k^11/638512875 + 4k^13/18243225
// (truncation < 6e-7 relative at k = 1); above, coth k = (1 + e^-2k) / (1 - e^-2k).
PDFSIM_FUNC pdfsim_float pdfsim_vmf_mean_cosine(pdfsim_float k)
{
    k = pdfsim_vmf_clamp_sharpness(k);
    if (k < 1.0f)
    {
        pdfsim_float k2 = k * k;
        pdfsim_float p = 4.0f / 18243225.0f;
        p = p * k2 - 1382.0f / 638512875.0f;
        p = p * k2 + 2.0f / 93555.0f;
        p = p * k2 - 1.0f / 4725.0f;
        p = p * k2 + 2.0f / 945.0f;
        p = p * k2 - 1.0f / 45.0f;
        p = p * k2 + 1.0f / 3.0f;
        return k * p;
    }
    pdfsim_float e = exp(-2.0f * k);
    return (1.0f + e) / (-pdfsim_expm1(-2.0f * k)) - 1.0f / k;
}

// What the product integral and the similarity of two lobes share: the clamped sharpnesses,
// kd = |ka mu_a + kb mu_b| (the sharpness of the product lobe, formed as a vector length so
// opposite axes stay accurate) and the exponent kd - ka - kb <= 0, formed without cancellation as
// -2 ka kb (1 - cos) / (kd + ka + kb) with 1 - cos = |mu_a - mu_b|^2 / 2 (exact near identity).
struct PdfsimVmfPair
{
    pdfsim_float ka;        // clamped sharpness of a
    pdfsim_float kb;        // clamped sharpness of b
    pdfsim_float kd;        // |ka mu_a + kb mu_b|
    pdfsim_float exponent;  // kd - ka - kb, in [-2 max(ka, kb), 0]
};

PDFSIM_FUNC PdfsimVmfPair pdfsim_vmf_pair(PdfsimVmf a, PdfsimVmf b)
{
    PdfsimVmfPair q;
    q.ka = pdfsim_vmf_clamp_sharpness(a.sharpness);
    q.kb = pdfsim_vmf_clamp_sharpness(b.sharpness);
    pdfsim_float3 ma = pdfsim_safe_normalize(a.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float3 mb = pdfsim_safe_normalize(b.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    q.kd = length(ma * q.ka + mb * q.kb);
    pdfsim_float sum = q.kd + q.ka + q.kb;
    q.exponent = sum > 0.0f ? -2.0f * q.ka * q.kb * pdfsim_one_minus_cos(ma, mb) / sum : 0.0f;
    return q;
}

// Product integral I = integral of V_a V_b over the sphere, in 1/sr:
// I = A(ka) A(kb) / (2 pi A(kd)) * exp(kd - ka - kb) [closed form: Tsai and Shih 2006], with the
// terms of pdfsim_vmf_pair, so it never overflows.
PDFSIM_FUNC pdfsim_float pdfsim_vmf_product_integral(PdfsimVmf a, PdfsimVmf b)
{
    PdfsimVmfPair q = pdfsim_vmf_pair(a, b);
    return pdfsim_vmf_a(q.ka) * pdfsim_vmf_a(q.kb) / (PDFSIM_TWO_PI * pdfsim_vmf_a(q.kd)) * exp(q.exponent);
}

// Normalized similarity S = I_ab / sqrt(I_aa I_bb) = sqrt(A(2ka) A(2kb)) / A(kd) * exp(kd - ka - kb)
// in [0, 1]; S = 1 only for identical lobes (and for any two uniform lobes). Exact form.
PDFSIM_FUNC pdfsim_float pdfsim_vmf_similarity(PdfsimVmf a, PdfsimVmf b)
{
    PdfsimVmfPair q = pdfsim_vmf_pair(a, b);
    pdfsim_float ka = q.ka;
    pdfsim_float kb = q.kb;
    pdfsim_float kd = q.kd;
    pdfsim_float expo = q.exponent;
    // Identical lobes (and any two uniform ones) give exactly 1: the rounding of kd and of the
    // square roots would otherwise leave 1 - 6e-8, which S^beta turns into 1 - 2e-6.
    if (expo == 0.0f && ka == kb) return 1.0f;
    pdfsim_float akd = pdfsim_vmf_a(kd);
    pdfsim_float s = sqrt((pdfsim_vmf_a(2.0f * ka) / akd) * (pdfsim_vmf_a(2.0f * kb) / akd)) * exp(expo);
    return pdfsim_clamp_finite(s, 0.0f, 1.0f);
}

// Large-sharpness (spherical-Gaussian) approximation of S [Iwasaki et al. 2012]:
// S ~ (2 sqrt(ka kb) / (ka + kb)) exp(ka kb / (ka + kb) (cos - 1)). Its relative error falls
// as about 1 / (4 min(ka, kb)) where the lobes overlap (S >= 1/e): 5.5 % at ka = kb = 5 and
// 0.95 rad, under 1 % everywhere only from k ~ 27 (tests/vmf); poor for broad lobes (ka = kb = 1
// at 2 rad: 0.493 against 0.665). Two uniform lobes give 1; uniform against sharp gives 0.
PDFSIM_FUNC pdfsim_float pdfsim_vmf_similarity_large_sharpness(PdfsimVmf a, PdfsimVmf b)
{
    pdfsim_float ka = pdfsim_vmf_clamp_sharpness(a.sharpness);
    pdfsim_float kb = pdfsim_vmf_clamp_sharpness(b.sharpness);
    pdfsim_float sum = ka + kb;
    if (!(sum > 0.0f)) return 1.0f;
    pdfsim_float3 ma = pdfsim_safe_normalize(a.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float3 mb = pdfsim_safe_normalize(b.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float omc = pdfsim_one_minus_cos(ma, mb);
    if (omc == 0.0f && ka == kb) return 1.0f;  // identical lobes: exactly 1 (see pdfsim_vmf_similarity)
    pdfsim_float s = 2.0f * sqrt(ka) * sqrt(kb) / sum * exp(-(ka / sum) * kb * omc);
    return pdfsim_clamp_finite(s, 0.0f, 1.0f);
}

// Smoothing by convolution with a vMF of sharpness alpha: k' = alpha k / (alpha + k), the
// large-k form of the exact convolution (which multiplies mean cosines). It widens every
// lobe, so a light direction that shifts a little between pixels still matches [talk].
// alpha <= 0, NaN or +Inf turn smoothing off (k' = k).
PDFSIM_FUNC PdfsimVmf pdfsim_vmf_smooth(PdfsimVmf lobe, pdfsim_float alpha)
{
    PdfsimVmf l = pdfsim_vmf_make(lobe.axis, lobe.sharpness);
    if (pdfsim_is_finite(alpha) && alpha > 0.0f)
        l.sharpness = l.sharpness / (1.0f + l.sharpness / alpha);  // = alpha k / (alpha + k), no overflow
    return l;
}

// Similarity to acceptance weight: S^beta (soft, hard_mode false) or 1/0 by
// S^beta > threshold (hard). S is clamped to [0, 1]; beta <= 0 or NaN means no sharpening
// (exponent 1). Result in [0, 1].
PDFSIM_FUNC pdfsim_float pdfsim_vmf_acceptance(pdfsim_float s, pdfsim_float beta, pdfsim_bool hard_mode, pdfsim_float threshold)
{
    s = pdfsim_clamp_finite(s, 0.0f, 1.0f);
    pdfsim_float b = (pdfsim_is_finite(beta) && beta > 0.0f) ? beta : 1.0f;
    pdfsim_float x = s > 0.0f ? b * log(s) : PDFSIM_MIN_LOG_ACCEPTANCE;
    // Below e^-80 the weight is 0: a denormal result would be flushed on GPUs and kept in C++.
    pdfsim_float w = x > PDFSIM_MIN_LOG_ACCEPTANCE ? pdfsim_clamp_finite(exp(x), 0.0f, 1.0f) : 0.0f;
    if (hard_mode) return w > pdfsim_finite_or(threshold, 0.5f) ? 1.0f : 0.0f;
    return w;
}

// Samples a direction from the lobe with two uniform numbers in [0, 1) (inversion of the
// cosine CDF, stable form cos = 1 + log1p(-(1 - u) (1 - exp(-2k))) / k). The pdf is
// pdfsim_vmf_eval(lobe, w).
PDFSIM_FUNC pdfsim_float3 pdfsim_vmf_sample(PdfsimVmf lobe, pdfsim_float2 u)
{
    pdfsim_float k = pdfsim_vmf_clamp_sharpness(lobe.sharpness);
    pdfsim_float3 mu = pdfsim_safe_normalize(lobe.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float u0 = pdfsim_clamp_finite(u.x, 0.0f, 1.0f);
    pdfsim_float u1 = pdfsim_clamp_finite(u.y, 0.0f, 1.0f);
    // t = 1 - cos(theta) in [0, 2], formed directly so sharp lobes keep their precision.
    pdfsim_float t;
    if (k < PDFSIM_VMF_SMALL_SHARPNESS)
        t = 2.0f * (1.0f - u0);
    else
        t = -pdfsim_log1p(-(1.0f - u0) * (-pdfsim_expm1(-2.0f * k))) / k;
    t = pdfsim_clamp_finite(t, 0.0f, 2.0f);
    // s = 1 + cos(theta) = 2 - t, formed directly where t is near 2 (broad lobes, u0 near 0).
    pdfsim_float s = 2.0f - t;
    if (k < PDFSIM_VMF_SMALL_SHARPNESS)
        s = 2.0f * u0;
    else if (k < 40.0f)
        s = pdfsim_clamp_finite(pdfsim_log1p(u0 * pdfsim_expm1(2.0f * k)) / k, 0.0f, 2.0f);
    pdfsim_float sin_theta = pdfsim_safe_sqrt(t * s);
    pdfsim_float cos_theta = t <= 1.0f ? 1.0f - t : s - 1.0f;
    pdfsim_float phi = PDFSIM_TWO_PI * u1;
    pdfsim_float3 tx;
    pdfsim_float3 ty;
    pdfsim_orthonormal_basis(mu, tx, ty);
    pdfsim_float3 w = tx * (sin_theta * cos(phi)) + ty * (sin_theta * sin(phi)) + mu * cos_theta;
    return pdfsim_safe_normalize(w, mu);
}

#endif  // PDFSIM_VMF_H
