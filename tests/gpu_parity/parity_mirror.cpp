// tests/gpu_parity/parity_mirror.cpp - the C++ mirror of the parity shader: parity_body.h and the
// analytic bridge compiled with pdfsim.hpp (GLM), plus the input table, the scene and the
// comparison rules.
#include "parity_mirror.hpp"

#include <pdfsim/pdfsim.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace parity_cpu {
using namespace pdfsim;

// The buffers parity_body.h reads and writes while evaluate_cpu runs (one thread).
struct Io {
    const std::vector<uint32_t>* in = nullptr;
    const std::vector<uint32_t>* scene = nullptr;
    std::vector<uint32_t>* out = nullptr;
    std::vector<uint8_t>* kind = nullptr;
};
static Io g_io;

inline uint32_t parity_in_word(uint32_t i)
{
    if (i >= g_io.in->size()) throw std::out_of_range("parity body read input word " + std::to_string(i));
    return (*g_io.in)[i];
}
inline uint32_t parity_scene_word(int i)
{
    if (i < 0 || static_cast<size_t>(i) >= g_io.scene->size())
        throw std::out_of_range("parity bridge read scene word " + std::to_string(i));
    return (*g_io.scene)[static_cast<size_t>(i)];
}
inline void parity_store(uint32_t i, uint32_t bits, parity::Kind k)
{
    if (i >= g_io.out->size()) throw std::out_of_range("parity body wrote output word " + std::to_string(i));
    (*g_io.out)[i] = bits;
    (*g_io.kind)[i] = k;
}
inline uint32_t float_bits(float f)
{
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

#define PARITY_IN(i) parity_cpu::parity_in_word(i)
#define PARITY_SCENE(i) parity_cpu::parity_scene_word(i)
#define PARITY_STORE_U(i, u) parity_cpu::parity_store((i), (u), parity::kUint)
#define PARITY_STORE_X(i, f) parity_cpu::parity_store((i), parity_cpu::float_bits(f), parity::kExact)
#define PARITY_STORE_F(i, f) parity_cpu::parity_store((i), parity_cpu::float_bits(f), parity::kFloat)

#include "parity_layout.h"
#include "parity_bridge.h"
#include <pdfsim/stages.hpp>
#include "parity_bridge_bodies.h"
#include "parity_body.h"

}  // namespace parity_cpu

namespace parity {

uint32_t function_count() { return PARITY_FUNCTION_COUNT; }
uint32_t out_words() { return PARITY_OUT_WORDS; }
uint32_t row_words() { return PARITY_ROW_WORDS; }
uint32_t group_size() { return PARITY_GROUP_SIZE; }

namespace {

uint32_t fbits(float f) { return parity_cpu::float_bits(f); }
float bits_f(uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

// splitmix64: the same numbers on every platform (std:: distributions are not portable).
struct Rng {
    uint64_t s;
    uint64_t next()
    {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    uint32_t u32() { return static_cast<uint32_t>(next() >> 32); }
    float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }  // [0, 1)
    float signed_unit() { return 2.0f * uniform() - 1.0f; }
    float log_uniform(float lo, float hi)
    {
        return std::exp(std::log(lo) + (std::log(hi) - std::log(lo)) * uniform());
    }
    uint32_t below(uint32_t n) { return static_cast<uint32_t>(next() % n); }
    glm::vec3 unit_vector()
    {
        for (;;) {
            glm::vec3 v(signed_unit(), signed_unit(), signed_unit());
            float l2 = glm::dot(v, v);
            if (l2 > 1e-4f && l2 <= 1.0f) return v / std::sqrt(l2);
        }
    }
};

constexpr float kInf = std::numeric_limits<float>::infinity();
const float kNaN = bits_f(0x7fc00000u);
const float kNegNaN = bits_f(0xffc00000u);

// One scalar of an ordinary row: a mixture of the ranges the functions see in use.
float ordinary_scalar(Rng& r)
{
    uint32_t c = r.below(10);
    if (c < 3) return r.uniform();
    if (c < 5) return r.signed_unit();
    if (c < 8) return r.log_uniform(1e-6f, 1e4f);
    return static_cast<float>(r.below(41));
}
glm::vec3 ordinary_vector(Rng& r)
{
    uint32_t c = r.below(4);
    if (c < 2) return r.unit_vector();
    if (c == 2) return r.unit_vector() * r.uniform();
    return glm::vec3(ordinary_scalar(r), ordinary_scalar(r), ordinary_scalar(r));
}

struct RowBuilder {
    float f[PARITY_ROW_FLOATS];
    uint32_t u[PARITY_ROW_WORDS - PARITY_ROW_FLOATS];
};

RowBuilder ordinary_row(Rng& r)
{
    RowBuilder b;
    for (uint32_t k = 0; k < PARITY_ROW_FLOATS; ++k) b.f[k] = ordinary_scalar(r);
    for (uint32_t k : {0u, 4u, 12u, 16u}) {
        glm::vec3 v = ordinary_vector(r);
        b.f[k] = v.x;
        b.f[k + 1] = v.y;
        b.f[k + 2] = v.z;
    }
    // Lobe pairs: identical or nearly identical lobes for the similarity (slots 4..7 vs 0..3).
    uint32_t pair = r.below(10);
    if (pair < 2) {
        for (int k = 0; k < 4; ++k) b.f[4 + k] = b.f[k];
    } else if (pair < 4) {
        glm::vec3 a(b.f[0], b.f[1], b.f[2]);
        glm::vec3 p = a + r.unit_vector() * 1e-3f;
        b.f[4] = p.x;
        b.f[5] = p.y;
        b.f[6] = p.z;
        b.f[7] = b.f[3] * (1.0f + 1e-3f * r.signed_unit());
    }
    // Uniform numbers where functions want them (vmf_sample, reservoir streaming).
    if (r.below(2) == 0) {
        b.f[8] = r.uniform();
        b.f[9] = r.uniform();
        b.f[5] = r.uniform();
    }
    for (auto& w : b.u) w = r.u32();
    // Light ids: 0, 1, invalid, or any word.
    uint32_t idc = r.below(5);
    b.u[4] = idc == 0 ? 0u : (idc == 1 ? 1u : (idc == 2 ? 0xffffffffu : b.u[4]));
    return b;
}

void append(Table& t, const RowBuilder& b, const std::string& label)
{
    for (uint32_t k = 0; k < PARITY_ROW_FLOATS; ++k) t.words.push_back(fbits(b.f[k]));
    for (uint32_t k = 0; k < PARITY_ROW_WORDS - PARITY_ROW_FLOATS; ++k) t.words.push_back(b.u[k]);
    t.labels.push_back(label);
    ++t.rows;
}

std::string hexf(float v)
{
    std::ostringstream s;
    s << std::setprecision(9) << v << " (0x" << std::hex << std::setw(8) << std::setfill('0') << fbits(v) << ")";
    return s.str();
}

// ---- known answers -------------------------------------------------------------------------------
// Closed forms evaluated in double here, from formulas other than the ones the SDK evaluates (the
// similarity and the product integral through sinh instead of A(k) = k / (1 - exp(-2k)), the mean
// cosine through cosh / sinh), and IEEE 754 half-precision bit patterns. They check the logic, so
// the GPU builds must meet them as well as agree with the C++ mirror (which meets them too).
double sinhc(double x) { return x == 0.0 ? 1.0 : std::sinh(x) / x; }  // sinh(x) / x
// S = (sinh(kd) / kd) / sqrt((sinh(2 ka) / (2 ka)) (sinh(2 kb) / (2 kb))), kd = |ka a + kb b|: the
// normalized product integral of two vMF lobes written with C(k) = k / (4 pi sinh k) (sinh < 710).
double similarity_sinh(glm::dvec3 a, double ka, glm::dvec3 b, double kb)
{
    const double kd = glm::length(ka * glm::normalize(a) + kb * glm::normalize(b));
    return sinhc(kd) / std::sqrt(sinhc(2.0 * ka) * sinhc(2.0 * kb));
}
double normalization_sinh(double k) { return k == 0.0 ? 1.0 / (4.0 * 3.14159265358979323846) : 1.0 / (4.0 * 3.14159265358979323846 * sinhc(k)); }
// Integral of V_a V_b = C(ka) C(kb) 4 pi sinh(kd) / kd.
double product_integral_sinh(glm::dvec3 a, double ka, glm::dvec3 b, double kb)
{
    const double kd = glm::length(ka * glm::normalize(a) + kb * glm::normalize(b));
    return normalization_sinh(ka) * normalization_sinh(kb) * 4.0 * 3.14159265358979323846 * sinhc(kd);
}

void add_known_answers(Table& t, Rng& r)
{
    auto row_with = [&](const std::string& label, auto&& fill) {
        RowBuilder b = ordinary_row(r);
        fill(b);
        append(t, b, "known answer: " + label);
        return t.rows - 1;
    };
    auto expect = [&](uint32_t row, uint32_t fn, double value, double rel, double abs, const std::string& what) {
        KnownAnswer k;
        k.row = row;
        k.function = fn;
        k.value = value;
        k.rel = rel;
        k.abs = abs;
        k.what = what;
        t.known.push_back(k);
    };
    auto expect_bits = [&](uint32_t row, uint32_t fn, uint32_t bits, const std::string& what) {
        KnownAnswer k;
        k.row = row;
        k.function = fn;
        k.bits = true;
        k.expected_bits = bits;
        k.what = what;
        t.known.push_back(k);
    };
    // Float results of a few roundings: 4e-6 relative (about 32 ulps: exp/log on the GPU may take
    // 3 + 2 |x| ulps, Vulkan's precision table) with a floor of 1e-7 for values of order 1.
    const double kKnownRel = 4e-6, kKnownAbs = 1e-7;
    auto lobe_pair = [&](glm::vec3 a, float ka, glm::vec3 b, float kb) {
        return [=](RowBuilder& x) {
            x.f[0] = a.x; x.f[1] = a.y; x.f[2] = a.z; x.f[3] = ka;
            x.f[4] = b.x; x.f[5] = b.y; x.f[6] = b.z; x.f[7] = kb;
        };
    };
    const glm::vec3 z(0.0f, 0.0f, 1.0f), x(1.0f, 0.0f, 0.0f), tilt(0.6f, 0.0f, 0.8f), nz(0.0f, 0.0f, -1.0f);
    // Similarity (56), product integral (55), large-sharpness form (57) of known lobe pairs.
    struct Pair { const char* name; glm::vec3 a; float ka; glm::vec3 b; float kb; };
    const Pair pairs[] = {
        {"identical lobes k = 10", z, 10.0f, z, 10.0f},
        {"uniform vs k = 0.5", z, 0.0f, x, 0.5f},
        {"uniform vs k = 2", z, 0.0f, x, 2.0f},
        {"uniform vs k = 10", z, 0.0f, x, 10.0f},
        {"uniform vs k = 100", z, 0.0f, x, 100.0f},
        {"k 10 vs k 20, 36.87 deg", z, 10.0f, tilt, 20.0f},
        {"k 5 vs k 5, opposite", z, 5.0f, nz, 5.0f},
        {"k 40 vs k 40, 90 deg", z, 40.0f, x, 40.0f},
    };
    for (const Pair& p : pairs) {
        const uint32_t row = row_with(p.name, lobe_pair(p.a, p.ka, p.b, p.kb));
        const glm::dvec3 a(p.a), b(p.b);
        const double S = similarity_sinh(a, p.ka, b, p.kb);
        expect(row, 56, S, kKnownRel, kKnownAbs, std::string("pdfsim_vmf_similarity, ") + p.name);
        expect(row, 55, product_integral_sinh(a, p.ka, b, p.kb), kKnownRel, 1e-12, std::string("pdfsim_vmf_product_integral, ") + p.name);
        if (p.ka == 0.0f)  // uniform vs sharp: S = sqrt(tanh k / k) (the closed form of the sinh one)
            expect(row, 56, std::sqrt(std::tanh(double(p.kb)) / double(p.kb)), kKnownRel, kKnownAbs,
                   std::string("pdfsim_vmf_similarity = sqrt(tanh k / k), ") + p.name);
        if (p.ka > 0.0f) {  // spherical Gaussian form: 2 sqrt(ka kb) / (ka + kb) exp(ka kb / (ka + kb) (cos - 1))
            const double ka = p.ka, kb = p.kb, c = glm::dot(glm::normalize(a), glm::normalize(b));
            expect(row, 57, 2.0 * std::sqrt(ka * kb) / (ka + kb) * std::exp(ka * kb / (ka + kb) * (c - 1.0)), kKnownRel, kKnownAbs,
                   std::string("pdfsim_vmf_similarity_large_sharpness, ") + p.name);
        }
    }
    // A(k) (47), C(k) (49), mean cosine coth k - 1/k (54) at k = f3.
    for (float k : {0.0f, 1e-3f, 0.5f, 1.0f, 3.0f, 20.0f, 100.0f}) {
        const uint32_t row = row_with("k = " + std::to_string(k), [=](RowBuilder& b) { b.f[3] = k; });
        const double kd = k;
        expect(row, 47, kd == 0.0 ? 0.5 : kd / (1.0 - std::exp(-2.0 * kd)), kKnownRel, 0.0, "pdfsim_vmf_a, k = " + std::to_string(k));
        if (k <= 20.0f)
            expect(row, 49, normalization_sinh(kd), kKnownRel, 0.0, "pdfsim_vmf_normalization, k = " + std::to_string(k));
        expect(row, 54, kd == 0.0 ? 0.0 : std::cosh(kd) / std::sinh(kd) - 1.0 / kd, kKnownRel, kKnownAbs,
               "pdfsim_vmf_mean_cosine, k = " + std::to_string(k));
    }
    // Banerjee fit k = r (3 - r^2) / (1 - r^2) (52) at r = f0; r = 1 gives the documented clamp 1e6.
    for (float rr : {0.0f, 0.25f, 0.5f, 0.9f, 0.99f, 1.0f}) {
        const uint32_t row = row_with("r = " + std::to_string(rr), [=](RowBuilder& b) { b.f[0] = rr; });
        const double rd = rr;
        expect(row, 52, rr == 1.0f ? 1e6 : rd * (3.0 - rd * rd) / (1.0 - rd * rd), rr > 0.95f ? 2e-5 : kKnownRel, 0.0,
               "pdfsim_vmf_sharpness_from_mean_length, r = " + std::to_string(rr));
    }
    // IEEE half precision: float -> half (19, bits of f0) and half -> float (20, u0 & 0xffff).
    struct ToHalf { float f; uint32_t h; };
    for (const ToHalf& c : {ToHalf{1.0f, 0x3c00u}, ToHalf{-2.0f, 0xc000u}, ToHalf{65504.0f, 0x7bffu}, ToHalf{65520.0f, 0x7c00u},
                            ToHalf{5.9604644775390625e-8f, 0x0001u}, ToHalf{6.103515625e-05f, 0x0400u}, ToHalf{1.0f / 3.0f, 0x3555u},
                            ToHalf{0.1f, 0x2e66u}, ToHalf{1e-8f, 0x0000u}, ToHalf{-kInf, 0xfc00u}}) {
        const uint32_t row = row_with("half of " + hexf(c.f), [=](RowBuilder& b) { b.f[0] = c.f; });
        expect_bits(row, 19, c.h, "pdfsim_f32_to_f16(" + hexf(c.f) + ")");
    }
    struct FromHalf { uint32_t h; float f; };
    for (const FromHalf& c : {FromHalf{0x3c00u, 1.0f}, FromHalf{0xc000u, -2.0f}, FromHalf{0x7bffu, 65504.0f},
                              FromHalf{0x0001u, 5.9604644775390625e-8f}, FromHalf{0x03ffu, 6.0975551605224609375e-05f},
                              FromHalf{0x0400u, 6.103515625e-05f}, FromHalf{0x3555u, 0.333251953125f}, FromHalf{0x7c00u, kInf},
                              FromHalf{0x8000u, -0.0f}}) {
        std::ostringstream label;
        label << "half 0x" << std::hex << c.h;
        const uint32_t row = row_with(label.str(), [=](RowBuilder& b) { b.u[0] = c.h | 0xabcd0000u; });  // high bits ignored
        expect_bits(row, 20, fbits(c.f), "pdfsim_f16_to_f32(" + label.str() + ")");
    }
    // S^beta (59: s = f0, beta = f1, hard = u0 & 1, threshold f2): exp(beta log s) in double.
    struct Power { float s, beta; bool hard; float thr; };
    for (const Power& c : {Power{0.9f, 30.0f, false, 0.5f}, Power{0.5f, 2.0f, false, 0.5f}, Power{0.999f, 1e4f, false, 0.5f},
                           Power{0.99999f, 1e5f, false, 0.5f}, Power{0.98f, 30.0f, true, 0.5f}, Power{0.97f, 30.0f, true, 0.5f}}) {
        const uint32_t row = row_with("S^beta", [=](RowBuilder& b) {
            b.f[0] = c.s;
            b.f[1] = c.beta;
            b.f[2] = c.thr;
            b.u[0] = (b.u[0] & ~1u) | (c.hard ? 1u : 0u);
        });
        const double w = std::exp(double(c.beta) * std::log(double(c.s)));
        std::ostringstream what;
        what << "pdfsim_vmf_acceptance(" << c.s << ", beta " << c.beta << (c.hard ? ", hard)" : ")");
        if (c.hard) {
            expect_bits(row, 59, fbits(w > c.thr ? 1.0f : 0.0f), what.str());
        } else {
            expect(row, 59, w, 0.0, 1e-6, what.str());
            t.known.back().beta = c.beta;
        }
    }
}

}  // namespace

Table make_table()
{
    Table t;
    Rng r{0x5eed0f9a11e1ull};
    const std::vector<float> specials = {
        0.0f, -0.0f, 1.0f, -1.0f, 0.5f, 2.0f, 1e-40f, -1e-40f, std::numeric_limits<float>::min(), 1e-30f, 1e-8f, 1e-5f,
        1e4f, 1e6f, 1e30f, -1e30f, 65504.0f, 65520.0f, std::numeric_limits<float>::max(), kInf, -kInf, kNaN, kNegNaN};
    // A. every word the same special value (uint words: its bits).
    for (float s : specials) {
        RowBuilder b;
        for (auto& f : b.f) f = s;
        for (auto& w : b.u) w = fbits(s);
        append(t, b, "all words " + hexf(s));
    }
    // B. ordinary rows.
    for (int i = 0; i < 160; ++i) append(t, ordinary_row(r), "ordinary #" + std::to_string(i));
    // C. an ordinary row with one float word replaced by an edge value.
    const std::vector<float> edges = {0.0f, -0.0f, 1e-40f, 1e-30f, 1e6f, 1e30f, kInf, -kInf, kNaN, -1.0f};
    for (uint32_t k = 0; k < PARITY_ROW_FLOATS; ++k)
        for (float e : edges) {
            RowBuilder b = ordinary_row(r);
            b.f[k] = e;
            append(t, b, "ordinary, f" + std::to_string(k) + " = " + hexf(e));
        }
    // D. edge vectors in each vector triple.
    const std::vector<glm::vec3> edge_vectors = {
        glm::vec3(0.0f), glm::vec3(-0.0f, 0.0f, -0.0f), glm::vec3(1e30f), glm::vec3(-3e38f, 3e38f, 3e38f),
        glm::vec3(1e-40f, -1e-40f, 1e-40f), glm::vec3(1e-20f, 0.0f, 0.0f), glm::vec3(kNaN, 0.0f, 0.0f),
        glm::vec3(0.0f, kInf, 0.0f), glm::vec3(0.0f, 0.0f, -1.0f), glm::vec3(0.0f, 0.0f, 1.0f),
        glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.6f, 0.0f, -0.8f)};
    for (uint32_t k : {0u, 4u, 12u, 16u})
        for (const glm::vec3& v : edge_vectors) {
            RowBuilder b = ordinary_row(r);
            b.f[k] = v.x;
            b.f[k + 1] = v.y;
            b.f[k + 2] = v.z;
            std::ostringstream s;
            s << "ordinary, f" << k << "..f" << k + 2 << " = (" << v.x << ", " << v.y << ", " << v.z << ")";
            append(t, b, s.str());
        }
    // E. special uint words (all eight words the same).
    const std::vector<uint32_t> uspecials = {0u, 1u, 0xffffffffu, 0x80000000u, 0x7f800000u, 0x7fc00000u, 0x00007c00u,
                                             0x00007e00u, 0x00003c00u, 0x000003ffu, 0xfc00fc00u, 0x3c007bffu};
    for (uint32_t w : uspecials) {
        RowBuilder b = ordinary_row(r);
        for (auto& u : b.u) u = w;
        std::ostringstream s;
        s << "ordinary, all uint words 0x" << std::hex << w;
        append(t, b, s.str());
    }
    // G. known-answer rows (add_known_answers): values every build must meet, not only agree on.
    add_known_answers(t, r);
    // F. fill up to a whole number of workgroups with ordinary rows.
    int extra = 0;
    while (t.rows % PARITY_GROUP_SIZE != 0) append(t, ordinary_row(r), "ordinary fill #" + std::to_string(extra++));
    return t;
}

std::vector<uint32_t> make_scene()
{
    using namespace pdfsim;
    Rng r{0x5ce1eull};
    std::vector<uint32_t> s;
    for (int p = 0; p < PARITY_GB_SIZE * PARITY_GB_SIZE; ++p) {
        PdfsimReservoir res = pdfsim_reservoir_empty();
        uint32_t c = r.below(10);
        res.light_id = c < 4 ? 0u : (c < 8 ? 1u : (c == 8 ? 2u : PDFSIM_INVALID_LIGHT));
        res.light_uv = glm::vec2(r.uniform(), r.uniform());
        res.target = r.log_uniform(1e-3f, 10.0f);
        res.W = r.below(8) == 0 ? 0.0f : r.log_uniform(1e-3f, 10.0f);
        res.M = static_cast<float>(1 + r.below(30));
        PdfsimPackedReservoir pr = pdfsim_reservoir_pack(res);
        PdfsimLobeState lobe;
        lobe.mean = r.unit_vector() * (r.below(6) == 0 ? 0.0f : 0.999f * r.uniform());
        lobe.weight = r.log_uniform(1e-4f, 1e3f);
        lobe.count = static_cast<float>(r.below(32));
        PdfsimPackedLobeState pl = pdfsim_lobe_state_pack(lobe, pdfsim_params_default().vmf_alpha);
        uint32_t flags = (r.below(10) != 0 ? 1u : 0u) | (r.below(7) != 0 ? 2u : 0u);
        for (uint32_t w : {pr.data.x, pr.data.y, pr.data.z, pr.data.w, pl.data, 0u, flags, 0u}) s.push_back(w);
    }
    return s;
}

Evaluation evaluate_cpu(const Table& table, const std::vector<uint32_t>& scene)
{
    Evaluation e;
    const size_t n = size_t(PARITY_FUNCTION_COUNT) * table.rows * PARITY_OUT_WORDS;
    e.out.assign(n, kSentinel);
    e.kind.assign(n, kNone);
    parity_cpu::g_io = parity_cpu::Io{&table.words, &scene, &e.out, &e.kind};
    for (uint32_t f = 0; f < PARITY_FUNCTION_COUNT; ++f)
        for (uint32_t row = 0; row < table.rows; ++row) parity_cpu::parity_eval(f, row, table.rows);
    parity_cpu::g_io = parity_cpu::Io{};
    return e;
}

// ---- which rows a raw intrinsic is defined on -----------------------------------------------------
namespace {

bool all_rows(const uint32_t*) { return true; }
float rf(const uint32_t* row, int k) { return bits_f(row[k]); }
// pdfsim_lerp is GLSL mix / HLSL lerp on the GPU (both SPIR-V FMix, whose formula the driver
// picks; lavapipe's behaves like x (1 - t) + y t) and a + (b - a) t in C++: formulas that agree
// to rounding only for t in [0, 1] and operands of the scale the SDK uses (|a|, |b| <= 2;
// pdfsim_accept_hybrid blends weights in [0, 1]). Elsewhere they differ by far more (t = 1e6:
// 1e6 against 983040), so those rows are not compared.
bool lerp_operand(float x) { return std::isfinite(x) && std::fabs(x) <= 2.0f; }
bool lerp_t(float t) { return t >= 0.0f && t <= 1.0f; }
bool lerp_defined(const uint32_t* row) { return lerp_operand(rf(row, 0)) && lerp_operand(rf(row, 1)) && lerp_t(rf(row, 2)); }
bool lerp3_defined(const uint32_t* row)
{
    for (int k : {0, 1, 2, 4, 5, 6})
        if (!lerp_operand(rf(row, k))) return false;
    return lerp_t(rf(row, 3));
}
// clamp/saturate and fract of NaN or Inf are undefined in GLSL.
bool finite0(const uint32_t* row) { return std::isfinite(rf(row, 0)); }
// inversesqrt: undefined for x <= 0; denormals may be flushed to 0 by the GPU.
bool rsqrt_defined(const uint32_t* row) { return std::isnormal(rf(row, 0)) && rf(row, 0) > 0.0f; }
// atan(y, x): undefined for x = y = 0, NaN and Inf.
bool atan2_defined(const uint32_t* row)
{
    float y = rf(row, 0), x = rf(row, 1);
    return std::isfinite(x) && std::isfinite(y) && (x != 0.0f || y != 0.0f);
}

// S^beta: the beta of the row (<= 0 or NaN means 1, as pdfsim_vmf_acceptance reads it), for the
// log-space comparison (power_bound).
float effective_beta(float beta) { return std::isfinite(beta) && beta > 0.0f ? beta : 1.0f; }
float acceptance_beta(const uint32_t* row) { return effective_beta(rf(row, 1)); }        // case 59: beta f1
float accept_similarity_beta(const uint32_t* row) { return effective_beta(rf(row, 17)); }  // case 76: beta f17
float acceptance_dispatch_beta(const uint32_t* row)  // cases 79, 95: beta from parity_pick_beta
{
    using namespace parity_cpu;
    return effective_beta(parity_pick_beta((row[PARITY_ROW_FLOATS + 1] >> 6u) & 7u));
}

// pdfsim_prescale is an internal helper that its callers reach only with finite vectors.
bool finite_vector0(const uint32_t* row) { return std::isfinite(rf(row, 0)) && std::isfinite(rf(row, 1)) && std::isfinite(rf(row, 2)); }

// Tolerances. kRel is the relative bound everywhere; the absolute floor is 1e-6 x the scale of
// the function's outputs (1 for unit vectors, cosines, [0, 1] weights and similarities), or
// FLT_MIN (in effect purely relative, only a flushed denormal may differ) where the outputs are
// products and quotients with no cancellation.
constexpr float kRel = 1e-5f;
constexpr float kUnitFloor = 1e-6f;
const float kRelOnly = std::numeric_limits<float>::min();
constexpr float kDensityFloor = 1e-6f * 0.0795774715f;  // 1e-6 x the uniform density 1/(4 pi)

}  // namespace

const std::vector<FunctionInfo>& functions()
{
    static const std::vector<FunctionInfo> list = {
        {0, "pdfsim_lerp (float)", "platform", kRel, kUnitFloor, lerp_defined},
        {1, "pdfsim_lerp (float3)", "platform", kRel, kUnitFloor, lerp3_defined},
        {2, "pdfsim_saturate", "platform", kRel, kRelOnly, finite0},
        {3, "pdfsim_fract", "platform", kRel, kUnitFloor, finite0},
        {4, "pdfsim_rsqrt", "platform", kRel, kRelOnly, rsqrt_defined},
        {5, "pdfsim_atan2", "platform", kRel, kUnitFloor, atan2_defined, 4096},
        {6, "pdfsim_asuint(pdfsim_asfloat)", "platform", kRel, kRelOnly, all_rows},
        {7, "pdfsim_is_finite", "math", kRel, kRelOnly, all_rows},
        {8, "pdfsim_finite_or", "math", kRel, kRelOnly, all_rows},
        {9, "pdfsim_is_finite3", "math", kRel, kRelOnly, all_rows},
        {10, "pdfsim_clamp_finite (constant bounds)", "math", kRel, kRelOnly, all_rows},
        {11, "pdfsim_sanitize_weight", "math", kRel, kRelOnly, all_rows},
        {12, "pdfsim_safe_normalize", "math", kRel, kUnitFloor, all_rows},
        {13, "pdfsim_safe_length", "math", kRel, kRelOnly, all_rows},
        {14, "pdfsim_safe_sqrt", "math", kRel, kRelOnly, all_rows},
        {15, "pdfsim_expm1", "math", kRel, kRelOnly, all_rows},
        {16, "pdfsim_log1p", "math", kRel, kRelOnly, all_rows},
        {17, "pdfsim_luminance", "math", kRel, kRelOnly, all_rows},
        {18, "pdfsim_orthonormal_basis", "math", kRel, kUnitFloor, all_rows},
        {19, "pdfsim_f32_to_f16", "packing", kRel, kRelOnly, all_rows},
        {20, "pdfsim_f16_to_f32", "packing", kRel, kRelOnly, all_rows},
        {21, "pdfsim_pack_half2", "packing", kRel, kRelOnly, all_rows},
        {22, "pdfsim_unpack_half2", "packing", kRel, kRelOnly, all_rows},
        {23, "pdfsim_pack_unorm", "packing", kRel, kRelOnly, all_rows},
        {24, "pdfsim_unpack_unorm", "packing", kRel, kRelOnly, all_rows},
        {25, "pdfsim_pack_unorm (24 bits)", "packing", kRel, kRelOnly, all_rows},
        {26, "pdfsim_oct_encode", "packing", kRel, kUnitFloor, all_rows},
        {27, "pdfsim_oct_decode", "packing", kRel, kUnitFloor, all_rows},
        {28, "pdfsim_pack_oct (2..16 bits)", "packing", kRel, kRelOnly, all_rows},
        {29, "pdfsim_pack_oct (16 bits)", "packing", kRel, kRelOnly, all_rows},
        {30, "pdfsim_unpack_oct", "packing", kRel, kUnitFloor, all_rows},
        {31, "pdfsim_hash_u32", "rng", kRel, kRelOnly, all_rows},
        {32, "pdfsim_rng_init + pdfsim_rng_next_u32", "rng", kRel, kRelOnly, all_rows},
        {33, "pdfsim_rng_next", "rng", kRel, kRelOnly, all_rows},
        {34, "pdfsim_params_default", "params", kRel, kRelOnly, all_rows},
        {35, "pdfsim_reservoir_empty", "reservoir", kRel, kRelOnly, all_rows},
        {36, "pdfsim_reservoir_has_sample", "reservoir", kRel, kRelOnly, all_rows},
        {37, "pdfsim_reservoir_stream", "reservoir", kRel, kRelOnly, all_rows},
        {38, "pdfsim_reservoir_combine", "reservoir", kRel, kRelOnly, all_rows},
        {39, "pdfsim_reservoir_finalize", "reservoir", kRel, kRelOnly, all_rows},
        {40, "pdfsim_reservoir_cap_m", "reservoir", kRel, kRelOnly, all_rows},
        {41, "pdfsim_reservoir_pack", "reservoir", kRel, kRelOnly, all_rows},
        {42, "pdfsim_reservoir_unpack", "reservoir", kRel, kRelOnly, all_rows},
        {43, "RIS pass: stream x6 + finalize", "reservoir", kRel, kRelOnly, all_rows},
        {44, "pdfsim_vmf_clamp_sharpness", "vmf", kRel, kRelOnly, all_rows},
        {45, "pdfsim_vmf_make", "vmf", kRel, kUnitFloor, all_rows},
        {46, "pdfsim_vmf_uniform", "vmf", kRel, kUnitFloor, all_rows},
        {47, "pdfsim_vmf_a", "vmf", kRel, kRelOnly, all_rows},
        {48, "pdfsim_vmf_log_normalization", "vmf", kRel, kUnitFloor, all_rows},
        {49, "pdfsim_vmf_normalization", "vmf", kRel, kDensityFloor, all_rows},
        {50, "pdfsim_one_minus_cos", "vmf", kRel, kUnitFloor, all_rows},
        {51, "pdfsim_vmf_eval", "vmf", kRel, kDensityFloor, all_rows},
        {52, "pdfsim_vmf_sharpness_from_mean_length", "vmf", kRel, kRelOnly, all_rows},
        {53, "pdfsim_vmf_from_mean_direction", "vmf", kRel, kUnitFloor, all_rows},
        {54, "pdfsim_vmf_mean_cosine", "vmf", kRel, kUnitFloor, all_rows},
        {55, "pdfsim_vmf_product_integral", "vmf", kRel, kDensityFloor, all_rows},
        {56, "pdfsim_vmf_similarity", "vmf", kRel, kUnitFloor, all_rows},
        {57, "pdfsim_vmf_similarity_large_sharpness", "vmf", kRel, kUnitFloor, all_rows},
        {58, "pdfsim_vmf_smooth", "vmf", kRel, kUnitFloor, all_rows},
        {59, "pdfsim_vmf_acceptance", "vmf", kRel, kUnitFloor, all_rows, 0, nullptr, acceptance_beta},
        {60, "pdfsim_vmf_sample", "vmf", kRel, kUnitFloor, all_rows},
        {61, "pdfsim_lobe_state_reset", "direction_estimator", kRel, kUnitFloor, all_rows},
        {62, "pdfsim_lobe_state_sanitize", "direction_estimator", kRel, kUnitFloor, all_rows},
        {63, "pdfsim_lobe_state_update", "direction_estimator", kRel, kUnitFloor, all_rows},
        {64, "pdfsim_moving_light_factor", "direction_estimator", kRel, kUnitFloor, all_rows},
        {65, "pdfsim_lobe_state_reduce, _cap", "direction_estimator", kRel, kUnitFloor, all_rows},
        {66, "pdfsim_lobe_state_to_vmf", "direction_estimator", kRel, kUnitFloor, all_rows},
        {67, "pdfsim_lobe_pack_weight", "direction_estimator", kRel, kRelOnly, all_rows},
        {68, "pdfsim_lobe_unpack_weight", "direction_estimator", kRel, kRelOnly, all_rows},
        {69, "pdfsim_lobe_state_pack", "direction_estimator", kRel, kRelOnly, all_rows},
        {70, "pdfsim_lobe_state_unpack", "direction_estimator", kRel, kUnitFloor, all_rows},
        {71, "estimator: update x4 + to_vmf", "direction_estimator", kRel, kUnitFloor, all_rows},
        {72, "pdfsim_accept_geometric", "heuristics", kRel, kUnitFloor, all_rows},
        {73, "pdfsim_accept_material", "heuristics", kRel, kUnitFloor, all_rows},
        {74, "pdfsim_accept_lin", "heuristics", kRel, kUnitFloor, all_rows},
        {75, "pdfsim_lobe_similarity", "heuristics", kRel, kUnitFloor, all_rows},
        {76, "pdfsim_accept_similarity", "heuristics", kRel, kUnitFloor, all_rows, 0, nullptr, accept_similarity_beta},
        {77, "pdfsim_hybrid_factor", "heuristics", kRel, kUnitFloor, all_rows},
        {78, "pdfsim_accept_hybrid", "heuristics", kRel, kUnitFloor, all_rows},
        {79, "pdfsim_acceptance (all heuristics)", "heuristics", kRel, kUnitFloor, all_rows, 0, nullptr, acceptance_dispatch_beta},
        {80, "pdfsim_spatial_offset (row radius)", "spatial helpers", kRel, kRelOnly, all_rows},
        {81, "pdfsim_spatial_offset (listed radii)", "spatial helpers", kRel, kRelOnly, all_rows},
        {82, "pdfsim_effective_confidence", "spatial helpers", kRel, kRelOnly, all_rows},
        {83, "pdfsim_initial_sampling", "stages", kRel, kUnitFloor, all_rows},
        {84, "pdfsim_temporal_resampling", "stages", kRel, kUnitFloor, all_rows},
        {85, "pdfsim_spatial_resampling", "stages", kRel, kUnitFloor, all_rows},
        {86, "initial -> temporal -> spatial", "stages", kRel, kUnitFloor, all_rows},
        {87, "pdfsim_vmf_a (4 k)", "vmf", kRel, kRelOnly, all_rows},
        {88, "pdfsim_vmf_similarity (a, a)", "vmf", kRel, kUnitFloor, all_rows},
        {89, "pdfsim_clamp_finite (row bounds)", "math", kRel, kRelOnly, all_rows},
        {90, "pdfsim_prescale (finite input)", "math", kRel, kRelOnly, finite_vector0},
        {91, "pdfsim_reservoir_sanitize", "reservoir", kRel, kRelOnly, all_rows},
        {92, "pdfsim_vmf_pair", "vmf", kRel, kRelOnly, all_rows},
        {93, "pdfsim_comparison_lobe", "heuristics", kRel, kUnitFloor, all_rows},
        {94, "pdfsim_comparison_similarity", "heuristics", kRel, kUnitFloor, all_rows},
        {95, "pdfsim_acceptance_with_lobes (all heuristics)", "heuristics", kRel, kUnitFloor, all_rows, 0, nullptr, acceptance_dispatch_beta},
        {96, "pdfsim_heuristic_uses_lobes, pdfsim_dark_history_test_active", "heuristics", kRel, kRelOnly, all_rows},
        {97, "pdfsim_temporal_merge", "stages", kRel, kUnitFloor, all_rows},
        {98, "pdfsim_temporal_reproject", "stages", kRel, kUnitFloor, all_rows},
        {99, "pdfsim_reprojected_pixel", "temporal helpers", kRel, kRelOnly, all_rows},
        {100, "pdfsim_temporal_surface_match", "temporal helpers", kRel, kRelOnly, all_rows},
        {101, "pdfsim_temporal_search_offset", "temporal helpers", kRel, kRelOnly, all_rows},
        {102, "pdfsim_spatial_resampling_packed, _with_lobe", "stages", kRel, kUnitFloor, all_rows},
    };
    return list;
}

namespace {

// The log-space bound for S^beta results w: |ln w_gpu - ln w_cpu| <= power_bound(beta, w_cpu).
// Propagated from what float may do to log S: the GPU's log is within 2^-21 absolute on [0.5, 2]
// and 3 ulps elsewhere, exp within 3 + 2 |x| ulps (Vulkan's precision table), and S itself is
// computed to a few ulps; so log S is taken to within 2^-20 (1 + |log S|) and exp to
// (6 + 4 |ln w|) 2^-23 (twice those), which gives, with beta |log S| = |ln w|,
//     bound = 2^-20 (beta + |ln w|) + 2^-23 (6 + 4 |ln w|).
// At beta = 30 that is 3e-5 in log (3e-5 relative) near w = 1; at beta = 1e5, 0.095 (a 10 % factor)
// where the old rule (1e-5 beta relative) allowed anything in [0, 2 w], 0 included. Words whose
// bound reaches 30 (a factor 1e13: beta so large that float cannot determine S^beta) are not
// constrained; weights within the absolute floor (1e-6) of each other always match.
double power_bound(double beta, double w_cpu)
{
    const double lw = w_cpu > 0.0 ? std::fabs(std::log(w_cpu)) : 0.0;
    return 9.5367431640625e-07 * (beta + lw) + 1.1920928955078125e-07 * (6.0 + 4.0 * lw);
}

int64_t ordered(uint32_t bits)
{
    // Maps float bits to integers whose order and distance are those of the floats (ulps);
    // +0 and -0 map to the same value.
    return (bits & 0x80000000u) ? -static_cast<int64_t>(bits & 0x7fffffffu) : static_cast<int64_t>(bits);
}

const char* kind_name(uint8_t k)
{
    switch (k) {
    case kUint: return "uint (bit-exact)";
    case kExact: return "float (bit-exact)";
    case kFloat: return "float";
    default: return "unwritten";
    }
}

std::string word_text(uint32_t w, uint8_t kind)
{
    if (kind == kFloat || kind == kExact) return hexf(bits_f(w));
    std::ostringstream s;
    s << "0x" << std::hex << std::setw(8) << std::setfill('0') << w << std::dec << " (" << w << ")";
    return s.str();
}

}  // namespace

Comparison compare(const Table& table, const Evaluation& cpu, const std::vector<uint32_t>& gpu, size_t max_report)
{
    Comparison c;
    const auto& fns = functions();
    c.per_function.resize(fns.size());
    std::ostringstream msg;
    size_t reported = 0;
    if (gpu.size() < cpu.out.size()) throw std::invalid_argument("compare: the GPU output buffer is too small");
    for (const FunctionInfo& fi : fns) {
        Stats& st = c.per_function[fi.id];
        for (uint32_t row = 0; row < table.rows; ++row) {
            const uint32_t* in = &table.words[size_t(row) * PARITY_ROW_WORDS];
            const bool defined = fi.defined(in);
            if (!defined) {
                ++st.skipped_rows;
                continue;
            }
            const size_t base = (size_t(fi.id) * table.rows + row) * PARITY_OUT_WORDS;
            for (uint32_t k = 0; k < PARITY_OUT_WORDS; ++k) {
                const uint32_t cw = cpu.out[base + k];
                const uint32_t gw = gpu[base + k];
                const uint8_t kind = cpu.kind[base + k];
                bool ok = true;
                std::string why;
                if (kind == kNone) {
                    ok = gw == kSentinel;
                    why = "the GPU wrote a word the C++ mirror did not";
                    if (ok) continue;
                } else {
                    ++st.compared;
                    if (cw == gw) {
                        ++st.exact;
                        continue;
                    }
                    if (kind == kUint || kind == kExact) {
                        ok = false;
                        why = "bits differ";
                    } else {
                        const float a = bits_f(cw), g = bits_f(gw);
                        if (std::isnan(a) || std::isnan(g)) {
                            ok = std::isnan(a) && std::isnan(g);
                            why = "NaN on one side only";
                        } else if (std::isinf(a) || std::isinf(g)) {
                            ok = a == g;
                            why = "Inf on one side only";
                        } else {
                            const double diff = std::fabs(double(g) - double(a));
                            const uint64_t ulp = static_cast<uint64_t>(std::llabs(ordered(cw) - ordered(gw)));
                            const double rel = double(fi.rel_tol) * (fi.condition ? std::max(1.0f, fi.condition(in)) : 1.0);
                            st.max_ulp = std::max(st.max_ulp, ulp);
                            if (fi.power_beta) {
                                // S^beta: in log space (power_bound); max_rel records |ln g - ln c|.
                                const double bound = power_bound(double(fi.power_beta(in)), double(a));
                                const bool both = a > 0.0f && g > 0.0f;
                                const double dl = both ? std::fabs(std::log(double(g)) - std::log(double(a))) : 0.0;
                                if (both) st.max_rel = std::max(st.max_rel, dl);
                                else st.max_abs_small = std::max(st.max_abs_small, diff);
                                ok = diff <= double(fi.abs_floor) || bound >= 30.0 || (both && dl <= bound);
                                why = "outside the log-space bound of S^beta";
                            } else {
                                if (rel * std::fabs(double(a)) >= double(fi.abs_floor))
                                    st.max_rel = std::max(st.max_rel, diff / std::fabs(double(a)));
                                else
                                    st.max_abs_small = std::max(st.max_abs_small, diff);
                                ok = diff <= std::max(rel * std::fabs(double(a)), double(fi.abs_floor)) ||
                                     (fi.max_ulp != 0 && ulp <= fi.max_ulp);
                                why = "outside the tolerance";
                            }
                        }
                    }
                }
                if (ok) continue;
                ++st.mismatches;
                ++c.mismatches;
                if (reported < max_report) {
                    ++reported;
                    msg << "function " << fi.id << " " << fi.name << ", row " << row << " [" << table.labels[row] << "], word "
                        << k << " (" << kind_name(kind) << "): C++ " << word_text(cw, kind) << ", GPU " << word_text(gw, kind)
                        << ": " << why << "\n    row floats:";
                    for (uint32_t j = 0; j < PARITY_ROW_FLOATS; ++j) msg << " " << bits_f(in[j]);
                    msg << "\n    row uints:" << std::hex;
                    for (uint32_t j = PARITY_ROW_FLOATS; j < PARITY_ROW_WORDS; ++j) msg << " 0x" << in[j];
                    msg << std::dec << "\n";
                }
            }
        }
    }
    c.first_mismatches = msg.str();
    return c;
}

KnownCheck check_known_answers(const Table& table, const std::vector<uint32_t>& out)
{
    KnownCheck k;
    std::ostringstream msg;
    for (const KnownAnswer& a : table.known) {
        ++k.checked;
        const size_t at = (size_t(a.function) * table.rows + a.row) * PARITY_OUT_WORDS + a.word;
        if (at >= out.size()) throw std::out_of_range("known answer outside the output buffer");
        const uint32_t got = out[at];
        const float g = bits_f(got);
        bool ok;
        if (a.bits)
            ok = got == a.expected_bits;
        else if (a.beta > 0.0f)
            ok = std::fabs(double(g) - a.value) <= a.abs ||
                 (g > 0.0f && a.value > 0.0 && std::fabs(std::log(double(g)) - std::log(a.value)) <= power_bound(a.beta, a.value));
        else
            ok = std::isfinite(g) && std::fabs(double(g) - a.value) <= std::max(a.rel * std::fabs(a.value), a.abs);
        if (ok) continue;
        ++k.failures;
        msg << a.what << " (function " << a.function << ", row " << a.row << ", word " << a.word << "): got " << hexf(g);
        if (a.bits)
            msg << ", expected bits 0x" << std::hex << a.expected_bits << std::dec << " (" << bits_f(a.expected_bits) << ")";
        else
            msg << ", expected " << std::setprecision(12) << a.value;
        msg << "\n";
    }
    k.text = msg.str();
    return k;
}

std::string report(const char* title, const Comparison& c)
{
    const auto& fns = functions();
    struct Group {
        Stats s;
        std::vector<std::string> names;
        float floor = 0.0f;
    };
    std::vector<std::string> order;
    std::map<std::string, Group> groups;
    for (const FunctionInfo& fi : fns) {
        if (!groups.count(fi.group)) order.push_back(fi.group);
        Group& g = groups[fi.group];
        const Stats& s = c.per_function[fi.id];
        g.s.compared += s.compared;
        g.s.exact += s.exact;
        g.s.skipped_rows += s.skipped_rows;
        g.s.mismatches += s.mismatches;
        g.s.max_rel = std::max(g.s.max_rel, s.max_rel);
        g.s.max_abs_small = std::max(g.s.max_abs_small, s.max_abs_small);
        g.s.max_ulp = std::max(g.s.max_ulp, s.max_ulp);
    }
    std::ostringstream o;
    o << "### " << title << "\n\n"
      << "| group | words compared | bit-identical | max rel. diff | max abs. diff below floor | max ulp | skipped (fn,row) | mismatches |\n"
      << "|---|---|---|---|---|---|---|---|\n";
    for (const std::string& name : order) {
        const Stats& s = groups[name].s;
        o << "| " << name << " | " << s.compared << " | " << s.exact << " | " << std::setprecision(3) << s.max_rel << " | "
          << s.max_abs_small << " | " << s.max_ulp << " | " << s.skipped_rows << " | " << s.mismatches << " |\n";
    }
    o << "\nPer function (only those with any difference):\n\n| id | function | max rel. diff | max abs. below floor | max ulp | mismatches |\n|---|---|---|---|---|---|\n";
    for (const FunctionInfo& fi : fns) {
        const Stats& s = c.per_function[fi.id];
        if (s.exact == s.compared && s.mismatches == 0) continue;
        o << "| " << fi.id << " | " << fi.name << " | " << std::setprecision(3) << s.max_rel << " | " << s.max_abs_small << " | "
          << s.max_ulp << " | " << s.mismatches << " |\n";
    }
    return o.str();
}

}  // namespace parity
