// Unbiasedness of pdfsim_initial_sampling (RIS over bridge-drawn candidates, visibility reuse)
// on the 1D toy (tests/statistics/toy_model.hpp), through the real stage with a C++ bridge.
//
// The bridge draws candidates from the non-uniform source p(x) = 0.5 + x (closed-form inverse
// CDF), the target is p^_c(x) = 1 + x, the integrand f_c = p^_c (1 + 2x^2), and the light is
// visible from the pixel only for x >= 0.3.
// Hypotheses (N = kTrials trials, frame_index = trial seeds the stage's own random stream):
//  - visibility_reuse = 0: E[f_c(y) W] = integral of f_c over [0, 1] = 8/3;
//  - visibility_reuse = 1: an occluded selection gets W = 0, so E[f_c(y) W] is the visible
//    part, the integral of f_c over [0.3, 1];
//  each for 1, 4 and 32 candidates. Statistic z = (mean - expected) / sigma with
//  sigma = sqrt(s^2 / N); threshold |z| <= 4. The reservoir leaves with M = 1 (documented).
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cstdio>

#include "stats_util.hpp"
#include "toy_model.hpp"

namespace initial_scene {
using namespace pdfsim;
struct PdfsimBridgeSurface
{
    int unused;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

constexpr float kVisibleFrom = 0.3f;
// Lower end of the target's support (0: the whole [0, 1]); the last test case raises it so that
// single-candidate RIS often finds nothing.
float g_support_lo = 0.0f;

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2, pdfsim_bool, PdfsimBridgeSurface& surface)
{
    surface.unused = 0;
    return true;
}

PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface) { return toy::flat_surface_info(); }

pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3 u, pdfsim_uint& light_id,
                                       pdfsim_float2& light_uv, pdfsim_float& source_pdf)
{
    float x = toy::source_sample(toy::Source::linear, u.x);
    light_id = 0u;
    light_uv = glm::vec2(x, u.y);
    source_pdf = toy::source_pdf(toy::Source::linear, x);
    return true;
}

pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface, pdfsim_uint light_id, pdfsim_float2 light_uv, pdfsim_bool)
{
    return light_id == 0u ? toy::centre_target(g_support_lo, 1.0f)(light_uv.x) : 0.0f;
}

pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2 light_uv, pdfsim_bool)
{
    return glm::vec3(light_uv.x - 0.5f, light_uv.y - 0.5f, 1.0f);
}

pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2 light_uv)
{
    return light_uv.x >= kVisibleFrom;
}

pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface s, pdfsim_uint id, pdfsim_float2 uv, pdfsim_bool)
{
    return pdfsim_bridge_visible(s, id, uv);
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

// No camera motion and no history through the bridge (the temporal stage is not run here).
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return glm::vec3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return false;
}

}  // namespace initial_scene

namespace {
constexpr long long kTrials = 200000;
}

TEST_CASE("statistics: pdfsim_initial_sampling is unbiased, with and without visibility reuse", "[statistics]")
{
    using namespace initial_scene;
    const std::uint32_t candidates[] = {1u, 4u, 32u};
    for (std::uint32_t reuse : {0u, 1u})
        for (std::uint32_t n : candidates)
        {
            PdfsimParams p = pdfsim_params_default();
            p.initial_candidates = n;
            p.visibility_reuse = reuse;
            const double expected = toy::centre_integral(reuse ? kVisibleFrom : 0.0, 1.0);
            PdfsimBridgeSurface s{0};
            stats::Accumulator acc;
            long long bad_m = 0;
            for (long long t = 0; t < kTrials; ++t)
            {
                p.frame_index = static_cast<std::uint32_t>(t);
                PdfsimInitialResult res = pdfsim_initial_sampling(s, glm::uvec2(3u, 9u), p);
                if (res.reservoir.M != 1.0f) ++bad_m;
                acc.add(toy::centre_estimate(res.reservoir));
            }
            const double z = (acc.mean - expected) / acc.sigma();
            std::printf("[statistics] initial sampling, %2u candidates, visibility reuse %u: mean %.5f, expected %.5f, "
                        "bias %+.2e +- %.2e (z %+.2f)\n",
                        n, reuse, acc.mean, expected, acc.mean - expected, acc.sigma(), z);
            INFO(n << " candidates, visibility reuse " << reuse);
            CHECK(bad_m == 0);
            CHECK(std::abs(z) <= 4.0);
        }
}

// An initial reservoir that found no usable candidate still stands for one RIS sample (M = 1):
// merging K such reservoirs of the same pixel with the 1/M combine must stay unbiased. With one
// candidate per reservoir and the target zero on [0, 0.6) (the uniform-ish source lands there 51 %
// of the time) about half the reservoirs are empty; if they counted as M = 0 the merged estimate
// would be biased up by about 2x. Hypothesis: E[f_c(y) W] = integral of f_c over [0.6, 1];
// z = (mean - expected) / sigma, |z| <= 4, N = 10^5 merges of K = 4.
TEST_CASE("statistics: empty initial reservoirs count as one sample in the 1/M merge", "[statistics]")
{
    using namespace initial_scene;
    g_support_lo = 0.6f;
    PdfsimParams p = pdfsim_params_default();
    p.initial_candidates = 1u;
    p.visibility_reuse = 0u;
    const double expected = toy::centre_integral(0.6, 1.0);
    PdfsimBridgeSurface s{0};
    stats::Accumulator acc;
    std::mt19937 g(20261213u);
    long long empties = 0, total = 0;
    for (long long t = 0; t < 100000; ++t)
    {
        PdfsimReservoir merged = pdfsim_reservoir_empty();
        for (std::uint32_t k = 0; k < 4u; ++k)
        {
            p.frame_index = static_cast<std::uint32_t>(t * 4 + k);
            PdfsimReservoir r = pdfsim_initial_sampling(s, glm::uvec2(5u, 7u), p).reservoir;
            empties += r.light_id == PDFSIM_INVALID_LIGHT || !(r.W > 0.0f);
            ++total;
            float t_here = r.light_id != PDFSIM_INVALID_LIGHT ? pdfsim_bridge_target(s, r.light_id, r.light_uv, false) : 0.0f;
            pdfsim_reservoir_combine(merged, r, t_here, r.M, r.M, stats::uniform01(g));
        }
        pdfsim_reservoir_finalize(merged, merged.M);
        acc.add(toy::centre_estimate(merged));
    }
    g_support_lo = 0.0f;
    const double z = (acc.mean - expected) / acc.sigma();
    std::printf("[statistics] 1/M merge of 4 single-candidate initial reservoirs (%.0f %% empty): mean %.5f, "
                "expected %.5f, z %+.2f\n",
                100.0 * double(empties) / double(total), acc.mean, expected, z);
    CHECK(empties > total / 4);  // the case this test is about actually occurs
    CHECK(std::abs(z) <= 4.0);
}
