// Unbiasedness of RIS and of the 1/M reservoir combine on a 1D toy integral.
//
// Integrand f(x) = x^2 + 0.1 on [0, 1], integral I = 1/3 + 0.1 = 13/30 (closed form).
// Target p^(x) = 0.2 + x (a smooth approximation of f, p^ != f, p^ > 0 wherever f > 0).
// Estimator: f(y) W of the reservoir, averaged over N independent trials.
// Hypothesis H0: E[f(y) W] = I. Statistic: z = (mean - I) / sigma, sigma = sqrt(s^2 / N)
// from the sample variance. Threshold |z| <= 4 (two-sided false-alarm rate 6e-5 under the
// CLT; seeds are fixed so the outcome is deterministic).
// Where an estimator is biased by construction (1/M combine over different supports), its
// expectation is derived in closed form below and the measurement must match that instead,
// with the same 4-sigma rule, and the bias must be resolvable (|bias| > 4 sigma), which
// shows that the unbiased cases were tested with enough power.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cstdio>
#include <random>
#include <vector>

#include "stats_util.hpp"
#include "toy_model.hpp"

namespace {

double f(double x) { return x * x + 0.1; }
// Integral of f over [lo, hi] (clamped to [0, 1]): (hi^3 - lo^3) / 3 + 0.1 (hi - lo).
double f_integral(double lo, double hi)
{
    lo = std::max(lo, 0.0);
    hi = std::min(hi, 1.0);
    return hi > lo ? (hi * hi * hi - lo * lo * lo) / 3.0 + 0.1 * (hi - lo) : 0.0;
}
const double kI = 13.0 / 30.0;
const toy::LinearTarget kTarget{0.0f, 1.0f, 0.2f, 1.0f};

double estimate(const pdfsim::PdfsimReservoir& r)
{
    if (r.light_id == pdfsim::PDFSIM_INVALID_LIGHT || !(r.W > 0.0f)) return 0.0;
    return f(static_cast<double>(r.light_uv.x)) * static_cast<double>(r.W);
}

constexpr long long kTrials = 200000;

}  // namespace

TEST_CASE("statistics: RIS with pdfsim_reservoir_stream and finalize(M) is unbiased", "[statistics]")
{
    // M candidates from a uniform or a linear (0.5 + x) source; H0: E[f(y) W] = 13/30.
    const toy::Source sources[] = {toy::Source::uniform, toy::Source::linear};
    const int ms[] = {1, 4, 32};
    std::uint32_t seed = 1000u;
    for (toy::Source s : sources)
        for (int m : ms)
        {
            std::mt19937 rng(seed++);
            stats::Accumulator acc;
            for (long long t = 0; t < kTrials; ++t)
            {
                pdfsim::PdfsimReservoir r = toy::ris(kTarget, m, s, rng);
                acc.add(estimate(r));
            }
            double z = (acc.mean - kI) / acc.sigma();
            std::printf("[statistics] RIS source=%s M=%2d: mean %.6f, I %.6f, bias %+.2e, sigma %.2e, z %+.2f\n",
                        s == toy::Source::uniform ? "uniform" : "linear ", m, acc.mean, kI, acc.mean - kI,
                        acc.sigma(), z);
            INFO("source " << (s == toy::Source::uniform ? "uniform" : "linear") << ", M = " << m);
            CHECK(std::abs(z) <= 4.0);
        }
}

TEST_CASE("statistics: 1/M combine of independent reservoirs with the same target is unbiased", "[statistics]")
{
    // K = 2..5 independent RIS reservoirs with M_i candidates (uniform source), merged with
    // weight_scale = confidence = M_i and target_here = p^(y_i), then finalize(r.M).
    // E[f(y) W] = sum_i (M_i / sum M) E[f(y_i) W_i] = I. H0: mean = 13/30.
    const int m_of[] = {1, 3, 8, 2, 5};
    for (int k = 2; k <= 5; ++k)
    {
        std::mt19937 rng(2000u + static_cast<std::uint32_t>(k));
        stats::Accumulator acc;
        float m_total = 0.0f;
        for (int i = 0; i < k; ++i) m_total += static_cast<float>(m_of[i]);
        long long bad_m = 0;
        for (long long t = 0; t < kTrials; ++t)
        {
            pdfsim::PdfsimReservoir r = pdfsim::pdfsim_reservoir_empty();
            for (int i = 0; i < k; ++i)
            {
                pdfsim::PdfsimReservoir src = toy::ris(kTarget, m_of[i], toy::Source::uniform, rng);
                float mi = src.M;
                pdfsim::pdfsim_reservoir_combine(r, src, kTarget(src.light_uv.x), mi, mi, stats::uniform01(rng));
            }
            if (r.M != m_total) ++bad_m;
            pdfsim::pdfsim_reservoir_finalize(r, r.M);
            acc.add(estimate(r));
        }
        double z = (acc.mean - kI) / acc.sigma();
        std::printf("[statistics] 1/M combine, same target, K=%d: mean %.6f, bias %+.2e, sigma %.2e, z %+.2f\n", k,
                    acc.mean, acc.mean - kI, acc.sigma(), z);
        INFO("K = " << k);
        CHECK(bad_m == 0);
        CHECK(std::abs(z) <= 4.0);
    }
}

TEST_CASE("statistics: 1/M combine with different targets: unbiased for equal supports, biased otherwise",
          "[statistics]")
{
    // Reservoir i is RIS (uniform source) for its own target p^_i; the merge happens at the
    // pixel whose target is p^_c = p^ and integrand f. Each reservoir's sample enters with
    // weight M_i p^_c(y_i) W_i and W = sum / (p^_c(y) sum M). Since E[g(y_i) W_i] is the
    // integral of g over supp p^_i (RIS is unbiased over its own support),
    //   E[f(y) W] = sum_i (M_i / sum M) * integral of f over supp p^_i,
    // which equals I only when every support covers supp f.
    struct Input
    {
        toy::LinearTarget target;
        int m;
    };
    const Input same_support[] = {
        {kTarget, 4},
        {toy::LinearTarget{0.0f, 1.0f, 1.5f, -1.0f}, 2},  // another shape, full support
        {toy::LinearTarget{0.0f, 1.0f, 0.1f, 3.0f}, 3},   // another shape, full support
    };
    const Input different_support[] = {
        {kTarget, 4},
        {toy::LinearTarget{0.0f, 1.0f, 1.5f, -1.0f}, 2},
        {toy::LinearTarget{0.5f, 1.0f, 0.5f, 2.0f}, 3},  // zero on [0, 0.5) where f > 0
        {toy::LinearTarget{0.0f, 0.7f, 1.0f, 0.0f}, 8},  // zero on (0.7, 1]
    };
    auto run = [](const Input* in, int n, std::uint32_t seed, const char* name, bool expect_bias) {
        double m_total = 0.0, expected = 0.0;
        for (int i = 0; i < n; ++i) m_total += in[i].m;
        for (int i = 0; i < n; ++i)
            expected += in[i].m / m_total * f_integral(in[i].target.lo, in[i].target.hi);
        std::mt19937 rng(seed);
        stats::Accumulator acc;
        for (long long t = 0; t < kTrials; ++t)
        {
            pdfsim::PdfsimReservoir r = pdfsim::pdfsim_reservoir_empty();
            for (int i = 0; i < n; ++i)
            {
                pdfsim::PdfsimReservoir src = toy::ris(in[i].target, in[i].m, toy::Source::uniform, rng);
                float t_here = src.light_id != pdfsim::PDFSIM_INVALID_LIGHT ? kTarget(src.light_uv.x) : 0.0f;
                pdfsim::pdfsim_reservoir_combine(r, src, t_here, src.M, src.M, stats::uniform01(rng));
            }
            pdfsim::pdfsim_reservoir_finalize(r, r.M);
            acc.add(estimate(r));
        }
        double z_expected = (acc.mean - expected) / acc.sigma();
        double z_bias = (acc.mean - kI) / acc.sigma();
        std::printf("[statistics] 1/M combine, %s: mean %.6f, I %.6f, measured bias %+.5f +- %.5f (z %+.1f), "
                    "predicted bias %+.5f (z vs prediction %+.2f)\n",
                    name, acc.mean, kI, acc.mean - kI, acc.sigma(), z_bias, expected - kI, z_expected);
        INFO(name);
        CHECK(std::abs(z_expected) <= 4.0);
        if (expect_bias)
            CHECK(std::abs(z_bias) > 4.0);
        else
            CHECK(std::abs(expected - kI) < 1e-12);
    };
    run(same_support, 3, 3001u, "different shapes, same support", false);
    run(different_support, 4, 3002u, "different supports", true);
}
