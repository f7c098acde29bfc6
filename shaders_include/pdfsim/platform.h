// pdfsim/platform.h - the portability layer: one text, three languages.
//
// Every portable pdfsim file is written in the subset described in docs/portability.md and
// compiles as GLSL (glslang, vulkan1.2), HLSL (glslang -D, vulkan1.1) and C++17 with GLM.
// This file is the only place that knows which language it is in. The entry points define
// exactly one of PDFSIM_LANG_GLSL, PDFSIM_LANG_HLSL or PDFSIM_LANG_CPP before including it:
//   shaders_include/pdfsim/pdfsim.glsl, shaders_include/pdfsim/pdfsim.hlsli,
//   include/pdfsim/pdfsim.hpp (which includes the portable files inside namespace pdfsim).
//
// What it maps:
//   types        pdfsim_float, pdfsim_float2..4, pdfsim_int, pdfsim_int2, pdfsim_uint,
//                pdfsim_uint2..4, pdfsim_bool
//   qualifiers   PDFSIM_IN(T), PDFSIM_OUT(T), PDFSIM_INOUT(T) for parameters
//   linkage      PDFSIM_FUNC in front of every function (C++: inline), PDFSIM_CONST for
//                file-scope constants
//   intrinsics   pdfsim_lerp, pdfsim_saturate, pdfsim_fract, pdfsim_rsqrt, pdfsim_asuint,
//                pdfsim_asfloat, pdfsim_atan2
// Intrinsics with the same name and meaning in all three languages (dot, cross, normalize,
// length, sqrt, exp, log, abs, min, max, clamp, floor, ceil, sin, cos, acos, pow) are used
// directly; in C++ they resolve to GLM and <cmath>.
#ifndef PDFSIM_PLATFORM_H
#define PDFSIM_PLATFORM_H

// (glslang's preprocessor has no ?: in #if, hence the plain defined() chains.)
#if !defined(PDFSIM_LANG_GLSL) && !defined(PDFSIM_LANG_HLSL) && !defined(PDFSIM_LANG_CPP)
#error "pdfsim: include pdfsim/pdfsim.glsl, pdfsim/pdfsim.hlsli or pdfsim/pdfsim.hpp, not the portable files directly"
#endif
#if (defined(PDFSIM_LANG_GLSL) && (defined(PDFSIM_LANG_HLSL) || defined(PDFSIM_LANG_CPP))) || (defined(PDFSIM_LANG_HLSL) && defined(PDFSIM_LANG_CPP))
#error "pdfsim: exactly one of PDFSIM_LANG_GLSL, PDFSIM_LANG_HLSL, PDFSIM_LANG_CPP may be defined"
#endif

#if defined(PDFSIM_LANG_GLSL)
#define pdfsim_float float
#define pdfsim_float2 vec2
#define pdfsim_float3 vec3
#define pdfsim_float4 vec4
#define pdfsim_int int
#define pdfsim_int2 ivec2
#define pdfsim_uint uint
#define pdfsim_uint2 uvec2
#define pdfsim_uint3 uvec3
#define pdfsim_uint4 uvec4
#define pdfsim_bool bool
#define PDFSIM_IN(T) in T
#define PDFSIM_OUT(T) out T
#define PDFSIM_INOUT(T) inout T
#define PDFSIM_FUNC
#define PDFSIM_CONST const
#define pdfsim_lerp(a, b, t) ((a) * (1.0f - (t)) + (b) * (t))
#define pdfsim_saturate(x) clamp((x), 0.0f, 1.0f)
#define pdfsim_fract(x) fract(x)
#define pdfsim_rsqrt(x) inversesqrt(x)
#define pdfsim_asuint(x) floatBitsToUint(x)
#define pdfsim_asfloat(x) uintBitsToFloat(x)
#define pdfsim_atan2(y, x) atan((y), (x))

#elif defined(PDFSIM_LANG_HLSL)
#define pdfsim_float float
#define pdfsim_float2 float2
#define pdfsim_float3 float3
#define pdfsim_float4 float4
#define pdfsim_int int
#define pdfsim_int2 int2
#define pdfsim_uint uint
#define pdfsim_uint2 uint2
#define pdfsim_uint3 uint3
#define pdfsim_uint4 uint4
#define pdfsim_bool bool
#define PDFSIM_IN(T) in T
#define PDFSIM_OUT(T) out T
#define PDFSIM_INOUT(T) inout T
#define PDFSIM_FUNC
#define PDFSIM_CONST static const
#define pdfsim_lerp(a, b, t) ((a) * (1.0f - (t)) + (b) * (t))
#define pdfsim_saturate(x) saturate(x)
#define pdfsim_fract(x) frac(x)
#define pdfsim_rsqrt(x) rsqrt(x)
#define pdfsim_asuint(x) asuint(x)
#define pdfsim_asfloat(x) asfloat(x)
#define pdfsim_atan2(y, x) atan2((y), (x))

#else  // PDFSIM_LANG_CPP: included by include/pdfsim/pdfsim.hpp inside namespace pdfsim.
// Types are aliases inside namespace pdfsim, so nothing leaks into the global namespace but
// the PDFSIM_ macros.
using pdfsim_float = float;
using pdfsim_float2 = glm::vec2;
using pdfsim_float3 = glm::vec3;
using pdfsim_float4 = glm::vec4;
using pdfsim_int = std::int32_t;
using pdfsim_int2 = glm::ivec2;
using pdfsim_uint = std::uint32_t;
using pdfsim_uint2 = glm::uvec2;
using pdfsim_uint3 = glm::uvec3;
using pdfsim_uint4 = glm::uvec4;
using pdfsim_bool = bool;
#define PDFSIM_IN(T) T
#define PDFSIM_OUT(T) T&
#define PDFSIM_INOUT(T) T&
#define PDFSIM_FUNC inline
#define PDFSIM_CONST static constexpr
using glm::dot;
using glm::cross;
using glm::normalize;
using glm::length;
using glm::clamp;
using glm::min;
using glm::max;
using glm::abs;
using glm::floor;
using std::sqrt;
using std::exp;
using std::log;
using std::sin;
using std::cos;
using std::acos;
using std::pow;
using std::ceil;
inline float pdfsim_lerp(float a, float b, float t) { return a * (1.0f - t) + b * t; }
inline glm::vec3 pdfsim_lerp(glm::vec3 a, glm::vec3 b, float t) { return a * (1.0f - t) + b * t; }
inline float pdfsim_saturate(float x) { return x < 0.0f ? 0.0f : (x > 1.0f ? 1.0f : x); }
inline float pdfsim_fract(float x) { return x - std::floor(x); }
inline float pdfsim_rsqrt(float x) { return 1.0f / std::sqrt(x); }
inline std::uint32_t pdfsim_asuint(float x) { std::uint32_t u; std::memcpy(&u, &x, 4); return u; }
inline float pdfsim_asfloat(std::uint32_t u) { float x; std::memcpy(&x, &u, 4); return x; }
inline float pdfsim_atan2(float y, float x) { return std::atan2(y, x); }
#endif

#endif  // PDFSIM_PLATFORM_H
