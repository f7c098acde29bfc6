// Selection frequencies of weighted reservoir sampling (pdfsim_reservoir_stream) and of the
// reservoir combine (pdfsim_reservoir_combine), by Pearson's chi-square goodness-of-fit test.
//
// Hypothesis H0: after streaming all candidates, candidate i is the selected one with
// probability p_i = w_i / sum_j w_j, where bad weights (0, negative, NaN) count as 0 (the
// documented contract of pdfsim_reservoir_stream).
// Statistic: X^2 = sum over cells with p_i > 0 of (O_i - N p_i)^2 / (N p_i), with
// df = (number of cells with p_i > 0) - 1.
// Threshold: the upper 1e-4 critical value of chi-square(df), computed in the test with the
// Wilson-Hilferty approximation. Cells with p_i = 0 must have O_i = 0 exactly.
// Seeds are fixed, so the outcome is deterministic; under H0 a random seed would fail with
// probability about 1e-4.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <array>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "stats_util.hpp"

namespace {

constexpr double kAlpha = 1e-4;

struct ChiSquare
{
    double statistic = 0.0;
    int df = 0;
    double critical = 0.0;
    long long impossible_hits = 0;  // selections of cells with p = 0
    double min_expected = 0.0;
};

// Pearson's X^2 of the observed counts against probabilities p (which sum to 1) over n trials.
ChiSquare chi_square(const std::vector<long long>& observed, const std::vector<double>& p, long long n)
{
    ChiSquare c;
    c.min_expected = std::numeric_limits<double>::infinity();
    int cells = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
    {
        if (p[i] > 0.0)
        {
            double e = p[i] * static_cast<double>(n);
            double d = static_cast<double>(observed[i]) - e;
            c.statistic += d * d / e;
            c.min_expected = std::min(c.min_expected, e);
            ++cells;
        }
        else
        {
            c.impossible_hits += observed[i];
        }
    }
    c.df = cells - 1;
    c.critical = stats::chi2_critical(c.df, kAlpha);
    return c;
}

}  // namespace

TEST_CASE("statistics: Wilson-Hilferty chi-square critical values match tabulated values", "[statistics]")
{
    // Tabulated upper quantiles (chi-square, 1 - alpha = 0.9999): df 10 -> 35.564, df 6 -> 27.856.
    // Wilson-Hilferty is 1.1 % (df 10) and 1.9 % (df 6) high in this far tail; the tests only
    // need a threshold near the 1e-4 point.
    CHECK(stats::normal_upper_quantile(1e-4) == Approx(3.719016).epsilon(1e-6));
    CHECK(stats::chi2_critical(10, 1e-4) == Approx(35.564).epsilon(0.015));
    CHECK(stats::chi2_critical(6, 1e-4) == Approx(27.856).epsilon(0.02));
}

TEST_CASE("statistics: pdfsim_reservoir_stream selects candidate i with probability w_i / sum w", "[statistics]")
{
    // K = 16 candidates, weights over 4.4 decades (0.01 .. 250) plus zero, negative and NaN
    // weights that must never be selected. Smallest expected count: N * 0.01 / sum ~ 23.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::array<float, 16> w = {0.0f, 0.01f, 250.0f, 0.0f, 1.0f,   0.05f, 7.5f, nan,
                                     0.3f, 120.0f, -2.0f, 3.0f, 0.02f, 40.0f, 0.0f, 12.0f};
    constexpr long long kTrials = 1000000;

    std::vector<double> p(w.size(), 0.0);
    double sum = 0.0;
    for (std::size_t i = 0; i < w.size(); ++i)
        if (w[i] > 0.0f) sum += static_cast<double>(w[i]);  // NaN > 0 is false
    for (std::size_t i = 0; i < w.size(); ++i)
        p[i] = w[i] > 0.0f ? static_cast<double>(w[i]) / sum : 0.0;

    std::mt19937 rng(20230501u);
    std::vector<long long> counts(w.size(), 0);
    long long empty = 0, bad_fields = 0;
    for (long long t = 0; t < kTrials; ++t)
    {
        pdfsim::PdfsimReservoir r = pdfsim::pdfsim_reservoir_empty();
        std::uint32_t taken_last = pdfsim::PDFSIM_INVALID_LIGHT;
        for (std::uint32_t i = 0; i < w.size(); ++i)
        {
            // The target (10 + i) and uv identify the candidate, so the kept fields can be checked.
            float u = stats::uniform01(rng);
            if (pdfsim::pdfsim_reservoir_stream(r, i, glm::vec2(0.0625f * static_cast<float>(i), 0.5f),
                                                10.0f + static_cast<float>(i), w[i], 1.0f, u))
                taken_last = i;
        }
        if (r.light_id == pdfsim::PDFSIM_INVALID_LIGHT)
        {
            ++empty;
            continue;
        }
        ++counts[r.light_id];
        const std::uint32_t id = r.light_id;
        if (id != taken_last || r.target != 10.0f + static_cast<float>(id) ||
            r.light_uv.x != 0.0625f * static_cast<float>(id) || r.light_uv.y != 0.5f || r.M != 16.0f)
            ++bad_fields;
    }
    REQUIRE(empty == 0);
    REQUIRE(bad_fields == 0);

    ChiSquare c = chi_square(counts, p, kTrials);
    std::printf("[statistics] reservoir_stream: X^2 = %.2f, df = %d, critical(1e-4) = %.2f, min expected = %.1f\n",
                c.statistic, c.df, c.critical, c.min_expected);
    CHECK(c.impossible_hits == 0);  // zero, negative and NaN weights are never selected
    CHECK(c.df == 10);
    CHECK(c.min_expected >= 5.0);
    CHECK(c.statistic < c.critical);
}

TEST_CASE("statistics: pdfsim_reservoir_combine selects source j with probability ~ weight_scale * target_here * W",
          "[statistics]")
{
    // Eight source reservoirs merged into an empty one. The resampling weight of source j is
    // weight_scale_j * target_here_j * W_j; an invalid light, W = 0, target_here = 0 and a NaN
    // weight_scale each give weight 0. The merged reservoir must carry the selected source's
    // light and uv, target = target_here (p^ at the merging pixel) and M = sum of confidences.
    struct Src
    {
        std::uint32_t id;
        float W, target_here, scale, confidence;
    };
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::array<Src, 8> src = {{
        {0u, 2.0f, 0.5f, 1.0f, 1.0f},                            // 1.0
        {1u, 0.25f, 4.0f, 20.0f, 20.0f},                         // 20
        {pdfsim::PDFSIM_INVALID_LIGHT, 3.0f, 1.0f, 1.0f, 1.0f},  // empty source: 0
        {3u, 0.0f, 1.0f, 5.0f, 5.0f},                            // W = 0: 0
        {4u, 1.5f, 0.02f, 2.0f, 2.0f},                           // 0.06
        {5u, 1.0f, 0.0f, 8.0f, 8.0f},                            // target_here = 0: 0
        {6u, 7.0f, 0.9f, nan, 3.0f},                             // NaN weight_scale: 0
        {7u, 0.6f, 3.0f, 4.0f, 4.0f},                            // 7.2
    }};
    constexpr long long kTrials = 1000000;

    std::vector<double> p(src.size(), 0.0);
    double sum = 0.0;
    for (std::size_t j = 0; j < src.size(); ++j)
    {
        const Src& s = src[j];
        double wj = (s.id != pdfsim::PDFSIM_INVALID_LIGHT && s.scale > 0.0f)
                        ? static_cast<double>(s.scale) * s.target_here * s.W
                        : 0.0;
        p[j] = wj;
        sum += wj;
    }
    for (double& x : p) x /= sum;
    float m_expected = 0.0f;
    for (const Src& s : src) m_expected += s.confidence;

    std::mt19937 rng(77u);
    std::vector<long long> counts(src.size(), 0);
    long long empty = 0, bad_fields = 0;
    for (long long t = 0; t < kTrials; ++t)
    {
        pdfsim::PdfsimReservoir r = pdfsim::pdfsim_reservoir_empty();
        int sel = -1;
        for (std::size_t j = 0; j < src.size(); ++j)
        {
            pdfsim::PdfsimReservoir s = pdfsim::pdfsim_reservoir_empty();
            s.light_id = src[j].id;
            s.light_uv = glm::vec2(0.1f * static_cast<float>(j), 0.25f);
            s.target = 100.0f;  // the source's own target: must not be kept
            s.W = src[j].W;
            s.M = src[j].confidence;
            if (pdfsim::pdfsim_reservoir_combine(r, s, src[j].target_here, src[j].scale, src[j].confidence,
                                                 stats::uniform01(rng)))
                sel = static_cast<int>(j);
        }
        if (sel < 0)
        {
            ++empty;
            continue;
        }
        ++counts[static_cast<std::size_t>(sel)];
        const Src& s = src[static_cast<std::size_t>(sel)];
        if (r.light_id != s.id || r.target != s.target_here || r.light_uv.x != 0.1f * static_cast<float>(sel) ||
            r.M != m_expected)
            ++bad_fields;
    }
    REQUIRE(empty == 0);
    REQUIRE(bad_fields == 0);

    ChiSquare c = chi_square(counts, p, kTrials);
    std::printf("[statistics] reservoir_combine: X^2 = %.2f, df = %d, critical(1e-4) = %.2f, min expected = %.1f\n",
                c.statistic, c.df, c.critical, c.min_expected);
    CHECK(c.impossible_hits == 0);
    CHECK(c.df == 3);
    CHECK(c.min_expected >= 5.0);
    CHECK(c.statistic < c.critical);
}
