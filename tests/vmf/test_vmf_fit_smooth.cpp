// tests/vmf/test_vmf_fit_smooth.cpp - the Banerjee sharpness fit against the exact
// maximum-likelihood sharpness, the lobe from a mean direction, smoothing and the acceptance
// weight.
//
// References, all computed here: the ML sharpness solves coth k - 1/k = r (bisection in
// double); Banerjee et al. 2005: k = (3r - r^3) / (1 - r^2); smoothing k' = alpha k / (alpha + k)
// [docs/math.md s.5]; the similarity S = sqrt(C(2ka) C(2kb)) / C(kd) through
// vmf_ref::log_similarity (long double); acceptance S^beta with std::pow in double.
#include <catch2/catch.hpp>

#include "vmf_reference.hpp"
#include "vmf_worst.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

using namespace pdfsim;
using vmf_ref::ld;
using vmf_ref::Worst;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Mean cosine coth k - 1/k in double (series k/3 - k^3/45 + 2k^5/945 below 1e-3).
double mean_cosine_d(double k)
{
    if (k < 1e-3) return k / 3.0 - k * k * k / 45.0 + 2.0 * std::pow(k, 5.0) / 945.0;
    return 1.0 / std::tanh(k) - 1.0 / k;
}

// Exact ML sharpness: the k with coth k - 1/k = r, r in (0, 1), by bisection on log k over
// [1e-40, 1e12] (mean_cosine_d is increasing); 200 halvings reach double precision.
double ml_sharpness(double r)
{
    double lo = std::log(1e-40), hi = std::log(1e12);
    for (int i = 0; i < 200; ++i)
    {
        double mid = 0.5 * (lo + hi);
        (mean_cosine_d(std::exp(mid)) < r ? lo : hi) = mid;
    }
    return std::exp(0.5 * (lo + hi));
}

// Banerjee's closed form in double.
double banerjee_d(double r) { return r * (3.0 - r * r) / ((1.0 - r) * (1.0 + r)); }

// The similarity of two equal-sharpness lobes at angle theta, in long double, from the
// definition (vmf_ref::log_similarity with axes exact in long double).
ld log_similarity_equal(ld k, ld theta)
{
    // kd = |k mu_a + k mu_b| = 2 k cos(theta / 2); S = C(2k) / C(kd).
    return vmf_ref::log_c(2.0L * k) - vmf_ref::log_c(2.0L * k * std::cos(theta / 2.0L));
}

}  // namespace

TEST_CASE("vmf: Banerjee sharpness against the exact maximum-likelihood sharpness", "[vmf][fit]")
{
    // Reference: ml_sharpness (bisection, double). An earlier statement was "over-estimates the ML
    // k by at most about 4.3 % (near r = 0.7)". Measured on 20000 r in (0, 1): the overestimate
    // is 4.4 % at r = 0.7 but peaks at 4.94 % near r = 0.80 (vmf.h's contract now says so);
    // asserted is what holds: k_code / k_ml - 1 in [0, 0.05] wherever
    // k_ml < 1e5 (away from the 1e6 clamp), with the maximum in [0.049, 0.0495].
    Worst over;
    double min_ratio = 1.0;
    float min_at = 0.0f;
    std::vector<float> rs;
    for (int i = 1; i < 20000; ++i) rs.push_back(float(i) / 20000.0f);
    for (int n = 10; n <= 24; ++n) rs.push_back(1.0f - std::ldexp(1.0f, -n));
    for (float r : rs)
    {
        double kml = ml_sharpness(r);
        float k = pdfsim_vmf_sharpness_from_mean_length(r);
        REQUIRE(std::isfinite(k));
        REQUIRE(k <= PDFSIM_VMF_MAX_SHARPNESS);
        if (kml >= 1e5) continue;
        double ratio = double(k) / kml - 1.0;
        over.add(ratio, "r=%.6f", r);
        if (ratio < min_ratio) min_ratio = ratio, min_at = r;
    }
    VMF_REPORT("Banerjee vs ML: max overestimate %.5f at %s; min (k/k_ml - 1) %.3g at r=%.6f", over.value,
               over.where.c_str(), min_ratio, min_at);
    VMF_REPORT("Banerjee vs ML at r = 0.7: overestimate %.5f",
               double(pdfsim_vmf_sharpness_from_mean_length(0.7f)) / ml_sharpness(0.7f) - 1.0);
    INFO("max at " << over.where << ", min " << min_ratio << " at r=" << min_at);
    CHECK(over.value <= 0.0495);
    CHECK(over.value >= 0.049);     // the bound is attained, not just respected
    CHECK(min_ratio >= -1e-6);      // never an underestimate (float rounding aside)
}

TEST_CASE("vmf: Banerjee sharpness limits r to 0 and r to 1 and invalid r", "[vmf][fit]")
{
    // r -> 0: both the ML solution and Banerjee's form are 3r + O(r^3).
    for (float r : {1e-30f, 1e-20f, 1e-10f, 1e-6f, 1e-4f})
    {
        float k = pdfsim_vmf_sharpness_from_mean_length(r);
        CHECK(double(k) == Approx(3.0 * double(r)).epsilon(1e-6));
        CHECK(ml_sharpness(r) == Approx(3.0 * double(r)).epsilon(1e-6));  // the reference agrees
    }
    CHECK(pdfsim_vmf_sharpness_from_mean_length(0.0f) == 0.0f);

    // r -> 1: k grows like 1 / (1 - r) (both forms), stays finite and never exceeds the clamp;
    // it is non-decreasing in r over every float in [0.999, 1].
    float prev = 0.0f;
    for (float r = 0.999f; r < 1.0f; r = std::nextafter(r, 2.0f))
    {
        float k = pdfsim_vmf_sharpness_from_mean_length(r);
        REQUIRE(std::isfinite(k));
        REQUIRE(k <= PDFSIM_VMF_MAX_SHARPNESS);
        REQUIRE(k >= prev);
        prev = k;
        double ref = banerjee_d(r);
        if (ref < 0.5e6) REQUIRE(double(k) == Approx(ref).epsilon(1e-6));
    }
    CHECK(prev == PDFSIM_VMF_MAX_SHARPNESS);  // the largest float below 1 gives 1.7e7 -> clamp
    CHECK(pdfsim_vmf_sharpness_from_mean_length(0.999f) == Approx(banerjee_d(0.999f)).epsilon(1e-6));

    // Contract: r is clamped into [0, 1], r = 1 gives PDFSIM_VMF_MAX_SHARPNESS (no division
    // by zero); NaN is not finite, so it clamps to 0 (the uniform lobe).
    CHECK(pdfsim_vmf_sharpness_from_mean_length(1.0f) == PDFSIM_VMF_MAX_SHARPNESS);
    CHECK(pdfsim_vmf_sharpness_from_mean_length(1.5f) == PDFSIM_VMF_MAX_SHARPNESS);
    CHECK(pdfsim_vmf_sharpness_from_mean_length(1e30f) == PDFSIM_VMF_MAX_SHARPNESS);
    CHECK(pdfsim_vmf_sharpness_from_mean_length(kInf) == PDFSIM_VMF_MAX_SHARPNESS);
    CHECK(pdfsim_vmf_sharpness_from_mean_length(kNaN) == 0.0f);
    CHECK(pdfsim_vmf_sharpness_from_mean_length(-0.5f) == 0.0f);
    CHECK(pdfsim_vmf_sharpness_from_mean_length(-kInf) == 0.0f);
}

TEST_CASE("vmf: pdfsim_vmf_from_mean_direction gives axis v/|v| and the Banerjee sharpness and v = 0 uniform", "[vmf][fit]")
{
    // Reference: axis = v / |v| and k = banerjee_d(|v|), both in long double / double.
    const vmf_ref::V3 dirs[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, vmf_ref::unit({-0.2L, 0.7L, -0.68L})};
    for (const auto& d : dirs)
        for (float r : {1e-6f, 0.01f, 0.3f, 0.7f, 0.9f, 0.99f, 0.999f})
        {
            glm::vec3 v = vmf_ref::to_f(d * ld(r));
            PdfsimVmf l = pdfsim_vmf_from_mean_direction(v);
            double len = double(vmf_ref::len(vmf_ref::to_ld(v)));
            vmf_ref::V3 ref_axis = vmf_ref::unit(vmf_ref::to_ld(v));
            INFO("r=" << r << " dir=(" << double(d.x) << "," << double(d.y) << "," << double(d.z) << ")");
            CHECK(double(vmf_ref::len(vmf_ref::to_ld(l.axis) - ref_axis)) < 1e-6);
            // The code's float |v| differs from len by an ulp; Banerjee's k amplifies that by
            // about 1 / (1 - r) near 1, hence the tolerance.
            CHECK(double(l.sharpness) == Approx(banerjee_d(len)).epsilon(1e-6 + 3e-7 / (1.0 - r)));
        }
    // |v| > 1 is clamped to 1: the largest sharpness, axis still v / |v|.
    PdfsimVmf big = pdfsim_vmf_from_mean_direction(glm::vec3(0.0f, 3.0f, 4.0f));
    CHECK(big.sharpness == PDFSIM_VMF_MAX_SHARPNESS);
    CHECK(double(vmf_ref::len(vmf_ref::to_ld(big.axis) - vmf_ref::V3{0, 0.6L, 0.8L})) < 1e-6);
    // v = 0 or non-finite: the uniform lobe (sharpness 0, axis +z).
    for (glm::vec3 v : {glm::vec3(0.0f), glm::vec3(kNaN, 0.0f, 1.0f), glm::vec3(kInf, 0.0f, 0.0f)})
    {
        PdfsimVmf u = pdfsim_vmf_from_mean_direction(v);
        CHECK(u.sharpness == 0.0f);
        CHECK(u.axis == glm::vec3(0.0f, 0.0f, 1.0f));
    }
}

TEST_CASE("vmf: pdfsim_vmf_smooth is k' = alpha k / (alpha + k) and invalid alpha turns it off", "[vmf][smooth]")
{
    // Reference: alpha k / (alpha + k) in double, on the clamped k (contract: NaN, negative ->
    // 0; +Inf and > 1e6 -> 1e6). Bound: 3e-7 relative (three float operations).
    const glm::vec3 axis = vmf_ref::to_f(vmf_ref::unit({0.3L, -0.5L, 0.81L}));
    Worst worst;
    std::vector<float> ks = {0.0f, 1e-30f, 1e-6f, 1e-3f, 0.1f, 1.0f, 5.0f, 30.0f, 100.0f, 1e3f, 1e4f, 1e6f};
    for (float alpha : {1e-3f, 0.5f, 1.0f, 30.0f, 100.0f, 1e3f, 1e6f})
        for (float k : ks)
        {
            PdfsimVmf s = pdfsim_vmf_smooth(pdfsim_vmf_make(axis * 3.0f, k), alpha);
            double ref = double(alpha) * k / (double(alpha) + k);
            worst.add(vmf_ref::rel_err(s.sharpness, ref), "alpha=%g k=%g", alpha, k);
            CHECK(double(vmf_ref::len(vmf_ref::to_ld(s.axis) - vmf_ref::unit(vmf_ref::to_ld(axis)))) < 1e-6);
            CHECK(s.sharpness <= alpha * (1.0f + 2.4e-7f));  // smoothing caps k at alpha (to an ulp)
        }
    VMF_REPORT("smooth: max rel err %.3g at %s", worst.value, worst.where.c_str());
    INFO("worst at " << worst.where);
    CHECK(worst.value < 3e-7);

    // Delta lobes: k = +Inf is clamped to 1e6 first, so alpha = 100 gives 100 * 1e6 / (1e6 + 100).
    CHECK(double(pdfsim_vmf_smooth(pdfsim_vmf_make(axis, kInf), 100.0f).sharpness) ==
          Approx(100.0 * 1e6 / (1e6 + 100.0)).epsilon(1e-6));

    // alpha <= 0, NaN or +-Inf: k' = k (the lobe only sanitized by pdfsim_vmf_make).
    for (float alpha : {0.0f, -1.0f, -kInf, kNaN, kInf})
        for (float k : ks)
        {
            PdfsimVmf s = pdfsim_vmf_smooth(pdfsim_vmf_make(axis, k), alpha);
            CHECK(s.sharpness == k);
        }
    CHECK(pdfsim_vmf_smooth(PdfsimVmf{axis, kNaN}, kNaN).sharpness == 0.0f);
    CHECK(pdfsim_vmf_smooth(PdfsimVmf{axis, kInf}, 0.0f).sharpness == PDFSIM_VMF_MAX_SHARPNESS);
}

TEST_CASE("vmf: with alpha 100 and beta 10 two delta lobes fall to acceptance 1/e at about 3.6 degrees", "[vmf][smooth]")
{
    // Closed form: after smoothing both lobes have k' = alpha k / (alpha + k) (-> alpha for
    // k -> inf; the code clamps k to 1e6 first); S(theta) = C(2k') / C(2k' cos(theta / 2))
    // (long double); the angle solves beta log S = -1 (bisection). The small-angle form
    // S ~ exp(-k' theta^2 / 4) gives theta = 2 / sqrt(alpha beta) = 0.0632 rad = 3.62 deg.
    const double alpha = 100.0, beta = 10.0;
    auto solve = [&](auto accept_minus_inv_e) {
        double lo = 0.0, hi = 0.5;  // acceptance 1 at 0, ~0 at 0.5 rad
        for (int i = 0; i < 100; ++i)
        {
            double mid = 0.5 * (lo + hi);
            (accept_minus_inv_e(mid) > 0.0 ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
    };
    double k_ideal = alpha;                          // k -> infinity
    double k_clamped = alpha * 1e6 / (alpha + 1e6);  // k = +Inf clamped to 1e6, then smoothed
    double th_ideal = solve([&](double th) { return double(beta * log_similarity_equal(k_ideal, th)) + 1.0; });
    double th_clamped = solve([&](double th) { return double(beta * log_similarity_equal(k_clamped, th)) + 1.0; });
    double th_small = 2.0 / std::sqrt(alpha * beta);

    // The code: acceptance(similarity(smooth(a), smooth(b))) for delta lobes at angle theta.
    const vmf_ref::V3 base = vmf_ref::unit({0.3L, -0.5L, 0.81L});
    auto code_accept = [&](double th) {
        PdfsimVmf a = pdfsim_vmf_smooth(pdfsim_vmf_make(vmf_ref::to_f(base), kInf), float(alpha));
        PdfsimVmf b = pdfsim_vmf_smooth(pdfsim_vmf_make(vmf_ref::at_angle(base, th), kInf), float(alpha));
        return double(pdfsim_vmf_acceptance(pdfsim_vmf_similarity(a, b), float(beta), false, 0.5f));
    };
    double th_code = solve([&](double th) { return code_accept(th) - std::exp(-1.0); });
    const double deg = 180.0 / vmf_ref::kPi;
    VMF_REPORT("1/e angle (alpha 100, beta 10): closed form k'=100: %.5f deg, k'=99.99 (clamp): %.5f deg, "
               "small-angle 2/sqrt(alpha beta): %.5f deg, code: %.5f deg",
               th_ideal * deg, th_clamped * deg, th_small * deg, th_code * deg);
    // The code follows its closed form: the float acceptance (error ~1e-6, slope ~12 per rad
    // there) locates the angle to ~1e-7 rad; 2e-6 rad allowed.
    CHECK(std::fabs(th_code - th_clamped) < 2e-6);
    // The notes' "about 3.6 degrees": within 0.05 deg.
    CHECK(std::fabs(th_ideal * deg - 3.6) < 0.05);
    CHECK(std::fabs(th_code * deg - 3.6) < 0.05);
    // At the closed-form angle the code's acceptance is 1/e.
    CHECK(code_accept(th_clamped) == Approx(std::exp(-1.0)).epsilon(1e-5));
}

TEST_CASE("vmf: pdfsim_vmf_acceptance soft and hard modes", "[vmf][smooth]")
{
    // Reference: std::pow(s, beta) in double. Soft bound: |err| <= 1e-5 rel + 1.9e-35 (weights below e^-80 are 0; exp of
    // beta log s with |beta log s| <= 87 in the normal range: 87 * 6e-8 = 5e-6).
    Worst soft;
    const float betas[] = {0.1f, 0.5f, 1.0f, 3.0f, 10.0f, 30.0f, 100.0f};
    std::vector<float> ss = {0.0f, 1e-30f, 1e-6f, 0.5f, 1.0f};
    for (int i = 1; i < 1000; ++i) ss.push_back(float(i) / 1000.0f);
    for (float b : betas)
        for (float s : ss)
        {
            double ref = std::pow(double(s), double(b));
            float got = pdfsim_vmf_acceptance(s, b, false, 0.5f);
            REQUIRE(got >= 0.0f);
            REQUIRE(got <= 1.0f);
            soft.add(vmf_ref::err_ratio(got, ref, 1e-5, 1.9e-35), "s=%g beta=%g", s, b);
            // Hard mode: 1 when S^beta > threshold, else 0 (skip |S^beta - threshold| < 1e-5,
            // where float rounding may decide either way).
            for (float thr : {0.1f, 0.5f, 0.9f})
            {
                if (std::fabs(ref - thr) < 1e-5) continue;
                float hard = pdfsim_vmf_acceptance(s, b, true, thr);
                INFO("s=" << s << " beta=" << b << " threshold=" << thr);
                REQUIRE(hard == (ref > thr ? 1.0f : 0.0f));
            }
        }
    VMF_REPORT("acceptance soft: worst err/allowance %.3g at %s", soft.value, soft.where.c_str());
    INFO("worst at " << soft.where);
    CHECK(soft.value <= 1.0);

    // Contract: beta <= 0 or NaN -> exponent 1; S clamped into [0, 1] (NaN -> 0); result in [0, 1];
    // hard threshold NaN -> 0.5; the comparison is strict.
    for (float b : {0.0f, -2.0f, -kInf, kNaN})
    {
        CHECK(pdfsim_vmf_acceptance(0.3f, b, false, 0.5f) == Approx(0.3f).epsilon(1e-6));
        CHECK(pdfsim_vmf_acceptance(0.7f, b, false, 0.5f) == Approx(0.7f).epsilon(1e-6));
    }
    CHECK(pdfsim_vmf_acceptance(1.5f, 10.0f, false, 0.5f) == 1.0f);
    CHECK(pdfsim_vmf_acceptance(kInf, 10.0f, false, 0.5f) == 1.0f);
    CHECK(pdfsim_vmf_acceptance(-0.5f, 10.0f, false, 0.5f) == 0.0f);
    CHECK(pdfsim_vmf_acceptance(kNaN, 10.0f, false, 0.5f) == 0.0f);
    CHECK(pdfsim_vmf_acceptance(0.0f, 0.1f, false, 0.5f) == 0.0f);
    CHECK(pdfsim_vmf_acceptance(1.0f, 1e6f, false, 0.5f) == 1.0f);
    CHECK(pdfsim_vmf_acceptance(0.99f, 1e6f, false, 0.5f) == 0.0f);  // 0.99^1e6 underflows
    CHECK(pdfsim_vmf_acceptance(0.8f, 1.0f, true, kNaN) == 1.0f);    // NaN threshold -> 0.5
    CHECK(pdfsim_vmf_acceptance(0.3f, 1.0f, true, kNaN) == 0.0f);
    CHECK(pdfsim_vmf_acceptance(0.5f, 1.0f, true, 0.5f) == 0.0f);    // strict: 0.5 > 0.5 is false
    CHECK(pdfsim_vmf_acceptance(1.0f, 1.0f, true, 1.0f) == 0.0f);
    CHECK(pdfsim_vmf_acceptance(1.0f, 1.0f, true, 0.999f) == 1.0f);
    for (float s : {kNaN, -kInf, -1.0f, 0.0f, 0.5f, 1.0f, 2.0f, kInf})
        for (float b : {kNaN, -1.0f, 0.0f, 1.0f, 30.0f, kInf})
            for (bool hard : {false, true})
            {
                float w = pdfsim_vmf_acceptance(s, b, hard, 0.5f);
                CHECK(w >= 0.0f);
                CHECK(w <= 1.0f);
            }
}
