// tests/core/test_reservoir.cpp - reservoir.h: packing, streaming, combine, finalize, cap.
//
// Expected values: the contract comments of reservoir.h, IEEE half precision bounds
// (relative rounding error <= 2^-11 for normal halves), exact unorm16 step 1/65535, weighted
// reservoir sampling probabilities w_i / sum w (Chao 1982) tested by chi-square, and the
// finalize formula W = sum / (target * denominator) recomputed in double.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core_test_util.hpp"

using namespace pdfsim;
using coretest::bits_f32;
using coretest::f32_bits;

namespace {

const float kInf = std::numeric_limits<float>::infinity();
const float kNaN = std::numeric_limits<float>::quiet_NaN();

bool valid(const PdfsimReservoir& r)
{
    return std::isfinite(r.W) && r.W >= 0.0f && std::isfinite(r.M) && r.M >= 0.0f && r.M <= PDFSIM_RESERVOIR_MAX_M &&
           std::isfinite(r.target) && r.target >= 0.0f && std::isfinite(r.weight_sum) && r.weight_sum >= 0.0f &&
           r.light_uv.x >= 0.0f && r.light_uv.x <= 1.0f && r.light_uv.y >= 0.0f && r.light_uv.y <= 1.0f;
}

PdfsimReservoir make(std::uint32_t id, float u, float v, float target, float W, float M)
{
    PdfsimReservoir r = pdfsim_reservoir_empty();
    r.light_id = id;
    r.light_uv = glm::vec2(u, v);
    r.target = target;
    r.W = W;
    r.M = M;
    return r;
}

}  // namespace

TEST_CASE("core.reservoir: pack/unpack round trip", "[core][reservoir]")
{
    // Layout contract (reservoir.h): light_id and W stored exactly (W as float32 bits), uv as
    // unorm16 (error <= 1 / 65535 / 2), M and target as halves (M exact for integers <= 2048,
    // the half's 11-bit significand; target relative error <= 2^-11 in the normal half range,
    // absolute <= 2^-25 below it), target clamped to 65504, weight_sum not stored (0).
    coretest::Rng rng(0x5e5e7u);
    int bad_id = 0, bad_w = 0, bad_uv = 0, bad_m = 0, bad_t = 0, bad_sum = 0;
    double worst_uv = 0.0, worst_t_rel = 0.0;
    for (int i = 0; i < 300000; ++i)
    {
        std::uint32_t id = rng.next_u32();
        float u = float(rng.uniform()), v = float(rng.uniform());
        if (i % 97 == 0) u = 1.0f;
        if (i % 89 == 0) v = 0.0f;
        // W: any finite positive float below FLT_MAX (random bit patterns over the whole range).
        float W = bits_f32(rng.next_u32() % 0x7f7fffffu);
        float M = float(rng.next_u32() % 2049u);
        float target = float(rng.log_uniform(1e-6, 6e4));
        PdfsimReservoir r = make(id, u, v, target, W, M);
        r.weight_sum = 3.0f;
        PdfsimReservoir o = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(r));
        bad_id += o.light_id != id;
        bad_w += f32_bits(o.W) != f32_bits(W);
        double e_uv = std::max(std::fabs(double(o.light_uv.x) - u), std::fabs(double(o.light_uv.y) - v));
        worst_uv = std::max(worst_uv, e_uv);
        bad_uv += e_uv > 0.5 / 65535.0 + 1e-7;
        bad_m += o.M != M;
        double e_t = std::fabs(double(o.target) - double(target));
        if (target >= 0x1.0p-14f)
        {
            worst_t_rel = std::max(worst_t_rel, e_t / target);
            bad_t += e_t > double(target) * 0x1.0p-11;
        }
        else
            bad_t += e_t > 0x1.0p-25;
        bad_sum += o.weight_sum != 0.0f;
    }
    CHECK(bad_id == 0);
    CHECK(bad_w == 0);
    CHECK(bad_uv == 0);
    CHECK(bad_m == 0);
    CHECK(bad_t == 0);
    CHECK(bad_sum == 0);
    CHECK(worst_uv <= 0.5 / 65535.0 + 1e-7);
    CHECK(worst_t_rel <= 0x1.0p-11);

    // Every integer M up to 2048 exactly, and 2049 is not a half (rounds to even 2048).
    for (int m = 0; m <= 2048; ++m)
    {
        PdfsimReservoir o = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(make(1u, 0.5f, 0.5f, 1.0f, 1.0f, float(m))));
        if (o.M != float(m)) FAIL("M = " << m << " came back as " << o.M);
    }
    CHECK(pdfsim_reservoir_unpack(pdfsim_reservoir_pack(make(1u, 0, 0, 1, 1, 2049.0f))).M == 2048.0f);
    // Clamps: target above 65504 and M above PDFSIM_RESERVOIR_MAX_M (65504) come back clamped;
    // negative or NaN fields come back 0.
    PdfsimReservoir big = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(make(2u, 0.25f, 0.75f, 1e9f, 2.0f, 1e9f)));
    CHECK(big.target == 65504.0f);
    CHECK(big.M == PDFSIM_RESERVOIR_MAX_M);
    PdfsimReservoir neg = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(make(2u, -1.0f, kNaN, -3.0f, -2.0f, kNaN)));
    CHECK(neg.target == 0.0f);
    CHECK(neg.W == 0.0f);
    CHECK(neg.M == 0.0f);
    CHECK(neg.light_uv.x == 0.0f);
    CHECK(neg.light_uv.y == 0.0f);
    // The empty reservoir survives the round trip.
    PdfsimReservoir e = pdfsim_reservoir_unpack(pdfsim_reservoir_pack(pdfsim_reservoir_empty()));
    CHECK(e.light_id == PDFSIM_INVALID_LIGHT);
    CHECK(!pdfsim_reservoir_has_sample(e));
    CHECK(e.W == 0.0f);
    CHECK(e.M == 0.0f);
}

TEST_CASE("core.reservoir: unpack of arbitrary bit patterns gives a valid reservoir", "[core][reservoir]")
{
    // Contract: "any bit pattern unpacks to a valid reservoir": W, M, target finite and >= 0,
    // uv in [0, 1]^2. Random words plus the NaN/Inf/negative/all-ones patterns.
    coretest::Rng rng(0xbadb175u);
    const std::uint32_t specials[] = {0u,          0xffffffffu, 0x7f800000u, 0xff800000u, 0x7fc00000u, 0x80000000u,
                                      0x7f7fffffu, 0x00000001u, 0x7c007c00u, 0xfc00fc00u, 0x7e007e00u, 0xbc00bc00u};
    int bad = 0;
    for (std::uint32_t a : specials)
        for (std::uint32_t b : specials)
        {
            PdfsimPackedReservoir p;
            p.data = pdfsim_uint4(a, b, a, b);
            bad += !valid(pdfsim_reservoir_unpack(p));
            p.data = pdfsim_uint4(b, a, b, a);
            bad += !valid(pdfsim_reservoir_unpack(p));
        }
    for (int i = 0; i < 1000000; ++i)
    {
        PdfsimPackedReservoir p;
        p.data = pdfsim_uint4(rng.next_u32(), rng.next_u32(), rng.next_u32(), rng.next_u32());
        bad += !valid(pdfsim_reservoir_unpack(p));
    }
    REQUIRE(bad == 0);
}

TEST_CASE("core.reservoir: streaming follows weighted reservoir sampling", "[core][reservoir]")
{
    SECTION("first positive candidate is always taken; bad weights never are")
    {
        // take iff u * weight_sum < w: with one candidate, u < 1 always takes it.
        PdfsimReservoir r = pdfsim_reservoir_empty();
        CHECK(pdfsim_reservoir_stream(r, 7u, glm::vec2(0.2f, 0.3f), 2.5f, 4.0f, 1.0f, 0.999999f));
        CHECK(r.light_id == 7u);
        CHECK(r.target == 2.5f);
        CHECK(r.weight_sum == 4.0f);
        CHECK(r.M == 1.0f);
        const float bad[] = {0.0f, -1.0f, kNaN, -kInf};
        for (float w : bad)
        {
            CHECK_FALSE(pdfsim_reservoir_stream(r, 9u, glm::vec2(0.5f), 1.0f, w, 1.0f, 0.0f));
            CHECK(r.light_id == 7u);
            CHECK(r.weight_sum == 4.0f);
        }
        CHECK(r.M == 5.0f);  // confidence still counted for every candidate
        // NaN or negative confidence adds nothing; M is capped at PDFSIM_RESERVOIR_MAX_M.
        pdfsim_reservoir_stream(r, 9u, glm::vec2(0.5f), 1.0f, 0.0f, kNaN, 0.0f);
        pdfsim_reservoir_stream(r, 9u, glm::vec2(0.5f), 1.0f, 0.0f, -3.0f, 0.0f);
        CHECK(r.M == 5.0f);
        pdfsim_reservoir_stream(r, 9u, glm::vec2(0.5f), 1.0f, 0.0f, 1e9f, 0.0f);
        CHECK(r.M == PDFSIM_RESERVOIR_MAX_M);
        // uv clamped into [0, 1]; target sanitized.
        PdfsimReservoir s = pdfsim_reservoir_empty();
        pdfsim_reservoir_stream(s, 1u, glm::vec2(-2.0f, kNaN), kNaN, 1.0f, 1.0f, 0.0f);
        CHECK(s.light_uv.x == 0.0f);
        CHECK(s.light_uv.y == 0.0f);
        CHECK(s.target == 0.0f);
        // +Inf weight: sanitized to FLT_MAX, the sum stays finite.
        pdfsim_reservoir_stream(s, 2u, glm::vec2(0.5f), 1.0f, kInf, 1.0f, 0.5f);
        pdfsim_reservoir_stream(s, 3u, glm::vec2(0.5f), 1.0f, kInf, 1.0f, 0.5f);
        CHECK(valid(s));
    }
    SECTION("selection frequencies match w_i / sum w (chi-square)")
    {
        // 5 candidates with weights 1..5 (and a zero weight that must never win), 200000
        // trials with uniform numbers from the SDK's own generator. H0: P(i) = w_i / 15;
        // 4 degrees of freedom, reject at p = 1e-4 (critical value computed).
        const float w[6] = {1.0f, 0.0f, 2.0f, 3.0f, 4.0f, 5.0f};
        const int trials = 200000;
        double counts[6] = {0, 0, 0, 0, 0, 0};
        PdfsimRng rng = pdfsim_rng_init(pdfsim_uint2(1u, 2u), 3u, PDFSIM_RNG_STREAM_INITIAL);
        for (int t = 0; t < trials; ++t)
        {
            PdfsimReservoir r = pdfsim_reservoir_empty();
            for (std::uint32_t i = 0; i < 6; ++i)
                pdfsim_reservoir_stream(r, i, glm::vec2(0.5f), 1.0f, w[i], 1.0f, pdfsim_rng_next(rng));
            counts[r.light_id] += 1.0;
        }
        CHECK(counts[1] == 0.0);
        double chi2 = 0.0;
        for (int i = 0; i < 6; ++i)
        {
            if (w[i] == 0.0f) continue;
            double e = trials * double(w[i]) / 15.0;
            chi2 += (counts[i] - e) * (counts[i] - e) / e;
        }
        CHECK(chi2 < coretest::chi_square_critical(4.0, 1e-4));
    }
}

TEST_CASE("core.reservoir: combine, finalize and cap semantics", "[core][reservoir]")
{
    SECTION("combine enters src with weight scale * target_here * src.W and adds the confidence")
    {
        PdfsimReservoir r = pdfsim_reservoir_empty();
        pdfsim_reservoir_stream(r, 1u, glm::vec2(0.1f, 0.2f), 2.0f, 3.0f, 1.0f, 0.0f);
        PdfsimReservoir src = make(5u, 0.6f, 0.7f, 9.0f, 0.75f, 4.0f);
        // u = 0 always takes a positive-weight candidate (0 * sum < w).
        CHECK(pdfsim_reservoir_combine(r, src, 1.5f, 2.0f, 4.0f, 0.0f));
        CHECK(r.weight_sum == Approx(3.0 + 2.0 * 1.5 * 0.75).epsilon(1e-6));
        CHECK(r.M == 5.0f);
        CHECK(r.light_id == 5u);
        CHECK(r.target == 1.5f);  // the target re-evaluated here, not src's own 9
        CHECK(r.light_uv.x == 0.6f);
        CHECK(r.light_uv.y == 0.7f);
        // Taken iff u * weight_sum < w (w = 2 * 1.5 * 0.75 = 2.25): after a first candidate of
        // weight 3 the sum is 5.25, so u = 0.61 (3.20) is not taken; a second combine makes the
        // sum 7.5 and u = 0.29 (2.175 < 2.25) is taken.
        PdfsimReservoir r2 = pdfsim_reservoir_empty();
        pdfsim_reservoir_stream(r2, 1u, glm::vec2(0.1f), 2.0f, 3.0f, 1.0f, 0.0f);
        CHECK_FALSE(pdfsim_reservoir_combine(r2, src, 1.5f, 2.0f, 4.0f, 0.61f));
        CHECK(r2.light_id == 1u);
        CHECK(r2.weight_sum == Approx(5.25).epsilon(1e-6));
        CHECK(pdfsim_reservoir_combine(r2, src, 1.5f, 2.0f, 4.0f, 0.29f));
        CHECK(r2.light_id == 5u);
        CHECK(r2.M == 9.0f);
    }
    SECTION("combine of an empty or zero-weight source never selects it")
    {
        PdfsimReservoir r = pdfsim_reservoir_empty();
        PdfsimReservoir empty = pdfsim_reservoir_empty();
        empty.W = 5.0f;  // even with a W, an invalid light id is not a sample
        CHECK_FALSE(pdfsim_reservoir_combine(r, empty, 1.0f, 1.0f, 3.0f, 0.0f));
        CHECK(r.weight_sum == 0.0f);
        CHECK(r.M == 3.0f);
        CHECK(r.light_id == PDFSIM_INVALID_LIGHT);
        PdfsimReservoir zero = make(4u, 0.5f, 0.5f, 1.0f, 0.0f, 1.0f);
        CHECK_FALSE(pdfsim_reservoir_combine(r, zero, 1.0f, 1.0f, 1.0f, 0.0f));
        CHECK_FALSE(pdfsim_reservoir_combine(r, make(4u, 0.5f, 0.5f, 1.0f, 1.0f, 1.0f), kNaN, 1.0f, 1.0f, 0.0f));
        CHECK_FALSE(pdfsim_reservoir_combine(r, make(4u, 0.5f, 0.5f, 1.0f, 1.0f, 1.0f), 1.0f, -1.0f, 1.0f, 0.0f));
        CHECK(r.light_id == PDFSIM_INVALID_LIGHT);
        CHECK(r.M == 6.0f);
    }
    SECTION("finalize: W = weight_sum / (target * denominator), degenerate cases give 0")
    {
        coretest::Rng rng(0xf1a1u);
        for (int i = 0; i < 10000; ++i)
        {
            PdfsimReservoir r = pdfsim_reservoir_empty();
            int n = 1 + int(rng.next_u32() % 32u);
            double sum = 0.0;
            for (int k = 0; k < n; ++k)
            {
                float w = float(rng.log_uniform(1e-3, 1e3));
                sum += double(w);
                pdfsim_reservoir_stream(r, std::uint32_t(k), glm::vec2(0.5f), float(rng.log_uniform(1e-2, 1e2)), w, 1.0f,
                                        float(rng.uniform()));
            }
            double denom = (i % 2) ? double(n) : 1.0;
            double want = sum / (double(r.target) * denom);
            pdfsim_reservoir_finalize(r, float(denom));
            // float accumulation of up to 32 terms: relative error well under 1e-5.
            if (!(std::fabs(double(r.W) - want) <= 1e-5 * want)) FAIL("W " << r.W << " want " << want);
            if (r.weight_sum != 0.0f) FAIL("weight_sum not reset");
            if (r.M != float(n)) FAIL("M changed");
        }
        PdfsimReservoir r = pdfsim_reservoir_empty();
        pdfsim_reservoir_stream(r, 1u, glm::vec2(0.5f), 2.0f, 6.0f, 1.0f, 0.0f);
        PdfsimReservoir a = r, b = r, c = r, d = r, z = r;
        pdfsim_reservoir_finalize(a, 0.0f);
        pdfsim_reservoir_finalize(b, -1.0f);
        pdfsim_reservoir_finalize(c, kNaN);
        CHECK(a.W == 0.0f);
        CHECK(b.W == 0.0f);
        CHECK(c.W == 0.0f);
        pdfsim_reservoir_finalize(d, 1.0f);
        CHECK(d.W == 3.0f);
        z.target = 0.0f;  // zero target: the sample is dropped
        pdfsim_reservoir_finalize(z, 1.0f);
        CHECK(z.W == 0.0f);
        PdfsimReservoir e = pdfsim_reservoir_empty();  // zero sum
        pdfsim_reservoir_finalize(e, 1.0f);
        CHECK(e.W == 0.0f);
        // A denormal target under a huge sum would overflow W: treated as degenerate (W = 0).
        PdfsimReservoir g = pdfsim_reservoir_empty();
        pdfsim_reservoir_stream(g, 1u, glm::vec2(0.5f), 1e-40f, 1e30f, 1.0f, 0.0f);
        pdfsim_reservoir_finalize(g, 1.0f);
        CHECK(g.W == 0.0f);
        CHECK(valid(g));
    }
    SECTION("cap_m caps M and nothing else")
    {
        PdfsimReservoir r = make(3u, 0.5f, 0.5f, 1.0f, 2.0f, 100.0f);
        pdfsim_reservoir_cap_m(r, 20.0f);
        CHECK(r.M == 20.0f);
        CHECK(r.W == 2.0f);
        CHECK(r.light_id == 3u);
        pdfsim_reservoir_cap_m(r, 50.0f);  // a larger cap does not raise M
        CHECK(r.M == 20.0f);
        pdfsim_reservoir_cap_m(r, kInf);
        CHECK(r.M == 20.0f);
        pdfsim_reservoir_cap_m(r, kNaN);  // any cap keeps M finite and >= 0
        CHECK(std::isfinite(r.M));
        CHECK(r.M >= 0.0f);
    }
    SECTION("has_sample")
    {
        CHECK_FALSE(pdfsim_reservoir_has_sample(pdfsim_reservoir_empty()));
        CHECK(pdfsim_reservoir_has_sample(make(0u, 0, 0, 1, 1e-30f, 1)));
        CHECK_FALSE(pdfsim_reservoir_has_sample(make(0u, 0, 0, 1, 0.0f, 1)));
        CHECK_FALSE(pdfsim_reservoir_has_sample(make(PDFSIM_INVALID_LIGHT, 0, 0, 1, 1.0f, 1)));
    }
}
