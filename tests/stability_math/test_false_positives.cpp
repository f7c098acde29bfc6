// tests/stability_math/test_false_positives.cpp - failure mode 1 of docs/failure_modes.md:
// two different target pdfs with the same mean direction get the same vMF lobe, so the PDF
// similarity accepts a neighbour whose pdf barely overlaps this pixel's.
//
// Each case builds two pdfs on the sphere, takes their exact mean directions (closed forms,
// checked by quadrature), hands them to the code as converged estimator states (count 21, the
// steady state at the defaults) and compares what the code accepts (S^beta of the fitted,
// smoothed lobes) with the true normalized product integral S_true = int p_a p_b /
// sqrt(int p_a^2 int p_b^2) of the pdfs, computed in double by closed forms (sums of vMF
// product integrals) and by Gauss-Legendre quadrature over the sphere. Print the table with
// PDFSIM_TEST_VERBOSE=1.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <functional>
#include <string>

#include "stability_code.hpp"
#include "stability_reference.hpp"

using namespace pdfsim;
using stabref::D3;

namespace {

// The lights: vMF-shaped densities of sharpness 500 (the mean cosine of a spherical light of
// about 5 degrees angular radius: 1 - 1/500 = 0.998 = (1 + cos 5.1 deg) / 2).
constexpr double kLight = 500.0;

// A mixture of equal-weight vMF lobes of one sharpness, and what it needs in closed form.
struct Mixture
{
    std::vector<D3> axes;
    double k;
    D3 mean() const
    {
        D3 m{0, 0, 0};
        for (D3 a : axes) m = m + a * (stabref::mean_cosine(k) / axes.size());
        return m;
    }
    double pdf(D3 w) const
    {
        double lc = stabref::log_c(k), s = 0.0;
        for (D3 a : axes) s += std::exp(lc + k * stabref::dot(a, w));
        return s / axes.size();
    }
};
// int p q for two mixtures, closed form: sum of vMF product integrals.
double cross_integral(const Mixture& p, const Mixture& q)
{
    double s = 0.0;
    for (D3 a : p.axes)
        for (D3 b : q.axes) s += std::exp(stabref::log_product(a, p.k, b, q.k));
    return s / (p.axes.size() * q.axes.size());
}

struct Row
{
    std::string name;
    D3 mean_a, mean_b;            // exact mean directions of the two pdfs
    double s_true_closed;         // true normalized product integral, closed form
    double s_true_quad;           // the same by quadrature
};

// What the code accepts for two converged pixels on the same plane with these means, and the
// checks shared by every case.
void check_row(const Row& r)
{
    using namespace stabcode;
    PdfsimParams sim = params(PDFSIM_HEURISTIC_SIMILARITY);
    PdfsimParams hyb = params(PDFSIM_HEURISTIC_HYBRID);
    PdfsimSurfaceInfo flat = surface(glm::vec3(0, 0, 1), 5.0f);
    PdfsimSurfaceInfo tilted = surface(glm::vec3(1, 0, 0), 5.0f);  // geometric test fails (90 deg)
    PdfsimNeighborInfo a = neighbor(flat, state(to_f(r.mean_a), 21.0f), 20.0f);
    PdfsimNeighborInfo b = neighbor(flat, state(to_f(r.mean_b), 21.0f), 20.0f);
    PdfsimNeighborInfo b_tilted = neighbor(tilted, state(to_f(r.mean_b), 21.0f), 20.0f);
    float s_code = pdfsim_lobe_similarity(pdfsim_lobe_state_to_vmf(a.lobe), pdfsim_lobe_state_to_vmf(b.lobe), sim);
    float acc_sim = pdfsim_acceptance(a, b, sim);
    float acc_hyb = pdfsim_acceptance(a, b, hyb);
    float acc_hyb_tilted = pdfsim_acceptance(a, b_tilted, hyb);
    double s_lobes = stabref::method_similarity(r.mean_a, r.mean_b);
    double acc_ref = stabref::acceptance(s_lobes);
    stabref::Lobe la = stabref::comparison_lobe(r.mean_a), lb = stabref::comparison_lobe(r.mean_b);
    STAB_PRINT("| %s | %.4f / %.4f | %.3f / %.3f | %.6f | %.6f | %.6f | %.3e | %.3e | %.3e |\n", r.name.c_str(),
               stabref::len(r.mean_a), stabref::len(r.mean_b), la.k, lb.k, s_code, double(acc_sim), acc_ref,
               r.s_true_closed, r.s_true_quad, std::pow(r.s_true_closed, stabref::kBeta));
    INFO(r.name << ": lobe S " << s_code << " (double " << s_lobes << "), S^30 " << acc_sim << ", true S "
                << r.s_true_closed << " (quadrature " << r.s_true_quad << ")");
    // The closed form and the quadrature agree (the reference is right).
    CHECK(std::abs(r.s_true_quad - r.s_true_closed) <= 1e-6 * std::max(r.s_true_closed, 1e-30) + 1e-12);
    // The code computes what the method says (double recomputation of fit, smoothing, S, S^30).
    CHECK(std::abs(double(acc_sim) - acc_ref) <= 1e-4);
    // The failure: the lobes accept, the pdfs barely overlap.
    CHECK(acc_sim >= 0.99f);
    CHECK(r.s_true_closed <= 0.3);
    CHECK(std::pow(r.s_true_closed, stabref::kBeta) <= 1e-15);
    // The hybrid does not help at convergence: c = 1, so it is the similarity exactly, even where
    // the geometric test rejects.
    CHECK(bits(acc_hyb) == bits(acc_sim));
    CHECK(pdfsim_accept_geometric(a.surface, b_tilted.surface, hyb.normal_threshold, hyb.depth_threshold) == 0.0f);
    CHECK(bits(acc_hyb_tilted) == bits(acc_sim));
}

void print_header()
{
    static bool printed = false;  // Catch re-enters the test case once per SECTION
    if (printed) return;
    printed = true;
    STAB_PRINT("| case | mean length a / b | lobe k' a / b | lobe S (code) | S^30 (code) | S^30 (double) | true S "
               "(closed form) | true S (quadrature) | true S^30 |\n|---|---|---|---|---|---|---|---|---|\n");
}

}  // namespace

TEST_CASE("false positives: multimodal and ring pdfs get the lobe of a different pdf", "[stability][false_positive]")
{
    print_header();
    const D3 z{0, 0, 1};

    SECTION("(a1) two opposite lights against the uniform sphere: both means are 0")
    {
        Mixture two{{{0, 0, 1}, {0, 0, -1}}, kLight};
        double p1p1 = cross_integral(two, two);
        double uni = 1.0 / (4.0 * stabref::kPi);  // int p_u^2 = int p_1 p_u = 1 / (4 pi)
        double closed = uni / std::sqrt(p1p1 * uni);
        // Quadrature: both lobes on the poles, so the integrands depend on mu only.
        auto f11 = [&](D3 w) { double v = two.pdf(w); return v * v; };
        auto f1u = [&](D3 w) { return two.pdf(w) * uni; };
        double q11 = stabref::sphere_integral(f11, 4000, 1);
        double q1u = stabref::sphere_integral(f1u, 4000, 1);
        double quad = q1u / std::sqrt(q11 * uni);
        check_row({"a1: 2 opposite lights vs uniform sphere", two.mean(), D3{0, 0, 0}, closed, quad});
        // The code's lobes are both exactly uniform.
        CHECK(pdfsim_lobe_state_to_vmf(stabcode::state(stabcode::to_f(two.mean()), 21.0f)).sharpness == 0.0f);
    }

    SECTION("(a2) two lights 120 degrees apart against a uniform hemisphere (sky)")
    {
        Mixture two{{stabref::polar(stabref::rad(60), 0.0), stabref::polar(stabref::rad(60), stabref::kPi)}, kLight};
        double sky = 1.0 / (2.0 * stabref::kPi);
        auto sky_pdf = [&](D3 w) { return w.z > 0.0 ? sky : 0.0; };
        // int p_1 p_sky = sky * (mass of p_1 above the horizon); the mass below is e^-250 small.
        double closed = sky / std::sqrt(cross_integral(two, two) * sky);
        auto f11 = [&](D3 w) { double v = two.pdf(w); return v * v; };
        auto f1s = [&](D3 w) { return two.pdf(w) * sky_pdf(w); };
        double q11 = stabref::sphere_integral(f11, 400, 2048);
        double q1s = stabref::sphere_integral(f1s, 400, 2048);
        double qss = stabref::sphere_integral([&](D3 w) { double v = sky_pdf(w); return v * v; }, 400, 8);
        double quad = q1s / std::sqrt(q11 * qss);
        // The uniform hemisphere's mean is z / 2 (int cos over the hemisphere / 2 pi).
        check_row({"a2: 2 lights at +-60 deg vs uniform hemisphere", two.mean(), z * 0.5, closed, quad});
    }

    SECTION("(a3) two pairs of lights, rotated 90 degrees about the normal: disjoint pdfs")
    {
        double t = stabref::rad(60);
        Mixture xz{{stabref::polar(t, 0.0), stabref::polar(t, stabref::kPi)}, kLight};
        Mixture yz{{stabref::polar(t, 0.5 * stabref::kPi), stabref::polar(t, 1.5 * stabref::kPi)}, kLight};
        double closed = cross_integral(xz, yz) / std::sqrt(cross_integral(xz, xz) * cross_integral(yz, yz));
        auto f = [&](D3 w) { return xz.pdf(w) * yz.pdf(w); };
        auto fa = [&](D3 w) { double v = xz.pdf(w); return v * v; };
        auto fb = [&](D3 w) { double v = yz.pdf(w); return v * v; };
        double quad = stabref::sphere_integral(f, 400, 2048) /
                      std::sqrt(stabref::sphere_integral(fa, 400, 2048) * stabref::sphere_integral(fb, 400, 2048));
        check_row({"a3: lights at +-60 deg in xz vs in yz", xz.mean(), yz.mean(), closed, quad});
        CHECK(closed < 1e-50);
    }

    SECTION("(b) one lobe against a ring with the same mean vector")
    {
        // Ring: density g(mu) ~ exp(-(mu - cos 30 deg)^2 / (2 0.01^2)) in mu = cos(theta), uniform
        // in phi (a thin ring 30 degrees from z, about 1.1 degrees wide). Axisymmetric, so the
        // quadrature is in mu only (n_phi = 1); the lobe's sharpness is solved so that its mean
        // cosine equals the ring's mean.
        const double mu_r = std::cos(stabref::rad(30)), sigma = 0.01;
        auto ring_raw = [&](D3 w) { double d = (w.z - mu_r) / sigma; return std::exp(-0.5 * d * d); };
        double norm = stabref::sphere_integral(ring_raw, 4000, 1);
        auto ring = [&](D3 w) { return ring_raw(w) / norm; };
        double ring_mean = stabref::sphere_integral([&](D3 w) { return w.z * ring(w); }, 4000, 1);
        double k1 = stabref::sharpness_for_mean_cosine(ring_mean);
        auto lobe = [&](D3 w) { return stabref::vmf_pdf(z, k1, w); };
        double lobe_mean = stabref::mean_cosine(k1);
        double q_lr = stabref::sphere_integral([&](D3 w) { return lobe(w) * ring(w); }, 4000, 1);
        double q_rr = stabref::sphere_integral([&](D3 w) { double v = ring(w); return v * v; }, 4000, 1);
        double q_ll = stabref::sphere_integral([&](D3 w) { double v = lobe(w); return v * v; }, 4000, 1);
        double closed_ll = std::exp(stabref::log_product(z, k1, z, k1));
        CHECK(std::abs(q_ll - closed_ll) <= 1e-9 * closed_ll);  // the quadrature is exact for the lobe
        // A semi-closed form: int lobe ring = E_ring[V(w)] (the ring's integrals are quadrature).
        double closed = q_lr / std::sqrt(closed_ll * q_rr);
        double quad = q_lr / std::sqrt(q_ll * q_rr);
        STAB_PRINT("(b: ring mean cosine %.6f, lobe sharpness %.4f)\n", ring_mean, k1);
        CHECK(std::abs(ring_mean - lobe_mean) < 1e-12);
        check_row({"b: vMF lobe vs ring, same mean", z * lobe_mean, z * ring_mean, closed, quad});
    }
}

TEST_CASE("false positives: control, two single lights 10 degrees apart are told apart", "[stability][false_positive]")
{
    // Where each pdf is one lobe, the lobes' S follows the pdfs' S: both reject.
    Mixture a{{{0, 0, 1}}, kLight};
    Mixture b{{stabref::polar(stabref::rad(10), 0.0)}, kLight};
    double s_true = cross_integral(a, b) / std::sqrt(cross_integral(a, a) * cross_integral(b, b));
    PdfsimParams sim = stabcode::params(PDFSIM_HEURISTIC_SIMILARITY);
    PdfsimSurfaceInfo flat = stabcode::surface(glm::vec3(0, 0, 1), 5.0f);
    float acc = pdfsim_acceptance(stabcode::neighbor(flat, stabcode::state(stabcode::to_f(a.mean()), 21.0f), 20.0f),
                                  stabcode::neighbor(flat, stabcode::state(stabcode::to_f(b.mean()), 21.0f), 20.0f), sim);
    double ref = stabref::method_acceptance(a.mean(), b.mean());
    STAB_PRINT("| control: 1 light vs 1 light 10 deg away | | | | %.3e | %.3e | %.3e | | %.3e |\n", double(acc), ref,
               s_true, std::pow(s_true, stabref::kBeta));
    CHECK(std::abs(double(acc) - ref) <= 2e-3 * ref);  // relative: beta = 30 times float rounding of log S
    CHECK(acc < 1e-3f);
    CHECK(std::pow(s_true, stabref::kBeta) < 1e-3);
}
