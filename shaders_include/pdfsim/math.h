// pdfsim/math.h - constants and safe scalar/vector math shared by every other file.
//
// Why this file exists: GPU compilers may treat NaN comparisons loosely and min/max of NaN
// is undefined in GLSL, so every "is this finite?" test here works on the bit pattern, which
// is exact in all three languages. expm1/log1p do not exist in GLSL or HLSL; the versions
// here are polynomials near zero, so all languages compute the same values.
#ifndef PDFSIM_MATH_H
#define PDFSIM_MATH_H
#include "platform.h"

PDFSIM_CONST pdfsim_float PDFSIM_PI = 3.14159265358979f;
PDFSIM_CONST pdfsim_float PDFSIM_TWO_PI = 6.28318530717959f;
PDFSIM_CONST pdfsim_float PDFSIM_INV_TWO_PI = 0.159154943091895f;
PDFSIM_CONST pdfsim_float PDFSIM_INV_FOUR_PI = 0.0795774715459477f;
// Largest finite float32.
PDFSIM_CONST pdfsim_float PDFSIM_FLT_MAX = 3.40282347e38f;
// Smallest normal float32 (2^-126). GPUs may flush smaller (denormal) results to zero while C++
// keeps them, so weights that decide whether a neighbour counts are cut below it.
PDFSIM_CONST pdfsim_float PDFSIM_FLT_MIN_NORMAL = 1.17549435e-38f;
// Acceptance weights exp(x) with x <= this (e^-80 = 1.8e-35, well above the denormal range and
// above the error of GPU exp there) are 0, for the same reason.
PDFSIM_CONST pdfsim_float PDFSIM_MIN_LOG_ACCEPTANCE = -80.0f;

// True when x is neither NaN nor +-Inf (bit test: exact on every compiler). Works on CPU or GPU.
PDFSIM_FUNC pdfsim_bool pdfsim_is_finite(pdfsim_float x)
{
    return (pdfsim_asuint(x) & 0x7f800000u) != 0x7f800000u;
}

// x if it is finite, otherwise `fallback`.
PDFSIM_FUNC pdfsim_float pdfsim_finite_or(pdfsim_float x, pdfsim_float fallback)
{
    return pdfsim_is_finite(x) ? x : fallback;
}

// True when all three components are finite.
PDFSIM_FUNC pdfsim_bool pdfsim_is_finite3(pdfsim_float3 v)
{
    return pdfsim_is_finite(v.x) && pdfsim_is_finite(v.y) && pdfsim_is_finite(v.z);
}

// Clamps x into [lo, hi]; +Inf maps to hi, -Inf and NaN map to lo (GLSL's clamp of NaN is
// undefined, so the finite test comes first).
PDFSIM_FUNC pdfsim_float pdfsim_clamp_finite(pdfsim_float x, pdfsim_float lo, pdfsim_float hi)
{
    if (!pdfsim_is_finite(x)) return (pdfsim_asuint(x) == 0x7f800000u) ? hi : lo;
    return x < lo ? lo : (x > hi ? hi : x);
}

// A non-negative finite weight: NaN, -Inf, negative values and zero give 0; +Inf gives
// PDFSIM_FLT_MAX. Used for every resampling weight, target value and confidence.
PDFSIM_FUNC pdfsim_float pdfsim_sanitize_weight(pdfsim_float w)
{
    pdfsim_uint bits = pdfsim_asuint(w);
    if ((bits & 0x7f800000u) == 0x7f800000u)  // Inf or NaN
        return (bits == 0x7f800000u) ? PDFSIM_FLT_MAX : 0.0f;
    return w > 0.0f ? w : 0.0f;
}

// v scaled by a power of two so that its largest component lies in about [2^-60, 2^64]:
// denormal and tiny vectors are scaled up by 2^64 (exact), so 1 / max component never
// overflows. `scale` receives the factor that undoes it (1 or 2^-64). Internal helper of the two
// functions below.
PDFSIM_FUNC pdfsim_float3 pdfsim_prescale(pdfsim_float3 v, PDFSIM_OUT(pdfsim_float) scale)
{
    pdfsim_float m = max(max(abs(v.x), abs(v.y)), abs(v.z));
    scale = 1.0f;
    if (m < 8.6736174e-19f)  // 2^-60
    {
        scale = 5.4210109e-20f;        // 2^-64
        return v * 1.8446744e19f;      // 2^64
    }
    return v;
}

// Unit vector along v, or `fallback` (assumed unit) when v is zero or not finite. Tiny and
// denormal vectors are scaled by a power of two first, and the vector is divided by its largest
// component before dot(v, v), so nothing under- or overflows (1e-40 and 1e38 work alike). GPUs
// that flush denormals to zero treat a denormal vector as zero (the fallback).
PDFSIM_FUNC pdfsim_float3 pdfsim_safe_normalize(pdfsim_float3 v, pdfsim_float3 fallback)
{
    if (!pdfsim_is_finite3(v)) return fallback;
    pdfsim_float unused;
    pdfsim_float3 u = pdfsim_prescale(v, unused);
    pdfsim_float m = max(max(abs(u.x), abs(u.y)), abs(u.z));
    if (!(m > 0.0f)) return fallback;
    pdfsim_float3 s = u * (1.0f / m);
    return s * pdfsim_rsqrt(dot(s, s));
}

// Length of v: finite for every input (non-finite v gives 0; a length beyond FLT_MAX, possible
// for components near FLT_MAX, gives PDFSIM_FLT_MAX); denormal vectors keep their length.
PDFSIM_FUNC pdfsim_float pdfsim_safe_length(pdfsim_float3 v)
{
    if (!pdfsim_is_finite3(v)) return 0.0f;
    pdfsim_float scale;
    pdfsim_float3 u = pdfsim_prescale(v, scale);
    pdfsim_float m = max(max(abs(u.x), abs(u.y)), abs(u.z));
    if (!(m > 0.0f)) return 0.0f;
    pdfsim_float3 s = u * (1.0f / m);
    pdfsim_float len = m * sqrt(dot(s, s));  // may round past FLT_MAX: Inf, clamped below
    if (!pdfsim_is_finite(len)) return PDFSIM_FLT_MAX;
    return len * scale;
}

// sqrt(max(x, 0)); NaN gives 0.
PDFSIM_FUNC pdfsim_float pdfsim_safe_sqrt(pdfsim_float x)
{
    return x > 0.0f ? sqrt(x) : 0.0f;
}

// exp(x) - 1 without cancellation near 0 (relative error below 1.3e-7 for every x >= -87, tests/vmf).
// |x| < 0.5 uses the Taylor series to x^9 (truncation below 3e-10 relative); larger |x| uses
// exp(x) - 1, which has no cancellation there. Works on CPU or GPU.
PDFSIM_FUNC pdfsim_float pdfsim_expm1(pdfsim_float x)
{
    if (abs(x) < 0.5f)
    {
        // Horner form of x + x^2/2! + ... + x^9/9!
        pdfsim_float p = 1.0f / 362880.0f;
        p = p * x + 1.0f / 40320.0f;
        p = p * x + 1.0f / 5040.0f;
        p = p * x + 1.0f / 720.0f;
        p = p * x + 1.0f / 120.0f;
        p = p * x + 1.0f / 24.0f;
        p = p * x + 1.0f / 6.0f;
        p = p * x + 0.5f;
        p = p * x + 1.0f;
        return p * x;
    }
    return exp(x) - 1.0f;
}

// log(1 + x) without cancellation near 0, for x > -1 (x <= -1 gives -PDFSIM_FLT_MAX).
// |x| < 0.5 uses log(1+x) = 2 atanh(z), z = x / (2 + x), |z| <= 1/3, series to z^15
// (truncation below 1e-8 relative; the rounding of z makes the total error up to about 4 ulp,
// 2.3e-7 relative, tests/vmf).
PDFSIM_FUNC pdfsim_float pdfsim_log1p(pdfsim_float x)
{
    if (!(x > -1.0f)) return -PDFSIM_FLT_MAX;
    if (abs(x) < 0.5f)
    {
        pdfsim_float z = x / (2.0f + x);
        pdfsim_float z2 = z * z;
        pdfsim_float p = 1.0f / 15.0f;
        p = p * z2 + 1.0f / 13.0f;
        p = p * z2 + 1.0f / 11.0f;
        p = p * z2 + 1.0f / 9.0f;
        p = p * z2 + 1.0f / 7.0f;
        p = p * z2 + 1.0f / 5.0f;
        p = p * z2 + 1.0f / 3.0f;
        p = p * z2 + 1.0f;
        return 2.0f * z * p;
    }
    return log(1.0f + x);
}

// Rec. 709 / sRGB-primaries relative luminance of a linear RGB colour (ITU-R BT.709).
// Non-finite or negative components count as 0, so the result is finite and >= 0.
PDFSIM_FUNC pdfsim_float pdfsim_luminance(pdfsim_float3 rgb)
{
    return 0.2126f * pdfsim_sanitize_weight(rgb.x) + 0.7152f * pdfsim_sanitize_weight(rgb.y) +
           0.0722f * pdfsim_sanitize_weight(rgb.z);
}

// Orthonormal basis (t, b) around unit n (Duff et al. 2017, "Building an Orthonormal Basis,
// Revisited"): branch-free apart from the sign, no singularity.
PDFSIM_FUNC void pdfsim_orthonormal_basis(pdfsim_float3 n, PDFSIM_OUT(pdfsim_float3) t, PDFSIM_OUT(pdfsim_float3) b)
{
    pdfsim_float s = n.z >= 0.0f ? 1.0f : -1.0f;
    pdfsim_float a = -1.0f / (s + n.z);
    pdfsim_float c = n.x * n.y * a;
    t = pdfsim_float3(1.0f + s * n.x * n.x * a, s * c, -s * n.x);
    b = pdfsim_float3(c, s + n.y * n.y * a, -n.y);
}

#endif  // PDFSIM_MATH_H
