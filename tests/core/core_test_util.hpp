// tests/core/core_test_util.hpp - helpers shared by the tests/core executables.
//
// Everything here is independent of the pdfsim headers: a seeded 64-bit generator, double
// precision vectors, a vMF sampler written from the inverse CDF of the cosine, the Banerjee
// fit and its inverse, and the chi-square tail. The tests compare the SDK against these.
#ifndef PDFSIM_TESTS_CORE_TEST_UTIL_HPP
#define PDFSIM_TESTS_CORE_TEST_UTIL_HPP

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <glm/glm.hpp>

namespace coretest {

constexpr double kPi = 3.14159265358979323846;

// SplitMix64 (Steele, Lea, Flood 2014): a fixed-seed source of test inputs, unrelated to the
// SDK's PCG hash, so the inputs do not share structure with the code under test.
struct Rng
{
    std::uint64_t s;
    explicit Rng(std::uint64_t seed) : s(seed) {}
    std::uint64_t next_u64()
    {
        std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    std::uint32_t next_u32() { return static_cast<std::uint32_t>(next_u64() >> 32); }
    // Uniform double in [0, 1) with 53 random bits.
    double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
};

struct D3
{
    double x, y, z;
};
inline D3 operator+(D3 a, D3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline D3 operator-(D3 a, D3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline D3 operator*(D3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
inline double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline D3 cross(D3 a, D3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double norm(D3 a) { return std::sqrt(dot(a, a)); }
inline D3 normalized(D3 a) { return a * (1.0 / norm(a)); }
inline D3 to_d3(glm::vec3 v) { return {v.x, v.y, v.z}; }
inline glm::vec3 to_f3(D3 v) { return glm::vec3(float(v.x), float(v.y), float(v.z)); }

// Angle between two (not necessarily unit) vectors, atan2(|a x b|, a.b): accurate near 0.
inline double angle_between(D3 a, D3 b) { return std::atan2(norm(cross(a, b)), dot(a, b)); }

// Uniform direction on the sphere (Archimedes: z uniform in [-1, 1]).
inline D3 uniform_sphere(Rng& rng)
{
    double z = 2.0 * rng.uniform() - 1.0;
    double phi = 2.0 * kPi * rng.uniform();
    double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return {s * std::cos(phi), s * std::sin(phi), z};
}

// Two unit vectors perpendicular to unit n (Gram-Schmidt against the least aligned axis).
inline void basis(D3 n, D3& t, D3& b)
{
    D3 h = std::fabs(n.x) < 0.6 ? D3{1, 0, 0} : (std::fabs(n.y) < 0.6 ? D3{0, 1, 0} : D3{0, 0, 1});
    t = normalized(h - n * dot(h, n));
    b = cross(n, t);
}

// n rotated by `angle` towards a random perpendicular direction.
inline D3 perturb(D3 n, double angle, Rng& rng)
{
    D3 t, b;
    basis(n, t, b);
    double phi = 2.0 * kPi * rng.uniform();
    D3 p = t * std::cos(phi) + b * std::sin(phi);
    return normalized(n * std::cos(angle) + p * std::sin(angle));
}

// vMF sample on S^2 around unit mu with sharpness k > 0. The cosine w = dot(mu, d) has the
// density k e^{k w} / (2 sinh k) on [-1, 1]; its CDF inverted is
// w = 1 + log(u + (1 - u) e^{-2k}) / k (Wood 1994, p = 3), written with log1p/expm1.
inline D3 sample_vmf(D3 mu, double k, Rng& rng)
{
    double u = rng.uniform();
    double w = 1.0 + std::log1p(-(1.0 - u) * (-std::expm1(-2.0 * k))) / k;
    w = std::min(1.0, std::max(-1.0, w));
    double s = std::sqrt(std::max(0.0, 1.0 - w * w));
    double phi = 2.0 * kPi * rng.uniform();
    D3 t, b;
    basis(mu, t, b);
    return normalized(mu * w + (t * std::cos(phi) + b * std::sin(phi)) * s);
}

// Mean resultant length of a vMF on S^2: A3(k) = coth k - 1/k (series for small k).
inline double vmf_mean_length(double k)
{
    if (k < 1e-3) return k / 3.0 - k * k * k / 45.0;
    return 1.0 / std::tanh(k) - 1.0 / k;
}

// Banerjee et al. 2005 fit k(r) = (3 r - r^3) / (1 - r^2) (docs/math.md s.2).
inline double banerjee_k(double r) { return r * (3.0 - r * r) / ((1.0 - r) * (1.0 + r)); }

// Inverse of banerjee_k by bisection in double (k(r) increases strictly on [0, 1)).
inline double banerjee_r(double k)
{
    double lo = 0.0, hi = 1.0;
    for (int i = 0; i < 64; ++i)
    {
        double mid = 0.5 * (lo + hi);
        if (banerjee_k(mid) < k) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

// A(k) = k / (1 - e^{-2k}), A(0) = 1/2 (docs/math.md s.1), double precision.
inline double vmf_a(double k)
{
    if (k < 1e-12) return 0.5 + 0.5 * k;
    return k / (-std::expm1(-2.0 * k));
}

// Normalized similarity of two vMF lobes in double (docs/math.md s.4):
// S = sqrt(A(2 k1) A(2 k2)) / A(kd) * exp(kd - k1 - k2), kd = |k1 mu1 + k2 mu2|, with the
// exponent written as -2 k1 k2 (1 - cos) / (kd + k1 + k2) (same value, no cancellation).
inline double similarity(D3 mu1, double k1, D3 mu2, double k2)
{
    D3 m1 = normalized(mu1), m2 = normalized(mu2);
    double kd = norm(m1 * k1 + m2 * k2);
    D3 d = m1 - m2;
    double one_minus_cos = 0.5 * dot(d, d);
    double sum = kd + k1 + k2;
    double expo = sum > 0.0 ? -2.0 * k1 * k2 * one_minus_cos / sum : 0.0;
    return std::sqrt(vmf_a(2.0 * k1) * vmf_a(2.0 * k2)) / vmf_a(kd) * std::exp(expo);
}

// Smoothing k' = alpha k / (alpha + k) (docs/math.md s.5).
inline double smooth_k(double k, double alpha) { return alpha > 0.0 ? alpha * k / (alpha + k) : k; }

// Regularized upper incomplete gamma Q(a, x) (Numerical Recipes: series for x < a + 1,
// Lentz continued fraction otherwise), double precision.
inline double gamma_q(double a, double x)
{
    if (x <= 0.0) return 1.0;
    double gln = std::lgamma(a);
    if (x < a + 1.0)
    {
        double ap = a, sum = 1.0 / a, del = sum;
        for (int n = 0; n < 10000; ++n)
        {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if (std::fabs(del) < std::fabs(sum) * 1e-16) break;
        }
        return 1.0 - sum * std::exp(-x + a * std::log(x) - gln);
    }
    double b = x + 1.0 - a, c = 1.0 / 1e-300, d = 1.0 / b, h = d;
    for (int i = 1; i < 10000; ++i)
    {
        double an = -i * (i - a);
        b += 2.0;
        d = an * d + b;
        if (std::fabs(d) < 1e-300) d = 1e-300;
        c = b + an / c;
        if (std::fabs(c) < 1e-300) c = 1e-300;
        d = 1.0 / d;
        double del = d * c;
        h *= del;
        if (std::fabs(del - 1.0) < 1e-16) break;
    }
    return std::exp(-x + a * std::log(x) - gln) * h;
}

// Chi-square critical value: the x with P(X > x) = p for `dof` degrees of freedom, by
// bisection on Q(dof / 2, x / 2).
inline double chi_square_critical(double dof, double p)
{
    double lo = 0.0, hi = dof + 100.0 * std::sqrt(2.0 * dof) + 100.0;
    for (int i = 0; i < 200; ++i)
    {
        double mid = 0.5 * (lo + hi);
        if (gamma_q(0.5 * dof, 0.5 * mid) > p) lo = mid;
        else hi = mid;
    }
    return 0.5 * (lo + hi);
}

// Wilson-Hilferty approximation of the same quantile (z = standard normal quantile of 1 - p),
// used only as a cross-check of chi_square_critical.
inline double chi_square_wilson_hilferty(double dof, double z)
{
    double c = 2.0 / (9.0 * dof);
    double t = 1.0 - c + z * std::sqrt(c);
    return dof * t * t * t;
}

inline std::uint32_t f32_bits(float f)
{
    std::uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}
inline float bits_f32(std::uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

}  // namespace coretest

#endif  // PDFSIM_TESTS_CORE_TEST_UTIL_HPP
