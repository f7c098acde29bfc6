// tests/statistics/toy_model.hpp - the 1D toy light transport behind the unbiasedness tests.
//
// "Lights" are points x in [0, 1], carried in a reservoir as light_uv.x (light_id 0). A target
// function is linear on an interval and 0 outside it, so its support can be chosen per pixel,
// and the integrals the tests compare against are polynomials evaluated in closed form here,
// never by the code under test.
#ifndef PDFSIM_TESTS_STATISTICS_TOY_MODEL_HPP
#define PDFSIM_TESTS_STATISTICS_TOY_MODEL_HPP

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

#include "stats_util.hpp"

namespace toy {

// p^(x) = a + b x on [lo, hi], 0 elsewhere (a + b x > 0 on [lo, hi] by construction).
struct LinearTarget
{
    float lo = 0.0f, hi = 1.0f, a = 1.0f, b = 0.0f;
    float operator()(float x) const { return (x >= lo && x <= hi) ? a + b * x : 0.0f; }
};

// Source distributions on [0, 1] with closed-form inverse CDFs.
enum class Source
{
    uniform,  // p(x) = 1
    linear    // p(x) = 0.5 + x, CDF (x + x^2) / 2, inverse x = sqrt(0.25 + 2u) - 0.5
};
inline float source_sample(Source s, float u)
{
    if (s == Source::uniform) return u;
    return std::min(std::max(std::sqrt(0.25f + 2.0f * u) - 0.5f, 0.0f), 1.0f);
}
inline float source_pdf(Source s, float x) { return s == Source::uniform ? 1.0f : 0.5f + x; }

// Plain RIS [Talbot 2005] with the SDK's reservoir: m candidates from the source, weights
// p^(x) / p(x), each streamed with confidence 1, then finalize(M): W = sum / (M p^(y)). The
// reservoir leaves with M = m. Uniform numbers from the given Mersenne twister.
inline pdfsim::PdfsimReservoir ris(const LinearTarget& target, int m, Source s, std::mt19937& g)
{
    pdfsim::PdfsimReservoir r = pdfsim::pdfsim_reservoir_empty();
    for (int i = 0; i < m; ++i)
    {
        float x = source_sample(s, stats::uniform01(g));
        float t = target(x);
        pdfsim::pdfsim_reservoir_stream(r, 0u, glm::vec2(x, 0.0f), t, t / source_pdf(s, x), 1.0f, stats::uniform01(g));
    }
    pdfsim::pdfsim_reservoir_finalize(r, r.M);
    return r;
}

// The integrand of the stage tests: f_c(x) = p^_c(x) h(x) with the centre/current pixel's
// target p^_c(x) = 1 + x on its support [lo, hi] (default [0, 1]) and the known factor
// h(x) = 1 + 2 x^2, so f_c(x) = 1 + x + 2 x^2 + 2 x^3 on [lo, hi] and
// F(x) = x + x^2 / 2 + 2 x^3 / 3 + x^4 / 2.
inline LinearTarget centre_target(float lo = 0.0f, float hi = 1.0f) { return LinearTarget{lo, hi, 1.0f, 1.0f}; }
inline double centre_integrand(double x)
{
    return (x >= 0.0 && x <= 1.0) ? (1.0 + x) * (1.0 + 2.0 * x * x) : 0.0;
}
inline double centre_integral(double lo, double hi)
{
    auto F = [](double x) { return x + 0.5 * x * x + 2.0 / 3.0 * x * x * x + 0.5 * x * x * x * x; };
    lo = std::max(lo, 0.0);
    hi = std::min(hi, 1.0);
    return hi > lo ? F(hi) - F(lo) : 0.0;
}
// The estimate f_c(y) W of a reservoir whose target is p^_c (0 when it holds no sample). A
// sample outside supp p^_c never has W > 0 (its resampling weight contains p^_c(y) = 0), so
// (1 + x)(1 + 2x^2) is f_c wherever it is used.
inline double centre_estimate(const pdfsim::PdfsimReservoir& r)
{
    if (r.light_id == pdfsim::PDFSIM_INVALID_LIGHT || !(r.W > 0.0f)) return 0.0;
    return centre_integrand(static_cast<double>(r.light_uv.x)) * static_cast<double>(r.W);
}

// The surface every stage test's bridge reports: one flat diffuse surface, so the geometric
// tests always pass and only the targets differ between pixels.
inline pdfsim::PdfsimSurfaceInfo flat_surface_info()
{
    pdfsim::PdfsimSurfaceInfo info;
    info.normal = glm::vec3(0.0f, 0.0f, 1.0f);
    info.linear_depth = 1.0f;
    info.roughness = 0.5f;
    info.albedo_luminance = 0.5f;
    return info;
}

// One candidate of the uniform source on [0, 1] (light 0, x = u.x), density 1.
inline bool uniform_candidate(glm::vec3 u, std::uint32_t& light_id, glm::vec2& light_uv, float& source_pdf)
{
    light_id = 0u;
    light_uv = glm::vec2(u.x, 0.0f);
    source_pdf = 1.0f;
    return true;
}

}  // namespace toy


#endif  // PDFSIM_TESTS_STATISTICS_TOY_MODEL_HPP
