// tests/core/test_heuristics.cpp - heuristics.h: geometric, material and Lin gating, the PDF
// similarity (soft and hard), the hybrid blend and the pdfsim_acceptance dispatcher.
//
// Expected values: the formulas of docs/math.md s.2, s.4, s.5 and s.8 recomputed in double
// (coretest::similarity, the Banerjee fit, smoothing k' = alpha k / (alpha + k), S^beta),
// boundary inputs whose float arithmetic is exact (argued at each test), and the talk's case.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "core_test_util.hpp"

using namespace pdfsim;
using coretest::D3;

namespace {

const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();

PdfsimSurfaceInfo surface(glm::vec3 n, float depth, float roughness = 0.5f, float albedo = 0.5f)
{
    PdfsimSurfaceInfo s;
    s.normal = n;
    s.linear_depth = depth;
    s.roughness = roughness;
    s.albedo_luminance = albedo;
    return s;
}

PdfsimNeighborInfo neighbor(PdfsimSurfaceInfo s, PdfsimLobeState lobe, float m = 20.0f, float connection = 5.0f)
{
    PdfsimNeighborInfo n;
    n.surface = s;
    n.lobe = lobe;
    n.reservoir_m = m;
    n.connection_length = connection;
    return n;
}

// A lobe estimated the way the pipeline does it: `frames` temporal updates, each with one
// sample drawn from a vMF of sharpness `k` around one of the listed lights (cycling), visible
// or not.
struct LightSample
{
    D3 dir;
    bool visible;
};
PdfsimLobeState estimate(const std::vector<LightSample>& lights, double k, int frames, coretest::Rng& rng)
{
    PdfsimLobeState s = pdfsim_lobe_state_reset();
    for (int f = 0; f < frames; ++f)
    {
        const LightSample& l = lights[std::size_t(f) % lights.size()];
        glm::vec3 d = coretest::to_f3(coretest::sample_vmf(coretest::normalized(l.dir), k, rng));
        pdfsim_lobe_state_update(s, d, l.visible ? 1.0f : 0.0f, 30.0f);
    }
    return s;
}

// The similarity acceptance in double (docs/math.md s.2, s.4, s.5): fit k = (3r - r^3)/(1 - r^2) from
// the state's mean, smooth with alpha, S = normalized product integral, weight S^beta.
double ref_similarity(const PdfsimLobeState& a, const PdfsimLobeState& b, double alpha)
{
    D3 ma = coretest::to_d3(a.mean), mb = coretest::to_d3(b.mean);
    double ra = coretest::norm(ma), rb = coretest::norm(mb);
    double ka = ra > 0 ? coretest::banerjee_k(ra) : 0.0, kb = rb > 0 ? coretest::banerjee_k(rb) : 0.0;
    D3 ua = ra > 0 ? ma * (1.0 / ra) : D3{0, 0, 1}, ub = rb > 0 ? mb * (1.0 / rb) : D3{0, 0, 1};
    return coretest::similarity(ua, coretest::smooth_k(ka, alpha), ub, coretest::smooth_k(kb, alpha));
}

// Float evaluation of S^beta in the SDK has a relative error of about 1e-6 per unit of
// beta |log S| (one exp/log chain); this is the tolerance used against the double value.
bool close_acceptance(double got, double want)
{
    double tol = 2e-6 + 2e-5 * want * std::max(1.0, std::fabs(std::log(std::max(want, 1e-300))));
    return std::fabs(got - want) <= tol;
}

double acceptance_of(const PdfsimLobeState& a, const PdfsimLobeState& b, const PdfsimParams& p)
{
    return std::pow(ref_similarity(a, b, p.vmf_alpha), double(p.vmf_beta));
}

}  // namespace

TEST_CASE("core.heuristics: the talk's case and related configurations (table)", "[core][heuristics]")
{
    // Same geometry (normal +z, depth 5). Light A up and to the right, light B up and to the
    // left, both small (sample directions from a vMF of sharpness 2000 around each light).
    // Pixel rows build both pixels' lobes through 30 frames of the estimator (occluded samples
    // have weight 0). Expected geometric results from the thresholds (0.5, 10 %); expected
    // similarity from the double computation, with the bounds the method is about.
    const D3 A = coretest::normalized(D3{0.5, 0.0, 1.0});
    const D3 B = coretest::normalized(D3{-0.6, 0.3, 1.0});
    coretest::Rng axis_rng(5);
    const D3 A3 = coretest::perturb(A, 3.0 * coretest::kPi / 180.0, axis_rng);
    const PdfsimParams p = pdfsim_params_default();
    const PdfsimSurfaceInfo flat = surface({0, 0, 1}, 5.0f);
    const PdfsimSurfaceInfo wall = surface({1, 0, 0}, 5.0f);
    struct Row
    {
        const char* name;
        std::vector<LightSample> a, b;
        PdfsimSurfaceInfo sb;
        float geo;            // expected geometric result
        double sim_lo, sim_hi;  // bounds on the similarity acceptance
    };
    const std::vector<Row> rows = {
        {"talk: lit by A vs shadowed from A and lit by B", {{A, true}}, {{A, false}, {B, true}}, flat, 1.0f, 0.0, 0.01},
        {"lit by A and B vs lit by B only", {{A, true}, {B, true}}, {{A, false}, {B, true}}, flat, 1.0f, 0.0, 0.01},
        {"both lit by A (independent samples)", {{A, true}}, {{A, true}}, flat, 1.0f, 0.9, 1.0},
        {"lit by A vs by a light 3 degrees away", {{A, true}}, {{A3, true}}, flat, 1.0f, 0.0, 0.5},
        {"no visible sample (uniform lobe) vs lit by A", {{A, false}}, {{A, true}}, flat, 1.0f, 0.0, 0.01},
        {"both shadowed (uniform lobes)", {{A, false}}, {{B, false}}, flat, 1.0f, 1.0, 1.0},
        {"other surface orientation, same light", {{A, true}}, {{A, true}}, wall, 0.0f, 0.9, 1.0},
    };
    coretest::Rng rng(0x7a11u);
    for (const Row& r : rows)
    {
        INFO(r.name);
        PdfsimLobeState la = estimate(r.a, 2000.0, 30, rng), lb = estimate(r.b, 2000.0, 30, rng);
        PdfsimNeighborInfo na = neighbor(flat, la), nb = neighbor(r.sb, lb);
        PdfsimParams q = p;
        q.heuristic = PDFSIM_HEURISTIC_GEOMETRIC;
        CHECK(pdfsim_acceptance(na, nb, q) == r.geo);
        q.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
        double got = pdfsim_acceptance(na, nb, q);
        double want = acceptance_of(la, lb, q);
        INFO("similarity acceptance " << got << ", double reference " << want);
        CHECK(close_acceptance(got, want));
        CHECK(got >= r.sim_lo - 1e-6);
        CHECK(got <= r.sim_hi + 1e-6);
        // The hybrid with 30-frame histories (c = clamp(29 / 20) = 1) is the similarity.
        q.heuristic = PDFSIM_HEURISTIC_HYBRID;
        CHECK(std::fabs(pdfsim_acceptance(na, nb, q) - got) <= 1.2e-7);
        // Symmetric in the two pixels (all inputs swapped).
        q.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
        CHECK(std::fabs(pdfsim_acceptance(nb, na, q) - got) <= 1e-6);
        std::printf("[core.heuristics] %-48s geometric %.0f, similarity acceptance %.3g (S = %.4f)\n", r.name,
                    double(r.geo), got, ref_similarity(la, lb, p.vmf_alpha));
    }
}

TEST_CASE("core.heuristics: identical pixels are accepted by every heuristic", "[core][heuristics]")
{
    // Expected: weight 1 within 1e-6 (S = 1 exactly for identical lobes, docs/math.md s.4;
    // identical geometry and material pass every threshold; rough surfaces and a long
    // connection pass the Lin gating).
    coretest::Rng rng(0x1de7u);
    const PdfsimParams base = pdfsim_params_default();
    double worst = 0.0;
    std::string worst_case;
    int failures = 0;
    for (int i = 0; i < 2000; ++i)
    {
        glm::vec3 n = coretest::to_f3(coretest::uniform_sphere(rng));
        PdfsimSurfaceInfo s = surface(n, float(rng.log_uniform(0.01, 1e4)), float(rng.uniform(0.21, 1.0)),
                                      float(rng.uniform()));
        PdfsimLobeState lobe;
        D3 axis = coretest::uniform_sphere(rng);
        lobe.mean = coretest::to_f3(axis * coretest::banerjee_r(rng.log_uniform(1e-2, 1e4)));
        if (i % 10 == 0) lobe.mean = glm::vec3(0.0f);
        lobe.weight = float(rng.log_uniform(1e-3, 1e3));
        lobe.count = float(1 + int(rng.next_u32() % 31u));
        PdfsimNeighborInfo a = neighbor(s, lobe, float(1 + int(rng.next_u32() % 100u)), float(rng.uniform(0.11, 100.0)));
        for (std::uint32_t h = PDFSIM_HEURISTIC_NONE; h <= PDFSIM_HEURISTIC_HYBRID; ++h)
            for (std::uint32_t acc = 0; acc < 2; ++acc)
                for (std::uint32_t approx = 0; approx < 2; ++approx)
                    for (std::uint32_t hc = 0; hc < 2; ++hc)
                    {
                        PdfsimParams p = base;
                        p.heuristic = h;
                        p.acceptance = acc;
                        p.large_sharpness_approx = approx;
                        p.hybrid_count = hc;
                        double dev = std::fabs(1.0 - double(pdfsim_acceptance(a, a, p)));
                        failures += dev > 1e-6;
                        if (dev > worst)
                        {
                            worst = dev;
                            worst_case = "heuristic " + std::to_string(h) + ", acceptance " + std::to_string(acc) +
                                         ", approx " + std::to_string(approx) + ", count mode " + std::to_string(hc) +
                                         ", lobe sharpness " +
                                         std::to_string(pdfsim_lobe_state_to_vmf(lobe).sharpness) + ", lobe count " +
                                         std::to_string(lobe.count);
                        }
                    }
    }
    std::printf("[core.heuristics] identical pixels: worst |1 - weight| = %.3g (%s), %d of %d above 1e-6\n", worst,
                worst_case.c_str(), failures, 2000 * 6 * 8);
    INFO("worst case: " << worst_case);
    CHECK(worst <= 1e-6);
    // The smallest cases of the same property: two uniform lobes (S = 1 by definition,
    // docs/math.md s.4), and a lobe against itself.
    const PdfsimParams p = pdfsim_params_default();
    CHECK(double(pdfsim_vmf_similarity(pdfsim_vmf_uniform(), pdfsim_vmf_uniform())) == 1.0);
    CHECK(double(pdfsim_accept_similarity(pdfsim_vmf_uniform(), pdfsim_vmf_uniform(), p)) >= 1.0 - 1e-6);
    for (float k : {0.01f, 1.0f, 96.5f, 2729.39f, 1e4f})
    {
        const PdfsimVmf v = pdfsim_vmf_make(glm::vec3(0.36f, 0.48f, 0.8f), k);
        INFO("k = " << k);
        CHECK(double(pdfsim_accept_similarity(v, v, p)) >= 1.0 - 1e-6);
    }
}

TEST_CASE("core.heuristics: hybrid blend by accumulated count", "[core][heuristics]")
{
    // c = clamp((min(n_a, n_b) - 1) / N0, 0, 1), here with the talk's N0 = 20 (the default is 4, docs/math.md s.8):
    // n = 1 -> c = 0 (previous heuristic only), n >= 21 -> c = 1 (similarity only), n = 11 -> 1/2.
    CHECK(pdfsim_hybrid_factor(1.0f, 1.0f, 20.0f) == 0.0f);
    CHECK(pdfsim_hybrid_factor(1.0f, 30.0f, 20.0f) == 0.0f);
    CHECK(pdfsim_hybrid_factor(0.0f, 0.0f, 20.0f) == 0.0f);
    CHECK(pdfsim_hybrid_factor(21.0f, 21.0f, 20.0f) == 1.0f);
    CHECK(pdfsim_hybrid_factor(31.75f, 25.0f, 20.0f) == 1.0f);
    CHECK(pdfsim_hybrid_factor(11.0f, 30.0f, 20.0f) == 0.5f);
    CHECK(pdfsim_hybrid_factor(6.0f, 6.0f, 20.0f) == 0.25f);
    CHECK(pdfsim_hybrid_factor(kNaN, 30.0f, 20.0f) == 0.0f);
    CHECK(pdfsim_hybrid_factor(5.0f, 5.0f, 0.0f) == 1.0f);   // N0 <= 0: 1 once both counts exceed 1
    CHECK(pdfsim_hybrid_factor(1.0f, 5.0f, kNaN) == 0.0f);
    CHECK(pdfsim_accept_hybrid(1.0f, 0.2f, 0.0f) == 1.0f);
    CHECK(pdfsim_accept_hybrid(1.0f, 0.2f, 1.0f) == Approx(0.2).margin(1.2e-7));
    CHECK(pdfsim_accept_hybrid(1.0f, 0.2f, 0.5f) == Approx(0.6).epsilon(1e-6));
    CHECK(pdfsim_accept_hybrid(kNaN, 2.0f, kNaN) == 0.0f);  // inputs clamped: NaN -> 0

    // Through the dispatcher: the talk's pair (geometric 1, similarity ~0).
    coretest::Rng rng(0x4b1du);
    const D3 A = coretest::normalized(D3{0.5, 0.0, 1.0}), B = coretest::normalized(D3{-0.6, 0.3, 1.0});
    PdfsimLobeState la = estimate({{A, true}}, 2000.0, 30, rng), lb = estimate({{A, false}, {B, true}}, 2000.0, 30, rng);
    const PdfsimSurfaceInfo flat = surface({0, 0, 1}, 5.0f);
    PdfsimParams p = pdfsim_params_default();
    p.hybrid_count_scale = 20.0f;  // the talk's N0 (the default is 4): counts 1, 11, 21 give c = 0, 1/2, 1
    p.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
    const double sim = pdfsim_acceptance(neighbor(flat, la), neighbor(flat, lb), p);
    REQUIRE(sim < 0.01);
    p.heuristic = PDFSIM_HEURISTIC_HYBRID;
    auto hybrid = [&](float ca, float cb, float ma, float mb) {
        PdfsimLobeState a = la, b = lb;
        a.count = ca;
        b.count = cb;
        return double(pdfsim_acceptance(neighbor(flat, a, ma), neighbor(flat, b, mb), p));
    };
    SECTION("lobe counts (default PDFSIM_HYBRID_COUNT_LOBE)")
    {
        REQUIRE(p.hybrid_count == PDFSIM_HYBRID_COUNT_LOBE);
        CHECK(hybrid(1.0f, 1.0f, 100.0f, 100.0f) == 1.0);   // fresh pixels: geometric
        CHECK(hybrid(30.0f, 1.0f, 100.0f, 100.0f) == 1.0);  // the min count decides
        CHECK(std::fabs(hybrid(21.0f, 21.0f, 1.0f, 1.0f) - sim) <= 1.2e-7);
        CHECK(std::fabs(hybrid(31.0f, 25.0f, 1.0f, 1.0f) - sim) <= 1.2e-7);
        CHECK(hybrid(11.0f, 11.0f, 1.0f, 1.0f) == Approx(0.5 * (1.0 + sim)).epsilon(1e-6));
    }
    SECTION("reservoir M (PDFSIM_HYBRID_COUNT_RESERVOIR)")
    {
        p.hybrid_count = PDFSIM_HYBRID_COUNT_RESERVOIR;
        CHECK(hybrid(30.0f, 30.0f, 1.0f, 1.0f) == 1.0);  // M = 1: geometric, whatever the lobe count
        CHECK(std::fabs(hybrid(1.0f, 1.0f, 21.0f, 40.0f) - sim) <= 1.2e-7);
        CHECK(hybrid(30.0f, 30.0f, 11.0f, 500.0f) == Approx(0.5 * (1.0 + sim)).epsilon(1e-6));
    }
    SECTION("geometric rejection is kept at c = 0 and blended away at c = 1")
    {
        const PdfsimSurfaceInfo wall = surface({1, 0, 0}, 5.0f);
        PdfsimLobeState a = la, b = la;  // identical lobes: similarity 1, geometric 0
        a.count = b.count = 1.0f;
        CHECK(pdfsim_acceptance(neighbor(flat, a), neighbor(wall, b), p) == 0.0f);
        a.count = b.count = 21.0f;
        CHECK(pdfsim_acceptance(neighbor(flat, a), neighbor(wall, b), p) == Approx(1.0).margin(1e-6));
    }
}

TEST_CASE("core.heuristics: geometric thresholds at the boundaries", "[core][heuristics]")
{
    // accept iff dot(n_a, n_b) >= normal_threshold and |d_a - d_b| <= depth_threshold max(d_a, d_b).
    const PdfsimSurfaceInfo up = surface({0, 0, 1}, 10.0f);
    SECTION("normal threshold is inclusive (exactly representable cosines 0.8 and 0.6)")
    {
        // (0.6, 0, 0.8) normalizes exactly in float: scaled by 1 / 0.8 it is (0.75, 0, 1), whose
        // squared length 1.5625 = 1.25^2 is exact; so its dot with +z is 0.8f exactly; likewise
        // (0.8, 0, 0.6) gives 0.6f.
        const PdfsimSurfaceInfo b08 = surface({0.6f, 0.0f, 0.8f}, 10.0f);
        const PdfsimSurfaceInfo b06 = surface({0.8f, 0.0f, 0.6f}, 10.0f);
        CHECK(pdfsim_accept_geometric(up, b08, 0.8f, 0.1f) == 1.0f);
        CHECK(pdfsim_accept_geometric(up, b08, std::nextafter(0.8f, 1.0f), 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, b06, 0.6f, 0.1f) == 1.0f);
        CHECK(pdfsim_accept_geometric(up, b06, std::nextafter(0.6f, 1.0f), 0.1f) == 0.0f);
    }
    SECTION("normal threshold 0.5 (the default) with a cosine of exactly 0.5f")
    {
        // Search the float x near sqrt(3) for which the SDK's own normalization of (x, 0, 1)
        // (pdfsim_safe_normalize, math.h: the fixture, not the function under test) has z = 0.5f
        // exactly; then the default threshold must accept it and the next float above reject.
        float x = float(std::sqrt(3.0));
        bool found = false;
        for (int i = 0; i < 200 && !found; ++i)
        {
            for (float cand : {x, std::nextafter(x, 0.0f), std::nextafter(x, 10.0f)})
            {
                glm::vec3 nb = pdfsim_safe_normalize(glm::vec3(cand, 0.0f, 1.0f), glm::vec3(0, 0, 1));
                if (nb.z == 0.5f)
                {
                    x = cand;
                    found = true;
                    break;
                }
            }
            if (!found) x = std::nextafter(x, (i % 2) ? 0.0f : 10.0f);
        }
        REQUIRE(found);
        const PdfsimSurfaceInfo b = surface({x, 0.0f, 1.0f}, 10.0f);
        const PdfsimParams p = pdfsim_params_default();
        CHECK(p.normal_threshold == 0.5f);
        CHECK(pdfsim_accept_geometric(up, b, p.normal_threshold, p.depth_threshold) == 1.0f);
        CHECK(pdfsim_accept_geometric(up, b, std::nextafter(0.5f, 1.0f), p.depth_threshold) == 0.0f);
        // 60 degrees +- 0.01 rad with the default threshold.
        const double t = coretest::kPi / 3.0;
        CHECK(pdfsim_accept_geometric(up, surface({float(std::sin(t - 0.01)), 0, float(std::cos(t - 0.01))}, 10.0f), 0.5f,
                                      0.1f) == 1.0f);
        CHECK(pdfsim_accept_geometric(up, surface({float(std::sin(t + 0.01)), 0, float(std::cos(t + 0.01))}, 10.0f), 0.5f,
                                      0.1f) == 0.0f);
    }
    SECTION("depth threshold is inclusive (10 % and 12.5 %)")
    {
        // 0.1f * 10 rounds to exactly 1.0f, and 10 - 9 = 1 exactly: the boundary case.
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, 1}, 9.0f), 0.5f, 0.1f) == 1.0f);
        CHECK(pdfsim_accept_geometric(surface({0, 0, 1}, 9.0f), up, 0.5f, 0.1f) == 1.0f);
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, 1}, std::nextafter(9.0f, 0.0f)), 0.5f, 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, 1}, 11.0f), 0.5f, 0.1f) == 1.0f);  // 1 <= 1.1
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, 1}, 11.2f), 0.5f, 0.1f) == 0.0f);  // 1.2 > 1.12
        // 0.125 * 8 = 1 exactly.
        const PdfsimSurfaceInfo d8 = surface({0, 0, 1}, 8.0f);
        CHECK(pdfsim_accept_geometric(d8, surface({0, 0, 1}, 7.0f), 0.5f, 0.125f) == 1.0f);
        CHECK(pdfsim_accept_geometric(d8, surface({0, 0, 1}, std::nextafter(7.0f, 0.0f)), 0.5f, 0.125f) == 0.0f);
    }
    SECTION("bad inputs reject")
    {
        const glm::vec3 z(0, 0, 1);
        CHECK(pdfsim_accept_geometric(up, surface(z, 0.0f), 0.5f, 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, surface(z, -10.0f), 0.5f, 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, surface(z, kNaN), 0.5f, 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, surface(z, kInf), 0.5f, 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, 0}, 10.0f), 0.5f, 0.1f) == 0.0f);
        CHECK(pdfsim_accept_geometric(up, surface({kNaN, 0, 1}, 10.0f), 0.5f, 0.1f) == 0.0f);
        // Unnormalized normals are normalized first.
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, 7}, 10.0f), 0.99f, 0.1f) == 1.0f);
        CHECK(pdfsim_accept_geometric(up, surface({0, 0, -1}, 10.0f), 0.5f, 0.1f) == 0.0f);
    }
}

// Both sides of both geometric tests, through every dispatcher branch that applies the geometric
// test (GEOMETRIC, MATERIAL, LIN, and HYBRID at blend factor 0), with non-default thresholds
// (cosine 0.9, depth 5 %) and the defaults: a normal 0.002 rad inside / outside the threshold's
// cone, tilted either way; a depth 0.02 % inside / outside the relative threshold, nearer (boundary
// d (1 - t)) and farther (boundary d / (1 - t)), each with the pixels swapped. Boundaries in
// double. Catches thresholds passed in the wrong order, a depth bound relative to one side only,
// and a test that is dropped in one branch.
TEST_CASE("core.heuristics: every geometric branch accepts inside and rejects outside both thresholds", "[core][heuristics]")
{
    const float d0 = 5.0f;
    const PdfsimLobeState lobe = pdfsim_lobe_state_reset();  // count 0: hybrid factor 0 (geometric only)
    int checked = 0;
    for (const float nt : {0.9f, 0.5f})
        for (const float dt : {0.05f, 0.1f})
        {
            struct Probe
            {
                PdfsimSurfaceInfo s;
                bool accept;
                std::string what;
            };
            std::vector<Probe> probes;
            const double cone = std::acos(double(nt));
            for (double sign : {1.0, -1.0})
                for (int inside : {1, 0})
                {
                    const double a = sign * (cone + (inside ? -0.002 : 0.002));
                    probes.push_back({surface({float(std::sin(a)), 0.0f, float(std::cos(a))}, d0), inside != 0,
                                      std::string("normal ") + (inside ? "inside" : "outside") + (sign > 0 ? " (+x)" : " (-x)")});
                }
            for (int inside : {1, 0})
            {
                const double m = inside ? 1.0 : -1.0;
                probes.push_back({surface({0, 0, 1}, float(d0 * (1.0 - dt) * (1.0 + 2e-4 * m))), inside != 0,
                                  std::string("nearer, ") + (inside ? "inside" : "outside")});
                probes.push_back({surface({0, 0, 1}, float(d0 / (1.0 - dt) * (1.0 - 2e-4 * m))), inside != 0,
                                  std::string("farther, ") + (inside ? "inside" : "outside")});
            }
            for (const Probe& pr : probes)
                for (std::uint32_t h : {PDFSIM_HEURISTIC_GEOMETRIC, PDFSIM_HEURISTIC_MATERIAL, PDFSIM_HEURISTIC_LIN,
                                        PDFSIM_HEURISTIC_HYBRID})
                    for (int swap = 0; swap < 2; ++swap)
                    {
                        PdfsimParams p = pdfsim_params_default();
                        p.heuristic = h;
                        p.normal_threshold = nt;
                        p.depth_threshold = dt;
                        const PdfsimNeighborInfo a = neighbor(surface({0, 0, 1}, d0), lobe, 20.0f, 5.0f);
                        const PdfsimNeighborInfo b = neighbor(pr.s, lobe, 20.0f, 5.0f);
                        const float w = swap ? pdfsim_acceptance(b, a, p) : pdfsim_acceptance(a, b, p);
                        INFO("heuristic " << h << ", thresholds (" << nt << ", " << dt << "), " << pr.what
                                          << (swap ? ", pixels swapped" : "") << ": weight " << w);
                        CHECK(w == (pr.accept ? 1.0f : 0.0f));
                        CHECK(pdfsim_accept_geometric(swap ? b.surface : a.surface, swap ? a.surface : b.surface, nt, dt) ==
                              (pr.accept ? 1.0f : 0.0f));
                        ++checked;
                    }
        }
    std::printf("[core.heuristics] geometric branches, both sides of both thresholds: %d probes\n", checked);
}

TEST_CASE("core.heuristics: material and Lin gating", "[core][heuristics]")
{
    const glm::vec3 z(0, 0, 1);
    SECTION("material: relative roughness and absolute albedo differences, inclusive")
    {
        // |0.5 - 0.25| = 0.25 = 0.5 * 0.5 exactly; |0.75 - 0.5| = 0.25 exactly.
        CHECK(pdfsim_accept_material(surface(z, 1, 0.5f, 0.5f), surface(z, 1, 0.25f, 0.5f), 0.5f, 0.25f) == 1.0f);
        // Two floats below 0.25 (0.25 - 2^-25): the difference 0.25 + 2^-25 is exact and exceeds
        // 0.25 (one float below would round the difference back to 0.25, a tie to even).
        CHECK(pdfsim_accept_material(surface(z, 1, 0.5f, 0.5f),
                                     surface(z, 1, std::nextafter(std::nextafter(0.25f, 0.0f), 0.0f), 0.5f), 0.5f,
                                     0.25f) == 0.0f);
        CHECK(pdfsim_accept_material(surface(z, 1, 0.5f, 0.75f), surface(z, 1, 0.5f, 0.5f), 0.5f, 0.25f) == 1.0f);
        CHECK(pdfsim_accept_material(surface(z, 1, 0.5f, 0.75f), surface(z, 1, 0.5f, std::nextafter(0.5f, 0.0f)), 0.5f,
                                     0.25f) == 0.0f);
        CHECK(pdfsim_accept_material(surface(z, 1, 0.0f, 0.5f), surface(z, 1, 0.0f, 0.5f), 0.5f, 0.25f) == 1.0f);
        // Through the dispatcher: geometric AND material.
        PdfsimParams p = pdfsim_params_default();
        p.heuristic = PDFSIM_HEURISTIC_MATERIAL;
        PdfsimLobeState l = pdfsim_lobe_state_reset();
        CHECK(pdfsim_acceptance(neighbor(surface(z, 5, 0.5f), l), neighbor(surface(z, 5, 0.3f), l), p) == 1.0f);
        CHECK(pdfsim_acceptance(neighbor(surface(z, 5, 0.9f), l), neighbor(surface(z, 5, 0.3f), l), p) == 0.0f);
        CHECK(pdfsim_acceptance(neighbor(surface(z, 5, 0.5f), l), neighbor(surface({1, 0, 0}, 5, 0.5f), l), p) == 0.0f);
    }
    SECTION("Lin: both rough (> 0.2, strict), connection longer than 0.1 (strict), geometry passes")
    {
        PdfsimParams p = pdfsim_params_default();
        p.heuristic = PDFSIM_HEURISTIC_LIN;
        PdfsimLobeState l = pdfsim_lobe_state_reset();
        const float above = std::nextafter(0.2f, 1.0f);
        auto lin = [&](float ra, float rb, float conn, glm::vec3 nb) {
            return pdfsim_acceptance(neighbor(surface(z, 5, ra), l), neighbor(surface(nb, 5, rb), l, 20.0f, conn), p);
        };
        CHECK(lin(0.5f, 0.5f, 1.0f, z) == 1.0f);
        CHECK(lin(0.2f, 0.5f, 1.0f, z) == 0.0f);
        CHECK(lin(0.5f, 0.2f, 1.0f, z) == 0.0f);
        CHECK(lin(above, above, 1.0f, z) == 1.0f);
        CHECK(lin(0.5f, 0.5f, 0.1f, z) == 0.0f);
        CHECK(lin(0.5f, 0.5f, std::nextafter(0.1f, 1.0f), z) == 1.0f);
        CHECK(lin(0.5f, 0.5f, kNaN, z) == 0.0f);
        CHECK(lin(0.5f, 0.5f, 1.0f, glm::vec3(1, 0, 0)) == 0.0f);
        // The dispatcher uses b's connection length (the distance to b's sample from a).
        PdfsimNeighborInfo a = neighbor(surface(z, 5, 0.5f), l, 20.0f, 0.0f);
        PdfsimNeighborInfo b = neighbor(surface(z, 5, 0.5f), l, 20.0f, 3.0f);
        CHECK(pdfsim_acceptance(a, b, p) == 1.0f);
        CHECK(pdfsim_acceptance(b, a, p) == 0.0f);
    }
}

TEST_CASE("core.heuristics: soft and hard similarity acceptance", "[core][heuristics]")
{
    // Two lobes of sharpness 50 (33.3 after smoothing with alpha 100) whose axes are separated
    // by the angle that makes S^30 equal to 0.7 (resp. 0.3), found by bisection on the double
    // similarity. Soft: the weight is S^beta; hard: 1 iff S^beta > 0.5.
    PdfsimParams p = pdfsim_params_default();
    const double alpha = p.vmf_alpha, beta = p.vmf_beta, k = 50.0;
    const double ks = coretest::smooth_k(k, alpha);
    for (double target : {0.7, 0.3, 0.55, 0.45})
    {
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 100; ++i)
        {
            double mid = 0.5 * (lo + hi);
            double w = std::pow(coretest::similarity(D3{0, 0, 1}, ks, D3{std::sin(mid), 0, std::cos(mid)}, ks), beta);
            if (w > target) lo = mid;
            else hi = mid;
        }
        const double theta = 0.5 * (lo + hi);
        PdfsimVmf a = pdfsim_vmf_make(glm::vec3(0, 0, 1), float(k));
        PdfsimVmf b = pdfsim_vmf_make(glm::vec3(float(std::sin(theta)), 0.0f, float(std::cos(theta))), float(k));
        INFO("target weight " << target << " at theta " << theta);
        p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
        CHECK(pdfsim_accept_similarity(a, b, p) == Approx(target).epsilon(1e-4));
        p.acceptance = PDFSIM_ACCEPTANCE_HARD;
        CHECK(pdfsim_accept_similarity(a, b, p) == (target > 0.5 ? 1.0f : 0.0f));
        p.hard_threshold = 0.2f;
        CHECK(pdfsim_accept_similarity(a, b, p) == 1.0f);
        p.hard_threshold = 0.8f;
        CHECK(pdfsim_accept_similarity(a, b, p) == 0.0f);
        p.hard_threshold = 0.5f;
    }
    // The spherical-Gaussian option against its own formula in double (docs/math.md s.4):
    // S ~ 2 sqrt(k1 k2) / (k1 + k2) exp(k1 k2 / (k1 + k2) (cos - 1)) on the smoothed sharpness.
    p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
    p.large_sharpness_approx = 1u;
    coretest::Rng rng(0x5655u);
    for (int i = 0; i < 1000; ++i)
    {
        D3 ua = coretest::uniform_sphere(rng), ub = coretest::perturb(ua, rng.log_uniform(1e-4, 1.0), rng);
        double ka = rng.log_uniform(1.0, 1e4), kb = rng.log_uniform(1.0, 1e4);
        glm::vec3 fa = coretest::to_f3(ua), fb = coretest::to_f3(ub);
        double sa = coretest::smooth_k(double(float(ka)), alpha), sb = coretest::smooth_k(double(float(kb)), alpha);
        D3 da = coretest::normalized(coretest::to_d3(fa)) - coretest::normalized(coretest::to_d3(fb));
        double omc = 0.5 * coretest::dot(da, da);
        double s = 2.0 * std::sqrt(sa * sb) / (sa + sb) * std::exp(-sa * sb / (sa + sb) * omc);
        double want = std::pow(s, beta);
        double got = pdfsim_accept_similarity(pdfsim_vmf_make(fa, float(ka)), pdfsim_vmf_make(fb, float(kb)), p);
        if (!close_acceptance(got, want)) FAIL("SG approx: got " << got << " want " << want);
    }
}

TEST_CASE("core.heuristics: pdfsim_acceptance dispatches every PDFSIM_HEURISTIC_*", "[core][heuristics]")
{
    // Two pixels chosen so every heuristic gives a different answer: same geometry, different
    // roughness (material rejects), rough enough and far enough for Lin, lobes 3 degrees apart
    // (similarity in the middle), lobe counts 3 (hybrid c = 1/2 at the default N0 = 4). Expected values from the
    // definitions; the similarity from the double reference. Then the same with geometry failing.
    const D3 A = coretest::normalized(D3{0.2, 0.1, 1.0});
    PdfsimLobeState la, lb;
    la.mean = coretest::to_f3(A * coretest::banerjee_r(80.0));
    coretest::Rng axis_rng(9);
    lb.mean = coretest::to_f3(coretest::perturb(A, 0.02, axis_rng) * coretest::banerjee_r(80.0));
    la.weight = lb.weight = 5.0f;
    la.count = lb.count = 3.0f;
    PdfsimParams p = pdfsim_params_default();
    REQUIRE(p.hybrid_count_scale == 4.0f);
    const double sim = acceptance_of(la, lb, p);
    REQUIRE(sim > 0.05);
    REQUIRE(sim < 0.95);
    for (int geometry_ok = 1; geometry_ok >= 0; --geometry_ok)
    {
        INFO("geometry passes: " << geometry_ok);
        PdfsimNeighborInfo a = neighbor(surface({0, 0, 1}, 5.0f, 0.9f), la, 20.0f, 2.0f);
        PdfsimNeighborInfo b = neighbor(surface(geometry_ok ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0), 5.0f, 0.3f), lb,
                                        20.0f, 2.0f);
        const double geo = geometry_ok;
        struct Expect
        {
            std::uint32_t h;
            double w;
        };
        const Expect ex[] = {{PDFSIM_HEURISTIC_NONE, 1.0},       {PDFSIM_HEURISTIC_GEOMETRIC, geo},
                             {PDFSIM_HEURISTIC_MATERIAL, 0.0},   {PDFSIM_HEURISTIC_LIN, geo},
                             {PDFSIM_HEURISTIC_SIMILARITY, sim}, {PDFSIM_HEURISTIC_HYBRID, 0.5 * (geo + sim)},
                             {6u, 1.0},                          {0xffffffffu, 1.0}};
        for (const Expect& e : ex)
        {
            p.heuristic = e.h;
            double got = pdfsim_acceptance(a, b, p);
            INFO("heuristic " << e.h << ": got " << got << ", expected " << e.w);
            CHECK(std::fabs(got - e.w) <= 1e-5 + 1e-4 * e.w);
        }
    }
}

TEST_CASE("core.heuristics: every output is between 0 and 1 for arbitrary inputs", "[core][heuristics]")
{
    // Contract: "each an acceptance weight in [0, 1]" for any input, NaN/Inf/garbage included.
    coretest::Rng rng(0xf022u);
    auto any_float = [&]() -> float {
        switch (rng.next_u32() % 6u)
        {
        case 0: return coretest::bits_f32(rng.next_u32());
        case 1: return kNaN;
        case 2: return (rng.next_u32() & 1u) ? kInf : -kInf;
        case 3: return 0.0f;
        default: return float(rng.uniform(-2.0, 2.0) * rng.log_uniform(1e-3, 1e3));
        }
    };
    auto any_vec = [&]() { return glm::vec3(any_float(), any_float(), any_float()); };
    int bad = 0;
    for (int i = 0; i < 200000; ++i)
    {
        PdfsimNeighborInfo n[2];
        for (PdfsimNeighborInfo& x : n)
        {
            bool sane = (rng.next_u32() % 3u) != 0u;
            x.surface = sane ? surface(coretest::to_f3(coretest::uniform_sphere(rng)), float(rng.uniform(1, 10)),
                                       float(rng.uniform()), float(rng.uniform()))
                             : surface(any_vec(), any_float(), any_float(), any_float());
            x.lobe.mean = sane ? coretest::to_f3(coretest::uniform_sphere(rng) * rng.uniform()) : any_vec();
            x.lobe.weight = any_float();
            x.lobe.count = sane ? float(rng.uniform(0, 32)) : any_float();
            x.reservoir_m = any_float();
            x.connection_length = any_float();
        }
        PdfsimParams p = pdfsim_params_default();
        if (rng.next_u32() & 1u)
        {
            p.normal_threshold = any_float();
            p.depth_threshold = any_float();
            p.roughness_threshold = any_float();
            p.albedo_threshold = any_float();
            p.lin_min_roughness = any_float();
            p.lin_min_distance = any_float();
            p.vmf_alpha = any_float();
            p.vmf_beta = any_float();
            p.hard_threshold = any_float();
            p.hybrid_count_scale = any_float();
        }
        p.acceptance = rng.next_u32() % 3u;
        p.large_sharpness_approx = rng.next_u32() % 2u;
        p.hybrid_count = rng.next_u32() % 3u;
        for (std::uint32_t h = 0; h <= 7; ++h)
        {
            p.heuristic = h;
            float w = pdfsim_acceptance(n[0], n[1], p);
            bad += !(w >= 0.0f && w <= 1.0f);
        }
        float parts[] = {
            pdfsim_accept_geometric(n[0].surface, n[1].surface, p.normal_threshold, p.depth_threshold),
            pdfsim_accept_material(n[0].surface, n[1].surface, p.roughness_threshold, p.albedo_threshold),
            pdfsim_accept_lin(n[0].surface, n[1].surface, n[1].connection_length, p),
            pdfsim_lobe_similarity(pdfsim_lobe_state_to_vmf(n[0].lobe), pdfsim_lobe_state_to_vmf(n[1].lobe), p),
            pdfsim_accept_similarity(pdfsim_vmf_make(any_vec(), any_float()), pdfsim_vmf_make(any_vec(), any_float()), p),
            pdfsim_hybrid_factor(any_float(), any_float(), any_float()),
            pdfsim_accept_hybrid(any_float(), any_float(), any_float()),
        };
        for (float w : parts) bad += !(w >= 0.0f && w <= 1.0f);
    }
    REQUIRE(bad == 0);
}
