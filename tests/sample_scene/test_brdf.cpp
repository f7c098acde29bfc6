// The sample's BRDF (shaders/scene_brdf.h, compiled as C++): GGX D normalized and the Smith G1 of
// the same D passing Heitz's weak white furnace test (by quadrature, double precision), Lambda
// against hand-derived values, reciprocity, the energy bound of the specular lobe, Schlick's end
// points, the checker and the bump-mapped normal against their formulas, and bad input.
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace vgb;
using vgb_test::Rng;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Integrates g(theta_h, phi_h) over the hemisphere of half vectors, with theta_h = atan(alpha s)
// on a log grid in s so that lobes as sharp as alpha = 0.002 are resolved. The integrand is
// per steradian.
template <class G>
double half_vector_quadrature(double alpha, G g, int ns = 6000, int nphi = 96)
{
    // s in [1e-4, 1e5], log spaced; theta = atan(alpha s); below 1e-4 the area is negligible
    // (the solid angle of theta < alpha 1e-4 times D's peak 1 / (pi alpha^2) is 1e-8).
    const double l0 = std::log(1e-4), l1 = std::log(1e5);
    double total = 0.0;
    for (int i = 0; i < ns; ++i)
    {
        const double ls = l0 + (l1 - l0) * (i + 0.5) / ns;
        const double s = std::exp(ls);
        const double ds = s * (l1 - l0) / ns;
        const double theta = std::atan(alpha * s);
        const double dtheta = alpha / (1.0 + alpha * alpha * s * s) * ds;
        for (int j = 0; j < nphi; ++j)
        {
            const double phi = 2.0 * kPi * (j + 0.5) / nphi;
            total += g(theta, phi) * std::sin(theta) * dtheta * (2.0 * kPi / nphi);
        }
    }
    return total;
}

glm::vec3 from_angles(double theta, double phi)
{
    return glm::vec3(float(std::sin(theta) * std::cos(phi)), float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)));
}

// The directional albedo of a white GGX metal (F = 1) at normal incidence, from the textbook
// formulas written out here in double precision: v = n, l = reflect(-n, h) at theta_l = 2 theta_h,
// albedo = integral of D(theta_h) G2 cos_h dh (dl = 4 (v.h) dh cancels the 1 / (4 cos_v)).
double metal_albedo_normal_incidence(double alpha)
{
    auto lambda = [&](double c) {
        const double t2 = (1.0 - c * c) / (c * c);
        return 0.5 * (std::sqrt(1.0 + alpha * alpha * t2) - 1.0);
    };
    const int n = 400000;
    double total = 0.0;
    for (int i = 0; i < n; ++i)
    {
        const double t = (i + 0.5) * (kPi / 4.0) / n;  // theta_h < 45 degrees keeps l above the horizon
        const double c = std::cos(t), s = std::sin(t);
        const double den = c * c * alpha * alpha + s * s;
        const double d = alpha * alpha / (kPi * den * den);
        const double g2 = 1.0 / (1.0 + lambda(std::cos(2.0 * t)));
        total += d * g2 * c * s * 2.0 * kPi * (kPi / 4.0) / n;
    }
    return total;
}

SceneShadingMaterial make_material(glm::vec3 base, float roughness, float metallic, float f0)
{
    SceneShadingMaterial m;
    m.base_color = base;
    m.roughness = roughness;
    m.metallic = metallic;
    m.f0 = f0;
    return m;
}

}  // namespace

TEST_CASE("GGX D is normalized: integral of D cos_h over the hemisphere is 1", "[brdf]")
{
    for (double roughness : {0.045, 0.1, 0.3, 0.6, 1.0})
    {
        const double alpha = double(scene_ggx_alpha(float(roughness)));
        CHECK(alpha == Approx(roughness * roughness).epsilon(1e-6));
        const double integral = half_vector_quadrature(alpha, [&](double th, double) {
            return double(scene_ggx_d(float(alpha), float(std::cos(th)), float(std::sin(th) * std::sin(th)))) * std::cos(th);
        });
        INFO("roughness " << roughness);
        CHECK(integral == Approx(1.0).epsilon(2e-3));
    }
    CHECK(scene_ggx_alpha(0.0f) == Approx(0.045f * 0.045f));  // the clamp
    CHECK(scene_ggx_d(0.5f, -0.2f, 0.96f) == 0.0f);
}

TEST_CASE("Smith G1 of GGX passes the weak white furnace test (Heitz 2014)", "[brdf]")
{
    // integral over m of G1(o) D(m) <o.m>^+ / cos_o dm = 1 for every o: it holds only if Lambda
    // is the one that belongs to D (Heitz 2014, "Understanding the Masking-Shadowing Function", s.5).
    for (double roughness : {0.1, 0.4, 0.8, 1.0})
        for (double theta_o_deg : {0.0, 30.0, 60.0, 80.0})
        {
            const double alpha = roughness * roughness;
            const double to = theta_o_deg * kPi / 180.0;
            const glm::vec3 o = from_angles(to, 0.0);
            const double g1 = scene_smith_g1(float(alpha), float(std::cos(to)));
            const double integral = half_vector_quadrature(alpha, [&](double th, double ph) {
                const glm::vec3 m = from_angles(th, ph);
                const double om = std::max(0.0, double(glm::dot(o, m)));
                return g1 * double(scene_ggx_d(float(alpha), float(std::cos(th)), float(std::sin(th) * std::sin(th)))) * om / std::cos(to);
            });
            INFO("roughness " << roughness << " theta_o " << theta_o_deg);
            CHECK(integral == Approx(1.0).epsilon(3e-3));
        }
}

TEST_CASE("Smith Lambda and G2 against hand-derived values", "[brdf]")
{
    // alpha = 1, theta = 60 deg: tan^2 = 3, Lambda = (-1 + sqrt(1 + 3)) / 2 = 0.5.
    CHECK(scene_smith_lambda(1.0f, 0.5f) == Approx(0.5).epsilon(1e-6));
    // alpha = 0.5, theta = 60 deg: Lambda = (-1 + sqrt(1.75)) / 2.
    CHECK(scene_smith_lambda(0.5f, 0.5f) == Approx((-1.0 + std::sqrt(1.75)) / 2.0).epsilon(1e-6));
    CHECK(scene_smith_lambda(0.3f, 1.0f) == Approx(0.0).margin(1e-7));
    // Height-correlated: 1 / (1 + 0.5 + 0.5) for both at 60 degrees, alpha 1; separable would be 4/9.
    CHECK(scene_smith_g2(1.0f, 0.5f, 0.5f) == Approx(0.5).epsilon(1e-6));
    CHECK(scene_smith_g2(1.0f, 0.5f, -0.1f) == 0.0f);
    CHECK(scene_smith_g1(1.0f, 0.5f) == Approx(2.0 / 3.0).epsilon(1e-6));
}

TEST_CASE("Schlick Fresnel end points", "[brdf]")
{
    // F90 = saturate(50 F0): F0 = 0 reflects nothing, F0 = 0.01 half at grazing.
    CHECK(glm::length(scene_fresnel_schlick(glm::vec3(0.0f), 0.0f)) == 0.0f);
    CHECK(scene_fresnel_schlick(glm::vec3(0.01f), 0.0f).x == Approx(0.5f));
    // f0 = 0, metallic = 0: exactly Lambertian, base cos / pi, at every angle and roughness.
    const SceneShadingMaterial lambert = make_material(glm::vec3(0.3f, 0.6f, 0.9f), 0.2f, 0.0f, 0.0f);
    for (double tv : {0.0, 0.7, 1.5})
        for (double tl : {0.1, 0.9, 1.4})
        {
            const glm::vec3 fc = scene_brdf_cos(lambert, glm::vec3(0, 0, 1), from_angles(tv, 0.3), from_angles(tl, 2.0));
            CHECK(fc.y == Approx(0.6 * std::cos(tl) / kPi).epsilon(1e-5));
        }
    const glm::vec3 f0(0.04f, 0.5f, 1.0f);
    const glm::vec3 a = scene_fresnel_schlick(f0, 1.0f);
    const glm::vec3 b = scene_fresnel_schlick(f0, 0.0f);
    const glm::vec3 c = scene_fresnel_schlick(f0, 0.5f);
    for (int i = 0; i < 3; ++i)
    {
        CHECK(a[i] == Approx(f0[i]));
        CHECK(b[i] == Approx(1.0f));
        CHECK(c[i] == Approx(f0[i] + (1.0f - f0[i]) / 32.0f));
    }
}

TEST_CASE("BRDF reciprocity and the diffuse term", "[brdf]")
{
    Rng rng(17);
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    for (int i = 0; i < 20000; ++i)
    {
        const glm::vec3 v = from_angles(std::acos(0.02 + 0.98 * rng.uniform()), 2.0 * kPi * rng.uniform());
        const glm::vec3 l = from_angles(std::acos(0.02 + 0.98 * rng.uniform()), 2.0 * kPi * rng.uniform());
        const SceneShadingMaterial m = make_material(glm::vec3(rng.uniformf(), rng.uniformf(), rng.uniformf()),
                                                     0.05f + 0.95f * rng.uniformf(), rng.uniformf(), rng.uniformf() * 0.2f);
        const glm::vec3 fvl = scene_brdf_cos(m, n, v, l) / l.z;
        const glm::vec3 flv = scene_brdf_cos(m, n, l, v) / v.z;
        for (int c = 0; c < 3; ++c) REQUIRE(fvl[c] == Approx(flv[c]).epsilon(2e-4));
        // The diffuse term alone: (1 - metallic) base / pi * cos_l.
        SceneShadingMaterial black = m;
        black.base_color = glm::vec3(0.0f);
        black.metallic = 0.0f;
        SceneShadingMaterial lit = black;
        lit.base_color = m.base_color;
        const glm::vec3 diff = scene_brdf_cos(lit, n, v, l) - scene_brdf_cos(black, n, v, l);
        // (1 - F(n.l)) (1 - F(n.v)) base cos_l / pi, with Schlick's F of the dielectric F0 written out
        // (F90 = min(1, 50 F0)).
        const double f90 = std::min(1.0, 50.0 * double(m.f0));
        const double Fl = double(m.f0) + (f90 - double(m.f0)) * std::pow(1.0 - double(l.z), 5.0);
        const double Fv = double(m.f0) + (f90 - double(m.f0)) * std::pow(1.0 - double(v.z), 5.0);
        for (int c = 0; c < 3; ++c)
            REQUIRE(diff[c] == Approx((1.0 - Fl) * (1.0 - Fv) * m.base_color[c] * l.z / kPi).margin(2e-6));
    }
    // Below either horizon: zero.
    const SceneShadingMaterial m = make_material(glm::vec3(0.5f), 0.5f, 0.0f, 0.04f);
    CHECK(glm::length(scene_brdf_cos(m, n, glm::vec3(0, 0, 1), glm::normalize(glm::vec3(1, 0, -0.1f)))) == 0.0f);
    CHECK(glm::length(scene_brdf_cos(m, n, glm::normalize(glm::vec3(1, 0, -0.1f)), glm::vec3(0, 0, 1))) == 0.0f);
}

TEST_CASE("Directional albedo: a white metal stays within the weak furnace bound, a white dielectric is bounded", "[brdf]")
{
    const glm::vec3 n(0.0f, 0.0f, 1.0f);
    double worst_dielectric = 0.0;
    for (double roughness : {0.045, 0.2, 0.5, 1.0})
        for (double theta_v_deg : {0.0, 45.0, 75.0, 85.0})
        {
            const double alpha = double(scene_ggx_alpha(float(roughness)));
            const glm::vec3 v = from_angles(theta_v_deg * kPi / 180.0, 0.0);
            auto albedo = [&](const SceneShadingMaterial& m) {
                // Over half vectors: l = reflect(-v, h), dl = 4 (v.h) dh.
                return half_vector_quadrature(alpha, [&](double th, double ph) {
                    const glm::vec3 h = from_angles(th, ph);
                    const float vh = glm::dot(v, h);
                    if (!(vh > 0.0f)) return 0.0;
                    const glm::vec3 l = h * (2.0f * vh) - v;
                    if (!(l.z > 0.0f)) return 0.0;
                    return double(scene_brdf_cos(m, n, v, l).x) * 4.0 * double(vh);
                });
            };
            // Metal, base colour 1: F = 1, so albedo = integral of D G2 (v.h) / cos_v <= the weak
            // furnace integral with G1 (= 1), since G2 <= G1(v).
            const double metal = albedo(make_material(glm::vec3(1.0f), float(roughness), 1.0f, 0.04f));
            INFO("roughness " << roughness << " theta_v " << theta_v_deg << " metal albedo " << metal);
            CHECK(metal <= 1.0 + 3e-3);
            if (theta_v_deg == 0.0)
                CHECK(metal == Approx(metal_albedo_normal_incidence(alpha)).epsilon(3e-3));
            if (roughness < 0.3 && theta_v_deg < 80.0) CHECK(metal >= 0.95);  // single scattering loses little when smooth
            // White dielectric (the diffuse lobe over the whole hemisphere is not resolved by the
            // half-vector grid for small roughness, so the diffuse part is added in closed form: 1).
            // White dielectric: the specular part over half vectors, the diffuse part
            // (1 - F(v.h)) cos / pi over a cosine-weighted grid of light directions.
            const double spec = albedo(make_material(glm::vec3(0.0f), float(roughness), 0.0f, 0.04f));
            double diffuse = 0.0;
            const SceneShadingMaterial white = make_material(glm::vec3(1.0f), float(roughness), 0.0f, 0.04f);
            const SceneShadingMaterial black = make_material(glm::vec3(0.0f), float(roughness), 0.0f, 0.04f);
            const int nt = 400, np = 200;
            for (int i = 0; i < nt; ++i)
                for (int j = 0; j < np; ++j)
                {
                    // Cosine-weighted: sin^2 theta uniform; weight pi / (nt np) per cell / cos.
                    const double s2 = (i + 0.5) / nt;
                    const glm::vec3 l = from_angles(std::asin(std::sqrt(s2)), 2.0 * kPi * (j + 0.5) / np);
                    diffuse += double(scene_brdf_cos(white, n, v, l).x - scene_brdf_cos(black, n, v, l).x) / double(l.z) * kPi / (nt * np);
                }
            worst_dielectric = std::max(worst_dielectric, spec + diffuse);
        }
    // The (1 - F(n.l)) (1 - F(n.v)) weighting is approximate, not the layer's exact transmission;
    // a white dielectric stays at or below 1 (measured here: the worst case printed on failure).
    INFO("worst white dielectric albedo " << worst_dielectric);
    CHECK(worst_dielectric <= 1.0);
    CHECK(worst_dielectric > 0.85);
}

TEST_CASE("Checker and procedural normal follow their formulas", "[brdf]")
{
    SceneMaterial m;
    m.albedo_roughness = glm::vec4(0.8f, 0.7f, 0.6f, 0.5f);
    m.specular = glm::vec4(0.0f, 0.04f, 0.0f, 0.0f);
    m.checker_albedo_roughness = glm::vec4(0.1f, 0.2f, 0.3f, 0.01f);
    m.checker = glm::vec4(2.0f, 0.0f, 0.0f, 0.0f);  // cells of 0.5 m
    struct Probe { float u, v; bool second; };
    for (const Probe& p : {Probe{0.25f, 0.25f, false}, Probe{0.75f, 0.25f, true}, Probe{0.75f, 0.75f, false},
                           Probe{-0.25f, 0.25f, true}, Probe{-0.25f, -0.25f, false}, Probe{10.1f, 3.8f, true}})
    {
        const SceneShadingMaterial s = scene_material_at(m, p.u, p.v);
        INFO("u " << p.u << " v " << p.v);
        CHECK(s.base_color.x == (p.second ? 0.1f : 0.8f));
        CHECK(s.roughness == (p.second ? SCENE_MIN_ROUGHNESS : 0.5f));  // 0.01 is clamped
    }
    m.checker.x = 0.0f;
    CHECK(scene_material_at(m, 0.75f, 0.25f).base_color.x == 0.8f);
    // Non-finite coordinates: the base material, finite values.
    m.checker.x = 2.0f;
    CHECK(scene_material_at(m, std::nanf(""), 0.0f).base_color.x == 0.8f);

    // The normal: n' = normalize(n - dh/du T - dh/dv B) with h = A/(2 pi f) sin(2 pi f u) sin(2 pi f v).
    m.specular.z = 0.6f;  // amplitude
    m.specular.w = 3.0f;  // bumps per metre
    const glm::vec3 n(0, 1, 0), t(1, 0, 0);
    Rng rng(2);
    double max_tilt = 0.0;
    for (int i = 0; i < 2000; ++i)
    {
        const float u = rng.uniformf() * 4.0f - 2.0f, v = rng.uniformf() * 4.0f - 2.0f;
        const float sign = (i & 1) ? 1.0f : -1.0f;
        const glm::vec3 np = scene_perturbed_normal(m, u, v, n, t, sign);
        const double A = 0.6, f = 3.0;
        const double dhdu = A * std::cos(2 * kPi * f * u) * std::sin(2 * kPi * f * v);
        const double dhdv = A * std::sin(2 * kPi * f * u) * std::cos(2 * kPi * f * v);
        const glm::dvec3 b = glm::cross(glm::dvec3(n), glm::dvec3(t)) * double(sign);
        const glm::dvec3 ref = glm::normalize(glm::dvec3(n) - glm::dvec3(t) * dhdu - b * dhdv);
        REQUIRE(glm::length(glm::dvec3(np) - ref) < 2e-4);  // fp32 phase of u f
        max_tilt = std::max(max_tilt, std::acos(std::min(1.0, double(glm::dot(np, n)))));
    }
    CHECK(max_tilt <= std::atan(0.6) + 1e-4);
    CHECK(max_tilt >= std::atan(0.6) * 0.9);
    // Off, degenerate tangent, huge or NaN coordinates: a unit, finite normal.
    m.specular.z = 0.0f;
    CHECK(scene_perturbed_normal(m, 0.3f, 0.1f, n, t, 1.0f) == n);
    m.specular.z = 1.0f;
    CHECK(scene_perturbed_normal(m, 0.3f, 0.1f, n, glm::vec3(0.0f), 1.0f) == n);
    for (float u : {1e30f, -3e38f, std::nanf(""), INFINITY})
    {
        const glm::vec3 np = scene_perturbed_normal(m, u, 0.37f, n, t, 1.0f);
        CHECK(pdfsim_is_finite3(np));
        CHECK(glm::length(np) == Approx(1.0f).epsilon(1e-5));
    }
}

TEST_CASE("BRDF with bad input gives finite, non-negative values", "[brdf][adversarial]")
{
    const float nan = std::nanf(""), inf = INFINITY;
    const glm::vec3 n(0, 0, 1), v = glm::normalize(glm::vec3(0.3f, 0, 1)), l = glm::normalize(glm::vec3(-0.2f, 0.1f, 1));
    const SceneShadingMaterial good = make_material(glm::vec3(0.5f), 0.5f, 0.5f, 0.04f);
    for (int k = 0; k < 7; ++k)
    {
        SceneShadingMaterial m = good;
        glm::vec3 nn = n, vv = v, ll = l;
        if (k == 0) m.roughness = nan;
        if (k == 1) m.metallic = inf;
        if (k == 2) m.base_color = glm::vec3(nan, -1.0f, 1e30f);
        if (k == 3) m.f0 = -inf;
        if (k == 4) vv = glm::vec3(nan);
        if (k == 5) ll = glm::vec3(0.0f);
        if (k == 6) nn = glm::vec3(inf, 0, 0);
        const glm::vec3 f = scene_brdf_cos(m, nn, vv, ll);
        INFO("case " << k);
        CHECK(pdfsim_is_finite3(f));
        CHECK(f.x >= 0.0f);
        CHECK(f.y >= 0.0f);
        CHECK(f.z >= 0.0f);
    }
    // Mirror-like at the roughness clamp, exactly on the reflection direction: large but finite.
    const SceneShadingMaterial mirror = make_material(glm::vec3(1.0f), 0.0f, 1.0f, 1.0f);
    const glm::vec3 f = scene_brdf_cos(mirror, n, v, glm::vec3(-v.x, -v.y, v.z));
    CHECK(pdfsim_is_finite3(f));
    CHECK(f.x > 1000.0f);
}
