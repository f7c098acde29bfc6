// tests/vmf/test_vmf_sample.cpp - pdfsim_vmf_sample against the exact vMF distribution.
//
// Reference distribution: for a lobe of sharpness k about mu, t = 1 - dot(mu, w) has the CDF
// F(t) = (1 - exp(-k t)) / (1 - exp(-2k)) (F(t) = t / 2 for k = 0), and the azimuth about mu
// is uniform, independent of t. Bins: 20 in F(t) (equal probability by construction) times 8
// in azimuth = 160 bins of probability 1/160. Test: Pearson chi-square with 159 degrees of
// freedom, rejected at p = 1e-4 (critical value from the Wilson-Hilferty approximation,
// computed below). The joint test has little power against a small defect in one marginal,
// so the two marginals are tested too (20 bins in F(t), 32 in azimuth; 19 and 31 dof, same
// p). Samples: N = 200000 per k from std::mt19937 with fixed seeds, so the test is
// deterministic; the false-alarm rate of a correct sampler is at most 3e-4 per k.
#include <catch2/catch.hpp>

#include "vmf_reference.hpp"

#include <cmath>
#include <initializer_list>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace pdfsim;
using vmf_ref::ld;
using vmf_ref::V3;

namespace {

constexpr int kTBins = 20;
constexpr int kPhiBins = 8;
constexpr int kPhiMarginalBins = 32;
constexpr int kSamples = 200000;

// u in [0, 1) as a float with 24 random bits (exactly representable, never 1).
float uniform01(std::mt19937& rng) { return float(rng() >> 8) * (1.0f / 16777216.0f); }

// Upper p-quantile of the standard normal by bisection on 0.5 erfc(z / sqrt 2) = p.
double normal_upper_quantile(double p)
{
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i)
    {
        double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(mid / std::sqrt(2.0)) > p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// Wilson-Hilferty: chi2_p(nu) ~ nu (1 - 2 / (9 nu) + z_p sqrt(2 / (9 nu)))^3.
double chi2_critical(double nu, double p)
{
    double z = normal_upper_quantile(p);
    double c = 2.0 / (9.0 * nu);
    return nu * std::pow(1.0 - c + z * std::sqrt(c), 3.0);
}

// CDF of t = 1 - cos(theta) under a lobe of sharpness k (long double, expm1 form).
ld cdf_t(ld k, ld t)
{
    if (k == 0.0L) return t / 2.0L;
    return std::expm1(-k * t) / std::expm1(-2.0L * k);
}

// Mean cosine coth k - 1/k and its variance 1/k^2 - 1/sinh^2 k (the derivative of the mean),
// long double; series below 1e-3 (k/3 - k^3/45, 1/3 - k^2/15).
ld mean_cos(ld k)
{
    if (k < 1e-3L) return k / 3.0L - k * k * k / 45.0L;
    return 1.0L / std::tanh(k) - 1.0L / k;
}
ld var_cos(ld k)
{
    if (k < 1e-3L) return 1.0L / 3.0L - k * k / 15.0L;
    ld s = k > 5000.0L ? 0.0L : 1.0L / std::sinh(k);
    return 1.0L / (k * k) - s * s;
}

}  // namespace

TEST_CASE("vmf: pdfsim_vmf_sample follows the vMF distribution (chi-square and mean cosine)", "[vmf][sample]")
{
    const double nu = kTBins * kPhiBins - 1;
    const double crit = chi2_critical(nu, 1e-4);
    VMF_REPORT("chi-square critical value (nu = %g, p = 1e-4, Wilson-Hilferty): %.2f (z = %.4f)", nu, crit,
               normal_upper_quantile(1e-4));
    // Wilson-Hilferty is accurate to 0.04 % here: the exact 0.9999 quantile for 159 dof is
    // 234.01 (regularized upper incomplete gamma, continued fraction, evaluated offline).
    CHECK(crit == Approx(234.01).margin(0.5));

    struct Case
    {
        float k;
        V3 axis;
        std::uint32_t seed;
    };
    // Axes on both sides of z = 0 (pdfsim's basis branches on the sign of z) and one not unit.
    const Case cases[] = {
        {0.0f, vmf_ref::unit({0.3L, -0.5L, 0.81L}), 11u},
        {0.5f, vmf_ref::unit({-0.2L, 0.7L, -0.68L}), 12u},
        {5.0f, {0, 0, -1}, 13u},
        {50.0f, vmf_ref::unit({0.3L, -0.5L, 0.81L}), 14u},
        {5000.0f, vmf_ref::unit({-0.2L, 0.7L, -0.68L}), 15u},
    };
    for (const Case& c : cases)
    {
        glm::vec3 axis_f = vmf_ref::to_f(c.axis) * 2.5f;  // the code normalizes the axis
        PdfsimVmf lobe = pdfsim_vmf_make(axis_f, c.k);
        V3 mu = vmf_ref::unit(vmf_ref::to_ld(axis_f));
        V3 e1 = vmf_ref::perpendicular(mu), e2 = vmf_ref::cross(mu, e1);
        std::mt19937 rng(c.seed);
        std::vector<long> counts(kTBins * kPhiBins, 0), counts_t(kTBins, 0), counts_phi(kPhiMarginalBins, 0);
        ld sum_cos = 0.0L;
        double max_len_err = 0.0;
        for (int i = 0; i < kSamples; ++i)
        {
            float u0 = uniform01(rng), u1 = uniform01(rng);
            glm::vec3 w = pdfsim_vmf_sample(lobe, glm::vec2(u0, u1));
            REQUIRE(std::isfinite(w.x));
            REQUIRE(std::isfinite(w.y));
            REQUIRE(std::isfinite(w.z));
            V3 wl = vmf_ref::to_ld(w);
            max_len_err = std::max(max_len_err, double(std::fabs(vmf_ref::len(wl) - 1.0L)));
            V3 wu = vmf_ref::unit(wl);
            V3 d = mu - wu;
            ld t = 0.5L * vmf_ref::dot(d, d);
            sum_cos += 1.0L - t;
            int tb = std::min(kTBins - 1, int(cdf_t(c.k, t) * kTBins));
            ld phi = std::atan2(vmf_ref::dot(wu, e2), vmf_ref::dot(wu, e1));  // (-pi, pi]
            int pb = std::min(kPhiBins - 1, int((phi + vmf_ref::kPiL) / (2.0L * vmf_ref::kPiL) * kPhiBins));
            ++counts[size_t(tb * kPhiBins + pb)];
            ++counts_t[size_t(tb)];
            ++counts_phi[size_t(std::min(kPhiMarginalBins - 1,
                                         int((phi + vmf_ref::kPiL) / (2.0L * vmf_ref::kPiL) * kPhiMarginalBins)))];
        }
        auto chi_square = [](const std::vector<long>& n) {
            double expected = double(kSamples) / double(n.size()), chi2 = 0.0;
            for (long x : n) chi2 += (double(x) - expected) * (double(x) - expected) / expected;
            return chi2;
        };
        double chi2 = chi_square(counts), chi2_t = chi_square(counts_t), chi2_phi = chi_square(counts_phi);
        double crit_t = chi2_critical(kTBins - 1, 1e-4), crit_phi = chi2_critical(kPhiMarginalBins - 1, 1e-4);
        ld mean = sum_cos / kSamples;
        ld sigma = std::sqrt(var_cos(c.k) / kSamples);
        double z = double((mean - mean_cos(c.k)) / sigma);
        VMF_REPORT("sample k=%g: chi2 joint %.1f (crit %.1f), t %.1f (crit %.1f), phi %.1f (crit %.1f), mean cos %.8Lf "
                   "vs %.8Lf (%.2f sigma), max ||w|-1| %.3g",
                   c.k, chi2, crit, chi2_t, crit_t, chi2_phi, crit_phi, mean, mean_cos(c.k), z, max_len_err);
        INFO("k=" << c.k << " chi2=" << chi2 << " chi2_t=" << chi2_t << " chi2_phi=" << chi2_phi << " z=" << z);
        // Wilson-Hilferty for 19 and 31 dof: 51.1 and 69.3 against the exact 50.80 and 69.11
        // (incomplete gamma, offline): slightly conservative.
        CHECK(chi2 < crit);
        CHECK(chi2_t < crit_t);
        CHECK(chi2_phi < crit_phi);
        CHECK(std::fabs(z) < 5.0);
        // Unit length: pdfsim_safe_normalize in float32, a few ulp.
        CHECK(max_len_err < 1e-6);
    }
}

TEST_CASE("vmf: pdfsim_vmf_sample edge inputs stay finite unit vectors", "[vmf][sample]")
{
    // Contract: u is clamped into [0, 1]; the sharpness is clamped like everywhere else.
    // Expected: finite unit vectors; u0 = 0 maps to the far end of the CDF (t = 2, w = -mu),
    // u0 -> 1 to mu (t = 0).
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const glm::vec3 axis = vmf_ref::to_f(vmf_ref::unit({0.3L, -0.5L, 0.81L}));
    for (float k : {0.0f, 1e-30f, 1e-4f, 1.0f, 100.0f, 1e4f, 1e6f, inf, nan, -1.0f})
        for (float u0 : {0.0f, 1e-7f, 0.5f, 0.99999994f, 1.0f, nan, -1.0f, 2.0f})
            for (float u1 : {0.0f, 0.5f, 0.99999994f, nan})
            {
                glm::vec3 w = pdfsim_vmf_sample(pdfsim_vmf_make(axis, k), glm::vec2(u0, u1));
                INFO("k=" << k << " u0=" << u0 << " u1=" << u1);
                REQUIRE(std::isfinite(w.x));
                REQUIRE(std::isfinite(w.y));
                REQUIRE(std::isfinite(w.z));
                REQUIRE(std::fabs(glm::length(w) - 1.0f) < 1e-6f);
            }
    // u0 = 1 gives t = 0 (the axis); u0 = 0 gives t = 2 (the antipode) for every k.
    for (float k : {0.0f, 1.0f, 100.0f, 1e4f})
    {
        glm::vec3 a = pdfsim_vmf_sample(pdfsim_vmf_make(axis, k), glm::vec2(1.0f, 0.3f));
        glm::vec3 b = pdfsim_vmf_sample(pdfsim_vmf_make(axis, k), glm::vec2(0.0f, 0.3f));
        INFO("k=" << k);
        CHECK(glm::dot(a, axis) > 1.0f - 1e-6f);
        CHECK(glm::dot(b, axis) < -1.0f + 1e-6f);
    }
    // The far tail of a sharp lobe: k = 1e4, u0 = 2^-23 (on the 24-bit grid, so 1 - u0 is exact
    // in float) inverts the CDF to t = -log(2^-23) / k = 1.59e-3 (long double).
    const float u_tail = std::ldexp(1.0f, -23);
    glm::vec3 w = pdfsim_vmf_sample(pdfsim_vmf_make(axis, 1e4f), glm::vec2(u_tail, 0.3f));
    ld t = vmf_ref::one_minus_cos_ref(w, axis);
    CHECK(double(t) == Approx(double(-std::log(ld(u_tail)) / 1e4L)).epsilon(1e-4));
}
