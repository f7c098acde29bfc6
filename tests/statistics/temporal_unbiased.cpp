// Unbiasedness of pdfsim_temporal_merge's MIS (the merge of pdfsim_temporal_resampling) (pairwise modes) and its history M cap, on
// the 1D toy (tests/statistics/toy_model.hpp) run through the real stage with a C++ bridge.
//
// Scene: the current surface (pixel's surface this frame, current light pose) has the target
// p^_c(x) = 1 + x on [0, 1] (in a third case on [0, 0.8], so the history also holds samples
// where p^_c = 0) and the integrand f_c = p^_c (1 + 2x^2), integral I (8/3 on [0, 1]). The
// previous surface with the previous light pose has p^_h(x) = 0.5 + 2x on [0.6, 1] only (the
// light was partly hidden last frame), so the supports differ. The two other combinations
// (current surface with the previous pose, previous surface with the current pose) return
// decoy targets: the stage must not use them for the MIS weights, and if it did the weights
// would not sum to 1 and the pairwise check would see the bias.
// The current reservoir is RIS with m_c uniform candidates for p^_c; the history is RIS with 4
// uniform candidates for p^_h whose confidence is then set to a declared M_h (the confidence
// is only an MIS constant, so any value keeps the estimator unbiased). Both are drawn afresh
// every trial with a fixed-seed Mersenne twister; the stage's own random stream is seeded by
// frame_index = trial.
//
// Hypotheses, statistic and thresholds (N = kTrials, sigma = sqrt(s^2 / N)):
//  - PAIRWISE and PAIRWISE_SOFT (balance heuristic with confidences): H0 E[f_c(y) W] = I,
//    |mean - I| <= 4 sigma.
//  - History cap: every trial's merged M equals m_c + min(M_h, history_cap * max(m_c, 1))
//    exactly (the merged M is a sum of two small integers, exact in float).
//  - The cap also acts on the weights: under INV_M the expectation is
//    mu = (m_c I + M_h' I_h) / (m_c + M_h'), I_h = integral of f_c over [0.6, 1] (intersected
//    with supp p^_c), with the
//    capped M_h'. The mean must match mu within 4 sigma, and (for the capped case) differ from
//    the uncapped prediction by more than 4 sigma. The INV_M bias is printed.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cstdio>
#include <random>

#include "stats_util.hpp"
#include "toy_model.hpp"

namespace temporal_scene {
using namespace pdfsim;
struct PdfsimBridgeSurface
{
    int id;  // 0: current surface, 1: previous surface
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

toy::LinearTarget g_current = toy::centre_target();                    // (current surface, current pose)
const toy::LinearTarget kHistory{0.6f, 1.0f, 0.5f, 2.0f};             // (previous surface, previous pose)
const toy::LinearTarget kDecoyCurrentPrevPose{0.0f, 1.0f, 3.0f, -2.0f};  // (current surface, previous pose)
const toy::LinearTarget kDecoyPrevCurrentPose{0.0f, 1.0f, 0.2f, 1.5f};   // (previous surface, current pose)

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2, pdfsim_bool previous_frame, PdfsimBridgeSurface& surface)
{
    surface.id = previous_frame ? 1 : 0;
    return true;
}

PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface) { return toy::flat_surface_info(); }

pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3 u, pdfsim_uint& light_id,
                                       pdfsim_float2& light_uv, pdfsim_float& source_pdf)
{
    return toy::uniform_candidate(u, light_id, light_uv, source_pdf);
}

pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                  pdfsim_bool previous_frame)
{
    if (light_id != 0u) return 0.0f;
    const float x = light_uv.x;
    if (surface.id == 0) return previous_frame ? kDecoyCurrentPrevPose(x) : g_current(x);
    return previous_frame ? kHistory(x) : kDecoyPrevCurrentPose(x);
}

pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2 light_uv, pdfsim_bool)
{
    return glm::vec3(light_uv.x - 0.5f, 0.0f, 1.0f);  // static light: same in both poses
}

pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2) { return true; }
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2, pdfsim_bool) { return true; }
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

// The test hands the history to pdfsim_temporal_merge itself (the merge's MIS is what is tested;
// the reprojection has its own tests in tests/core and tests/end_to_end).
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return glm::vec3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return false;
}

}  // namespace temporal_scene

namespace {
constexpr long long kTrials = 200000;
}

TEST_CASE("statistics: pdfsim_temporal_merge MIS is unbiased across supports and caps the history M",
          "[statistics]")
{
    using namespace temporal_scene;
    struct Case
    {
        int m_c;
        float m_h;
        float lo, hi;  // support of p^_c
    };
    const Case cases[] = {
        {1, 200.0f, 0.0f, 1.0f},  // cap 20 x 1 applies
        {2, 10.0f, 0.0f, 1.0f},   // cap 20 x 2 does not
        {4, 400.0f, 0.0f, 0.8f},  // cap 20 x 4 applies; p^_c = 0 on part of supp p^_h
    };
    const std::uint32_t modes[] = {PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_NORMALIZATION_PAIRWISE_SOFT,
                                   PDFSIM_NORMALIZATION_INV_M};
    PdfsimBridgeSurface cur{0}, prev{1};
    std::uint32_t seed = 5000u;
    for (const Case& c : cases)
        for (std::uint32_t mode : modes)
        {
            g_current = toy::centre_target(c.lo, c.hi);
            const double kI = toy::centre_integral(c.lo, c.hi);
            const double kIh = toy::centre_integral(std::max(kHistory.lo, c.lo), std::min(kHistory.hi, c.hi));
            PdfsimParams p = pdfsim_params_default();
            p.normalization = mode;
            p.history_cap = 20.0f;
            // The 1/M prediction below is for the fixed cap alone: the history rise (1/M only) caps
            // by the samples' own contributions, which no closed form here predicts. (With it on,
            // measured: the 1/M bias falls from -0.94 to -0.63 in the first case.)
            p.history_rise_ratio = 0.0f;
            const double m_h_capped = std::min(static_cast<double>(c.m_h), 20.0 * std::max(c.m_c, 1));
            const float m_expected = static_cast<float>(c.m_c + m_h_capped);
            std::mt19937 rng(seed++);
            stats::Accumulator acc;
            long long bad_m = 0, disoccluded = 0;
            for (long long t = 0; t < kTrials; ++t)
            {
                p.frame_index = static_cast<std::uint32_t>(t);
                PdfsimTemporalHistory hist;
                hist.found = true;
                hist.pixel = glm::ivec2(5, 7);
                hist.surface = prev;
                hist.surfaces_loaded = 1u;
                hist.reservoir = toy::ris(kHistory, 4, toy::Source::uniform, rng);
                hist.reservoir.M = c.m_h;
                hist.lobe = pdfsim_lobe_state_reset();
                PdfsimTemporalInput in;
                in.history_valid = true;
                in.estimator_dir = glm::vec3(0.0f, 0.0f, 1.0f);
                in.estimator_weight = 1.0f;
                PdfsimReservoir current = toy::ris(g_current, c.m_c, toy::Source::uniform, rng);
                PdfsimTemporalResult res = pdfsim_temporal_merge(current, cur, hist, in, glm::uvec2(5u, 7u), p);
                if (res.disoccluded) ++disoccluded;
                if (res.reservoir.M != m_expected) ++bad_m;
                acc.add(toy::centre_estimate(res.reservoir));
            }
            const double bias = acc.mean - kI;
            const double mu = (c.m_c * kI + m_h_capped * kIh) / (c.m_c + m_h_capped);
            const double mu_uncapped = (c.m_c * kI + c.m_h * kIh) / (c.m_c + c.m_h);
            const bool inv_m = mode == PDFSIM_NORMALIZATION_INV_M;
            std::printf("[statistics] temporal support [%.1f,%.1f] m_c=%d M_h=%g (capped %g) %s: mean %.5f, I %.5f, bias %+.5f +- %.5f "
                        "(z %+.2f)%s",
                        static_cast<double>(c.lo), static_cast<double>(c.hi), c.m_c, static_cast<double>(c.m_h),
                        m_h_capped,
                        inv_m ? "INV_M        " : (mode == PDFSIM_NORMALIZATION_PAIRWISE ? "PAIRWISE     " : "PAIRWISE_SOFT"),
                        acc.mean, kI, bias, acc.sigma(), bias / acc.sigma(), inv_m ? "" : "\n");
            if (inv_m)
                std::printf("; 1/M prediction (capped M_h) %+.5f (z %+.2f), uncapped %+.5f (z %+.2f)\n", mu - kI,
                            (acc.mean - mu) / acc.sigma(), mu_uncapped - kI, (acc.mean - mu_uncapped) / acc.sigma());
            INFO("support [" << c.lo << ", " << c.hi << "], m_c = " << c.m_c << ", M_h = " << c.m_h << ", mode " << mode);
            CHECK(disoccluded == 0);
            CHECK(bad_m == 0);
            if (inv_m)
            {
                CHECK(std::abs(acc.mean - mu) <= 4.0 * acc.sigma());
                CHECK(std::abs(mu - kI) > 4.0 * acc.sigma());
                if (m_h_capped < c.m_h) CHECK(std::abs(mu_uncapped - mu) > 4.0 * acc.sigma());
            }
            else
            {
                CHECK(std::abs(bias) <= 4.0 * acc.sigma());
            }
        }
}
