// tests/statistics/stats_util.hpp - small statistics helpers shared by the statistical tests.
//
// Nothing here calls pdfsim: the reference values (critical values, closed-form integrals)
// must be independent of the code under test.
#ifndef PDFSIM_TESTS_STATISTICS_STATS_UTIL_HPP
#define PDFSIM_TESTS_STATISTICS_STATS_UTIL_HPP

#include <cmath>
#include <cstdint>
#include <random>

namespace stats {

// Uniform float in [0, 1) with 24 random bits from a 32-bit Mersenne twister draw (exact, never
// 1.0, identical on every platform, unlike std::uniform_real_distribution<float>).
inline float uniform01(std::mt19937& g)
{
    return static_cast<float>(g() >> 8) * 5.9604644775390625e-8f;
}

// Standard normal upper quantile z with P(Z > z) = alpha (0 < alpha < 0.5), by bisection on
// 0.5 erfc(z / sqrt 2); 200 halvings of [0, 40] reach double precision.
inline double normal_upper_quantile(double alpha)
{
    double lo = 0.0, hi = 40.0;
    for (int i = 0; i < 200; ++i)
    {
        double mid = 0.5 * (lo + hi);
        if (0.5 * std::erfc(mid / std::sqrt(2.0)) > alpha) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

// Upper critical value of the chi-square distribution with df degrees of freedom at tail
// probability alpha, by the Wilson-Hilferty cube-root normal approximation:
//   chi2_{1-alpha}(df) ~ df (1 - 2 / (9 df) + z_alpha sqrt(2 / (9 df)))^3.
// At alpha = 1e-4 it is slightly high: df = 10 gives 35.97 (exact 35.56, +1.1 %), df = 6 gives
// 28.38 (exact 27.86, +1.9 %), df = 3 gives 21.84 (exact 21.11, +3.5 %), i.e. a true tail
// probability a little below 1e-4.
inline double chi2_critical(int df, double alpha)
{
    double d = static_cast<double>(df);
    double z = normal_upper_quantile(alpha);
    double c = 1.0 - 2.0 / (9.0 * d) + z * std::sqrt(2.0 / (9.0 * d));
    return d * c * c * c;
}

// Running mean and variance (Welford), in double.
struct Accumulator
{
    long long n = 0;
    double mean = 0.0;
    double m2 = 0.0;
    void add(double x)
    {
        ++n;
        double d = x - mean;
        mean += d / static_cast<double>(n);
        m2 += d * (x - mean);
    }
    double variance() const { return n > 1 ? m2 / static_cast<double>(n - 1) : 0.0; }
    // Standard error of the mean, sqrt(s^2 / n).
    double sigma() const { return n > 1 ? std::sqrt(variance() / static_cast<double>(n)) : 0.0; }
};

}  // namespace stats

#endif  // PDFSIM_TESTS_STATISTICS_STATS_UTIL_HPP
