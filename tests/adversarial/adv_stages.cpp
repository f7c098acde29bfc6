// Adversarial inputs into the three resampling stages through a hostile C++ bridge: every
// pdfsim_bridge_* function returns NaN / Inf / negative / huge / denormal values, zero or NaN
// vectors, reservoirs and lobe states with garbage fields, and fails at random; the stages get
// garbage PdfsimParams, garbage reservoirs and garbage lobe states. Every output must stay in
// its documented range and every stage must call the bridge a bounded number of times.
#include "adv_common.hpp"

#include <algorithm>

namespace adv_bridge {
using namespace pdfsim;

// The engine's surface: a seed for the values derived from it and the heuristics' view.
struct PdfsimBridgeSurface
{
    std::uint64_t seed;
    PdfsimSurfaceInfo info;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

// ---------------------------------------------------------------------------------------
// Bridge state: how hostile the values are, whether they are functions of the inputs (a real
// G-buffer) or fresh random numbers on every call, and how often each function was called.
// ---------------------------------------------------------------------------------------
struct Calls
{
    std::uint32_t load_surface = 0, surface_info = 0, sample_light = 0, target = 0, sample_vector = 0, visible = 0,
                  load_reservoir = 0, load_lobe = 0, visible_conservative = 0, motion_vector = 0, load_history = 0;
    std::uint32_t load_outside_viewport = 0, load_centre = 0;
};
struct State
{
    adv::Rng rng{0xad0301};
    std::uint64_t call_seed = 0;
    bool deterministic = true;
    double hostility = 0.5;  // probability of an adversarial value
    double fail = 0.1;       // probability that a load / sample_light returns false
    pdfsim_uint2 centre{0u, 0u};
    std::uint32_t vw = 0, vh = 0;
    Calls calls;
    // What the temporal stage's history loads return (pdfsim_bridge_load_history) and the motion.
    PdfsimReservoir history{};
    PdfsimLobeState history_lobe{};
    pdfsim_float3 motion{0.0f};
};
State g;

std::uint64_t mix(std::uint64_t h, std::uint64_t v)
{
    h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
    h *= 0xff51afd7ed558ccdull;
    return h ^ (h >> 33);
}
// The generator for one bridge call: a function of (stage call, inputs) when deterministic.
adv::Rng source(std::uint64_t key) { return adv::Rng(g.deterministic ? mix(g.call_seed, key) : g.rng.next()); }
bool hostile(adv::Rng& r) { return r.coin(g.hostility); }

PdfsimSurfaceInfo plausible_info(adv::Rng& r)
{
    PdfsimSurfaceInfo s;
    pdfsim_float3 n(float(0.2 * (r.uniform() - 0.5)), float(0.2 * (r.uniform() - 0.5)), 1.0f);
    s.normal = n * (1.0f / float(adv::len3(n)));
    s.linear_depth = float(10.0 * (1.0 + 0.1 * (r.uniform() - 0.5)));
    s.roughness = float(0.3 + 0.7 * r.uniform());
    s.albedo_luminance = float(0.4 + 0.2 * r.uniform());
    return s;
}
PdfsimBridgeSurface make_surface(adv::Rng& r)
{
    PdfsimBridgeSurface s;
    s.seed = r.next();
    s.info = hostile(r) ? adv::any_surface_info(r) : plausible_info(r);
    return s;
}
float plausible_positive(adv::Rng& r, double lo, double hi)
{
    if (r.coin(0.1)) return 0.0f;
    return adv::log_range(r, lo, hi);
}

// ---------------------------------------------------------------------------------------
// The bridge
// ---------------------------------------------------------------------------------------
pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PdfsimBridgeSurface& surface)
{
    ++g.calls.load_surface;
    if (pixel.x < 0 || pixel.y < 0 || std::uint32_t(pixel.x) >= g.vw || std::uint32_t(pixel.y) >= g.vh) ++g.calls.load_outside_viewport;
    if (std::int64_t(pixel.x) == std::int64_t(std::int32_t(g.centre.x)) && std::int64_t(pixel.y) == std::int64_t(std::int32_t(g.centre.y)))
        ++g.calls.load_centre;
    adv::Rng r = source(mix(mix(1, std::uint32_t(pixel.x)), mix(std::uint32_t(pixel.y), previous_frame)));
    surface = make_surface(r);  // written even when the call fails
    return !r.coin(g.fail);
}

PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface)
{
    ++g.calls.surface_info;
    return surface.info;
}

pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, pdfsim_uint& light_id, pdfsim_float2& light_uv,
                                       pdfsim_float& source_pdf)
{
    ++g.calls.sample_light;
    adv::Rng r = source(mix(mix(2, surface.seed), mix(adv::fbits(u.x), mix(adv::fbits(u.y), adv::fbits(u.z)))));
    bool h = hostile(r);
    light_id = h ? adv::any_uint(r) : r.below(8);
    light_uv = h ? adv::any_vec2(r) : pdfsim_float2(u.y, u.z);
    source_pdf = h ? adv::any_float(r) : plausible_positive(r, -6, 6);
    return !r.coin(g.fail);
}

pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv, pdfsim_bool previous_frame)
{
    ++g.calls.target;
    adv::Rng r = source(mix(mix(3, surface.seed), mix(light_id, mix(adv::fbits(light_uv.x), mix(adv::fbits(light_uv.y), previous_frame)))));
    return hostile(r) ? adv::any_float(r) : plausible_positive(r, -8, 8);
}

pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame)
{
    ++g.calls.sample_vector;
    adv::Rng r = source(mix(mix(4, surface.seed), mix(light_id, mix(adv::fbits(light_uv.x), mix(adv::fbits(light_uv.y), previous_frame)))));
    if (hostile(r)) return adv::any_vec3(r);
    return adv::unit_vec3(r) * adv::log_range(r, -2, 4);
}

pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv)
{
    ++g.calls.visible;
    adv::Rng r = source(mix(mix(5, surface.seed), mix(light_id, mix(adv::fbits(light_uv.x), adv::fbits(light_uv.y)))));
    return r.coin(0.7);
}

pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                               pdfsim_bool previous_frame)
{
    ++g.calls.visible_conservative;
    adv::Rng r = source(mix(mix(6, surface.seed), mix(light_id, mix(adv::fbits(light_uv.x), mix(adv::fbits(light_uv.y), previous_frame)))));
    return r.coin(0.8);
}

pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PdfsimReservoir& reservoir)
{
    ++g.calls.load_reservoir;
    if (pixel.x < 0 || pixel.y < 0 || std::uint32_t(pixel.x) >= g.vw || std::uint32_t(pixel.y) >= g.vh) ++g.calls.load_outside_viewport;
    adv::Rng r = source(mix(mix(6, std::uint32_t(pixel.x)), std::uint32_t(pixel.y)));
    if (hostile(r))
        reservoir = r.coin(0.7) ? adv::garbage_reservoir(r) : adv::valid_reservoir(r);
    else
    {
        reservoir.light_id = r.coin(0.1) ? PDFSIM_INVALID_LIGHT : r.below(8);
        reservoir.light_uv = pdfsim_float2(float(r.uniform()), float(r.uniform()));
        reservoir.target = plausible_positive(r, -8, 8);
        reservoir.weight_sum = 0.0f;
        reservoir.W = plausible_positive(r, -8, 8);
        reservoir.M = float(1 + r.below(20));
    }
    return !r.coin(g.fail);
}

pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PdfsimLobeState& lobe)
{
    ++g.calls.load_lobe;
    adv::Rng r = source(mix(mix(7, std::uint32_t(pixel.x)), std::uint32_t(pixel.y)));
    if (hostile(r)) lobe = adv::garbage_lobe(r);
    else
    {
        lobe.mean = pdfsim_float3(float(0.1 * (r.uniform() - 0.5)), float(0.1 * (r.uniform() - 0.5)), float(0.5 + 0.45 * r.uniform()));
        lobe.weight = adv::log_range(r, -20, 20);
        lobe.count = float(r.uniform() * 30.0);
    }
    return !r.coin(g.fail);
}

pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface)
{
    ++g.calls.motion_vector;
    return g.motion;
}

pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PdfsimReservoir& reservoir, PdfsimLobeState& lobe)
{
    ++g.calls.load_history;
    if (pixel.x < 0 || pixel.y < 0 || std::uint32_t(pixel.x) >= g.vw || std::uint32_t(pixel.y) >= g.vh) ++g.calls.load_outside_viewport;
    adv::Rng r = source(mix(mix(8, std::uint32_t(pixel.x)), std::uint32_t(pixel.y)));
    reservoir = g.history;  // written even when the call fails
    lobe = g.history_lobe;
    return !r.coin(g.fail);
}

}  // namespace adv_bridge

using namespace pdfsim;
using namespace adv_bridge;  // the stage functions and their result structs live in the bridge's namespace
using adv::hx;
using adv::Failures;
using adv_bridge::g;

namespace {

const std::uint64_t kN = adv::count(1000000);

std::string reservoir_problem(const PdfsimReservoir& r)
{
    if (!adv::in01(r.light_uv.x) || !adv::in01(r.light_uv.y)) return "light_uv outside [0, 1]^2";
    if (!adv::nonneg(r.target)) return "target not finite >= 0";
    if (!adv::nonneg(r.weight_sum)) return "weight_sum not finite >= 0";
    if (!adv::nonneg(r.W)) return "W not finite >= 0";
    if (!adv::in_range(r.M, 0.0f, PDFSIM_RESERVOIR_MAX_M)) return "M outside [0, PDFSIM_RESERVOIR_MAX_M]";
    return std::string();
}
std::string lobe_problem(const PdfsimLobeState& s)
{
    if (!adv::fin3(s.mean)) return "mean not finite";
    if (adv::len3(s.mean) > 1.0 + 1e-6) return adv::fmt("|mean| = %.9g > 1", adv::len3(s.mean));
    if (!adv::in_range(s.weight, 0.0f, PDFSIM_LOBE_MAX_WEIGHT)) return "weight out of [0, 4e9]";
    if (!adv::in_range(s.count, 0.0f, PDFSIM_LOBE_MAX_COUNT)) return "count out of [0, 31.75]";
    if (!(s.weight > 0.0f) && !adv::is_zero3(s.mean)) return "weight 0 but mean != 0";
    return std::string();
}

// One stage call's bridge setup.
void begin_call(adv::Rng& rng, const PdfsimParams& p, pdfsim_uint2 pixel)
{
    g.call_seed = rng.next();
    g.deterministic = rng.coin(0.7);
    static const double hostility[] = {0.0, 0.05, 0.3, 1.0};
    g.hostility = hostility[rng.below(4)];
    static const double fail[] = {0.0, 0.1, 0.5, 1.0};
    g.fail = fail[rng.below(4)];
    g.calls = adv_bridge::Calls();
    g.centre = pixel;
    g.vw = p.viewport_width;
    g.vh = p.viewport_height;
}
std::string calls_str()
{
    const auto& c = g.calls;
    return adv::fmt(" calls{load_surface=%u info=%u sample_light=%u target=%u vector=%u visible=%u load_res=%u load_lobe=%u}",
                    c.load_surface, c.surface_info, c.sample_light, c.target, c.sample_vector, c.visible, c.load_reservoir, c.load_lobe);
}
// A pixel inside the (possibly garbage) viewport, kept below 2^30 so pixel + offset cannot
// overflow int32 (pixels near INT_MAX are the subject of their own test case).
pdfsim_uint2 pick_pixel(adv::Rng& rng, const PdfsimParams& p)
{
    auto pick = [&](std::uint32_t extent) -> std::uint32_t {
        std::uint32_t e = std::min<std::uint32_t>(std::max<std::uint32_t>(extent, 1u), 1u << 30);
        switch (rng.below(6))
        {
        case 0: return 0u;
        case 1: return e - 1u;
        case 2: return rng.below(1u << 30);  // possibly outside the viewport
        default: return rng.below(e);
        }
    };
    return pdfsim_uint2(pick(p.viewport_width), pick(p.viewport_height));
}

struct StageChecks
{
    Failures init{"pdfsim_initial_sampling"}, init_empty{"pdfsim_initial_sampling (empty => W = 0)"},
        init_calls{"pdfsim_initial_sampling (bridge calls bounded)"};
    Failures temp{"pdfsim_temporal_resampling"}, temp_garbage{"pdfsim_temporal_resampling (garbage current, history merged)"},
        temp_garbage_dis{"pdfsim_temporal_resampling (garbage current, disoccluded)"},
        temp_empty{"pdfsim_temporal_resampling (empty => W = 0)"}, temp_calls{"pdfsim_temporal_resampling (bridge calls bounded)"};
    Failures spat{"pdfsim_spatial_resampling"}, spat_empty{"pdfsim_spatial_resampling (empty => W = 0)"},
        spat_calls{"pdfsim_spatial_resampling (bridge calls bounded)"};
};

PdfsimInitialResult run_initial(StageChecks& F, adv::Rng& rng, const PdfsimParams& p, pdfsim_uint2 pixel)
{
    begin_call(rng, p, pixel);
    adv::Rng sr(rng.next());
    PdfsimBridgeSurface surface = adv_bridge::make_surface(sr);
    ++F.init.inputs;
    ++F.init_empty.inputs;
    ++F.init_calls.inputs;
    PdfsimInitialResult res = pdfsim_initial_sampling(surface, pixel, p);
    auto in = [&] {
        return " " + hx(p) + adv::fmt(" pixel=(%u,%u) seed=%llx det=%d host=%.2f fail=%.2f", pixel.x, pixel.y,
                                      (unsigned long long)g.call_seed, int(g.deterministic), g.hostility, g.fail) +
               " out=" + hx(res.reservoir) + " dir=" + hx(res.estimator_dir) + " ew=" + hx(res.estimator_weight) + calls_str();
    };
    std::string pr = reservoir_problem(res.reservoir);
    ADV_EXPECT(F.init, pr.empty(), pr + in());
    ADV_EXPECT(F.init, res.reservoir.M == 0.0f || res.reservoir.M == 1.0f, "M not 0/1" + in());
    ADV_EXPECT(F.init, res.reservoir.weight_sum == 0.0f, "weight_sum after finalize" + in());
    ADV_EXPECT(F.init, adv::is_zero3(res.estimator_dir) || adv::is_unit(res.estimator_dir), "estimator_dir not unit/0" + in());
    ADV_EXPECT(F.init, adv::nonneg(res.estimator_weight), "estimator_weight" + in());
    ADV_EXPECT(F.init, res.shadow_rays == g.calls.visible && res.shadow_rays <= 2u, "shadow_rays" + in());
    ADV_EXPECT(F.init_empty, res.reservoir.light_id != PDFSIM_INVALID_LIGHT || res.reservoir.W == 0.0f,
               "an empty reservoir (PDFSIM_INVALID_LIGHT) with W > 0" + in());
    std::uint32_t n = std::min(std::max(p.initial_candidates, 1u), PDFSIM_MAX_INITIAL_CANDIDATES);
    const auto& c = g.calls;
    ADV_EXPECT(F.init_calls,
               c.sample_light == n && c.target <= n && c.visible <= 2u && c.sample_vector <= 1u && c.load_surface == 0u &&
                   c.load_reservoir == 0u && c.load_lobe == 0u,
               "bridge calls" + in());
    return res;
}

PdfsimTemporalResult run_temporal(StageChecks& F, adv::Rng& rng, const PdfsimParams& p, pdfsim_uint2 pixel, PdfsimReservoir current,
                                  bool current_garbage, pdfsim_float3 est_dir, float est_w)
{
    begin_call(rng, p, pixel);
    adv::Rng sr(rng.next());
    PdfsimBridgeSurface surface = adv_bridge::make_surface(sr);
    // The history the bridge hands out at whatever pixel the reprojection chooses.
    switch (rng.below(3))
    {
    case 0: g.history = adv::garbage_reservoir(rng); break;
    case 1: g.history = adv::valid_reservoir(rng); break;
    default:
        g.history = current;
        g.history.M = float(rng.below(400));
        break;
    }
    g.history_lobe = adv::garbage_lobe(rng);
    // Motion: none, sub-pixel to a few pixels, or hostile (NaN, Inf, huge, denormal).
    switch (rng.below(3))
    {
    case 0: g.motion = pdfsim_float3(0.0f); break;
    case 1: g.motion = pdfsim_float3(float(8.0 * (rng.uniform() - 0.5)), float(8.0 * (rng.uniform() - 0.5)), float(rng.uniform() - 0.5)); break;
    default: g.motion = adv::any_vec3(rng); break;
    }
    PdfsimTemporalInput ti;
    ti.history_valid = rng.coin(0.8);
    ti.estimator_dir = rng.coin(0.3) ? adv::any_vec3(rng) : est_dir;
    ti.estimator_weight = rng.coin(0.3) ? adv::any_float(rng) : est_w;
    ++F.temp_empty.inputs;
    ++F.temp_calls.inputs;
    PdfsimTemporalResult res = pdfsim_temporal_resampling(current, surface, ti, pixel, p);
    Failures& F_main = current_garbage ? (res.disoccluded ? F.temp_garbage_dis : F.temp_garbage) : F.temp;
    ++F_main.inputs;
    auto in = [&] {
        return " " + hx(p) + adv::fmt(" pixel=(%u,%u) seed=%llx det=%d host=%.2f fail=%.2f", pixel.x, pixel.y,
                                      (unsigned long long)g.call_seed, int(g.deterministic), g.hostility, g.fail) +
               " current=" + hx(current) + " history=" + hx(g.history) + " history_lobe=" + hx(g.history_lobe) +
               " motion=" + hx(g.motion) +
               adv::fmt(" valid=%d", int(ti.history_valid)) + " est_dir=" + hx(ti.estimator_dir) + " est_w=" + hx(ti.estimator_weight) +
               " out=" + hx(res.reservoir) + " lobe=" + hx(res.lobe) + adv::fmt(" disoccluded=%d", int(res.disoccluded)) + calls_str();
    };
    std::string pr = reservoir_problem(res.reservoir);
    ADV_EXPECT(F_main, pr.empty(), pr + in());
    pr = lobe_problem(res.lobe);
    ADV_EXPECT(F_main, pr.empty(), "lobe: " + pr + in());
    if (!ti.history_valid) ADV_EXPECT(F_main, res.disoccluded, "invalid history not a disocclusion" + in());
    if (res.disoccluded) ADV_EXPECT(F_main, res.lobe.count == 1.0f, "disoccluded lobe not restarted (count != 1)" + in());
    if (!res.disoccluded && !current_garbage)
    {
        // The history's M is capped at history_cap * max(current M, 1) [temporal_resampling.h].
        double mc = pdfsim_sanitize_weight(current.M);
        double bound = mc + double(pdfsim_sanitize_weight(p.history_cap)) * std::max(double(current.M), 1.0);
        ADV_EXPECT(F_main, res.reservoir.M <= bound * (1.0 + 1e-6), "merged M above M_c + history_cap * max(M_c, 1)" + in());
    }
    float cap = pdfsim_clamp_finite(p.estimator_cap, 1.0f, PDFSIM_LOBE_MAX_COUNT - 1.0f);
    ADV_EXPECT(F_main, res.lobe.count >= 1.0f && res.lobe.count <= cap + 1.0f, "lobe count outside [1, cap + 1]" + in());
    // (Only when `current` itself keeps the rule: a disocclusion passes `current` through.)
    bool current_keeps_rule = current.light_id != PDFSIM_INVALID_LIGHT || current.W == 0.0f;
    ADV_EXPECT(F.temp_empty, res.reservoir.light_id != PDFSIM_INVALID_LIGHT || res.reservoir.W == 0.0f || !current_keeps_rule,
               "an empty reservoir (PDFSIM_INVALID_LIGHT) with W > 0" + in());
    const auto& c = g.calls;
    // The reprojection loads at most the (2r+1)^2 window of previous surfaces, r = min(radius, 2),
    // each inside the viewport, and the history once; nothing at all without history.
    const std::uint32_t r = std::min(p.temporal_search_radius, PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS);
    const std::uint32_t window = (2u * r + 1u) * (2u * r + 1u);
    ADV_EXPECT(F.temp_calls,
               c.surface_info <= 1u + window && c.sample_vector <= 2u && c.target <= 4u && c.visible == 0u && c.sample_light == 0u &&
                   c.load_surface <= window && c.motion_vector <= 1u && c.load_history <= 1u && c.load_reservoir == 0u &&
                   c.load_lobe == 0u && c.load_outside_viewport == 0u,
               "bridge calls" + in());
    if (!ti.history_valid)
        ADV_EXPECT(F.temp_calls, c.load_surface == 0u && c.motion_vector == 0u && c.load_history == 0u,
                   "the previous frame was read although history_valid = false" + in());
    if (res.disoccluded)
        ADV_EXPECT(F_main, res.previous_pixel.x == -1 && res.previous_pixel.y == -1, "disoccluded but previous_pixel set" + in());
    else
    {
        ADV_EXPECT(F_main, c.load_history == 1u, "history merged without pdfsim_bridge_load_history" + in());
        ADV_EXPECT(F_main,
                   res.previous_pixel.x >= 0 && res.previous_pixel.y >= 0 && std::uint32_t(res.previous_pixel.x) < p.viewport_width &&
                       std::uint32_t(res.previous_pixel.y) < p.viewport_height,
                   "previous_pixel outside the viewport" + in());
        // Within r pixels (Chebyshev) of floor(pixel + 0.5 + motion), in float as the shader does
        // it (at millions of pixels a double sum can round to the other side of an integer).
        const double cx = std::floor(float(pixel.x) + 0.5f + g.motion.x);
        const double cy = std::floor(float(pixel.y) + 0.5f + g.motion.y);
        if (pixel.x < (1u << 22) && pixel.y < (1u << 22))
            ADV_EXPECT(F_main, std::abs(res.previous_pixel.x - cx) <= r + 0.5 && std::abs(res.previous_pixel.y - cy) <= r + 0.5,
                       "previous_pixel farther than the search radius from the reprojected pixel" + in());
    }
    // Bias correction: at most 2 conservative rays, all counted; without it at most the one ray of
    // the visibility-change test (visibility_change_factor < 1 with visibility reuse) or of the
    // dark-history test (they exclude each other: a lit lobe, a dark one), else none.
    const bool vis_change = pdfsim_clamp_finite(p.visibility_change_factor, 0.0f, 1.0f) < 1.0f && p.visibility_reuse != 0u;
    const bool one_test = vis_change || pdfsim_dark_history_test_active(p);
    ADV_EXPECT(F.temp_calls,
               c.visible_conservative == res.shadow_rays &&
                   res.shadow_rays <= (pdfsim_bias_correction_active(p) ? 2u : (one_test ? 1u : 0u)),
               "bias-correction, visibility-change and dark-history rays" + in());
    return res;
}

PdfsimSpatialResult run_spatial(StageChecks& F, adv::Rng& rng, const PdfsimParams& p, pdfsim_uint2 pixel, PdfsimReservoir canonical,
                                PdfsimLobeState lobe)
{
    begin_call(rng, p, pixel);
    adv::Rng sr(rng.next());
    PdfsimBridgeSurface surface = adv_bridge::make_surface(sr);
    ++F.spat.inputs;
    ++F.spat_empty.inputs;
    ++F.spat_calls.inputs;
    PdfsimSpatialResult res = pdfsim_spatial_resampling(canonical, surface, lobe, pixel, p);
    auto in = [&] {
        return " " + hx(p) + adv::fmt(" pixel=(%u,%u) seed=%llx det=%d host=%.2f fail=%.2f", pixel.x, pixel.y,
                                      (unsigned long long)g.call_seed, int(g.deterministic), g.hostility, g.fail) +
               " canonical=" + hx(canonical) + " lobe=" + hx(lobe) + " out=" + hx(res.reservoir) +
               adv::fmt(" used=%u", res.neighbors_used) + " acceptance_sum=" + hx(res.acceptance_sum) + calls_str();
    };
    std::uint32_t k = std::min(p.spatial_samples, PDFSIM_MAX_SPATIAL_SAMPLES);
    std::string pr = reservoir_problem(res.reservoir);
    ADV_EXPECT(F.spat, pr.empty(), pr + in());
    ADV_EXPECT(F.spat, res.reservoir.weight_sum == 0.0f, "weight_sum after finalize" + in());
    ADV_EXPECT(F.spat, res.neighbors_used <= k, "neighbors_used > k" + in());
    ADV_EXPECT(F.spat, adv::in_range(res.acceptance_sum, 0.0f, float(k)), "acceptance_sum outside [0, k]" + in());
    ADV_EXPECT(F.spat_empty, res.reservoir.light_id != PDFSIM_INVALID_LIGHT || res.reservoir.W == 0.0f,
               "an empty reservoir (PDFSIM_INVALID_LIGHT) with W > 0" + in());
    const auto& c = g.calls;
    ADV_EXPECT(F.spat_calls,
               c.load_surface <= 3u * k && c.load_reservoir <= 2u * k && c.load_lobe <= k && c.surface_info <= 1u + k &&
                   c.sample_vector <= k + 2u && c.target <= 1u + 3u * k && c.visible == 0u && c.sample_light == 0u,
               "bridge calls" + in());
    ADV_EXPECT(F.spat_calls,
               c.visible_conservative == res.shadow_rays && res.shadow_rays <= (pdfsim_bias_correction_active(p) ? k + 1u : 0u),
               "bias-correction rays" + in());
    ADV_EXPECT(F.spat_calls, c.load_outside_viewport == 0u, "a neighbour outside the viewport was loaded" + in());
    ADV_EXPECT(F.spat_calls, c.load_centre == 0u, "the centre pixel was loaded as its own neighbour" + in());
    return res;
}

// Initial sampling, then temporal on its output (or on a garbage / valid reservoir), then
// spatial on the temporal output (or on garbage), each call with its own bridge setup.
void run_chains(StageChecks& F, adv::Rng& rng, std::uint64_t n, std::uint64_t cover[6])
{
    for (std::uint64_t i = 0; i < n; ++i)
    {
        PdfsimParams p = adv::adversarial_params(rng);
        pdfsim_uint2 pixel = pick_pixel(rng, p);
        PdfsimInitialResult ir = run_initial(F, rng, p, pixel);
        std::uint32_t mode = rng.below(4);
        PdfsimReservoir current = ir.reservoir;
        if (mode == 1) current = adv::valid_reservoir(rng);
        if (mode == 2) current = adv::garbage_reservoir(rng);
        PdfsimTemporalResult tr = run_temporal(F, rng, p, pixel, current, mode == 2, ir.estimator_dir, ir.estimator_weight);

        PdfsimReservoir canonical = tr.reservoir;
        PdfsimLobeState lobe = tr.lobe;
        if (rng.coin(0.3)) canonical = adv::garbage_reservoir(rng);
        if (rng.coin(0.3)) lobe = adv::garbage_lobe(rng);
        if (mode == 2) canonical = adv::garbage_reservoir(rng);  // never feed the garbage-current output forward
        PdfsimSpatialResult sp = run_spatial(F, rng, p, pixel, canonical, lobe);

        // Coverage: how often the interesting paths ran.
        cover[0] += pdfsim_reservoir_has_sample(ir.reservoir);
        cover[1] += ir.estimator_weight > 0.0f;
        cover[2] += !tr.disoccluded;
        cover[3] += pdfsim_reservoir_has_sample(tr.reservoir);
        cover[4] += sp.neighbors_used > 0u;
        cover[5] += pdfsim_reservoir_has_sample(sp.reservoir);
    }
}

}  // namespace

TEST_CASE("adversarial: the three stages through a hostile bridge", "[adversarial][stages]")
{
    adv::Rng rng(0xad0302);
    StageChecks F;
    std::uint64_t cover[6] = {};
    run_chains(F, rng, kN, cover);
    std::printf("[adversarial] stage coverage of %llu chains: initial with a sample %llu, estimator weight > 0 %llu, "
                "temporal merged %llu, temporal with a sample %llu, spatial with neighbours %llu, spatial with a sample %llu\n",
                (unsigned long long)kN, (unsigned long long)cover[0], (unsigned long long)cover[1], (unsigned long long)cover[2],
                (unsigned long long)cover[3], (unsigned long long)cover[4], (unsigned long long)cover[5]);
    F.init.report();
    F.init_calls.report();
    F.temp.report();
    F.temp_calls.report();
    F.spat.report();
    F.spat_calls.report();
}

// reservoir.h: light_id is PDFSIM_INVALID_LIGHT "when empty" and W is "0 when empty or
// occluded", so no stage may hand out an empty reservoir with W > 0 (has_sample() hides it,
// but W and target are stored and packed as if it held a sample).
TEST_CASE("adversarial: no stage returns an empty reservoir with W > 0", "[adversarial][stages]")
{
    adv::Rng rng(0xad0306);
    StageChecks F;
    std::uint64_t cover[6] = {};
    run_chains(F, rng, adv::count(1000000) / 10, cover);
    F.init_empty.report();
    F.temp_empty.report();
    F.spat_empty.report();
}

// The temporal stage's `current` comes from the engine (normally initial sampling's output);
// the reservoir contract says every field stays finite and W, M, target >= 0 for any input.
TEST_CASE("adversarial: temporal_resampling with a garbage current reservoir", "[adversarial][stages]")
{
    adv::Rng rng(0xad0303);
    StageChecks F;
    const std::uint64_t n = adv::count(1000000) / 4;
    for (std::uint64_t i = 0; i < n; ++i)
    {
        PdfsimParams p = adv::adversarial_params(rng);
        pdfsim_uint2 pixel = pick_pixel(rng, p);
        run_temporal(F, rng, p, pixel, adv::garbage_reservoir(rng), true, adv::any_vec3(rng), adv::any_float(rng));
    }
    F.temp_garbage.report();
    F.temp_garbage_dis.report();
    F.temp_calls.report();
}

// Pixel coordinates near INT_MAX: pdfsim_int(pixel.x) + offset must not overflow int32 (UB
// in C++; UBSan reports it). The viewport is as large as the uint fields allow.
TEST_CASE("adversarial: spatial_resampling at pixel coordinates near INT_MAX", "[adversarial][stages]")
{
    adv::Rng rng(0xad0304);
    StageChecks F;
    const std::uint64_t n = adv::count(1000000) / 100;
    for (std::uint64_t i = 0; i < n; ++i)
    {
        PdfsimParams p = pdfsim_params_default();
        p.spatial_samples = PDFSIM_MAX_SPATIAL_SAMPLES;
        p.heuristic = PDFSIM_HEURISTIC_NONE;
        p.viewport_width = rng.coin() ? 0xffffffffu : 0x7fffffffu;
        p.viewport_height = rng.coin() ? 0xffffffffu : 0x7fffffffu;
        p.frame_index = rng.u32();
        pdfsim_uint2 pixel(0x7fffffffu - rng.below(8), rng.coin() ? 0x7fffffffu - rng.below(8) : 0x80000000u + rng.below(8));
        run_spatial(F, rng, p, pixel, adv::valid_reservoir(rng), adv::garbage_lobe(rng));
    }
    F.spat.report();
}

TEST_CASE("adversarial: spatial_offset and effective_confidence", "[adversarial][stages]")
{
    adv::Rng rng(0xad0305);
    Failures f_o("pdfsim_spatial_offset"), f_c("pdfsim_effective_confidence");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        ++f_o.inputs;
        std::uint32_t k = (i % 2 == 0) ? rng.below(PDFSIM_MAX_SPATIAL_SAMPLES + 1) : adv::any_uint(rng);
        std::uint32_t j = (i % 4 == 0) ? adv::any_uint(rng) : rng.below(std::max(k, 1u));
        float radius = (i % 2 == 0) ? adv::any_float(rng) : float(1.0 + 63.0 * rng.uniform());
        float rot = (i % 2 == 0) ? adv::any_float(rng) : float(rng.uniform());
        pdfsim_int2 o = pdfsim_spatial_offset(j, k, radius, rot);
        auto in = [&] { return adv::fmt("j=%u k=%u radius=", j, k) + hx(radius) + " rotation=" + hx(rot) + adv::fmt(" got=(%d,%d)", o.x, o.y); };
        ADV_EXPECT(f_o, !(o.x == 0 && o.y == 0), "offset (0, 0)" + in());
        if (j < std::max(k, 1u))
        {
            double rmax = double(pdfsim_clamp_finite(radius, 1.0f, 4096.0f)) * std::sqrt((double(j) + 0.5) / double(std::max(k, 1u)));
            double len = std::sqrt(double(o.x) * o.x + double(o.y) * o.y);
            ADV_EXPECT(f_o, len <= rmax + 1.5, "offset outside the disk" + in());
        }

        ++f_c.inputs;
        float a = adv::any_float(rng), m = adv::any_float(rng);
        std::uint32_t norm = adv::any_uint(rng);
        float c = pdfsim_effective_confidence(a, m, norm);
        ADV_EXPECT(f_c, adv::nonneg(c) && c <= pdfsim_sanitize_weight(m),
                   "a=" + hx(a) + " m=" + hx(m) + adv::fmt(" normalization=%u got=", norm) + hx(c));
    }
    f_o.report();
    f_c.report();
}
