// tests/core/test_direction_estimator.cpp - direction_estimator.h: the mean-direction estimator
// (unit weights), occlusion, reset, the moving-light reduction, the 4-byte default packing and
// the 8-byte packing.
//
// Expected values: samples drawn here from known distributions in double (coretest::sample_vmf,
// uniform sphere) with mean directions known in closed form (A3(k) mu for a vMF; c / 3 mu for
// the weighted uniform distribution below), the estimator's documented recurrence rewritten in
// double, exp(lambda (cos - 1)) in double, and the Banerjee fit inverted by bisection in double.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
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
// shorten a history longer than cap to cap (weight scaled alike), then the average with unit
// weights (a visible sample, w > 0, has weight 1); the first visible sample of a history with no
// visible sample (weight 0) restarts the count.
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
            if (weight == 0.0) count = 0.0;
            w = 1.0;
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

TEST_CASE("core.estimator: unit weights: only visibility counts, not the weight's size", "[core][estimator]")
{
    // Contract: every visible sample (weight > 0) has weight 1, so with any positive weights the
    // estimate is the plain mean of the directions (computed here in double from the same float
    // inputs), and the weight sum counts the visible samples. Directions from a vMF (k = 5, mean
    // A3(5) mu = (coth 5 - 1/5) mu), weights log-uniform over 10^-3..10^3: a ratio estimator would
    // give a different, weight-dependent mean.
    coretest::Rng rng(0xa11ce5u);
    const D3 mu = coretest::normalized(D3{0.3, -0.5, 0.8});
    double worst = 0.0;
    for (int p = 0; p < 2000; ++p)
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        D3 sum{0, 0, 0};
        int visible = 0;
        for (int i = 0; i < 30; ++i)
        {
            glm::vec3 df = coretest::to_f3(coretest::sample_vmf(mu, 5.0, rng));
            float wf = (i % 5 == 2) ? 0.0f : float(rng.log_uniform(1e-3, 1e3));
            if (wf > 0.0f)
            {
                sum = sum + coretest::normalized(coretest::to_d3(df));
                ++visible;
            }
            pdfsim_lobe_state_update(s, df, wf, 30.0f);
        }
        worst = std::max(worst, max_abs_diff(s.mean, sum * (1.0 / visible)));
        if (s.weight != float(visible)) FAIL("weight " << s.weight << " visible " << visible);
    }
    CHECK(worst < 5e-6);
}

TEST_CASE("core.estimator: a dark history restarts its count at the first visible sample", "[core][estimator]")
{
    // Contract (pdfsim_lobe_state_update): count = frames since the reset or since the lobe's
    // first visible sample after a history without one, whichever is later; a pixel that stays
    // dark keeps counting (it is confident there is no light). Independent of RefState: the
    // expected count is computed from the visibility pattern alone, as the frames since the
    // first visible frame (or since frame 0 while none), capped at cap + 1 by the moving window.
    coretest::Rng rng(0xda4cu);
    const float cap = 20.0f;
    for (int p = 0; p < 500; ++p)
    {
        PdfsimLobeState s = pdfsim_lobe_state_reset();
        const int dark = int(rng.uniform() * 40.0);  // dark frames before the first visible one
        int first_visible = -1;
        for (int i = 0; i < 60; ++i)
        {
            const bool visible = i >= dark && rng.uniform() < 0.6;
            if (visible && first_visible < 0) first_visible = i;
            pdfsim_lobe_state_update(s, glm::vec3(0.1f, 0.2f, 0.9f), visible ? 1.0f : 0.0f, cap);
            const double since = first_visible < 0 ? double(i + 1) : double(i - first_visible + 1);
            const double want = std::min(since, double(cap) + 1.0);
            if (std::fabs(double(s.count) - want) > 1e-4 * want)
                FAIL("pattern " << p << " frame " << i << ": count " << s.count << ", expected " << want << " (first visible "
                                << first_visible << ")");
            CHECK((s.weight > 0.0f) == (first_visible >= 0));
        }
    }
    // A reduction to nothing (moving light, visibility change at factor 0) empties the weight:
    // the next visible sample starts a new lobe with count 1; an occluded one keeps counting.
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    for (int i = 0; i < 10; ++i) pdfsim_lobe_state_update(s, glm::vec3(0.0f, 0.0f, 1.0f), 1.0f, cap);
    pdfsim_lobe_state_reduce(s, 0.0f);
    PdfsimLobeState dark_after = s;
    pdfsim_lobe_state_update(dark_after, glm::vec3(1.0f, 0.0f, 0.0f), 0.0f, cap);
    CHECK(dark_after.count == 1.0f);
    CHECK(dark_after.weight == 0.0f);
    pdfsim_lobe_state_update(dark_after, glm::vec3(1.0f, 0.0f, 0.0f), 0.0f, cap);
    CHECK(dark_after.count == 2.0f);
    pdfsim_lobe_state_update(dark_after, glm::vec3(1.0f, 0.0f, 0.0f), 1.0f, cap);
    CHECK(dark_after.count == 1.0f);
    CHECK(dark_after.weight == 1.0f);
    CHECK(dark_after.mean.x == 1.0f);
    // A partial reduction keeps the weight above 0: no restart (10 frames halved, plus one).
    PdfsimLobeState half = pdfsim_lobe_state_reset();
    for (int i = 0; i < 10; ++i) pdfsim_lobe_state_update(half, glm::vec3(0.0f, 0.0f, 1.0f), 1.0f, cap);
    pdfsim_lobe_state_reduce(half, 0.5f);
    pdfsim_lobe_state_update(half, glm::vec3(1.0f, 0.0f, 0.0f), 1.0f, cap);
    CHECK(half.count == 6.0f);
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
    CHECK(r.weight == 1.0f);  // unit weights: one visible sample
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
        CHECK(s.weight == Approx(3.0).epsilon(1e-6));  // 12 visible samples of unit weight, times 0.25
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
        CHECK(m.weight == Approx(12.0 * f).epsilon(1e-4));
    }
}

TEST_CASE("core.estimator: 8-byte layout: count and weight sum round trip", "[core][estimator]")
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
        PdfsimLobeState o = pdfsim_lobe_state_unpack8(pdfsim_lobe_state_pack8(s));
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
        if (pdfsim_lobe_state_unpack8(pdfsim_lobe_state_pack8(s)).count != s.count) FAIL("count " << s.count);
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
        PdfsimPackedLobeState8 p;
        p.data = pdfsim_uint2(rng.next_u32(), rng.next_u32());
        PdfsimLobeState o = pdfsim_lobe_state_unpack8(p);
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
        PdfsimLobeState p1 = pdfsim_lobe_state_unpack8(pdfsim_lobe_state_pack8(s1));
        PdfsimLobeState p2 = pdfsim_lobe_state_unpack8(pdfsim_lobe_state_pack8(s2));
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
    CHECK(max_acc <= 0.02);  // the acceptance criterion of issue 5: the 8-byte layout meets it (measured 2.6e-3)
    // (iii) is not held to 1e-3: with two axes each off by up to 4.3e-5 rad the worst case is
    // about sqrt(k / 2) e^(-1/2) (2 x 4.3e-5) = 3.7e-3 at k = 1e4 (derivative of S at its steepest
    // angle). Measured 2.9e-3 with this seed; the bound catches a regression of the axis packing.
    CHECK(max_iii <= 3.7e-3);
}

namespace {

// The 4-byte layout's documented quantization (direction_estimator.h), restated in double:
// smoothed sharpness k' = alpha k / (alpha + k) with k the Banerjee fit of |mean|; the code step
// h = log1p(k'_max / K0) / 126, k'_max = alpha 1e6 / (alpha + 1e6), K0 = 0.5.
double smoothed_k(double r, double alpha) { double k = r >= 1.0 ? 1e6 : std::min(1e6, coretest::banerjee_k(r)); return alpha * k / (alpha + k); }
double code_step(double alpha) { return std::log1p((alpha * 1e6 / (alpha + 1e6)) / 0.5) / 126.0; }
double code_coord(double kp) { return std::log1p(kp / 0.5); }

PdfsimLobeState state_with(D3 axis, double k, float count)
{
    PdfsimLobeState s;
    s.mean = coretest::to_f3(axis * coretest::banerjee_r(k));
    s.weight = std::max(count, 1.0f);
    s.count = count;
    return s;
}

}  // namespace

TEST_CASE("core.estimator: 4-byte layout: round trip error bounds", "[core][estimator][packing]")
{
    // Independent values: axes uniform on the sphere, sharpness log-uniform in [1e-3, 1e5], the
    // mean length from Banerjee's fit inverted by bisection in double, the smoothed sharpness and
    // the code grid in double (above). Bounds: the axis within 2.9e-3 rad (2 x 10-bit precise
    // octahedral cells; 2^6 times the 16-bit figure of core_packing); the smoothed sharpness
    // within half a code step in log1p(k' / K0) (+ 1e-4 for float rounding); counts rounded to
    // whole frames (exact for whole counts 1..31). Both ways of reading the comparison lobe give
    // it: through the unpacked state (pdfsim_comparison_lobe) and from the bits
    // (pdfsim_comparison_lobe_unpack).
    coretest::Rng rng(0x4b17e5u);
    const PdfsimParams p = pdfsim_params_default();
    const double alpha = p.vmf_alpha, h = code_step(alpha);
    double worst_axis = 0, worst_code = 0, worst_code_bits = 0, worst_count = 0, worst_r = 0;
    for (int i = 0; i < 200000; ++i)
    {
        D3 axis = coretest::uniform_sphere(rng);
        double k = rng.log_uniform(1e-3, 1e5);
        float count = (i % 2) ? float(rng.next_u32() % 32u) : float(rng.uniform(0.0, 31.75));
        PdfsimLobeState s = state_with(axis, k, count);
        PdfsimPackedLobeState pk = pdfsim_lobe_state_pack(s, p.vmf_alpha);
        PdfsimLobeState o = pdfsim_lobe_state_unpack(pk, p.vmf_alpha);
        PdfsimVmf via_state = pdfsim_comparison_lobe(o, p);
        PdfsimVmf via_bits = pdfsim_comparison_lobe_unpack(pk, p);
        double kp_ref = smoothed_k(coretest::norm(coretest::to_d3(s.mean)), alpha);
        worst_code = std::max(worst_code, std::fabs(code_coord(via_state.sharpness) - code_coord(kp_ref)));
        worst_code_bits = std::max(worst_code_bits, std::fabs(code_coord(via_bits.sharpness) - code_coord(kp_ref)));
        // (A sharpness code of 0 or 1 means k' = 0: the axis of a uniform lobe carries nothing.)
        if (via_bits.sharpness > 0.0f)
        {
            worst_axis = std::max(worst_axis, coretest::angle_between(coretest::to_d3(via_bits.axis), axis));
            worst_axis = std::max(worst_axis, coretest::angle_between(coretest::to_d3(via_state.axis), coretest::to_d3(via_bits.axis)));
        }
        double want_count = std::min(31.0, std::max(1.0, std::floor(double(count) + 0.5)));
        worst_count = std::max(worst_count, std::fabs(double(o.count) - want_count));
        // The unpacked mean length is Banerjee's r of the decoded sharpness (bisection in double).
        double kp = via_bits.sharpness, kk = alpha * kp / (alpha - kp);
        worst_r = std::max(worst_r, std::fabs(coretest::norm(coretest::to_d3(o.mean)) - coretest::banerjee_r(kk)));
        if (!(o.weight > 0.0f)) FAIL("a visible history lost its weight: count " << count);
    }
    std::printf("[core.estimator] 4-byte round trip: axis %.3g rad, log1p(k'/K0) %.4g (bits) %.4g (state), half step %.4g, "
                "count %.3g, |mean| vs Banerjee %.3g\n",
                worst_axis, worst_code_bits, worst_code, 0.5 * h, worst_count, worst_r);
    CHECK(worst_axis <= 2.9e-3);
    CHECK(worst_code_bits <= 0.5 * h + 1e-4);
    CHECK(worst_code <= 0.5 * h + 1e-4);
    CHECK(worst_count == 0.0);
    CHECK(worst_r <= 2e-6);
    // No visible sample yet: code 0, unpacks to the reset mean with its count.
    PdfsimLobeState z = pdfsim_lobe_state_reset();
    z.count = 7.0f;
    PdfsimLobeState zo = pdfsim_lobe_state_unpack(pdfsim_lobe_state_pack(z, p.vmf_alpha), p.vmf_alpha);
    CHECK(zo.mean == glm::vec3(0.0f));
    CHECK(zo.weight == 0.0f);
    CHECK(zo.count == 7.0f);
    // Smoothing off (alpha 0): the code spans the raw sharpness up to PDFSIM_VMF_MAX_SHARPNESS.
    const double h0 = std::log1p(1e6 / 0.5) / 126.0;
    double worst0 = 0;
    PdfsimParams p0 = p;
    p0.vmf_alpha = 0.0f;
    for (int i = 0; i < 20000; ++i)
    {
        double k = rng.log_uniform(1e-2, 1e4);
        PdfsimLobeState s = state_with(coretest::uniform_sphere(rng), k, 5.0f);
        double kref = coretest::banerjee_k(coretest::norm(coretest::to_d3(s.mean)));
        PdfsimVmf l = pdfsim_comparison_lobe_unpack(pdfsim_lobe_state_pack(s, 0.0f), p0);
        worst0 = std::max(worst0, std::fabs(code_coord(l.sharpness) - code_coord(kref)));
    }
    CHECK(worst0 <= 0.5 * h0 + 2e-3);  // + the float rounding of |mean| near 1 (up to 6e-4 relative in k at 1e4)
}

TEST_CASE("core.estimator: 4-byte layout: every bit pattern unpacks to a valid state", "[core][estimator][packing]")
{
    // The three fields decode independently (axis bits 0..19, sharpness code 20..26, count
    // 27..31), so every pattern is covered by: all 2^20 axis patterns (each with a random code and
    // count) and all 128 x 32 code/count pairs (each with 64 random axes). Valid: finite,
    // |mean| <= 1, count in [0, 31], weight in [0, 31] and 0 exactly for code 0; the comparison lobe
    // from the bits has a unit axis and a sharpness in [0, alpha).
    coretest::Rng rng(0xb175u);
    const PdfsimParams p = pdfsim_params_default();
    int invalid = 0;
    auto check = [&](std::uint32_t bits) {
        PdfsimPackedLobeState pk;
        pk.data = bits;
        PdfsimLobeState o = pdfsim_lobe_state_unpack(pk, p.vmf_alpha);
        PdfsimVmf l = pdfsim_comparison_lobe_unpack(pk, p);
        double len = coretest::norm(coretest::to_d3(o.mean));
        std::uint32_t code = (bits >> 20) & 127u;
        bool ok = std::isfinite(len) && len <= 1.0 + 1e-6 && o.count >= 0.0f && o.count <= 31.0f && o.weight >= 0.0f &&
                  o.weight <= 31.0f && ((code == 0u) == (o.weight == 0.0f)) && std::isfinite(l.sharpness) &&
                  l.sharpness >= 0.0f && l.sharpness < p.vmf_alpha &&
                  std::fabs(coretest::norm(coretest::to_d3(l.axis)) - 1.0) < 1e-6;
        invalid += ok ? 0 : 1;
    };
    for (std::uint32_t a = 0; a < (1u << 20); ++a) check(a | (rng.next_u32() & 0xfff00000u));
    for (std::uint32_t c = 0; c < 128u * 32u; ++c)
        for (int j = 0; j < 64; ++j) check((rng.next_u32() & 0xfffffu) | (c << 20));
    CHECK(invalid == 0);
}

TEST_CASE("core.estimator: 4-byte layout: S^beta change over 10^6 random pairs", "[core][estimator][packing]")
{
    // The pairs of the 8-byte test above (half nearly identical lobes, where S^beta is steepest);
    // reference: pdfsim_accept_similarity of the float states before packing (default params:
    // alpha 100, beta 30). Issue 5 asked for at most 0.02; 32 bits cannot give that in the worst
    // case (docs/math.md, "Lobe state packing": near k' = alpha, S^beta moves by up to 23.5 per
    // radian of axis error and by up to 1.7 per unit of log-sharpness error, so 0.02 needs
    // about 2 x 13 bits of axis and 9 of sharpness). What it does give, measured with this seed:
    // max 0.100, 99.9 % quantile 0.069, mean 0.0058; the bounds below hold those with a little
    // room, so a coarser layout or a broken code fails. The CPU scene's errors, whole image and
    // contact shadows, stay within their seed-to-seed spread (docs/math.md).
    coretest::Rng rng(0x9acced5u);
    const PdfsimParams params = pdfsim_params_default();
    const int n = 1000000;
    std::vector<float> err;
    err.reserve(n);
    double sum = 0;
    for (int i = 0; i < n; ++i)
    {
        D3 a1 = coretest::uniform_sphere(rng), a2;
        double k1 = rng.log_uniform(1e-2, 1e4), k2;
        if (i % 2 == 0)
        {
            a2 = coretest::perturb(a1, rng.log_uniform(1e-6, 0.3), rng);
            k2 = std::min(1e4, std::max(1e-2, k1 * rng.log_uniform(0.5, 2.0)));
        }
        else
        {
            a2 = coretest::uniform_sphere(rng);
            k2 = rng.log_uniform(1e-2, 1e4);
        }
        PdfsimLobeState s1 = state_with(a1, k1, 21.0f), s2 = state_with(a2, k2, 21.0f);
        double ref = pdfsim_accept_similarity(pdfsim_lobe_state_to_vmf(s1), pdfsim_lobe_state_to_vmf(s2), params);
        PdfsimVmf q1 = pdfsim_comparison_lobe_unpack(pdfsim_lobe_state_pack(s1, params.vmf_alpha), params);
        PdfsimVmf q2 = pdfsim_comparison_lobe_unpack(pdfsim_lobe_state_pack(s2, params.vmf_alpha), params);
        float e = float(std::fabs(double(pdfsim_comparison_acceptance(q1, q2, params)) - ref));
        err.push_back(e);
        sum += e;
    }
    std::sort(err.begin(), err.end());
    const double mx = err.back(), q999 = err[std::size_t(0.999 * (n - 1))], mean = sum / n;
    std::printf("[core.estimator] 4-byte layout, %d pairs: |d S^beta| max %.4f, 99.9 %% %.4f, mean %.5f\n", n, mx, q999, mean);
    CHECK(mx <= 0.11);
    CHECK(q999 <= 0.075);
    CHECK(mean <= 0.0065);
}

TEST_CASE("core.estimator: Banerjee inverse", "[core][estimator]")
{
    // pdfsim_lobe_mean_length_from_sharpness against bisection of Banerjee's k(r) in double, on
    // 0 and k log-uniform over 1e-6..1e6: r within 2e-7 (about 2 float ulps at 1), 1 - r within
    // 1e-4 relative up to k = 1e3 (beyond, float's spacing near 1 is the limit), clamped inputs.
    coretest::Rng rng(0xbae4u);
    double worst = 0, worst_s = 0;
    for (int i = 0; i < 100000; ++i)
    {
        double k = rng.log_uniform(1e-6, 1e6);
        double r = coretest::banerjee_r(k);
        double got = pdfsim_lobe_mean_length_from_sharpness(float(k));
        double rf = coretest::banerjee_r(double(float(k)));
        worst = std::max(worst, std::fabs(got - r));
        if (k > 10.0 && k < 1e3) worst_s = std::max(worst_s, std::fabs((1.0 - got) / (1.0 - rf) - 1.0));
    }
    std::printf("[core.estimator] Banerjee inverse: |r| %.3g, 1 - r relative %.3g\n", worst, worst_s);
    CHECK(worst <= 2e-7);
    CHECK(worst_s <= 1e-4);
    CHECK(pdfsim_lobe_mean_length_from_sharpness(0.0f) == 0.0f);
    CHECK(pdfsim_lobe_mean_length_from_sharpness(kNaN) == 0.0f);
    CHECK(pdfsim_lobe_mean_length_from_sharpness(-5.0f) == 0.0f);
    CHECK(pdfsim_lobe_mean_length_from_sharpness(kInf) > 0.999998f);
}

TEST_CASE("core.estimator: fused comparison acceptance equals the two-step form", "[core][heuristics]")
{
    // pdfsim_comparison_acceptance against pdfsim_vmf_acceptance(pdfsim_comparison_similarity)
    // and against S^beta computed in long double from the closed form
    // S = sqrt(A(2ka) A(2kb)) / A(kd) exp(kd - ka - kb) (A(k) = k / (1 - e^-2k)), for smoothed
    // lobes k in [0, 100), axes within 0.3 rad or random; soft and hard modes.
    coretest::Rng rng(0xf05edu);
    PdfsimParams p = pdfsim_params_default();
    auto A = [](long double k) { return k < 1e-12L ? 0.5L : k / -std::expm1(-2.0L * k); };
    double worst = 0, worst_ref = 0;
    int hard_bad = 0;
    for (int i = 0; i < 200000; ++i)
    {
        D3 a1 = coretest::uniform_sphere(rng);
        D3 a2 = (i % 2) ? coretest::perturb(a1, rng.log_uniform(1e-5, 0.3), rng) : coretest::uniform_sphere(rng);
        PdfsimVmf la = pdfsim_vmf_make(coretest::to_f3(a1), float(rng.uniform() < 0.05 ? 0.0 : rng.log_uniform(1e-3, 99.9)));
        PdfsimVmf lb = pdfsim_vmf_make(coretest::to_f3(a2), float(rng.log_uniform(1e-3, 99.9)));
        p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
        double fused = pdfsim_comparison_acceptance(la, lb, p);
        double two = pdfsim_vmf_acceptance(pdfsim_comparison_similarity(la, lb, p), p.vmf_beta, false, p.hard_threshold);
        D3 ma = coretest::to_d3(la.axis), mb = coretest::to_d3(lb.axis);
        long double ka = la.sharpness, kb = lb.sharpness;
        D3 sumv = ma * double(ka) + mb * double(kb);
        long double kd = std::sqrt((long double)coretest::dot(sumv, sumv));
        long double logs = 0.5L * std::log(A(2 * ka) * A(2 * kb)) - std::log(A(kd)) + (kd - ka - kb);
        double ref = double(std::exp((long double)p.vmf_beta * std::min(logs, 0.0L)));
        worst = std::max(worst, std::fabs(fused - two));
        worst_ref = std::max(worst_ref, std::fabs(fused - ref));
        p.acceptance = PDFSIM_ACCEPTANCE_HARD;
        double hf = pdfsim_comparison_acceptance(la, lb, p);
        if (hf != ((fused > p.hard_threshold) ? 1.0 : 0.0)) ++hard_bad;
    }
    std::printf("[core.heuristics] fused S^beta: vs two-step %.3g, vs long double %.3g\n", worst, worst_ref);
    CHECK(worst <= 2e-4);
    CHECK(worst_ref <= 5e-4);  // float rounding of kd and the logs, times beta = 30
    CHECK(hard_bad == 0);
    PdfsimVmf same = pdfsim_vmf_make(glm::vec3(0, 0, 1), 50.0f);
    p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
    CHECK(pdfsim_comparison_acceptance(same, same, p) == 1.0f);
    CHECK(pdfsim_comparison_acceptance(pdfsim_vmf_uniform(), pdfsim_vmf_uniform(), p) == 1.0f);
    PdfsimVmf bad;
    bad.axis = glm::vec3(kNaN, 0, 0);
    bad.sharpness = kInf;
    float g = pdfsim_comparison_acceptance(bad, same, p);
    CHECK((g >= 0.0f && g <= 1.0f));
}

TEST_CASE("core.vmf: pdfsim_vmf_a_trusted against long double", "[core][vmf]")
{
    // A(k) = k / (1 - e^-2k) in long double (expm1), k = 0 and log-uniform over 1e-8..4e6, and
    // both sides of the switch at k = 1/4: relative error within 3e-7.
    coretest::Rng rng(0xa7u);
    double worst = 0;
    auto ref = [](long double k) { return k == 0.0L ? 0.5L : k / -std::expm1(-2.0L * k); };
    for (int i = 0; i < 200000; ++i)
    {
        float k = (i % 3 == 0) ? float(rng.uniform(0.2, 0.3)) : float(rng.log_uniform(1e-8, 4e6));
        worst = std::max(worst, double(std::fabs(pdfsim_vmf_a_trusted(k) / ref(k) - 1.0L)));
    }
    std::printf("[core.vmf] pdfsim_vmf_a_trusted: worst relative error %.3g\n", worst);
    CHECK(worst <= 3e-7);
    CHECK(pdfsim_vmf_a_trusted(0.0f) == 0.5f);
}
