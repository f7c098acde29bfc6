// Adversarial inputs into the six public functions that the other adversarial tests reach only
// through their callers: pdfsim_heuristic_uses_lobes, pdfsim_comparison_lobe,
// pdfsim_comparison_similarity, pdfsim_acceptance_with_lobes (and the pdfsim_comparison_acceptance
// it goes through, heuristics.h),
// pdfsim_reservoir_sanitize (reservoir.h) and pdfsim_vmf_pair (vmf.h). Each gets >= 10^6 random
// and edge-case inputs (garbage structs, garbage PdfsimParams, NaN/Inf/denormal/huge words), and
// every output is checked against the function's contract comment; where the contract names a
// value (a definition in terms of other public functions, or a closed form), the value is checked
// too: closed forms against double precision recomputed here.
#include "adv_common.hpp"

#include <algorithm>

using namespace pdfsim;
using adv::Failures;
using adv::hx;

namespace {

const std::uint64_t kN = adv::count(1000000);

bool is01(float x) { return x == 0.0f || x == 1.0f; }

// Heuristic values: every defined one, the first unknown ones and uint extremes.
std::uint32_t any_heuristic(adv::Rng& r)
{
    if (r.coin(0.7)) return r.below(8);
    return adv::any_uint(r);
}

// A lobe state that is sometimes a plausible one (so the fitted lobes are often sharp and the
// similarity paths are not all trivial), otherwise garbage.
PdfsimLobeState lobe_state(adv::Rng& r)
{
    if (r.coin(0.4))
    {
        PdfsimLobeState s;
        s.mean = adv::unit_vec3(r) * float(1.0 - std::pow(r.uniform(), 4.0));  // |mean| near 1 often
        s.weight = adv::log_range(r, -20, 20);
        s.count = float(r.uniform() * 31.75);
        return s;
    }
    return adv::garbage_lobe(r);
}

// Params where the similarity-related fields are often adversarial.
PdfsimParams params(adv::Rng& r)
{
    PdfsimParams p = r.coin(0.15) ? adv::garbage_params(r) : adv::adversarial_params(r);
    if (r.coin(0.5)) p.heuristic = any_heuristic(r);
    if (r.coin(0.3)) p.vmf_alpha = adv::any_float(r);
    if (r.coin(0.3)) p.vmf_beta = r.coin() ? adv::any_float(r) : adv::log_range(r, -4, 20);
    if (r.coin(0.2)) p.large_sharpness_approx = adv::any_uint(r);
    if (r.coin(0.2)) p.acceptance = adv::any_uint(r);
    return p;
}

bool same_vmf(const PdfsimVmf& a, const PdfsimVmf& b)
{
    return adv::same_bits3(a.axis, b.axis) && adv::same_bits(a.sharpness, b.sharpness);
}

// log S of two lobes in double, from the closed form S = sqrt(A(2ka) A(2kb)) / A(kd) exp(kd - ka - kb)
// with A(k) = k / (1 - exp(-2k)) (A(0) = 1/2), kd = |ka mu_a + kb mu_b| and kd - ka - kb formed
// as -2 ka kb (1 - cos) / (kd + ka + kb), 1 - cos = |mu_a - mu_b|^2 / 2, at the axes as given (the
// contract trusts them to be unit) and the clamped sharpnesses.
double log_a(double k) { return k > 0.0 ? std::log(k) - std::log(-std::expm1(-2.0 * k)) : std::log(0.5); }
double log_similarity(const PdfsimVmf& a, const PdfsimVmf& b)
{
    const double ka = pdfsim_vmf_clamp_sharpness(a.sharpness), kb = pdfsim_vmf_clamp_sharpness(b.sharpness);
    const double vx = ka * a.axis.x + kb * b.axis.x, vy = ka * a.axis.y + kb * b.axis.y, vz = ka * a.axis.z + kb * b.axis.z;
    const double kd = std::sqrt(vx * vx + vy * vy + vz * vz);
    const double dx = double(a.axis.x) - b.axis.x, dy = double(a.axis.y) - b.axis.y, dz = double(a.axis.z) - b.axis.z;
    const double sum = kd + ka + kb;
    const double expo = sum > 0.0 ? -ka * kb * (dx * dx + dy * dy + dz * dz) / sum : 0.0;
    return std::min(0.0, 0.5 * (log_a(2.0 * ka) + log_a(2.0 * kb)) - log_a(kd) + expo);
}
// S^beta against the double reference exp(beta log S): float carries log S to within
// kLogTol (|log S| + 1) (the A(k) ratios and the exponent each to a few ulps), so the weight is
// determined to within a factor exp(beta kLogTol (|log S| + 1)); weights below 1e-6 are equal for
// every use. Compared in log space, so the bound keeps its meaning at any beta (a relative bound on
// the weight scaled by beta passes anything, 0 included, once it reaches 1); where the bound
// exceeds 30 (a factor 1e13) float cannot determine the weight and any value in [0, 1] is right.
constexpr double kLogTol = 2e-6;
double effective_beta(float beta) { return (std::isfinite(beta) && beta > 0.0f) ? double(beta) : 1.0; }
bool matches_power(float got, double log_s, float beta)
{
    const double b = effective_beta(beta);
    const double bound = b * kLogTol * (std::fabs(log_s) + 1.0) + 1e-6;
    if (bound >= 30.0) return true;
    const double want_log = b * log_s;
    const double want = std::exp(want_log);
    if (std::fabs(double(got) - want) <= 1e-6) return true;
    if (!(got > 0.0f)) return want_log <= std::log(1e-6) + bound;
    return std::fabs(std::log(double(got)) - want_log) <= bound;
}

}  // namespace

// "True when p.heuristic compares lobes (SIMILARITY, HYBRID)": the answer depends on the
// heuristic field only, whatever the other (garbage) fields hold.
TEST_CASE("adversarial: pdfsim_heuristic_uses_lobes", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0701);
    Failures f("pdfsim_heuristic_uses_lobes");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimParams p = adv::garbage_params(rng);
        if (i % 2 == 0) p.heuristic = any_heuristic(rng);
        ++f.inputs;
        const bool got = pdfsim_heuristic_uses_lobes(p);
        const bool want = p.heuristic == 4u || p.heuristic == 5u;  // PDFSIM_HEURISTIC_SIMILARITY, _HYBRID (params.h)
        ADV_EXPECT(f, got == want, hx(p) + adv::fmt(" heuristic=%u got=%d", p.heuristic, int(got)));
    }
    f.report();
}

// "The Banerjee fit of its state's mean smoothed with p.vmf_alpha": a valid lobe (unit axis,
// sharpness finite in [0, PDFSIM_VMF_MAX_SHARPNESS], below alpha when alpha > 0 smooths), equal to
// pdfsim_vmf_smooth(pdfsim_lobe_state_to_vmf(s), alpha) and, for states with a finite mean of
// length r in (0, 1), to the closed form k = r (3 - r^2) / (1 - r^2), k' = alpha k / (alpha + k)
// recomputed in double.
TEST_CASE("adversarial: pdfsim_comparison_lobe", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0702);
    Failures f("pdfsim_comparison_lobe");
    double worst_rel = 0.0;
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimLobeState s = lobe_state(rng);
        PdfsimParams p = params(rng);
        if (i % 3 == 0) p.vmf_alpha = adv::log_range(rng, -10, 25);
        ++f.inputs;
        const PdfsimVmf got = pdfsim_comparison_lobe(s, p);
        auto in = [&] { return " state=" + hx(s) + " alpha=" + hx(p.vmf_alpha) + " got=" + hx(got); };
        ADV_EXPECT(f, adv::is_unit(got.axis), "axis not unit" + in());
        ADV_EXPECT(f, adv::in_range(got.sharpness, 0.0f, PDFSIM_VMF_MAX_SHARPNESS), "sharpness out of range" + in());
        const bool smooths = std::isfinite(p.vmf_alpha) && p.vmf_alpha > 0.0f;
        if (smooths) ADV_EXPECT(f, double(got.sharpness) <= double(p.vmf_alpha) * (1.0 + 1e-6), "smoothed above alpha" + in());
        ADV_EXPECT(f, same_vmf(got, pdfsim_vmf_smooth(pdfsim_lobe_state_to_vmf(s), p.vmf_alpha)),
                   "not smooth(to_vmf(state))" + in());
        // The closed form, for clean states (finite mean of length in (0, 1), positive weight:
        // the state sanitizer keeps those unchanged).
        const double r = adv::len3(s.mean);
        if (adv::fin3(s.mean) && r > 1e-3 && r < 0.999 && std::isfinite(s.weight) && s.weight > 0.0f && smooths &&
            p.vmf_alpha >= 1e-30f && p.vmf_alpha < 1e7f)
        {
            const double k = r * (3.0 - r * r) / ((1.0 - r) * (1.0 + r));
            const double a = double(p.vmf_alpha);
            const double ks = a * k / (a + k);
            const double rel = std::fabs(double(got.sharpness) - ks) / ks;
            // Float rounds r by ~2^-24 relative; the fit's relative condition number in r is about
            // 2 / (1 - r) and the smoothing multiplies it by alpha / (alpha + k).
            const double tol = 2e-5 + 2.0 * 1.2e-7 / (1.0 - r) * a / (a + k);
            worst_rel = std::max(worst_rel, rel / tol);
            ADV_EXPECT(f, rel <= tol, adv::fmt(" closed form %.9g, rel %.3g", ks, rel) + in());
            const double dot = (double(got.axis.x) * s.mean.x + double(got.axis.y) * s.mean.y + double(got.axis.z) * s.mean.z) / r;
            ADV_EXPECT(f, dot >= 1.0 - 1e-6, adv::fmt(" axis off the mean: cos %.9g", dot) + in());
        }
    }
    std::printf("[adversarial] pdfsim_comparison_lobe: worst error against the double closed form, in units of its tolerance: %.3g\n", worst_rel);
    f.report();
}

// "Exact, or the large-sharpness form when p.large_sharpness_approx != 0. In [0, 1]": the value is
// that function's, it is in [0, 1] for any lobes and params, identical lobes give exactly 1, and
// it is symmetric in the two lobes (to rounding: kd + ka + kb is summed in another order).
TEST_CASE("adversarial: pdfsim_comparison_similarity", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0703);
    Failures f("pdfsim_comparison_similarity");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimVmf a = adv::any_vmf(rng), b = adv::any_vmf(rng);
        if (i % 5 == 0) b = a;
        if (i % 7 == 0) b.axis = -a.axis;
        PdfsimParams p = params(rng);
        ++f.inputs;
        const float s = pdfsim_comparison_similarity(a, b, p);
        auto in = [&] { return " a=" + hx(a) + " b=" + hx(b) + adv::fmt(" approx=%u", p.large_sharpness_approx) + " got=" + hx(s); };
        ADV_EXPECT(f, adv::in01(s), "outside [0, 1]" + in());
        const float want = p.large_sharpness_approx != 0u ? pdfsim_vmf_similarity_large_sharpness(a, b) : pdfsim_vmf_similarity(a, b);
        ADV_EXPECT(f, adv::same_bits(s, want), "not the selected similarity " + hx(want) + in());
        const float sw = pdfsim_comparison_similarity(b, a, p);
        ADV_EXPECT(f, std::fabs(double(s) - double(sw)) <= 1e-6 + 1e-5 * double(s), "not symmetric " + hx(sw) + in());
        if (adv::same_bits3(a.axis, b.axis) && adv::same_bits(a.sharpness, b.sharpness))
            ADV_EXPECT(f, s == 1.0f, "identical lobes not exactly 1" + in());
    }
    f.report();
}

// "The acceptance weight of neighbour b for pixel a under p.heuristic, with both comparison lobes
// supplied (read only when pdfsim_heuristic_uses_lobes(p)). An unknown heuristic value accepts
// (weight 1). In [0, 1]." Checked for any surfaces, lobe states, supplied lobes and params:
//  - the weight is in [0, 1]; NONE and unknown heuristics give 1; GEOMETRIC..LIN give 0 or 1;
//  - without lobe heuristics the supplied lobes are not read (garbage lobes give the weight that
//    uniform lobes give, bit for bit);
//  - with the lobes pdfsim_comparison_lobe fits, it is pdfsim_acceptance (bit for bit);
//  - SIMILARITY is pdfsim_comparison_acceptance of the supplied lobes (bit for bit; that function
//    has its own test below).
TEST_CASE("adversarial: pdfsim_acceptance_with_lobes", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0704);
    Failures f("pdfsim_acceptance_with_lobes");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimNeighborInfo na, nb;
        na.surface = adv::any_surface_info(rng);
        nb.surface = (i % 5 == 0) ? na.surface : adv::any_surface_info(rng);
        na.lobe = lobe_state(rng);
        nb.lobe = (i % 4 == 0) ? na.lobe : lobe_state(rng);
        na.reservoir_m = adv::any_float(rng);
        nb.reservoir_m = adv::any_float(rng);
        na.connection_length = adv::any_float(rng);
        nb.connection_length = (i % 2 == 0) ? adv::log_range(rng, -10, 10) : adv::any_float(rng);
        PdfsimParams p = params(rng);
        PdfsimVmf la = adv::any_vmf(rng), lb = adv::any_vmf(rng);
        if (i % 3 == 0)
        {
            la = pdfsim_comparison_lobe(na.lobe, p);
            lb = pdfsim_comparison_lobe(nb.lobe, p);
        }
        ++f.inputs;
        const float w = pdfsim_acceptance_with_lobes(na, nb, la, lb, p);
        auto in = [&] {
            return " a={" + hx(na.surface) + hx(na.lobe) + " m=" + hx(na.reservoir_m) + "} b={" + hx(nb.surface) + hx(nb.lobe) +
                   " m=" + hx(nb.reservoir_m) + " len=" + hx(nb.connection_length) + "} la=" + hx(la) + " lb=" + hx(lb) + " " + hx(p) +
                   " got=" + hx(w);
        };
        ADV_EXPECT(f, adv::in01(w), "outside [0, 1]" + in());
        const std::uint32_t h = p.heuristic;
        if (h == PDFSIM_HEURISTIC_NONE || h > PDFSIM_HEURISTIC_HYBRID) ADV_EXPECT(f, w == 1.0f, "NONE / unknown must accept" + in());
        if (h >= PDFSIM_HEURISTIC_GEOMETRIC && h <= PDFSIM_HEURISTIC_LIN) ADV_EXPECT(f, is01(w), "geometric family not 0/1" + in());
        if (!pdfsim_heuristic_uses_lobes(p))
        {
            const float wu = pdfsim_acceptance_with_lobes(na, nb, pdfsim_vmf_uniform(), pdfsim_vmf_uniform(), p);
            ADV_EXPECT(f, adv::same_bits(w, wu), "read the lobes without a lobe heuristic: uniform lobes give " + hx(wu) + in());
        }
        else if (i % 3 == 0)
        {
            const float wa = pdfsim_acceptance(na, nb, p);
            ADV_EXPECT(f, adv::same_bits(w, wa), "fitted lobes differ from pdfsim_acceptance " + hx(wa) + in());
        }
        if (h == PDFSIM_HEURISTIC_SIMILARITY)
            ADV_EXPECT(f, adv::same_bits(w, pdfsim_comparison_acceptance(la, lb, p)),
                       "SIMILARITY is not pdfsim_comparison_acceptance of the supplied lobes" + in());
    }
    f.report();
}

// pdfsim_comparison_acceptance: "pdfsim_vmf_acceptance of pdfsim_comparison_similarity under p
// (S^beta, or hard) ... The axes are trusted to be unit ... Any input gives a value in [0, 1]." For
// any lobes and params: in [0, 1] (0 or 1 in hard mode); the large-sharpness option is exactly the
// two-step form; for unit axes (what pdfsim_comparison_lobe makes) the exact form's soft weight
// matches exp(beta log S) in double (matches_power), and the hard weight agrees with the double
// soft weight's side of the threshold except within that same rounding bound of it.
TEST_CASE("adversarial: pdfsim_comparison_acceptance", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0707);
    Failures f("pdfsim_comparison_acceptance");
    double worst = 0.0;
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimParams p = params(rng);
        PdfsimVmf a = adv::any_vmf(rng), b = adv::any_vmf(rng);
        const bool unit = i % 2 == 0;
        if (unit)
        {
            a = pdfsim_comparison_lobe(lobe_state(rng), p);
            b = (i % 8 == 0) ? a : pdfsim_comparison_lobe(lobe_state(rng), p);
            if (i % 6 == 0) b.axis = adv::unit_vec3(rng);
        }
        ++f.inputs;
        const float w = pdfsim_comparison_acceptance(a, b, p);
        auto in = [&] { return " a=" + hx(a) + " b=" + hx(b) + " " + hx(p) + " got=" + hx(w); };
        const bool hard = p.acceptance == PDFSIM_ACCEPTANCE_HARD;
        ADV_EXPECT(f, adv::in01(w), "outside [0, 1]" + in());
        if (hard) ADV_EXPECT(f, is01(w), "hard mode not 0/1" + in());
        if (p.large_sharpness_approx != 0u)
        {
            const float two = pdfsim_vmf_acceptance(pdfsim_vmf_similarity_large_sharpness(a, b), p.vmf_beta, hard, p.hard_threshold);
            ADV_EXPECT(f, adv::same_bits(w, two), "approx not the two-step form " + hx(two) + in());
            continue;
        }
        if (!unit) continue;
        const double log_s = log_similarity(a, b);
        if (!hard)
        {
            ADV_EXPECT(f, matches_power(w, log_s, p.vmf_beta), adv::fmt(" double log S %.9g", log_s) + in());
            const double want = std::exp(effective_beta(p.vmf_beta) * log_s);
            if (std::fabs(double(w) - want) > 1e-6 && w > 0.0f && want > 0.0)
                worst = std::max(worst, std::fabs(std::log(double(w)) - effective_beta(p.vmf_beta) * log_s) /
                                            (effective_beta(p.vmf_beta) * (std::fabs(log_s) + 1.0)));
        }
        else
        {
            const double thr = std::isfinite(p.hard_threshold) ? double(p.hard_threshold) : 0.5;
            const double b_eff = effective_beta(p.vmf_beta);
            const double soft_log = b_eff * log_s;
            const double bound = b_eff * kLogTol * (std::fabs(log_s) + 1.0) + 1e-6;
            // Weights at or below e^PDFSIM_MIN_LOG_ACCEPTANCE are 0 (no denormals, same on every GPU).
            const bool above = soft_log > double(PDFSIM_MIN_LOG_ACCEPTANCE) && std::exp(soft_log) > thr;
            const bool near = bound >= 30.0 || (thr > 0.0 && std::fabs(soft_log - std::log(thr)) <= bound) ||
                              std::fabs(soft_log - double(PDFSIM_MIN_LOG_ACCEPTANCE)) <= bound ||
                              (thr <= 0.0 && soft_log <= std::log(1e-30));
            if (!near) ADV_EXPECT(f, w == (above ? 1.0f : 0.0f), adv::fmt(" double soft log %.9g, threshold %.9g", soft_log, thr) + in());
        }
    }
    std::printf("[adversarial] pdfsim_comparison_acceptance: worst |log w - beta log S| / (beta (|log S| + 1)) %.3g (bound %.3g)\n",
                worst, kLogTol);
    f.report();
}

// "The reservoir with every field forced into its documented range: W, M, target and weight_sum
// finite and >= 0 (M <= PDFSIM_RESERVOIR_MAX_M), light_uv in [0, 1]^2, and W = 0 when there is no
// sample." Also: the light id is kept, the result is a fixed point (sanitizing twice changes
// nothing), and a reservoir already in range (W below FLT_MAX) comes back unchanged, bit for bit.
TEST_CASE("adversarial: pdfsim_reservoir_sanitize", "[adversarial][reservoir]")
{
    adv::Rng rng(0xad0705);
    Failures f("pdfsim_reservoir_sanitize");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        const bool valid = i % 3 == 0;
        PdfsimReservoir r = valid ? adv::valid_reservoir(rng) : adv::garbage_reservoir(rng);
        ++f.inputs;
        const PdfsimReservoir o = pdfsim_reservoir_sanitize(r);
        auto in = [&] { return " in=" + hx(r) + " out=" + hx(o); };
        ADV_EXPECT(f, adv::in01(o.light_uv.x) && adv::in01(o.light_uv.y), "uv outside [0, 1]^2" + in());
        ADV_EXPECT(f, adv::nonneg(o.target) && adv::nonneg(o.weight_sum) && adv::nonneg(o.W), "negative or non-finite" + in());
        ADV_EXPECT(f, o.W < FLT_MAX, "W = FLT_MAX kept" + in());
        ADV_EXPECT(f, adv::in_range(o.M, 0.0f, PDFSIM_RESERVOIR_MAX_M), "M out of range" + in());
        ADV_EXPECT(f, o.light_id == r.light_id, "light id changed" + in());
        if (r.light_id == PDFSIM_INVALID_LIGHT) ADV_EXPECT(f, o.W == 0.0f, "empty reservoir with W > 0" + in());
        const PdfsimReservoir o2 = pdfsim_reservoir_sanitize(o);
        ADV_EXPECT(f,
                   o2.light_id == o.light_id && adv::same_bits(o2.light_uv.x, o.light_uv.x) &&
                       adv::same_bits(o2.light_uv.y, o.light_uv.y) && adv::same_bits(o2.target, o.target) &&
                       adv::same_bits(o2.weight_sum, o.weight_sum) && adv::same_bits(o2.W, o.W) && adv::same_bits(o2.M, o.M),
                   "not idempotent: " + hx(o2) + in());
        // Values in range come back unchanged (-0 may become +0: compare values, not bits).
        if (valid && r.W < FLT_MAX)
            ADV_EXPECT(f,
                       o.light_uv.x == r.light_uv.x && o.light_uv.y == r.light_uv.y && o.target == r.target &&
                           o.weight_sum == r.weight_sum && o.W == r.W && o.M == r.M,
                       "changed a reservoir that was in range" + in());
    }
    f.report();
}

// "The clamped sharpnesses, kd = |ka mu_a + kb mu_b| and the exponent kd - ka - kb <= 0, in
// [-2 max(ka, kb), 0]": ka, kb are pdfsim_vmf_clamp_sharpness of the inputs; kd and the exponent
// are finite, within the triangle bounds |ka - kb| <= kd <= ka + kb, match the double
// computation at the axes as normalized (kd as a vector length in double; the exponent as
// kd - ka - kb in double where that does not cancel, else -2 ka kb (1 - cos) / (kd + ka + kb)),
// and the pair is symmetric.
TEST_CASE("adversarial: pdfsim_vmf_pair", "[adversarial][vmf]")
{
    adv::Rng rng(0xad0706);
    Failures f("pdfsim_vmf_pair");
    double worst_kd = 0.0, worst_e = 0.0;
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimVmf a = adv::any_vmf(rng), b = adv::any_vmf(rng);
        if (i % 5 == 0) b.axis = a.axis;
        if (i % 7 == 0) b.axis = -a.axis;
        ++f.inputs;
        const PdfsimVmfPair q = pdfsim_vmf_pair(a, b);
        auto in = [&] {
            return " a=" + hx(a) + " b=" + hx(b) + " ka=" + hx(q.ka) + " kb=" + hx(q.kb) + " kd=" + hx(q.kd) + " exp=" + hx(q.exponent);
        };
        ADV_EXPECT(f, adv::same_bits(q.ka, pdfsim_vmf_clamp_sharpness(a.sharpness)), "ka not the clamped sharpness" + in());
        ADV_EXPECT(f, adv::same_bits(q.kb, pdfsim_vmf_clamp_sharpness(b.sharpness)), "kb not the clamped sharpness" + in());
        ADV_EXPECT(f, adv::fin(q.kd) && adv::fin(q.exponent), "not finite" + in());
        const double ka = q.ka, kb = q.kb, kmax = std::max(ka, kb);
        const double slack = 1e-6 * (ka + kb);
        ADV_EXPECT(f, double(q.kd) >= std::fabs(ka - kb) - slack - 2.2e-19 && double(q.kd) <= ka + kb + slack + 2.2e-19,
                   "kd outside |ka-kb|..ka+kb" + in());
        ADV_EXPECT(f, q.exponent <= 0.0f && double(q.exponent) >= -2.0 * kmax * (1.0 + 1e-6), "exponent outside [-2 max k, 0]" + in());
        const PdfsimVmfPair s = pdfsim_vmf_pair(b, a);
        ADV_EXPECT(f, adv::same_bits(s.ka, q.kb) && adv::same_bits(s.kb, q.ka), "not symmetric (ka, kb)" + in());
        ADV_EXPECT(f, std::fabs(double(s.kd) - double(q.kd)) <= slack + 2.2e-19, "not symmetric (kd)" + in());
        ADV_EXPECT(f, std::fabs(double(s.exponent) - double(q.exponent)) <= 1e-6 * std::fabs(double(q.exponent)) + 1e-9,
                   "not symmetric (exponent)" + in());
        // Double reference at the axes as the SDK normalizes them (pdfsim_safe_normalize is tested
        // in adv_math_packing.cpp).
        const pdfsim_float3 ma = pdfsim_safe_normalize(a.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
        const pdfsim_float3 mb = pdfsim_safe_normalize(b.axis, pdfsim_float3(0.0f, 0.0f, 1.0f));
        const double vx = ka * ma.x + kb * mb.x, vy = ka * ma.y + kb * mb.y, vz = ka * ma.z + kb * mb.z;
        const double kd = std::sqrt(vx * vx + vy * vy + vz * vz);
        const double dx = double(ma.x) - mb.x, dy = double(ma.y) - mb.y, dz = double(ma.z) - mb.z;
        const double omc = 0.5 * (dx * dx + dy * dy + dz * dz);
        const double sum = kd + ka + kb;
        const double e = sum > 0.0 ? -2.0 * ka * kb * omc / sum : 0.0;
        // float: kd to a few ulps of ka + kb (a length of a sum); the exponent to a few ulps of
        // itself plus the rounding of the axes' components (1 - cos carries 2^-24 |mu_a - mu_b|),
        // and to 1e-9 absolute: the exponent is only ever used as exp(exponent), where 1e-9 is
        // below one float ulp (below-1e-19 sharpnesses round kd to nothing, see tol_kd).
        // Below 1.08e-19 (sqrt(FLT_MIN)) the squared components of the sum underflow, so kd of
        // such lobes may come out as 0: allowed as an absolute 2.2e-19 (no formula uses kd there).
        const double tol_kd = 4e-7 * (ka + kb) + 2.2e-19;
        const double tol_e = 2e-6 * std::fabs(e) + 4.0 * ka * kb / std::max(sum, 1e-300) * 1.2e-7 * std::sqrt(2.0 * omc) + 1e-9;
        const double dkd = std::fabs(double(q.kd) - kd), de = std::fabs(double(q.exponent) - e);
        if (ka + kb > 0.0) worst_kd = std::max(worst_kd, dkd / (ka + kb));
        worst_e = std::max(worst_e, de / tol_e);
        ADV_EXPECT(f, dkd <= tol_kd, adv::fmt(" kd: double %.9g", kd) + in());
        ADV_EXPECT(f, de <= tol_e, adv::fmt(" exponent: double %.9g", e) + in());
    }
    std::printf("[adversarial] pdfsim_vmf_pair: worst |kd - double| / (ka + kb) %.3g, worst exponent error in units of its tolerance %.3g\n",
                worst_kd, worst_e);
    f.report();
}
