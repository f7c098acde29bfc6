// pdfsim/packing.h - bit-exact packing shared by the host and every shader language.
//
// glslang's HLSL front end cannot use 16-bit types and GLSL's packHalf2x16 leaves rounding
// to the implementation, so the 16-bit float conversion here is written with integer
// operations: the same bits on the CPU, on lavapipe and on any GPU.
#ifndef PDFSIM_PACKING_H
#define PDFSIM_PACKING_H
#include "math.h"

// float32 -> IEEE 754 binary16 bits (low 16 bits of the result), round to nearest even.
// Overflow gives +-Inf (0x7c00 with the sign), NaN gives the quiet NaN 0x7e00 with its sign,
// tiny values become half denormals or +-0.
PDFSIM_FUNC pdfsim_uint pdfsim_f32_to_f16(pdfsim_float f)
{
    pdfsim_uint x = pdfsim_asuint(f);
    pdfsim_uint sign = (x >> 16) & 0x8000u;
    pdfsim_uint a = x & 0x7fffffffu;
    if (a > 0x7f800000u) return sign | 0x7e00u;             // NaN
    if (a >= 0x477ff000u) return sign | 0x7c00u;            // rounds to >= 65520: Inf
    if (a >= 0x38800000u)                                   // normal half (>= 2^-14)
    {
        pdfsim_uint r = a - 0x38000000u;                    // rebias exponent 127 -> 15
        pdfsim_uint h = (r >> 13);
        pdfsim_uint rest = r & 0x1fffu;
        h += (rest > 0x1000u || (rest == 0x1000u && (h & 1u) != 0u)) ? 1u : 0u;
        return sign | h;
    }
    if (a < 0x33000000u) return sign;                       // below half of the smallest denormal
    // Denormal half: value = m * 2^-24 with m = round(a_value * 2^24).
    pdfsim_uint e = a >> 23;                                // 102..112
    pdfsim_uint mant = (a & 0x7fffffu) | 0x800000u;
    pdfsim_uint shift = 126u - e;                           // 14..24
    pdfsim_uint h = mant >> shift;
    pdfsim_uint rest = mant & ((1u << shift) - 1u);
    pdfsim_uint halfway = 1u << (shift - 1u);
    h += (rest > halfway || (rest == halfway && (h & 1u) != 0u)) ? 1u : 0u;
    return sign | h;
}

// IEEE binary16 bits (low 16 bits of h) -> float32, exact (every half is a float).
PDFSIM_FUNC pdfsim_float pdfsim_f16_to_f32(pdfsim_uint h)
{
    pdfsim_uint sign = (h & 0x8000u) << 16;
    pdfsim_uint e = (h >> 10) & 0x1fu;
    pdfsim_uint m = h & 0x3ffu;
    if (e == 31u) return pdfsim_asfloat(sign | 0x7f800000u | (m << 13));
    if (e != 0u) return pdfsim_asfloat(sign | ((e + 112u) << 23) | (m << 13));
    // Denormal half: m * 2^-24, a normal float32 (computed exactly in float arithmetic).
    pdfsim_float v = pdfsim_float(m) * 5.9604644775390625e-8f;
    return sign != 0u ? -v : v;
}

// Two floats into one uint as halves: a in the low 16 bits, b in the high 16 bits.
PDFSIM_FUNC pdfsim_uint pdfsim_pack_half2(pdfsim_float a, pdfsim_float b)
{
    return pdfsim_f32_to_f16(a) | (pdfsim_f32_to_f16(b) << 16);
}
PDFSIM_FUNC pdfsim_float2 pdfsim_unpack_half2(pdfsim_uint p)
{
    return pdfsim_float2(pdfsim_f16_to_f32(p & 0xffffu), pdfsim_f16_to_f32(p >> 16));
}

// x in [0, 1] -> round(x * (2^bits - 1)), bits in 1..24; NaN gives 0. The result is clamped,
// because x * (2^24 - 1) + 0.5 rounds up to 2^24 in float32.
PDFSIM_FUNC pdfsim_uint pdfsim_pack_unorm(pdfsim_float x, pdfsim_uint bits)
{
    pdfsim_uint qmax = (1u << bits) - 1u;
    pdfsim_float scale = pdfsim_float(qmax);
    return min(pdfsim_uint(floor(pdfsim_clamp_finite(x, 0.0f, 1.0f) * scale + 0.5f)), qmax);
}
PDFSIM_FUNC pdfsim_float pdfsim_unpack_unorm(pdfsim_uint q, pdfsim_uint bits)
{
    return pdfsim_float(q) / pdfsim_float((1u << bits) - 1u);
}

// Octahedral map (Cigolle et al. 2014, "A Survey of Efficient Representations for Independent
// Unit Vectors"): unit vector -> point in [-1, 1]^2. Non-unit or zero input is normalized
// first (zero and non-finite give +z).
PDFSIM_FUNC pdfsim_float2 pdfsim_oct_encode(pdfsim_float3 v)
{
    pdfsim_float3 n = pdfsim_safe_normalize(v, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float l1 = abs(n.x) + abs(n.y) + abs(n.z);
    pdfsim_float px = n.x / l1;
    pdfsim_float py = n.y / l1;
    if (n.z < 0.0f)
    {
        pdfsim_float ox = (1.0f - abs(py)) * (px >= 0.0f ? 1.0f : -1.0f);
        pdfsim_float oy = (1.0f - abs(px)) * (py >= 0.0f ? 1.0f : -1.0f);
        px = ox;
        py = oy;
    }
    return pdfsim_float2(px, py);
}

// Inverse of pdfsim_oct_encode; any input is clamped to [-1, 1]^2; the result is unit length.
// |x| + |y| + |z| = 1 after the fold, so the length lies in [1/sqrt(3), 1]: a plain rsqrt
// normalization cannot meet a zero, denormal or overflowing vector (no safe_normalize needed).
PDFSIM_FUNC pdfsim_float3 pdfsim_oct_decode(pdfsim_float2 e)
{
    pdfsim_float x = pdfsim_clamp_finite(e.x, -1.0f, 1.0f);
    pdfsim_float y = pdfsim_clamp_finite(e.y, -1.0f, 1.0f);
    pdfsim_float z = 1.0f - abs(x) - abs(y);
    if (z < 0.0f)
    {
        pdfsim_float ox = (1.0f - abs(y)) * (x >= 0.0f ? 1.0f : -1.0f);
        pdfsim_float oy = (1.0f - abs(x)) * (y >= 0.0f ? 1.0f : -1.0f);
        x = ox;
        y = oy;
    }
    pdfsim_float3 v = pdfsim_float3(x, y, z);
    return v * pdfsim_rsqrt(dot(v, v));
}

// Unit vector -> 2 x `bits` bits (bits in 2..16): x in the low bits, y above it. Each
// coordinate e in [-1, 1] maps to q = (e + 1) h with h = 2^(bits-1) - 1, so q = h is exactly 0
// and the coordinate axes survive the round trip exactly (the top code 2^bits - 1 is unused).
// Of the four grid points around the exact coordinates, the one whose decoded direction is
// closest to v is kept ("precise" octahedral encoding, Cigolle et al. 2014), which cuts the
// worst angular error by about a third against plain rounding (tests/core).
PDFSIM_FUNC pdfsim_uint pdfsim_pack_oct(pdfsim_float3 v, pdfsim_uint bits)
{
    pdfsim_float3 n = pdfsim_safe_normalize(v, pdfsim_float3(0.0f, 0.0f, 1.0f));
    pdfsim_float2 e = pdfsim_oct_encode(n);
    pdfsim_float h = pdfsim_float((1u << (bits - 1u)) - 1u);
    pdfsim_float sx = pdfsim_clamp_finite(e.x + 1.0f, 0.0f, 2.0f) * h;
    pdfsim_float sy = pdfsim_clamp_finite(e.y + 1.0f, 0.0f, 2.0f) * h;
    pdfsim_float fx = floor(sx);
    pdfsim_float fy = floor(sy);
    // The first candidate is the plain rounding of the coordinates, so the result is never worse.
    pdfsim_uint rx = (sx - fx) >= 0.5f ? 1u : 0u;
    pdfsim_uint ry = (sy - fy) >= 0.5f ? 1u : 0u;
    pdfsim_uint best = 0u;
    pdfsim_float best_err = 8.0f;
    for (pdfsim_uint i = 0u; i < 4u; ++i)
    {
        pdfsim_float qx = min(fx + pdfsim_float((i & 1u) ^ rx), 2.0f * h);
        pdfsim_float qy = min(fy + pdfsim_float((i >> 1u) ^ ry), 2.0f * h);
        pdfsim_float3 d = pdfsim_oct_decode(pdfsim_float2(qx / h - 1.0f, qy / h - 1.0f));
        pdfsim_float3 diff = d - n;
        pdfsim_float err = dot(diff, diff);
        // A candidate replaces the best only when it is clearly closer (by 1/32 of the squared
        // error): symmetric inputs tie exactly between candidates, and the rounding of err (about
        // 1 % relative at 16 bits) would otherwise let C++ and each GPU compiler pick differently.
        if (err < best_err * 0.96875f)
        {
            best_err = err;
            best = pdfsim_uint(qx) | (pdfsim_uint(qy) << bits);
        }
    }
    return best;
}

// Inverse of pdfsim_pack_oct; every bit pattern decodes to a unit vector.
PDFSIM_FUNC pdfsim_float3 pdfsim_unpack_oct(pdfsim_uint p, pdfsim_uint bits)
{
    pdfsim_uint mask = (1u << bits) - 1u;
    pdfsim_float h = pdfsim_float((1u << (bits - 1u)) - 1u);
    pdfsim_float ex = pdfsim_float(p & mask) / h - 1.0f;
    pdfsim_float ey = pdfsim_float((p >> bits) & mask) / h - 1.0f;
    return pdfsim_oct_decode(pdfsim_float2(ex, ey));
}

#endif  // PDFSIM_PACKING_H
