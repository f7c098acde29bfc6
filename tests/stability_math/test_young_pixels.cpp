// tests/stability_math/test_young_pixels.cpp - failure mode 3 of docs/failure_modes.md: a lobe
// fitted to 1 or 2 samples is sharp (one sample: |mean| = 1, the largest sharpness), so two
// neighbouring pixels that see the same light reject each other until their estimators have
// seen enough samples; the hybrid's count blend is what covers that time.
//
// Two pixels on one plane (the geometric test passes) see the same spherical light of angular
// radius 10 degrees, 30 degrees from the normal (its pdf: uniform in solid angle over the cone).
// Each pixel's estimator gets n independent samples of that pdf (seeded std::mt19937_64, own
// sampler) through pdfsim_lobe_state_update; n = 100 is the steady state of the capped estimator
// (cap 20: an exponential moving average, count 21). The code's mean acceptance over 4000 trials
// is compared with the same trials recomputed in double (the running mean with the cap, Banerjee
// fit, smoothing, S, S^30, blend, stability_reference.hpp). Print the table with
//   PDFSIM_TEST_VERBOSE=1 build/<dir>/tests/stability_math/pdfsim_stability_math_tests "[young]"
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <vector>

#include "stability_code.hpp"
#include "stability_reference.hpp"

using namespace pdfsim;
using stabref::D3;

namespace {

constexpr int kTrials = 4000;
constexpr double kCap = 20.0;  // estimator_cap default
const double kN0 = double(pdfsim_params_default().hybrid_count_scale);  // hybrid_count_scale default (4)

// The estimator's update in double, written from docs/math.md s.7: shorten a history longer than
// the cap to the cap (weight scaled alike), then the running mean with unit weights.
struct RefState
{
    D3 mean{0, 0, 0};
    double weight = 0.0, count = 0.0;
    void add(D3 d)
    {
        if (count > kCap)
        {
            weight *= kCap / count;
            count = kCap;
        }
        mean = mean + (d - mean) * (1.0 / (weight + 1.0));
        weight += 1.0;
        count += 1.0;
    }
};

struct Column
{
    double sim = 0, sim_ref = 0, hyb = 0, hyb_ref = 0, sim_packed = 0, max_diff = 0, geo = 0;
    double sim_corrected = 0;  // S^30 (double) after the small-sample correction of both mean lengths
    long hyb_not_geo = 0;
};

Column run(int n, uint64_t seed)
{
    const D3 light = stabref::polar(stabref::rad(30.0), 0.4);
    const double radius = stabref::rad(10.0);
    stabref::Rng rng(seed);
    PdfsimParams sim = stabcode::params(PDFSIM_HEURISTIC_SIMILARITY);
    PdfsimParams hyb = stabcode::params(PDFSIM_HEURISTIC_HYBRID);  // default count mode: LOBE
    PdfsimSurfaceInfo sa = stabcode::surface(glm::vec3(0, 0, 1), 5.0f);
    PdfsimSurfaceInfo sb = stabcode::surface(glm::vec3(0, 0, 1), 5.02f);
    Column c;
    for (int t = 0; t < kTrials; ++t)
    {
        PdfsimLobeState la = pdfsim_lobe_state_reset(), lb = pdfsim_lobe_state_reset();
        RefState ra, rb;
        for (int i = 0; i < n; ++i)
        {
            D3 da = stabref::sample_cap(rng, light, radius), db = stabref::sample_cap(rng, light, radius);
            pdfsim_lobe_state_update(la, stabcode::to_f(da), 1.0f, float(kCap));
            pdfsim_lobe_state_update(lb, stabcode::to_f(db), 1.0f, float(kCap));
            ra.add(da);
            rb.add(db);
        }
        PdfsimNeighborInfo a = stabcode::neighbor(sa, la, 20.0f), b = stabcode::neighbor(sb, lb, 20.0f);
        float w_sim = pdfsim_acceptance(a, b, sim);
        float w_hyb = pdfsim_acceptance(a, b, hyb);
        float g = pdfsim_accept_geometric(sa, sb, hyb.normal_threshold, hyb.depth_threshold);
        // The 4-byte state as the spatial pass of the samples reads it (pack, then the comparison
        // lobe straight from the bits).
        PdfsimPackedLobeState pa = pdfsim_lobe_state_pack(la, sim.vmf_alpha), pb = pdfsim_lobe_state_pack(lb, sim.vmf_alpha);
        PdfsimNeighborInfo ua = stabcode::neighbor(sa, pdfsim_lobe_state_unpack(pa, sim.vmf_alpha), 20.0f);
        PdfsimNeighborInfo ub = stabcode::neighbor(sb, pdfsim_lobe_state_unpack(pb, sim.vmf_alpha), 20.0f);
        float w_packed = pdfsim_acceptance_with_lobes(ua, ub, pdfsim_comparison_lobe_unpack(pa, sim),
                                                      pdfsim_comparison_lobe_unpack(pb, sim), sim);
        double s_ref = stabref::method_acceptance(ra.mean, rb.mean);
        // A candidate fix, "shrink young lobes": the mean resultant length of n samples
        // overestimates the pdf's, E[|mean|^2] = rho^2 + (1 - rho^2) / n for independent samples,
        // so rho^2 = (n |mean|^2 - 1) / (n - 1) (clamped at 0) is the unbiased estimate of the
        // squared length; n = the samples in the plain mean (the cap makes it an EMA after 20).
        auto corrected = [&](const RefState& r) {
            const double len = std::sqrt(stabref::dot(r.mean, r.mean)), m = std::min(r.weight, kCap);
            if (!(len > 0.0) || m < 2.0) return r.mean * 0.0;
            const double rho2 = std::max((m * len * len - 1.0) / (m - 1.0), 0.0);
            return r.mean * (std::sqrt(rho2) / len);
        };
        c.sim_corrected += stabref::method_acceptance(corrected(ra), corrected(rb));
        double cb = std::clamp((std::min(ra.count, rb.count) - 1.0) / kN0, 0.0, 1.0);
        double h_ref = (1.0 - cb) * 1.0 + cb * s_ref;  // g = 1: same plane, depths 0.4 % apart
        c.sim += w_sim;
        c.sim_ref += s_ref;
        c.hyb += w_hyb;
        c.hyb_ref += h_ref;
        c.sim_packed += w_packed;
        c.geo += g;
        c.max_diff = std::max(c.max_diff, std::abs(double(w_sim) - s_ref));
        if (n == 1 && stabcode::bits(w_hyb) != stabcode::bits(g)) ++c.hyb_not_geo;
    }
    for (double* v : {&c.sim, &c.sim_ref, &c.hyb, &c.hyb_ref, &c.sim_packed, &c.geo, &c.sim_corrected}) *v /= kTrials;
    return c;
}

}  // namespace

TEST_CASE("young pixels: lobes from few samples reject neighbours that see the same light", "[stability][young]")
{
    const int ns[] = {1, 2, 4, 8, 20, 100};
    std::vector<Column> cols;
    STAB_PRINT("| samples n | similarity S^30 (code) | (double) | max abs diff per trial | similarity, 4-byte state | "
               "hybrid (code) | hybrid (double) | geometric | similarity, small-sample corrected (double) |\n"
               "|---|---|---|---|---|---|---|---|---|\n");
    uint64_t seed = 3001;
    for (int n : ns)
    {
        Column c = run(n, seed++);
        cols.push_back(c);
        STAB_PRINT("| %d%s | %.4f | %.4f | %.1e | %.4f | %.4f | %.4f | %.3f | %.4f |\n", n, n == 100 ? " (steady, count 21)" : "",
                   c.sim, c.sim_ref, c.max_diff, c.sim_packed, c.hyb, c.hyb_ref, c.geo, c.sim_corrected);
        INFO("n = " << n << ": similarity " << c.sim << " (double " << c.sim_ref << "), hybrid " << c.hyb << " (double "
                    << c.hyb_ref << ")");
        // The code computes what the method says, trial by trial.
        CHECK(c.max_diff <= 2e-3);
        CHECK(std::abs(c.sim - c.sim_ref) <= 2e-4);
        CHECK(std::abs(c.hyb - c.hyb_ref) <= 2e-4);
        CHECK(c.geo == 1.0);
    }
    const Column& one = cols[0];
    const Column& steady = cols.back();
    // The failure: a one-sample lobe is sharp, so the similarity rejects neighbours that see the
    // very same light: far below the steady state's acceptance.
    CHECK(one.sim < 0.1 * steady.sim);
    CHECK(steady.sim > 0.2);
    // The acceptance grows with n up to the steady state.
    for (size_t i = 1; i < cols.size(); ++i) CHECK(cols[i].sim > cols[i - 1].sim);
    // The fix: at n = 1 the hybrid is the geometric test, in every trial, bit for bit.
    CHECK(one.hyb_not_geo == 0);
    CHECK(one.hyb == 1.0);
    // What the small-sample correction would buy (not built): for n = 2..20 it recovers less than a
    // tenth of the gap to the steady state. The young lobes' sharpness is not what rejects: the
    // smoothing (alpha = 100) caps it near the true lobe's, and the noise of the n-sample mean
    // axis, scaled by beta = 30, is (docs/failure_modes.md s.3).
    for (size_t i = 1; i + 1 < cols.size(); ++i)
    {
        INFO("n = " << ns[i] << ": corrected " << cols[i].sim_corrected << ", plain " << cols[i].sim_ref << ", steady " << steady.sim_ref);
        CHECK(cols[i].sim_corrected >= cols[i].sim_ref - 0.01);
        CHECK(cols[i].sim_corrected - cols[i].sim_ref < 0.1 * (steady.sim_ref - cols[i].sim_ref));
    }
}
