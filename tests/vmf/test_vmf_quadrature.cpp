// tests/vmf/test_vmf_quadrature.cpp - vmf.h against double-precision quadrature over the
// sphere: the density integrates to 1, and the product integral and similarity equal the
// integrals of V_a V_b that they claim to be.
//
// Quadrature: Gauss-Legendre panels in t = 1 - cos(theta) (linear in cos theta, so this is
// Gauss-Legendre in cos theta) about the axis where the integrand peaks, times the uniform
// (trapezoid, spectrally accurate for periodic integrands) rule in phi. Sharp integrands
// (exp(-kappa t)) get panels over [0, 60 / kappa] only (vmf_ref::t_nodes). A second, plain
// fixed-frame rule (64 x 64 about +z) checks broad lobes without any frame choice.
#include <catch2/catch.hpp>

#include "vmf_reference.hpp"
#include "vmf_worst.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iterator>
#include <vector>

using namespace pdfsim;
using vmf_ref::ld;
using vmf_ref::V3;
using vmf_ref::Worst;

namespace {

constexpr int kPhi = 16;  // azimuth nodes of the lobe-frame rule

struct D3
{
    double x, y, z;
};
inline double dot(D3 a, D3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline D3 to_d(V3 v) { return {double(v.x), double(v.y), double(v.z)}; }

// Integral over the sphere of f(w) (w a unit D3), with the t-panels for decay rate kappa
// about unit e3: sum over nodes of w_t * (2 pi / kPhi) * sum over phi of f.
template <class F>
double integrate_about(V3 e3l, double kappa, F f)
{
    V3 e1l = vmf_ref::perpendicular(e3l);
    D3 e1 = to_d(e1l), e2 = to_d(vmf_ref::cross(e3l, e1l)), e3 = to_d(e3l);
    vmf_ref::TNodes n = vmf_ref::t_nodes(kappa, 24);
    double cphi[kPhi], sphi[kPhi];
    for (int j = 0; j < kPhi; ++j)
    {
        double phi = 2.0 * vmf_ref::kPi * (j + 0.5) / kPhi;
        cphi[j] = std::cos(phi);
        sphi[j] = std::sin(phi);
    }
    double sum = 0.0;
    for (size_t i = 0; i < n.t.size(); ++i)
    {
        double t = n.t[i], st = std::sqrt(std::max(t * (2.0 - t), 0.0)), ct = 1.0 - t;
        double ring = 0.0;
        for (int j = 0; j < kPhi; ++j)
        {
            double a = st * cphi[j], b = st * sphi[j];
            ring += f(D3{e1.x * a + e2.x * b + e3.x * ct, e1.y * a + e2.y * b + e3.y * ct, e1.z * a + e2.z * b + e3.z * ct});
        }
        sum += n.w[i] * ring * (2.0 * vmf_ref::kPi / kPhi);
    }
    return sum;
}

// A lobe as the tests hand it to the code (float axis, float k), and its exact description.
struct Lobe
{
    glm::vec3 axis_f;  // as given to the code
    float k;
    V3 mu;       // unit(axis_f) in long double
    ld log_c;    // log C(k), vmf_ref::log_c
};
Lobe lobe(glm::vec3 axis, float k) { return {axis, k, vmf_ref::unit(vmf_ref::to_ld(axis)), vmf_ref::log_c(k)}; }

// log of the integral of V_a V_b by quadrature about the peak direction of the product
// (ka mu_a + kb mu_b, or mu_a when that is 0). The integrand is evaluated from the two
// densities separately, log V = log C(k) + k dot(mu, w), with the constant
// log C(ka) + log C(kb) + kd taken out (the frame and that constant only make the rule
// efficient; the value does not depend on them).
double log_product_quadrature(const Lobe& a, const Lobe& b)
{
    V3 s = a.mu * ld(a.k) + b.mu * ld(b.k);
    double kd = double(vmf_ref::len(s));
    V3 e3 = kd > 1e-12 ? vmf_ref::unit(s) : a.mu;
    D3 ma = to_d(a.mu), mb = to_d(b.mu);
    double ka = a.k, kb = b.k;
    double q = integrate_about(e3, kd, [&](D3 w) { return std::exp(ka * dot(ma, w) + kb * dot(mb, w) - kd); });
    return double(a.log_c + b.log_c) + kd + std::log(q);
}

}  // namespace

TEST_CASE("vmf: pdfsim_vmf_eval integrates to 1 over the sphere", "[vmf][quadrature]")
{
    // Reference: 1 (a normalized density). The code is evaluated at float directions built in
    // double on the quadrature nodes in the lobe's own frame; the rule itself is exact to
    // ~1e-14 for exp(-k t) on these panels. Bound 2e-6: float32 eval (a few ulp, ~3e-7) plus
    // the rounding of the float directions (relative error ~1e-7 in t, times k t <= 60).
    const float ks[] = {0.0f, 1e-6f, 1e-3f, 0.1f, 1.0f, 10.0f, 100.0f, 1e3f, 1e4f};
    const V3 axes[] = {{0, 0, 1}, vmf_ref::unit({0.3L, -0.5L, 0.81L}), {0, 0, -1}};
    Worst worst;
    for (const V3& ax : axes)
        for (float k : ks)
        {
            glm::vec3 axis = vmf_ref::to_f(ax);
            PdfsimVmf l = pdfsim_vmf_make(axis, k);
            double total = integrate_about(vmf_ref::unit(vmf_ref::to_ld(axis)), k,
                                           [&](D3 w) { return double(pdfsim_vmf_eval(l, glm::vec3(float(w.x), float(w.y), float(w.z)))); });
            worst.add(std::fabs(total - 1.0), "k=%g axis=(%g,%g,%g)", k, axis.x, axis.y, axis.z);
        }
    VMF_REPORT("normalization by quadrature: max |integral - 1| %.3g at %s", worst.value, worst.where.c_str());
    INFO("worst at " << worst.where);
    CHECK(worst.value < 2e-6);
}

TEST_CASE("vmf: pdfsim_vmf_eval integrates to 1 with a fixed-frame rule (broad lobes)", "[vmf][quadrature]")
{
    // Reference: 1. Same bound as above.
    const V3 tilted = vmf_ref::unit({0.3L, -0.5L, 0.81L});
    {
        // Gauss-Legendre in cos(theta) about +z, uniform phi: no knowledge of the lobe's axis.
        vmf_ref::GaussLegendre g = vmf_ref::gauss_legendre(64);
        Worst w2;
        for (float k : {0.0f, 0.5f, 3.0f, 10.0f})
        {
            PdfsimVmf l = pdfsim_vmf_make(vmf_ref::to_f(tilted), k);
            double total = 0.0;
            for (size_t i = 0; i < g.x.size(); ++i)
                for (int j = 0; j < 64; ++j)
                {
                    ld c = g.x[i], s = std::sqrt(1.0L - c * c), phi = 2.0L * vmf_ref::kPiL * (j + 0.5L) / 64;
                    V3 w = {s * std::cos(phi), s * std::sin(phi), c};
                    total += g.w[i] * (2.0 * vmf_ref::kPi / 64) * double(pdfsim_vmf_eval(l, vmf_ref::to_f(w)));
                }
            w2.add(std::fabs(total - 1.0), "k=%g", k);
        }
        VMF_REPORT("normalization, fixed frame: max |integral - 1| %.3g at %s", w2.value, w2.where.c_str());
        INFO("worst at " << w2.where);
        CHECK(w2.value < 2e-6);
    }
}

TEST_CASE("vmf: product integral and similarity equal the quadrature of V_a V_b", "[vmf][quadrature]")
{
    // Reference: log_product_quadrature (double quadrature of the densities). It is first
    // checked against the closed form C(ka) C(kb) / C(kd) in long double (1e-10 in log: the
    // rule's accuracy), then the float32 code against it with the sweep's bound
    // (1e-4 relative + 1e-36 absolute; see test_vmf_closed_forms.cpp for the argument).
    const float ks[] = {0.0f, 1e-3f, 0.1f, 1.0f, 3.0f, 10.0f, 30.0f, 100.0f, 1e3f};
    const double angles[] = {0.0, 1e-4, 1e-2, 0.1, 0.5, 1.0, 2.0, 3.0, vmf_ref::kPi};
    const V3 base = vmf_ref::unit({0.3L, -0.5L, 0.81L});
    Worst w_ref, w_int, w_sim;
    for (double th : angles)
    {
        glm::vec3 ma = vmf_ref::to_f(base), mb = vmf_ref::at_angle(base, th);
        double log_bb_of[std::size(ks)];
        for (size_t ib = 0; ib < std::size(ks); ++ib)
            log_bb_of[ib] = log_product_quadrature(lobe(mb, ks[ib]), lobe(mb, ks[ib]));
        for (float ka : ks)
        {
            Lobe a = lobe(ma, ka);
            double log_aa = log_product_quadrature(a, a);
            for (size_t ib = 0; ib < std::size(ks); ++ib)
            {
                float kb = ks[ib];
                Lobe b = lobe(mb, kb);
                double log_ab = log_product_quadrature(a, b);
                double log_bb = log_bb_of[ib];
                w_ref.add(std::fabs(log_ab - double(vmf_ref::log_product_integral(ma, ka, mb, kb))),
                          "ka=%g kb=%g theta=%g", ka, kb, th);

                PdfsimVmf la = pdfsim_vmf_make(ma, ka), lb = pdfsim_vmf_make(mb, kb);
                w_int.add(vmf_ref::err_ratio(pdfsim_vmf_product_integral(la, lb), std::exp(ld(log_ab)), 1e-4, 1e-36),
                          "ka=%g kb=%g theta=%g", ka, kb, th);
                ld s_quad = std::exp(ld(log_ab) - 0.5L * (ld(log_aa) + ld(log_bb)));
                w_sim.add(vmf_ref::err_ratio(pdfsim_vmf_similarity(la, lb), s_quad, 1e-4, 1e-36),
                          "ka=%g kb=%g theta=%g", ka, kb, th);
            }
        }
    }
    VMF_REPORT("quadrature vs closed form (long double): max |log diff| %.3g at %s", w_ref.value, w_ref.where.c_str());
    VMF_REPORT("product integral vs quadrature: worst err/allowance %.3g at %s", w_int.value, w_int.where.c_str());
    VMF_REPORT("similarity vs quadrature: worst err/allowance %.3g at %s", w_sim.value, w_sim.where.c_str());
    {
        INFO("reference worst at " << w_ref.where);
        CHECK(w_ref.value < 1e-10);
    }
    {
        INFO("product integral worst at " << w_int.where);
        CHECK(w_int.value <= 1.0);
    }
    {
        INFO("similarity worst at " << w_sim.where);
        CHECK(w_sim.value <= 1.0);
    }
}

TEST_CASE("vmf: product integral equals a fixed-frame quadrature (broad pairs)", "[vmf][quadrature]")
{
    // Reference: the integral of V_a V_b (densities from log C in long double) with the plain
    // 64 x 64 rule about +z (exact to ~1e-13 for k <= 10). Bound 1e-5 relative: the values are
    // O(0.01-1) with exponents of O(10), so the sweep's argument gives ~1e-6.
    const V3 base = vmf_ref::unit({0.3L, -0.5L, 0.81L});
    {
        // No frame choice at all: Gauss-Legendre in cos(theta) about +z, uniform phi.
        vmf_ref::GaussLegendre g = vmf_ref::gauss_legendre(64);
        Worst w2;
        for (double th : {0.0, 0.5, 2.0, vmf_ref::kPi})
            for (float ka : {0.0f, 1.0f, 10.0f})
                for (float kb : {0.5f, 3.0f, 10.0f})
                {
                    glm::vec3 ma = vmf_ref::to_f(base), mb = vmf_ref::at_angle(base, th);
                    Lobe a = lobe(ma, ka), b = lobe(mb, kb);
                    double total = 0.0;
                    for (size_t i = 0; i < g.x.size(); ++i)
                        for (int j = 0; j < 64; ++j)
                        {
                            ld c = g.x[i], s = std::sqrt(1.0L - c * c), phi = 2.0L * vmf_ref::kPiL * (j + 0.5L) / 64;
                            V3 w = {s * std::cos(phi), s * std::sin(phi), c};
                            ld lv = a.log_c + b.log_c + ld(ka) * vmf_ref::dot(a.mu, w) + ld(kb) * vmf_ref::dot(b.mu, w);
                            total += g.w[i] * (2.0 * vmf_ref::kPi / 64) * double(std::exp(lv));
                        }
                    float got = pdfsim_vmf_product_integral(pdfsim_vmf_make(ma, ka), pdfsim_vmf_make(mb, kb));
                    w2.add(vmf_ref::rel_err(got, total), "ka=%g kb=%g theta=%g", ka, kb, th);
                }
        VMF_REPORT("product integral vs fixed-frame quadrature: max rel err %.3g at %s", w2.value, w2.where.c_str());
        INFO("worst at " << w2.where);
        CHECK(w2.value < 1e-5);
    }
}
