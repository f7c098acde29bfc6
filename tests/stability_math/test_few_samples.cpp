// tests/stability_math/test_few_samples.cpp - failure mode 2 of docs/failure_modes.md: pixels
// with counts of 1 (one frame of history, or one candidate's confidence) have no usable lobe, so
// the hybrid must fall back to the geometric test, exactly.
//
// Asserted over 10^5 random inputs per count mode (LOBE: the estimator's frame count;
// RESERVOIR: the reservoir's M), including extreme ones (NaN, +-Inf, 0, denormals, FLT_MAX in
// normals, depths, thresholds, lobe means and the count that is not read): the hybrid's
// acceptance has the bits of pdfsim_accept_geometric's. The blend values at counts 1, 2 and
// N0 + 1 are checked against (n - 1) / N0 and against the hybrid weight recomputed in double
// ((1 - c) g + c S^beta, S from the closed form of stability_reference.hpp).
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cfloat>
#include <cmath>
#include <limits>

#include "stability_code.hpp"
#include "stability_reference.hpp"

using namespace pdfsim;

namespace {

// A float that is often ordinary and sometimes extreme.
float wild(stabref::Rng& rng, float lo, float hi)
{
    static const float extremes[] = {0.0f,
                                     -0.0f,
                                     std::numeric_limits<float>::quiet_NaN(),
                                     std::numeric_limits<float>::infinity(),
                                     -std::numeric_limits<float>::infinity(),
                                     std::numeric_limits<float>::denorm_min(),
                                     -std::numeric_limits<float>::denorm_min(),
                                     FLT_MIN,
                                     FLT_MAX,
                                     -FLT_MAX,
                                     1e-30f,
                                     1e30f,
                                     1.0f,
                                     -1.0f};
    double u = rng.uniform();
    if (u < 0.15) return extremes[size_t(rng.uniform() * (sizeof extremes / sizeof extremes[0])) % 14];
    return float(lo + (hi - lo) * rng.uniform());
}

glm::vec3 wild_normal(stabref::Rng& rng)
{
    if (rng.uniform() < 0.7)
    {
        // A unit normal near +z (so the geometric test passes often) or anywhere.
        double spread = rng.uniform() < 0.5 ? 0.3 : 3.2;
        double t = spread * rng.uniform(), ph = 2.0 * stabref::kPi * rng.uniform();
        return stabcode::to_f(stabref::polar(t, ph));
    }
    return glm::vec3(wild(rng, -2, 2), wild(rng, -2, 2), wild(rng, -2, 2));
}

PdfsimNeighborInfo wild_neighbor(stabref::Rng& rng, float count, float m)
{
    PdfsimSurfaceInfo s;
    s.normal = wild_normal(rng);
    s.linear_depth = rng.uniform() < 0.6 ? float(5.0 + rng.uniform()) : wild(rng, -10, 1e4);
    s.roughness = wild(rng, 0, 1);
    s.albedo_luminance = wild(rng, 0, 1);
    PdfsimLobeState l;
    double r = rng.uniform() < 0.3 ? 1.0 - 1e-7 * rng.uniform() : 1.5 * rng.uniform();
    l.mean = rng.uniform() < 0.8 ? stabcode::to_f(stabref::polar(3.2 * rng.uniform(), 6.3 * rng.uniform()) * r)
                                 : glm::vec3(wild(rng, -1, 1), wild(rng, -1, 1), wild(rng, -1, 1));
    l.weight = rng.uniform() < 0.8 ? count : wild(rng, 0, 40);
    l.count = count;
    PdfsimNeighborInfo n = stabcode::neighbor(s, l, m);
    n.connection_length = wild(rng, 0, 10);
    return n;
}

// Default parameters, or with the thresholds and comparison options drawn (extremes included).
PdfsimParams wild_params(stabref::Rng& rng, pdfsim_uint count_mode)
{
    PdfsimParams p = stabcode::params(PDFSIM_HEURISTIC_HYBRID);
    p.hybrid_count = count_mode;
    if (rng.uniform() < 0.5)
    {
        p.normal_threshold = wild(rng, -1, 1);
        p.depth_threshold = wild(rng, -0.1f, 0.5f);
        p.vmf_alpha = wild(rng, 0, 1000);
        p.vmf_beta = wild(rng, 0, 100);
        p.acceptance = rng.uniform() < 0.5 ? PDFSIM_ACCEPTANCE_SOFT : PDFSIM_ACCEPTANCE_HARD;
        p.large_sharpness_approx = rng.uniform() < 0.5 ? 1u : 0u;
        p.hybrid_count_scale = rng.uniform() < 0.8 ? float(1.0 + 40.0 * rng.uniform()) : wild(rng, -5, 50);
    }
    return p;
}

// Random lobes for pdfsim_acceptance_with_lobes (what the spatial pass hands it), garbage included.
PdfsimVmf wild_lobe(stabref::Rng& rng)
{
    PdfsimVmf l;
    l.axis = rng.uniform() < 0.8 ? stabcode::to_f(stabref::polar(3.2 * rng.uniform(), 6.3 * rng.uniform()))
                                 : glm::vec3(wild(rng, -1, 1), wild(rng, -1, 1), wild(rng, -1, 1));
    l.sharpness = wild(rng, 0, 1e3f);
    return l;
}

struct Tally
{
    long trials = 0, geo_accepts = 0, mismatches = 0;
};

Tally run_mode(pdfsim_uint count_mode, bool other_side_any, uint64_t seed)
{
    stabref::Rng rng(seed);
    Tally t;
    const bool lobe_mode = count_mode == PDFSIM_HYBRID_COUNT_LOBE;
    for (int i = 0; i < 100000; ++i)
    {
        // The count the mode reads is 1 on side a; on side b it is 1, or (other_side_any) anything
        // at most 1 or any count at all: min(n_a, n_b) <= 1 still gives c = 0.
        float nb = 1.0f;
        if (other_side_any) nb = rng.uniform() < 0.5 ? float(rng.uniform()) : wild(rng, 0, 40);
        float unread_a = wild(rng, 0, 40), unread_b = wild(rng, 0, 40);
        PdfsimNeighborInfo a = wild_neighbor(rng, lobe_mode ? 1.0f : unread_a, lobe_mode ? unread_a : 1.0f);
        PdfsimNeighborInfo b = wild_neighbor(rng, lobe_mode ? nb : unread_b, lobe_mode ? unread_b : nb);
        PdfsimParams p = wild_params(rng, count_mode);
        float geo = pdfsim_accept_geometric(a.surface, b.surface, p.normal_threshold, p.depth_threshold);
        PdfsimParams pg = p;
        pg.heuristic = PDFSIM_HEURISTIC_GEOMETRIC;
        float geo_dispatch = pdfsim_acceptance(a, b, pg);
        float hyb = pdfsim_acceptance(a, b, p);
        float hyb_lobes = pdfsim_acceptance_with_lobes(a, b, wild_lobe(rng), wild_lobe(rng), p);
        ++t.trials;
        t.geo_accepts += geo > 0.0f ? 1 : 0;
        bool same = stabcode::bits(hyb) == stabcode::bits(geo) && stabcode::bits(hyb_lobes) == stabcode::bits(geo) &&
                    stabcode::bits(geo_dispatch) == stabcode::bits(geo);
        if (!same)
        {
            if (t.mismatches < 5)
                UNSCOPED_INFO("mismatch " << i << ": geo " << geo << " hybrid " << hyb << " hybrid(lobes) " << hyb_lobes
                                          << " n_b " << nb << " N0 " << p.hybrid_count_scale);
            ++t.mismatches;
        }
    }
    return t;
}

}  // namespace

TEST_CASE("few samples: with counts of 1 the hybrid is the geometric test, bit for bit", "[stability][few_samples]")
{
    struct Mode
    {
        const char* name;
        pdfsim_uint mode;
        bool other_any;
    } modes[] = {{"LOBE, both counts 1", PDFSIM_HYBRID_COUNT_LOBE, false},
                 {"RESERVOIR, both M 1", PDFSIM_HYBRID_COUNT_RESERVOIR, false},
                 {"LOBE, one count 1, other any", PDFSIM_HYBRID_COUNT_LOBE, true},
                 {"RESERVOIR, one M 1, other any", PDFSIM_HYBRID_COUNT_RESERVOIR, true}};
    uint64_t seed = 7001;
    for (const Mode& m : modes)
    {
        Tally t = run_mode(m.mode, m.other_any, seed++);
        STAB_PRINT("few samples, %s: %ld inputs, geometric accepted %ld, hybrid != geometric in %ld\n", m.name, t.trials,
                   t.geo_accepts, t.mismatches);
        INFO(m.name);
        CHECK(t.mismatches == 0);
        // The inputs exercise both outcomes of the geometric test.
        CHECK(t.geo_accepts > t.trials / 10);
        CHECK(t.geo_accepts < t.trials * 9 / 10);
    }
}

TEST_CASE("few samples: the blend at counts 1, 2 and N0 + 1", "[stability][few_samples]")
{
    const double n0 = double(pdfsim_params_default().hybrid_count_scale);  // the default, 4 (docs/math.md s.8)
    // c = clamp((min(n_a, n_b) - 1) / N0, 0, 1), recomputed in double.
    auto c_ref = [&](double na, double nb) { return std::clamp((std::min(na, nb) - 1.0) / n0, 0.0, 1.0); };
    const double counts[] = {1.0, 2.0, n0 + 1.0};
    for (double na : counts)
        for (double nb : counts)
        {
            float c = pdfsim_hybrid_factor(float(na), float(nb), float(n0));
            INFO("n_a " << na << " n_b " << nb << ": c " << c);
            CHECK(std::abs(double(c) - c_ref(na, nb)) <= 1e-7);
        }
    CHECK(pdfsim_hybrid_factor(1.0f, 1.0f, 20.0f) == 0.0f);
    CHECK(pdfsim_hybrid_factor(21.0f, 21.0f, 20.0f) == 1.0f);

    // The weight through the dispatcher: two lobes 3 degrees apart with mean length 0.95, on
    // surfaces that pass (g = 1) or fail (g = 0) the geometric test.
    stabref::D3 ma = stabref::polar(0.0, 0.0) * 0.95, mb = stabref::polar(stabref::rad(3.0), 1.0) * 0.95;
    double s_beta = stabref::method_acceptance(ma, mb);
    STAB_PRINT("blend check: S^30 of the two lobes (double) %.6f\n", s_beta);
    REQUIRE(s_beta > 0.05);
    REQUIRE(s_beta < 0.95);
    for (pdfsim_uint mode : {PDFSIM_HYBRID_COUNT_LOBE, PDFSIM_HYBRID_COUNT_RESERVOIR})
        for (int g : {1, 0})
            for (double n : counts)
            {
                PdfsimParams p = stabcode::params(PDFSIM_HEURISTIC_HYBRID);
                p.hybrid_count = mode;
                PdfsimSurfaceInfo sa = stabcode::surface(glm::vec3(0, 0, 1), 5.0f);
                PdfsimSurfaceInfo sb = stabcode::surface(g ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0), 5.0f);
                bool lobe = mode == PDFSIM_HYBRID_COUNT_LOBE;
                float other = 25.0f;  // the count the mode does not read
                PdfsimNeighborInfo a = stabcode::neighbor(sa, stabcode::state(stabcode::to_f(ma), lobe ? float(n) : other),
                                                          lobe ? other : float(n));
                PdfsimNeighborInfo b = stabcode::neighbor(sb, stabcode::state(stabcode::to_f(mb), lobe ? float(n) : other),
                                                          lobe ? other : float(n));
                float w = pdfsim_acceptance(a, b, p);
                double c = c_ref(n, n);
                double expected = (1.0 - c) * g + c * s_beta;
                STAB_PRINT("blend: mode %s, g %d, n %.0f: c %.4f, weight %.6f (double %.6f)\n", lobe ? "LOBE" : "RESERVOIR", g, n,
                           c, double(w), expected);
                INFO("mode " << mode << " g " << g << " n " << n << ": weight " << w << " expected " << expected);
                CHECK(std::abs(double(w) - expected) <= 2e-4);
            }
}
