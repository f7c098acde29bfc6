// The temporal pass's reprojection (temporal_resampling.h) on hand-computed cases: the
// reprojected pixel, the temporal test with the expected previous depth, the search order, the
// search through a small hand-built previous G-buffer, and the stage's disocclusion decision with
// its lobe reset. Every expected value is worked out in the comments from the definitions in
// bridge.h and temporal_resampling.h, not taken from the code's output.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <utility>

namespace reprojection_test {
using namespace pdfsim;

struct PdfsimBridgeSurface
{
    glm::vec3 normal;
    float depth;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include <pdfsim/stages.hpp>

// An 8 x 8 previous frame: surface (normal, depth) per pixel, history availability per pixel.
constexpr int kW = 8, kH = 8;
struct Frame
{
    PdfsimBridgeSurface prev[kH][kW];
    bool has_history[kH][kW];
    glm::vec3 motion{0.0f};
    int surface_loads = 0, motion_calls = 0, history_loads = 0;
    glm::ivec2 last_history_pixel{-9, -9};
};
Frame g;

void reset_frame(float depth)
{
    g = Frame();
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x)
        {
            g.prev[y][x] = PdfsimBridgeSurface{glm::vec3(0.0f, 0.0f, 1.0f), depth};
            g.has_history[y][x] = true;
        }
}

pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PdfsimBridgeSurface& surface)
{
    REQUIRE(previous_frame);  // the temporal pass loads only previous-frame surfaces
    ++g.surface_loads;
    REQUIRE(pixel.x >= 0);  // never outside the viewport
    REQUIRE(pixel.y >= 0);
    REQUIRE(pixel.x < kW);
    REQUIRE(pixel.y < kH);
    surface = g.prev[pixel.y][pixel.x];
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
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface, pdfsim_float3, pdfsim_uint& light_id, pdfsim_float2& light_uv,
                                       pdfsim_float& source_pdf)
{
    light_id = PDFSIM_INVALID_LIGHT;
    light_uv = glm::vec2(0.0f);
    source_pdf = 0.0f;
    return false;
}
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2, pdfsim_bool) { return 1.0f; }
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface, pdfsim_uint, pdfsim_float2, pdfsim_bool) { return glm::vec3(0, 0, 1); }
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
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2, PdfsimBridgeSurface)
{
    ++g.motion_calls;
    return g.motion;
}
// History: one sample of light 0 with M = 3, and a lobe state that has seen 5 frames.
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PdfsimReservoir& r, PdfsimLobeState& l)
{
    ++g.history_loads;
    g.last_history_pixel = glm::ivec2(pixel.x, pixel.y);
    r = pdfsim_reservoir_empty();
    r.light_id = 0u;
    r.light_uv = glm::vec2(0.25f, 0.75f);
    r.target = 1.0f;
    r.W = 1.0f;
    r.M = 3.0f;
    l = pdfsim_lobe_state_reset();
    l.mean = glm::vec3(0.0f, 0.0f, 0.8f);
    l.weight = 5.0f;
    l.count = 5.0f;
    return g.has_history[pixel.y][pixel.x];
}

}  // namespace reprojection_test

using namespace reprojection_test;

namespace {
PdfsimParams params(pdfsim_uint radius)
{
    PdfsimParams p = pdfsim_params_default();
    p.viewport_width = kW;
    p.viewport_height = kH;
    p.temporal_search_radius = radius;
    return p;
}
const PdfsimBridgeSurface kCurrent{glm::vec3(0.0f, 0.0f, 1.0f), 4.0f};
const glm::uvec2 kPixel(3u, 3u);
}  // namespace

TEST_CASE("reprojection: pdfsim_reprojected_pixel is floor(pixel + 0.5 + motion)", "[core][reprojection]")
{
    const PdfsimParams p = params(1u);
    glm::ivec2 q;
    // (10 + 0.5 + 0.4, 20 + 0.5 - 0.6) = (10.9, 19.9) -> (10, 19).
    PdfsimParams big = p;
    big.viewport_width = big.viewport_height = 64u;
    CHECK(pdfsim_reprojected_pixel(glm::uvec2(10u, 20u), glm::vec3(0.4f, -0.6f, 0.0f), big, q));
    CHECK(q == glm::ivec2(10, 19));
    // Exactly on the border between two pixels: (3.5 + 0.5) = 4.0 belongs to pixel 4.
    CHECK(pdfsim_reprojected_pixel(kPixel, glm::vec3(0.5f, 0.5f, 0.0f), p, q));
    CHECK(q == glm::ivec2(4, 4));
    // (3.5 - 3.6) = -0.1 -> -1: one pixel outside, still within the search's reach (r + 1 = 2).
    CHECK(pdfsim_reprojected_pixel(kPixel, glm::vec3(-3.6f, 0.0f, 0.0f), p, q));
    CHECK(q == glm::ivec2(-1, 3));
    // (3.5 - 6.0) = -2.5 -> -3: farther than r + 1 = 2 outside with r = 1, reachable with r = 2.
    CHECK_FALSE(pdfsim_reprojected_pixel(kPixel, glm::vec3(-6.0f, 0.0f, 0.0f), p, q));
    CHECK(q == glm::ivec2(-1, -1));
    CHECK(pdfsim_reprojected_pixel(kPixel, glm::vec3(-6.0f, 0.0f, 0.0f), params(2u), q));
    CHECK(q == glm::ivec2(-3, 3));
    // Right edge: 3.5 + 5.6 = 9.1 -> 9 < 8 + 2: reachable; 3.5 + 6.6 = 10.1 -> 10: not.
    CHECK(pdfsim_reprojected_pixel(kPixel, glm::vec3(5.6f, 0.0f, 0.0f), p, q));
    CHECK(q == glm::ivec2(9, 3));
    CHECK_FALSE(pdfsim_reprojected_pixel(kPixel, glm::vec3(6.6f, 0.0f, 0.0f), p, q));
    // Non-finite and huge motion: no history.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    CHECK_FALSE(pdfsim_reprojected_pixel(kPixel, glm::vec3(nan, 0.0f, 0.0f), p, q));
    CHECK_FALSE(pdfsim_reprojected_pixel(kPixel, glm::vec3(0.0f, -inf, 0.0f), p, q));
    CHECK_FALSE(pdfsim_reprojected_pixel(kPixel, glm::vec3(1e30f, 0.0f, 0.0f), p, q));
    CHECK(q == glm::ivec2(-1, -1));
    // The depth component does not move the pixel.
    CHECK(pdfsim_reprojected_pixel(kPixel, glm::vec3(0.0f, 0.0f, nan), p, q));
    CHECK(q == glm::ivec2(3, 3));
}

TEST_CASE("reprojection: the temporal test compares the previous depth with depth + motion.z", "[core][reprojection]")
{
    PdfsimParams p = params(1u);  // normal threshold 0.5, depth threshold 0.1 (defaults)
    CHECK(p.temporal_normal_threshold == 0.5f);
    CHECK(p.temporal_depth_threshold == 0.1f);
    auto info = [](glm::vec3 n, float d) { return pdfsim_bridge_surface_info(PdfsimBridgeSurface{n, d}); };
    const glm::vec3 up(0.0f, 0.0f, 1.0f);
    const PdfsimSurfaceInfo now = info(up, 4.0f);
    // The camera moved 0.5 towards the surface: previous depth 4.5, motion.z = +0.5 -> match.
    CHECK(pdfsim_temporal_surface_match(now, glm::vec3(0.0f, 0.0f, 0.5f), info(up, 4.5f), p));
    // The raw comparison (no motion.z): |4 - 4.5| = 0.5 > 0.1 * 4.5 = 0.45 -> no match.
    CHECK_FALSE(pdfsim_temporal_surface_match(now, glm::vec3(0.0f), info(up, 4.5f), p));
    // Both sides of the relative threshold around the expected 4.5:
    // 4.95: |0.45| <= 0.1 * 4.95 = 0.495 -> match; 5.01: 0.51 > 0.501 -> none;
    // 4.1: 0.4 <= 0.1 * 4.5 = 0.45 -> match; 4.0: 0.5 > 0.45 -> none.
    const glm::vec3 mz(0.0f, 0.0f, 0.5f);
    CHECK(pdfsim_temporal_surface_match(now, mz, info(up, 4.95f), p));
    CHECK_FALSE(pdfsim_temporal_surface_match(now, mz, info(up, 5.01f), p));
    CHECK(pdfsim_temporal_surface_match(now, mz, info(up, 4.1f), p));
    CHECK_FALSE(pdfsim_temporal_surface_match(now, mz, info(up, 4.0f), p));
    // Normals: just inside 60 degrees (cos slightly above 0.5) is accepted, 61 degrees (0.485) is not.
    const float a60 = glm::radians(60.0f), a61 = glm::radians(61.0f);
    CHECK(pdfsim_temporal_surface_match(now, mz, info(glm::vec3(std::sin(a60) * 0.99999f, 0.0f, 0.5f), 4.5f), p));
    CHECK_FALSE(pdfsim_temporal_surface_match(now, mz, info(glm::vec3(std::sin(a61), 0.0f, std::cos(a61)), 4.5f), p));
    // The temporal thresholds are the temporal pass's own: the spatial ones do not matter.
    PdfsimParams q = p;
    q.depth_threshold = 0.0001f;
    q.normal_threshold = 0.9999f;
    CHECK(pdfsim_temporal_surface_match(now, mz, info(up, 4.95f), q));
    // depth threshold <= 0 turns the depth test off (as pdfsim_accept_geometric): 4 vs 40 matches.
    q = p;
    q.temporal_depth_threshold = 0.0f;
    CHECK(pdfsim_temporal_surface_match(now, glm::vec3(0.0f), info(up, 40.0f), q));
    // An expected depth that is not positive or not finite never matches.
    CHECK_FALSE(pdfsim_temporal_surface_match(now, glm::vec3(0.0f, 0.0f, -4.0f), info(up, 0.5f), p));
    CHECK_FALSE(pdfsim_temporal_surface_match(now, glm::vec3(0.0f, 0.0f, std::numeric_limits<float>::quiet_NaN()), info(up, 4.0f), p));
}

TEST_CASE("reprojection: the search visits each pixel of the rings once, nearest ring first", "[core][reprojection]")
{
    CHECK(pdfsim_temporal_search_offset(0u, 12345u) == glm::ivec2(0, 0));
    // Rotation 0 walks ring 1 counter-clockwise from (-1, -1), two steps per side.
    const glm::ivec2 ring1[8] = {{-1, -1}, {0, -1}, {1, -1}, {1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}};
    for (unsigned k = 0; k < 8; ++k) CHECK(pdfsim_temporal_search_offset(1u + k, 0u) == ring1[k]);
    // Rotation r starts the same walk r steps later (mod 8).
    for (unsigned rot : {1u, 5u, 8u, 0xffffffffu})
        for (unsigned k = 0; k < 8; ++k) CHECK(pdfsim_temporal_search_offset(1u + k, rot) == ring1[(k + rot % 8u) % 8u]);
    for (unsigned rot : {0u, 3u, 77u, 0x80000001u})
    {
        std::set<std::pair<int, int>> seen;
        for (unsigned i = 1; i <= 8; ++i)
        {
            glm::ivec2 o = pdfsim_temporal_search_offset(i, rot);
            CHECK(std::max(std::abs(o.x), std::abs(o.y)) == 1);
            seen.insert({o.x, o.y});
        }
        CHECK(seen.size() == 8u);
        for (unsigned i = 9; i <= 24; ++i)
        {
            glm::ivec2 o = pdfsim_temporal_search_offset(i, rot);
            CHECK(std::max(std::abs(o.x), std::abs(o.y)) == 2);
            seen.insert({o.x, o.y});
        }
        CHECK(seen.size() == 24u);  // the 5 x 5 window without its centre
    }
    CHECK(pdfsim_temporal_search_offset(25u, 0u) == glm::ivec2(0, 0));  // beyond the largest radius
    CHECK(pdfsim_temporal_search_offset(0xffffffffu, 7u) == glm::ivec2(0, 0));
}

TEST_CASE("reprojection: pdfsim_temporal_reproject through a hand-built previous G-buffer", "[core][reprojection]")
{
    // Pixel (3, 3), motion (1.2, -0.7): (3.5 + 1.2, 3.5 - 0.7) = (4.7, 2.8) -> pixel (4, 2).
    // The camera moved 0.5 towards the surface: depth 4 now, 4.5 before (motion.z = 0.5).
    const glm::vec3 motion(1.2f, -0.7f, 0.5f);
    SECTION("the reprojected pixel matches: one surface loaded, its history used")
    {
        reset_frame(4.5f);
        g.motion = motion;
        PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, params(1u));
        CHECK(h.found);
        CHECK(h.pixel == glm::ivec2(4, 2));
        CHECK(h.surfaces_loaded == 1u);
        CHECK(g.history_loads == 1);
        CHECK(g.last_history_pixel == glm::ivec2(4, 2));
        CHECK(h.reservoir.M == 3.0f);
        CHECK(h.lobe.count == 5.0f);
        CHECK(g.motion_calls == 1);
    }
    SECTION("without the motion's depth change the same pixel is rejected everywhere")
    {
        reset_frame(4.5f);
        g.motion = glm::vec3(motion.x, motion.y, 0.0f);
        PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, params(1u));
        CHECK_FALSE(h.found);
        CHECK(h.surfaces_loaded == 9u);  // the whole 3 x 3 window, all inside the 8 x 8 viewport
        CHECK(h.pixel == glm::ivec2(-1, -1));
        CHECK(g.history_loads == 0);
    }
    SECTION("only one ring pixel matches: the search finds it, whatever the rotation")
    {
        for (pdfsim_uint frame = 0; frame < 40; ++frame)
        {
            reset_frame(2.0f);           // an occluder in front everywhere ...
            g.prev[3][5].depth = 4.6f;   // ... except at (5, 3), ring 1 of (4, 2): |4.6 - 4.5| <= 0.46
            g.motion = motion;
            PdfsimParams p = params(1u);
            p.frame_index = frame;
            PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, p);
            INFO("frame_index " << frame);
            CHECK(h.found);
            CHECK(h.pixel == glm::ivec2(5, 3));
            CHECK(h.surfaces_loaded >= 2u);
            CHECK(h.surfaces_loaded <= 9u);
        }
    }
    SECTION("radius 0 tries the reprojected pixel alone; radius 2 reaches ring 2")
    {
        reset_frame(2.0f);
        g.prev[2][6].depth = 4.5f;  // (6, 2): ring 2 of (4, 2)
        g.motion = motion;
        PdfsimTemporalHistory h0 = pdfsim_temporal_reproject(kCurrent, kPixel, params(0u));
        CHECK_FALSE(h0.found);
        CHECK(h0.surfaces_loaded == 1u);
        PdfsimTemporalHistory h1 = pdfsim_temporal_reproject(kCurrent, kPixel, params(1u));
        CHECK_FALSE(h1.found);
        CHECK(h1.surfaces_loaded == 9u);
        PdfsimTemporalHistory h2 = pdfsim_temporal_reproject(kCurrent, kPixel, params(2u));
        CHECK(h2.found);
        CHECK(h2.pixel == glm::ivec2(6, 2));
        CHECK(h2.surfaces_loaded >= 10u);
        CHECK(h2.surfaces_loaded <= 25u);
        PdfsimTemporalHistory h9 = pdfsim_temporal_reproject(kCurrent, kPixel, params(9u));  // clamped to 2
        CHECK(h9.found);
        CHECK(h9.surfaces_loaded <= 25u);
    }
    SECTION("a normal that turned by more than 60 degrees is another surface")
    {
        reset_frame(4.5f);
        g.prev[2][4].normal = glm::vec3(1.0f, 0.0f, 0.0f);
        g.motion = motion;
        PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, params(0u));
        CHECK_FALSE(h.found);
    }
    SECTION("the matching pixel has no history: not found, nothing else tried")
    {
        reset_frame(4.5f);
        g.has_history[2][4] = false;
        g.motion = motion;
        PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, params(1u));
        CHECK_FALSE(h.found);
        CHECK(h.surfaces_loaded == 1u);
        CHECK(h.lobe.count == 0.0f);  // reset state, not the unavailable history's
    }
    SECTION("at the image border only pixels inside the viewport are loaded")
    {
        // (3.5 - 4.0, 3.5) = (-0.5, 3.5) -> (-1, 3): the window's column x = 0 holds 3 pixels.
        reset_frame(2.0f);
        g.motion = glm::vec3(-4.0f, 0.0f, 0.5f);
        PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, params(1u));
        CHECK_FALSE(h.found);
        CHECK(h.surfaces_loaded == 3u);
    }
    SECTION("non-finite or off-screen motion: nothing loaded")
    {
        reset_frame(4.5f);
        for (glm::vec3 m : {glm::vec3(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f), glm::vec3(-100.0f, 0.0f, 0.0f),
                            glm::vec3(0.0f, std::numeric_limits<float>::infinity(), 0.0f)})
        {
            g.motion = m;
            g.surface_loads = 0;
            PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, params(2u));
            CHECK_FALSE(h.found);
            CHECK(h.surfaces_loaded == 0u);
            CHECK(g.surface_loads == 0);
        }
    }
}

TEST_CASE("reprojection: the temporal stage decides the disocclusion and resets the lobe", "[core][reprojection]")
{
    const glm::vec3 motion(1.2f, -0.7f, 0.5f);
    PdfsimReservoir current = pdfsim_reservoir_empty();
    current.M = 1.0f;
    PdfsimTemporalInput in;
    in.history_valid = true;
    in.estimator_dir = glm::vec3(0.0f, 0.0f, 1.0f);
    in.estimator_weight = 1.0f;
    SECTION("history found: merged, the history's lobe advanced by one frame")
    {
        reset_frame(4.5f);
        g.motion = motion;
        PdfsimTemporalResult r = pdfsim_temporal_resampling(current, kCurrent, in, kPixel, params(1u));
        CHECK_FALSE(r.disoccluded);
        CHECK(r.previous_pixel == glm::ivec2(4, 2));
        CHECK(r.reservoir.M == 4.0f);       // 1 + min(3, 20 * 1)
        CHECK(r.reservoir.light_id == 0u);  // the only sample: the history's
        CHECK(r.lobe.count == 6.0f);        // 5 frames of history + this one
    }
    SECTION("disoccluded by the geometry: the current reservoir, the lobe restarted")
    {
        reset_frame(2.0f);  // an occluder in front of every previous pixel
        g.motion = motion;
        PdfsimTemporalResult r = pdfsim_temporal_resampling(current, kCurrent, in, kPixel, params(1u));
        CHECK(r.disoccluded);
        CHECK(r.previous_pixel == glm::ivec2(-1, -1));
        CHECK(r.reservoir.M == 1.0f);
        CHECK(r.reservoir.light_id == PDFSIM_INVALID_LIGHT);
        CHECK(r.lobe.count == 1.0f);  // reset, then this frame's sample
        CHECK(g.history_loads == 0);
    }
    SECTION("no history from the engine (first frame, camera cut): nothing of the previous frame is read")
    {
        reset_frame(4.5f);
        g.motion = motion;
        in.history_valid = false;
        PdfsimTemporalResult r = pdfsim_temporal_resampling(current, kCurrent, in, kPixel, params(1u));
        CHECK(r.disoccluded);
        CHECK(r.lobe.count == 1.0f);
        CHECK(g.surface_loads == 0);
        CHECK(g.motion_calls == 0);
        CHECK(g.history_loads == 0);
    }
}

TEST_CASE("reprojection: pdfsim_temporal_merge restarts the lobe whenever no history is used", "[core][reprojection]")
{
    // An engine with its own reprojection hands the merge a history; when it says "not found"
    // (or the frame has no history) the lobe state it passes must not survive.
    reset_frame(4.5f);
    PdfsimReservoir current = pdfsim_reservoir_empty();
    current.M = 1.0f;
    PdfsimTemporalHistory h;
    h.found = false;
    h.pixel = glm::ivec2(4, 2);
    h.surface = kCurrent;
    REQUIRE(pdfsim_bridge_load_history(h.pixel, h.reservoir, h.lobe));  // M = 3, lobe count 5
    h.surfaces_loaded = 1u;
    PdfsimTemporalInput in;
    in.history_valid = true;
    in.estimator_dir = glm::vec3(0.0f, 0.0f, 1.0f);
    in.estimator_weight = 1.0f;
    PdfsimTemporalResult r = pdfsim_temporal_merge(current, kCurrent, h, in, kPixel, params(1u));
    CHECK(r.disoccluded);
    CHECK(r.lobe.count == 1.0f);  // reset (0) + this frame's sample, not 5 + 1
    CHECK(r.reservoir.M == 1.0f);
    CHECK(r.previous_pixel == glm::ivec2(-1, -1));
    h.found = true;
    in.history_valid = false;
    r = pdfsim_temporal_merge(current, kCurrent, h, in, kPixel, params(1u));
    CHECK(r.disoccluded);
    CHECK(r.lobe.count == 1.0f);
    in.history_valid = true;
    r = pdfsim_temporal_merge(current, kCurrent, h, in, kPixel, params(1u));
    CHECK_FALSE(r.disoccluded);
    CHECK(r.lobe.count == 6.0f);
    CHECK(r.reservoir.M == 4.0f);
    CHECK(r.previous_pixel == glm::ivec2(4, 2));
}

TEST_CASE("reprojection: when several ring pixels match, the search prefers no direction", "[core][reprojection]")
{
    // The centre (4, 2) fails and all 8 ring pixels match: over 8000 frames the chosen one should
    // be uniform over the 8. Pearson's chi-square with 7 degrees of freedom; 24.32 is its 99.9 %
    // quantile (a fixed walk order would pick one pixel every time: chi-square 56000).
    std::map<std::pair<int, int>, int> hits;
    const int frames = 8000;
    for (int f = 0; f < frames; ++f)
    {
        reset_frame(4.5f);
        g.prev[2][4].depth = 2.0f;
        g.motion = glm::vec3(1.2f, -0.7f, 0.5f);
        PdfsimParams p = params(1u);
        p.frame_index = pdfsim_uint(f);
        PdfsimTemporalHistory h = pdfsim_temporal_reproject(kCurrent, kPixel, p);
        REQUIRE(h.found);
        REQUIRE(std::max(std::abs(h.pixel.x - 4), std::abs(h.pixel.y - 2)) == 1);
        ++hits[{h.pixel.x, h.pixel.y}];
    }
    CHECK(hits.size() == 8u);
    double chi2 = 0.0;
    const double expected = frames / 8.0;
    for (const auto& kv : hits) chi2 += (kv.second - expected) * (kv.second - expected) / expected;
    chi2 += double(8 - hits.size()) * expected;  // ring pixels never chosen
    INFO("chi-square " << chi2);
    CHECK(chi2 < 24.32);
}
