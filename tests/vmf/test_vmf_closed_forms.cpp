// tests/vmf/test_vmf_closed_forms.cpp - vmf.h against closed forms evaluated in double or
// long double inside this file, and the float32 accuracy sweep over sharpness and angle.
//
// Every expected value is written from the definitions (see vmf_reference.hpp):
// C(k) = k / (4 pi sinh k), A(k) = k / (1 - exp(-2k)), mean cosine coth k - 1/k,
// I = C(ka) C(kb) / C(kd), S = I_ab / sqrt(I_aa I_bb). The code under test is never used to
// make its own expected value.
#include <catch2/catch.hpp>

#include "vmf_reference.hpp"
#include "vmf_worst.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <string>
#include <vector>

using namespace pdfsim;
using vmf_ref::ld;
using vmf_ref::Worst;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Sharpness values of the sweeps: exactly 0, 1e-30, 8 per decade from 1e-8 to 1e4, and the
// values on both sides of the code's branch points (1e-4: series of A; 0.01: series of the
// mean cosine).
std::vector<float> sweep_sharpness()
{
    std::vector<float> k = {0.0f, 1e-30f, 1e-20f, 9.9e-5f, 1e-4f, 1.01e-4f, 9.9e-3f, 1e-2f, 1.01e-2f};
    for (int e = -64; e <= 32; ++e) k.push_back(float(std::pow(10.0, e / 8.0)));
    return k;
}

// Angles between the two axes of a pair (rad), identical to opposite.
const double kAngles[] = {0.0, 1e-4, 1e-2, 0.1, 1.0, 2.0, vmf_ref::kPi};

// Base axes: +z, -z (the other branch of any z-sign basis), +x and a general direction.
std::vector<vmf_ref::V3> base_axes()
{
    return {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, vmf_ref::unit({0.3L, -0.5L, 0.81L})};
}

// C(k) = k / (4 pi sinh k) in double, C(0) = 1 / (4 pi) (finite for k <= 710).
double c_double(double k) { return k == 0.0 ? 1.0 / (4.0 * vmf_ref::kPi) : k / (4.0 * vmf_ref::kPi * std::sinh(k)); }

// log C(k) in double: log k - log(4 pi) - log sinh k, log sinh k = k - log 2 + log1p(-exp(-2k))
// above 1 (stable to any k), log(sinh k) below.
double log_c_double(double k)
{
    if (k == 0.0) return -std::log(4.0 * vmf_ref::kPi);
    double log_sinh = k > 1.0 ? k - std::log(2.0) + std::log1p(-std::exp(-2.0 * k)) : std::log(std::sinh(k));
    return std::log(k) - std::log(4.0 * vmf_ref::kPi) - log_sinh;
}

// coth k - 1/k in long double: series k/3 - k^3/45 + 2k^5/945 - k^7/4725 below 1e-3
// (truncation < 1e-25 relative), the definition above.
ld mean_cosine_ld(ld k)
{
    if (k < 1e-3L) return k / 3.0L - k * k * k / 45.0L + 2.0L * std::pow(k, 5.0L) / 945.0L - std::pow(k, 7.0L) / 4725.0L;
    return 1.0L / std::tanh(k) - 1.0L / k;
}

}  // namespace

TEST_CASE("vmf: pdfsim_vmf_a matches k / (1 - exp(-2k)) in double", "[vmf]")
{
    // Reference: k / -std::expm1(-2k) in double; A(0) = 1/2 (the limit).
    Worst worst;
    std::vector<float> ks = sweep_sharpness();
    for (int e = 33; e <= 52; ++e) ks.push_back(float(std::pow(10.0, e / 8.0)));  // to 3e6
    ks.push_back(4.0e6f);
    for (float k : ks)
    {
        double ref = k == 0.0f ? 0.5 : double(k) / -std::expm1(-2.0 * double(k));
        float got = pdfsim_vmf_a(k);
        REQUIRE(std::isfinite(got));
        worst.add(vmf_ref::rel_err(got, ref), "k=%g", k);
    }
    VMF_REPORT("pdfsim_vmf_a: max rel err %.3g at %s (%ld values)", worst.value, worst.where.c_str(), worst.count);
    INFO("worst at " << worst.where);
    // float32: expm1 (~1e-7) plus one division, i.e. a few ulp (ulp = 6e-8).
    CHECK(worst.value < 3e-7);

    // Contract: k is clamped into [0, 4e6]; NaN and negative values give A(0) = 1/2.
    CHECK(pdfsim_vmf_a(0.0f) == 0.5f);
    CHECK(pdfsim_vmf_a(kNaN) == 0.5f);
    CHECK(pdfsim_vmf_a(-3.0f) == 0.5f);
    CHECK(pdfsim_vmf_a(-kInf) == 0.5f);
    CHECK(pdfsim_vmf_a(kInf) == 4.0e6f);
    CHECK(pdfsim_vmf_a(1e30f) == 4.0e6f);
}

TEST_CASE("vmf: pdfsim_vmf_normalization matches k / (4 pi sinh k) in double", "[vmf]")
{
    // Reference c_double (double, finite up to k = 710). Where C(k) is below the float32
    // normal range (k > ~90) the float result is a denormal or 0: an absolute bound 1e-40
    // applies there.
    Worst worst;
    std::vector<float> ks = sweep_sharpness();
    for (float k = 1.0f; k <= 700.0f; k += 3.7f) ks.push_back(k);
    for (float k : ks)
    {
        if (k > 700.0f) continue;
        float got = pdfsim_vmf_normalization(k);
        REQUIRE(std::isfinite(got));
        REQUIRE(got >= 0.0f);
        worst.add(vmf_ref::err_ratio(got, c_double(k), 1e-6, 1e-40), "k=%g", k);
    }
    VMF_REPORT("pdfsim_vmf_normalization: worst err/(1e-6 rel + 1e-40) = %.3g at %s", worst.value, worst.where.c_str());
    INFO("worst at " << worst.where);
    CHECK(worst.value <= 1.0);

    // Far past the float range the value is exactly 0 (never NaN or Inf), and sanitized input
    // (NaN, negative -> uniform; +Inf -> the clamp) follows the contract.
    CHECK(pdfsim_vmf_normalization(1e4f) == 0.0f);
    CHECK(pdfsim_vmf_normalization(kInf) == 0.0f);
    CHECK(pdfsim_vmf_normalization(kNaN) == Approx(1.0 / (4.0 * vmf_ref::kPi)).epsilon(1e-6));
    CHECK(pdfsim_vmf_normalization(-1.0f) == Approx(1.0 / (4.0 * vmf_ref::kPi)).epsilon(1e-6));
}

TEST_CASE("vmf: pdfsim_vmf_log_normalization matches log k - log 4pi - log sinh k up to 1e4", "[vmf]")
{
    // Reference log_c_double (double, log-space, finite for every k). The float32 result has
    // magnitude up to 1e4 (ulp 1e-3 there), so the bound is relative to max(1, |ref|):
    // |err| <= 3e-7 max(1, |ref|), i.e. a few ulp of the result.
    Worst worst;
    std::vector<float> ks = sweep_sharpness();
    for (float k = 1.0f; k <= 1e4f; k *= 1.07f) ks.push_back(k);
    ks.push_back(1e4f);
    for (float k : ks)
    {
        double ref = log_c_double(k);
        float got = pdfsim_vmf_log_normalization(k);
        REQUIRE(std::isfinite(got));
        worst.add(std::fabs(got - ref) / std::max(1.0, std::fabs(ref)), "k=%g", k);
    }
    VMF_REPORT("pdfsim_vmf_log_normalization: max |err|/max(1,|ref|) %.3g at %s", worst.value, worst.where.c_str());
    INFO("worst at " << worst.where);
    CHECK(worst.value < 3e-7);

    // Clamped input: +Inf and 1e30 give log C(1e6); NaN gives log C(0) = -log(4 pi).
    CHECK(pdfsim_vmf_log_normalization(kInf) == Approx(log_c_double(1e6)).epsilon(1e-6));
    CHECK(pdfsim_vmf_log_normalization(1e30f) == Approx(log_c_double(1e6)).epsilon(1e-6));
    CHECK(pdfsim_vmf_log_normalization(kNaN) == Approx(-std::log(4.0 * vmf_ref::kPi)).epsilon(1e-6));
}

TEST_CASE("vmf: pdfsim_vmf_mean_cosine matches coth k - 1/k in long double", "[vmf]")
{
    // Reference mean_cosine_ld (long double). The contract says "always in [0, 1)" and gives no
    // accuracy; asked here is relative 1e-5, the float32 accuracy every other vmf.h function
    // meets with a wide margin (they reach 1e-7 to 1e-5). Known failure: the formula
    // (1 + e) / (1 - e) - 1/k cancels for 0.01 <= k < ~1 (0.4 % error at k = 0.0103).
    Worst worst;
    std::vector<float> ks = sweep_sharpness();
    for (float k = 1e-3f; k <= 10.0f; k *= 1.01f) ks.push_back(k);
    for (float k : ks)
    {
        float got = pdfsim_vmf_mean_cosine(k);
        REQUIRE(std::isfinite(got));
        REQUIRE(got >= 0.0f);
        REQUIRE(got < 1.0f);
        if (k == 0.0f)
            CHECK(got == 0.0f);
        else
            worst.add(vmf_ref::rel_err(got, mean_cosine_ld(k)), "k=%g", k);
    }
    VMF_REPORT("pdfsim_vmf_mean_cosine: max rel err %.3g at %s", worst.value, worst.where.c_str());
    INFO("worst at " << worst.where);
    CHECK(worst.value < 1e-5);
    // Sanitized input: NaN -> 0, +Inf -> the clamp 1e6 (1 - 1e-6, which rounds below 1).
    CHECK(pdfsim_vmf_mean_cosine(kNaN) == 0.0f);
    CHECK(pdfsim_vmf_mean_cosine(kInf) == Approx(1.0 - 1e-6).epsilon(1e-7));
}

TEST_CASE("vmf: similarity limits for uniform pairs and uniform vs sharp and identical lobes", "[vmf]")
{
    // Closed forms [docs/math.md s.4, derived from S = sqrt(C(2ka) C(2kb)) / C(kd)]:
    // two uniform lobes -> 1; uniform vs k -> sqrt(tanh(k) / k); identical lobes -> 1.
    const std::vector<vmf_ref::V3> axes = base_axes();
    std::vector<float> ks = sweep_sharpness();
    ks.push_back(1e6f);
    ks.push_back(kInf);  // clamped to 1e6

    SECTION("two uniform lobes give S = 1 and I = 1 / (4 pi)")
    {
        for (auto a : axes)
            for (auto b : axes)
            {
                PdfsimVmf la = pdfsim_vmf_make(vmf_ref::to_f(a), 0.0f);
                PdfsimVmf lb = pdfsim_vmf_make(vmf_ref::to_f(b), 0.0f);
                CHECK(pdfsim_vmf_similarity(la, lb) == Approx(1.0).epsilon(1e-6));
                CHECK(pdfsim_vmf_similarity(la, lb) <= 1.0f);
                CHECK(pdfsim_vmf_product_integral(la, lb) == Approx(1.0 / (4.0 * vmf_ref::kPi)).epsilon(1e-6));
                CHECK(pdfsim_vmf_similarity_large_sharpness(la, lb) == 1.0f);
            }
    }
    SECTION("uniform vs sharpness k gives sqrt(tanh(k) / k)")
    {
        Worst worst;
        for (float k : ks)
            for (auto a : axes)
            {
                double kk = double(pdfsim_vmf_clamp_sharpness(k));  // the contract's clamp, Inf -> 1e6
                if (!std::isfinite(k)) kk = 1e6;
                double ref = kk == 0.0 ? 1.0 : std::sqrt(std::tanh(kk) / kk);
                PdfsimVmf u = pdfsim_vmf_make(vmf_ref::to_f(axes[3]), 0.0f);
                PdfsimVmf s = pdfsim_vmf_make(vmf_ref::to_f(a), k);
                float s1 = pdfsim_vmf_similarity(u, s), s2 = pdfsim_vmf_similarity(s, u);
                worst.add(vmf_ref::rel_err(s1, ref), "k=%g (uniform first)", k);
                worst.add(vmf_ref::rel_err(s2, ref), "k=%g (uniform second)", k);
                // The large-sharpness form: 2 sqrt(0 k) / k = 0 for any k > 0 [vmf.h contract].
                if (kk > 0.0) CHECK(pdfsim_vmf_similarity_large_sharpness(u, s) == 0.0f);
            }
        VMF_REPORT("uniform vs k: max rel err %.3g at %s", worst.value, worst.where.c_str());
        INFO("worst at " << worst.where);
        CHECK(worst.value < 1e-5);
    }
    SECTION("identical lobes give S = 1")
    {
        Worst worst;
        for (float k : ks)
            for (auto a : axes)
            {
                glm::vec3 ax = vmf_ref::to_f(a);
                PdfsimVmf la = pdfsim_vmf_make(ax, k);
                float s = pdfsim_vmf_similarity(la, la);
                REQUIRE(s <= 1.0f);
                worst.add(1.0 - s, "k=%g", k);
                // The same lobe given through a scaled axis (normalized by the code).
                PdfsimVmf lb = pdfsim_vmf_make(ax * 7.5f, k);
                worst.add(1.0 - pdfsim_vmf_similarity(la, lb), "k=%g (scaled axis)", k);
                worst.add(1.0 - pdfsim_vmf_similarity_large_sharpness(la, la), "k=%g (large-k form)", k);
            }
        VMF_REPORT("identical lobes: max 1 - S %.3g at %s", worst.value, worst.where.c_str());
        INFO("worst at " << worst.where);
        CHECK(worst.value < 1e-6);
    }
}

TEST_CASE("vmf: S < 1 for non-identical lobes", "[vmf]")
{
    // Exact S (long double, vmf_ref::log_similarity) is < 1 for every non-identical pair. In
    // float32 the code must show it wherever the exact value is resolvably below 1
    // (1 - S_exact > 1e-5): S_float < 1 there, never above 1 anywhere.
    std::vector<float> ks = sweep_sharpness();
    const std::vector<vmf_ref::V3> axes = base_axes();
    long resolvable = 0, above_one = 0, not_below_one = 0;
    Worst ref_above_one;
    std::string first_bad = "(none)";
    for (auto a : axes)
        for (double th : kAngles)
        {
            glm::vec3 ma = vmf_ref::to_f(a), mb = vmf_ref::at_angle(a, th);
            for (float ka : ks)
                for (float kb : ks)
                {
                    float s = pdfsim_vmf_similarity(pdfsim_vmf_make(ma, ka), pdfsim_vmf_make(mb, kb));
                    if (!(s <= 1.0f)) ++above_one;
                    bool identical = ka == kb && (th == 0.0 || ka == 0.0f);
                    if (identical) continue;
                    ld exact = std::exp(vmf_ref::log_similarity(ma, ka, mb, kb));
                    ref_above_one.add(double(exact - 1.0L), "ka=%g kb=%g theta=%g", ka, kb, th);
                    if (1.0L - exact > 1e-5L)
                    {
                        ++resolvable;
                        if (!(s < 1.0f) && not_below_one++ == 0)
                            first_bad = "ka=" + std::to_string(ka) + " kb=" + std::to_string(kb) +
                                        " theta=" + std::to_string(th);
                    }
                }
        }
    INFO("first pair with S_float >= 1 although S_exact < 1 - 1e-5: " << first_bad);
    CHECK(above_one == 0);
    CHECK(not_below_one == 0);
    CHECK(resolvable > 10000);
    CHECK(ref_above_one.value <= 1e-15);  // the reference itself (long-double rounding)
}

TEST_CASE("vmf: large-sharpness similarity: its closed form and its documented error", "[vmf]")
{
    // Its own closed form (Iwasaki et al. 2012), in long double:
    // S_sg = 2 sqrt(ka kb) / (ka + kb) * exp(ka kb / (ka + kb) (cos - 1)), with the bound of
    // the float32 sweep below (1e-4 relative, 1e-36 absolute; same exponent argument).
    std::vector<float> ks = sweep_sharpness();
    const std::vector<vmf_ref::V3> axes = base_axes();
    Worst own;
    for (auto a : axes)
        for (float ka : ks)
            for (float kb : ks)
                for (double th : kAngles)
                {
                    if (ka + kb == 0.0f) continue;  // both uniform: 1, tested above
                    glm::vec3 ma = vmf_ref::to_f(a), mb = vmf_ref::at_angle(a, th);
                    ld omc = vmf_ref::one_minus_cos_ref(ma, mb);
                    ld sum = ld(ka) + ld(kb);
                    ld ref = 2.0L * std::sqrt(ld(ka)) * std::sqrt(ld(kb)) / sum * std::exp(-ld(ka) * ld(kb) / sum * omc);
                    float got = pdfsim_vmf_similarity_large_sharpness(pdfsim_vmf_make(ma, ka), pdfsim_vmf_make(mb, kb));
                    REQUIRE(std::isfinite(got));
                    REQUIRE(got >= 0.0f);
                    REQUIRE(got <= 1.0f);
                    own.add(vmf_ref::err_ratio(got, ref, 1e-4, 1e-36), "ka=%g kb=%g theta=%g", ka, kb, th);
                }
    VMF_REPORT("large-k form vs own closed form: worst err/(1e-4 rel + 1e-36) %.3g at %s", own.value, own.where.c_str());
    INFO("worst at " << own.where);
    CHECK(own.value <= 1.0);

    // Against the exact S (long double). The notes claim "under 1 % error for k >= 5".
    // (a) At small angles (theta <= 0.01 rad) that holds for ka, kb in [5, 1e4].
    // (b) Over the whole overlap region (the angles where the exact S >= 1/e; farther apart
    //     both values are ~0) it does not: for equal k the expansion of the two forms gives a
    //     relative error of theta^2/8 - k theta^4/64, i.e. 1/(4k) at S = 1/e (theta^2 = 4/k),
    //     5 % at k = 5. Asserted here: error < 0.3 / min(ka, kb) there.
    Worst small, overlap, overlap_k5;
    for (double ka = 5.0; ka <= 1e4; ka *= 1.25)
        for (double kb = 5.0; kb <= 1e4; kb *= 1.25)
        {
            for (double th = 0.0; th < 3.0; th += (th < 0.02 ? 1e-4 : 0.005))
            {
                glm::vec3 ma(0, 0, 1), mb = vmf_ref::at_angle({0, 0, 1}, th);
                ld exact = std::exp(vmf_ref::log_similarity(ma, ka, mb, kb));
                if (exact < std::exp(-1.0L) && th > 0.01) break;
                ld omc = vmf_ref::one_minus_cos_ref(ma, mb);
                ld sg = 2.0L * std::sqrt(ld(ka * kb)) / ld(ka + kb) * std::exp(-ld(ka) * ld(kb) / ld(ka + kb) * omc);
                double e = double(std::fabs(sg - exact) / exact);
                if (th <= 0.01 + 1e-12) small.add(e, "ka=%g kb=%g theta=%g", ka, kb, th);
                if (exact >= std::exp(-1.0L))
                {
                    overlap.add(e * std::min(ka, kb) / 0.3, "ka=%g kb=%g theta=%g", ka, kb, th);
                    overlap_k5.add(e, "ka=%g kb=%g theta=%g", ka, kb, th);
                }
            }
        }
    VMF_REPORT("large-k form vs exact S, k in [5,1e4], theta <= 0.01: max rel err %.3g at %s", small.value, small.where.c_str());
    VMF_REPORT("large-k form vs exact S, k in [5,1e4], S >= 1/e: max rel err %.4g at %s", overlap_k5.value, overlap_k5.where.c_str());
    VMF_REPORT("  max rel err * min(ka,kb) / 0.3 = %.3g at %s", overlap.value, overlap.where.c_str());
    {
        INFO("small angles, worst at " << small.where);
        CHECK(small.value < 0.01);
    }
    {
        INFO("overlap region, worst at " << overlap.where);
        CHECK(overlap.value <= 1.0);
    }

    // The notes' example: ka = kb = 1 at 2 rad gives 0.493 against the exact 0.665.
    glm::vec3 ma(0, 0, 1), mb = vmf_ref::at_angle({0, 0, 1}, 2.0L);
    double sg = double(pdfsim_vmf_similarity_large_sharpness(pdfsim_vmf_make(ma, 1.0f), pdfsim_vmf_make(mb, 1.0f)));
    double ex = double(pdfsim_vmf_similarity(pdfsim_vmf_make(ma, 1.0f), pdfsim_vmf_make(mb, 1.0f)));
    double ex_ref = double(std::exp(vmf_ref::log_similarity(ma, 1.0L, mb, 1.0L)));
    VMF_REPORT("k=1, theta=2: large-k form %.5f, exact (code) %.5f, exact (ref) %.5f", sg, ex, ex_ref);
    CHECK(std::fabs(sg - 0.493) < 5e-4);
    CHECK(std::fabs(ex - 0.665) < 5e-4);
    CHECK(std::fabs(ex_ref - 0.665) < 5e-4);
}

TEST_CASE("vmf: float32 sweep of eval and product integral and similarity against long double", "[vmf]")
{
    // Reference: vmf_ref::log_eval / log_product_integral / log_similarity (long double,
    // log-space C(k) = k / (4 pi sinh k)), with the angle the float axes really have.
    // Bound: |got - ref| <= 1e-4 |ref| + 1e-36. Justification: float32 ops have relative error
    // 6e-8; the exponent (<= 0) is formed from ~10 operations, and only exponents down to
    // about -87 leave a normal float32, so its absolute error is at most about 87 * 10 * 6e-8
    // = 5e-5. Below the normal range (value < ~1e-36, with prefactors up to ~4e4 times a
    // denormal) the absolute term takes over.
    std::vector<float> ks = sweep_sharpness();
    const std::vector<vmf_ref::V3> axes = base_axes();
    const double rel = 1e-4, abs_floor = 1e-36;
    Worst w_eval, w_int, w_sim, w_int_rel;
    long out_of_range = 0;

    for (auto a : axes)
        for (double th : kAngles)
        {
            glm::vec3 ma = vmf_ref::to_f(a), mb = vmf_ref::at_angle(a, th);
            for (float ka : ks)
            {
                PdfsimVmf la = pdfsim_vmf_make(ma, ka);
                float v = pdfsim_vmf_eval(la, mb);
                if (!(std::isfinite(v) && v >= 0.0f)) ++out_of_range;
                w_eval.add(vmf_ref::err_ratio(v, std::exp(vmf_ref::log_eval(ma, ka, mb)), rel, abs_floor),
                           "k=%g theta=%g", ka, th);
                for (float kb : ks)
                {
                    PdfsimVmf lb = pdfsim_vmf_make(mb, kb);
                    float i = pdfsim_vmf_product_integral(la, lb);
                    float s = pdfsim_vmf_similarity(la, lb);
                    // finite, I >= 0, S in [0, 1] (NaN fails every comparison)
                    if (!(std::isfinite(i) && i >= 0.0f && s >= 0.0f && s <= 1.0f)) ++out_of_range;
                    ld iref = std::exp(vmf_ref::log_product_integral(ma, ka, mb, kb));
                    ld sref = std::exp(vmf_ref::log_similarity(ma, ka, mb, kb));
                    w_int.add(vmf_ref::err_ratio(i, iref, rel, abs_floor), "ka=%g kb=%g theta=%g", ka, kb, th);
                    w_sim.add(vmf_ref::err_ratio(s, sref, rel, abs_floor), "ka=%g kb=%g theta=%g", ka, kb, th);
                    if (iref > 1e-30L) w_int_rel.add(vmf_ref::rel_err(i, iref), "ka=%g kb=%g theta=%g", ka, kb, th);
                }
            }
        }
    VMF_REPORT("sweep eval: worst err/allowance %.3g at %s (%ld)", w_eval.value, w_eval.where.c_str(), w_eval.count);
    VMF_REPORT("sweep product integral: worst err/allowance %.3g at %s (%ld)", w_int.value, w_int.where.c_str(), w_int.count);
    VMF_REPORT("sweep product integral (ref > 1e-30): max rel err %.3g at %s", w_int_rel.value, w_int_rel.where.c_str());
    VMF_REPORT("sweep similarity: worst err/allowance %.3g at %s", w_sim.value, w_sim.where.c_str());
    CHECK(out_of_range == 0);
    {
        INFO("eval worst at " << w_eval.where);
        CHECK(w_eval.value <= 1.0);
    }
    {
        INFO("product integral worst at " << w_int.where);
        CHECK(w_int.value <= 1.0);
    }
    {
        INFO("similarity worst at " << w_sim.where);
        CHECK(w_sim.value <= 1.0);
    }
}
