// tests/core/test_rng.cpp - rng.h: uniformity, range, stream independence, distinct sequences.
//
// Expected values: chi-square critical values computed here from the regularized incomplete
// gamma function (cross-checked with Wilson-Hilferty), the standard error of a Pearson
// correlation of independent variables (1 / sqrt(N)), and the birthday-problem expectation for
// collisions of 32-bit states.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "core_test_util.hpp"

using namespace pdfsim;

namespace {

double chi_square_64(const std::vector<double>& xs)
{
    std::vector<double> counts(64, 0.0);
    for (double x : xs) counts[std::min<std::size_t>(63, std::size_t(x * 64.0))] += 1.0;
    double expected = double(xs.size()) / 64.0, chi2 = 0.0;
    for (double c : counts) chi2 += (c - expected) * (c - expected) / expected;
    return chi2;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b)
{
    double n = double(a.size()), ma = 0, mb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        ma += a[i];
        mb += b[i];
    }
    ma /= n;
    mb /= n;
    double sab = 0, saa = 0, sbb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
    {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
    }
    return sab / std::sqrt(saa * sbb);
}

// Inverse of the Weyl step 0x9e3779b9 modulo 2^32 (Newton iteration for odd numbers).
std::uint32_t weyl_inverse()
{
    std::uint32_t a = 0x9e3779b9u, x = a;
    for (int i = 0; i < 5; ++i) x *= 2u - a * x;
    return x;
}

}  // namespace

TEST_CASE("core.rng: the chi-square critical value helper is right", "[core][rng]")
{
    // Tabulated chi-square quantiles (e.g. NIST/SEMATECH e-Handbook, table 1.3.6.7.4):
    // dof 10, p 0.05 -> 18.307; dof 63, p 0.05 -> about 82.53. Wilson-Hilferty at p = 1e-4
    // (z = 3.7190) agrees with the exact quantile to well under 1 % at 63 dof.
    CHECK(coretest::chi_square_critical(10.0, 0.05) == Approx(18.307).epsilon(1e-4));
    CHECK(coretest::chi_square_critical(63.0, 0.05) == Approx(82.529).epsilon(1e-3));
    CHECK(coretest::chi_square_critical(63.0, 1e-4) ==
          Approx(coretest::chi_square_wilson_hilferty(63.0, 3.7190)).epsilon(0.01));
}

TEST_CASE("core.rng: pdfsim_rng_next is uniform on 0 <= u < 1 (chi-square, 64 bins)", "[core][rng]")
{
    // H0: uniform. 64 bins, 63 degrees of freedom, 10^6 draws; reject at p = 1e-4 (the critical
    // value is computed, about 113). Fixed pixel/frame/stream, so the outcome is deterministic.
    const double crit = coretest::chi_square_critical(63.0, 1e-4);
    const int n = 1000000;

    // (a) one stream, 10^6 consecutive draws.
    PdfsimRng r = pdfsim_rng_init(pdfsim_uint2(17u, 42u), 7u, PDFSIM_RNG_STREAM_INITIAL);
    std::vector<double> xs(n);
    float lo = 1.0f, hi = 0.0f;
    int out_of_range = 0;
    for (int i = 0; i < n; ++i)
    {
        float u = pdfsim_rng_next(r);
        if (!(u >= 0.0f && u < 1.0f)) ++out_of_range;
        lo = std::min(lo, u);
        hi = std::max(hi, u);
        xs[i] = u;
    }
    double chi_seq = chi_square_64(xs);

    // (b) the first draw of 10^6 different pixels (1000 x 1000, frame 3): the per-pixel seeding.
    std::vector<double> ys(n);
    for (int i = 0; i < n; ++i)
    {
        PdfsimRng p = pdfsim_rng_init(pdfsim_uint2(std::uint32_t(i % 1000), std::uint32_t(i / 1000)), 3u,
                                      PDFSIM_RNG_STREAM_SPATIAL);
        float u = pdfsim_rng_next(p);
        if (!(u >= 0.0f && u < 1.0f)) ++out_of_range;
        ys[i] = u;
    }
    double chi_pix = chi_square_64(ys);

    // (c) the first draw of 10^6 consecutive frames of one pixel.
    for (int i = 0; i < n; ++i)
    {
        PdfsimRng p = pdfsim_rng_init(pdfsim_uint2(5u, 9u), std::uint32_t(i), PDFSIM_RNG_STREAM_SIMILARITY);
        ys[i] = pdfsim_rng_next(p);
    }
    double chi_frame = chi_square_64(ys);

    std::printf("[core.rng] chi-square (63 dof, critical %.2f at p = 1e-4): sequence %.2f, pixels %.2f, frames %.2f\n",
                crit, chi_seq, chi_pix, chi_frame);
    CHECK(out_of_range == 0);
    CHECK(chi_seq < crit);
    CHECK(chi_pix < crit);
    CHECK(chi_frame < crit);
    // The extremes come close to 0 and 1 (10^6 draws: P(min > 1e-4) = (1 - 1e-4)^1e6 ~ e^-100).
    CHECK(lo < 1e-4f);
    CHECK(hi > 1.0f - 1e-4f);
    // Largest possible value: (2^24 - 1) * 2^-24 < 1, so 1.0 is unreachable by construction.
    CHECK(float(0xffffffu) * 5.9604644775390625e-8f < 1.0f);
}

TEST_CASE("core.rng: INITIAL and SIMILARITY streams are uncorrelated", "[core][rng]")
{
    // For independent uniform variables the sample Pearson r has standard error 1 / sqrt(N);
    // |r| < 5 / sqrt(N) is a 5-sigma bound. Checked three ways: first draws over pixels, the
    // k-th draws of one pixel's sequences, and every pair of the four SDK streams.
    const int n = 1000000;
    const double bound = 5.0 / std::sqrt(double(n));
    std::vector<double> a(n), b(n);
    for (int i = 0; i < n; ++i)
    {
        pdfsim_uint2 px(std::uint32_t(i % 1024), std::uint32_t(i / 1024));
        PdfsimRng ri = pdfsim_rng_init(px, 12u, PDFSIM_RNG_STREAM_INITIAL);
        PdfsimRng rs = pdfsim_rng_init(px, 12u, PDFSIM_RNG_STREAM_SIMILARITY);
        a[i] = pdfsim_rng_next(ri);
        b[i] = pdfsim_rng_next(rs);
    }
    double r_pixels = pearson(a, b);

    PdfsimRng ri = pdfsim_rng_init(pdfsim_uint2(640u, 360u), 99u, PDFSIM_RNG_STREAM_INITIAL);
    PdfsimRng rs = pdfsim_rng_init(pdfsim_uint2(640u, 360u), 99u, PDFSIM_RNG_STREAM_SIMILARITY);
    for (int i = 0; i < n; ++i)
    {
        a[i] = pdfsim_rng_next(ri);
        b[i] = pdfsim_rng_next(rs);
    }
    double r_sequence = pearson(a, b);
    std::printf("[core.rng] correlation INITIAL vs SIMILARITY: over pixels %.3g, along a sequence %.3g (bound %.3g)\n",
                r_pixels, r_sequence, bound);
    CHECK(std::fabs(r_pixels) < bound);
    CHECK(std::fabs(r_sequence) < bound);

    const int m = 200000;
    const double bound_m = 5.0 / std::sqrt(double(m));
    const std::uint32_t streams[] = {PDFSIM_RNG_STREAM_INITIAL, PDFSIM_RNG_STREAM_TEMPORAL, PDFSIM_RNG_STREAM_SPATIAL,
                                     PDFSIM_RNG_STREAM_SIMILARITY, PDFSIM_RNG_STREAM_USER};
    std::vector<std::vector<double>> s(5, std::vector<double>(m));
    for (int i = 0; i < m; ++i)
        for (int k = 0; k < 5; ++k)
        {
            PdfsimRng g = pdfsim_rng_init(pdfsim_uint2(std::uint32_t(i % 500), std::uint32_t(i / 500)), 1u, streams[k]);
            pdfsim_rng_next(g);  // second draw: streams must not be shifted copies either
            s[k][i] = pdfsim_rng_next(g);
        }
    for (int k = 0; k < 5; ++k)
        for (int l = k + 1; l < 5; ++l)
        {
            double r = pearson(s[k], s[l]);
            INFO("streams " << streams[k] << " and " << streams[l] << ": r = " << r);
            CHECK(std::fabs(r) < bound_m);
        }
}

TEST_CASE("core.rng: different pixels, frames and streams give different sequences", "[core][rng]")
{
    // hash_u32 is a bijection of 32-bit words (odd multiplies, xorshifts), so two generators
    // produce the same first draw iff their states are equal, and then the same sequence.
    // With the Weyl counter, state B = state A + m * 0x9e3779b9 means B is A shifted by m draws;
    // |m| < 64 would make two routines reuse each other's numbers.
    // (1) Neighbours (right, below, next frame) and the 4 streams of a pixel: no equal state,
    //     no shift below 64 draws. For ideal 32-bit states the chance of any hit over these
    //     ~1.3 * 10^6 pairs is about 1.3e6 * 128 / 2^32 = 0.04; the fixed seeds make it deterministic.
    const std::uint32_t inv = weyl_inverse();
    REQUIRE(inv * 0x9e3779b9u == 1u);
    auto lag = [&](std::uint32_t a, std::uint32_t b) {
        std::int32_t m = std::int32_t((b - a) * inv);
        return m < 0 ? -std::int64_t(m) : std::int64_t(m);
    };
    int near = 0;
    long pairs = 0;
    for (std::uint32_t f = 0; f < 4; ++f)
        for (std::uint32_t y = 0; y < 192; ++y)
            for (std::uint32_t x = 0; x < 192; ++x)
            {
                std::uint32_t st[4];
                for (std::uint32_t k = 0; k < 4; ++k) st[k] = pdfsim_rng_init(pdfsim_uint2(x, y), f, k).state;
                std::uint32_t right = pdfsim_rng_init(pdfsim_uint2(x + 1, y), f, 0u).state;
                std::uint32_t below = pdfsim_rng_init(pdfsim_uint2(x, y + 1), f, 0u).state;
                std::uint32_t next = pdfsim_rng_init(pdfsim_uint2(x, y), f + 1, 0u).state;
                std::uint32_t swapped = pdfsim_rng_init(pdfsim_uint2(y, x), f, 0u).state;
                for (int k = 0; k < 4; ++k)
                    for (int l = k + 1; l < 4; ++l, ++pairs) near += lag(st[k], st[l]) < 64;
                near += lag(st[0], right) < 64;
                near += lag(st[0], below) < 64;
                near += lag(st[0], next) < 64;
                near += (x != y) && lag(st[0], swapped) < 64;
                pairs += 4;
            }
    INFO(pairs << " pairs");
    CHECK(near == 0);

    // (2) Global collisions among 2^20 (pixel, frame) seeds: for a uniform 32-bit state the
    //     expected number of colliding pairs is N (N - 1) / 2^33 = 128 (birthday problem); a
    //     structured hash would give far more. Bound: Poisson mean 128 + 6 sigma = 196.
    std::vector<std::uint32_t> states;
    states.reserve(1u << 20);
    for (std::uint32_t f = 0; f < 4; ++f)
        for (std::uint32_t y = 0; y < 512; ++y)
            for (std::uint32_t x = 0; x < 512; ++x) states.push_back(pdfsim_rng_init(pdfsim_uint2(x, y), f, 0u).state);
    std::sort(states.begin(), states.end());
    long collisions = 0;
    for (std::size_t i = 1; i < states.size(); ++i) collisions += states[i] == states[i - 1];
    std::printf("[core.rng] equal 32-bit states among 2^20 (pixel, frame) seeds: %ld (birthday expectation 128)\n",
                collisions);
    CHECK(collisions < 196);

    // (3) The sequences differ element-wise too: two neighbouring pixels' first 1000 draws
    //     agree in about 1000 * 2^-32 places, i.e. none.
    PdfsimRng p = pdfsim_rng_init(pdfsim_uint2(10u, 10u), 0u, PDFSIM_RNG_STREAM_INITIAL);
    PdfsimRng q = pdfsim_rng_init(pdfsim_uint2(11u, 10u), 0u, PDFSIM_RNG_STREAM_INITIAL);
    PdfsimRng t = pdfsim_rng_init(pdfsim_uint2(10u, 10u), 1u, PDFSIM_RNG_STREAM_INITIAL);
    int equal = 0;
    for (int i = 0; i < 1000; ++i)
    {
        std::uint32_t a = pdfsim_rng_next_u32(p), b = pdfsim_rng_next_u32(q), c = pdfsim_rng_next_u32(t);
        equal += (a == b) + (a == c);
    }
    CHECK(equal == 0);
    // Same inputs give the same sequence (counter-based: no hidden state).
    PdfsimRng u1 = pdfsim_rng_init(pdfsim_uint2(3u, 4u), 5u, 6u), u2 = pdfsim_rng_init(pdfsim_uint2(3u, 4u), 5u, 6u);
    for (int i = 0; i < 100; ++i) CHECK(pdfsim_rng_next_u32(u1) == pdfsim_rng_next_u32(u2));
}
