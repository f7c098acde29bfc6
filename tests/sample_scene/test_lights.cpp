// Rectangle lights: the closed form (scene/rect_irradiance.hpp) against double-precision
// quadrature and against the textbook form factor of a parallel rectangle; the VPLs of
// shaders/scene_lights.h summing to the same irradiance; the alias table's exact pmf and a
// chi-square test of its sampling; VPL counts, pmf and the previous-frame pose.
#include "rect_irradiance.hpp"
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

using namespace vgb;
using vgb_test::Rng;

namespace {

constexpr double kPi = 3.14159265358979323846;

// E = L * integral over the rectangle of max(0, cos_s) cos_l / d^2 dA (midpoint rule, n x n cells,
// each split in 2 x 2 Gauss points). One-sided: cos_l <= 0 contributes nothing.
double irradiance_quadrature(glm::dvec3 p, glm::dvec3 n, glm::dvec3 c, glm::dvec3 eu, glm::dvec3 ev, double L, int cells = 400)
{
    const glm::dvec3 ln = glm::normalize(glm::cross(eu, ev));
    const double area = glm::length(glm::cross(eu, ev));
    const double g = 0.5 / std::sqrt(3.0);
    double sum = 0.0;
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j)
            for (int a = 0; a < 2; ++a)
                for (int b = 0; b < 2; ++b)
                {
                    const double s = (i + 0.5 + (a ? g : -g)) / cells, t = (j + 0.5 + (b ? g : -g)) / cells;
                    const glm::dvec3 x = c + eu * s + ev * t;
                    const glm::dvec3 d = x - p;
                    const double d2 = glm::dot(d, d);
                    const glm::dvec3 w = d / std::sqrt(d2);
                    const double cs = std::max(0.0, glm::dot(n, w));
                    const double cl = std::max(0.0, -glm::dot(ln, w));
                    sum += cs * cl / d2;
                }
    return L * sum * area / (double(cells) * cells * 4.0);
}

// Form factor from a differential area to a parallel rectangle a x b at height h with one corner
// straight above it (e.g. Howell's catalogue of radiation configuration factors, B-3;
// Modest, "Radiative Heat Transfer", App. D): F = 1/(2 pi) [X/sqrt(1+X^2) atan(Y/sqrt(1+X^2)) +
// Y/sqrt(1+Y^2) atan(X/sqrt(1+Y^2))], X = a/h, Y = b/h; E = pi L F.
double corner_form_factor(double a, double b, double h)
{
    const double X = a / h, Y = b / h;
    return (X / std::sqrt(1 + X * X) * std::atan(Y / std::sqrt(1 + X * X)) +
            Y / std::sqrt(1 + Y * Y) * std::atan(X / std::sqrt(1 + Y * Y))) / (2.0 * kPi);
}

Scene one_light_scene(glm::vec2 size, glm::vec3 radiance, glm::vec3 position, glm::vec3 rotation, uint32_t vpls)
{
    Scene s;
    s.name = "test";
    s.vpl_count = vpls;
    s.camera.push_back(CameraKey{});
    s.materials.push_back(MaterialDesc{});
    ObjectDesc floor;
    floor.shape = ShapeType::plane;
    floor.size = glm::vec3(10.0f, 0.0f, 10.0f);
    floor.keys.push_back(TransformKey{});
    s.objects.push_back(floor);
    RectLightDesc l;
    l.size = size;
    l.radiance = radiance;
    Transform t;
    t.position = position;
    t.rotation_deg = rotation;
    l.keys.push_back(TransformKey{0.0f, t});
    s.lights.push_back(l);
    return s;
}

}  // namespace

TEST_CASE("Rectangle irradiance: closed form against quadrature and the parallel-rectangle form factor", "[lights]")
{
    // Parallel rectangle above a floor point at its corner: textbook closed form.
    for (double h : {0.3, 1.0, 4.0})
    {
        const double a = 1.5, b = 0.7, L = 3.0;
        const glm::dvec3 p(0.0), n(0, 1, 0);
        // Emits downwards: cross(edge_u, edge_v) = -y with edge_u = +x, edge_v = +z.
        const double e = rect_light_irradiance(p, n, glm::dvec3(0, h, 0), glm::dvec3(a, 0, 0), glm::dvec3(0, 0, b), L);
        INFO("h " << h);
        CHECK(e == Approx(kPi * L * corner_form_factor(a, b, h)).epsilon(1e-10));
    }
    // General placements: tilted lights, tilted receivers, lights straddling the horizon.
    Rng rng(9);
    int straddling = 0;
    for (int i = 0; i < 40; ++i)
    {
        const glm::dvec3 p(rng.uniform() - 0.5, rng.uniform() * 0.2, rng.uniform() - 0.5);
        glm::dvec3 n = glm::normalize(glm::dvec3(rng.uniform() - 0.5, 1.0, rng.uniform() - 0.5) * glm::dvec3(i % 3 == 0 ? 4.0 : 1.0, 1.0, 1.0));
        const glm::dvec3 c(rng.uniform() * 2 - 1, 0.6 + rng.uniform(), rng.uniform() * 2 - 1);
        const glm::dvec3 eu = glm::dvec3(0.5 + rng.uniform(), rng.uniform() * 0.6 - 0.3, 0.0);
        const glm::dvec3 ev = glm::dvec3(rng.uniform() * 0.4 - 0.2, rng.uniform() * 0.6 - 0.3, 0.5 + rng.uniform());
        // cross(eu, ev) must face p for the light to shine on it; flip by swapping the edges.
        const bool faces = glm::dot(glm::cross(eu, ev), p - c) > 0.0;
        const glm::dvec3 u = faces ? eu : ev, v = faces ? ev : eu;
        const double L = 1.0 + rng.uniform();
        const double closed = rect_light_irradiance(p, n, c, u, v, L);
        const double quad = irradiance_quadrature(p, n, c, u, v, L);
        bool crosses = false;
        for (const glm::dvec3& q : {c, c + u, c + v, c + u + v})
            if (glm::dot(n, q - p) < 0.0) crosses = true;
        straddling += crosses ? 1 : 0;
        INFO("case " << i << " closed " << closed << " quadrature " << quad);
        CHECK(closed == Approx(quad).epsilon(2e-4).margin(1e-9));
        // Seen from behind: nothing (one-sided).
        CHECK(rect_light_irradiance(p, n, c, v, u, L) == 0.0);
    }
    CHECK(straddling >= 5);  // the clipping is exercised
    // Entirely below the horizon: 0.
    CHECK(rect_light_irradiance(glm::dvec3(0, 1, 0), glm::dvec3(0, 1, 0), glm::dvec3(-1, 0.5, -1), glm::dvec3(0, 0, 2),
                                glm::dvec3(2, 0, 0), 1.0) == 0.0);
}

TEST_CASE("VPLs sum to the rectangle's closed-form irradiance", "[lights]")
{
    // A tilted 1.2 x 0.8 light, 2^16 VPLs (Hammersley points): the sum of the diffuse contributions
    // estimates (albedo / pi) E with a quasi-Monte Carlo error far below 1e-3.
    Scene scene = one_light_scene(glm::vec2(1.2f, 0.8f), glm::vec3(2.0f, 3.0f, 4.0f), glm::vec3(0.3f, 1.5f, -0.2f),
                                  glm::vec3(20.0f, 10.0f, -15.0f), 65536);
    const SceneStaticData st = build_static_data(scene);
    const SceneFrameData fr = build_frame_data(scene, 0);
    REQUIRE(st.vpls.size() == 65536);
    REQUIRE(fr.lights.size() == 1);
    const SceneRectLight& light = fr.lights[0];
    CHECK(light.corner.w == Approx(1.2f * 0.8f));
    CHECK(light.vpls.x == 0u);
    CHECK(light.vpls.y == 65536u);
    SceneShadingMaterial white;
    white.base_color = glm::vec3(1.0f);
    white.roughness = 0.5f;
    white.metallic = 0.0f;
    white.f0 = 0.04f;
    for (const glm::vec3& p : {glm::vec3(0.0f), glm::vec3(0.8f, 0.0f, 0.5f), glm::vec3(-1.5f, 0.0f, 1.0f)})
    {
        const glm::vec3 n(0, 1, 0), v = glm::normalize(glm::vec3(0.2f, 1.0f, 0.4f));
        // (a) The VPL discretization: sum of L (A/N) cos_s cos_l / d^2 over the VPL positions, written
        //     out here in double, against the closed form.
        // (b) Each VPL's contribution is f cos_s L (A/N) cos_l / d^2 with the BRDF of scene_brdf.h.
        const glm::dvec3 ln = glm::normalize(glm::cross(glm::dvec3(light.edge_u), glm::dvec3(light.edge_v)));
        double e_vpl = 0.0;
        double worst = 0.0;
        for (size_t i = 0; i < st.vpls.size(); ++i)
        {
            const SceneVpl& vpl = st.vpls[i];
            const glm::dvec3 x = glm::dvec3(light.corner) + glm::dvec3(light.edge_u) * double(vpl.s) + glm::dvec3(light.edge_v) * double(vpl.t);
            REQUIRE(glm::length(x - glm::dvec3(scene_vpl_position(light, vpl, false))) < 1e-5);
            const glm::dvec3 d = x - glm::dvec3(p);
            const double d2 = glm::dot(d, d);
            const glm::dvec3 w = d / std::sqrt(d2);
            const double g = std::max(0.0, w.y) * std::max(0.0, -glm::dot(ln, w)) / d2 * (double(light.corner.w) / 65536.0);
            e_vpl += 2.0 * g;
            if (i % 61 == 0)
            {
                const glm::vec3 fcos = scene_brdf_cos(white, n, v, glm::vec3(w));
                const glm::vec3 c = scene_vpl_contribution(light, vpl, false, p, n, v, white);
                const double expect = double(fcos.x) * 2.0 * std::max(0.0, -glm::dot(ln, w)) / d2 * (double(light.corner.w) / 65536.0);
                worst = std::max(worst, std::abs(double(c.x) - expect) / std::max(1e-12, expect));
                REQUIRE(double(c.z) == Approx(2.0 * double(c.x)).epsilon(1e-5));  // radiance 4 = 2 x 2
            }
        }
        const double e_r = rect_light_irradiance(p, n, glm::dvec3(light.corner), glm::dvec3(light.edge_u), glm::dvec3(light.edge_v), 2.0);
        INFO("p " << p.x << " " << p.z << " E_r " << e_r << " VPL sum " << e_vpl << " worst contribution error " << worst);
        CHECK(e_r > 0.05);
        CHECK(e_vpl == Approx(e_r).epsilon(1e-3));
        CHECK(worst < 1e-4);
    }
    // The built-in contact scene at its 1M VPLs: the discretization is within 1e-5 of the closed form.
    {
        Scene contact;
        std::string error;
        REQUIRE(load_scene(resolve_scene_path("contact"), contact, error));
        REQUIRE(contact.vpl_count == 1000000u);
        const SceneStaticData cs = build_static_data(contact);
        const SceneFrameData cf = build_frame_data(contact, 0);
        for (const glm::dvec3& p : {glm::dvec3(0.5, 0, 1.0), glm::dvec3(-1.5, 0, 1.2), glm::dvec3(2.0, 0, -1.0)})
            for (const SceneRectLight& l : cf.lights)
            {
                const glm::dvec3 ln = glm::normalize(glm::cross(glm::dvec3(l.edge_u), glm::dvec3(l.edge_v)));
                double e = 0.0;
                for (uint32_t i = l.vpls.x; i < l.vpls.x + l.vpls.y; ++i)
                {
                    const glm::dvec3 d = glm::dvec3(scene_vpl_position(l, cs.vpls[i], false)) - p;
                    const double d2 = glm::dot(d, d);
                    const glm::dvec3 w = d / std::sqrt(d2);
                    e += std::max(0.0, w.y) * std::max(0.0, -glm::dot(ln, w)) / d2 * (double(l.corner.w) / l.vpls.y);
                }
                const double ref = rect_light_irradiance(p, glm::dvec3(0, 1, 0), glm::dvec3(l.corner), glm::dvec3(l.edge_u), glm::dvec3(l.edge_v), 1.0);
                INFO("contact, point " << p.x << " " << p.z << ", " << l.vpls.y << " VPLs: relative error " << e / ref - 1.0);
                CHECK(e == Approx(ref).epsilon(1e-5));
            }
    }
    // Behind the light and below the horizon: nothing.
    const glm::vec3 above(0.3f, 5.0f, -0.2f);
    double behind = 0.0;
    for (size_t i = 0; i < st.vpls.size(); i += 97)
        behind += double(glm::length(scene_vpl_contribution(light, st.vpls[i], false, above, glm::vec3(0, -1, 0), glm::vec3(0, -1, 0), white)));
    CHECK(behind == 0.0);
}

TEST_CASE("Alias table: exact pmf and a chi-square test of sampling through scene_lights.h", "[lights]")
{
    Rng rng(21);
    for (int trial = 0; trial < 3; ++trial)
    {
        const size_t n = trial == 0 ? 1 : (trial == 1 ? 7 : 1000);
        std::vector<double> w(n);
        for (size_t i = 0; i < n; ++i) w[i] = (i % 5 == 3) ? 0.0 : std::pow(rng.uniform(), 3.0) * 10.0 + (i == 0 ? 50.0 : 0.0);
        std::vector<SceneAliasEntry> table;
        std::vector<float> pmf;
        build_alias_table(w, table, pmf);
        REQUIRE(table.size() == n);
        const double total = std::accumulate(w.begin(), w.end(), 0.0);
        // The pmf the table realizes: (keep_i + sum over bins j aliasing to i of (1 - keep_j)) / n.
        std::vector<double> realized(n, 0.0);
        for (size_t j = 0; j < n; ++j)
        {
            REQUIRE(table[j].keep >= 0.0f);
            REQUIRE(table[j].keep <= 1.0f);
            REQUIRE(table[j].alias < n);
            realized[j] += double(table[j].keep) / double(n);
            realized[table[j].alias] += (1.0 - double(table[j].keep)) / double(n);
        }
        for (size_t i = 0; i < n; ++i)
        {
            REQUIRE(realized[i] == Approx(w[i] / total).margin(1e-6));
            REQUIRE(double(pmf[i]) == Approx(w[i] / total).epsilon(1e-6).margin(1e-12));
        }
        // Draws through the shader's two steps; chi-square over the bins with expectation >= 5.
        const int draws = 400000;
        std::vector<double> counts(n, 0.0);
        for (int d = 0; d < draws; ++d)
        {
            const uint32_t bin = scene_alias_bin(rng.uniformf(), uint32_t(n));
            const uint32_t i = scene_alias_choose(table[bin], bin, rng.uniformf());
            REQUIRE(i < n);
            counts[i] += 1.0;
        }
        double chi2 = 0.0;
        int dof = -1;
        for (size_t i = 0; i < n; ++i)
        {
            const double expect = draws * w[i] / total;
            if (w[i] == 0.0) { REQUIRE(counts[i] == 0.0); continue; }
            if (expect < 5.0) continue;
            chi2 += (counts[i] - expect) * (counts[i] - expect) / expect;
            ++dof;
        }
        if (dof < 1) continue;
        // Wilson-Hilferty: chi2 / dof beyond 1 + 4.75 sqrt(2 / (9 dof)) (about p = 1e-6) fails.
        const double z = (std::cbrt(chi2 / dof) - (1.0 - 2.0 / (9.0 * dof))) / std::sqrt(2.0 / (9.0 * dof));
        INFO("n " << n << " chi2 " << chi2 << " dof " << dof << " z " << z);
        CHECK(z < 4.75);
    }
    // Degenerate inputs: empty, all zero (uniform), non-finite weights count as 0.
    std::vector<SceneAliasEntry> table;
    std::vector<float> pmf;
    build_alias_table({}, table, pmf);
    CHECK(table.empty());
    build_alias_table({0.0, 0.0, 0.0}, table, pmf);
    CHECK(table.size() == 3);
    CHECK(pmf[1] == 0.0f);
    build_alias_table({1.0, std::nan(""), INFINITY, -2.0, 1.0}, table, pmf);
    CHECK(pmf[0] == Approx(0.5f));
    CHECK(pmf[1] == 0.0f);
    CHECK(pmf[2] == 0.0f);
    CHECK(pmf[3] == 0.0f);
    CHECK(scene_alias_bin(std::nanf(""), 10u) == 0u);
    CHECK(scene_alias_bin(1.0f, 10u) == 9u);
    CHECK(scene_alias_bin(0.5f, 0u) == 0u);
}

TEST_CASE("Light tiles: a candidate drawn through presampled tiles follows the VPL pmf (chi-square)", "[lights]")
{
    // The composition the sample runs (passes.h): the presampling pass fills T tiles of S entries
    // with alias-table draws (scene_alias_bin, scene_alias_choose, then the VPL copied); the
    // initial pass picks a tile (scene_light_tile_pick) and an entry (scene_light_tile_slot) with
    // numbers of its own. One candidate per fill, so the draws are independent and the test
    // checks the marginal distribution the RIS weight target / pmf assumes.
    Rng rng(77);
    const size_t n = 200;
    std::vector<double> w(n);
    for (size_t i = 0; i < n; ++i) w[i] = (i % 7 == 2) ? 0.0 : 1.0 + 20.0 * std::pow(rng.uniform(), 4.0);
    std::vector<SceneAliasEntry> table;
    std::vector<float> pmf;
    build_alias_table(w, table, pmf);
    std::vector<SceneVpl> vpls(n);
    for (size_t i = 0; i < n; ++i) vpls[i] = SceneVpl{float(i) / n, 0.5f, uint32_t(i % 3), pmf[i]};
    const double total = std::accumulate(w.begin(), w.end(), 0.0);
    const uint32_t tiles = 4, size = 16;
    std::vector<SceneLightTileEntry> buffer(tiles * size);
    const int draws = 200000;
    std::vector<double> counts(n, 0.0);
    for (int d = 0; d < draws; ++d)
    {
        for (uint32_t k = 0; k < tiles * size; ++k)
        {
            const uint32_t bin = scene_alias_bin(rng.uniformf(), uint32_t(n));
            const uint32_t id = scene_alias_choose(table[bin], bin, rng.uniformf());
            buffer[k] = SceneLightTileEntry{vpls[id], id};  // what the presampling pass writes
        }
        const uint32_t tile = scene_light_tile_pick(rng.uniformf(), tiles);
        const uint32_t slot = scene_light_tile_slot(tile, rng.uniformf(), size);
        REQUIRE(tile < tiles);
        REQUIRE(slot >= tile * size);
        REQUIRE(slot < (tile + 1) * size);
        const SceneLightTileEntry e = buffer[slot];
        REQUIRE(e.id < n);
        // The entry carries its VPL: what the initial pass uses instead of reading g_vpls.
        const SceneVpl v = e.vpl;
        REQUIRE(v.s == vpls[e.id].s);
        REQUIRE(v.t == vpls[e.id].t);
        REQUIRE(v.light == vpls[e.id].light);
        REQUIRE(v.pmf == vpls[e.id].pmf);
        counts[e.id] += 1.0;
    }
    double chi2 = 0.0;
    int dof = -1;
    for (size_t i = 0; i < n; ++i)
    {
        const double expect = draws * w[i] / total;
        if (w[i] == 0.0) { REQUIRE(counts[i] == 0.0); continue; }
        REQUIRE(expect >= 5.0);
        chi2 += (counts[i] - expect) * (counts[i] - expect) / expect;
        ++dof;
    }
    // Wilson-Hilferty, as for the alias table above (about p = 1e-6 fails).
    const double z = (std::cbrt(chi2 / dof) - (1.0 - 2.0 / (9.0 * dof))) / std::sqrt(2.0 / (9.0 * dof));
    INFO("chi2 " << chi2 << " dof " << dof << " z " << z);
    CHECK(z < 4.75);
    // Edges: u at the top of [0, 1), NaN and no tiles stay in range.
    CHECK(scene_light_tile_pick(0.99999994f, 128u) == 127u);
    CHECK(scene_light_tile_pick(std::nanf(""), 128u) == 0u);
    CHECK(scene_light_tile_pick(0.5f, 0u) == 0u);
    CHECK(scene_light_tile_slot(3u, 0.99999994f, 1024u) == 3u * 1024u + 1023u);
    CHECK(scene_light_tile_slot(3u, std::nanf(""), 1024u) == 3u * 1024u);
}

TEST_CASE("VPL counts follow area, pmf follows power, previous poses follow the keyframes", "[lights]")
{
    const std::vector<uint32_t> c = vpl_counts_by_area({1.0, 2.0, 0.5, 1e-9}, 1000);
    CHECK(std::accumulate(c.begin(), c.end(), 0u) == 1000u);
    CHECK(c[3] == 1u);  // at least one each
    CHECK(std::abs(int(c[1]) - 2 * int(c[0])) <= 2);
    CHECK(std::abs(int(c[0]) - 2 * int(c[2])) <= 2);

    Scene scene;
    std::string error;
    REQUIRE(load_scene(resolve_scene_path("animated"), scene, error));
    scene.vpl_count = 10000;
    const SceneStaticData st = build_static_data(scene);
    double sum = 0.0;
    for (const SceneVpl& v : st.vpls) sum += v.pmf;
    CHECK(sum == Approx(1.0).epsilon(1e-5));
    // pmf per VPL = luminance(L) (A / N) / sum over lights of luminance(L) A.
    const SceneFrameData f10 = build_frame_data(scene, 10), f9 = build_frame_data(scene, 9);
    double denom = 0.0;
    for (const RectLightDesc& l : scene.lights) denom += double(pdfsim_luminance(l.radiance)) * l.size.x * l.size.y;
    for (size_t li = 0; li < scene.lights.size(); ++li)
    {
        const SceneRectLight& g = f10.lights[li];
        const double expect = double(pdfsim_luminance(scene.lights[li].radiance)) * g.corner.w / g.vpls.y / denom;
        CHECK(double(st.vpls[g.vpls.x].pmf) == Approx(expect).epsilon(1e-5));
        // Previous pose of frame 10 = current pose of frame 9 (exactly: same evaluation).
        const SceneVpl& vpl = st.vpls[g.vpls.x + g.vpls.y / 2];
        CHECK(scene_vpl_position(g, vpl, true) == scene_vpl_position(f9.lights[li], vpl, false));
        CHECK(scene_rect_light_normal(g, true) == scene_rect_light_normal(f9.lights[li], false));
    }
    // The moving light moves: its VPL positions differ between frames.
    const SceneVpl& first = st.vpls[f10.lights[0].vpls.x];
    CHECK(scene_vpl_position(f10.lights[0], first, false) != scene_vpl_position(f10.lights[0], first, true));
    // The emitting side faces down for an unrotated light.
    CHECK(scene_rect_light_normal(f10.lights[1], false).y == Approx(-1.0f));
}
