// The temporal merge (pdfsim_temporal_merge) with visibility reuse and the bias correction, and
// with HDR targets (1e6), on the 1D toy (tests/statistics/toy_model.hpp).
//
// Scene: as in temporal_unbiased.cpp, but every target is scaled by kScale (1e6 in the HDR test,
// 1 otherwise) and each surface has an occluded interval of x: the current surface [0.55, 0.75), the
// previous surface [0.8, 0.9) (an occluder moved between the frames; both overlap the history's
// support [0.6, 1], so history samples can be occluded here and current samples there). The current reservoir is RIS
// for p^_c, the history RIS for p^_h at the previous surface; with visibility reuse each gets W = 0
// when its sample is occluded at its own surface (what initial sampling and the stages' output do).
// The current reservoir goes through pdfsim_reservoir_pack / _unpack, as a GPU stores it between
// the initial and the temporal pass (its stored target is a half clamped at 65504).
// The conservative visibility the bridge answers is exact for (current surface, current frame) and
// (previous surface, previous frame); the two mixed combinations answer "visible" (decoys: a stage
// that traced from the wrong surface or frame would see the bias). Integrand f_c V_c, integral I_V
// (closed form). RIS weights do not depend on the scale, so the estimate f_c(y) W / kScale keeps
// the closed form.
// Hypotheses (N = kTrials, sigma = sqrt(s^2 / N)):
//  - RAY_TRACED, PAIRWISE / PAIRWISE_SOFT / INV_M (1/Z): |mean - I_V| <= 4 sigma with the final
//    shadow ray and without it; rays reported = rays traced, <= 2;
//  - OFF, PAIRWISE: mean differs from I_V by > 4 sigma (the test sees what the correction removes);
//  - HDR (kScale = 1e6, no visibility): PAIRWISE and PAIRWISE_SOFT unbiased within 4 sigma with the
//    packed current reservoir; and the merge of the packed reservoir equals the merge of the
//    unpacked one (same selection, W within 1e-6 relative), since the stage re-evaluates the target.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "stats_util.hpp"
#include "toy_model.hpp"

namespace temporal_bias_scene {
using namespace pdfsim;
struct PdfsimBridgeSurface
{
    int id;  // 0: current surface, 1: previous surface
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

const toy::LinearTarget kCurrent = toy::centre_target();
const toy::LinearTarget kHistory{0.6f, 1.0f, 0.5f, 2.0f};
float g_scale = 1.0f;
bool g_occluders = true;
long long g_rays = 0;

bool visible_at(int surface, float x)
{
    if (!g_occluders) return true;
    if (surface == 0) return !(x >= 0.55f && x < 0.75f);
    return !(x >= 0.8f && x < 0.9f);
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2, pdfsim_bool previous_frame, PdfsimBridgeSurface& surface)
{
    surface.id = previous_frame ? 1 : 0;
    return true;
}
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface) { return toy::flat_surface_info(); }
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3 u, pdfsim_uint& light_id, pdfsim_float2& light_uv,
                                       pdfsim_float& source_pdf)
{
    return toy::uniform_candidate(u, light_id, light_uv, source_pdf);
}
// The decoy combinations (current surface with the previous pose, previous surface with the
// current pose) return other targets, as in temporal_unbiased.cpp.
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv, pdfsim_bool previous_frame)
{
    if (light_id != 0u) return 0.0f;
    const float x = light_uv.x;
    if (surface.id == 0) return g_scale * (previous_frame ? 3.0f - 2.0f * x : kCurrent(x));
    return g_scale * (previous_frame ? kHistory(x) : 0.2f + 1.5f * x);
}
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2 light_uv, pdfsim_bool)
{
    return glm::vec3(light_uv.x - 0.5f, 0.0f, 1.0f);
}
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint, pdfsim_float2 light_uv)
{
    return visible_at(surface.id, light_uv.x);
}
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint, pdfsim_float2 light_uv, pdfsim_bool previous_frame)
{
    ++g_rays;
    if ((surface.id == 1) != previous_frame) return true;  // decoy: never what the stage should ask
    return visible_at(surface.id, light_uv.x);
}
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2, PdfsimReservoir& reservoir)
{
    reservoir = pdfsim_reservoir_empty();
    return false;
}
pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2, PdfsimLobeState& lobe)
{
    lobe = pdfsim_lobe_state_reset();
    return false;
}
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return glm::vec3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return false;
}

// RIS for a scaled target; W = 0 when the sample is occluded at `surface` (visibility reuse).
PdfsimReservoir ris(const toy::LinearTarget& t, int m, int surface, std::mt19937& g)
{
    PdfsimReservoir r = pdfsim_reservoir_empty();
    for (int i = 0; i < m; ++i)
    {
        float x = stats::uniform01(g);
        float v = g_scale * t(x);
        pdfsim_reservoir_stream(r, 0u, glm::vec2(x, 0.0f), v, v, 1.0f, stats::uniform01(g));
    }
    pdfsim_reservoir_finalize(r, r.M);
    if (g_occluders && r.light_id == 0u && !visible_at(surface, r.light_uv.x)) r.W = 0.0f;
    return r;
}

PdfsimTemporalHistory history_of(PdfsimReservoir r)
{
    PdfsimTemporalHistory h;
    h.found = true;
    h.pixel = glm::ivec2(5, 7);
    h.surface = PdfsimBridgeSurface{1};
    h.reservoir = r;
    h.lobe = pdfsim_lobe_state_reset();
    h.surfaces_loaded = 1u;
    return h;
}

PdfsimTemporalInput input_of()
{
    PdfsimTemporalInput in;
    in.history_valid = true;
    in.estimator_dir = glm::vec3(0.0f, 0.0f, 1.0f);
    in.estimator_weight = 1.0f;
    return in;
}

}  // namespace temporal_bias_scene

namespace {
constexpr long long kTrials = 200000;
const char* norm_name(std::uint32_t m)
{
    return m == pdfsim::PDFSIM_NORMALIZATION_INV_M ? "INV_M (1/Z)  " : (m == pdfsim::PDFSIM_NORMALIZATION_PAIRWISE ? "PAIRWISE     " : "PAIRWISE_SOFT");
}
}  // namespace

TEST_CASE("statistics: with visibility reuse, bias correction RAY_TRACED makes pdfsim_temporal_merge unbiased", "[statistics][bias]")
{
    using namespace temporal_bias_scene;
    g_scale = 1.0f;
    g_occluders = true;
    // f_c V_c: f_c over [0, 1] without [0.55, 0.75).
    const double kIV = toy::centre_integral(0.0, 0.55) + toy::centre_integral(0.75, 1.0);
    struct Case
    {
        std::uint32_t normalization, correction;
        bool expect_unbiased;
    };
    const Case cases[] = {
        {PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_BIAS_CORRECTION_RAY_TRACED, true},
        {PDFSIM_NORMALIZATION_PAIRWISE_SOFT, PDFSIM_BIAS_CORRECTION_RAY_TRACED, true},
        {PDFSIM_NORMALIZATION_INV_M, PDFSIM_BIAS_CORRECTION_RAY_TRACED, true},
        {PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_BIAS_CORRECTION_OFF, false},
    };
    std::uint32_t seed = 8000u;
    for (const Case& c : cases)
    {
        PdfsimParams p = pdfsim_params_default();
        p.normalization = c.normalization;
        p.bias_correction = c.correction;
        p.visibility_reuse = 1u;
        std::mt19937 rng(seed++);
        stats::Accumulator est, est_no_final_ray;
        long long bad_rays = 0, rays = 0;
        for (long long t = 0; t < kTrials; ++t)
        {
            p.frame_index = static_cast<std::uint32_t>(t);
            PdfsimReservoir h = ris(kHistory, 4, 1, rng);
            h.M = 6.0f;
            PdfsimReservoir cur = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(ris(kCurrent, 2, 0, rng)));
            g_rays = 0;
            PdfsimTemporalResult res = pdfsim_temporal_merge(cur, PdfsimBridgeSurface{0}, history_of(h), input_of(), glm::uvec2(5u, 7u), p);
            const double e = toy::centre_estimate(res.reservoir);
            est.add(res.reservoir.light_id == 0u && visible_at(0, res.reservoir.light_uv.x) ? e : 0.0);
            est_no_final_ray.add(e);
            rays += res.shadow_rays;
            if (static_cast<long long>(res.shadow_rays) != g_rays || res.shadow_rays > 2u ||
                (c.correction == PDFSIM_BIAS_CORRECTION_OFF && res.shadow_rays != 0u))
                ++bad_rays;
        }
        const double bias = est.mean - kIV;
        std::printf("[statistics] temporal, visibility reuse, %s %s: mean %.5f, I_V %.5f, bias %+.5f (%+.2f %%) +- %.5f (z %+.2f); "
                    "without final ray z %+.2f; %.2f rays per pixel\n",
                    norm_name(c.normalization), c.correction ? "ray traced" : "off       ", est.mean, kIV, bias, 100.0 * bias / kIV,
                    est.sigma(), bias / est.sigma(), (est_no_final_ray.mean - kIV) / est_no_final_ray.sigma(),
                    static_cast<double>(rays) / kTrials);
        INFO(norm_name(c.normalization) << (c.correction ? " ray traced" : " off"));
        CHECK(bad_rays == 0);
        if (c.expect_unbiased)
        {
            CHECK(std::abs(bias) <= 4.0 * est.sigma());
            CHECK(std::abs(est_no_final_ray.mean - kIV) <= 4.0 * est_no_final_ray.sigma());
            CHECK(rays > 0);
        }
        else
        {
            CHECK(std::abs(bias) > 4.0 * est.sigma());
        }
    }
}

TEST_CASE("statistics: pdfsim_temporal_merge with HDR targets (1e6) and a packed current reservoir is unbiased", "[statistics][bias]")
{
    using namespace temporal_bias_scene;
    g_scale = 1.0e6f;
    g_occluders = false;
    const double kI = toy::centre_integral(0.0, 1.0);
    std::uint32_t seed = 8100u;
    for (std::uint32_t mode : {PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
    {
        PdfsimParams p = pdfsim_params_default();
        p.normalization = mode;
        std::mt19937 rng(seed++);
        stats::Accumulator est;
        long long differs = 0;
        for (long long t = 0; t < kTrials; ++t)
        {
            p.frame_index = static_cast<std::uint32_t>(t);
            PdfsimReservoir h = ris(kHistory, 4, 1, rng);
            h.M = 6.0f;
            PdfsimReservoir cur = ris(kCurrent, 2, 0, rng);
            // On the packed grid (unorm16 light_uv), so packing keeps the sample itself.
            cur.light_uv.x = std::round(cur.light_uv.x * 65535.0f) / 65535.0f;
            PdfsimReservoir packed = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(cur));
            PdfsimTemporalResult a = pdfsim_temporal_merge(packed, PdfsimBridgeSurface{0}, history_of(h), input_of(), glm::uvec2(5u, 7u), p);
            PdfsimTemporalResult b = pdfsim_temporal_merge(cur, PdfsimBridgeSurface{0}, history_of(h), input_of(), glm::uvec2(5u, 7u), p);
            if (a.reservoir.light_uv.x != b.reservoir.light_uv.x ||
                std::abs(a.reservoir.W - b.reservoir.W) > 1e-6f * std::max(b.reservoir.W, 1e-30f))
                ++differs;
            est.add(toy::centre_estimate(a.reservoir));
        }
        const double bias = est.mean - kI;
        std::printf("[statistics] temporal, targets x 1e6, packed current reservoir, %s: mean %.5f, I %.5f, bias %+.5f +- %.5f (z %+.2f); "
                    "%lld of %lld merges differ from the unpacked reservoir's\n",
                    norm_name(mode), est.mean, kI, bias, est.sigma(), bias / est.sigma(), differs, kTrials);
        INFO(norm_name(mode));
        CHECK(differs == 0);
        CHECK(std::abs(bias) <= 4.0 * est.sigma());
    }
    g_scale = 1.0f;
    g_occluders = true;
}
