// tests/core/test_direction_estimator.cpp - direction_estimator.h: the ratio estimator of the
// mean direction, occlusion, reset, the moving-light reduction, and the 8-byte packing.
//
// Expected values: samples drawn here from known distributions in double (coretest::sample_vmf,
// uniform sphere) with mean directions known in closed form (A3(k) mu for a vMF; c / 3 mu for
// the weighted uniform distribution below), the estimator's documented recurrence rewritten in
// double, exp(lambda (cos - 1)) in double, and the Banerjee fit inverted by bisection in double.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "core_test_util.hpp"

using namespace pdfsim;
using coretest::D3;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

bool same_bits(glm::vec3 a, glm::vec3 b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

// The estimator's contract (direction_estimator.h, pdfsim_lobe_state_update) in double:
// shorten a history longer than cap to cap (weight scaled alike), then the weighted average.
struct RefState
{
    D3 mean{0, 0, 0};
    double weight = 0.0;
    double count = 0.0;
    void update(D3 dir, double w, double cap)
    {
        if (count > cap)
        {
            weight *= cap / count;
            count = cap;
        }
        if (w > 0.0)
        {
            mean = (mean * weight + coretest::normalized(dir) * w) * (1.0 / (weight + w));
            weight += w;
        }
        count += 1.0;
    }
};

double max_abs_diff(glm::vec3 a, D3 b)
{
    return std::max(std::fabs(a.x - b.x), std::max(std::fabs(a.y - b.y), std::fabs(a.z - b.z)));
}

}  // namespace

TEST_CASE("core.estimator: converges to the mean direction of a vMF (weights 1)", "[core][estimator]")
{
    // Below the cap the estimator is the plain sample mean (weights 1): checked against the
    // double sample mean of the same samples. Over many pixels its average converges to the
    // vMF's mean direction A3(k) mu = (coth k - 1/k) mu (unbiased for weights 1), within 5
    // standard errors; its per-pixel mean squared error is (1 - A3^2) / n exactly (since
    // E|d|^2 = 1), checked within 10 % (about 5 standard errors of that estimate).
    const double ks[] = {0.5, 5.0, 200.0};
    coretest::Rng rng(0x7e57u);
    for (double k : ks)
    {
        INFO("k = " << k);
        const int pixels = 4000, n = 30;
        const D3 mu = coretest::uniform_sphere(rng);
        const double a3 = coretest::vmf_mean_length(k);
        D3 sum{0, 0, 0}, sum_sq{0, 0, 0};
        double mse = 0.0, worst_vs_sample_mean = 0.0;
        for (int p = 0; p < pixels; ++p)
        {
            PdfsimLobeState s = pdfsim_lobe_state_reset();
            D3 sample_sum{0, 0, 0};
            for (int i = 0; i < n; ++i)
            {
                D3 d = coretest::sample_vmf(mu, k, rng);
                sample_sum = sample_sum + d;
                pdfsim_lobe_state_update(s, coretest::to_f3(d), 1.0f, 30.0f);
            }
            REQUIRE(s.count == float(n));
            REQUIRE(s.weight == float(n));
            worst_vs_sample_mean = std::max(worst_vs_sample_mean, max_abs_diff(s.mean, sample_sum * (1.0 / n)));
            D3 m = coretest::to_d3(s.mean);
            sum = sum + m;
            sum_sq = sum_sq + D3{m.x * m.x, m.y * m.y, m.z * m.z};
            D3 e = m - mu * a3;
            mse += coretest::dot(e, e);
        }
        CHECK(worst_vs_sample_mean < 2e-6);  // float rounding of 30 running-average steps
        D3 avg = sum * (1.0 / pixels);
        D3 var = D3{sum_sq.x / pixels - avg.x * avg.x, sum_sq.y / pixels - avg.y * avg.y, sum_sq.z / pixels - avg.z * avg.z};
        D3 want = mu * a3;
        CHECK(std::fabs(avg.x - want.x) < 5.0 * std::sqrt(var.x / pixels) + 1e-6);
        CHECK(std::fabs(avg.y - want.y) < 5.0 * std::sqrt(var.y / pixels) + 1e-6);
        CHECK(std::fabs(avg.z - want.z) < 5.0 * std::sqrt(var.z / pixels) + 1e-6);
        CHECK(mse / pixels == Approx((1.0 - a3 * a3) / n).epsilon(0.10));
    }
}

TEST_CASE("core.estimator: converges to the weighted mean direction (random positive weights)", "[core][estimator]")
{
    // Directions d uniform on the sphere, weights w = g (1 + c dot(d, mu)), g ~ U(0.5, 1.5)
    // independent, c = 0.9 (so w > 0). With x = dot(d, mu) uniform on [-1, 1]:
    //   E[w d] = E[g] c E[x^2] mu = c / 3 mu,  E[w] = 1,  so the weighted mean is R = 0.3 mu.
    // The estimator is the ratio sum w d / sum w of n samples, biased at O(1/n); the first-order
    // (delta-method) bias along mu is (R Var(w) - Cov(w x, w)) / n with
    //   Var(w) = E[g^2] (1 + c^2 / 3) - 1,  Cov(w x, w) = E[g^2] 2 c / 3 - c / 3,  E[g^2] = 13/12,
    // i.e. -0.0079 at n = 30; perpendicular components have mean 0 by symmetry. Tolerance:
    // 5 standard errors plus 1e-3 for the O(1/n^2) remainder (about 1e-4 here).
    const double c = 0.9, n = 30;
    const double eg2 = 13.0 / 12.0;
    const double var_w = eg2 * (1.0 + c * c / 3.0) - 1.0;
    const double cov = eg2 * 2.0 * c / 3.0 - c / 3.0;
    const double R = c / 3.0;
    const double expected_along = R + (R * var_w - cov) / n;
    coretest::Rng rng(0xa11ce5u);
    const D3 mu = coretest::normalized(D3{0.3, -0.5, 0.8});
    D3 t, b;
    coretest::basis(mu, t, b);
    const int pixels = 20000;
    double s_a = 0, s_a2 = 0, s_t = 0, s_t2 = 0, worst_vs_ratio = 0;
    for (int p = 0; p < pixels; ++p)
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        D3 wd{0, 0, 0};
        double ws = 0;
        for (int i = 0; i < int(n); ++i)
        {
            D3 d = coretest::uniform_sphere(rng);
            double w = rng.uniform(0.5, 1.5) * (1.0 + c * coretest::dot(d, mu));
            glm::vec3 df = coretest::to_f3(d);
            float wf = float(w);
            wd = wd + coretest::normalized(coretest::to_d3(df)) * double(wf);
            ws += double(wf);
            pdfsim_lobe_state_update(s, df, wf, 30.0f);
        }
        worst_vs_ratio = std::max(worst_vs_ratio, max_abs_diff(s.mean, wd * (1.0 / ws)));
        D3 m = coretest::to_d3(s.mean);
        double along = coretest::dot(m, mu), across = coretest::dot(m, t);
        s_a += along;
        s_a2 += along * along;
        s_t += across;
        s_t2 += across * across;
    }
    double mean_a = s_a / pixels, mean_t = s_t / pixels;
    double se_a = std::sqrt((s_a2 / pixels - mean_a * mean_a) / pixels);
    double se_t = std::sqrt((s_t2 / pixels - mean_t * mean_t) / pixels);
    std::printf("[core.estimator] weighted mean along mu: %.5f (closed form %.5f incl. bias %.5f, s.e. %.1e)\n", mean_a,
                expected_along, expected_along - R, se_a);
    CHECK(worst_vs_ratio < 5e-6);  // the float estimator is the ratio estimator of its inputs
    CHECK(std::fabs(mean_a - expected_along) < 5.0 * se_a + 1e-3);
    CHECK(std::fabs(mean_t) < 5.0 * se_t);
}

TEST_CASE("core.estimator: with cap 20 it is the documented moving average", "[core][estimator]")
{
    // Reference: the contract recurrence in double (RefState). With weights 1 the steady state
    // is an exponential moving average mean' = mean + (d - mean) / 21 (history shortened to 20
    // frames of weight 1, plus the new one), count and weight staying at 21.
    coretest::Rng rng(0xca9u);
    const D3 mu = coretest::normalized(D3{-0.2, 0.9, 0.1});
    SECTION("random weights")
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        RefState ref;
        double worst = 0.0, worst_w = 0.0, worst_c = 0.0;
        for (int i = 0; i < 400; ++i)
        {
            glm::vec3 d = coretest::to_f3(coretest::sample_vmf(mu, 20.0, rng));
            float w = (i % 7 == 3) ? 0.0f : float(rng.log_uniform(0.1, 10.0));
            pdfsim_lobe_state_update(s, d, w, 20.0f);
            ref.update(coretest::to_d3(d), double(w), 20.0);
            worst = std::max(worst, max_abs_diff(s.mean, ref.mean));
            worst_w = std::max(worst_w, std::fabs(s.weight - ref.weight) / ref.weight);
            worst_c = std::max(worst_c, std::fabs(s.count - ref.count));
        }
        CHECK(worst < 1e-5);
        CHECK(worst_w < 1e-5);
        CHECK(worst_c == 0.0);
        CHECK(s.count == 21.0f);
    }
    SECTION("weights 1: exponential moving average with factor 1/21")
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        D3 ema{0, 0, 0};
        double worst = 0.0;
        for (int i = 0; i < 400; ++i)
        {
            glm::vec3 d = coretest::to_f3(coretest::sample_vmf(mu, 5.0, rng));
            D3 dd = coretest::normalized(coretest::to_d3(d));
            pdfsim_lobe_state_update(s, d, 1.0f, 20.0f);
            // Before the cap: running mean 1/(i+1); afterwards a constant 1/21.
            double t = i < 21 ? 1.0 / (i + 1) : 1.0 / 21.0;
            ema = ema + (dd - ema) * t;
            if (i >= 21)
            {
                worst = std::max(worst, max_abs_diff(s.mean, ema));
                if (s.count != 21.0f || std::fabs(s.weight - 21.0f) > 1e-4f) FAIL("count " << s.count << " weight " << s.weight);
            }
        }
        CHECK(worst < 1e-5);
    }
    SECTION("cap is clamped into 1 .. PDFSIM_LOBE_MAX_COUNT - 1")
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset(), u = pdfsim_lobe_state_reset();
        RefState ref;
        for (int i = 0; i < 100; ++i)
        {
            glm::vec3 d = coretest::to_f3(coretest::uniform_sphere(rng));
            pdfsim_lobe_state_update(s, d, 1.0f, 1000.0f);  // clamped to 30.75
            pdfsim_lobe_state_update(u, d, 1.0f, kNaN);    // NaN: clamped to the low end, 1
            ref.update(coretest::to_d3(d), 1.0, 30.75);
        }
        CHECK(s.count == 31.75f);
        CHECK(max_abs_diff(s.mean, ref.mean) < 1e-5);
        CHECK(u.count == 2.0f);
        CHECK(std::isfinite(u.mean.x));
    }
}

TEST_CASE("core.estimator: occluded samples change neither mean nor weight sum, only the count", "[core][estimator]")
{
    // Contract (direction_estimator.h; the design model in docs/sources.md): weight 0 adds nothing to the
    // direction sum and nothing to the weight sum; count' = count + 1. The cap still shortens
    // a history longer than cap frames (weight scaled by cap / count), occluded or not.
    coretest::Rng rng(0x0cc1u);
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    for (int i = 0; i < 10; ++i)
        pdfsim_lobe_state_update(s, coretest::to_f3(coretest::sample_vmf(D3{0, 0, 1}, 50.0, rng)), 2.0f, 20.0f);
    const glm::vec3 mean = s.mean;
    const float weight = s.weight;
    float count = s.count;
    // Occluded (weight 0), no direction (zero vector), and garbage weights all count as occluded.
    struct Case
    {
        glm::vec3 dir;
        float w;
    };
    const Case cases[] = {{{1, 0, 0}, 0.0f}, {{0, 0, 0}, 5.0f}, {{1, 0, 0}, kNaN}, {{1, 0, 0}, -3.0f},
                          {{kNaN, 0, 0}, 1.0f}, {{0, 1, 0}, -kInf}};
    for (const Case& c : cases)
    {
        pdfsim_lobe_state_update(s, c.dir, c.w, 20.0f);
        count += 1.0f;
        CHECK(same_bits(s.mean, mean));
        CHECK(s.weight == weight);
        CHECK(s.count == count);
    }
    // Past the cap (count 16 -> 21 after 5 more, then shortened): mean still unchanged, the
    // weight sum scaled by 20/21 per frame once the count exceeds 20.
    for (int i = 0; i < 5; ++i) pdfsim_lobe_state_update(s, glm::vec3(1, 0, 0), 0.0f, 20.0f);
    CHECK(s.count == 21.0f);
    CHECK(s.weight == weight);
    pdfsim_lobe_state_update(s, glm::vec3(1, 0, 0), 0.0f, 20.0f);
    CHECK(s.count == 21.0f);
    CHECK(s.weight == Approx(double(weight) * 20.0 / 21.0).epsilon(1e-6));
    CHECK(same_bits(s.mean, mean));

    SECTION("a pixel that never saw a visible sample keeps the uniform lobe")
    {
        PdfsimLobeState z = pdfsim_lobe_state_reset();
        for (int i = 0; i < 100; ++i) pdfsim_lobe_state_update(z, coretest::to_f3(coretest::uniform_sphere(rng)), 0.0f, 20.0f);
        CHECK(z.mean == glm::vec3(0.0f));
        CHECK(z.weight == 0.0f);
        CHECK(z.count == 21.0f);
        CHECK(pdfsim_lobe_state_to_vmf(z).sharpness == 0.0f);
    }
}

TEST_CASE("core.estimator: reset", "[core][estimator]")
{
    // Contract: reset = mean 0 (uniform lobe, sharpness 0), weight 0, count 0. A first visible
    // sample then sets the mean to its direction exactly (t = w / (0 + w) = 1).
    PdfsimLobeState r = pdfsim_lobe_state_reset();
    CHECK(r.mean == glm::vec3(0.0f));
    CHECK(r.weight == 0.0f);
    CHECK(r.count == 0.0f);
    PdfsimVmf v = pdfsim_lobe_state_to_vmf(r);
    CHECK(v.sharpness == 0.0f);
    CHECK(std::fabs(coretest::norm(coretest::to_d3(v.axis)) - 1.0) < 1e-6);
    pdfsim_lobe_state_update(r, glm::vec3(0.0f, 0.6f, 0.8f), 3.0f, 20.0f);
    CHECK(r.mean.x == 0.0f);
    CHECK(r.mean.y == Approx(0.6).epsilon(1e-6));
    CHECK(r.mean.z == Approx(0.8).epsilon(1e-6));
    CHECK(r.weight == 3.0f);
    CHECK(r.count == 1.0f);
}

TEST_CASE("core.estimator: moving-light factor exp(lambda (dot - 1)) and reduce", "[core][estimator]")
{
    // Reference: exp(-lambda (1 - cos theta)) in double for the same float directions, with
    // 1 - cos = |a - b|^2 / 2 for the double-normalized vectors. Tolerance 1e-6 absolute plus
    // 5e-5 relative per unit of lambda (1 - cos) (float rounding of the chord).
    coretest::Rng rng(0x11911u);
    const double angles[] = {0.0, 1e-5, 1e-4, 1e-3, 3e-3, 0.01, 0.03, 0.1, 0.3, 1.0, 2.0, 3.0, 3.14159};
    const double lambdas[] = {1.0, 10.0, 100.0, 1000.0, 10000.0};
    for (int rep = 0; rep < 20; ++rep)
        for (double ang : angles)
            for (double lam : lambdas)
            {
                D3 a = coretest::uniform_sphere(rng);
                D3 b = ang == 0.0 ? a : coretest::perturb(a, ang, rng);
                glm::vec3 af = coretest::to_f3(a), bf = coretest::to_f3(b);
                D3 ad = coretest::normalized(coretest::to_d3(af)), bd = coretest::normalized(coretest::to_d3(bf));
                D3 d = ad - bd;
                double x = 0.5 * coretest::dot(d, d);
                double want = std::exp(-lam * x);
                double got = pdfsim_moving_light_factor(af, bf, float(lam));
                INFO("angle " << ang << " lambda " << lam << " got " << got << " want " << want);
                CHECK(std::fabs(got - want) <= 1e-6 + 5e-5 * want * std::max(1.0, lam * x));
                // Unnormalized inputs are normalized first.
                double got2 = pdfsim_moving_light_factor(af * 3.0f, bf * 0.25f, float(lam));
                CHECK(std::fabs(got2 - want) <= 1e-6 + 5e-5 * want * std::max(1.0, lam * x));
            }
    // Static light -> exactly 1; lambda <= 0 or NaN -> 1 (contract).
    glm::vec3 a(0.0f, 0.6f, 0.8f), b(0.8f, 0.0f, 0.6f);
    CHECK(pdfsim_moving_light_factor(a, a, 1000.0f) == 1.0f);
    CHECK(pdfsim_moving_light_factor(a, b, 0.0f) == 1.0f);
    CHECK(pdfsim_moving_light_factor(a, b, -5.0f) == 1.0f);
    CHECK(pdfsim_moving_light_factor(a, b, kNaN) == 1.0f);
    // Small and large angles at the default lambda 1000 (2nd-hand, docs/sources.md): 0.1 deg -> exp(-1000 * 1.523e-6)
    // = 0.99848; 5 deg -> exp(-3.805) = 0.0222; 90 deg -> e^-1000 = 0 (float underflow).
    const double r01 = 0.1 * coretest::kPi / 180.0, r5 = 5.0 * coretest::kPi / 180.0;
    glm::vec3 z(0, 0, 1);
    CHECK(pdfsim_moving_light_factor(z, glm::vec3(float(std::sin(r01)), 0.0f, float(std::cos(r01))), 1000.0f) ==
          Approx(std::exp(-1000.0 * (1.0 - std::cos(r01)))).epsilon(1e-5));
    CHECK(pdfsim_moving_light_factor(z, glm::vec3(float(std::sin(r5)), 0.0f, float(std::cos(r5))), 1000.0f) ==
          Approx(std::exp(-1000.0 * (1.0 - std::cos(r5)))).epsilon(1e-4));
    CHECK(pdfsim_moving_light_factor(z, glm::vec3(1, 0, 0), 1000.0f) == 0.0f);

    SECTION("lobe_state_reduce scales count and weight sum, keeps the mean")
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        for (int i = 0; i < 12; ++i) pdfsim_lobe_state_update(s, glm::vec3(0.1f, 0.2f, 0.9f), 0.5f, 20.0f);
        const PdfsimLobeState s0 = s;
        pdfsim_lobe_state_reduce(s, 0.25f);
        CHECK(s.count == 3.0f);
        CHECK(s.weight == Approx(1.5).epsilon(1e-6));
        CHECK(same_bits(s.mean, s0.mean));
        PdfsimLobeState one = s0;
        pdfsim_lobe_state_reduce(one, 1.0f);
        CHECK(one.count == s0.count);
        CHECK(one.weight == s0.weight);
        PdfsimLobeState big = s0;
        pdfsim_lobe_state_reduce(big, 4.0f);  // clamped to 1
        CHECK(big.count == s0.count);
        CHECK(big.weight == s0.weight);
        PdfsimLobeState zero = s0;
        pdfsim_lobe_state_reduce(zero, 0.0f);  // no history left: the uniform lobe
        CHECK(zero.count == 0.0f);
        CHECK(zero.weight == 0.0f);
        CHECK(zero.mean == glm::vec3(0.0f));
        PdfsimLobeState nan = s0;
        pdfsim_lobe_state_reduce(nan, kNaN);
        CHECK(std::isfinite(nan.count));
        CHECK(std::isfinite(nan.weight));
        // With the moving-light factor of a light that moved 0.2 degrees at lambda 1000.
        const double r = 0.2 * coretest::kPi / 180.0;
        glm::vec3 before(0, 0, 1), now(float(std::sin(r)), 0.0f, float(std::cos(r)));
        PdfsimLobeState m = s0;
        pdfsim_lobe_state_reduce(m, pdfsim_moving_light_factor(before, now, 1000.0f));
        double f = std::exp(-1000.0 * (1.0 - std::cos(r)));
        CHECK(m.count == Approx(12.0 * f).epsilon(1e-4));
        CHECK(m.weight == Approx(6.0 * f).epsilon(1e-4));
    }
}

TEST_CASE("core.estimator: count and weight sum packing round trip", "[core][estimator]")
{
    // Count in quarter frames: error <= 1/8 frame on 0..31.75, exact on the quarter grid.
    // Weight: 6-bit exponent (2^-31 .. 2^31) and 3-bit rounded mantissa: relative error <= 1/16
    // (= 6.25 %, half a mantissa step at the bottom of a binade), exact on the m/8 grid, 0 -> 0.
    coretest::Rng rng(0xc0ffeeu);
    double worst_count = 0.0, worst_w = 0.0;
    int bad = 0;
    for (int i = 0; i < 200000; ++i)
    {
        PdfsimLobeState s;
        s.mean = glm::vec3(0.0f, 0.0f, 0.5f);
        s.count = float(rng.uniform(0.0, 31.75));
        s.weight = float(rng.log_uniform(0x1.0p-31, 4.0e9));
        PdfsimLobeState o = pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(s));
        worst_count = std::max(worst_count, std::fabs(double(o.count) - s.count));
        worst_w = std::max(worst_w, std::fabs(double(o.weight) / s.weight - 1.0));
        // The 9-bit code alone.
        double w = double(s.weight);
        double back = pdfsim_lobe_unpack_weight(pdfsim_lobe_pack_weight(s.weight));
        bad += std::fabs(back / w - 1.0) > 0.0625;
    }
    std::printf("[core.estimator] packing: worst count error %.4f frames, worst weight relative error %.4f\n", worst_count,
                worst_w);
    CHECK(bad == 0);
    CHECK(worst_count <= 0.125 + 1e-6);
    CHECK(worst_w <= 0.0625);
    for (int q = 0; q <= 127; ++q)
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        s.count = float(q) * 0.25f;
        if (pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(s)).count != s.count) FAIL("count " << s.count);
    }
    for (int e = -31; e <= 31; ++e)
        for (int m = 8; m < 16; ++m)
        {
            float w = std::ldexp(float(m) / 8.0f, e);
            if (w > PDFSIM_LOBE_MAX_WEIGHT) continue;
            if (pdfsim_lobe_unpack_weight(pdfsim_lobe_pack_weight(w)) != w) FAIL("weight " << w);
        }
    CHECK(pdfsim_lobe_pack_weight(0.0f) == 0u);
    CHECK(pdfsim_lobe_unpack_weight(0u) == 0.0f);
    CHECK(pdfsim_lobe_pack_weight(kNaN) == 0u);
    CHECK(pdfsim_lobe_pack_weight(-1.0f) == 0u);
    CHECK(pdfsim_lobe_unpack_weight(pdfsim_lobe_pack_weight(1e-20f)) == PDFSIM_LOBE_MIN_WEIGHT);  // clamped up
    CHECK(pdfsim_lobe_unpack_weight(pdfsim_lobe_pack_weight(kInf)) == Approx(PDFSIM_LOBE_MAX_WEIGHT).epsilon(0.0625));
    // Arbitrary bit patterns unpack to a sanitized state.
    int invalid = 0;
    for (int i = 0; i < 200000; ++i)
    {
        PdfsimPackedLobeState p;
        p.data = pdfsim_uint2(rng.next_u32(), rng.next_u32());
        PdfsimLobeState o = pdfsim_lobe_state_unpack(p);
        double len = coretest::norm(coretest::to_d3(o.mean));
        invalid += !(std::isfinite(len) && len <= 1.0 + 1e-6 && o.count >= 0.0f && o.count <= PDFSIM_LOBE_MAX_COUNT &&
                     o.weight >= 0.0f && o.weight <= PDFSIM_LOBE_MAX_WEIGHT * 1.0625f);
    }
    CHECK(invalid == 0);
}

TEST_CASE("core.estimator: similarity error of the 8-byte lobe packing (10^6 random pairs)", "[core][estimator][packing]")
{
    // Pairs: axes uniform on the sphere; for half of the pairs the second axis is the first
    // rotated by an angle log-uniform in [1e-6, 0.3] rad and the second sharpness within a
    // factor 2 of the first (the nearly identical lobes where S is most sensitive), otherwise
    // independent. Sharpness log-uniform in [1e-2, 1e4]; each state's mean = axis * r with r the
    // inverse of the Banerjee fit (bisection in double), weight and count random.
    // Compared: S of the unpacked lobes against S of the float32 states before packing (both
    // through pdfsim_lobe_state_to_vmf), for (i) pdfsim_lobe_similarity with the defaults (alpha
    // 100, what the heuristic uses), (ii) raw pdfsim_vmf_similarity with k <= 1e3, (iii) raw up to
    // 1e4 (limited by the 2 x 16-bit octahedral axis: about 4e-5 rad, see core_packing).
    coretest::Rng rng(0x9acced5u);
    const PdfsimParams params = pdfsim_params_default();
    const int n = 1000000;
    double max_i = 0, max_ii = 0, max_iii = 0, max_acc = 0, sum_i = 0, max_krel = 0, max_axis = 0;
    double where_iii[3] = {0, 0, 0};
    auto make_state = [&](D3 axis, double k) {
        PdfsimLobeState s;
        s.mean = coretest::to_f3(axis * coretest::banerjee_r(k));
        s.weight = float(rng.log_uniform(1e-3, 1e3));
        s.count = float(rng.uniform(0.0, 31.75));
        return s;
    };
    for (int i = 0; i < n; ++i)
    {
        D3 a1 = coretest::uniform_sphere(rng), a2;
        double k1 = rng.log_uniform(1e-2, 1e4), k2;
        double theta;
        if (i % 2 == 0)
        {
            theta = rng.log_uniform(1e-6, 0.3);
            a2 = coretest::perturb(a1, theta, rng);
            k2 = std::min(1e4, std::max(1e-2, k1 * rng.log_uniform(0.5, 2.0)));
        }
        else
        {
            a2 = coretest::uniform_sphere(rng);
            k2 = rng.log_uniform(1e-2, 1e4);
            theta = coretest::angle_between(a1, a2);
        }
        PdfsimLobeState s1 = make_state(a1, k1), s2 = make_state(a2, k2);
        PdfsimLobeState p1 = pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(s1));
        PdfsimLobeState p2 = pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(s2));
        PdfsimVmf v1 = pdfsim_lobe_state_to_vmf(s1), v2 = pdfsim_lobe_state_to_vmf(s2);
        PdfsimVmf q1 = pdfsim_lobe_state_to_vmf(p1), q2 = pdfsim_lobe_state_to_vmf(p2);
        double di = std::fabs(double(pdfsim_lobe_similarity(q1, q2, params)) - pdfsim_lobe_similarity(v1, v2, params));
        double draw = std::fabs(double(pdfsim_vmf_similarity(q1, q2)) - pdfsim_vmf_similarity(v1, v2));
        double dacc = std::fabs(double(pdfsim_accept_similarity(q1, q2, params)) - pdfsim_accept_similarity(v1, v2, params));
        max_i = std::max(max_i, di);
        sum_i += di;
        max_acc = std::max(max_acc, dacc);
        if (std::max(k1, k2) <= 1e3) max_ii = std::max(max_ii, draw);
        if (draw > max_iii)
        {
            max_iii = draw;
            where_iii[0] = k1;
            where_iii[1] = k2;
            where_iii[2] = theta;
        }
        max_krel = std::max(max_krel, std::fabs(double(q1.sharpness) / v1.sharpness - 1.0));
        max_axis = std::max(max_axis, coretest::angle_between(coretest::to_d3(q1.axis), coretest::to_d3(v1.axis)));
    }
    std::printf("[core.estimator] lobe packing, %d pairs: max |dS| (i) smoothed alpha 100: %.3g (mean %.2g); "
                "(ii) raw k <= 1e3: %.3g; (iii) raw k <= 1e4: %.3g at k1 %.4g k2 %.4g theta %.3g; "
                "acceptance S^%g: %.3g; sharpness rel. error %.3g; axis error %.3g rad\n",
                n, max_i, sum_i / n, max_ii, max_iii, where_iii[0], where_iii[1], where_iii[2], double(params.vmf_beta),
                max_acc, max_krel, max_axis);
    CHECK(max_i <= 1e-3);
    CHECK(max_ii <= 1e-3);
    // (iii) is not held to 1e-3: with two axes each off by up to 4.3e-5 rad the worst case is
    // about sqrt(k / 2) e^(-1/2) (2 x 4.3e-5) = 3.7e-3 at k = 1e4 (derivative of S at its steepest
    // angle). Measured 2.9e-3 with this seed; the bound catches a regression of the axis packing.
    CHECK(max_iii <= 3.7e-3);
}
