// tests/stability_math/stability_reference.hpp - double-precision references for the stability
// study of the method's math (docs/failure_modes.md).
//
// Nothing here calls the code under test. Everything is written from the textbook definitions
// and from the method as docs/math.md states it, in double:
//   V(w; mu, k) = C(k) exp(k mu.w),  C(k) = k / (4 pi sinh k)   (log C with log sinh in log space),
//   product integral C(ka) C(kb) / C(|ka mu_a + kb mu_b|), S = I_ab / sqrt(I_aa I_bb),
//   Banerjee fit k = r (3 - r^2) / (1 - r^2), smoothing k' = alpha k / (alpha + k), S^beta with the
//   e^-80 cut, the estimator's running mean, and sphere quadrature on Gauss-Legendre panels in
//   cos(theta) times the periodic trapezoid rule in phi (Legendre nodes found by Newton's method
//   here, no tables).
#ifndef PDFSIM_TESTS_STABILITY_REFERENCE_HPP
#define PDFSIM_TESTS_STABILITY_REFERENCE_HPP

#include "vmf_reference.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <vector>

namespace stabref {

constexpr double kPi = 3.141592653589793238462643383279502884;

// The method's constants as docs/math.md states them (s.1, s.5, s.8), not read from the code.
constexpr double kMaxSharpness = 1.0e6;  // PDFSIM_VMF_MAX_SHARPNESS
constexpr double kAlpha = 100.0;         // vmf_alpha default
constexpr double kBeta = 30.0;           // vmf_beta default
constexpr double kMinLogAcceptance = -80.0;

struct D3
{
    double x, y, z;
};
inline D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline double len(D3 a) { return std::sqrt(dot(a, a)); }
inline D3 unit(D3 a) { return a * (1.0 / len(a)); }
inline D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double angle(D3 a, D3 b) { return std::atan2(len(cross(a, b)), dot(a, b)); }
inline double deg(double rad) { return rad * 180.0 / kPi; }
inline double rad(double degrees) { return degrees * kPi / 180.0; }
// Direction at polar angle theta from +z and azimuth phi.
inline D3 polar(double theta, double phi)
{
    return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// ---------------------------------------------------------------- vMF closed forms
inline double log_sinh(double k) { return k > 1.0 ? k - std::log(2.0) + std::log1p(-std::exp(-2.0 * k)) : std::log(std::sinh(k)); }
// log C(k); C(0) = 1 / (4 pi).
inline double log_c(double k)
{
    if (k < 1e-12) return -std::log(4.0 * kPi);
    return std::log(k) - std::log(4.0 * kPi) - log_sinh(k);
}
inline double vmf_pdf(D3 axis, double k, D3 w) { return std::exp(log_c(k) + k * dot(axis, w)); }
// log of the product integral of two vMF densities.
inline double log_product(D3 ma, double ka, D3 mb, double kb) { return log_c(ka) + log_c(kb) - log_c(len(ma * ka + mb * kb)); }
// Normalized similarity S = I_ab / sqrt(I_aa I_bb) of two vMF lobes.
inline double similarity(D3 ma, double ka, D3 mb, double kb)
{
    double l = log_product(ma, ka, mb, kb) - 0.5 * (log_product(ma, ka, ma, ka) + log_product(mb, kb, mb, kb));
    return std::min(std::exp(l), 1.0);
}
// Mean cosine coth k - 1/k of a vMF (series below 1e-3, where the difference cancels).
inline double mean_cosine(double k)
{
    if (k < 1e-3) return k / 3.0 - k * k * k / 45.0;
    return 1.0 / std::tanh(k) - 1.0 / k;
}
// The k whose mean cosine is r (bisection).
inline double sharpness_for_mean_cosine(double r)
{
    double lo = 0.0, hi = 1e7;
    for (int i = 0; i < 200; ++i)
    {
        double mid = 0.5 * (lo + hi);
        (mean_cosine(mid) < r ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------- the method, in double
inline double banerjee(double r)
{
    r = std::clamp(r, 0.0, 1.0);
    double den = (1.0 - r) * (1.0 + r);
    double num = r * (3.0 - r * r);
    if (!(den * kMaxSharpness > num)) return kMaxSharpness;
    return num / den;
}
inline double smooth(double k, double alpha = kAlpha) { return alpha * k / (alpha + k); }
inline double acceptance(double s, double beta = kBeta)
{
    if (!(s > 0.0)) return 0.0;
    double x = beta * std::log(std::min(s, 1.0));
    return x > kMinLogAcceptance ? std::exp(x) : 0.0;
}
struct Lobe
{
    D3 axis;
    double k;
};
// The comparison lobe of an estimator mean: Banerjee fit, then smoothing (uniform for mean 0).
inline Lobe comparison_lobe(D3 mean, double alpha = kAlpha)
{
    double r = len(mean);
    if (!(r > 0.0)) return {{0.0, 0.0, 1.0}, 0.0};
    return {mean * (1.0 / r), smooth(banerjee(r), alpha)};
}
// S and S^beta of the lobes the method fits to two mean directions.
inline double method_similarity(D3 mean_a, D3 mean_b)
{
    Lobe a = comparison_lobe(mean_a), b = comparison_lobe(mean_b);
    return similarity(a.axis, a.k, b.axis, b.k);
}
inline double method_acceptance(D3 mean_a, D3 mean_b) { return acceptance(method_similarity(mean_a, mean_b)); }

// ---------------------------------------------------------------- quadrature on the sphere
// Gauss-Legendre nodes and weights: the rule tests/vmf already has (vmf_reference.hpp).
// Integral of f over the unit sphere: `panels` equal Gauss-Legendre panels (8 nodes) in
// mu = cos(theta) over [-1, 1] (an even count puts a panel edge at the equator), `n_phi`
// trapezoid points in phi. For functions of mu alone pass n_phi = 1.
inline double sphere_integral(const std::function<double(D3)>& f, int panels, int n_phi)
{
    static const vmf_ref::GaussLegendre gl = vmf_ref::gauss_legendre(8);
    double sum = 0.0;
    double h = 2.0 / panels;
    for (int p = 0; p < panels; ++p)
    {
        double a = -1.0 + p * h;
        for (size_t i = 0; i < gl.x.size(); ++i)
        {
            double mu = a + 0.5 * h * (gl.x[i] + 1.0);
            double wmu = 0.5 * h * gl.w[i];
            double st = std::sqrt(std::max(0.0, 1.0 - mu * mu));
            double row = 0.0;
            for (int j = 0; j < n_phi; ++j)
            {
                double phi = 2.0 * kPi * (j + 0.5) / n_phi;
                row += f({st * std::cos(phi), st * std::sin(phi), mu});
            }
            sum += wmu * row * (2.0 * kPi / n_phi);
        }
    }
    return sum;
}

// ---------------------------------------------------------------- sampling (own generator)
struct Rng
{
    std::mt19937_64 g;
    explicit Rng(uint64_t seed) : g(seed) {}
    double uniform() { return std::uniform_real_distribution<double>(0.0, 1.0)(g); }
};
// Some unit vector perpendicular to unit a.
inline D3 perpendicular(D3 a)
{
    D3 t = std::abs(a.x) < 0.6 ? D3{1.0, 0.0, 0.0} : D3{0.0, 1.0, 0.0};
    return unit(cross(a, t));
}
// A direction uniform in solid angle inside the cone of half-angle `half_angle` around unit `axis`
// (the pdf of a spherical light seen from a point, without the cosine: cos theta uniform).
inline D3 sample_cap(Rng& rng, D3 axis, double half_angle)
{
    double c = 1.0 - rng.uniform() * (1.0 - std::cos(half_angle));
    double s = std::sqrt(std::max(0.0, 1.0 - c * c));
    double phi = 2.0 * kPi * rng.uniform();
    D3 t = perpendicular(axis);
    D3 b = cross(axis, t);
    return unit(t * (s * std::cos(phi)) + b * (s * std::sin(phi)) + axis * c);
}

}  // namespace stabref

#endif  // PDFSIM_TESTS_STABILITY_REFERENCE_HPP
