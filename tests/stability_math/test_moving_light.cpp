// tests/stability_math/test_moving_light.cpp - failure mode 4 of docs/failure_modes.md: when a
// light moves, the lobe lags behind it for about estimator_cap frames, unless the moving-light
// reduction (pdfsim_moving_light_factor, applied by pdfsim_temporal_merge through
// pdfsim_lobe_state_reduce) shortens the history.
//
// A pixel at the origin sees one point light at distance 10. Its estimator is converged on the
// light's direction d0 (100 frames); then the light jumps to d1 at an angle of 5, 20 or 60
// degrees and stays there. Each frame runs the SDK's pdfsim_temporal_merge through a small
// bridge (the light's previous and current pose), with moving_light_lambda = 0 and at its default
// (1000). Counted: the frames until the lobe axis is within 1 degree of d1. Expected: the
// estimator's update rule written here in double (the recurrence of docs/math.md s.7 with the
// reduction of the same section), and for lambda = 0 also its closed form: after k frames the
// mean is a d0 + (1 - a) d1 with a = (20/21)^k. Also run with the 4-byte state stored between
// frames, as the samples store it. Print the table with PDFSIM_TEST_VERBOSE=1.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <string>

#include "stability_code.hpp"
#include "stability_reference.hpp"

namespace stabmath_bridge {
using namespace pdfsim;

struct PdfsimBridgeSurface
{
    glm::vec3 position;
    glm::vec3 normal;
    float depth;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

// The light's position in the current and in the previous frame.
struct Light
{
    glm::vec3 now{0.0f, 0.0f, 10.0f};
    glm::vec3 before{0.0f, 0.0f, 10.0f};
};
Light& light()
{
    static Light l;
    return l;
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2, pdfsim_bool, PdfsimBridgeSurface& s)
{
    s.position = glm::vec3(0.0f);
    s.normal = glm::vec3(0.0f, 0.0f, 1.0f);
    s.depth = 5.0f;
    return true;
}
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface s)
{
    PdfsimSurfaceInfo i;
    i.normal = s.normal;
    i.linear_depth = s.depth;
    i.roughness = 0.5f;
    i.albedo_luminance = 0.5f;
    return i;
}
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3, pdfsim_uint& id, pdfsim_float2& uv, pdfsim_float& pdf)
{
    id = 0u;
    uv = pdfsim_float2(0.5f);
    pdf = 1.0f;
    return true;
}
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2, pdfsim_bool) { return 1.0f; }
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface s, pdfsim_uint, pdfsim_float2, pdfsim_bool previous_frame)
{
    return (previous_frame ? light().before : light().now) - s.position;
}
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2) { return true; }
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2, pdfsim_bool) { return true; }
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2, PdfsimReservoir& r)
{
    r = pdfsim_reservoir_empty();
    return false;
}
pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2, PdfsimLobeState& l)
{
    l = pdfsim_lobe_state_reset();
    return false;
}
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface) { return pdfsim_float3(0.0f); }
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2, PdfsimReservoir& r, PdfsimLobeState& l)
{
    r = pdfsim_reservoir_empty();
    l = pdfsim_lobe_state_reset();
    return false;
}

// A reservoir holding the light's one sample.
PdfsimReservoir light_reservoir(float m)
{
    PdfsimReservoir r = pdfsim_reservoir_empty();
    r.light_id = 0u;
    r.light_uv = pdfsim_float2(0.5f);
    r.target = 1.0f;
    r.weight_sum = 1.0f;
    r.W = 1.0f;
    r.M = m;
    return r;
}

// One frame of the temporal stage at the pixel: this frame's reservoir and estimator sample
// (the light, visible) merged with the history.
PdfsimLobeState frame(PdfsimLobeState history_lobe, const PdfsimParams& p)
{
    PdfsimBridgeSurface s;
    pdfsim_bridge_load_surface(pdfsim_int2(0), false, s);
    PdfsimTemporalHistory h;
    h.found = true;
    h.pixel = pdfsim_int2(0);
    h.surface = s;
    h.reservoir = light_reservoir(20.0f);
    h.lobe = history_lobe;
    h.surfaces_loaded = 1u;
    PdfsimTemporalInput in;
    in.history_valid = true;
    in.estimator_dir = glm::normalize(light().now);
    in.estimator_weight = 1.0f;
    return pdfsim_temporal_merge(light_reservoir(1.0f), s, h, in, pdfsim_uint2(3u, 4u), p).lobe;
}

}  // namespace stabmath_bridge

namespace {

using stabref::D3;
constexpr double kTolDeg = 1.0;  // "caught up": the lobe axis within this of d1
constexpr int kMaxFrames = 400;

// Frames after the jump until the axis is within kTolDeg of d1, by the code (-1: not within
// kMaxFrames); *residual_deg: the axis error after kMaxFrames frames.
int frames_code(double angle_deg, float lambda, bool packed, double* residual_deg = nullptr)
{
    using namespace stabmath_bridge;
    PdfsimParams p = pdfsim_params_default();
    p.moving_light_lambda = lambda;
    const glm::vec3 d0(0.0f, 0.0f, 10.0f);
    const D3 d1d = stabref::polar(stabref::rad(angle_deg), 0.7) * 10.0;
    const glm::vec3 d1 = stabcode::to_f(d1d);
    auto store = [&](PdfsimLobeState s) {
        return packed ? pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(s, p.vmf_alpha), p.vmf_alpha) : s;
    };
    light().before = light().now = d0;
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    for (int f = 0; f < 100; ++f) s = store(frame(s, p));
    light().now = d1;  // the jump: this frame's previous pose is d0
    int caught_up = -1;
    for (int k = 1; k <= kMaxFrames; ++k)
    {
        s = store(frame(s, p));
        light().before = light().now;
        double err = stabref::deg(stabref::angle(stabcode::to_d(s.mean), d1d));
        if (residual_deg) *residual_deg = err;
        if (err <= kTolDeg && caught_up < 0)
        {
            caught_up = k;
            if (!residual_deg) break;
        }
    }
    return caught_up;
}

// The same by the recurrence in double: converged state (mean d0, weight = count = cap + 1),
// then per frame: the cap, the reduction f = exp(-lambda (1 - cos)) of count and weight (only in
// the frame whose previous pose differs), the running mean with the sample d1.
int frames_recurrence(double angle_deg, double lambda, double* first_factor)
{
    const double cap = 20.0;
    const D3 d0{0, 0, 1};
    const D3 d1 = stabref::polar(stabref::rad(angle_deg), 0.7);
    D3 mean = d0;
    double weight = cap + 1.0, count = cap + 1.0;
    for (int k = 1; k <= kMaxFrames; ++k)
    {
        double f = 1.0;
        if (k == 1 && lambda > 0.0) f = std::exp(-lambda * (1.0 - std::cos(stabref::rad(angle_deg))));
        if (k == 1) *first_factor = f;
        if (count > cap)  // the temporal stage caps first (pdfsim_lobe_state_cap), then reduces
        {
            weight *= cap / count;
            count = cap;
        }
        count *= f;
        weight *= f;
        mean = mean + (d1 - mean) * (1.0 / (weight + 1.0));
        weight += 1.0;
        count += 1.0;
        if (stabref::deg(stabref::angle(mean, d1)) <= kTolDeg) return k;
    }
    return -1;
}

// lambda = 0, closed form: the smallest k with atan(a sin t / (1 - a + a cos t)) <= tol.
int frames_closed_form(double angle_deg)
{
    double t = stabref::rad(angle_deg);
    for (int k = 1; k <= kMaxFrames; ++k)
    {
        double a = std::pow(20.0 / 21.0, k);
        if (stabref::deg(std::atan2(a * std::sin(t), 1.0 - a + a * std::cos(t))) <= kTolDeg) return k;
    }
    return -1;
}

}  // namespace

TEST_CASE("moving light: the reduction shortens the lobe's lag behind a light that jumped", "[stability][moving_light]")
{
    STAB_PRINT("| jump (deg) | lambda = 0: code / recurrence / closed form | 4-byte state (error after %d frames) | "
               "lambda = 1000: reduction factor | code / recurrence | 4-byte state |\n|---|---|---|---|---|---|\n",
               kMaxFrames);
    for (double angle : {5.0, 20.0, 60.0})
    {
        double f_off = 1.0, f_on = 1.0;
        double off_residual = 0.0;
        int off_code = frames_code(angle, 0.0f, false), off_packed = frames_code(angle, 0.0f, true, &off_residual);
        int off_ref = frames_recurrence(angle, 0.0, &f_off), off_closed = frames_closed_form(angle);
        int on_code = frames_code(angle, 1000.0f, false), on_packed = frames_code(angle, 1000.0f, true);
        int on_ref = frames_recurrence(angle, 1000.0, &f_on);
        STAB_PRINT("| %.0f | %d / %d / %d | %s (%.2f deg) | %.3g | %d / %d | %d |\n", angle, off_code, off_ref, off_closed,
                   off_packed < 0 ? "never" : std::to_string(off_packed).c_str(), off_residual, f_on, on_code, on_ref, on_packed);
        INFO("jump " << angle << " deg: lambda 0: " << off_code << " frames (recurrence " << off_ref << ", closed form "
                     << off_closed << "), lambda 1000: " << on_code << " (recurrence " << on_ref << ")");
        CHECK(off_ref == off_closed);
        CHECK(off_code == off_ref);
        CHECK(on_code == on_ref);
        // The reduction shortens the lag, by a factor of at least 4 here.
        CHECK(on_code > 0);
        CHECK(on_code * 4 <= off_code);
        // The 4-byte state with the reduction follows as the float state does.
        CHECK(on_packed == on_code);
        // Without it, the 4-byte state stalls short of d1 (docs/failure_modes.md, "4-byte state
        // stalls"): once the update's step (error / 21) rounds back to the stored axis and
        // sharpness code, the state is a fixed point. Asserted as measured, within the bound of
        // 21 axis cells (2.8e-3 rad each) that the argument gives; if the stall is fixed, this
        // CHECK fails and the doc needs the new numbers.
        CHECK(off_packed == -1);
        CHECK(off_residual > kTolDeg);
        CHECK(off_residual < stabref::deg(21.0 * 2.8e-3));
    }
}

namespace {

// A light that keeps moving: it turns by omega degrees per frame along a great circle. Returns the
// angle between the lobe axis and the light's current direction after `frames` frames (the lag),
// by the code (temporal merge, float state) and by the recurrence in double.
double lag_code(double omega_deg, int frames, float lambda)
{
    using namespace stabmath_bridge;
    PdfsimParams p = pdfsim_params_default();
    p.moving_light_lambda = lambda;
    auto dir = [&](int k) { return stabref::polar(stabref::rad(omega_deg * k), 0.3) * 10.0; };
    light().before = light().now = stabcode::to_f(dir(0));
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    for (int f = 0; f < 100; ++f) s = frame(s, p);  // converged on the start direction
    for (int k = 1; k <= frames; ++k)
    {
        light().now = stabcode::to_f(dir(k));
        s = frame(s, p);
        light().before = light().now;
    }
    return stabref::deg(stabref::angle(stabcode::to_d(s.mean), dir(frames)));
}

double lag_recurrence(double omega_deg, int frames, double lambda, double* count_end)
{
    const double cap = 20.0;
    auto dir = [&](int k) { return stabref::polar(stabref::rad(omega_deg * k), 0.3); };
    D3 mean = dir(0);
    double weight = cap + 1.0, count = cap + 1.0;
    double f = lambda > 0.0 ? std::exp(-lambda * (1.0 - std::cos(stabref::rad(omega_deg)))) : 1.0;
    for (int k = 1; k <= frames; ++k)
    {
        if (count > cap)  // the temporal stage caps first (pdfsim_lobe_state_cap), then reduces
        {
            weight *= cap / count;
            count = cap;
        }
        count *= f;
        weight *= f;
        mean = mean + (dir(k) - mean) * (1.0 / (weight + 1.0));
        weight += 1.0;
        count += 1.0;
    }
    *count_end = count;
    return stabref::deg(stabref::angle(mean, dir(frames)));
}

}  // namespace

TEST_CASE("moving light: steady lag behind a light that keeps moving", "[stability][moving_light]")
{
    STAB_PRINT("| light speed (deg/frame) | lambda = 0: lag code / recurrence (deg) | lambda = 1000: factor per frame | count | lag "
               "code / recurrence (deg) |\n|---|---|---|---|---|\n");
    for (double omega : {0.25, 0.5, 1.0, 2.0, 4.0})
    {
        const int frames = 100;
        double count_off = 0.0, count_on = 0.0;
        double off_code = lag_code(omega, frames, 0.0f), off_ref = lag_recurrence(omega, frames, 0.0, &count_off);
        double on_code = lag_code(omega, frames, 1000.0f), on_ref = lag_recurrence(omega, frames, 1000.0, &count_on);
        double f = std::exp(-1000.0 * (1.0 - std::cos(stabref::rad(omega))));
        STAB_PRINT("| %.2f | %.2f / %.2f | %.3f | %.2f | %.2f / %.2f |\n", omega, off_code, off_ref, f, count_on, on_code, on_ref);
        INFO("omega " << omega << ": lag lambda 0 " << off_code << " (recurrence " << off_ref << "), lambda 1000 " << on_code
                      << " (recurrence " << on_ref << ")");
        CHECK(std::abs(off_code - off_ref) <= 0.02 + 1e-3 * off_ref);
        CHECK(std::abs(on_code - on_ref) <= 0.02 + 1e-3 * on_ref);
        // The stage caps the history before it reduces it, so even a slow light (f close to 1)
        // shortens the lag. (When the reduction came first, a count of 21 shortened by f >= 20/21
        // was cut back to 20 by the cap anyway: no effect below 0.566 degrees per frame.)
        CHECK(on_ref < off_ref);
        CHECK(on_code < off_code);
        if (1.0 / (1.0 - f) < 0.5 * 21.0)  // the steady count 1 / (1 - f) is below half the converged 21
        {
            CHECK(on_ref < 0.5 * off_ref);
            CHECK(on_code < 0.5 * off_code);
        }
    }
}

TEST_CASE("moving light: with an area light's noisy samples the 4-byte state does not stall", "[stability][moving_light]")
{
    // The jump of the first test case with lambda = 0, but the samples are drawn from a spherical
    // light of radius 10 degrees (own sampler, seeded), through pdfsim_lobe_state_update (what the
    // merge runs after a reduction by 1). Measured: the mean axis error to d1 over frames 201-400
    // of 200 runs, float state against the 4-byte state packed and unpacked every frame.
    for (double angle : {5.0, 20.0, 60.0})
    {
        const float alpha = pdfsim::pdfsim_params_default().vmf_alpha;
        double err_packed = 0.0, err_float = 0.0;
        const int runs = 200;
        for (int run = 0; run < runs; ++run)
        {
            stabref::Rng rng(9000 + run);
            const D3 d0{0, 0, 1}, d1 = stabref::polar(stabref::rad(angle), 0.7);
            pdfsim::PdfsimLobeState packed = pdfsim::pdfsim_lobe_state_reset(), plain = packed;
            for (int k = -100; k <= 400; ++k)
            {
                glm::vec3 d = stabcode::to_f(stabref::sample_cap(rng, k <= 0 ? d0 : d1, stabref::rad(10.0)));
                pdfsim::pdfsim_lobe_state_update(plain, d, 1.0f, 20.0f);
                pdfsim::pdfsim_lobe_state_update(packed, d, 1.0f, 20.0f);
                packed = pdfsim::pdfsim_lobe_state_unpack(pdfsim::pdfsim_lobe_state_pack(packed, alpha), alpha);
                if (k > 200)
                {
                    err_packed += stabref::deg(stabref::angle(stabcode::to_d(packed.mean), d1)) / (200.0 * runs);
                    err_float += stabref::deg(stabref::angle(stabcode::to_d(plain.mean), d1)) / (200.0 * runs);
                }
            }
        }
        STAB_PRINT("area light, jump %.0f deg, lambda 0: mean axis error over frames 201-400: 4-byte %.3f deg, float %.3f deg\n",
                   angle, err_packed, err_float);
        INFO("jump " << angle << ": 4-byte " << err_packed << " deg, float " << err_float << " deg");
        CHECK(err_float > 0.5);                 // the estimator's own noise
        CHECK(err_packed < err_float + 0.1);    // no stall beyond it
    }
}
