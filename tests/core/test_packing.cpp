// tests/core/test_packing.cpp - packing.h: half floats, unorm, octahedral unit vectors.
//
// Expected values: the compiler's own IEEE 754 binary16 conversion (GCC 12 on x86-64
// implements _Float16 with round-to-nearest-even, libgcc __truncsfhf2 / __extendhfsf2 or F16C),
// exact integer arithmetic, and double-precision geometry written here.
#include <catch2/catch.hpp>

#include <pdfsim/pdfsim.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include "core_test_util.hpp"

using namespace pdfsim;
using coretest::bits_f32;
using coretest::f32_bits;

namespace {

std::uint32_t compiler_f16(float f)
{
    _Float16 h = static_cast<_Float16>(f);
    std::uint16_t b;
    std::memcpy(&b, &h, 2);
    return b;
}

float compiler_f16_to_f32(std::uint32_t bits)
{
    std::uint16_t b = static_cast<std::uint16_t>(bits);
    _Float16 h;
    std::memcpy(&h, &b, 2);
    return static_cast<float>(h);
}

bool half_is_nan(std::uint32_t h) { return (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0u; }

// Compares pdfsim_f32_to_f16 with the compiler for one float32 bit pattern. NaN inputs must
// give the documented quiet NaN 0x7e00 with the input's sign (the compiler's result is only
// required to be a NaN: payload propagation is not the contract).
struct F16Checker
{
    std::uint64_t checked = 0;
    std::uint64_t mismatches = 0;
    std::uint32_t first_bad = 0;
    std::uint32_t first_got = 0;
    std::uint32_t first_want = 0;

    void check(std::uint32_t bits)
    {
        ++checked;
        float f = bits_f32(bits);
        std::uint32_t got = pdfsim_f32_to_f16(f);
        std::uint32_t want = compiler_f16(f);
        bool ok;
        if (std::isnan(f))
            ok = half_is_nan(want) && got == (((bits >> 16) & 0x8000u) | 0x7e00u);
        else
            ok = got == want;
        if (!ok)
        {
            if (mismatches == 0)
            {
                first_bad = bits;
                first_got = got;
                first_want = want;
            }
            ++mismatches;
        }
    }
};

}  // namespace

TEST_CASE("core.packing: f32_to_f16 equals the compiler's round-to-nearest-even conversion", "[core][packing]")
{
    F16Checker c;
    coretest::Rng rng(0x16161616u);

    // (1) every 256th float32 bit pattern (2^24 patterns over the whole 32-bit space), and the
    // same stride with a varying low byte so the lowest mantissa bits are not always 0.
    for (std::uint32_t i = 0; i < (1u << 24); ++i)
    {
        c.check(i << 8);
        c.check((i << 8) | ((i * 0x9e37u) & 0xffu));
    }

    // (2) every exponent around the half range (float32 biased exponent 98..144, i.e. 2^-29 ..
    // 2^17, which covers zero-flush, the half denormals, the normals and the overflow to Inf).
    // `shift` is the number of float32 mantissa bits that rounding removes: 13 for half normals,
    // 126 - e for half denormals (capped at the 23-bit field; at e = 102 the tie is the implicit
    // bit, i.e. field 0). For every kept-bit value: a window around the tie, the smallest and
    // largest rounding patterns and random ones; for a few kept-bit values: every one of the
    // lowest 13 rounding bits (mantissa step 1) under several patterns of the upper ones.
    for (std::uint32_t sign = 0; sign < 2; ++sign)
    {
        for (std::uint32_t e = 98; e <= 144; ++e)
        {
            std::uint32_t shift = e >= 113 ? 13u : (e >= 103 ? 126u - e : 23u);
            std::uint32_t mask = (1u << shift) - 1u;
            std::uint32_t tie = e == 102 ? 0u : (1u << (shift - 1u));
            std::uint32_t keep_count = 1u << (23u - shift);
            auto emit = [&](std::uint32_t keep, std::uint32_t r) {
                std::uint32_t field = ((keep << shift) | (r & mask)) & 0x7fffffu;
                c.check((sign << 31) | (e << 23) | field);
            };
            for (std::uint32_t keep = 0; keep < keep_count; ++keep)
            {
                for (std::uint32_t d = 0; d <= 32; ++d) emit(keep, tie + d - 16u);
                for (std::uint32_t d = 0; d <= 16; ++d)
                {
                    emit(keep, d);
                    emit(keep, mask - d);
                }
                for (int k = 0; k < 16; ++k) emit(keep, rng.next_u32());
            }
            std::vector<std::uint32_t> keeps = {0u, 1u, 2u, 0x155u, 0x2aau, keep_count - 2u, keep_count - 1u};
            for (int k = 0; k < 4; ++k) keeps.push_back(rng.next_u32());
            std::vector<std::uint32_t> highs = {0u};
            if (shift > 13u)
            {
                highs.push_back(tie >> 13);
                highs.push_back((tie >> 13) - 1u);
                highs.push_back(mask >> 13);
            }
            for (std::uint32_t keep : keeps)
                for (std::uint32_t hi : highs)
                    for (std::uint32_t lo = 0; lo < 8192u; ++lo) emit(keep & (keep_count - 1u), (hi << 13) | lo);
        }
    }

    // (3) NaN patterns (quiet and signalling, both signs) and the float32 denormals.
    for (std::uint32_t sign = 0; sign < 2; ++sign)
    {
        for (int k = 0; k < 4096; ++k)
        {
            std::uint32_t payload = (rng.next_u32() & 0x7fffffu) | 1u;
            c.check((sign << 31) | 0x7f800000u | payload);
            c.check((sign << 31) | (rng.next_u32() & 0x7fffffu));
        }
        c.check((sign << 31) | 0x7fc00000u);
        c.check((sign << 31) | 0x7f800001u);
        c.check((sign << 31) | 0x7fffffffu);
    }

    INFO("checked " << c.checked << " patterns; first mismatch: float bits 0x" << std::hex << c.first_bad
                    << " -> got 0x" << c.first_got << ", compiler 0x" << c.first_want);
    CHECK(c.checked > 40000000u);
    REQUIRE(c.mismatches == 0u);
}

TEST_CASE("core.packing: f32_to_f16 special values and boundaries", "[core][packing]")
{
    // Values from IEEE 754 binary16: max finite 65504 (0x7bff); 65520 is the tie between 65504
    // and 65536 (= Inf), and ties go to the even significand, i.e. to Inf. Smallest denormal
    // 2^-24 (0x0001); 2^-25 is the tie between 0 and 2^-24 and goes to 0 (even).
    CHECK(pdfsim_f32_to_f16(0.0f) == 0x0000u);
    CHECK(pdfsim_f32_to_f16(-0.0f) == 0x8000u);
    CHECK(pdfsim_f32_to_f16(1.0f) == 0x3c00u);
    CHECK(pdfsim_f32_to_f16(-2.0f) == 0xc000u);
    CHECK(pdfsim_f32_to_f16(65504.0f) == 0x7bffu);
    CHECK(pdfsim_f32_to_f16(65519.0f) == 0x7bffu);
    CHECK(pdfsim_f32_to_f16(std::nextafter(65520.0f, 0.0f)) == 0x7bffu);
    CHECK(pdfsim_f32_to_f16(65520.0f) == 0x7c00u);
    CHECK(pdfsim_f32_to_f16(-65520.0f) == 0xfc00u);
    CHECK(pdfsim_f32_to_f16(1e30f) == 0x7c00u);
    CHECK(pdfsim_f32_to_f16(std::numeric_limits<float>::infinity()) == 0x7c00u);
    CHECK(pdfsim_f32_to_f16(-std::numeric_limits<float>::infinity()) == 0xfc00u);
    CHECK(pdfsim_f32_to_f16(std::numeric_limits<float>::quiet_NaN()) == 0x7e00u);
    CHECK(pdfsim_f32_to_f16(0x1.0p-24f) == 0x0001u);
    CHECK(pdfsim_f32_to_f16(0x1.0p-25f) == 0x0000u);
    CHECK(pdfsim_f32_to_f16(std::nextafter(0x1.0p-25f, 1.0f)) == 0x0001u);
    CHECK(pdfsim_f32_to_f16(0x1.8p-24f) == 0x0002u);  // 1.5 * 2^-24: tie between 1 and 2 -> 2 (even)
    CHECK(pdfsim_f32_to_f16(0x1.0p-14f) == 0x0400u);  // smallest normal half
    CHECK(pdfsim_f32_to_f16(0x1.ff8p-15f) == 0x03ffu);  // largest denormal 1023 * 2^-24
    CHECK(pdfsim_f32_to_f16(0x1.ffcp-15f) == 0x0400u);  // 1023.5 * 2^-24: tie, to even = smallest normal
    CHECK(pdfsim_f32_to_f16(std::numeric_limits<float>::denorm_min()) == 0x0000u);
    CHECK(pdfsim_f32_to_f16(1.0f + 0x1.0p-11f) == 0x3c00u);  // tie at 1 + half ulp -> even (1.0)
    CHECK(pdfsim_f32_to_f16(1.0f + 0x1.8p-10f) == 0x3c02u);  // tie at 1 + 1.5 ulp -> even (1 + 2 ulp)
}

TEST_CASE("core.packing: f16_to_f32 equals the compiler's conversion for all 65536 halves", "[core][packing]")
{
    // Every half is exactly representable as a float32, so the conversion is exact and the
    // compiler's result is the unique right answer (bit for bit) except for NaN payloads.
    int mismatches = 0;
    std::uint32_t first = 0;
    for (std::uint32_t h = 0; h < 65536u; ++h)
    {
        float got = pdfsim_f16_to_f32(h);
        float want = compiler_f16_to_f32(h);
        bool ok;
        if (half_is_nan(h))
        {
            // A NaN with the half's sign; its payload is the half's (shifted), possibly quieted.
            std::uint32_t g = f32_bits(got);
            std::uint32_t payload = (g & 0x7fffffu) >> 13;
            ok = std::isnan(got) && (g >> 31) == (h >> 15) && (payload == (h & 0x3ffu) || payload == ((h & 0x3ffu) | 0x200u)) &&
                 (g & 0x1fffu) == 0u;
        }
        else
            ok = f32_bits(got) == f32_bits(want);
        if (!ok && mismatches++ == 0) first = h;
    }
    INFO("first mismatch at half 0x" << std::hex << first);
    REQUIRE(mismatches == 0);

    // The round trip half -> float -> half is the identity for every non-NaN half.
    int rt_bad = 0;
    for (std::uint32_t h = 0; h < 65536u; ++h)
        if (!half_is_nan(h) && pdfsim_f32_to_f16(pdfsim_f16_to_f32(h)) != h) ++rt_bad;
    REQUIRE(rt_bad == 0);
    // Upper bits of the argument are ignored ("low 16 bits of h").
    CHECK(f32_bits(pdfsim_f16_to_f32(0xabcd3c00u)) == f32_bits(1.0f));
}

TEST_CASE("core.packing: pack_half2 / unpack_half2 round trip", "[core][packing]")
{
    // Expected: each lane is the compiler's half conversion of that lane's float; a in the low
    // 16 bits, b in the high 16 bits (contract of pdfsim_pack_half2).
    coretest::Rng rng(0x4a1f2u);
    int bad = 0;
    for (int i = 0; i < 200000; ++i)
    {
        float a = static_cast<float>(rng.uniform(-70000.0, 70000.0) * rng.log_uniform(1e-9, 1.0));
        float b = bits_f32(rng.next_u32());
        if (std::isnan(b)) b = 0.5f;
        std::uint32_t p = pdfsim_pack_half2(a, b);
        glm::vec2 u = pdfsim_unpack_half2(p);
        bool ok = (p & 0xffffu) == compiler_f16(a) && (p >> 16) == compiler_f16(b) &&
                  f32_bits(u.x) == f32_bits(compiler_f16_to_f32(compiler_f16(a))) &&
                  f32_bits(u.y) == f32_bits(compiler_f16_to_f32(compiler_f16(b)));
        if (!ok) ++bad;
    }
    REQUIRE(bad == 0);
    CHECK(pdfsim_pack_half2(1.0f, -2.0f) == 0xc0003c00u);
    glm::vec2 u = pdfsim_unpack_half2(0xc0003c00u);
    CHECK(u.x == 1.0f);
    CHECK(u.y == -2.0f);
}

TEST_CASE("core.packing: unorm pack/unpack", "[core][packing]")
{
    // Expected: q = round(x (2^bits - 1)) computed in double. The SDK computes in float, so
    // where x (2^bits - 1) lies within float rounding of a .5 tie either neighbour is accepted.
    coretest::Rng rng(0x0707u);
    for (std::uint32_t bits = 1; bits <= 24; ++bits)
    {
        INFO("bits = " << bits);
        const double scale = double((1u << bits) - 1u);
        const std::uint32_t qmax = (1u << bits) - 1u;
        int bad_round = 0, bad_grid = 0;
        for (int i = 0; i < 20000; ++i)
        {
            float x = static_cast<float>(rng.uniform());
            double d = double(x) * scale;
            std::uint32_t q = pdfsim_pack_unorm(x, bits);
            double frac = d - std::floor(d);
            double tol = 4.0 * scale * 0x1.0p-24 + 1e-9;  // float rounding of x * scale + 0.5
            bool ok = std::fabs(frac - 0.5) > tol ? q == std::uint32_t(std::floor(d + 0.5))
                                                  : (q == std::uint32_t(std::floor(d)) || q == std::uint32_t(std::ceil(d)));
            if (!ok || q > qmax) ++bad_round;
        }
        // Grid points survive the round trip exactly: pack(unpack(q)) == q (every q up to 16
        // bits, a sample of about 65536 above), and unpack(q) = q / (2^bits - 1) correctly rounded.
        std::uint32_t step = bits <= 16 ? 1u : (qmax / 65536u + 1u);
        for (std::uint64_t q = 0; q <= qmax; q += step)
        {
            if (pdfsim_pack_unorm(pdfsim_unpack_unorm(std::uint32_t(q), bits), bits) != q) ++bad_grid;
            double back = double(pdfsim_unpack_unorm(std::uint32_t(q), bits));
            if (std::fabs(back - double(q) / scale) > 0x1.0p-24) ++bad_grid;
        }
        CHECK(bad_round == 0);
        CHECK(bad_grid == 0);
        // The end points and clamping (contract: x in [0, 1], NaN gives 0): the result always fits
        // in `bits` bits.
        CHECK(pdfsim_unpack_unorm(0u, bits) == 0.0f);
        CHECK(pdfsim_unpack_unorm(qmax, bits) == 1.0f);
        CHECK(pdfsim_pack_unorm(0.0f, bits) == 0u);
        CHECK(pdfsim_pack_unorm(1.0f, bits) == qmax);
        CHECK(pdfsim_pack_unorm(std::nextafter(1.0f, 0.0f), bits) <= qmax);
        CHECK(pdfsim_pack_unorm(-0.5f, bits) == 0u);
        CHECK(pdfsim_pack_unorm(7.0f, bits) == qmax);
        CHECK(pdfsim_pack_unorm(std::numeric_limits<float>::quiet_NaN(), bits) == 0u);
        CHECK(pdfsim_pack_unorm(std::numeric_limits<float>::infinity(), bits) == qmax);
        CHECK(pdfsim_pack_unorm(-std::numeric_limits<float>::infinity(), bits) == 0u);
    }
    // Round-trip error of 16 bits is at most half a step (1 / 65535 / 2) plus float rounding.
    double worst = 0.0;
    for (int i = 0; i < 100000; ++i)
    {
        float x = static_cast<float>(rng.uniform());
        worst = std::max(worst, std::fabs(double(pdfsim_unpack_unorm(pdfsim_pack_unorm(x, 16u), 16u)) - double(x)));
    }
    CHECK(worst <= 0.5 / 65535.0 + 1e-7);
}

namespace {

// Octahedral map in double, written from Cigolle et al. 2014 (independent of packing.h).
void oct_encode_d(coretest::D3 n, double& ex, double& ey)
{
    double l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
    double px = n.x / l1, py = n.y / l1;
    if (n.z < 0.0)
    {
        double ox = (1.0 - std::fabs(py)) * (px >= 0.0 ? 1.0 : -1.0);
        double oy = (1.0 - std::fabs(px)) * (py >= 0.0 ? 1.0 : -1.0);
        px = ox;
        py = oy;
    }
    ex = px;
    ey = py;
}

coretest::D3 oct_decode_d(double x, double y)
{
    double z = 1.0 - std::fabs(x) - std::fabs(y);
    if (z < 0.0)
    {
        double ox = (1.0 - std::fabs(y)) * (x >= 0.0 ? 1.0 : -1.0);
        double oy = (1.0 - std::fabs(x)) * (y >= 0.0 ? 1.0 : -1.0);
        x = ox;
        y = oy;
    }
    return coretest::normalized({x, y, z});
}

}  // namespace

TEST_CASE("core.packing: octahedral 2 x 16 bits angular error on 10^6 random unit vectors", "[core][packing]")
{
    // Error measured in double against the float input. Bound derived here: the grid step in
    // the [-1, 1]^2 domain is h = 1 / 32767 (q = (e + 1) 32767, so 0 is on the grid); the nearest grid point is at most h / sqrt(2) away
    // (the grid includes the square's edges, so it stays inside the domain); the map
    // (x, y) -> (x, y, +-(1 - |x| - |y|)) (folded for z < 0) is piecewise linear with Jacobian
    // J^T J = [[2, +-1], [+-1, 2]], i.e. it stretches lengths by at most sqrt(3); the octahedron's
    // points lie at distance >= 1 / sqrt(3) from the origin, so normalization turns a
    // displacement s into an angle <= sqrt(3) s. Hence
    // error <= sqrt(3) * sqrt(3) * h / sqrt(2) = 3 h / sqrt(2) = 6.47e-5 rad for plain rounding,
    // and pack_oct (best of the 4 surrounding points, which include the rounded one) can only
    // do better (up to float rounding of its chord comparison). Measured (this test's seed):
    // precise 4.29e-5 rad max (0.00246 deg), plain rounding 6.37e-5 rad max.
    coretest::Rng rng(0x0c7a1u);
    const int n = 1000000;
    const double h = 1.0 / 32767.0;
    double max_best = 0.0, max_round = 0.0, sum_best = 0.0, sum_round = 0.0;
    int best_worse_than_round = 0;
    coretest::D3 worst_dir{0, 0, 1};
    for (int i = 0; i < n; ++i)
    {
        glm::vec3 vf = coretest::to_f3(coretest::uniform_sphere(rng));
        coretest::D3 v = coretest::normalized(coretest::to_d3(vf));
        glm::vec3 dec = pdfsim_unpack_oct(pdfsim_pack_oct(vf, 16u), 16u);
        double err_best = coretest::angle_between(coretest::to_d3(dec), v);
        // Plain rounding in double, for comparison.
        double ex, ey;
        oct_encode_d(v, ex, ey);
        double qx = std::floor((ex + 1.0) * 32767.0 + 0.5), qy = std::floor((ey + 1.0) * 32767.0 + 0.5);
        double err_round = coretest::angle_between(oct_decode_d(qx / 32767.0 - 1.0, qy / 32767.0 - 1.0), v);
        // packing.h switches from the rounded candidate only when another is closer by 1/32 of the
        // squared chord (cross-compiler determinism at ties), and its float rounding may pick the other
        // neighbour at a half step: allowed sqrt(1/0.96875) = 1.016 in angle, plus float noise.
        if (err_best > err_round * 1.032 + 3e-7) ++best_worse_than_round;
        if (err_best > max_best)
        {
            max_best = err_best;
            worst_dir = v;
        }
        max_round = std::max(max_round, err_round);
        sum_best += err_best;
        sum_round += err_round;
    }
    std::printf("[core.packing] octahedral 2x16 bits, %d random unit vectors: precise (best of 4) max %.4g rad "
                "(%.4g deg), mean %.4g rad; plain rounding max %.4g rad, mean %.4g rad; worst dir (%.6f, %.6f, %.6f)\n",
                n, max_best, max_best * 180.0 / coretest::kPi, sum_best / n, max_round, sum_round / n, worst_dir.x,
                worst_dir.y, worst_dir.z);
    CHECK(best_worse_than_round == 0);
    CHECK(max_round <= 3.0 * h / std::sqrt(2.0) + 1e-7);
    CHECK(max_best <= 3.0 * h / std::sqrt(2.0) + 1e-7);
    // Regression bound on the measured precise maximum (4.29e-5 rad), 5 % margin.
    CHECK(max_best <= 4.5e-5);
    // The precise variant must be clearly better than plain rounding in the worst case
    // (measured ratio 0.67; the header's comment says "about halves").
    CHECK(max_best <= 0.75 * max_round);
}

TEST_CASE("core.packing: octahedral encode/decode without quantization round-trips", "[core][packing]")
{
    // Expected: decode(encode(v)) = v up to float rounding (a few 1e-7 rad).
    coretest::Rng rng(0xe4c0u);
    double worst = 0.0;
    for (int i = 0; i < 200000; ++i)
    {
        glm::vec3 vf = coretest::to_f3(coretest::uniform_sphere(rng) * rng.log_uniform(1e-3, 1e3));
        glm::vec3 d = pdfsim_oct_decode(pdfsim_oct_encode(vf));
        worst = std::max(worst, coretest::angle_between(coretest::to_d3(d), coretest::to_d3(vf)));
    }
    CHECK(worst < 1e-6);
    // Zero and non-finite input encode +z (contract).
    glm::vec2 e0 = pdfsim_oct_encode(glm::vec3(0.0f));
    CHECK(e0.x == 0.0f);
    CHECK(e0.y == 0.0f);
    glm::vec2 en = pdfsim_oct_encode(glm::vec3(std::numeric_limits<float>::quiet_NaN(), 1.0f, 0.0f));
    CHECK(en.x == 0.0f);
    CHECK(en.y == 0.0f);
}

TEST_CASE("core.packing: octahedral decode of any input is a unit vector", "[core][packing]")
{
    // Contract: "any input is clamped to [-1, 1]^2; the result is unit length".
    coretest::Rng rng(0xdec0deu);
    const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, 1e30f, -1e30f, 1e-40f,
                              std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity(),
                              std::numeric_limits<float>::quiet_NaN()};
    int bad = 0;
    auto check = [&](glm::vec3 d) {
        double len = coretest::norm(coretest::to_d3(d));
        if (!(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z)) || std::fabs(len - 1.0) > 1e-6) ++bad;
    };
    for (float a : specials)
        for (float b : specials) check(pdfsim_oct_decode(glm::vec2(a, b)));
    for (int i = 0; i < 200000; ++i)
    {
        check(pdfsim_oct_decode(glm::vec2(float(rng.uniform(-3.0, 3.0)), float(rng.uniform(-3.0, 3.0)))));
        float a = bits_f32(rng.next_u32()), b = bits_f32(rng.next_u32());
        check(pdfsim_oct_decode(glm::vec2(a, b)));
        std::uint32_t bits = 1u + (rng.next_u32() % 16u);
        check(pdfsim_unpack_oct(rng.next_u32(), bits));
    }
    REQUIRE(bad == 0);
}

TEST_CASE("core.packing: octahedral 16-bit packing keeps the coordinate axes exact", "[core][packing][axes]")
{
    // Expected: +-x, +-y, +-z decode to themselves bit for bit (e.g. a flat floor's normal or a
    // light straight above). The axes map to octahedral coordinates with a 0 component, so this
    // needs 0 on the quantization grid.
    const glm::vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const glm::vec3& a : axes)
    {
        glm::vec3 d = pdfsim_unpack_oct(pdfsim_pack_oct(a, 16u), 16u);
        double err = coretest::angle_between(coretest::to_d3(d), coretest::to_d3(a));
        INFO("axis (" << a.x << ", " << a.y << ", " << a.z << ") decodes to (" << d.x << ", " << d.y << ", " << d.z
                      << "), angular error " << err << " rad");
        CHECK(d == a);
    }
}
