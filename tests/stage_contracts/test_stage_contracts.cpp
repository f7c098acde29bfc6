// tests/stage_contracts/test_stage_contracts.cpp - stage-level checks of documented behaviour that
// the statistical and end-to-end tests do not see: each test case names the contract it checks
// and was shown to fail when that part of the stage is broken on purpose (the mutations are listed
// at each test). The stages run through a small configurable C++ bridge defined below.
//
// Expected values come from the contracts' own definitions evaluated here in double (the RIS mean
// of target / source pdf, exp(lambda (cos - 1)), the spiral's radius formula), from exact
// geometric constructions (a light sample placed nearer than lin_min_distance to one surface and
// farther from the other), and from statistical tests with their confidence stated.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <vector>

namespace stage_bridge {
using namespace pdfsim;

struct PdfsimBridgeSurface
{
    glm::vec3 position;
    glm::vec3 normal;
    float depth;
    float roughness;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

// What the bridge answers; each test sets what it needs (the defaults: one flat surface, a light
// at (0, 0, 5), constant target 1, everything visible, no neighbour data).
struct Candidate
{
    pdfsim_uint id;
    glm::vec3 u;
    float target, pdf;
};
struct State
{
    std::function<bool(pdfsim_int2, bool, PdfsimBridgeSurface&)> surface;
    // Initial candidates: the bridge hands out ids 0, 1, 2, ... per call of the stage (reset by the
    // test) and logs what it drew.
    std::function<void(glm::vec3 u, float& target, float& pdf)> candidate;
    std::vector<Candidate> drawn;
    std::function<float(const PdfsimBridgeSurface&, pdfsim_uint, bool)> target;
    std::function<glm::vec3(pdfsim_uint, pdfsim_float2, bool)> light_point;  // (id, uv, previous_frame)
    bool visible = true;
    int conservative_rays = 0;  // calls of pdfsim_bridge_visible_conservative (the stages' counted rays)
    std::function<bool(pdfsim_int2, PdfsimReservoir&)> reservoir;
    std::function<bool(pdfsim_int2, PdfsimLobeState&)> lobe;
};
State& state()
{
    static State s;
    return s;
}
PdfsimBridgeSurface flat_surface(glm::vec3 position, float depth = 5.0f)
{
    PdfsimBridgeSurface s;
    s.position = position;
    s.normal = glm::vec3(0.0f, 0.0f, 1.0f);
    s.depth = depth;
    s.roughness = 0.5f;
    return s;
}
// Every pixel's reservoir: light 7 at uv (0.5, 0.5), target 1, W 1, M 1.
bool unit_light_reservoir(pdfsim_int2, PdfsimReservoir& r)
{
    r = pdfsim_reservoir_empty();
    r.light_id = 7u;
    r.light_uv = pdfsim_float2(0.5f, 0.5f);
    r.target = 1.0f;
    r.W = 1.0f;
    r.M = 1.0f;
    return true;
}
void reset_state()
{
    State& s = state();
    s = State();
    s.surface = [](pdfsim_int2, bool, PdfsimBridgeSurface& out) {
        out = flat_surface(glm::vec3(0.0f));
        return true;
    };
    s.candidate = [](glm::vec3, float& t, float& pdf) {
        t = 1.0f;
        pdf = 1.0f;
    };
    s.target = [](const PdfsimBridgeSurface&, pdfsim_uint, bool) { return 1.0f; };
    s.light_point = [](pdfsim_uint, pdfsim_float2, bool) { return glm::vec3(0.0f, 0.0f, 5.0f); };
    s.reservoir = [](pdfsim_int2, PdfsimReservoir& r) {
        r = pdfsim_reservoir_empty();
        return false;
    };
    s.lobe = [](pdfsim_int2, PdfsimLobeState& l) {
        l = pdfsim_lobe_state_reset();
        return false;
    };
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PdfsimBridgeSurface& surface)
{
    return state().surface(pixel, previous_frame, surface);
}
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    PdfsimSurfaceInfo i;
    i.normal = surface.normal;
    i.linear_depth = surface.depth;
    i.roughness = surface.roughness;
    i.albedo_luminance = 0.5f;
    return i;
}
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3 u, pdfsim_uint& light_id, pdfsim_float2& light_uv,
                                       pdfsim_float& source_pdf)
{
    State& s = state();
    Candidate c;
    c.id = pdfsim_uint(s.drawn.size());
    c.u = u;
    s.candidate(u, c.target, c.pdf);
    s.drawn.push_back(c);
    light_id = c.id;
    light_uv = pdfsim_float2(u.y, u.z);
    source_pdf = c.pdf;
    return true;
}
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2, pdfsim_bool previous_frame)
{
    const State& s = state();
    if (light_id < s.drawn.size()) return s.drawn[light_id].target;  // initial sampling's candidates
    return s.target(surface, light_id, previous_frame);
}
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame)
{
    return state().light_point(light_id, light_uv, previous_frame) - surface.position;
}
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2) { return state().visible; }
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2, pdfsim_bool)
{
    state().conservative_rays += 1;
    return state().visible;
}
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PdfsimReservoir& reservoir) { return state().reservoir(pixel, reservoir); }
pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PdfsimLobeState& lobe) { return state().lobe(pixel, lobe); }
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return pdfsim_float3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    reservoir = pdfsim_reservoir_empty();
    lobe = pdfsim_lobe_state_reset();
    return false;
}

}  // namespace stage_bridge

using namespace stage_bridge;

namespace {

// Chi-square upper critical value (Wilson-Hilferty), as in tests/statistics/stats_util.hpp.
double normal_upper_quantile(double alpha)
{
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i)
    {
        const double mid = 0.5 * (lo + hi);
        if (0.5 * std::erfc(mid / std::sqrt(2.0)) > alpha) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}
double chi2_critical(int df, double alpha)
{
    const double d = df, z = normal_upper_quantile(alpha);
    const double c = 1.0 - 2.0 / (9.0 * d) + z * std::sqrt(2.0 / (9.0 * d));
    return d * c * c * c;
}
// Pearson chi-square of a 2 x 2 table (1 degree of freedom).
double chi2_2x2(const double n[2][2])
{
    const double total = n[0][0] + n[0][1] + n[1][0] + n[1][1];
    double chi = 0.0;
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
        {
            const double e = (n[a][0] + n[a][1]) * (n[0][b] + n[1][b]) / total;
            if (e > 0.0) chi += (n[a][b] - e) * (n[a][b] - e) / e;
        }
    return chi;
}

PdfsimParams base_params()
{
    PdfsimParams p = pdfsim_params_default();
    p.viewport_width = 64u;
    p.viewport_height = 64u;
    return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Initial sampling: the estimator's weight is p^(y) W (initial_sampling.h: "Its weight is p^ W with
// the same W formula"). With W = sum_i w_i / (N p^(y)), p^(y) W is the RIS mean (1/N) sum_i
// target_i / pdf_i, whichever candidate was selected: computed here in double from the candidates
// the bridge handed out. Mutation caught: estimator_weight = W (without p^).
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: the estimator weight is p^ W (the RIS mean of target / source pdf)", "[stages][cpu]")
{
    reset_state();
    // Targets 0.25 .. 4 and source pdfs 0.5 .. 1.5 that vary with the candidate, so p^(y) != 1 and
    // W alone differs from p^ W by the factor p^(y).
    state().candidate = [](glm::vec3 u, float& t, float& pdf) {
        t = 0.25f + 3.75f * u.y;
        pdf = 0.5f + u.x;
    };
    double worst = 0.0;
    int checked = 0;
    for (pdfsim_uint mode : {PDFSIM_ESTIMATOR_SAMPLE_SHARED, PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT})
        for (pdfsim_uint vis : {0u, 1u})
            for (pdfsim_uint n : {1u, 4u, 32u})
                for (pdfsim_uint px = 0; px < 40; ++px)
                {
                    PdfsimParams p = base_params();
                    p.estimator_sample = mode;
                    p.visibility_reuse = vis;
                    p.initial_candidates = n;
                    p.frame_index = 7u + px;
                    state().drawn.clear();
                    const PdfsimBridgeSurface s = flat_surface(glm::vec3(0.0f));
                    const PdfsimInitialResult r = pdfsim_initial_sampling(s, pdfsim_uint2(px, 3u), p);
                    REQUIRE(state().drawn.size() == n);
                    double mean = 0.0;
                    for (const Candidate& c : state().drawn) mean += double(c.target) / double(c.pdf);
                    mean /= double(n);
                    const double rel = std::fabs(double(r.estimator_weight) - mean) / mean;
                    worst = std::max(worst, rel);
                    INFO("mode " << mode << " vis " << vis << " N " << n << " pixel " << px << ": estimator weight "
                                 << r.estimator_weight << ", RIS mean " << mean << ", lighting target " << r.reservoir.target);
                    CHECK(rel <= 1e-5);
                    // The lighting reservoir's p^ W is the same mean (same candidates, same formula).
                    CHECK(std::fabs(double(r.reservoir.target) * double(r.reservoir.W) - mean) <= 1e-5 * mean);
                    ++checked;
                }
    // Occluded: weight 0 (the estimator traces its own ray when visibility reuse is off).
    state().visible = false;
    PdfsimParams p = base_params();
    p.estimator_sample = PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT;
    state().drawn.clear();
    CHECK(pdfsim_initial_sampling(flat_surface(glm::vec3(0.0f)), pdfsim_uint2(1u, 1u), p).estimator_weight == 0.0f);
    std::printf("[stage contracts] estimator weight vs RIS mean: %d cases, worst relative difference %.3g\n", checked, worst);
}

// ---------------------------------------------------------------------------------------------
// Initial sampling: with PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT the estimator's selection uses its own
// random stream, so it is statistically independent of the lighting's random numbers (the numbers
// that drew the candidates and made the lighting's selection). Two candidates of equal weight, so
// each selection is a fair coin; over 20000 (pixel, frame) pairs, 2 x 2 tables of "estimator took
// candidate 1" against each of the 6 uniform numbers of the candidates (split at 0.5) and against
// "lighting took candidate 1". H0 (independence): each Pearson chi-square (1 dof) stays below its
// critical value at 1e-6 / 7 (Bonferroni: all seven pass with probability >= 1 - 1e-6 under H0).
// Also: the estimator's marginal is fair (|n1 - N/2| < 5.3 sigma, two-sided 1e-7), and in SHARED
// mode the estimator's sample is the lighting's. Mutation caught: the estimator's generator seeded
// with the lighting's stream (PDFSIM_RNG_STREAM_INITIAL): then its 2nd number is the first
// candidate's u.y (chi-square ~ 20000).
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: the independent estimator sample does not share the lighting's random numbers", "[stages][cpu]")
{
    reset_state();
    // Candidate id k's light point is (k, 0, 1): the estimator's direction tells which it took.
    state().light_point = [](pdfsim_uint id, pdfsim_float2, bool) { return glm::vec3(float(id), 0.0f, 1.0f); };
    const int trials = 20000;
    double est_vs_u[6][2][2] = {};
    double est_vs_light[2][2] = {};
    int est_ones = 0;
    for (pdfsim_uint vis : {0u, 1u})
        for (int t = 0; t < trials / 2; ++t)
        {
            PdfsimParams p = base_params();
            p.estimator_sample = PDFSIM_ESTIMATOR_SAMPLE_INDEPENDENT;
            p.visibility_reuse = vis;
            p.initial_candidates = 2u;
            p.frame_index = pdfsim_uint(t / 64);
            state().drawn.clear();
            const PdfsimInitialResult r =
                pdfsim_initial_sampling(flat_surface(glm::vec3(0.0f)), pdfsim_uint2(pdfsim_uint(t % 64), 5u + vis), p);
            REQUIRE(state().drawn.size() == 2u);
            REQUIRE(r.estimator_weight > 0.0f);
            const int est = r.estimator_dir.x > 0.5f ? 1 : 0;
            const int light = r.reservoir.light_id == 1u ? 1 : 0;
            est_ones += est;
            est_vs_light[est][light] += 1.0;
            for (int c = 0; c < 2; ++c)
                for (int k = 0; k < 3; ++k) est_vs_u[c * 3 + k][est][state().drawn[std::size_t(c)].u[k] < 0.5f ? 0 : 1] += 1.0;
        }
    const double crit = chi2_critical(1, 1e-6 / 7.0);
    for (int j = 0; j < 6; ++j)
    {
        const double chi = chi2_2x2(est_vs_u[j]);
        INFO("estimator choice vs candidate " << j / 3 << " u[" << j % 3 << "]: chi-square " << chi << " (critical " << crit << ")");
        CHECK(chi < crit);
    }
    const double chi_l = chi2_2x2(est_vs_light);
    INFO("estimator choice vs lighting choice: chi-square " << chi_l << " (critical " << crit << ")");
    CHECK(chi_l < crit);
    const double z = (est_ones - trials / 2.0) / std::sqrt(trials * 0.25);
    INFO("estimator took candidate 1 in " << est_ones << " of " << trials << " (z = " << z << ")");
    CHECK(std::fabs(z) < normal_upper_quantile(0.5e-7));
    std::printf("[stage contracts] independent estimator: chi-square vs lighting choice %.3g, critical %.3g, z %.3g\n", chi_l, crit, z);

    // SHARED: the estimator's sample is the lighting's (same direction, every time).
    for (int t = 0; t < 200; ++t)
    {
        PdfsimParams p = base_params();
        p.initial_candidates = 2u;
        p.frame_index = pdfsim_uint(t);
        state().drawn.clear();
        const PdfsimInitialResult r = pdfsim_initial_sampling(flat_surface(glm::vec3(0.0f)), pdfsim_uint2(3u, 3u), p);
        CHECK((r.estimator_dir.x > 0.5f ? 1u : 0u) == r.reservoir.light_id);
    }
}

// ---------------------------------------------------------------------------------------------
// Temporal merge: the moving-light reduction (temporal_resampling.h: "compares the direction from
// the previous surface to the history's light sample in the previous and the current pose (so
// camera motion does not count as light motion)"). The history lobe has count 10 and weight 8;
// this frame's estimator sample has weight 0, so the update only adds 1 to the count. Expected:
// count = 10 f + 1, weight = 8 f with f = exp(-lambda (1 - cos theta)) in double, theta the angle
// between the previous-surface-to-light directions in the two poses. Cases: static light with a
// camera that moved 2 units (f = 1), a light that moved (f = exp(-1000 (1 - cos 0.05)) = 0.29), the
// same with lambda = 0 (f = 1). Mutations caught: both poses read with the same previous_frame flag
// (no reduction); the current direction measured from the current surface (camera motion reduces).
// ---------------------------------------------------------------------------------------------
// The temporal merge's inputs shared by the lobe-reduction cases below: this frame's one-sample
// reservoir (light 100), a found history at the same surface (light 101, M 5, W history_w) with a
// lobe of 10 frames and weight 8, and a valid history without an estimator sample.
struct MergeFixture
{
    PdfsimReservoir current;
    PdfsimTemporalHistory history;
    PdfsimTemporalInput input;
};
MergeFixture merge_fixture(float history_w)
{
    MergeFixture fx;
    fx.current = pdfsim_reservoir_empty();
    fx.current.light_id = 100u;
    fx.current.light_uv = pdfsim_float2(0.5f, 0.5f);
    fx.current.target = 1.0f;
    fx.current.W = 1.0f;
    fx.current.M = 1.0f;
    PdfsimTemporalHistory& h = fx.history;
    h.found = true;
    h.pixel = pdfsim_int2(4, 4);
    h.surface = flat_surface(glm::vec3(0.0f));
    h.reservoir = fx.current;
    h.reservoir.light_id = 101u;
    h.reservoir.W = history_w;
    h.reservoir.M = 5.0f;
    h.lobe.mean = glm::vec3(0.0f, 0.0f, 0.9f);
    h.lobe.weight = 8.0f;
    h.lobe.count = 10.0f;
    h.surfaces_loaded = 1u;
    fx.input.history_valid = true;
    fx.input.estimator_dir = glm::vec3(0.0f, 0.0f, 1.0f);
    fx.input.estimator_weight = 0.0f;
    return fx;
}

TEST_CASE("stage contracts: the temporal merge reduces the history lobe by the light's motion only", "[stages][cpu]")
{
    reset_state();
    const glm::vec3 light_prev(0.0f, 0.0f, 4.0f);
    struct Case
    {
        const char* name;
        glm::vec3 light_now;
        glm::vec3 surface_now;  // the previous surface is at the origin
        float lambda;
    };
    const double theta = 0.05;
    const glm::vec3 moved(float(4.0 * std::sin(theta)), 0.0f, float(4.0 * std::cos(theta)));  // 0.05 rad seen from the origin
    const Case cases[] = {
        {"static light, camera moved", light_prev, glm::vec3(2.0f, 0.0f, 0.0f), 1000.0f},
        {"light moved 0.05 rad, static camera", moved, glm::vec3(0.0f), 1000.0f},
        {"light moved 0.05 rad, camera moved", moved, glm::vec3(0.0f, 2.0f, 0.0f), 1000.0f},
        {"light moved, lambda 0 (off)", moved, glm::vec3(0.0f), 0.0f},
    };
    for (const Case& c : cases)
    {
        state().light_point = [&](pdfsim_uint, pdfsim_float2, bool previous) { return previous ? light_prev : c.light_now; };
        PdfsimParams p = base_params();
        p.moving_light_lambda = c.lambda;
        p.normalization = PDFSIM_NORMALIZATION_PAIRWISE;
        const MergeFixture fx = merge_fixture(1.0f);
        const PdfsimReservoir& current = fx.current;
        const PdfsimTemporalHistory& h = fx.history;
        const PdfsimTemporalInput& in = fx.input;
        const PdfsimTemporalResult r =
            pdfsim_temporal_merge(current, flat_surface(c.surface_now), h, in, pdfsim_uint2(4u, 4u), p);
        const glm::dvec3 a = glm::normalize(glm::dvec3(light_prev)), b = glm::normalize(glm::dvec3(c.light_now));
        const double f = std::exp(-double(c.lambda) * (1.0 - glm::dot(a, b)));
        INFO(c.name << ": f = " << f << "; count " << r.lobe.count << " (expected " << 10.0 * f + 1.0 << "), weight "
                    << r.lobe.weight << " (expected " << 8.0 * f << ")");
        CHECK_FALSE(r.disoccluded);
        CHECK(std::fabs(double(r.lobe.count) - (10.0 * f + 1.0)) <= 1e-5 * (10.0 * f + 1.0));
        CHECK(std::fabs(double(r.lobe.weight) - 8.0 * f) <= 1e-5 * 8.0 * f + 1e-30);
        std::printf("[stage contracts] moving light, %-36s f = %.6f, count %.6f, weight %.6f\n", c.name, f, double(r.lobe.count),
                    double(r.lobe.weight));
    }
}

// ---------------------------------------------------------------------------------------------
// Temporal merge: the visibility-change reduction (params.h visibility_change_factor). The history
// reservoir's sample was visible for the previous frame (W = 1 > 0 with visibility reuse); the
// bridge answers every shadow ray with `visible`. History lobe count 10, weight 8, this frame's
// estimator weight 0 and lambda 0 (no moving-light reduction), so the update only adds 1 to the
// count. Expected: occluded now -> count 10 f + 1, weight 8 f, exactly one ray (counted in
// shadow_rays and seen by the bridge); visible now -> count 11, weight 8, the one ray; factor 1
// (the talk's behaviour), visibility reuse off, or a history W of 0 -> untouched and no ray. With
// bias correction RAY_TRACED the history's sample is the one kept (the current reservoir is empty),
// so the correction's ray is the test: no ray beyond what factor 1 traces. Mutations caught (see the
// report): the test dropped (count 11), the ray not counted, the factor applied after the update.
// Then the two gates (a visible estimator sample, a dark lobe: no ray, no reduction).
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: the temporal merge shortens the lobe where the history's sample became occluded", "[stages][cpu]")
{
    reset_state();
    struct Case
    {
        const char* name;
        float factor;
        bool visible_now;
        pdfsim_uint visibility_reuse;
        float history_w;
        pdfsim_uint bias_correction;
        bool current_empty;
        double expect_f;  // the factor the lobe must be scaled by
        pdfsim_uint expect_rays;
    };
    const Case cases[] = {
        {"occluded now, factor 0", 0.0f, false, 1u, 1.0f, PDFSIM_BIAS_CORRECTION_OFF, false, 0.0, 1u},
        {"occluded now, factor 0.5", 0.5f, false, 1u, 1.0f, PDFSIM_BIAS_CORRECTION_OFF, false, 0.5, 1u},
        {"visible now, factor 0", 0.0f, true, 1u, 1.0f, PDFSIM_BIAS_CORRECTION_OFF, false, 1.0, 1u},
        {"occluded now, factor 1 (off)", 1.0f, false, 1u, 1.0f, PDFSIM_BIAS_CORRECTION_OFF, false, 1.0, 0u},
        {"occluded now, no visibility reuse", 0.0f, false, 0u, 1.0f, PDFSIM_BIAS_CORRECTION_OFF, false, 1.0, 0u},
        {"history W 0 (was occluded)", 0.0f, false, 1u, 0.0f, PDFSIM_BIAS_CORRECTION_OFF, false, 1.0, 0u},
        {"occluded now, factor 0.5, ray traced", 0.5f, false, 1u, 1.0f, PDFSIM_BIAS_CORRECTION_RAY_TRACED, true, 0.5, 1u},
        {"occluded now, factor 1, ray traced", 1.0f, false, 1u, 1.0f, PDFSIM_BIAS_CORRECTION_RAY_TRACED, true, 1.0, 1u},
    };
    for (pdfsim_uint norm : {PDFSIM_NORMALIZATION_INV_M, PDFSIM_NORMALIZATION_PAIRWISE})
        for (const Case& c : cases)
        {
            state().visible = c.visible_now;
            state().conservative_rays = 0;
            PdfsimParams p = base_params();
            p.moving_light_lambda = 0.0f;
            p.normalization = norm;
            p.visibility_change_factor = c.factor;
            p.visibility_reuse = c.visibility_reuse;
            p.bias_correction = c.bias_correction;
            MergeFixture fx = merge_fixture(c.history_w);
            if (c.current_empty) fx.current = pdfsim_reservoir_empty();
            const PdfsimReservoir& current = fx.current;
            const PdfsimTemporalHistory& h = fx.history;
            const PdfsimTemporalInput& in = fx.input;
            const PdfsimTemporalResult r = pdfsim_temporal_merge(current, flat_surface(glm::vec3(0.0f)), h, in, pdfsim_uint2(4u, 4u), p);
            INFO(c.name << " (normalization " << norm << "): count " << r.lobe.count << " (expected " << 10.0 * c.expect_f + 1.0
                        << "), weight " << r.lobe.weight << " (expected " << 8.0 * c.expect_f << "), shadow_rays " << r.shadow_rays
                        << ", bridge rays " << state().conservative_rays << " (expected " << c.expect_rays << ")");
            CHECK_FALSE(r.disoccluded);
            CHECK(std::fabs(double(r.lobe.count) - (10.0 * c.expect_f + 1.0)) <= 1e-6 * (10.0 * c.expect_f + 1.0));
            CHECK(std::fabs(double(r.lobe.weight) - 8.0 * c.expect_f) <= 1e-6 * 8.0);
            CHECK(r.shadow_rays == c.expect_rays);
            CHECK(state().conservative_rays == int(c.expect_rays));
        }
    // The gates: the test runs only where the lobe has seen light (weight > 0) and this frame's
    // estimator sample was occluded (weight 0, or a bad weight, which sanitizes to 0). Otherwise
    // no ray and no reduction, even with the history's sample occluded now: a visible estimator
    // sample gives count 11 and weight 9; a dark lobe (weight 0) count 11 and weight 0. Mutations
    // caught: either gate dropped (a ray, count 1).
    struct Gate
    {
        const char* name;
        float estimator_weight;
        bool dark_lobe;
        pdfsim_uint expect_rays;
        double expect_count, expect_weight;
    };
    const Gate gates[] = {
        {"estimator sample visible", 1.0f, false, 0u, 11.0, 9.0},
        {"dark lobe (weight 0)", 0.0f, true, 0u, 11.0, 0.0},
        {"estimator weight NaN (occluded)", std::numeric_limits<float>::quiet_NaN(), false, 1u, 1.0, 0.0},
    };
    // One merge of the fixture (history W 1, occluded now) with this estimator weight and lobe.
    auto merge_with = [](PdfsimParams p, float estimator_weight, bool dark_lobe) {
        state().visible = false;
        state().conservative_rays = 0;
        p.moving_light_lambda = 0.0f;
        MergeFixture fx = merge_fixture(1.0f);
        fx.input.estimator_weight = estimator_weight;
        if (dark_lobe)
        {
            fx.history.lobe.mean = glm::vec3(0.0f);
            fx.history.lobe.weight = 0.0f;
        }
        return pdfsim_temporal_merge(fx.current, flat_surface(glm::vec3(0.0f)), fx.history, fx.input, pdfsim_uint2(4u, 4u), p);
    };
    for (const Gate& g : gates)
    {
        PdfsimParams p = base_params();
        p.visibility_change_factor = 0.0f;
        p.visibility_reuse = 1u;
        const PdfsimTemporalResult r = merge_with(p, g.estimator_weight, g.dark_lobe);
        INFO(g.name << ": count " << r.lobe.count << ", weight " << r.lobe.weight << ", rays " << r.shadow_rays);
        CHECK(r.shadow_rays == g.expect_rays);
        CHECK(state().conservative_rays == int(g.expect_rays));
        CHECK(std::fabs(double(r.lobe.count) - g.expect_count) <= 1e-6 * g.expect_count);
        CHECK(std::fabs(double(r.lobe.weight) - g.expect_weight) <= 1e-6 * std::max(1.0, g.expect_weight));
    }
    reset_state();
}

// ---------------------------------------------------------------------------------------------
// Temporal merge: the dark-history test (params.h PDFSIM_VISIBILITY_REUSE_DARK_HISTORY). This
// frame's sample was occluded (current W 0, estimator weight 0) and the lobe has seen no light
// (weight 0, count 10); the history holds a sample with W 1 and target 1, M 5, capped at
// history_cap 4 x 1 = 4. The bridge answers every shadow ray with `visible`. Expected, by hand from
// the 1/M formula: history kept, W = (0 x 1 + 1 x 1 x 4) / (1 x (1 + 4)) = 0.8 with its light;
// history occluded now and tested, W = 0 (nothing of it is merged). The test runs (one ray, counted
// and seen by the bridge) only under a lobe heuristic with DARK_HISTORY, or any heuristic with
// DARK_HISTORY_ALL; not with ON, a lit lobe, a visible own sample, a history W of 0, or bias
// correction (whose own ray on the kept sample does the job: one ray, not two). Mutations caught
// (see the report): the drop removed (W 0.8), the heuristic gate removed (geometric tests), the
// lobe gate removed (a ray on the lit lobe), the ray not counted.
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: the temporal merge drops an occluded history sample from a pixel that has seen no light", "[stages][cpu]")
{
    reset_state();
    struct Case
    {
        const char* name;
        pdfsim_uint heuristic, visibility_reuse, bias_correction, normalization;
        bool visible_now, lit_lobe;
        float estimator_weight, history_w;
        double expect_w;
        pdfsim_uint expect_rays;
    };
    const pdfsim_uint H = PDFSIM_HEURISTIC_HYBRID, S = PDFSIM_HEURISTIC_SIMILARITY, G = PDFSIM_HEURISTIC_GEOMETRIC;
    const pdfsim_uint DH = PDFSIM_VISIBILITY_REUSE_DARK_HISTORY, ALL = PDFSIM_VISIBILITY_REUSE_DARK_HISTORY_ALL;
    const pdfsim_uint OFF = PDFSIM_BIAS_CORRECTION_OFF, INV_M = PDFSIM_NORMALIZATION_INV_M;
    const Case cases[] = {
        {"hybrid, occluded now", H, DH, OFF, INV_M, false, false, 0.0f, 1.0f, 0.0, 1u},
        {"hybrid, visible now", H, DH, OFF, INV_M, true, false, 0.0f, 1.0f, 0.8, 1u},
        {"similarity, occluded now", S, DH, OFF, INV_M, false, false, 0.0f, 1.0f, 0.0, 1u},
        {"geometric, DARK_HISTORY (lobe heuristics only)", G, DH, OFF, INV_M, false, false, 0.0f, 1.0f, 0.8, 0u},
        {"geometric, DARK_HISTORY_ALL, occluded now", G, ALL, OFF, INV_M, false, false, 0.0f, 1.0f, 0.0, 1u},
        {"hybrid, ON (the talk's)", H, PDFSIM_VISIBILITY_REUSE_ON, OFF, INV_M, false, false, 0.0f, 1.0f, 0.8, 0u},
        {"hybrid, lit lobe", H, DH, OFF, INV_M, false, true, 0.0f, 1.0f, 0.8, 0u},
        {"hybrid, own sample visible", H, DH, OFF, INV_M, false, false, 1.0f, 1.0f, 0.8, 0u},
        {"hybrid, history W 0", H, DH, OFF, INV_M, false, false, 0.0f, 0.0f, 0.0, 0u},
        {"hybrid, ray traced correction", H, DH, PDFSIM_BIAS_CORRECTION_RAY_TRACED, INV_M, false, false, 0.0f, 1.0f, 0.0, 1u},
    };
    for (const Case& c : cases)
    {
        state().visible = c.visible_now;
        state().conservative_rays = 0;
        PdfsimParams p = base_params();
        p.moving_light_lambda = 0.0f;
        p.heuristic = c.heuristic;
        p.visibility_reuse = c.visibility_reuse;
        p.bias_correction = c.bias_correction;
        p.normalization = c.normalization;
        MergeFixture fx = merge_fixture(c.history_w);
        fx.current.W = 0.0f;
        fx.input.estimator_weight = c.estimator_weight;
        if (!c.lit_lobe)
        {
            fx.history.lobe.mean = glm::vec3(0.0f);
            fx.history.lobe.weight = 0.0f;
        }
        const PdfsimTemporalResult r =
            pdfsim_temporal_merge(fx.current, flat_surface(glm::vec3(0.0f)), fx.history, fx.input, pdfsim_uint2(4u, 4u), p);
        INFO(c.name << ": W " << r.reservoir.W << " (expected " << c.expect_w << "), light " << r.reservoir.light_id
                    << ", shadow_rays " << r.shadow_rays << ", bridge rays " << state().conservative_rays << " (expected "
                    << c.expect_rays << ")");
        CHECK(std::fabs(double(r.reservoir.W) - c.expect_w) <= 1e-6);
        if (c.expect_w > 0.0) CHECK(r.reservoir.light_id == 101u);
        CHECK(r.shadow_rays == c.expect_rays);
        CHECK(state().conservative_rays == int(c.expect_rays));
    }
    // The pairwise normalization drops the same sample: with it kept, W > 0; dropped, W = 0.
    for (bool visible : {false, true})
    {
        state().visible = visible;
        state().conservative_rays = 0;
        PdfsimParams p = base_params();
        p.moving_light_lambda = 0.0f;
        p.normalization = PDFSIM_NORMALIZATION_PAIRWISE;
        MergeFixture fx = merge_fixture(1.0f);
        fx.current.W = 0.0f;
        fx.history.lobe.mean = glm::vec3(0.0f);
        fx.history.lobe.weight = 0.0f;
        const PdfsimTemporalResult r =
            pdfsim_temporal_merge(fx.current, flat_surface(glm::vec3(0.0f)), fx.history, fx.input, pdfsim_uint2(4u, 4u), p);
        INFO("pairwise, history visible now: " << visible << ", W " << r.reservoir.W);
        CHECK(r.shadow_rays == 1u);
        if (visible) CHECK(r.reservoir.W > 0.0f);
        else CHECK(r.reservoir.W == 0.0f);
    }
    reset_state();
}

// ---------------------------------------------------------------------------------------------
// Temporal merge: the history rise (params.h history_rise_ratio r). All targets are 1, so a
// sample's contribution p^ W is its W. This frame's reservoir has W 1 (visible) and M 1; the
// history has M 5, capped first at history_cap 4 x 1 = 4. Where 1 > r x history W (visibility
// reuse on, 1/M, bias correction off), the history's M is capped again at r x 1. Expected,
// computed by hand from the 1/M formula: M_out = 1 + M_h and W_out = (1 x 1 + W_h x M_h) / M_out.
// Cases: r 2 with history W 0.4 (rises: M_h 2, M 3, W 0.6), 0.6 (no: M 5, W 0.68), 0 (occluded
// every frame: M 3, W 1/3); r 1 with W 0.9 (M_h 1: M 2, W 0.95); r 0 (off: M 5, W 0.52); this
// frame's sample occluded (W 0: never rises, M 5); no visibility reuse or bias correction on
// (never rises: M 5); history W 0.5 (1 = r x 0.5: the comparison is strict, no rise); current M 2
// and 0.5 (the caps scale with max(current M, 1)). The pairwise normalizations (unbiased, so they ignore the rule) must give
// the same reservoir with r 2 as with r 0. Mutations caught: the rule dropped (M 5 where 3 is
// expected), the comparison reversed (W 0.6 rises), >= for > (W 0.5 rises), the cap at r alone or
// at r x the current M without max(., 1) (current M 2 or 0.5 differ), at r x the history's M (M 5),
// applied in an unbiased mode or without visibility reuse (M 3).
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: the history rise caps a darker history's M where this frame's sample is brighter", "[stages][cpu]")
{
    reset_state();
    struct Case
    {
        const char* name;
        float rise, history_w, current_w;
        pdfsim_uint visibility_reuse, bias_correction;
        double expect_m, expect_w;  // expect_w < 0: not checked (the bias correction's 1/Z decides it)
        float current_m = 1.0f;
    };
    const Case cases[] = {
        {"r 2, history W 0.4", 2.0f, 0.4f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 3.0, 0.6},
        {"r 2, history W 0.6", 2.0f, 0.6f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 5.0, (1.0 + 0.6 * 4.0) / 5.0},
        {"r 2, history W 0 (occluded)", 2.0f, 0.0f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 3.0, 1.0 / 3.0},
        {"r 1, history W 0.9", 1.0f, 0.9f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 2.0, 0.95},
        {"r 0 (off), history W 0.4", 0.0f, 0.4f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 5.0, (1.0 + 0.4 * 4.0) / 5.0},
        {"r 2, current sample occluded", 2.0f, 0.4f, 0.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 5.0, 0.4 * 4.0 / 5.0},
        {"r 2, no visibility reuse", 2.0f, 0.4f, 1.0f, 0u, PDFSIM_BIAS_CORRECTION_OFF, 5.0, (1.0 + 0.4 * 4.0) / 5.0},
        {"r 2, bias correction ray traced", 2.0f, 0.4f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_RAY_TRACED, 5.0, -1.0},
        {"r 2, history W 0.5 (equal: no rise)", 2.0f, 0.5f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 5.0, (1.0 + 0.5 * 4.0) / 5.0},
        // Current M 2: history cap 8 keeps M_h 5; 2 x 1 > 2 x 0.4 rises to r x 2 = 4: M 6, W (2 + 1.6) / 6.
        {"r 2, current M 2", 2.0f, 0.4f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 6.0, 0.6, 2.0f},
        // Current M 0.5: both caps use max(M, 1): history cap 4, rise r x 1 = 2: M 2.5, W (0.5 + 0.8) / 2.5.
        {"r 2, current M 0.5", 2.0f, 0.4f, 1.0f, 1u, PDFSIM_BIAS_CORRECTION_OFF, 2.5, 0.52, 0.5f},
    };
    auto merge = [](const Case& c, pdfsim_uint norm, float rise) {
        state().visible = true;
        PdfsimParams p = base_params();
        p.moving_light_lambda = 0.0f;
        p.normalization = norm;
        p.history_rise_ratio = rise;
        p.visibility_reuse = c.visibility_reuse;
        p.bias_correction = c.bias_correction;
        MergeFixture fx = merge_fixture(c.history_w);
        fx.current.W = c.current_w;
        fx.current.M = c.current_m;
        return pdfsim_temporal_merge(fx.current, flat_surface(glm::vec3(0.0f)), fx.history, fx.input, pdfsim_uint2(4u, 4u), p);
    };
    for (const Case& c : cases)
    {
        const PdfsimTemporalResult r = merge(c, PDFSIM_NORMALIZATION_INV_M, c.rise);
        INFO(c.name << " (1/M): M " << r.reservoir.M << " (expected " << c.expect_m << "), W " << r.reservoir.W << " (expected "
                    << c.expect_w << ")");
        CHECK(r.reservoir.M == Approx(c.expect_m));
        if (c.expect_w >= 0.0) CHECK(r.reservoir.W == Approx(c.expect_w).margin(1e-7));
        for (pdfsim_uint norm : {PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
        {
            const PdfsimTemporalResult on = merge(c, norm, c.rise), off = merge(c, norm, 0.0f);
            INFO(c.name << " (normalization " << norm << "): M " << on.reservoir.M << " W " << on.reservoir.W
                        << "; without the rise M " << off.reservoir.M << " W " << off.reservoir.W);
            CHECK(on.reservoir.M == off.reservoir.M);
            CHECK(on.reservoir.W == off.reservoir.W);
            CHECK(on.reservoir.light_id == off.reservoir.light_id);
        }
    }
    reset_state();
}

// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: Lin gating measures the connection from this pixel's surface", "[stages][cpu]")
{
    reset_state();
    const glm::vec3 centre_pos(0.0f, 0.0f, 0.0f), neighbour_pos(0.0f, 3.0f, 0.0f);
    const pdfsim_uint2 pixel(32u, 32u);
    state().surface = [&](pdfsim_int2 q, bool, PdfsimBridgeSurface& out) {
        out = flat_surface(q.x == int(pixel.x) && q.y == int(pixel.y) ? centre_pos : neighbour_pos);
        return true;
    };
    state().reservoir = unit_light_reservoir;
    for (pdfsim_uint norm : {PDFSIM_NORMALIZATION_INV_M, PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
        for (int near_this : {1, 0})
        {
            const glm::vec3 light = (near_this ? centre_pos : neighbour_pos) + glm::vec3(0.0f, 0.0f, 0.05f);
            state().light_point = [&](pdfsim_uint, pdfsim_float2, bool) { return light; };
            PdfsimParams p = base_params();
            p.heuristic = PDFSIM_HEURISTIC_LIN;
            p.normalization = norm;
            p.spatial_samples = 4u;
            p.spatial_radius = 4.0f;
            PdfsimReservoir canonical = pdfsim_reservoir_empty();
            canonical.M = 1.0f;
            const PdfsimSpatialResult r =
                pdfsim_spatial_resampling(canonical, flat_surface(centre_pos), pdfsim_lobe_state_reset(), pixel, p);
            INFO("normalization " << norm << ", light sample " << (near_this ? "0.05 from this surface, 3 from the neighbour's"
                                                                            : "0.05 from the neighbour's surface, 3 from this one")
                                  << ": merged light " << r.reservoir.light_id << " W " << r.reservoir.W);
            if (near_this)
                CHECK_FALSE(pdfsim_reservoir_has_sample(r.reservoir));
            else
            {
                CHECK(pdfsim_reservoir_has_sample(r.reservoir));
                CHECK(r.reservoir.light_id == 7u);
            }
        }
}

// ---------------------------------------------------------------------------------------------
// Spatial merge with PDFSIM_HEURISTIC_GEOMETRIC, both sides of both tests: a neighbour whose normal
// is 0.002 rad inside / outside the normal threshold's cone (tilted either way), and whose depth is
// 0.02 % inside / outside the relative threshold, nearer or farther (boundaries in double:
// d (1 - t) nearer, d / (1 - t) farther). Non-default thresholds (cosine 0.9, depth 0.05) and the
// defaults (0.5, 0.1), so passing the thresholds in the wrong order or reading the wrong field is
// caught. Observable: the merged reservoir holds the neighbour's sample iff it was accepted.
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: the spatial geometric test accepts inside and rejects outside both thresholds", "[stages][cpu]")
{
    reset_state();
    const pdfsim_uint2 pixel(32u, 32u);
    const float d0 = 5.0f;
    PdfsimBridgeSurface neighbour = flat_surface(glm::vec3(0.0f), d0);
    state().surface = [&](pdfsim_int2 q, bool, PdfsimBridgeSurface& out) {
        out = (q.x == int(pixel.x) && q.y == int(pixel.y)) ? flat_surface(glm::vec3(0.0f), d0) : neighbour;
        return true;
    };
    state().reservoir = unit_light_reservoir;
    struct Thresholds
    {
        float normal, depth;
    };
    int checked = 0;
    for (const Thresholds th : {Thresholds{0.9f, 0.05f}, Thresholds{0.5f, 0.1f}})
    {
        const double cone = std::acos(double(th.normal));
        struct Probe
        {
            const char* what;
            glm::vec3 normal;
            float depth;
            bool accept;
        };
        std::vector<Probe> probes;
        for (double sign : {1.0, -1.0})
            for (int inside : {1, 0})
            {
                const double a = sign * (cone + (inside ? -0.002 : 0.002));
                probes.push_back({inside ? "normal inside" : "normal outside",
                                  glm::vec3(float(std::sin(a)), 0.0f, float(std::cos(a))), d0, inside != 0});
            }
        const double t = th.depth;
        for (int inside : {1, 0})
        {
            const double m = inside ? 1.0 : -1.0;
            probes.push_back({inside ? "nearer, inside" : "nearer, outside", glm::vec3(0, 0, 1),
                              float(d0 * (1.0 - t) * (1.0 + 2e-4 * m)), inside != 0});
            probes.push_back({inside ? "farther, inside" : "farther, outside", glm::vec3(0, 0, 1),
                              float(d0 / (1.0 - t) * (1.0 - 2e-4 * m)), inside != 0});
        }
        for (const Probe& pr : probes)
        {
            neighbour = flat_surface(glm::vec3(0.0f), pr.depth);
            neighbour.normal = pr.normal;
            PdfsimParams p = base_params();
            p.heuristic = PDFSIM_HEURISTIC_GEOMETRIC;
            p.normal_threshold = th.normal;
            p.depth_threshold = th.depth;
            p.spatial_samples = 4u;
            p.spatial_radius = 4.0f;
            PdfsimReservoir canonical = pdfsim_reservoir_empty();
            canonical.M = 1.0f;
            const PdfsimSpatialResult r =
                pdfsim_spatial_resampling(canonical, flat_surface(glm::vec3(0.0f), d0), pdfsim_lobe_state_reset(), pixel, p);
            INFO("thresholds (" << th.normal << ", " << th.depth << "), " << pr.what << ": neighbour normal (" << pr.normal.x << ", "
                                << pr.normal.z << ") depth " << pr.depth << " vs " << d0);
            CHECK(pdfsim_reservoir_has_sample(r.reservoir) == pr.accept);
            CHECK(r.neighbors_used == (pr.accept ? p.spatial_samples : 0u));
            ++checked;
        }
    }
    std::printf("[stage contracts] spatial geometric test: %d probes on both sides of both thresholds\n", checked);
}

// ---------------------------------------------------------------------------------------------
// pdfsim_spatial_offset: neighbour j of k sits at radius R sqrt((j + 0.5) / k) (spatial_resampling.h),
// i.e. the k neighbours are spread uniformly over the disk's area. Test: with R = 1000 (rounding
// to pixels moves a radius by at most 0.71 px) and 4000 random rotations per k in {4, 8, 16}, the
// squared radii |offset|^2 / R^2 of all offsets against the uniform distribution on [0, 1] in k
// equal-area rings (each ring must hold exactly its share: the spiral is stratified, so any
// deviation is a wrong radius, not noise) and the angles in 8 sectors (Pearson chi-square with 7
// dof below its 1e-6 critical value: the rotations are random). Also each offset's radius against
// the formula within the rounding. Mutation caught: the sqrt dropped (radius R (j + 0.5) / k).
// ---------------------------------------------------------------------------------------------
TEST_CASE("stage contracts: spatial offsets are uniform over the disk's area", "[stages][cpu]")
{
    std::uint64_t s = 0x0ff5e7ull;
    auto uniform = [&]() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return double(s >> 40) / double(1ull << 24);
    };
    const double R = 1000.0, pi = 3.14159265358979323846;
    for (pdfsim_uint k : {4u, 8u, 16u})
    {
        const int rotations = 4000;
        std::vector<double> ring(k, 0.0), sector(8, 0.0);
        double worst = 0.0;
        for (int n = 0; n < rotations; ++n)
        {
            const float rot = float(uniform());
            for (pdfsim_uint j = 0; j < k; ++j)
            {
                const pdfsim_int2 o = pdfsim_spatial_offset(j, k, float(R), rot);
                const double r = std::sqrt(double(o.x) * o.x + double(o.y) * o.y);
                worst = std::max(worst, std::fabs(r - R * std::sqrt((j + 0.5) / k)));
                const double u = std::min(r * r / (R * R), 1.0 - 1e-12);  // uniform on [0, 1] for area-uniform points
                ring[std::size_t(u * k)] += 1.0;
                double ang = std::atan2(double(o.y), double(o.x));
                if (ang < 0.0) ang += 2.0 * pi;
                sector[std::min<std::size_t>(7u, std::size_t(ang / (2.0 * pi) * 8.0))] += 1.0;
            }
        }
        INFO("k = " << k);
        for (pdfsim_uint b = 0; b < k; ++b)
        {
            INFO("equal-area ring " << b << " holds " << ring[b] << " of " << rotations * int(k) << " offsets");
            CHECK(ring[b] == double(rotations));
        }
        double chi = 0.0;
        const double e = rotations * double(k) / 8.0;
        for (double c : sector) chi += (c - e) * (c - e) / e;
        INFO("angle sectors: chi-square " << chi << ", critical " << chi2_critical(7, 1e-6));
        CHECK(chi < chi2_critical(7, 1e-6));
        INFO("worst |radius - R sqrt((j + 0.5) / k)| = " << worst << " px");
        CHECK(worst <= 0.75);
        std::printf("[stage contracts] spatial offsets k = %u: rings exact, angle chi-square %.3g, worst radius error %.3f px\n", k,
                    chi, worst);
    }
}

TEST_CASE("stage contracts: a soft acceptance below the floor counts as a rejection in the merges", "[stages][cpu]")
{
    // PDFSIM_ACCEPTANCE_FLOOR (spatial_resampling.h): under 1/M and soft pairwise MIS a weight
    // below it gives confidence 0 (the neighbour is skipped like a rejected one); at and above it
    // the confidence is a * m; hard pairwise keeps its own threshold (0.5) and is unchanged.
    // Mutation tried: the floor's line removed (4 checks red).
    const float m = 4.0f;
    REQUIRE(PDFSIM_ACCEPTANCE_FLOOR == 0.001f);
    for (pdfsim_uint norm : {PDFSIM_NORMALIZATION_INV_M, PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
    {
        INFO("normalization " << norm);
        CHECK(pdfsim_effective_confidence(0.0009f, m, norm) == 0.0f);
        CHECK(pdfsim_effective_confidence(1e-20f, m, norm) == 0.0f);
        CHECK(pdfsim_effective_confidence(0.001f, m, norm) == Approx(0.004f).epsilon(1e-6));
        CHECK(pdfsim_effective_confidence(0.0011f, m, norm) == Approx(0.0044f).epsilon(1e-6));
        CHECK(pdfsim_effective_confidence(0.3f, m, norm) == Approx(1.2f).epsilon(1e-6));
        CHECK(pdfsim_effective_confidence(1.0f, m, norm) == m);
    }
    CHECK(pdfsim_effective_confidence(0.0009f, m, PDFSIM_NORMALIZATION_PAIRWISE) == 0.0f);
    CHECK(pdfsim_effective_confidence(0.49f, m, PDFSIM_NORMALIZATION_PAIRWISE) == 0.0f);
    CHECK(pdfsim_effective_confidence(0.5f, m, PDFSIM_NORMALIZATION_PAIRWISE) == m);
    // The 0/1 tests: 0 stays 0 and 1 keeps the whole confidence in every mode.
    for (pdfsim_uint norm : {PDFSIM_NORMALIZATION_INV_M, PDFSIM_NORMALIZATION_PAIRWISE, PDFSIM_NORMALIZATION_PAIRWISE_SOFT})
    {
        CHECK(pdfsim_effective_confidence(0.0f, m, norm) == 0.0f);
        CHECK(pdfsim_effective_confidence(1.0f, m, norm) == m);
    }
}

// The spatial stage with the similarity: a neighbour whose acceptance S^beta lies in (0, floor)
// is not used (neighbors_used 0, the empty canonical stays empty), while the same neighbour with a
// smaller beta, accepted above the floor, is used by every slot. The acceptance itself is read from
// the stage's acceptance_sum, so the test checks the stage's skip, whatever S^beta's value.
// Mutation tried: the floor's line removed (the first case uses all 4 neighbours, red).
TEST_CASE("stage contracts: the spatial stage skips neighbours accepted below the floor", "[stages][cpu]")
{
    reset_state();
    const pdfsim_uint2 pixel(32u, 32u);
    state().surface = [](pdfsim_int2, bool, PdfsimBridgeSurface& out) {
        out = flat_surface(glm::vec3(0.0f), 5.0f);
        return true;
    };
    state().reservoir = unit_light_reservoir;
    // Lobes 40 degrees apart, both fairly sharp (|mean| 0.9, many frames).
    const float c = float(std::cos(40.0 * 3.14159265358979323846 / 180.0)), s = float(std::sin(40.0 * 3.14159265358979323846 / 180.0));
    state().lobe = [&](pdfsim_int2, PdfsimLobeState& l) {
        l.mean = 0.9f * glm::vec3(s, 0.0f, c);
        l.weight = 20.0f;
        l.count = 20.0f;
        return true;
    };
    PdfsimLobeState own;
    own.mean = glm::vec3(0.0f, 0.0f, 0.9f);
    own.weight = 20.0f;
    own.count = 20.0f;
    PdfsimReservoir canonical = pdfsim_reservoir_empty();
    canonical.M = 1.0f;
    PdfsimParams p = base_params();
    p.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
    p.spatial_samples = 4u;
    p.spatial_radius = 4.0f;
    int below_seen = 0, above_seen = 0;
    for (float beta : {30.0f, 3.0f, 0.3f, 0.03f})
    {
        p.vmf_beta = beta;
        const PdfsimSpatialResult r = pdfsim_spatial_resampling(canonical, flat_surface(glm::vec3(0.0f), 5.0f), own, pixel, p);
        const double a = r.acceptance_sum / double(p.spatial_samples);  // every neighbour has the same lobe
        INFO("beta " << beta << ": acceptance " << a << ", neighbours used " << r.neighbors_used);
        REQUIRE(a >= 0.0);
        if (a > 0.0 && a < double(PDFSIM_ACCEPTANCE_FLOOR))
        {
            ++below_seen;
            CHECK(r.neighbors_used == 0u);
            CHECK_FALSE(pdfsim_reservoir_has_sample(r.reservoir));
        }
        else if (a >= 2.0 * double(PDFSIM_ACCEPTANCE_FLOOR))
        {
            ++above_seen;
            CHECK(r.neighbors_used == p.spatial_samples);
            CHECK(pdfsim_reservoir_has_sample(r.reservoir));
        }
    }
    // The lobes must have given both cases (else the test would check nothing).
    CHECK(below_seen >= 1);
    CHECK(above_seen >= 1);
}
