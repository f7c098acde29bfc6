// tests/vmf/test_vmf_math.cpp - pdfsim_expm1 and pdfsim_log1p (math.h), which vmf.h uses for
// A(k), the mean cosine and the sampler, against std::expm1 / std::log1p in double on the same
// float inputs.
//
// Bounds (relative): expm1 < 2e-7 near zero (|x| < 0.5, the polynomial branch: about 3 ulp of
// float32, ulp = 6e-8); log1p < 2.5e-7 there (about 4 ulp: the rounding of z = x / (2 + x)
// costs up to 1.5 ulp before the series, as documented in math.h); < 1e-6 elsewhere (exp / log
// of float32 plus one rounding).
// The sweeps below are dense samples; the worst inputs of an exhaustive scan of every float
// with 2^-40 <= |x| < 8 (done offline: 9 s, too slow for the suite) are added explicitly:
//   expm1: 1.25e-7 at x = 0.433503479 (|x| < 0.5), 1.19e-7 at x = 0.69348681 (elsewhere);
//   log1p: 2.28e-7 at x = 0.00810277369 and 2.11e-7 at x = -0.410911262 (|x| < 0.5),
//          1.35e-7 at x = 0.500176132 (elsewhere).
#include <catch2/catch.hpp>

#include "vmf_reference.hpp"
#include "vmf_worst.hpp"

#include <cmath>
#include <initializer_list>
#include <limits>
#include <vector>

using namespace pdfsim;
using vmf_ref::Worst;

namespace {

// Inputs: log-spaced magnitudes 1e-38..0.5 of both signs (and the denormal 1e-40), the floats
// on both sides of the branch points +-0.5, and a uniform grid over [lo, hi] with `steps` points.
std::vector<float> inputs(double lo, double hi, int steps)
{
    std::vector<float> x = {0.0f, -0.0f, 1e-40f, -1e-40f};
    for (int i = 0; i <= 3800; ++i)
    {
        float m = float(std::pow(10.0, -38.0 + i * (std::log10(0.5) + 38.0) / 3800.0));
        x.push_back(m);
        x.push_back(-m);
    }
    for (float b : {0.5f, -0.5f})
    {
        float v = b;
        for (int i = 0; i < 64; ++i) v = std::nextafter(v, 0.0f);
        for (int i = 0; i < 128; ++i, v = std::nextafter(v, b * 4.0f)) x.push_back(v);
    }
    for (int i = 0; i <= steps; ++i) x.push_back(float(lo + (hi - lo) * i / steps));
    return x;
}

}  // namespace

TEST_CASE("vmf: pdfsim_expm1 matches std::expm1 from -87 to 88", "[vmf][math]")
{
    Worst near, far;
    std::vector<float> xs = inputs(-87.0, 88.0, 175000);
    xs.push_back(0.433503479f);  // exhaustive-scan maxima (see the file comment)
    xs.push_back(0.69348681f);
    for (float x : xs)
    {
        if (x < -87.0f || x > 88.0f) continue;
        double ref = std::expm1(double(x));
        float got = pdfsim_expm1(x);
        REQUIRE(std::isfinite(got));
        double e = x == 0.0f ? std::fabs(double(got)) : vmf_ref::rel_err(got, ref);
        (std::fabs(x) < 0.5f ? near : far).add(e, "x=%.9g", x);
    }
    VMF_REPORT("pdfsim_expm1: max rel err |x|<0.5: %.3g at %s; elsewhere: %.3g at %s", near.value, near.where.c_str(),
               far.value, far.where.c_str());
    {
        INFO("near zero, worst at " << near.where);
        CHECK(near.value < 2e-7);
    }
    {
        INFO("elsewhere, worst at " << far.where);
        CHECK(far.value < 1e-6);
    }
    CHECK(pdfsim_expm1(0.0f) == 0.0f);
    CHECK(pdfsim_expm1(-200.0f) == -1.0f);  // exp underflows: exactly -1
}

TEST_CASE("vmf: pdfsim_log1p matches std::log1p above -1 up to 1e30", "[vmf][math]")
{
    Worst near, far;
    std::vector<float> xs = inputs(-1.0, 1.0, 200000);
    // The floats just above -1 (1 + x exact there) and log-spaced large values up to 1e30.
    for (float v = -1.0f, i = 0; i < 200; ++i) xs.push_back(v = std::nextafter(v, 0.0f));
    for (int i = 0; i <= 3000; ++i) xs.push_back(float(std::pow(10.0, std::log10(0.5) + i * (30.0 - std::log10(0.5)) / 3000.0)));
    xs.push_back(0.00810277369f);  // exhaustive-scan maxima (see the file comment)
    xs.push_back(-0.410911262f);
    xs.push_back(0.500176132f);
    for (float x : xs)
    {
        if (!(x > -1.0f) || x > 1e30f) continue;
        double ref = std::log1p(double(x));
        float got = pdfsim_log1p(x);
        REQUIRE(std::isfinite(got));
        double e = x == 0.0f ? std::fabs(double(got)) : vmf_ref::rel_err(got, ref);
        (std::fabs(x) < 0.5f ? near : far).add(e, "x=%.9g", x);
    }
    VMF_REPORT("pdfsim_log1p: max rel err |x|<0.5: %.3g at %s; elsewhere: %.3g at %s", near.value, near.where.c_str(),
               far.value, far.where.c_str());
    {
        INFO("near zero, worst at " << near.where);
        CHECK(near.value < 2.5e-7);
    }
    {
        INFO("elsewhere, worst at " << far.where);
        CHECK(far.value < 1e-6);
    }
    // Contract: x <= -1 gives -PDFSIM_FLT_MAX (finite, never -Inf or NaN).
    CHECK(pdfsim_log1p(-1.0f) == -PDFSIM_FLT_MAX);
    CHECK(pdfsim_log1p(-2.0f) == -PDFSIM_FLT_MAX);
    CHECK(pdfsim_log1p(-std::numeric_limits<float>::infinity()) == -PDFSIM_FLT_MAX);
    CHECK(pdfsim_log1p(0.0f) == 0.0f);
}
