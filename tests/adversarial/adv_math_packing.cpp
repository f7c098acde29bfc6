// Adversarial inputs into math.h, packing.h, rng.h and params.h: every public function gets
// >= 10^6 random (uniform bit patterns and log-uniform magnitudes) and edge-case inputs, and
// every output is checked against the function's contract comment.
#include "adv_common.hpp"

#include <algorithm>

using namespace pdfsim;
using adv::hx;
using adv::Failures;

namespace {

const std::uint64_t kN = adv::count(1000000);

// |a - b|^2 in float, as pdfsim_pack_oct ranks its candidates.
float chord2(pdfsim_float3 a, pdfsim_float3 b)
{
    pdfsim_float3 d = a - b;
    return glm::dot(d, d);
}

// Reference float -> half, round to nearest even, in double arithmetic.
std::uint32_t ref_f16(float f)
{
    std::uint32_t sign = (adv::fbits(f) >> 16) & 0x8000u;
    if (std::isnan(f)) return sign | 0x7e00u;
    double a = std::fabs(double(f));
    if (a >= 65520.0) return sign | 0x7c00u;
    if (a < std::ldexp(1.0, -14)) return sign | std::uint32_t(std::nearbyint(a * 16777216.0));
    int e;
    std::frexp(a, &e);
    int E = e - 1;
    double m = std::nearbyint(std::ldexp(a, 10 - E));
    if (m == 2048.0)
    {
        m = 1024.0;
        E += 1;
    }
    return sign | (std::uint32_t(E + 15) << 10) | (std::uint32_t(m) - 1024u);
}

}  // namespace

TEST_CASE("adversarial: math.h finite tests, clamps and weights", "[adversarial][math]")
{
    adv::Rng rng(0xad0001);
    Failures f_isf("pdfsim_is_finite"), f_for("pdfsim_finite_or"), f_isf3("pdfsim_is_finite3"),
        f_clamp("pdfsim_clamp_finite"), f_sw("pdfsim_sanitize_weight"), f_sqrt("pdfsim_safe_sqrt"),
        f_lum("pdfsim_luminance");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        float x = adv::any_float(rng);
        float y = adv::any_float(rng);
        bool fx = std::isfinite(x);

        ++f_isf.inputs;
        ADV_EXPECT(f_isf, pdfsim_is_finite(x) == fx, "x=" + hx(x));

        ++f_for.inputs;
        float fb = adv::any_float(rng);
        float r = pdfsim_finite_or(x, fb);
        ADV_EXPECT(f_for, adv::same_bits(r, fx ? x : fb), "x=" + hx(x) + " fallback=" + hx(fb) + " got=" + hx(r));

        ++f_isf3.inputs;
        pdfsim_float3 v = adv::any_vec3(rng);
        ADV_EXPECT(f_isf3, pdfsim_is_finite3(v) == adv::fin3(v), "v=" + hx(v));

        // clamp_finite with a finite, ordered [lo, hi].
        ++f_clamp.inputs;
        float lo = std::isfinite(y) ? y : -1.0f;
        float hi = adv::any_float(rng);
        if (!std::isfinite(hi)) hi = 1.0f;
        if (lo > hi) std::swap(lo, hi);
        float c = pdfsim_clamp_finite(x, lo, hi);
        float want = std::isnan(x) ? lo : (x == INFINITY ? hi : (x == -INFINITY ? lo : std::min(std::max(x, lo), hi)));
        ADV_EXPECT(f_clamp, adv::in_range(c, lo, hi), "x=" + hx(x) + " lo=" + hx(lo) + " hi=" + hx(hi) + " got=" + hx(c));
        ADV_EXPECT(f_clamp, c == want, "x=" + hx(x) + " lo=" + hx(lo) + " hi=" + hx(hi) + " got=" + hx(c));

        ++f_sw.inputs;
        float w = pdfsim_sanitize_weight(x);
        float wwant = (x == INFINITY) ? FLT_MAX : ((fx && x > 0.0f) ? x : 0.0f);
        ADV_EXPECT(f_sw, adv::nonneg(w) && adv::same_bits(w, wwant), "w=" + hx(x) + " got=" + hx(w));

        // safe_sqrt: sqrt(max(x, 0)), NaN -> 0; never NaN, never negative.
        ++f_sqrt.inputs;
        float s = pdfsim_safe_sqrt(x);
        ADV_EXPECT(f_sqrt, !std::isnan(s) && s >= 0.0f, "x=" + hx(x) + " got=" + hx(s));
        ADV_EXPECT(f_sqrt, (x > 0.0f ? s == std::sqrt(x) : s == 0.0f), "x=" + hx(x) + " got=" + hx(s));
        ADV_EXPECT(f_sqrt, !fx || std::isfinite(s), "x=" + hx(x) + " got=" + hx(s));

        // luminance: finite and >= 0 for any input.
        ++f_lum.inputs;
        pdfsim_float3 rgb = adv::any_vec3(rng);
        if (rng.coin(0.02)) rgb = pdfsim_float3(INFINITY, INFINITY, INFINITY);
        if (rng.coin(0.02)) rgb = pdfsim_float3(FLT_MAX, FLT_MAX, FLT_MAX);
        float l = pdfsim_luminance(rgb);
        ADV_EXPECT(f_lum, adv::nonneg(l), "rgb=" + hx(rgb) + " got=" + hx(l));
    }
    f_isf.report();
    f_for.report();
    f_isf3.report();
    f_clamp.report();
    f_sw.report();
    f_sqrt.report();
    f_lum.report();
}

TEST_CASE("adversarial: math.h safe_normalize and safe_length", "[adversarial][math]")
{
    adv::Rng rng(0xad0002);
    Failures f_n("pdfsim_safe_normalize"), f_l("pdfsim_safe_length");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        pdfsim_float3 v = adv::any_vec3(rng);
        pdfsim_float3 fb = adv::unit_vec3(rng);
        ++f_n.inputs;
        pdfsim_float3 n = pdfsim_safe_normalize(v, fb);
        ADV_EXPECT(f_n, adv::is_unit(n) || adv::same_bits3(n, fb), "v=" + hx(v) + " got=" + hx(n));
        ADV_EXPECT(f_n, adv::fin3(v) || adv::same_bits3(n, fb), "v=" + hx(v) + " got=" + hx(n));
        double len = adv::len3(v);
        if (adv::fin3(v) && std::isfinite(len) && len > 1e-29 && !adv::same_bits3(n, fb))
        {
            // Direction kept (for every vector the function does normalize).
            double e = std::fabs(n.x - v.x / len) + std::fabs(n.y - v.y / len) + std::fabs(n.z - v.z / len);
            ADV_EXPECT(f_n, e <= 3e-6, "v=" + hx(v) + " got=" + hx(n));
        }

        ++f_l.inputs;
        float l = pdfsim_safe_length(v);
        ADV_EXPECT(f_l, !std::isnan(l) && l >= 0.0f, "v=" + hx(v) + " got=" + hx(l));
        if (!adv::fin3(v)) ADV_EXPECT(f_l, l == 0.0f, "v=" + hx(v) + " got=" + hx(l));
        else if (len <= double(FLT_MAX) * (1.0 - 1e-6))
        {
            // Relative error of a few ulps (denormal lengths: absolute error of a few denormal
            // steps). Below 1e-29 a length of exactly 0 is accepted too: safe_normalize treats
            // such vectors as zero (fallback below 1e-30), and callers test length > 0.
            bool ok = std::isfinite(l) && std::fabs(double(l) - len) <= 4e-7 * len + 1e-44;
            if (len < 1e-29 && l == 0.0f) ok = true;
            ADV_EXPECT(f_l, ok, "v=" + hx(v) + " got=" + hx(l) + adv::fmt(" want=%.9g", len));
        }
    }
    f_n.report();
    f_l.report();
}

// safe_length's contract: "Length of v without overflow for finite v". For a finite v whose
// length exceeds FLT_MAX the result cannot be exact, but it must not overflow to +Inf (the
// callers compare it with 1 and divide by it).
TEST_CASE("adversarial: safe_length of finite vectors longer than FLT_MAX stays finite", "[adversarial][math]")
{
    adv::Rng rng(0xad0003);
    Failures f("pdfsim_safe_length (|v| > FLT_MAX)");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        pdfsim_float3 v = adv::unit_vec3(rng) * adv::log_range(rng, 126, 127.999);
        if (i % 4 == 0) v = pdfsim_float3(FLT_MAX, FLT_MAX * float(rng.uniform()), FLT_MAX * float(rng.uniform()));
        if (!adv::fin3(v)) continue;
        ++f.inputs;
        float l = pdfsim_safe_length(v);
        ADV_EXPECT(f, std::isfinite(l) && l > 0.0f, "v=" + hx(v) + " got=" + hx(l));
    }
    f.report();
}

// safe_normalize promises the fallback only for zero, denormal-tiny or non-finite v. Vectors
// whose largest component is a normal float (>= FLT_MIN) are not denormal-tiny, and every
// one of them can be normalized in float32 (1 / m stays finite down to 2.9e-39).
TEST_CASE("adversarial: safe_normalize normalizes every vector with a normal-range component", "[adversarial][math]")
{
    adv::Rng rng(0xad0004);
    Failures f("pdfsim_safe_normalize (tiny normal-range v)");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        pdfsim_float3 u = adv::unit_vec3(rng);
        float m = adv::log_range(rng, -126, -90);
        pdfsim_float3 v = u * m;
        float mx = std::max(std::fabs(v.x), std::max(std::fabs(v.y), std::fabs(v.z)));
        if (!(mx >= FLT_MIN)) continue;
        ++f.inputs;
        pdfsim_float3 fb(0.0f, 0.0f, 1.0f);
        pdfsim_float3 n = pdfsim_safe_normalize(v, fb);
        double len = adv::len3(v);
        double e = std::fabs(n.x - v.x / len) + std::fabs(n.y - v.y / len) + std::fabs(n.z - v.z / len);
        ADV_EXPECT(f, e <= 1e-5, "v=" + hx(v) + " fallback=+z got=" + hx(n));
    }
    f.report();
}

TEST_CASE("adversarial: math.h expm1, log1p and orthonormal_basis", "[adversarial][math]")
{
    adv::Rng rng(0xad0005);
    Failures f_e("pdfsim_expm1"), f_l("pdfsim_log1p"), f_b("pdfsim_orthonormal_basis");
    double max_rel_e = 0.0, max_rel_l = 0.0;
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        float x = adv::any_float(rng);
        if (i % 3 == 0) x = float((rng.uniform() * 2.0 - 1.0) * (rng.coin() ? 1.0 : 0.6));  // the series/exp seam
        if (i % 7 == 0) x = adv::log_float(rng) * 1e-20f;

        ++f_e.inputs;
        float e = pdfsim_expm1(x);
        if (std::isfinite(x) && x <= 88.72f)
        {
            ADV_EXPECT(f_e, std::isfinite(e) && e >= -1.0f, "x=" + hx(x) + " got=" + hx(e));
            double ref = std::expm1(double(x));
            if (x >= -87.0f && std::isfinite(float(ref)))
            {
                double rel = std::fabs(double(e) - ref) / std::max(std::fabs(ref), 1e-300);
                if (std::fabs(ref) < 1e-37) rel = std::fabs(double(e) - ref) / 1e-37;  // denormal results
                max_rel_e = std::max(max_rel_e, rel);
                ADV_EXPECT(f_e, rel <= 3e-7, "x=" + hx(x) + " got=" + hx(e) + adv::fmt(" want=%.9g rel=%.3g", ref, rel));
            }
        }
        if (x == -INFINITY) ADV_EXPECT(f_e, e == -1.0f, "x=-Inf got=" + hx(e));

        ++f_l.inputs;
        float l = pdfsim_log1p(x);
        if (!(x > -1.0f)) ADV_EXPECT(f_l, l == -FLT_MAX, "x=" + hx(x) + " got=" + hx(l));
        else if (std::isfinite(x))
        {
            double ref = std::log1p(double(x));
            double err = std::fabs(double(l) - ref);
            double rel = err / std::max(std::fabs(ref), 1e-300);
            // Relative error of a few ulps; denormal x additionally loses bits in x / (2 + x).
            bool ok = std::isfinite(l) && (err <= 3e-7 * std::fabs(ref) + 4.2e-45);
            if (std::fabs(ref) >= 1e-37) max_rel_l = std::max(max_rel_l, rel);
            ADV_EXPECT(f_l, ok, "x=" + hx(x) + " got=" + hx(l) + adv::fmt(" want=%.9g", ref));
        }

        // Orthonormal basis around a unit n.
        ++f_b.inputs;
        pdfsim_float3 n = adv::unit_vec3(rng);
        pdfsim_float3 t(7.0f), b(7.0f);
        pdfsim_orthonormal_basis(n, t, b);
        double tn = double(t.x) * n.x + double(t.y) * n.y + double(t.z) * n.z;
        double bn = double(b.x) * n.x + double(b.y) * n.y + double(b.z) * n.z;
        double tb = double(t.x) * b.x + double(t.y) * b.y + double(t.z) * b.z;
        ADV_EXPECT(f_b, adv::is_unit(t) && adv::is_unit(b) && std::fabs(tn) <= 1e-5 && std::fabs(bn) <= 1e-5 && std::fabs(tb) <= 1e-5,
                   "n=" + hx(n) + " t=" + hx(t) + " b=" + hx(b));
    }
    std::printf("[adversarial] expm1 max relative error %.3g, log1p %.3g\n", max_rel_e, max_rel_l);
    f_e.report();
    f_l.report();
    f_b.report();
}

TEST_CASE("adversarial: packing.h half floats", "[adversarial][packing]")
{
    adv::Rng rng(0xad0006);
    Failures f_h("pdfsim_f32_to_f16"), f_f("pdfsim_f16_to_f32"), f_p("pdfsim_pack_half2"), f_u("pdfsim_unpack_half2");
    auto check_f16 = [&](float x) {
        ++f_h.inputs;
        std::uint32_t h = pdfsim_f32_to_f16(x);
        ADV_EXPECT(f_h, h <= 0xffffu && h == ref_f16(x), "f=" + hx(x) + " got=" + hx(h) + " want=" + hx(ref_f16(x)));
    };
    // Every half-precision boundary, +-4096 ulps around it, both signs.
    const float seams[] = {65504.0f, 65520.0f, 6.103515625e-05f, 5.9604644775390625e-08f, 2.98023223876953125e-08f, 1.0f, 2048.0f};
    for (float s : seams)
        for (int d = -4096; d <= 4096; ++d)
        {
            float v = adv::bitsf(std::uint32_t(std::int64_t(adv::fbits(s)) + d));
            check_f16(v);
            check_f16(-v);
        }
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        float x = adv::any_float(rng);
        if (i % 2 == 0) x = adv::log_range(rng, -26, 17) * (rng.coin() ? 1.0f : -1.0f);
        check_f16(x);

        float y = adv::any_float(rng);
        ++f_p.inputs;
        std::uint32_t p = pdfsim_pack_half2(x, y);
        ADV_EXPECT(f_p, p == (ref_f16(x) | (ref_f16(y) << 16)), "a=" + hx(x) + " b=" + hx(y) + " got=" + hx(p));

        std::uint32_t q = rng.u32();
        ++f_u.inputs;
        pdfsim_float2 uq = pdfsim_unpack_half2(q);
        ADV_EXPECT(f_u, adv::same_bits(uq.x, pdfsim_f16_to_f32(q & 0xffffu)) && adv::same_bits(uq.y, pdfsim_f16_to_f32(q >> 16)),
                   "p=" + hx(q));
        // Finite halves unpack to finite floats that re-pack to the same bits.
        for (std::uint32_t hh : {q & 0xffffu, q >> 16})
        {
            ++f_f.inputs;
            float v = pdfsim_f16_to_f32(hh);
            bool nan_half = ((hh >> 10) & 0x1fu) == 31u && (hh & 0x3ffu) != 0u;
            if (nan_half) ADV_EXPECT(f_f, std::isnan(v), "h=" + hx(hh) + " got=" + hx(v));
            else ADV_EXPECT(f_f, pdfsim_f32_to_f16(v) == hh && ref_f16(v) == hh, "h=" + hx(hh) + " got=" + hx(v));
        }
    }
    // Every half, exhaustively, also with garbage in the upper 16 bits (ignored).
    for (std::uint32_t hh = 0; hh < 0x10000u; ++hh)
    {
        ++f_f.inputs;
        float v = pdfsim_f16_to_f32(hh);
        float vg = pdfsim_f16_to_f32(hh | (rng.u32() << 16));
        bool nan_half = ((hh >> 10) & 0x1fu) == 31u && (hh & 0x3ffu) != 0u;
        ADV_EXPECT(f_f, adv::same_bits(v, vg), "h=" + hx(hh));
        if (!nan_half) ADV_EXPECT(f_f, pdfsim_f32_to_f16(v) == hh, "h=" + hx(hh) + " got=" + hx(v));
    }
    f_h.report();
    f_f.report();
    f_p.report();
    f_u.report();
}

TEST_CASE("adversarial: packing.h unorm", "[adversarial][packing]")
{
    adv::Rng rng(0xad0007);
    Failures f_p("pdfsim_pack_unorm"), f_u("pdfsim_unpack_unorm");
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        std::uint32_t bits = 1u + rng.below(24);  // documented 1..24
        if (i % 8 == 0) bits = 24u;
        if (i % 8 == 1) bits = 16u;
        float x = adv::any_float(rng);
        if (i % 3 == 0) x = float(rng.uniform());
        if (i % 11 == 0) x = 1.0f;
        std::uint32_t mask = (1u << bits) - 1u;

        ++f_p.inputs;
        std::uint32_t q = pdfsim_pack_unorm(x, bits);
        float xc = pdfsim_clamp_finite(x, 0.0f, 1.0f);
        double want = std::floor(double(xc) * double(mask) + 0.5);
        ADV_EXPECT(f_p, q <= mask, "x=" + hx(x) + adv::fmt(" bits=%u got=%u max=%u", bits, q, mask));
        ADV_EXPECT(f_p, std::fabs(double(q) - want) <= 1.0, "x=" + hx(x) + adv::fmt(" bits=%u got=%u want=%.0f", bits, q, want));

        ++f_u.inputs;
        std::uint32_t qq = (i % 4 == 0) ? mask : ((i % 4 == 1) ? 0u : (rng.u32() & mask));
        float u = pdfsim_unpack_unorm(qq, bits);
        ADV_EXPECT(f_u, adv::in01(u), adv::fmt("q=%u bits=%u got=", qq, bits) + hx(u));
        if (qq == mask) ADV_EXPECT(f_u, u == 1.0f, adv::fmt("q=%u bits=%u got=", qq, bits) + hx(u));
        if (qq == 0u) ADV_EXPECT(f_u, u == 0.0f, adv::fmt("q=%u bits=%u got=", qq, bits) + hx(u));

    }
    f_p.report();
    f_u.report();
}

TEST_CASE("adversarial: packing.h octahedral maps", "[adversarial][packing]")
{
    adv::Rng rng(0xad0008);
    Failures f_e("pdfsim_oct_encode"), f_d("pdfsim_oct_decode"), f_p("pdfsim_pack_oct"), f_u("pdfsim_unpack_oct");
    double worst16 = 0.0;
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        pdfsim_float3 v = adv::any_vec3(rng);
        pdfsim_float3 n = pdfsim_safe_normalize(v, pdfsim_float3(0.0f, 0.0f, 1.0f));

        ++f_e.inputs;
        pdfsim_float2 e = pdfsim_oct_encode(v);
        ADV_EXPECT(f_e, adv::in_range(e.x, -1.0f, 1.0f) && adv::in_range(e.y, -1.0f, 1.0f), "v=" + hx(v) + " got=" + hx(e));
        pdfsim_float3 back = pdfsim_oct_decode(e);
        ADV_EXPECT(f_e, chord2(back, n) <= 1e-11f, "v=" + hx(v) + " e=" + hx(e) + " decoded=" + hx(back));

        ++f_d.inputs;
        pdfsim_float2 g = adv::any_vec2(rng);
        if (i % 2 == 0) g = pdfsim_float2(float(rng.uniform() * 2.0 - 1.0), float(rng.uniform() * 2.0 - 1.0));
        pdfsim_float3 dd = pdfsim_oct_decode(g);
        ADV_EXPECT(f_d, adv::is_unit(dd), "e=" + hx(g) + " got=" + hx(dd));

        ++f_p.inputs;
        std::uint32_t bits = 2u + rng.below(15);  // documented 2..16
        if (i % 4 == 0) bits = 16u;
        std::uint32_t p = pdfsim_pack_oct(v, bits);
        std::uint64_t lim = std::uint64_t(1) << (2 * bits);
        ADV_EXPECT(f_p, std::uint64_t(p) < lim, "v=" + hx(v) + adv::fmt(" bits=%u got=0x%08x", bits, p));
        pdfsim_float3 w = pdfsim_unpack_oct(p, bits);
        ADV_EXPECT(f_p, adv::is_unit(w), "v=" + hx(v) + adv::fmt(" bits=%u p=0x%08x", bits, p) + " unpacked=" + hx(w));
        // "Precise" encoding: never clearly worse than plain rounding of q = (e + 1) h, h = 2^(bits-1) - 1
        // (the grid documented in packing.h), both decoded by pdfsim_unpack_oct. packing.h keeps a
        // candidate only when it beats the rounded one by 1/32 of the squared chord (so near-ties pick
        // the same code on every compiler), and its float rounding can differ from this double one at
        // a half step: allowed 1/0.96875 plus 3 % for the float rounding of the errors.
        double h = double((1u << (bits - 1u)) - 1u);
        std::uint32_t rx = std::uint32_t(std::floor(double(pdfsim_clamp_finite(e.x + 1.0f, 0.0f, 2.0f)) * h + 0.5));
        std::uint32_t ry = std::uint32_t(std::floor(double(pdfsim_clamp_finite(e.y + 1.0f, 0.0f, 2.0f)) * h + 0.5));
        float err_round = chord2(pdfsim_unpack_oct(rx | (ry << bits), bits), n);
        float err_pack = chord2(w, n);
        ADV_EXPECT(f_p, err_pack <= err_round * 1.065f + 1e-30f, "v=" + hx(v) + adv::fmt(" bits=%u err_pack=%.9g err_round=%.9g", bits, err_pack, err_round));
        if (bits == 16u) worst16 = std::max(worst16, double(err_pack));
        // The coordinate axes survive the round trip exactly (packing.h).
        if ((v.x == 0.0f) + (v.y == 0.0f) + (v.z == 0.0f) == 2 && adv::fin3(v) && !adv::is_zero3(v))
            ADV_EXPECT(f_p, adv::len3(w - n) == 0.0, "axis v=" + hx(v) + adv::fmt(" bits=%u", bits) + " unpacked=" + hx(w));

        ++f_u.inputs;
        std::uint32_t q = (i % 3 == 0) ? rng.u32() : adv::any_uint(rng);
        pdfsim_float3 uq = pdfsim_unpack_oct(q, bits);
        ADV_EXPECT(f_u, adv::is_unit(uq), adv::fmt("p=0x%08x bits=%u got=", q, bits) + hx(uq));
    }
    std::printf("[adversarial] pack_oct(16 bits) worst angle %.3g rad (chord)\n", std::sqrt(worst16));
    f_e.report();
    f_d.report();
    f_p.report();
    f_u.report();
}

TEST_CASE("adversarial: rng.h", "[adversarial][rng]")
{
    adv::Rng rng(0xad0009);
    Failures f_h("pdfsim_hash_u32"), f_i("pdfsim_rng_init"), f_n32("pdfsim_rng_next_u32"), f_n("pdfsim_rng_next");
    std::uint64_t ones[32] = {};
    double sum = 0.0;
    std::uint64_t n_next = 0;
    for (std::uint64_t i = 0; i < kN; ++i)
    {
        std::uint32_t v = (i % 2 == 0) ? std::uint32_t(i) : adv::any_uint(rng);
        ++f_h.inputs;
        std::uint32_t h = pdfsim_hash_u32(v);
        ADV_EXPECT(f_h, h == pdfsim_hash_u32(v), "v=" + hx(v));
        if (i % 2 == 0)
            for (int b = 0; b < 32; ++b) ones[b] += (h >> b) & 1u;

        ++f_i.inputs;
        pdfsim_uint2 px(adv::any_uint(rng), adv::any_uint(rng));
        std::uint32_t frame = adv::any_uint(rng), stream = adv::any_uint(rng);
        PdfsimRng g = pdfsim_rng_init(px, frame, stream);
        PdfsimRng g2 = pdfsim_rng_init(px, frame, stream);
        ADV_EXPECT(f_i, g.state == g2.state, "deterministic");

        ++f_n32.inputs;
        PdfsimRng s;
        s.state = (i % 5 == 0) ? adv::any_uint(rng) : rng.u32();
        PdfsimRng s2 = s;
        std::uint32_t a = pdfsim_rng_next_u32(s);
        ADV_EXPECT(f_n32, s.state == s2.state + 0x9e3779b9u && a == pdfsim_hash_u32(s.state), "state=" + hx(s2.state));

        for (int k = 0; k < 2; ++k)
        {
            ++f_n.inputs;
            ++n_next;
            float u = pdfsim_rng_next(g);
            sum += u;
            ADV_EXPECT(f_n, std::isfinite(u) && u >= 0.0f && u < 1.0f, "got=" + hx(u));
        }
    }
    double n_half = double((kN + 1) / 2) / 2.0;  // half of the hashed inputs
    for (int b = 0; b < 32; ++b)
    {
        INFO("hash output bit " << b << " set " << ones[b] << " of " << n_half);
        CHECK(std::fabs(double(ones[b]) - n_half) <= 6.0 * std::sqrt(n_half * 0.25));
    }
    double mean = sum / double(n_next);
    INFO("mean of pdfsim_rng_next " << mean);
    CHECK(std::fabs(mean - 0.5) <= 6.0 * std::sqrt(1.0 / 12.0 / double(n_next)));
    f_h.report();
    f_i.report();
    f_n32.report();
    f_n.report();
}

TEST_CASE("adversarial: params.h defaults", "[adversarial][params]")
{
    // pdfsim_params_default takes no input: one call, checked field by field against params.h.
    PdfsimParams p = pdfsim_params_default();
    CHECK(p.heuristic == PDFSIM_HEURISTIC_HYBRID);
    CHECK(p.normalization == PDFSIM_NORMALIZATION_INV_M);
    CHECK(p.acceptance == PDFSIM_ACCEPTANCE_SOFT);
    CHECK(p.hybrid_count == PDFSIM_HYBRID_COUNT_LOBE);
    CHECK(p.initial_candidates >= 1u);
    CHECK(p.initial_candidates <= PDFSIM_MAX_INITIAL_CANDIDATES);
    CHECK(p.spatial_samples <= PDFSIM_MAX_SPATIAL_SAMPLES);
    CHECK(p.estimator_cap >= 1.0f);
    CHECK(p.estimator_cap <= PDFSIM_LOBE_MAX_COUNT - 1.0f);
    CHECK(p.bias_correction == PDFSIM_BIAS_CORRECTION_OFF);
    CHECK(p.temporal_search_radius <= PDFSIM_MAX_TEMPORAL_SEARCH_RADIUS);
    CHECK(p.visibility_change_factor >= 0.0f);
    CHECK(p.visibility_change_factor <= 1.0f);
    CHECK(p.history_rise_ratio == 2.0f);
}
