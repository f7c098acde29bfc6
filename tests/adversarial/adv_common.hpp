// tests/adversarial/adv_common.hpp - shared machinery of the adversarial (fuzz-style) tests:
// a fixed-seed generator, adversarial float / vector / uint generators, range predicates and a
// failure collector that keeps the first few failing inputs as hex bit patterns.
//
// Every test case runs adv::count(1000000) inputs per function by default. The environment
// variable PDFSIM_ADV_SCALE (a positive factor, default 1) scales the counts, e.g.
// PDFSIM_ADV_SCALE=0.1 for slow sanitizer builds; the default run always does >= 10^6.
#ifndef PDFSIM_TESTS_ADV_COMMON_HPP
#define PDFSIM_TESTS_ADV_COMMON_HPP

#include <pdfsim/pdfsim.hpp>

#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace adv {

using pdfsim::pdfsim_float2;
using pdfsim::pdfsim_float3;

// ---------------------------------------------------------------------------------------
// Bits
// ---------------------------------------------------------------------------------------
inline std::uint32_t fbits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}
inline float bitsf(std::uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

// ---------------------------------------------------------------------------------------
// Generator: xoshiro256** seeded through splitmix64 (fixed seeds only).
// ---------------------------------------------------------------------------------------
struct Rng
{
    std::uint64_t s[4];
    explicit Rng(std::uint64_t seed)
    {
        for (int i = 0; i < 4; ++i)
        {
            seed += 0x9e3779b97f4a7c15ull;
            std::uint64_t z = seed;
            z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
            z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
            s[i] = z ^ (z >> 31);
        }
    }
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
    std::uint64_t next()
    {
        const std::uint64_t result = rotl(s[1] * 5, 7) * 9;
        const std::uint64_t t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = rotl(s[3], 45);
        return result;
    }
    std::uint32_t u32() { return std::uint32_t(next() >> 32); }
    // Uniform in [0, 1) with 53 bits.
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
    // Uniform integer in [0, n), n > 0.
    std::uint32_t below(std::uint32_t n) { return std::uint32_t((std::uint64_t(u32()) * n) >> 32); }
    bool coin(double p = 0.5) { return uniform() < p; }
};

// ---------------------------------------------------------------------------------------
// Iteration counts
// ---------------------------------------------------------------------------------------
inline double scale()
{
    static const double s = [] {
        const char* e = std::getenv("PDFSIM_ADV_SCALE");
        if (!e || !*e) return 1.0;
        double v = std::atof(e);
        return (v > 0.0 && v < 1e6) ? v : 1.0;
    }();
    return s;
}
inline std::uint64_t count(std::uint64_t base)
{
    double n = double(base) * scale();
    return n < 1000.0 ? 1000u : std::uint64_t(n);
}

// ---------------------------------------------------------------------------------------
// Edge values
// ---------------------------------------------------------------------------------------
inline const std::vector<std::uint32_t>& edge_float_bits()
{
    static const std::vector<std::uint32_t> v = [] {
        std::vector<std::uint32_t> b = {
            0x7fc00000u, 0xffc00000u,  // quiet NaN +-
            0x7f800001u, 0xff800001u,  // signalling NaN, smallest payload
            0x7fa00000u, 0x7fbfffffu,  // signalling NaN, other payloads
            0x7fffffffu, 0xffffffffu,  // quiet NaN, all payload bits
            0x7fc0deadu,                // quiet NaN with a payload
            0x7f800000u, 0xff800000u,  // +-Inf
            0x00000000u, 0x80000000u,  // +-0
            0x00000001u, 0x80000001u,  // +-1e-45 (smallest denormal)
            0x000116c2u, 0x800116c2u,  // +-1e-40 (denormal)
            0x007fffffu, 0x807fffffu,  // largest denormal
            0x00800000u, 0x80800000u,  // +-FLT_MIN
            0x7f7fffffu, 0xff7fffffu,  // +-FLT_MAX
            0x7149f2cau, 0xf149f2cau,  // +-1e30
            0x0da24260u, 0x8da24260u,  // +-1e-30
            0x3f800000u, 0xbf800000u,  // +-1
            0x3f800001u, 0xbf800001u,  // +-(1 + ulp)
            0x3f7fffffu, 0xbf7fffffu,  // +-(1 - ulp)
            0x3f000000u, 0xbf000000u,  // +-0.5
            0x40000000u, 0xc0000000u,  // +-2
            0x49742400u,               // 1e6 (PDFSIM_VMF_MAX_SHARPNESS)
            0x49742401u,               // 1e6 + ulp
            0x4a742400u,               // 4e6
            0x461c4000u,               // 1e4
            0x38d1b717u,               // 1e-4 (PDFSIM_VMF_SMALL_SHARPNESS)
            0x38d1b716u,               // 1e-4 - ulp
            0x3c23d70au,               // 0.01
            0x477fe000u,               // 65504
            0x477ff000u, 0x477fefffu,  // 65520 (half overflow) and just below
            0x38800000u, 0x387fffffu,  // 2^-14 (smallest normal half) and below
            0x33800000u, 0x33000000u,  // 2^-24, 2^-25 (half denormal limits)
            0x33000001u,               // just above 2^-25
            0x4f6e6b28u,               // 4e9 (PDFSIM_LOBE_MAX_WEIGHT)
            0x4f800000u,               // 2^32
            0x30000000u,               // 2^-31 (PDFSIM_LOBE_MIN_WEIGHT)
            0x41f60000u,               // 30.75
            0x41fe0000u,               // 31.75
            0x42800000u,               // 64
            0x41a00000u,               // 20
            0x42c80000u,               // 100
            0x447a0000u,               // 1000
            0x45800000u,               // 4096
            0x3f3504f3u,               // sqrt(0.5)
            0x3f7ffffeu,               // 1 - 2 ulp
            0x3e800000u,               // 0.25
            0x4b800000u,               // 2^24
            0x4b7fffffu,               // 2^24 - 1
            0x42b17218u,               // 88.72 (expf overflow edge)
            0xc2ae0000u,               // -87
            0xc2b40000u,               // -90
        };
        return b;
    }();
    return v;
}

inline const std::vector<std::uint32_t>& edge_uints()
{
    static const std::vector<std::uint32_t> v = {
        0u, 1u, 2u, 3u, 4u, 5u, 6u, 7u, 8u, 15u, 16u, 17u, 20u, 24u, 31u, 32u, 33u, 63u, 64u, 65u,
        127u, 128u, 255u, 0xffffu, 0x10000u, 0x7fffffffu, 0x80000000u, 0x80000001u, 0xfffffffeu, 0xffffffffu,
    };
    return v;
}

// ---------------------------------------------------------------------------------------
// Float generators
// ---------------------------------------------------------------------------------------
inline float edge_float(Rng& r)
{
    const auto& e = edge_float_bits();
    return bitsf(e[r.below(std::uint32_t(e.size()))]);
}
// Uniform over all 2^32 bit patterns.
inline float bits_float(Rng& r) { return bitsf(r.u32()); }
// 2^x for the fuzzers: exact exponent, mantissa 1 + frac(x) (piecewise-linear in log2, so
// the magnitudes are log-uniform to within a factor 1.09); exp2 outside the normal range.
inline float fast_exp2(double x)
{
    double e = std::floor(x);
    if (e >= -126.0 && e <= 127.0)
    {
        std::uint32_t mant = std::uint32_t((x - e) * 8388608.0);
        if (mant > 0x7fffffu) mant = 0x7fffffu;
        return bitsf((std::uint32_t(int(e) + 127) << 23) | mant);
    }
    return float(std::exp2(x));
}
// Positive, log-uniform magnitude over [2^-150, 2^128] (so some denormals, some 0, some +Inf).
inline float log_pos_float(Rng& r) { return fast_exp2(-150.0 + 278.0 * r.uniform()); }
// Positive, log-uniform over a narrower range [2^lo, 2^hi].
inline float log_range(Rng& r, double lo, double hi) { return fast_exp2(lo + (hi - lo) * r.uniform()); }
inline float log_float(Rng& r)
{
    float m = log_pos_float(r);
    return r.coin() ? -m : m;
}
// The mix used for "any float": 25 % edge values, 35 % uniform bits, 40 % log-uniform magnitudes.
inline float any_float(Rng& r)
{
    std::uint32_t c = r.below(20);
    if (c < 5) return edge_float(r);
    if (c < 12) return bits_float(r);
    return log_float(r);
}
// Mostly "reasonable" non-negative values with garbage mixed in (for values that must often be
// plausible so the interesting code paths run).
inline float plausible_or_any(Rng& r, float lo, float hi)
{
    if (r.coin(0.5)) return float(lo + (hi - lo) * r.uniform());
    return any_float(r);
}
inline std::uint32_t any_uint(Rng& r)
{
    if (r.coin(0.4))
    {
        const auto& e = edge_uints();
        return e[r.below(std::uint32_t(e.size()))];
    }
    if (r.coin(0.3)) return r.below(8);
    return r.u32();
}

// ---------------------------------------------------------------------------------------
// Vector generators
// ---------------------------------------------------------------------------------------
inline pdfsim_float3 gaussian_dir(Rng& r)
{
    for (;;)
    {
        double x = 2.0 * r.uniform() - 1.0, y = 2.0 * r.uniform() - 1.0, z = 2.0 * r.uniform() - 1.0;
        double l2 = x * x + y * y + z * z;
        if (l2 > 1e-6 && l2 <= 1.0)
        {
            double l = std::sqrt(l2);
            return pdfsim_float3(float(x / l), float(y / l), float(z / l));
        }
    }
}
// A unit vector (as unit as float allows): random directions, exact axes, |v| = 1 exactly,
// directions close to the axes and close to the octahedral folds.
inline pdfsim_float3 unit_vec3(Rng& r)
{
    switch (r.below(10))
    {
    case 0:
    {
        static const pdfsim_float3 axes[] = {
            {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
            {0.6f, 0.8f, 0}, {0, -0.6f, 0.8f}, {0.8f, 0, -0.6f}, {-0.0f, -0.0f, -1.0f},
            {-0.0f, 0.0f, 1.0f}, {0.0f, -1.0f, -0.0f}};
        return axes[r.below(12)];
    }
    case 1:
    {
        // Close to an axis: one component 1 - tiny.
        float t = log_range(r, -40, -1);
        pdfsim_float3 v(r.coin() ? t : -t, float(1e-3 * (2.0 * r.uniform() - 1.0)) * t, r.coin() ? 1.0f : -1.0f);
        double l = std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z);
        pdfsim_float3 u(float(v.x / l), float(v.y / l), float(v.z / l));
        switch (r.below(3))
        {
        case 0: return u;
        case 1: return pdfsim_float3(u.z, u.x, u.y);
        default: return pdfsim_float3(u.y, u.z, u.x);
        }
    }
    case 2:
    {
        // On the octahedral fold (z ~ 0) or an octant edge (x ~ 0).
        pdfsim_float3 g = gaussian_dir(r);
        g.z = r.coin() ? 0.0f : (r.coin() ? -0.0f : g.z * 1e-6f);
        double l = std::sqrt(double(g.x) * g.x + double(g.y) * g.y + double(g.z) * g.z);
        return pdfsim_float3(float(g.x / l), float(g.y / l), float(g.z / l));
    }
    default: return gaussian_dir(r);
    }
}
// Any 3-vector: unit, slightly longer than 1, zero, -0, tiny, huge, NaN/Inf components, and
// components drawn independently from any_float.
inline pdfsim_float3 any_vec3(Rng& r)
{
    switch (r.below(16))
    {
    case 0: return unit_vec3(r);
    case 1: return unit_vec3(r) * (1.0f + float(r.below(64) + 1) * 1.1920929e-7f);  // |v| slightly > 1
    case 2: return r.coin() ? pdfsim_float3(0.0f) : pdfsim_float3(-0.0f, 0.0f, -0.0f);
    case 3: return unit_vec3(r) * log_pos_float(r);  // any magnitude, incl. denormal, 0, Inf
    case 4: return unit_vec3(r) * log_range(r, -149, -100);  // tiny
    case 5: return unit_vec3(r) * log_range(r, 100, 128);    // huge (some components overflow)
    case 6:
    {
        pdfsim_float3 v = unit_vec3(r);
        v[int(r.below(3))] = edge_float(r);
        return v;
    }
    case 7: return pdfsim_float3(bits_float(r), bits_float(r), bits_float(r));
    case 8: return pdfsim_float3(log_float(r), log_float(r), log_float(r));
    case 9: return pdfsim_float3(edge_float(r), edge_float(r), edge_float(r));
    case 10: return pdfsim_float3(3.40282347e38f, 3.40282347e38f, r.coin() ? 3.40282347e38f : -3.40282347e38f);
    default: return pdfsim_float3(any_float(r), any_float(r), any_float(r));
    }
}
inline pdfsim_float2 any_vec2(Rng& r)
{
    if (r.coin(0.3)) return pdfsim_float2(float(r.uniform()), float(r.uniform()));
    return pdfsim_float2(any_float(r), any_float(r));
}

// ---------------------------------------------------------------------------------------
// Structs with garbage
// ---------------------------------------------------------------------------------------
inline pdfsim::PdfsimParams garbage_params(Rng& r)
{
    pdfsim::PdfsimParams p;
    // Sized from the struct, so fields appended to PdfsimParams are filled too.
    std::uint32_t w[sizeof(pdfsim::PdfsimParams) / 4];
    static_assert(sizeof(w) == sizeof(p), "params size");
    for (auto& x : w) x = r.u32();
    std::memcpy(&p, w, sizeof(p));
    return p;
}
// Defaults with a random subset of fields replaced by adversarial values (enum fields by uint
// extremes), or every field random bits.
inline pdfsim::PdfsimParams adversarial_params(Rng& r)
{
    if (r.coin(0.3)) return garbage_params(r);
    pdfsim::PdfsimParams p = pdfsim::pdfsim_params_default();
    p.viewport_width = 64 + r.below(64);
    p.viewport_height = 64 + r.below(64);
    p.frame_index = r.u32();
    auto f = [&](float& x) { if (r.coin(0.3)) x = any_float(r); };
    auto u = [&](std::uint32_t& x, std::uint32_t valid_n) {
        if (r.coin(0.5)) x = r.below(valid_n);
        else if (r.coin(0.3)) x = any_uint(r);
    };
    u(p.heuristic, 6);
    u(p.normalization, 3);
    u(p.acceptance, 2);
    u(p.hybrid_count, 2);
    f(p.normal_threshold);
    f(p.depth_threshold);
    f(p.roughness_threshold);
    f(p.albedo_threshold);
    f(p.lin_min_roughness);
    f(p.lin_min_distance);
    f(p.vmf_alpha);
    f(p.vmf_beta);
    f(p.hard_threshold);
    u(p.large_sharpness_approx, 2);
    f(p.hybrid_count_scale);
    f(p.estimator_cap);
    f(p.moving_light_lambda);
    f(p.history_cap);
    if (r.coin(0.5)) p.initial_candidates = r.below(70);
    else if (r.coin(0.3)) p.initial_candidates = any_uint(r);
    if (r.coin(0.5)) p.spatial_samples = r.below(20);
    else if (r.coin(0.3)) p.spatial_samples = any_uint(r);
    f(p.spatial_radius);
    u(p.visibility_reuse, 4);  // OFF, ON, DARK_HISTORY, DARK_HISTORY_ALL or garbage
    u(p.estimator_sample, 2);
    if (r.coin(0.1)) p.viewport_width = any_uint(r);
    if (r.coin(0.1)) p.viewport_height = any_uint(r);
    u(p.bias_correction, 2);  // OFF, RAY_TRACED (active with visibility reuse) or garbage
    if (r.coin(0.5)) p.temporal_search_radius = r.below(4);
    else if (r.coin(0.1)) p.temporal_search_radius = any_uint(r);
    f(p.temporal_normal_threshold);
    f(p.temporal_depth_threshold);
    f(p.visibility_change_factor);
    f(p.history_rise_ratio);
    return p;
}

inline pdfsim::PdfsimReservoir garbage_reservoir(Rng& r)
{
    pdfsim::PdfsimReservoir x;
    x.light_id = any_uint(r);
    x.light_uv = any_vec2(r);
    x.target = any_float(r);
    x.weight_sum = any_float(r);
    x.W = any_float(r);
    x.M = any_float(r);
    return x;
}
// A reservoir in the documented state (every field finite, W, M, target, weight_sum >= 0,
// M <= PDFSIM_RESERVOIR_MAX_M, uv in [0, 1]^2, W = 0 when empty), with extreme but valid
// magnitudes.
inline float valid_weight(Rng& r, float hi)
{
    switch (r.below(6))
    {
    case 0: return 0.0f;
    case 1: return hi;
    case 2: return float(r.uniform()) * hi;
    default:
    {
        float v = log_pos_float(r);
        return (std::isfinite(v) && v <= hi) ? v : hi;
    }
    }
}
inline pdfsim::PdfsimReservoir valid_reservoir(Rng& r)
{
    pdfsim::PdfsimReservoir x;
    x.light_id = any_uint(r);
    x.light_uv = pdfsim_float2(r.coin(0.1) ? 1.0f : float(r.uniform()), r.coin(0.1) ? 0.0f : float(r.uniform()));
    x.target = valid_weight(r, FLT_MAX);
    x.weight_sum = valid_weight(r, FLT_MAX);
    x.W = valid_weight(r, FLT_MAX);
    x.M = valid_weight(r, pdfsim::PDFSIM_RESERVOIR_MAX_M);
    if (x.light_id == pdfsim::PDFSIM_INVALID_LIGHT) x.W = 0.0f;  // an empty reservoir has W = 0
    return x;
}
inline pdfsim::PdfsimLobeState garbage_lobe(Rng& r)
{
    pdfsim::PdfsimLobeState s;
    s.mean = any_vec3(r);
    s.weight = any_float(r);
    s.count = any_float(r);
    if (r.coin(0.3))
    {
        // A plausible state.
        s.mean = unit_vec3(r) * float(r.uniform());
        s.weight = log_range(r, -31, 31);
        s.count = float(r.uniform() * 31.75);
    }
    return s;
}
inline pdfsim::PdfsimVmf any_vmf(Rng& r)
{
    pdfsim::PdfsimVmf l;
    l.axis = any_vec3(r);
    switch (r.below(4))
    {
    case 0: l.sharpness = any_float(r); break;
    case 1: l.sharpness = log_range(r, -20, 20); break;
    case 2: l.sharpness = r.coin() ? 0.0f : (r.coin() ? 1e30f : 1e6f); break;
    default: l.sharpness = float(r.uniform() * 100.0); break;
    }
    return l;
}
inline pdfsim::PdfsimSurfaceInfo any_surface_info(Rng& r)
{
    pdfsim::PdfsimSurfaceInfo s;
    if (r.coin(0.5))
    {
        s.normal = unit_vec3(r);
        s.linear_depth = log_range(r, -3, 6);
        s.roughness = float(r.uniform());
        s.albedo_luminance = float(r.uniform());
        if (r.coin(0.2)) s.normal = any_vec3(r);
        if (r.coin(0.2)) s.linear_depth = any_float(r);
        if (r.coin(0.2)) s.roughness = any_float(r);
        if (r.coin(0.2)) s.albedo_luminance = any_float(r);
        return s;
    }
    s.normal = any_vec3(r);
    s.linear_depth = any_float(r);
    s.roughness = any_float(r);
    s.albedo_luminance = any_float(r);
    return s;
}

// ---------------------------------------------------------------------------------------
// Predicates
// ---------------------------------------------------------------------------------------
inline bool fin(float x) { return std::isfinite(x); }
inline bool in01(float x) { return fin(x) && x >= 0.0f && x <= 1.0f; }
inline bool in_range(float x, float lo, float hi) { return fin(x) && x >= lo && x <= hi; }
inline bool nonneg(float x) { return fin(x) && x >= 0.0f; }
inline double len3(pdfsim_float3 v) { return std::sqrt(double(v.x) * v.x + double(v.y) * v.y + double(v.z) * v.z); }
inline bool fin3(pdfsim_float3 v) { return fin(v.x) && fin(v.y) && fin(v.z); }
inline bool is_unit(pdfsim_float3 v, double tol = 1e-5) { return fin3(v) && std::fabs(len3(v) - 1.0) <= tol; }
inline bool same_bits(float a, float b) { return fbits(a) == fbits(b); }
inline bool same_bits3(pdfsim_float3 a, pdfsim_float3 b) { return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z); }
inline bool is_zero3(pdfsim_float3 v) { return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f; }

// ---------------------------------------------------------------------------------------
// Formatting of inputs (hex bit patterns, so every failure is an exact repro)
// ---------------------------------------------------------------------------------------
inline std::string fmt(const char* f, ...)
{
    char buf[1024];
    va_list ap;
    va_start(ap, f);
    std::vsnprintf(buf, sizeof(buf), f, ap);
    va_end(ap);
    return buf;
}
inline std::string hx(float f) { return fmt("0x%08x(%.9g)", fbits(f), double(f)); }
inline std::string hx(pdfsim_float2 v) { return "(" + hx(v.x) + "," + hx(v.y) + ")"; }
inline std::string hx(pdfsim_float3 v) { return "(" + hx(v.x) + "," + hx(v.y) + "," + hx(v.z) + ")"; }
inline std::string hx(std::uint32_t u) { return fmt("0x%08x", u); }
inline std::string hx(const pdfsim::PdfsimVmf& l) { return "{axis=" + hx(l.axis) + " k=" + hx(l.sharpness) + "}"; }
inline std::string hx(const pdfsim::PdfsimReservoir& x)
{
    return "{id=" + hx(x.light_id) + " uv=" + hx(x.light_uv) + " target=" + hx(x.target) + " wsum=" + hx(x.weight_sum) +
           " W=" + hx(x.W) + " M=" + hx(x.M) + "}";
}
inline std::string hx(const pdfsim::PdfsimLobeState& s)
{
    return "{mean=" + hx(s.mean) + " weight=" + hx(s.weight) + " count=" + hx(s.count) + "}";
}
inline std::string hx(const pdfsim::PdfsimSurfaceInfo& s)
{
    return "{n=" + hx(s.normal) + " depth=" + hx(s.linear_depth) + " rough=" + hx(s.roughness) + " albedo=" +
           hx(s.albedo_luminance) + "}";
}
inline std::string hx(const pdfsim::PdfsimParams& p)
{
    // Sized from the struct, so fields appended to PdfsimParams are filled too.
    std::uint32_t w[sizeof(pdfsim::PdfsimParams) / 4];
    std::memcpy(w, &p, sizeof(w));
    std::string s = "params{";
    for (int i = 0; i < int(sizeof(w) / 4); ++i) s += fmt(i ? ",%08x" : "%08x", w[i]);
    return s + "}";
}

// ---------------------------------------------------------------------------------------
// Failure collection: cheap in the hot loop, reported once per function with the first inputs.
// ---------------------------------------------------------------------------------------
struct Failures
{
    std::string name;
    std::uint64_t inputs = 0;
    std::uint64_t failed = 0;
    std::vector<std::string> first;
    explicit Failures(std::string n) : name(std::move(n)) {}
    std::uint64_t last_failed_input = ~std::uint64_t(0);
    // Only the first few failures are described (formatting them is the slow part).
    bool wants_detail() const { return first.size() < 6; }
    void add(const std::string& what)
    {
        if (first.size() < 6) first.push_back(what);
        add_count_only();
    }
    // `failed` counts inputs (several failed checks on one input count once).
    void add_count_only()
    {
        if (last_failed_input != inputs) ++failed;
        last_failed_input = inputs;
    }
    // Prints the count and asserts (non-fatally) that nothing failed.
    void report()
    {
        std::printf("[adversarial] %-48s %10llu inputs, %llu failures\n", name.c_str(), (unsigned long long)inputs,
                    (unsigned long long)failed);
        std::string msg = name + ": " + std::to_string(failed) + " of " + std::to_string(inputs) + " inputs failed";
        for (const auto& f : first) msg += "\n  " + f;
        INFO(msg);
        CHECK(failed == 0u);
    }
};

}  // namespace adv

// Records a failure when `cond` is false; `msg` (a std::string expression describing the
// inputs) is only evaluated then.
#define ADV_EXPECT(F, cond, msg)                                            \
    do                                                                      \
    {                                                                       \
        if (!(cond))                                                        \
        {                                                                   \
            if ((F).wants_detail())                                         \
                (F).add(std::string(#cond) + " | " + std::string(msg));     \
            else                                                            \
                (F).add_count_only();                                       \
        }                                                                   \
    } while (0)

#endif  // PDFSIM_TESTS_ADV_COMMON_HPP
