// tests/vmf/vmf_reference.hpp - independent reference values for the vMF tests.
//
// Nothing here calls the code under test. The references are written from the textbook
// definitions, in double or long double:
//   V(w; mu, k) = C(k) exp(k dot(mu, w)),  C(k) = k / (4 pi sinh k),  C(0) = 1 / (4 pi),
// with log sinh k = k - log 2 + log1p(-exp(-2k)) for k > 1 (log-space, so k = 1e4 does not
// overflow), and log(sinh k) directly below. Product integrals are C(ka) C(kb) / C(kd)
// [Tsai and Shih 2006], built from these log C values; quadrature is Gauss-Legendre panels.
#ifndef PDFSIM_TESTS_VMF_REFERENCE_HPP
#define PDFSIM_TESTS_VMF_REFERENCE_HPP

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

namespace vmf_ref {

using ld = long double;

constexpr ld kPiL = 3.141592653589793238462643383279502884L;
constexpr double kPi = 3.141592653589793238462643383279502884;

// Prints measured maxima when PDFSIM_TEST_VERBOSE is set (values for docs/math.md).
inline bool verbose()
{
    static const bool v = std::getenv("PDFSIM_TEST_VERBOSE") != nullptr;
    return v;
}
#define VMF_REPORT(...)                      \
    do {                                     \
        if (vmf_ref::verbose())              \
        {                                    \
            std::printf("[vmf] " __VA_ARGS__); \
            std::printf("\n");               \
        }                                    \
    } while (0)

// ---------------------------------------------------------------- vectors in long double
struct V3
{
    ld x, y, z;
};
inline V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
inline V3 operator-(V3 a, V3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
inline V3 operator*(V3 a, ld s) { return {a.x * s, a.y * s, a.z * s}; }
inline ld dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline ld len(V3 a) { return std::sqrt(dot(a, a)); }
inline V3 unit(V3 a) { return a * (1.0L / len(a)); }
inline V3 to_ld(glm::vec3 v) { return {v.x, v.y, v.z}; }
inline glm::vec3 to_f(V3 v) { return glm::vec3(float(v.x), float(v.y), float(v.z)); }

// Some unit vector perpendicular to unit a (not the basis the code under test uses).
inline V3 perpendicular(V3 a)
{
    V3 h = std::fabs(a.x) < 0.6L ? V3{1, 0, 0} : V3{0, 1, 0};
    return unit(cross(a, h));
}

// Float unit vector at angle theta from unit `a`, rotated towards perpendicular(a): built in
// long double and rounded once to float. The tests compare against the angle the rounded
// float vectors really have (one_minus_cos_ref), not against theta.
inline glm::vec3 at_angle(V3 a, ld theta)
{
    V3 p = perpendicular(a);
    return to_f(a * std::cos(theta) + p * std::sin(theta));
}

// 1 - cos of the angle between two (not necessarily unit) float vectors, in long double:
// |a - b|^2 / 2 of the normalized vectors, which has no cancellation near 0.
inline ld one_minus_cos_ref(glm::vec3 a, glm::vec3 b)
{
    V3 d = unit(to_ld(a)) - unit(to_ld(b));
    return 0.5L * dot(d, d);
}

// ---------------------------------------------------------------- log C(k), A(k), I, S
// log sinh k without overflow: direct below 1, k - log 2 + log1p(-exp(-2k)) above.
inline ld log_sinh(ld k)
{
    if (k <= 1.0L) return std::log(std::sinh(k));
    return k - std::log(2.0L) + std::log1p(-std::exp(-2.0L * k));
}

// log C(k) = log k - log(4 pi) - log sinh k, C(0) = 1 / (4 pi). For k < 1e-6 the series of
// log(k / sinh k) = -k^2/6 + k^4/180 is used (log(sinh k) and log k would cancel).
inline ld log_c(ld k)
{
    if (k < 1e-6L) return -std::log(4.0L * kPiL) - k * k / 6.0L + k * k * k * k / 180.0L;
    return std::log(k) - std::log(4.0L * kPiL) - log_sinh(k);
}

// log of the product integral of two lobes with float axes (taken exactly as given, then
// normalized in long double): log C(ka) + log C(kb) - log C(kd), kd = |ka mu_a + kb mu_b|.
inline ld log_product_integral(glm::vec3 ma, ld ka, glm::vec3 mb, ld kb)
{
    V3 a = unit(to_ld(ma)), b = unit(to_ld(mb));
    // kd^2 = (ka + kb)^2 - ka kb |a - b|^2 (as |a - b|^2 = 2 (1 - cos)): exact near identical lobes.
    V3 d = a - b;
    ld kd2 = (ka + kb) * (ka + kb) - ka * kb * dot(d, d);
    ld kd = std::sqrt(std::max(kd2, 0.0L));
    return log_c(ka) + log_c(kb) - log_c(kd);
}

// log S = log I_ab - (log I_aa + log I_bb) / 2: the similarity from its definition.
inline ld log_similarity(glm::vec3 ma, ld ka, glm::vec3 mb, ld kb)
{
    return log_product_integral(ma, ka, mb, kb) -
           0.5L * (log_product_integral(ma, ka, ma, ka) + log_product_integral(mb, kb, mb, kb));
}

// log V(w) = log C(k) + k dot(mu, w) = log C(k) + k - k (1 - cos).
inline ld log_eval(glm::vec3 mu, ld k, glm::vec3 w)
{
    return (log_c(k) + k) - k * one_minus_cos_ref(mu, w);
}

// exp of a long-double log value (0 below the long-double range).
inline ld exp_ld(ld l) { return std::exp(l); }

// ---------------------------------------------------------------- error measures
// |got - ref| <= rel * |ref| + abs_floor, as the fraction of that allowance used (<= 1 passes).
inline double err_ratio(double got, ld ref, double rel, double abs_floor)
{
    ld allow = ld(rel) * std::fabs(ref) + ld(abs_floor);
    return double(std::fabs(ld(got) - ref) / allow);
}
inline double rel_err(double got, ld ref)
{
    if (ref == 0.0L) return got == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return double(std::fabs((ld(got) - ref) / ref));
}

// ---------------------------------------------------------------- quadrature
struct GaussLegendre
{
    std::vector<double> x, w;  // nodes and weights on [-1, 1]
};

// n-point (n >= 2) Gauss-Legendre rule by Newton's method on the Legendre recurrence.
inline GaussLegendre gauss_legendre(int n)
{
    GaussLegendre g;
    g.x.resize(size_t(n));
    g.w.resize(size_t(n));
    for (int i = 0; i < n; ++i)
    {
        double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
        double dp = 0.0;
        for (int it = 0; it < 100; ++it)
        {
            double p0 = 1.0, p1 = z;
            for (int j = 2; j <= n; ++j)
            {
                double p2 = ((2.0 * j - 1.0) * z * p1 - (j - 1.0) * p0) / j;
                p0 = p1;
                p1 = p2;
            }
            dp = n * (z * p1 - p0) / (z * z - 1.0);
            double dz = p1 / dp;
            z -= dz;
            if (std::fabs(dz) < 1e-16) break;
        }
        g.x[size_t(i)] = z;
        g.w[size_t(i)] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
    return g;
}

// Nodes t in [0, 2] (t = 1 - cos theta about some axis) with weights, for integrands that
// decay like exp(-kappa t): `panels` equal panels over [0, min(2, 60 / kappa)] (beyond,
// exp(-60) ~ 1e-26 of the peak is dropped), each with the 16-point rule.
struct TNodes
{
    std::vector<double> t, w;
};
inline TNodes t_nodes(double kappa, int panels = 40)
{
    static const GaussLegendre g = gauss_legendre(16);
    double tmax = kappa > 30.0 ? 60.0 / kappa : 2.0;
    TNodes n;
    double h = tmax / panels;
    for (int p = 0; p < panels; ++p)
        for (size_t i = 0; i < g.x.size(); ++i)
        {
            n.t.push_back(h * (p + 0.5 * (g.x[i] + 1.0)));
            n.w.push_back(0.5 * h * g.w[i]);
        }
    return n;
}

// Direction at t = 1 - cos theta and azimuth phi about unit axis e3 with basis (e1, e2).
inline V3 direction(V3 e1, V3 e2, V3 e3, ld t, ld phi)
{
    ld s = std::sqrt(std::max(t * (2.0L - t), 0.0L));
    return e1 * (s * std::cos(phi)) + e2 * (s * std::sin(phi)) + e3 * (1.0L - t);
}

}  // namespace vmf_ref

#endif  // PDFSIM_TESTS_VMF_REFERENCE_HPP
