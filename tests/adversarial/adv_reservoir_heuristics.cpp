// Adversarial inputs into reservoir.h and heuristics.h: every public function gets >= 10^6
// random and edge-case inputs (reservoirs and lobe states with garbage fields, garbage
// PdfsimParams) and every output is checked against its contract comment.
#include "adv_common.hpp"

#include <algorithm>

using namespace pdfsim;
using adv::hx;
using adv::Failures;

namespace {

const std::uint64_t kN = adv::count(1000000);

// reservoir.h: "All functions keep every field finite and W, M, target >= 0 for any input."
std::string reservoir_problem(const PdfsimReservoir& r)
{
    if (!adv::in01(r.light_uv.x) || !adv::in01(r.light_uv.y)) return "light_uv outside [0, 1]^2";
    if (!adv::nonneg(r.target)) return "target not finite >= 0";
    if (!adv::nonneg(r.weight_sum)) return "weight_sum not finite >= 0";
    if (!adv::nonneg(r.W)) return "W not finite >= 0";
    if (!adv::in_range(r.M, 0.0f, PDFSIM_RESERVOIR_MAX_M)) return "M outside [0, PDFSIM_RESERVOIR_MAX_M]";
    return std::string();
}
bool same_res(const PdfsimReservoir& a, const PdfsimReservoir& b)
{
    return a.light_id == b.light_id && adv::same_bits(a.light_uv.x, b.light_uv.x) && adv::same_bits(a.light_uv.y, b.light_uv.y) &&
           adv::same_bits(a.target, b.target) && adv::same_bits(a.weight_sum, b.weight_sum) && adv::same_bits(a.W, b.W) &&
           adv::same_bits(a.M, b.M);
}
bool is01(float x) { return x == 0.0f || x == 1.0f; }

}  // namespace

TEST_CASE("adversarial: reservoir.h streaming, combining, finalizing", "[adversarial][reservoir]")
{
    adv::Rng rng(0xad0201);
    Failures f_hs("pdfsim_reservoir_has_sample"), f_st("pdfsim_reservoir_stream"), f_co("pdfsim_reservoir_combine"),
        f_fi("pdfsim_reservoir_finalize"), f_cap("pdfsim_reservoir_cap_m");
    PdfsimReservoir e = pdfsim_reservoir_empty();
    CHECK(reservoir_problem(e).empty());
    CHECK(e.light_id == PDFSIM_INVALID_LIGHT);
    CHECK((e.W == 0.0f && e.M == 0.0f && e.target == 0.0f && e.weight_sum == 0.0f));
    CHECK(!pdfsim_reservoir_has_sample(e));
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        ++f_hs.inputs;
        PdfsimReservoir g = adv::garbage_reservoir(rng);
        ADV_EXPECT(f_hs, pdfsim_reservoir_has_sample(g) == (g.light_id != PDFSIM_INVALID_LIGHT && g.W > 0.0f), "r=" + hx(g));

        // stream into a reservoir in its documented state.
        ++f_st.inputs;
        PdfsimReservoir r0 = (i % 4 == 0) ? pdfsim_reservoir_empty() : adv::valid_reservoir(rng);
        PdfsimReservoir r = r0;
        std::uint32_t id = adv::any_uint(rng);
        pdfsim_float2 uv = adv::any_vec2(rng);
        float target = adv::any_float(rng), weight = adv::any_float(rng), conf = adv::any_float(rng);
        float u = (i % 2 == 0) ? float(rng.uniform()) : adv::any_float(rng);
        if (i % 3 == 0) weight = adv::log_range(rng, -140, 127);
        bool take = pdfsim_reservoir_stream(r, id, uv, target, weight, conf, u);
        auto in1 = [&] { return std::string(" r=" + hx(r0) + " id=" + hx(id) + " uv=" + hx(uv) + " target=" + hx(target) + " weight=" + hx(weight) + " conf=" + hx(conf) + " u=" + hx(u) + " got=" + hx(r)); };
        std::string pr = reservoir_problem(r);
        ADV_EXPECT(f_st, pr.empty(), pr + in1());
        float sw = pdfsim_sanitize_weight(weight);
        ADV_EXPECT(f_st, adv::same_bits(r.M, std::min(r0.M + pdfsim_sanitize_weight(conf), PDFSIM_RESERVOIR_MAX_M)), "M" + in1());
        if (sw == 0.0f) ADV_EXPECT(f_st, !take && adv::same_bits(r.weight_sum, r0.weight_sum), "bad weight selected or added" + in1());
        if (take)
            ADV_EXPECT(f_st, r.light_id == id && r.target == pdfsim_sanitize_weight(target) &&
                                 r.light_uv.x == pdfsim_clamp_finite(uv.x, 0.0f, 1.0f) && r.light_uv.y == pdfsim_clamp_finite(uv.y, 0.0f, 1.0f),
                       "selected fields" + in1());
        else
            ADV_EXPECT(f_st, r.light_id == r0.light_id && adv::same_bits(r.target, r0.target) && adv::same_bits(r.W, r0.W) &&
                                 adv::same_bits(r.light_uv.x, r0.light_uv.x) && adv::same_bits(r.light_uv.y, r0.light_uv.y),
                       "not selected but changed" + in1());

        // combine a garbage source into a reservoir in its documented state.
        ++f_co.inputs;
        PdfsimReservoir c0 = (i % 4 == 1) ? pdfsim_reservoir_empty() : adv::valid_reservoir(rng);
        PdfsimReservoir c = c0;
        PdfsimReservoir src = (i % 2 == 0) ? adv::garbage_reservoir(rng) : adv::valid_reservoir(rng);
        float th = adv::any_float(rng), scale = adv::any_float(rng), cconf = adv::any_float(rng);
        float cu = (i % 2 == 0) ? float(rng.uniform()) : adv::any_float(rng);
        bool ctake = pdfsim_reservoir_combine(c, src, th, scale, cconf, cu);
        auto in2 = [&] { return std::string(" r=" + hx(c0) + " src=" + hx(src) + " target_here=" + hx(th) + " scale=" + hx(scale) + " conf=" + hx(cconf) + " u=" + hx(cu) + " got=" + hx(c)); };
        pr = reservoir_problem(c);
        ADV_EXPECT(f_co, pr.empty(), pr + in2());
        if (src.light_id == PDFSIM_INVALID_LIGHT) ADV_EXPECT(f_co, !ctake, "empty source selected" + in2());
        if (ctake) ADV_EXPECT(f_co, c.light_id == src.light_id && c.target == pdfsim_sanitize_weight(th), "selected fields" + in2());

        // finalize with any denominator.
        ++f_fi.inputs;
        PdfsimReservoir fr0 = adv::valid_reservoir(rng);
        PdfsimReservoir fr = fr0;
        float den = adv::any_float(rng);
        pdfsim_reservoir_finalize(fr, den);
        auto in3 = [&] { return std::string(" r=" + hx(fr0) + " denominator=" + hx(den) + " got=" + hx(fr)); };
        pr = reservoir_problem(fr);
        ADV_EXPECT(f_fi, pr.empty(), pr + in3());
        ADV_EXPECT(f_fi, fr.weight_sum == 0.0f && fr.W < FLT_MAX, "weight_sum / W" + in3());
        ADV_EXPECT(f_fi, fr.light_id == fr0.light_id && adv::same_bits(fr.M, fr0.M) && adv::same_bits(fr.target, fr0.target),
                   "finalize changed the sample" + in3());

        ++f_cap.inputs;
        PdfsimReservoir m0 = adv::valid_reservoir(rng);
        PdfsimReservoir m = m0;
        float cap = adv::any_float(rng);
        pdfsim_reservoir_cap_m(m, cap);
        auto in4 = [&] { return std::string(" r=" + hx(m0) + " cap=" + hx(cap) + " got=" + hx(m)); };
        pr = reservoir_problem(m);
        ADV_EXPECT(f_cap, pr.empty(), pr + in4());
        ADV_EXPECT(f_cap, m.M == std::min(m0.M, pdfsim_sanitize_weight(cap)), "M" + in4());
    }
    f_hs.report();
    f_st.report();
    f_co.report();
    f_fi.report();
    f_cap.report();
}

// Long chains: up to 64 candidates streamed and 16 reservoirs combined into one, as the stages
// do, with the reservoir checked after every step.
TEST_CASE("adversarial: reservoir.h chains of stream and combine", "[adversarial][reservoir]")
{
    adv::Rng rng(0xad0202);
    Failures f("pdfsim_reservoir_stream/combine/finalize chains");
    const std::uint64_t chains = adv::count(1000000) / 32;
    for (std::uint64_t i = 0; i < chains; ++i)
    {
        PdfsimReservoir r = pdfsim_reservoir_empty();
        std::uint32_t n = 1 + rng.below(64);
        for (std::uint32_t j = 0; j < n; ++j)
        {
            ++f.inputs;
            if (rng.coin(0.5))
                pdfsim_reservoir_stream(r, adv::any_uint(rng), adv::any_vec2(rng), adv::any_float(rng),
                                        rng.coin() ? adv::any_float(rng) : adv::log_range(rng, -140, 127), adv::any_float(rng),
                                        float(rng.uniform()));
            else
                pdfsim_reservoir_combine(r, adv::garbage_reservoir(rng), adv::any_float(rng), adv::any_float(rng),
                                         adv::any_float(rng), float(rng.uniform()));
            std::string pr = reservoir_problem(r);
            ADV_EXPECT(f, pr.empty(), pr + adv::fmt(" chain %llu step %u r=", (unsigned long long)i, j) + hx(r));
        }
        pdfsim_reservoir_finalize(r, rng.coin() ? r.M : adv::any_float(rng));
        std::string pr = reservoir_problem(r);
        ADV_EXPECT(f, pr.empty(), pr + " after finalize r=" + hx(r));
    }
    f.report();
}

// Weighted reservoir sampling picks candidate i with probability w_i / sum w.
TEST_CASE("adversarial: reservoir_stream selection frequencies", "[adversarial][reservoir]")
{
    adv::Rng rng(0xad0203);
    const float weights[] = {1.0f, 2.0f, 0.0f, -5.0f, NAN, 3.0f, 1e-30f, 4.0f};
    const std::uint64_t n = adv::count(200000);
    std::uint64_t hits[8] = {};
    for (std::uint64_t t = 0; t < n; ++t)
    {
        PdfsimReservoir r = pdfsim_reservoir_empty();
        for (std::uint32_t i = 0; i < 8; ++i)
            pdfsim_reservoir_stream(r, i, pdfsim_float2(0.5f, 0.5f), 1.0f, weights[i], 1.0f, float(rng.uniform()));
        REQUIRE(r.light_id < 8u);
        ++hits[r.light_id];
    }
    const double total = 10.0 + 1e-30;
    for (int i = 0; i < 8; ++i)
    {
        double p = (std::isfinite(weights[i]) && weights[i] > 0.0f) ? double(weights[i]) / total : 0.0;
        double sigma = std::sqrt(p * (1.0 - p) / double(n)) + 1e-9;
        INFO("candidate " << i << " weight " << weights[i] << " frequency " << double(hits[i]) / double(n) << " want " << p);
        CHECK(std::fabs(double(hits[i]) / double(n) - p) <= 6.0 * sigma);
    }
}

TEST_CASE("adversarial: reservoir.h packing", "[adversarial][reservoir]")
{
    adv::Rng rng(0xad0204);
    Failures f_p("pdfsim_reservoir_pack"), f_u("pdfsim_reservoir_unpack");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        ++f_p.inputs;
        bool garbage = i % 2 == 0;
        PdfsimReservoir r = garbage ? adv::garbage_reservoir(rng) : adv::valid_reservoir(rng);
        if (!garbage && i % 6 == 1) r.target = adv::log_range(rng, -30, 17);
        if (!garbage && i % 6 == 3) r.M = float(rng.below(70000));
        PdfsimPackedReservoir pk = pdfsim_reservoir_pack(r);
        PdfsimReservoir b = pdfsim_reservoir_unpack(pk);
        auto in5 = [&] { return std::string(" r=" + hx(r) + adv::fmt(" packed=(0x%08x,0x%08x,0x%08x,0x%08x) unpacked=", pk.data.x, pk.data.y, pk.data.z, pk.data.w) + hx(b)); };
        std::string pr = reservoir_problem(b);
        ADV_EXPECT(f_p, pr.empty(), pr + in5());
        ADV_EXPECT(f_p, b.light_id == r.light_id && b.weight_sum == 0.0f, "id / weight_sum" + in5());
        ADV_EXPECT(f_p, same_res(pdfsim_reservoir_unpack(pdfsim_reservoir_pack(b)), b), "not idempotent" + in5());
        if (!garbage)
        {
            const double step = 0.5 / 65535.0 + 1e-7;
            ADV_EXPECT(f_p, std::fabs(b.light_uv.x - r.light_uv.x) <= step && std::fabs(b.light_uv.y - r.light_uv.y) <= step, "uv" + in5());
            ADV_EXPECT(f_p, b.W == (r.W < FLT_MAX ? r.W : 0.0f), "W" + in5());
            float mc = std::min(r.M, PDFSIM_RESERVOIR_MAX_M), tc = std::min(r.target, 65504.0f);
            ADV_EXPECT(f_p, std::fabs(double(b.M) - mc) <= mc * (1.0 / 2048.0) + 3e-8, "M" + in5());
            ADV_EXPECT(f_p, std::fabs(double(b.target) - tc) <= tc * (1.0 / 2048.0) + 3e-8, "target" + in5());
            if (r.M <= 2048.0f && r.M == std::floor(r.M)) ADV_EXPECT(f_p, b.M == r.M, "integer M <= 2048 not exact" + in5());
        }

        ++f_u.inputs;
        PdfsimPackedReservoir g;
        g.data = pdfsim_uint4(adv::any_uint(rng), rng.u32(), rng.coin(0.5) ? adv::fbits(adv::any_float(rng)) : rng.u32(), rng.u32());
        PdfsimReservoir gu = pdfsim_reservoir_unpack(g);
        pr = reservoir_problem(gu);
        ADV_EXPECT(f_u, pr.empty(), pr + adv::fmt(" packed=(0x%08x,0x%08x,0x%08x,0x%08x) got=", g.data.x, g.data.y, g.data.z, g.data.w) + hx(gu));
    }
    f_p.report();
    f_u.report();
}

TEST_CASE("adversarial: heuristics.h", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0205);
    Failures f_g("pdfsim_accept_geometric"), f_m("pdfsim_accept_material"), f_l("pdfsim_accept_lin"),
        f_ls("pdfsim_lobe_similarity"), f_as("pdfsim_accept_similarity"), f_hf("pdfsim_hybrid_factor"),
        f_ah("pdfsim_accept_hybrid"), f_ac("pdfsim_acceptance");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimSurfaceInfo a = adv::any_surface_info(rng), b = adv::any_surface_info(rng);
        if (i % 5 == 0) b = a;
        PdfsimParams p = adv::adversarial_params(rng);
        float nt = (i % 2 == 0) ? adv::any_float(rng) : float(rng.uniform() * 2.0 - 1.0);
        float dt = (i % 2 == 0) ? adv::any_float(rng) : float(rng.uniform());

        ++f_g.inputs;
        float g = pdfsim_accept_geometric(a, b, nt, dt);
        auto in6 = [&] { return std::string(" a=" + hx(a) + " b=" + hx(b) + " nt=" + hx(nt) + " dt=" + hx(dt) + " got=" + hx(g)); };
        ADV_EXPECT(f_g, is01(g), "not 0/1" + in6());
        bool bad_n = !adv::fin3(a.normal) || !adv::fin3(b.normal) || adv::is_zero3(a.normal) || adv::is_zero3(b.normal);
        bool bad_d = !(std::isfinite(a.linear_depth) && a.linear_depth > 0.0f && std::isfinite(b.linear_depth) && b.linear_depth > 0.0f);
        if (bad_n || bad_d) ADV_EXPECT(f_g, g == 0.0f, "zero/non-finite normal or bad depth accepted" + in6());

        ++f_m.inputs;
        float rt = adv::any_float(rng), at = adv::any_float(rng);
        float m = pdfsim_accept_material(a, b, rt, at);
        ADV_EXPECT(f_m, is01(m), "a=" + hx(a) + " b=" + hx(b) + " rt=" + hx(rt) + " at=" + hx(at) + " got=" + hx(m));

        ++f_l.inputs;
        float cl = (i % 2 == 0) ? adv::any_float(rng) : adv::log_range(rng, -10, 10);
        float l = pdfsim_accept_lin(a, b, cl, p);
        auto in7 = [&] { return std::string(" a=" + hx(a) + " b=" + hx(b) + " len=" + hx(cl) + " " + hx(p) + " got=" + hx(l)); };
        ADV_EXPECT(f_l, is01(l), "not 0/1" + in7());
        ADV_EXPECT(f_l, l <= pdfsim_accept_geometric(a, b, p.normal_threshold, p.depth_threshold), "above geometric" + in7());

        PdfsimVmf va = adv::any_vmf(rng), vb = adv::any_vmf(rng);
        if (i % 6 == 0) vb = va;
        ++f_ls.inputs;
        float ls = pdfsim_lobe_similarity(va, vb, p);
        ADV_EXPECT(f_ls, adv::in01(ls), "a=" + hx(va) + " b=" + hx(vb) + " " + hx(p) + " got=" + hx(ls));

        ++f_as.inputs;
        float as = pdfsim_accept_similarity(va, vb, p);
        ADV_EXPECT(f_as, adv::in01(as), "a=" + hx(va) + " b=" + hx(vb) + " " + hx(p) + " got=" + hx(as));
        if (p.acceptance == PDFSIM_ACCEPTANCE_HARD) ADV_EXPECT(f_as, is01(as), "hard mode not 0/1 " + hx(p) + " got=" + hx(as));

        ++f_hf.inputs;
        float na = adv::any_float(rng), nb = adv::any_float(rng), cs = adv::any_float(rng);
        if (i % 3 == 0)
        {
            na = float(rng.uniform() * 40.0);
            nb = float(rng.uniform() * 40.0);
        }
        float hf = pdfsim_hybrid_factor(na, nb, cs);
        auto in8 = [&] { return std::string(" n_a=" + hx(na) + " n_b=" + hx(nb) + " scale=" + hx(cs) + " got=" + hx(hf)); };
        ADV_EXPECT(f_hf, adv::in01(hf), "range" + in8());
        float nmin = std::min(pdfsim_sanitize_weight(na), pdfsim_sanitize_weight(nb));
        if (!(std::isfinite(cs) && cs > 0.0f)) ADV_EXPECT(f_hf, hf == (nmin > 1.0f ? 1.0f : 0.0f), "bad scale" + in8());
        if (nmin <= 1.0f) ADV_EXPECT(f_hf, hf == 0.0f, "fresh pixel must use the previous heuristic" + in8());

        ++f_ah.inputs;
        float prev = adv::any_float(rng), sim = adv::any_float(rng), cc = adv::any_float(rng);
        if (i % 2 == 0)
        {
            prev = float(rng.uniform());
            sim = float(rng.uniform());
        }
        float ah = pdfsim_accept_hybrid(prev, sim, cc);
        float pa = pdfsim_clamp_finite(prev, 0.0f, 1.0f), pb = pdfsim_clamp_finite(sim, 0.0f, 1.0f);
        ADV_EXPECT(f_ah, adv::in01(ah) && ah >= std::min(pa, pb) - 1e-7f && ah <= std::max(pa, pb) + 1e-7f,
                   "prev=" + hx(prev) + " sim=" + hx(sim) + " c=" + hx(cc) + " got=" + hx(ah));

        ++f_ac.inputs;
        PdfsimNeighborInfo ia, ib;
        ia.surface = a;
        ib.surface = b;
        ia.lobe = adv::garbage_lobe(rng);
        ib.lobe = (i % 4 == 0) ? ia.lobe : adv::garbage_lobe(rng);
        ia.reservoir_m = adv::any_float(rng);
        ib.reservoir_m = adv::any_float(rng);
        ia.connection_length = adv::any_float(rng);
        ib.connection_length = adv::any_float(rng);
        float ac = pdfsim_acceptance(ia, ib, p);
        auto in9 = [&] { return std::string(" a={" + hx(ia.surface) + hx(ia.lobe) + " m=" + hx(ia.reservoir_m) + "} b={" + hx(ib.surface) + hx(ib.lobe) + " m=" + hx(ib.reservoir_m) + " len=" + hx(ib.connection_length) + "} " + hx(p) + " got=" + hx(ac)); };
        ADV_EXPECT(f_ac, adv::in01(ac), "range" + in9());
        if (p.heuristic == PDFSIM_HEURISTIC_NONE || p.heuristic > PDFSIM_HEURISTIC_HYBRID)
            ADV_EXPECT(f_ac, ac == 1.0f, "NONE / unknown heuristic must accept" + in9());
        if (p.heuristic >= PDFSIM_HEURISTIC_GEOMETRIC && p.heuristic <= PDFSIM_HEURISTIC_LIN)
            ADV_EXPECT(f_ac, is01(ac), "geometric family not 0/1" + in9());
    }
    f_g.report();
    f_m.report();
    f_l.report();
    f_ls.report();
    f_as.report();
    f_hf.report();
    f_ah.report();
    f_ac.report();
}

// A normal that is tiny but not zero (and not denormal) has a direction: the geometric test
// must compare that direction, not the +z fallback of safe_normalize.
TEST_CASE("adversarial: accept_geometric compares the direction of tiny normals", "[adversarial][heuristics]")
{
    adv::Rng rng(0xad0206);
    Failures f("pdfsim_accept_geometric (tiny normals)");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        PdfsimSurfaceInfo a, b;
        a.normal = adv::unit_vec3(rng);
        if (a.normal.z > -0.5f) a.normal = pdfsim_float3(1.0f, 0.0f, 0.0f);  // away from +z
        a.normal *= adv::log_range(rng, -120, -100);                          // |n| in [7.5e-37, 7.9e-31]
        float mx = std::max(std::fabs(a.normal.x), std::max(std::fabs(a.normal.y), std::fabs(a.normal.z)));
        if (!(mx >= FLT_MIN)) continue;
        b.normal = pdfsim_float3(0.0f, 0.0f, 1.0f);
        a.linear_depth = b.linear_depth = 1.0f;
        a.roughness = b.roughness = 0.5f;
        a.albedo_luminance = b.albedo_luminance = 0.5f;
        ++f.inputs;
        double cosab = a.normal.z / adv::len3(a.normal);  // <= 0 here
        float g = pdfsim_accept_geometric(a, b, 0.5f, 0.1f);
        ADV_EXPECT(f, g == 0.0f, "a.normal=" + hx(a.normal) + " b.normal=+z" + adv::fmt(" true cos=%.3f", cosab) + " got=" + hx(g));
    }
    f.report();
}
