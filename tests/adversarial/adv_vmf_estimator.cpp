// Adversarial inputs into vmf.h and direction_estimator.h: every public function gets >= 10^6
// random and edge-case inputs and every output is checked against its contract comment.
#include "adv_common.hpp"

#include <algorithm>

using namespace pdfsim;
using adv::hx;
using adv::Failures;

namespace {

const std::uint64_t kN = adv::count(1000000);
constexpr float kMaxK = PDFSIM_VMF_MAX_SHARPNESS;

bool valid_vmf(const PdfsimVmf& l) { return adv::is_unit(l.axis) && adv::in_range(l.sharpness, 0.0f, kMaxK); }

// The documented range of a lobe state (direction_estimator.h): |mean| <= 1 (float rounding
// allowed), weight in [0, PDFSIM_LOBE_MAX_WEIGHT], count in [0, PDFSIM_LOBE_MAX_COUNT], and
// mean = 0 whenever weight = 0.
std::string lobe_problem(const PdfsimLobeState& s)
{
    if (!adv::fin3(s.mean)) return "mean not finite";
    if (adv::len3(s.mean) > 1.0 + 1e-6) return adv::fmt("|mean| = %.9g > 1", adv::len3(s.mean));
    if (!adv::in_range(s.weight, 0.0f, PDFSIM_LOBE_MAX_WEIGHT)) return "weight out of [0, 4e9]";
    if (!adv::in_range(s.count, 0.0f, PDFSIM_LOBE_MAX_COUNT)) return "count out of [0, 31.75]";
    if (!(s.weight > 0.0f) && !adv::is_zero3(s.mean)) return "weight 0 but mean != 0";
    return std::string();
}

double ref_a(double k)
{
    k = std::min(std::max(k, 0.0), 4.0e6);
    return k == 0.0 ? 0.5 : k / (-std::expm1(-2.0 * k));
}
double ref_mean_cosine(double k)
{
    if (k < 1e-3) return k / 3.0 - k * k * k / 45.0;
    return 1.0 / std::tanh(k) - 1.0 / k;
}

}  // namespace

TEST_CASE("adversarial: vmf.h construction and normalization", "[adversarial][vmf]")
{
    adv::Rng rng(0xad0101);
    Failures f_cs("pdfsim_vmf_clamp_sharpness"), f_mk("pdfsim_vmf_make"), f_a("pdfsim_vmf_a"),
        f_ln("pdfsim_vmf_log_normalization"), f_no("pdfsim_vmf_normalization"), f_omc("pdfsim_one_minus_cos"),
        f_ev("pdfsim_vmf_eval"), f_mc("pdfsim_vmf_mean_cosine");
    double worst_a = 0.0, worst_mc = 0.0;
    float worst_mc_k = 0.0f;
    PdfsimVmf uni = pdfsim_vmf_uniform();
    CHECK(uni.sharpness == 0.0f);
    CHECK((uni.axis.x == 0.0f && uni.axis.y == 0.0f && uni.axis.z == 1.0f));
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        float k = adv::any_float(rng);
        if (i % 4 == 0) k = adv::log_range(rng, -30, 23);

        ++f_cs.inputs;
        float kc = pdfsim_vmf_clamp_sharpness(k);
        float want = std::isnan(k) ? 0.0f : std::min(std::max(k, 0.0f), kMaxK);
        ADV_EXPECT(f_cs, adv::in_range(kc, 0.0f, kMaxK) && kc == want, "k=" + hx(k) + " got=" + hx(kc));

        ++f_mk.inputs;
        pdfsim_float3 axis = adv::any_vec3(rng);
        PdfsimVmf l = pdfsim_vmf_make(axis, k);
        ADV_EXPECT(f_mk, valid_vmf(l), "axis=" + hx(axis) + " k=" + hx(k) + " got=" + hx(l));
        if (!adv::fin3(axis) || adv::is_zero3(axis))
            ADV_EXPECT(f_mk, l.sharpness == 0.0f && l.axis.x == 0.0f && l.axis.y == 0.0f && l.axis.z == 1.0f,
                       "axis=" + hx(axis) + " k=" + hx(k) + " got=" + hx(l));

        ++f_a.inputs;
        float kk = (i % 2 == 0) ? k : adv::log_range(rng, -30, 22.5);
        float a = pdfsim_vmf_a(kk);
        ADV_EXPECT(f_a, adv::in_range(a, 0.5f, 4.0e6f * (1.0f + 1e-6f)), "k=" + hx(kk) + " got=" + hx(a));
        double kref = std::isnan(kk) ? 0.0 : double(kk);
        double ar = ref_a(kref);
        double rel_a = std::fabs(a - ar) / ar;
        worst_a = std::max(worst_a, rel_a);
        ADV_EXPECT(f_a, rel_a <= 1e-6, "k=" + hx(kk) + " got=" + hx(a) + adv::fmt(" want=%.9g", ar));

        ++f_ln.inputs;
        float ln = pdfsim_vmf_log_normalization(k);
        double kr = double(kc);
        double lref = std::log(ref_a(kr)) - kr - std::log(2.0 * M_PI);
        ADV_EXPECT(f_ln, std::isfinite(ln) && std::fabs(ln - lref) <= 1e-6 * std::max(1.0, std::fabs(lref)),
                   "k=" + hx(k) + " got=" + hx(ln) + adv::fmt(" want=%.9g", lref));

        ++f_no.inputs;
        float no = pdfsim_vmf_normalization(k);
        double nref = ref_a(kr) * std::exp(-kr) / (2.0 * M_PI);
        ADV_EXPECT(f_no, adv::in_range(no, 0.0f, float(1.0 / (4.0 * M_PI)) * (1.0f + 1e-6f)), "k=" + hx(k) + " got=" + hx(no));
        if (nref > 1e-30)
            ADV_EXPECT(f_no, std::fabs(no - nref) <= 1e-5 * nref * std::max(1.0, kr * 1e-2),
                       "k=" + hx(k) + " got=" + hx(no) + adv::fmt(" want=%.9g", nref));

        ++f_omc.inputs;
        pdfsim_float3 u1 = adv::unit_vec3(rng), u2 = adv::unit_vec3(rng);
        if (i % 5 == 0) u2 = u1;
        if (i % 5 == 1) u2 = -u1;
        float omc = pdfsim_one_minus_cos(u1, u2);
        ADV_EXPECT(f_omc, adv::in_range(omc, 0.0f, 2.0f + 2e-6f), "a=" + hx(u1) + " b=" + hx(u2) + " got=" + hx(omc));

        ++f_ev.inputs;
        PdfsimVmf lobe;
        lobe.axis = adv::any_vec3(rng);
        lobe.sharpness = adv::any_float(rng);
        pdfsim_float3 w = adv::any_vec3(rng);
        float ev = pdfsim_vmf_eval(lobe, w);
        ADV_EXPECT(f_ev, adv::in_range(ev, 0.0f, float(4.0e6 / (2.0 * M_PI)) * 1.00001f),
                   "lobe=" + hx(lobe) + " w=" + hx(w) + " got=" + hx(ev));

        ++f_mc.inputs;
        float mc = pdfsim_vmf_mean_cosine(k);
        ADV_EXPECT(f_mc, std::isfinite(mc) && mc >= 0.0f && mc < 1.0f, "k=" + hx(k) + " got=" + hx(mc));
        double mref = ref_mean_cosine(kr);
        if (kr >= 1e-30 && std::fabs(mc - mref) / mref > worst_mc)
        {
            worst_mc = std::fabs(mc - mref) / mref;
            worst_mc_k = kc;
        }
    }
    std::printf("[adversarial] vmf_a max relative error %.3g; mean_cosine max relative error %.3g at k = %.9g (not asserted)\n",
                worst_a, worst_mc, double(worst_mc_k));
    f_cs.report();
    f_mk.report();
    f_a.report();
    f_ln.report();
    f_no.report();
    f_omc.report();
    f_ev.report();
    f_mc.report();
}

// vmf_make: "the axis is normalized (zero or non-finite axis gives +z with sharpness 0)". A
// lobe that keeps its sharpness must point along the given axis, not along the fallback.
TEST_CASE("adversarial: vmf_make keeps the axis of every lobe it does not make uniform", "[adversarial][vmf]")
{
    adv::Rng rng(0xad0102);
    Failures f("pdfsim_vmf_make (tiny axis)");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        pdfsim_float3 u = adv::unit_vec3(rng);
        pdfsim_float3 axis = u * adv::log_range(rng, -149, -80);
        float k = float(1.0 + 99.0 * rng.uniform());
        if (!adv::fin3(axis) || adv::is_zero3(axis)) continue;
        ++f.inputs;
        PdfsimVmf l = pdfsim_vmf_make(axis, k);
        double len = adv::len3(axis);
        double e = std::fabs(l.axis.x - axis.x / len) + std::fabs(l.axis.y - axis.y / len) + std::fabs(l.axis.z - axis.z / len);
        ADV_EXPECT(f, l.sharpness == 0.0f || e <= 1e-5, "axis=" + hx(axis) + " k=" + hx(k) + " got=" + hx(l));
    }
    f.report();
}

TEST_CASE("adversarial: vmf.h fit, similarity, smoothing, acceptance, sampling", "[adversarial][vmf]")
{
    adv::Rng rng(0xad0103);
    Failures f_sm("pdfsim_vmf_sharpness_from_mean_length"), f_md("pdfsim_vmf_from_mean_direction"),
        f_pi("pdfsim_vmf_product_integral"), f_s("pdfsim_vmf_similarity"), f_sl("pdfsim_vmf_similarity_large_sharpness"),
        f_smooth("pdfsim_vmf_smooth"), f_acc("pdfsim_vmf_acceptance"), f_smp("pdfsim_vmf_sample");
    auto check_sm = [&](float r) {
        ++f_sm.inputs;
        float k = pdfsim_vmf_sharpness_from_mean_length(r);
        ADV_EXPECT(f_sm, adv::in_range(k, 0.0f, kMaxK), "r=" + hx(r) + " got=" + hx(k));
    };
    // Every float in [0.99, 1] (where the fit reaches PDFSIM_VMF_MAX_SHARPNESS) and just above 1.
    for (std::uint32_t b = adv::fbits(0.99f); b <= adv::fbits(1.0f) + 64u; ++b) check_sm(adv::bitsf(b));
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        float r = (i % 2 == 0) ? adv::any_float(rng) : float(rng.uniform());
        check_sm(r);

        ++f_md.inputs;
        pdfsim_float3 v = adv::any_vec3(rng);
        if (i % 3 == 0) v = adv::unit_vec3(rng) * float(rng.uniform());
        PdfsimVmf m = pdfsim_vmf_from_mean_direction(v);
        ADV_EXPECT(f_md, valid_vmf(m), "v=" + hx(v) + " got=" + hx(m));

        PdfsimVmf a = adv::any_vmf(rng), b = adv::any_vmf(rng);
        if (i % 7 == 0) b = a;
        if (i % 7 == 1) b.axis = -a.axis;

        ++f_pi.inputs;
        float pi = pdfsim_vmf_product_integral(a, b);
        ADV_EXPECT(f_pi, adv::nonneg(pi), "a=" + hx(a) + " b=" + hx(b) + " got=" + hx(pi));

        ++f_s.inputs;
        float s = pdfsim_vmf_similarity(a, b);
        float s2 = pdfsim_vmf_similarity(b, a);
        ADV_EXPECT(f_s, adv::in01(s), "a=" + hx(a) + " b=" + hx(b) + " got=" + hx(s));
        ADV_EXPECT(f_s, std::fabs(s - s2) <= 1e-5f, "a=" + hx(a) + " b=" + hx(b) + " S(a,b)=" + hx(s) + " S(b,a)=" + hx(s2));
        PdfsimVmf va = pdfsim_vmf_make(a.axis, a.sharpness);
        float self = pdfsim_vmf_similarity(va, va);
        ADV_EXPECT(f_s, std::fabs(self - 1.0f) <= 1e-5f, "a=" + hx(va) + " S(a,a)=" + hx(self));

        ++f_sl.inputs;
        float sl = pdfsim_vmf_similarity_large_sharpness(a, b);
        ADV_EXPECT(f_sl, adv::in01(sl), "a=" + hx(a) + " b=" + hx(b) + " got=" + hx(sl));

        ++f_smooth.inputs;
        float alpha = adv::any_float(rng);
        if (i % 5 == 0) alpha = adv::log_range(rng, 60, 127.9);  // huge finite alpha: smoothing ~ off
        PdfsimVmf sm = pdfsim_vmf_smooth(a, alpha);
        ADV_EXPECT(f_smooth, valid_vmf(sm), "lobe=" + hx(a) + " alpha=" + hx(alpha) + " got=" + hx(sm));
        ADV_EXPECT(f_smooth, !(sm.sharpness > pdfsim_vmf_clamp_sharpness(a.sharpness) * (1.0f + 1e-6f)),
                   "lobe=" + hx(a) + " alpha=" + hx(alpha) + " got=" + hx(sm) + " (smoothing widens)");

        ++f_acc.inputs;
        float sx = (i % 2 == 0) ? adv::any_float(rng) : float(rng.uniform());
        float beta = adv::any_float(rng);
        float thr = adv::any_float(rng);
        bool hard = rng.coin();
        float acc = pdfsim_vmf_acceptance(sx, beta, hard, thr);
        ADV_EXPECT(f_acc, adv::in01(acc), "s=" + hx(sx) + " beta=" + hx(beta) + " thr=" + hx(thr) + " got=" + hx(acc));
        if (hard) ADV_EXPECT(f_acc, acc == 0.0f || acc == 1.0f, "hard s=" + hx(sx) + " got=" + hx(acc));

        ++f_smp.inputs;
        pdfsim_float2 u = adv::any_vec2(rng);
        pdfsim_float3 d = pdfsim_vmf_sample(a, u);
        ADV_EXPECT(f_smp, adv::is_unit(d), "lobe=" + hx(a) + " u=" + hx(u) + " got=" + hx(d));
    }
    f_sm.report();
    f_md.report();
    f_pi.report();
    f_s.report();
    f_sl.report();
    f_smooth.report();
    f_acc.report();
    f_smp.report();
}

// The sampler's distribution: the mean cosine of its samples is coth k - 1/k.
TEST_CASE("adversarial: vmf_sample mean cosine matches the lobe", "[adversarial][vmf]")
{
    adv::Rng rng(0xad0104);
    const float ks[] = {0.0f, 1e-6f, 9.9e-5f, 1e-4f, 1e-3f, 0.01f, 0.5f, 3.0f, 30.0f, 1e4f, 1e6f, 1e30f};
    const std::uint64_t n = adv::count(200000);
    for (float k : ks)
    {
        PdfsimVmf l = pdfsim_vmf_make(adv::unit_vec3(rng), k);
        double sum = 0.0;
        for (std::uint64_t i = 0; i < n; ++i)
        {
            pdfsim_float3 d = pdfsim_vmf_sample(l, pdfsim_float2(float(rng.uniform()), float(rng.uniform())));
            sum += double(d.x) * l.axis.x + double(d.y) * l.axis.y + double(d.z) * l.axis.z;
        }
        double mean = sum / double(n);
        double want = ref_mean_cosine(double(pdfsim_vmf_clamp_sharpness(k)));
        double sigma = std::sqrt((1.0 - want * want) / double(n)) + 1e-6;
        INFO("k = " << k << " mean cosine " << mean << " want " << want);
        CHECK(std::fabs(mean - want) <= 6.0 * sigma);
    }
}

TEST_CASE("adversarial: direction_estimator.h states", "[adversarial][estimator]")
{
    adv::Rng rng(0xad0105);
    Failures f_san("pdfsim_lobe_state_sanitize"), f_up("pdfsim_lobe_state_update"), f_ml("pdfsim_moving_light_factor"),
        f_red("pdfsim_lobe_state_reduce"), f_tv("pdfsim_lobe_state_to_vmf");
    PdfsimLobeState r0 = pdfsim_lobe_state_reset();
    CHECK(lobe_problem(r0).empty());
    CHECK(adv::is_zero3(r0.mean));
    CHECK(r0.weight == 0.0f);
    CHECK(r0.count == 0.0f);
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimLobeState s = adv::garbage_lobe(rng);

        ++f_san.inputs;
        PdfsimLobeState ss = pdfsim_lobe_state_sanitize(s);
        std::string pr = lobe_problem(ss);
        ADV_EXPECT(f_san, pr.empty(), pr + " s=" + hx(s) + " got=" + hx(ss));

        ++f_up.inputs;
        pdfsim_float3 dir = (i % 2 == 0) ? adv::unit_vec3(rng) : adv::any_vec3(rng);
        float w = (i % 3 == 0) ? adv::log_range(rng, -40, 40) : adv::any_float(rng);
        float cap = (i % 2 == 0) ? adv::any_float(rng) : float(1.0 + 30.0 * rng.uniform());
        PdfsimLobeState u = s;
        pdfsim_lobe_state_update(u, dir, w, cap);
        pr = lobe_problem(u);
        auto in1 = [&] { return std::string(" s=" + hx(s) + " dir=" + hx(dir) + " w=" + hx(w) + " cap=" + hx(cap) + " got=" + hx(u)); };
        ADV_EXPECT(f_up, pr.empty(), pr + in1());
        float c = pdfsim_clamp_finite(cap, 1.0f, PDFSIM_LOBE_MAX_COUNT - 1.0f);
        ADV_EXPECT(f_up, u.count >= 1.0f && u.count <= std::max(c, 0.0f) + 1.0f, "count out of [1, cap + 1]" + in1());
        if (adv::is_unit(dir) && pdfsim_sanitize_weight(w) > 0.0f)
        {
            // The mean moves towards the new direction (a convex combination).
            pdfsim_float3 m0 = ss.mean;
            double d0 = adv::len3(m0 - dir), d1 = adv::len3(u.mean - dir);
            ADV_EXPECT(f_up, d1 <= d0 + 1e-6, "mean moved away from dir" + in1());
            ADV_EXPECT(f_up, u.weight > 0.0f, "weight 0 after a positive sample" + in1());
        }
        if (pdfsim_sanitize_weight(w) == 0.0f)
        {
            // No sample: the mean stays, unless shortening the history to `cap` frames scaled
            // its weight down to 0 (then the mean is 0 by the state's invariant).
            float wcap = ss.count > c ? ss.weight * (c / ss.count) : ss.weight;
            pdfsim_float3 want = wcap > 0.0f ? ss.mean : pdfsim_float3(0.0f);
            ADV_EXPECT(f_up, adv::len3(u.mean - want) <= 1e-6, "zero weight changed the mean" + in1());
        }

        ++f_ml.inputs;
        pdfsim_float3 b1 = adv::any_vec3(rng), b2 = (i % 4 == 0) ? b1 : adv::any_vec3(rng);
        float lambda = (i % 2 == 0) ? adv::any_float(rng) : adv::log_range(rng, -10, 40);
        float mf = pdfsim_moving_light_factor(b1, b2, lambda);
        ADV_EXPECT(f_ml, adv::in01(mf), "a=" + hx(b1) + " b=" + hx(b2) + " lambda=" + hx(lambda) + " got=" + hx(mf));
        if (!(std::isfinite(lambda) && lambda > 0.0f) || adv::same_bits3(b1, b2))
            ADV_EXPECT(f_ml, mf == 1.0f, "a=" + hx(b1) + " b=" + hx(b2) + " lambda=" + hx(lambda) + " got=" + hx(mf));

        ++f_red.inputs;
        float fac = (i % 2 == 0) ? adv::any_float(rng) : float(rng.uniform());
        PdfsimLobeState rd = s;
        pdfsim_lobe_state_reduce(rd, fac);
        pr = lobe_problem(rd);
        ADV_EXPECT(f_red, pr.empty(), pr + " s=" + hx(s) + " factor=" + hx(fac) + " got=" + hx(rd));
        ADV_EXPECT(f_red, rd.count <= ss.count && rd.weight <= ss.weight, " s=" + hx(s) + " factor=" + hx(fac) + " got=" + hx(rd));

        ++f_tv.inputs;
        PdfsimVmf tv = pdfsim_lobe_state_to_vmf(s);
        ADV_EXPECT(f_tv, valid_vmf(tv), "s=" + hx(s) + " got=" + hx(tv));
    }
    f_san.report();
    f_up.report();
    f_ml.report();
    f_red.report();
    f_tv.report();
}

TEST_CASE("adversarial: direction_estimator.h packing", "[adversarial][estimator]")
{
    adv::Rng rng(0xad0106);
    Failures f_pw("pdfsim_lobe_pack_weight"), f_uw("pdfsim_lobe_unpack_weight"), f_p("pdfsim_lobe_state_pack8"),
        f_u("pdfsim_lobe_state_unpack8"), f_p4("pdfsim_lobe_state_pack"), f_u4("pdfsim_lobe_state_unpack"),
        f_c4("pdfsim_comparison_lobe_unpack");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        ++f_pw.inputs;
        float w = (i % 2 == 0) ? adv::any_float(rng) : adv::log_range(rng, -35, 35);
        std::uint32_t code = pdfsim_lobe_pack_weight(w);
        float sw = pdfsim_sanitize_weight(w);
        ADV_EXPECT(f_pw, code <= 0x1ffu, "w=" + hx(w) + adv::fmt(" code=%u", code));
        ADV_EXPECT(f_pw, (code == 0u) == (sw == 0.0f), "w=" + hx(w) + adv::fmt(" code=%u", code));
        if (sw > 0.0f)
        {
            float wc = std::min(std::max(sw, PDFSIM_LOBE_MIN_WEIGHT), PDFSIM_LOBE_MAX_WEIGHT);
            float back = pdfsim_lobe_unpack_weight(code);
            ADV_EXPECT(f_pw, std::fabs(double(back) - wc) <= 0.063 * wc,
                       "w=" + hx(w) + adv::fmt(" code=%u", code) + " unpacked=" + hx(back));
        }

        ++f_uw.inputs;
        std::uint32_t cc = (i % 2 == 0) ? adv::any_uint(rng) : rng.below(512);
        float uw = pdfsim_lobe_unpack_weight(cc);
        ADV_EXPECT(f_uw, adv::nonneg(uw) && ((cc & 0x1ffu) == 0u ? uw == 0.0f : uw > 0.0f),
                   adv::fmt("code=0x%08x got=", cc) + hx(uw));
        ADV_EXPECT(f_uw, adv::same_bits(uw, pdfsim_lobe_unpack_weight(cc & 0x1ffu)), adv::fmt("code=0x%08x", cc));

        ++f_p.inputs;
        PdfsimLobeState s = adv::garbage_lobe(rng);
        PdfsimPackedLobeState8 pk = pdfsim_lobe_state_pack8(s);
        PdfsimLobeState back = pdfsim_lobe_state_unpack8(pk);
        std::string pr = lobe_problem(back);
        auto in2 = [&] { return std::string(" s=" + hx(s) + adv::fmt(" packed=(0x%08x,0x%08x) unpacked=", pk.data.x, pk.data.y) + hx(back)); };
        ADV_EXPECT(f_p, pr.empty(), pr + in2());
        PdfsimLobeState ss = pdfsim_lobe_state_sanitize(s);
        ADV_EXPECT(f_p, std::fabs(back.count - ss.count) <= 0.125f, "count" + in2());
        if (ss.weight > 0.0f)
        {
            float wc = std::max(ss.weight, PDFSIM_LOBE_MIN_WEIGHT);
            ADV_EXPECT(f_p, std::fabs(double(back.weight) - wc) <= 0.063 * wc, "weight" + in2());
            double len = adv::len3(ss.mean);
            // 1 - |mean| as a half (rounding error <= 2^-11 relative) and the axis in 2 x 16-bit
            // precise octahedral form (<= 4.3e-5 rad measured by the packing test).
            ADV_EXPECT(f_p, adv::len3(back.mean - ss.mean) <= 4.9e-4 * (1.0 - std::min(len, 1.0)) + 6e-5 * len + 1e-7,
                       "mean" + in2());
        }
        else
            ADV_EXPECT(f_p, back.weight == 0.0f && adv::is_zero3(back.mean), "weight 0" + in2());

        ++f_u.inputs;
        PdfsimPackedLobeState8 g;
        g.data = pdfsim_uint2(rng.coin(0.2) ? adv::any_uint(rng) : rng.u32(), rng.coin(0.2) ? adv::any_uint(rng) : rng.u32());
        PdfsimLobeState gu = pdfsim_lobe_state_unpack8(g);
        pr = lobe_problem(gu);
        ADV_EXPECT(f_u, pr.empty(), pr + adv::fmt(" packed=(0x%08x,0x%08x) got=", g.data.x, g.data.y) + hx(gu));

        // The 4-byte default layout, with hostile alphas too: a valid state back, a visible history
        // kept visible, the count rounded to whole frames (clamped to 31).
        ++f_p4.inputs;
        float alpha = (i % 3 == 0) ? adv::any_float(rng) : float(1.0 + 999.0 * rng.uniform());
        PdfsimPackedLobeState pk4 = pdfsim_lobe_state_pack(s, alpha);
        PdfsimLobeState b4 = pdfsim_lobe_state_unpack(pk4, alpha);
        pr = lobe_problem(b4);
        auto in4 = [&] { return std::string(" s=" + hx(s) + " alpha=" + hx(alpha) + adv::fmt(" packed=0x%08x unpacked=", pk4.data) + hx(b4)); };
        ADV_EXPECT(f_p4, pr.empty(), pr + in4());
        ADV_EXPECT(f_p4, (ss.weight > 0.0f) == (b4.weight > 0.0f), "visibility of the history" + in4());
        ADV_EXPECT(f_p4, std::fabs(b4.count - std::min(std::max(std::floor(ss.count + 0.5f), ss.weight > 0.0f ? 1.0f : 0.0f), 31.0f)) == 0.0f,
                   "count" + in4());

        ++f_u4.inputs;
        PdfsimPackedLobeState g4;
        g4.data = rng.coin(0.2) ? adv::any_uint(rng) : rng.u32();
        PdfsimLobeState gu4 = pdfsim_lobe_state_unpack(g4, alpha);
        pr = lobe_problem(gu4);
        ADV_EXPECT(f_u4, pr.empty(), pr + adv::fmt(" packed=0x%08x alpha=", g4.data) + hx(alpha) + " got=" + hx(gu4));

        ++f_c4.inputs;
        PdfsimParams cp = pdfsim_params_default();
        cp.vmf_alpha = alpha;
        PdfsimVmf cl = pdfsim_comparison_lobe_unpack(g4, cp);
        ADV_EXPECT(f_c4, valid_vmf(cl), adv::fmt(" packed=0x%08x alpha=", g4.data) + hx(alpha) + " got=" + hx(cl));
    }
    f_pw.report();
    f_uw.report();
    f_p.report();
    f_u.report();
    f_p4.report();
    f_u4.report();
    f_c4.report();
}
