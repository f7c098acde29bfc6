// Temporal reprojection through the real stages on the CPU scene (integration_samples/cpu_frame)
// with a moving pinhole camera: the temporal pass reads the motion vectors, the previous frame's
// G-buffer and the previous frame's reservoirs and lobe states through the bridge and decides the
// disocclusions itself (pdfsim_temporal_resampling). Its per-pixel decisions are compared with
// what the geometry says, computed here without the SDK:
//   - the point P seen by a pixel now was VISIBLE last frame when the previous camera's ray
//     through P's projection hits P first (primary_hit_at, double precision), inside the image;
//   - "static, visible": visible last frame and the previous pixel containing P's projection
//     shows P's own surface (object id; floor and rug are one plane). The stage must keep the
//     history: a disocclusion there is a false one;
//   - "truly disoccluded": not visible last frame (hidden by an object or outside the image) and
//     no pixel of the (2r+1)^2 window the search may reach (r = temporal_search_radius) shows P's
//     surface. The stage must restart there (nothing in the previous frame shows the point).
// Pixels in neither class (within the search's reach of their own surface but hidden, or visible
// but rounding onto another object) are not asserted.
#include "cpu_scene.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

namespace {

using namespace pdfsim_cpu_scene;

constexpr int kSize = 64;

// The pinhole camera of the tests: at the orthographic camera's plane centre, 4 units from the
// scene, with about the same view (half width 1.8 units at distance 4: tan = 0.45).
Scene pinhole_scene()
{
    Scene s = make_scene(kSize, kSize);
    s.tan_half_fov = 0.45;
    return s;
}

glm::dvec3 forward_step(double units) { return pinhole_scene().view_dir * units; }
glm::dvec3 sideways_step(double units) { return pinhole_scene().cam_right * units; }

int surface_id(int object) { return object == OBJECT_RUG ? OBJECT_FLOOR : object; }

struct Truth
{
    std::vector<std::uint8_t> static_visible, disoccluded;
    std::size_t static_count = 0, disoccluded_count = 0, offscreen_count = 0;
};

// Classifies every valid pixel of `now` (the camera `cur`) against the previous camera `prev`
// and its G-buffer, from the scene's geometry in double precision.
Truth classify(const Scene& cur, const GBuffer& now, const Scene& prev, const GBuffer& before, int radius)
{
    Truth t;
    const std::size_t n = now.valid.size();
    t.static_visible.assign(n, 0);
    t.disoccluded.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i)
    {
        if (!now.valid[i]) continue;
        const int id = surface_id(now.surfaces[i].object);
        const glm::dvec3 q = now.position_d[i];
        glm::dvec2 pos(-1e9);  // behind the previous camera: far outside the image
        double depth_prev = 0.0;
        bool visible = false;
        bool in_image = project_to_image(prev, q, pos, depth_prev) && pos.x >= 0.0 && pos.y >= 0.0 && pos.x < prev.width &&
                        pos.y < prev.height;
        if (in_image)
        {
            glm::dvec3 hit, nrm;
            double t_hit;
            int obj;
            if (primary_hit_at(prev, pos.x, pos.y, hit, nrm, t_hit, obj))
                visible = std::abs(t_hit - depth_prev) <= 1e-6 * depth_prev + 1e-9 && surface_id(obj) == id;
        }
        else
            ++t.offscreen_count;
        const bool projected = std::abs(pos.x) < 1e6 && std::abs(pos.y) < 1e6;
        const int cx = projected ? int(std::floor(pos.x)) : -1000000, cy = projected ? int(std::floor(pos.y)) : -1000000;
        auto shows_own = [&](int x, int y) {
            if (x < 0 || y < 0 || x >= before.width || y >= before.height) return false;
            const std::size_t k = std::size_t(y) * std::size_t(before.width) + std::size_t(x);
            return before.valid[k] != 0 && surface_id(before.surfaces[k].object) == id;
        };
        if (visible && shows_own(cx, cy))
        {
            t.static_visible[i] = 1;
            ++t.static_count;
            continue;
        }
        if (visible) continue;
        bool any_own = false;
        if (projected)
            for (int dy = -radius; dy <= radius; ++dy)
                for (int dx = -radius; dx <= radius; ++dx) any_own = any_own || shows_own(cx + dx, cy + dy);
        if (!any_own)
        {
            t.disoccluded[i] = 1;
            ++t.disoccluded_count;
        }
    }
    (void)cur;
    return t;
}

struct Motion
{
    const char* name;
    glm::dvec3 step;  // camera translation per frame, world space
    std::uint32_t frames;
};

struct Counts
{
    std::size_t static_pixels = 0, false_disocclusions = 0, true_pixels = 0, missed = 0, offscreen = 0;
    std::size_t raw_depth_rejects = 0;  // static pixels the raw depth test (no motion.z) would reject
};

Counts run_motion(const Motion& m, PdfsimParams p)
{
    const Scene base = pinhole_scene();
    const GBuffer g0 = build_gbuffer(base);
    RunConfig cfg;
    cfg.params = p;
    cfg.frames = m.frames;
    cfg.camera_step = m.step;
    cfg.shade_2rpp = false;
    RunResult r = run_frames(base, g0, nullptr, cfg);
    REQUIRE(r.frame_gbuffers.size() == m.frames);
    REQUIRE(r.disoccluded.size() == m.frames);
    CHECK(r.nonfinite == 0u);
    // Frame 0 has no history ("no history" from the engine: PdfsimTemporalInput::history_valid).
    std::size_t first_kept = 0;
    for (std::size_t i = 0; i < g0.valid.size(); ++i) first_kept += g0.valid[i] && !r.disoccluded[0][i];
    CHECK(first_kept == 0u);
    Counts c;
    for (std::uint32_t f = 1; f < m.frames; ++f)
    {
        const Scene cur = moved_camera(base, double(f) * m.step);
        const Scene prev = moved_camera(base, double(f - 1) * m.step);
        const GBuffer& now = r.frame_gbuffers[f];
        const GBuffer& before = r.frame_gbuffers[f - 1];
        const Truth t = classify(cur, now, prev, before, int(p.temporal_search_radius));
        c.static_pixels += t.static_count;
        c.true_pixels += t.disoccluded_count;
        c.offscreen += t.offscreen_count;
        for (std::size_t i = 0; i < now.valid.size(); ++i)
        {
            if (t.static_visible[i])
            {
                if (r.disoccluded[f][i]) ++c.false_disocclusions;
                // What the engine's old raw comparison saw: this frame's depth against the previous
                // G-buffer's at the reprojected pixel, without the motion vector's depth change.
                const glm::vec3 mv = now.motion[i];
                const int px = int(std::floor(double(i % std::size_t(kSize)) + 0.5 + mv.x));
                const int py = int(std::floor(double(i / std::size_t(kSize)) + 0.5 + mv.y));
                const std::size_t k = std::size_t(py) * std::size_t(kSize) + std::size_t(px);
                const double d_now = now.surfaces[i].linear_depth, d_prev = before.surfaces[k].linear_depth;
                if (std::abs(d_now - d_prev) > double(p.temporal_depth_threshold) * std::max(d_now, d_prev)) ++c.raw_depth_rejects;
            }
            if (t.disoccluded[i] && !r.disoccluded[f][i]) ++c.missed;
        }
    }
    std::printf("[reprojection] %-28s static visible %5zu (false disocclusions %zu; the raw depth test would reject %zu), "
                "truly disoccluded %4zu (missed %zu; off screen %zu); previous surfaces loaded %.2f per pixel\n",
                m.name, c.static_pixels, c.false_disocclusions, c.raw_depth_rejects, c.true_pixels, c.missed, c.offscreen,
                r.previous_surface_loads_per_pixel);
    return c;
}

PdfsimParams test_params()
{
    PdfsimParams p = scene_default_params(kSize);
    p.initial_candidates = 8;  // the decisions do not depend on the lighting; keep the run short
    return p;
}

}  // namespace

TEST_CASE("e2e reprojection: the camera moves forward, no false disocclusion on static geometry", "[e2e][reprojection]")
{
    // 0.5 units per frame towards a scene 2.5-4.5 units away: depths drop by 11-20 % per frame,
    // more than the 10 % threshold, so a raw depth comparison rejects most static pixels.
    const Motion m{"forward 0.5/frame", forward_step(0.5), 4};
    const Counts c = run_motion(m, test_params());
    CHECK(c.static_pixels > 3u * 2000u);
    CHECK(c.false_disocclusions == 0u);
    CHECK(c.raw_depth_rejects > c.static_pixels / 2u);  // the test would see the old behaviour
    CHECK(c.missed == 0u);
}

TEST_CASE("e2e reprojection: the camera moves sideways, disocclusions at object edges are found", "[e2e][reprojection]")
{
    // 0.12 units per frame to the right: about 2 pixels of parallax on the floor, more on the
    // step's top and the sphere, so floor beside them and a strip at the image border appear.
    const Motion m{"sideways 0.12/frame", sideways_step(0.12), 5};
    const Counts c = run_motion(m, test_params());
    CHECK(c.static_pixels > 4u * 3000u);
    CHECK(c.false_disocclusions == 0u);
    CHECK(c.true_pixels >= 4u * 40u);  // the geometry reveals floor at the edges every frame
    CHECK(c.missed == 0u);
}

TEST_CASE("e2e reprojection: forward and sideways at once, with and without the search", "[e2e][reprojection]")
{
    const Motion m{"forward 0.3 + sideways 0.1", forward_step(0.3) + sideways_step(0.1), 4};
    PdfsimParams p = test_params();
    const Counts c = run_motion(m, p);
    CHECK(c.static_pixels > 3u * 3000u);
    CHECK(c.false_disocclusions == 0u);
    CHECK(c.missed == 0u);
    // Without the search (radius 0) the reprojected pixel alone decides. Where depth changes fast
    // within a pixel (the step's sides, the sphere's rim seen at a grazing angle) its centre shows
    // a point too far from the expected depth, and static pixels restart: the search is what keeps
    // them (45 of 12193 here). True disocclusions are still all found.
    p.temporal_search_radius = 0u;
    const Counts c0 = run_motion(m, p);
    CHECK(c0.false_disocclusions > 0u);
    CHECK(c0.missed == 0u);
}

TEST_CASE("e2e reprojection: no history from the engine restarts every pixel", "[e2e][reprojection]")
{
    const Scene base = pinhole_scene();
    RunConfig cfg;
    cfg.params = test_params();
    cfg.frames = 3;
    cfg.camera_step = sideways_step(0.12);
    cfg.temporal = false;  // history_valid = false every frame (a camera cut each frame)
    cfg.shade_2rpp = false;
    RunResult r = run_frames(base, build_gbuffer(base), nullptr, cfg);
    for (std::uint32_t f = 0; f < cfg.frames; ++f)
    {
        std::size_t kept = 0, valid = 0;
        for (std::size_t i = 0; i < r.disoccluded[f].size(); ++i)
        {
            valid += r.frame_gbuffers[f].valid[i];
            kept += r.frame_gbuffers[f].valid[i] && !r.disoccluded[f][i];
        }
        INFO("frame " << f);
        CHECK(valid > 3000u);
        CHECK(kept == 0u);
    }
    CHECK(r.previous_surface_loads_per_pixel == 0.0);  // nothing of the previous frame was read
}
