// Unbiasedness of pdfsim_spatial_resampling's pairwise MIS, and the bias of its 1/M mode, on a
// 7 x 7 "image" of the 1D toy (tests/statistics/toy_model.hpp) run through the real stage with
// a C++ bridge.
//
// Scene: every pixel q has its own target p^_q (linear on an interval; several neighbours are
// zero where the centre's integrand is not), its own confidence M_q (RIS with M_q uniform
// candidates, drawn afresh every trial by the bridge's pdfsim_bridge_load_reservoir, so the
// reservoirs are independent across pixels and trials), and a fixed lobe state whose axis is
// tilted by 0 .. 0.25 rad from the centre's, so PDFSIM_HEURISTIC_SIMILARITY gives acceptance
// weights spread over (0, 1] that do not depend on the samples. A few pixels are sky.
// The centre pixel's target is p^_c(x) = 1 + x on [0, 1] (or on [0.2, 0.9] in a third
// configuration, so that neighbours also hold samples where p^_c = 0), its integrand
// f_c = p^_c (1 + 2x^2), whose integral I (8/3 on [0, 1]) is closed form (toy::centre_integral).
// Configurations: centre in the middle (every neighbour inside the viewport), centre on the
// left edge (about half the neighbours fall outside and are skipped), and the narrow centre
// support.
//
// Hypotheses, statistic and thresholds (N = kTrials independent trials, fixed seeds):
//  - PAIRWISE and PAIRWISE_SOFT: H0 E[f_c(y) W] = I; |mean - I| <= 4 sigma, sigma = sqrt(s^2/N).
//  - INV_M: its expectation given the visited neighbours is derived in closed form,
//      mu = (M_c I + sum_q a_q M_q I_q) / (M_c + sum_q a_q M_q),
//    I_q = integral of f_c over supp p^_q (intersected with supp p^_c)
//    (a neighbour's sample is weighted by p^_c(y_q) W_q a_q M_q, and E[g(y_q) W_q] integrates g
//    over supp p^_q only). The measured mean must match the trial-averaged mu within 4 sigma
//    (sigma of f_c(y) W - mu), and the bias mu - I must be resolvable (> 4 sigma), which shows
//    that the pairwise checks had the power to see a bias of that size. The bias is printed.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "stats_util.hpp"
#include "toy_model.hpp"

namespace spatial_scene {
using namespace pdfsim;
struct PdfsimBridgeSurface
{
    int index;  // pixel index in the scene
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

struct Pixel
{
    bool sky = false;
    toy::LinearTarget target;
    int m = 1;  // RIS candidates = the reservoir's confidence M
    PdfsimLobeState lobe;
    float occ_lo = 2.0f, occ_hi = 2.0f;  // the light is occluded at x in [occ_lo, occ_hi) (none by default)
    bool visible(float x) const { return !(x >= occ_lo && x < occ_hi); }
};

struct Scene
{
    int width = 7, height = 7;
    std::vector<Pixel> pixels;
    std::mt19937 rng{1u};
    long long trial = -1;
    std::vector<PdfsimReservoir> reservoirs;  // this trial's reservoir per pixel (lazily drawn)
    std::vector<long long> drawn_in;          // trial in which reservoirs[i] was drawn
    std::vector<int> visited;                 // pixels whose lobe state the stage loaded (pass 1)
    bool visibility_reuse = false;            // reservoirs get W = 0 when their sample is occluded at their pixel
    bool conservative_sees_all = false;       // pdfsim_bridge_visible_conservative answers "visible" everywhere
    long long conservative_rays = 0;
};
Scene* g_scene = nullptr;

int index_of(pdfsim_int2 q)
{
    if (q.x < 0 || q.y < 0 || q.x >= g_scene->width || q.y >= g_scene->height) return -1;
    return q.y * g_scene->width + q.x;
}

const PdfsimReservoir& reservoir_of(int i)
{
    Scene& s = *g_scene;
    if (s.drawn_in[static_cast<std::size_t>(i)] != s.trial)
    {
        const Pixel& px = s.pixels[static_cast<std::size_t>(i)];
        s.reservoirs[static_cast<std::size_t>(i)] = toy::ris(px.target, px.m, toy::Source::uniform, s.rng);
        PdfsimReservoir& r = s.reservoirs[static_cast<std::size_t>(i)];
        if (s.visibility_reuse && !px.visible(r.light_uv.x)) r.W = 0.0f;  // what initial sampling does
        s.drawn_in[static_cast<std::size_t>(i)] = s.trial;
    }
    return s.reservoirs[static_cast<std::size_t>(i)];
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool, PdfsimBridgeSurface& surface)
{
    int i = index_of(pixel);
    if (i < 0 || g_scene->pixels[static_cast<std::size_t>(i)].sky) return false;
    surface.index = i;
    return true;
}

PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface) { return toy::flat_surface_info(); }

pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3 u, pdfsim_uint& light_id,
                                       pdfsim_float2& light_uv, pdfsim_float& source_pdf)
{
    return toy::uniform_candidate(u, light_id, light_uv, source_pdf);
}

pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                  pdfsim_bool)
{
    if (light_id != 0u) return 0.0f;
    return g_scene->pixels[static_cast<std::size_t>(surface.index)].target(light_uv.x);
}

pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2 light_uv, pdfsim_bool)
{
    return glm::vec3(light_uv.x - 0.5f, 0.0f, 1.0f);
}

pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2) { return true; }
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint, pdfsim_float2 light_uv, pdfsim_bool)
{
    ++g_scene->conservative_rays;
    if (g_scene->conservative_sees_all) return true;
    return g_scene->pixels[static_cast<std::size_t>(surface.index)].visible(light_uv.x);
}

pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PdfsimReservoir& reservoir)
{
    int i = index_of(pixel);
    if (i < 0 || g_scene->pixels[static_cast<std::size_t>(i)].sky) return false;
    reservoir = reservoir_of(i);
    return true;
}

pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PdfsimLobeState& lobe)
{
    int i = index_of(pixel);
    if (i < 0) return false;
    g_scene->visited.push_back(i);
    lobe = g_scene->pixels[static_cast<std::size_t>(i)].lobe;
    return true;
}

// No camera motion and no history through the bridge (the temporal stage is not run here).
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return glm::vec3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return false;
}

PdfsimLobeState tilted_lobe(float angle)
{
    PdfsimLobeState l;
    l.mean = 0.8f * glm::vec3(std::sin(angle), 0.0f, std::cos(angle));
    l.weight = 1.0f;
    l.count = 10.0f;
    return l;
}

// The 7 x 7 scene around `centre`; neighbours' properties follow fixed patterns of the index.
Scene make_scene(glm::ivec2 centre, float centre_lo, float centre_hi)
{
    Scene s;
    const int n = s.width * s.height;
    s.pixels.resize(static_cast<std::size_t>(n));
    const toy::LinearTarget supports[4] = {
        {0.0f, 1.0f, 0.0f, 0.0f}, {0.5f, 1.0f, 0.0f, 0.0f}, {0.0f, 0.6f, 0.0f, 0.0f}, {0.25f, 0.75f, 0.0f, 0.0f}};
    const float shape_a[3] = {1.0f, 0.5f, 2.0f};
    const float shape_b[3] = {0.0f, 2.0f, -1.5f};
    for (int q = 0; q < n; ++q)
    {
        Pixel& px = s.pixels[static_cast<std::size_t>(q)];
        px.sky = q % 11 == 5;
        px.target = supports[q % 4];
        px.target.a = shape_a[q % 3];
        px.target.b = shape_b[q % 3];
        px.m = 1 + q % 5;
        px.lobe = tilted_lobe(0.05f * static_cast<float>(q % 6));
    }
    Pixel& c = s.pixels[static_cast<std::size_t>(centre.y * s.width + centre.x)];
    c.sky = false;
    c.target = toy::centre_target(centre_lo, centre_hi);
    c.m = 4;
    c.lobe = tilted_lobe(0.0f);
    s.reservoirs.resize(static_cast<std::size_t>(n));
    s.drawn_in.assign(static_cast<std::size_t>(n), -1);
    return s;
}

}  // namespace spatial_scene

namespace {

constexpr long long kTrials = 100000;

const char* mode_name(std::uint32_t mode)
{
    return mode == pdfsim::PDFSIM_NORMALIZATION_INV_M      ? "INV_M        "
           : mode == pdfsim::PDFSIM_NORMALIZATION_PAIRWISE ? "PAIRWISE     "
                                                           : "PAIRWISE_SOFT";
}

}  // namespace

TEST_CASE("statistics: pdfsim_spatial_resampling pairwise MIS is unbiased, 1/M is biased across supports",
          "[statistics]")
{
    using namespace spatial_scene;
    struct Config
    {
        glm::ivec2 centre;
        float lo, hi;  // support of the centre's target
    };
    const Config configs[] = {
        {glm::ivec2(3, 3), 0.0f, 1.0f},  // every neighbour inside the viewport
        {glm::ivec2(0, 3), 0.0f, 1.0f},  // about half of them outside
        {glm::ivec2(3, 3), 0.2f, 0.9f},  // neighbours also sample where p^_c = 0
    };
    const std::uint32_t modes[] = {pdfsim::PDFSIM_NORMALIZATION_PAIRWISE, pdfsim::PDFSIM_NORMALIZATION_PAIRWISE_SOFT,
                                   pdfsim::PDFSIM_NORMALIZATION_INV_M};
    std::uint32_t seed = 4000u;
    for (const Config& cfg : configs)
    {
        const glm::ivec2 centre = cfg.centre;
        const double kI = toy::centre_integral(cfg.lo, cfg.hi);
        Scene scene = make_scene(centre, cfg.lo, cfg.hi);
        g_scene = &scene;
        const int ci = centre.y * scene.width + centre.x;
        PdfsimBridgeSurface surf{ci};
        const Pixel& cp = scene.pixels[static_cast<std::size_t>(ci)];

        PdfsimParams p = pdfsim_params_default();
        p.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
        p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
        p.spatial_samples = 8u;
        p.spatial_radius = 3.0f;
        p.viewport_width = static_cast<std::uint32_t>(scene.width);
        p.viewport_height = static_cast<std::uint32_t>(scene.height);

        // Each pixel's acceptance weight against the centre (fixed lobes: independent of samples)
        // and the integral of f_c over its support.
        std::vector<double> accept(scene.pixels.size(), 0.0), support_integral(scene.pixels.size(), 0.0);
        PdfsimNeighborInfo self;
        self.surface = pdfsim_bridge_surface_info(surf);
        self.lobe = pdfsim_lobe_state_sanitize(cp.lobe);
        self.reservoir_m = static_cast<float>(cp.m);
        self.connection_length = 0.0f;
        for (std::size_t q = 0; q < scene.pixels.size(); ++q)
        {
            PdfsimNeighborInfo other = self;
            other.lobe = pdfsim_lobe_state_sanitize(scene.pixels[q].lobe);
            other.reservoir_m = static_cast<float>(scene.pixels[q].m);
            accept[q] = pdfsim_acceptance(self, other, p);
            support_integral[q] = toy::centre_integral(std::max(scene.pixels[q].target.lo, cfg.lo),
                                                       std::min(scene.pixels[q].target.hi, cfg.hi));
        }

        for (std::uint32_t mode : modes)
        {
            p.normalization = mode;
            scene.rng.seed(seed++);
            stats::Accumulator est, diff, predicted;
            long long visited_total = 0, fractional = 0, used_total = 0, bad_used = 0, bad_acc_sum = 0;
            for (long long t = 0; t < kTrials; ++t)
            {
                scene.trial = t;
                scene.visited.clear();
                p.frame_index = static_cast<std::uint32_t>(t);
                PdfsimReservoir canonical = reservoir_of(ci);
                PdfsimSpatialResult res =
                    pdfsim_spatial_resampling(canonical, surf, cp.lobe, glm::uvec2(centre), p);
                double e = toy::centre_estimate(res.reservoir);
                est.add(e);

                // The closed-form 1/M expectation for this trial's neighbour set.
                double num = cp.m * kI, den = cp.m, acc_sum = 0.0;
                long long used_expected = 0;
                for (int q : scene.visited)
                {
                    double a = accept[static_cast<std::size_t>(q)];
                    double m = scene.pixels[static_cast<std::size_t>(q)].m;
                    double conf = mode == PDFSIM_NORMALIZATION_PAIRWISE ? (a >= 0.5 ? m : 0.0) : a * m;
                    num += a * m * support_integral[static_cast<std::size_t>(q)];
                    den += a * m;
                    acc_sum += a;
                    if (conf > 0.0) ++used_expected;
                    if (a > 0.05 && a < 0.95) ++fractional;
                }
                double mu = num / den;
                predicted.add(mu);
                diff.add(e - mu);
                visited_total += static_cast<long long>(scene.visited.size());
                used_total += res.neighbors_used;
                if (static_cast<long long>(res.neighbors_used) != used_expected) ++bad_used;
                if (std::abs(acc_sum - res.acceptance_sum) > 1e-4 * (1.0 + acc_sum)) ++bad_acc_sum;
            }
            const double bias = est.mean - kI;
            std::printf("[statistics] spatial centre (%d,%d) support [%.1f,%.1f] %s: mean %.5f, I %.5f, bias %+.5f +- %.5f (z %+.2f); "
                        "1/M prediction %+.5f (z vs prediction %+.2f); neighbours visited %.2f, used %.2f\n",
                        centre.x, centre.y, static_cast<double>(cfg.lo), static_cast<double>(cfg.hi),
                        mode_name(mode), est.mean, kI, bias, est.sigma(), bias / est.sigma(),
                        predicted.mean - kI, diff.mean / diff.sigma(),
                        static_cast<double>(visited_total) / kTrials, static_cast<double>(used_total) / kTrials);
            INFO("centre (" << centre.x << ", " << centre.y << "), support [" << cfg.lo << ", " << cfg.hi
                            << "], mode " << mode_name(mode));
            // The instrumentation saw what the stage used: same acceptance sum and neighbour count.
            CHECK(bad_acc_sum == 0);
            CHECK(bad_used == 0);
            // The scene exercises fractional acceptance weights.
            CHECK(fractional > kTrials);
            if (mode == PDFSIM_NORMALIZATION_INV_M)
            {
                CHECK(std::abs(diff.mean / diff.sigma()) <= 4.0);
                CHECK(std::abs(predicted.mean - kI) > 4.0 * est.sigma());
            }
            else
            {
                CHECK(std::abs(bias) <= 4.0 * est.sigma());
            }
        }
        g_scene = nullptr;
    }
}

// The integral of f_c V_c: f_c over [lo, hi] without the occluded interval [occ_lo, occ_hi).
double visible_integral(double lo, double hi, double occ_lo, double occ_hi)
{
    return toy::centre_integral(lo, std::min(hi, occ_lo)) + toy::centre_integral(std::max(lo, occ_hi), hi);
}

// Visibility reuse and the bias correction, on the same toy. Every pixel q now also has an
// occluded interval of x (none, [0.1, 0.45), [0.6, 0.9) by q % 3; the centre [0.3, 0.5)), and its
// reservoir gets W = 0 when its sample is occluded there (visibility reuse, as initial sampling
// does). The integrand is f_c V_c, integral I_V (closed form, visible_integral). The bridge's
// conservative test answers the exact visibility of the pixel it is asked about.
// Hypotheses (N = kTrials, sigma = sqrt(s^2 / N)), estimate f_c(y) V_c(y) W (a final shadow ray):
//  - bias correction RAY_TRACED, PAIRWISE, PAIRWISE_SOFT and INV_M (1/Z): |mean - I_V| <= 4 sigma;
//    and the estimate without the final ray, f_c(y) W, has the same mean (the stage zeroes W of
//    an occluded output sample): |mean - I_V| <= 4 sigma;
//  - correction OFF, PAIRWISE: the weights count occluded neighbours: mean < I_V - 4 sigma (the
//    test has the power to see the bias the correction removes);
//  - rays: the stage's shadow_rays equals the bridge's count and is <= spatial_samples + 1;
//  - a conservative test that answers "visible" everywhere (the weakest the contract allows)
//    gives the uncorrected weights back: its bias is printed (the price of a coarse test).
TEST_CASE("statistics: with visibility reuse, bias correction RAY_TRACED makes pdfsim_spatial_resampling unbiased",
          "[statistics][bias]")
{
    using namespace spatial_scene;
    const float lo = 0.0f, hi = 1.0f, c_occ_lo = 0.3f, c_occ_hi = 0.5f;
    const double kIV = visible_integral(lo, hi, c_occ_lo, c_occ_hi);
    const glm::ivec2 centre(3, 3);
    Scene scene = make_scene(centre, lo, hi);
    const float occ[3][2] = {{2.0f, 2.0f}, {0.1f, 0.45f}, {0.6f, 0.9f}};
    for (std::size_t q = 0; q < scene.pixels.size(); ++q)
    {
        scene.pixels[q].occ_lo = occ[q % 3][0];
        scene.pixels[q].occ_hi = occ[q % 3][1];
    }
    const int ci = centre.y * scene.width + centre.x;
    scene.pixels[static_cast<std::size_t>(ci)].occ_lo = c_occ_lo;
    scene.pixels[static_cast<std::size_t>(ci)].occ_hi = c_occ_hi;
    scene.visibility_reuse = true;
    g_scene = &scene;
    const Pixel& cp = scene.pixels[static_cast<std::size_t>(ci)];
    PdfsimBridgeSurface surf{ci};

    struct Case
    {
        const char* name;
        std::uint32_t normalization, correction;
        bool sees_all;
        int expect;  // 0: unbiased (4 sigma), -1: biased low (> 4 sigma), 2: printed only
    };
    const Case cases[] = {
        {"PAIRWISE      ray traced", PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_BIAS_CORRECTION_RAY_TRACED, false, 0},
        {"PAIRWISE_SOFT ray traced", PDFSIM_NORMALIZATION_PAIRWISE_SOFT, PDFSIM_BIAS_CORRECTION_RAY_TRACED, false, 0},
        {"INV_M (1/Z)   ray traced", PDFSIM_NORMALIZATION_INV_M, PDFSIM_BIAS_CORRECTION_RAY_TRACED, false, 0},
        {"PAIRWISE      off       ", PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_BIAS_CORRECTION_OFF, false, -1},
        {"PAIRWISE_SOFT off       ", PDFSIM_NORMALIZATION_PAIRWISE_SOFT, PDFSIM_BIAS_CORRECTION_OFF, false, -1},
        {"PAIRWISE_SOFT ray traced, conservative = always visible", PDFSIM_NORMALIZATION_PAIRWISE_SOFT,
         PDFSIM_BIAS_CORRECTION_RAY_TRACED, true, 2},
    };
    std::uint32_t seed = 7000u;
    for (const Case& c : cases)
    {
        PdfsimParams p = pdfsim_params_default();
        p.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
        p.spatial_samples = 8u;
        p.spatial_radius = 3.0f;
        p.viewport_width = static_cast<std::uint32_t>(scene.width);
        p.viewport_height = static_cast<std::uint32_t>(scene.height);
        p.visibility_reuse = 1u;
        p.normalization = c.normalization;
        p.bias_correction = c.correction;
        scene.conservative_sees_all = c.sees_all;
        scene.rng.seed(seed++);
        stats::Accumulator est, est_no_final_ray;
        long long bad_rays = 0, rays = 0;
        const std::uint32_t k = p.spatial_samples;
        for (long long t = 0; t < kTrials; ++t)
        {
            scene.trial = t;
            scene.visited.clear();
            scene.conservative_rays = 0;
            p.frame_index = static_cast<std::uint32_t>(t);
            PdfsimReservoir canonical = reservoir_of(ci);
            PdfsimSpatialResult res = pdfsim_spatial_resampling(canonical, surf, cp.lobe, glm::uvec2(centre), p);
            const double e = toy::centre_estimate(res.reservoir);
            const bool v = res.reservoir.light_id == 0u && cp.visible(res.reservoir.light_uv.x);
            est.add(v ? e : 0.0);
            est_no_final_ray.add(e);
            rays += res.shadow_rays;
            if (static_cast<long long>(res.shadow_rays) != scene.conservative_rays || res.shadow_rays > k + 1u ||
                (c.correction == PDFSIM_BIAS_CORRECTION_OFF && res.shadow_rays != 0u))
                ++bad_rays;
        }
        const double bias = est.mean - kIV;
        std::printf("[statistics] spatial, visibility reuse, %s: mean %.5f, I_V %.5f, bias %+.5f (%+.2f %%) +- %.5f (z %+.2f); "
                    "without final ray z %+.2f; %.2f rays per pixel\n",
                    c.name, est.mean, kIV, bias, 100.0 * bias / kIV, est.sigma(), bias / est.sigma(),
                    (est_no_final_ray.mean - kIV) / est_no_final_ray.sigma(), static_cast<double>(rays) / kTrials);
        INFO(c.name);
        CHECK(bad_rays == 0);
        if (c.expect == 0)
        {
            CHECK(std::abs(bias) <= 4.0 * est.sigma());
            CHECK(std::abs(est_no_final_ray.mean - kIV) <= 4.0 * est_no_final_ray.sigma());
            CHECK(rays > 0);
        }
        else if (c.expect == -1)
        {
            CHECK(bias < -4.0 * est.sigma());
        }
    }
    g_scene = nullptr;
}

// Lin gating: the connection length is that of the sample being weighted. The bridge's sample
// vector is (x - 0.5, 0, 1), so with lin_min_distance = 1.02 the gate passes for
// |x - 0.5| > 0.2027 and fails in the middle of [0, 1]. If the gate were decided by the
// neighbour's own sample (as a confidence that depends on the merged sample), the pairwise
// weights would no longer sum to 1 and the mean would move. H0 E[f_c(y) W] = I within 4 sigma,
// PAIRWISE and PAIRWISE_SOFT, no visibility (every pixel rough enough, flat: only the gate acts).
TEST_CASE("statistics: Lin's connection-length gate inside the pairwise weights keeps the spatial merge unbiased",
          "[statistics][bias]")
{
    using namespace spatial_scene;
    const glm::ivec2 centre(3, 3);
    Scene scene = make_scene(centre, 0.0f, 1.0f);
    g_scene = &scene;
    const int ci = centre.y * scene.width + centre.x;
    const Pixel& cp = scene.pixels[static_cast<std::size_t>(ci)];
    PdfsimBridgeSurface surf{ci};
    const double kI = toy::centre_integral(0.0, 1.0);
    std::uint32_t seed = 7100u;
    for (std::uint32_t mode : {PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
    {
        PdfsimParams p = pdfsim_params_default();
        p.heuristic = PDFSIM_HEURISTIC_LIN;
        p.lin_min_distance = 1.02f;
        p.spatial_samples = 8u;
        p.spatial_radius = 3.0f;
        p.viewport_width = static_cast<std::uint32_t>(scene.width);
        p.viewport_height = static_cast<std::uint32_t>(scene.height);
        p.normalization = mode;
        scene.rng.seed(seed++);
        stats::Accumulator est;
        long long used = 0;
        for (long long t = 0; t < kTrials; ++t)
        {
            scene.trial = t;
            scene.visited.clear();
            p.frame_index = static_cast<std::uint32_t>(t);
            PdfsimSpatialResult res = pdfsim_spatial_resampling(reservoir_of(ci), surf, cp.lobe, glm::uvec2(centre), p);
            est.add(toy::centre_estimate(res.reservoir));
            used += res.neighbors_used;
        }
        const double bias = est.mean - kI;
        std::printf("[statistics] spatial, Lin gate (lin_min_distance 1.02), %s: mean %.5f, I %.5f, bias %+.5f +- %.5f (z %+.2f); "
                    "neighbours used %.2f\n",
                    mode_name(mode), est.mean, kI, bias, est.sigma(), bias / est.sigma(), static_cast<double>(used) / kTrials);
        INFO(mode_name(mode));
        CHECK(used > kTrials);  // the gate is not the only thing left: neighbours are used
        CHECK(std::abs(bias) <= 4.0 * est.sigma());
    }
    g_scene = nullptr;
}
