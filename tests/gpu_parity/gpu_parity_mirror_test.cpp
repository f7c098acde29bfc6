// tests/gpu_parity/gpu_parity_mirror_test.cpp - CPU checks of the parity test's host side (no
// Vulkan): the table holds the edge cases it claims, the C++ mirror evaluates every function on
// every row inside the buffers, deterministically, and reaches every stage path. Runs in the ASan
// build too, so the edge-case rows also exercise the C++ headers under the sanitizers.
#include <catch2/catch.hpp>

// The packed-lobes build of this test (tests/gpu_parity/CMakeLists.txt) names its cases apart.
#ifndef PARITY_TEST_PREFIX
#define PARITY_TEST_PREFIX "gpu_parity: "
#endif

#include "parity_mirror.hpp"

#include <cmath>
#include <cstring>
#include <set>

namespace {

float as_float(uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}

}  // namespace

TEST_CASE(PARITY_TEST_PREFIX "the input table holds ordinary values and every edge case", "[cpu]")
{
    const parity::Table t = parity::make_table();
    REQUIRE(t.rows > 0);
    CHECK(t.rows % parity::group_size() == 0);
    CHECK(t.words.size() == size_t(t.rows) * parity::row_words());
    CHECK(t.labels.size() == t.rows);
    bool zero = false, neg_zero = false, denormal = false, huge = false, inf = false, neg_inf = false, nan = false;
    bool ordinary = false, huge_sharpness = false;
    for (uint32_t r = 0; r < t.rows; ++r)
        for (uint32_t k = 0; k < 24; ++k) {
            const uint32_t w = t.words[size_t(r) * parity::row_words() + k];
            const float f = as_float(w);
            zero |= w == 0u;
            neg_zero |= w == 0x80000000u;
            denormal |= std::fpclassify(f) == FP_SUBNORMAL;
            huge |= std::isfinite(f) && std::fabs(f) >= 1e30f;
            huge_sharpness |= f == 1e6f;
            inf |= f == INFINITY;
            neg_inf |= f == -INFINITY;
            nan |= std::isnan(f);
            ordinary |= std::isnormal(f) && std::fabs(f) > 1e-3f && std::fabs(f) < 1e3f;
        }
    CHECK(zero);
    CHECK(neg_zero);
    CHECK(denormal);
    CHECK(huge);
    CHECK(huge_sharpness);
    CHECK(inf);
    CHECK(neg_inf);
    CHECK(nan);
    CHECK(ordinary);
}

TEST_CASE(PARITY_TEST_PREFIX "the C++ mirror evaluates every function on every row", "[cpu]")
{
    const parity::Table t = parity::make_table();
    const std::vector<uint32_t> scene = parity::make_scene();
    const parity::Evaluation a = parity::evaluate_cpu(t, scene);
    const parity::Evaluation b = parity::evaluate_cpu(t, scene);
    CHECK(a.out == b.out);  // deterministic
    CHECK(a.kind == b.kind);

    const auto& fns = parity::functions();
    REQUIRE(fns.size() == parity::function_count());
    for (uint32_t i = 0; i < fns.size(); ++i) CHECK(fns[i].id == i);  // ids dense and in order

    const uint32_t W = parity::out_words();
    for (const parity::FunctionInfo& fi : fns) {
        INFO("function " << fi.id << " " << fi.name);
        size_t rows_without_output = 0;
        size_t compared_rows = 0;
        for (uint32_t r = 0; r < t.rows; ++r) {
            const size_t base = (size_t(fi.id) * t.rows + r) * W;
            bool any = false;
            for (uint32_t k = 0; k < W; ++k) any |= a.kind[base + k] != parity::kNone;
            if (!any) ++rows_without_output;
            if (fi.defined(&t.words[size_t(r) * parity::row_words()])) ++compared_rows;
        }
        CHECK(rows_without_output == 0);
        CHECK(compared_rows > 0);
    }

    // The stage cases (83..86) write 1 in word 0 when the pixel has a surface: most rows must
    // reach the stage, and the chain must see every outcome that matters.
    for (uint32_t id = 83; id <= 86; ++id) {
        INFO("stage case " << id);
        size_t ran = 0;
        std::set<uint32_t> light_ids;
        for (uint32_t r = 0; r < t.rows; ++r) {
            const size_t base = (size_t(id) * t.rows + r) * W;
            if (a.out[base] == 1u) {
                ++ran;
                light_ids.insert(a.out[base + 1]);
            }
        }
        CHECK(ran > t.rows / 2);
        CHECK(light_ids.count(0u) == 1);                // selected light 0
        CHECK(light_ids.count(1u) == 1);                // selected light 1
        CHECK(light_ids.count(0xffffffffu) == 1);       // came out empty
    }
    // Temporal: both disoccluded and reused histories occur.
    std::set<uint32_t> disoccluded;
    for (uint32_t r = 0; r < t.rows; ++r) {
        const size_t base = (size_t(84) * t.rows + r) * W;
        if (a.out[base] == 1u) disoccluded.insert(a.out[base + 13]);
    }
    CHECK(disoccluded.size() == 2);
}

// The known-answer rows (parity_mirror.cpp, add_known_answers): closed forms and IEEE half bit
// patterns computed on the host in double. The C++ mirror must meet them (the GPU builds are held
// to the same rows in gpu_parity_test.cpp), and they cover the functions they are meant for.
TEST_CASE(PARITY_TEST_PREFIX "the C++ mirror meets every known answer of the table", "[cpu]")
{
    const parity::Table t = parity::make_table();
    const parity::Evaluation e = parity::evaluate_cpu(t, parity::make_scene());
    std::set<uint32_t> functions;
    for (const parity::KnownAnswer& k : t.known) {
        functions.insert(k.function);
        INFO(k.what);
        CHECK(k.row < t.rows);
        CHECK(e.kind[(size_t(k.function) * t.rows + k.row) * parity::out_words() + k.word] != parity::kNone);
    }
    for (uint32_t f : {19u, 20u, 47u, 49u, 52u, 54u, 55u, 56u, 57u, 59u}) {
        INFO("function " << f << " has known answers");
        CHECK(functions.count(f) == 1u);
    }
    const parity::KnownCheck k = parity::check_known_answers(t, e.out);
    INFO(k.failures << " of " << k.checked << " known answers missed:\n" << k.text);
    CHECK(k.checked >= 60u);
    CHECK(k.failures == 0u);
}

// The comparison rule for S^beta words (compare(), power_bound in parity_mirror.cpp): in log space,
// so it keeps its meaning at large beta. On the known-answer row S = 0.99999, beta = 1e5 (weight
// e^-1.00001), a "GPU" result equal to the mirror's but with that word set to 0, to 0.8 or 1.25
// times the weight must be a mismatch (the former rule, 1e-5 beta relative, accepted anything in
// [0, 2 w]), while 1.05 times it (inside the propagated bound of 0.095 in log) must match.
TEST_CASE(PARITY_TEST_PREFIX "S^beta words are compared in log space at any beta", "[cpu]")
{
    const parity::Table t = parity::make_table();
    const parity::Evaluation e = parity::evaluate_cpu(t, parity::make_scene());
    const parity::KnownAnswer* row = nullptr;
    for (const parity::KnownAnswer& k : t.known)
        if (k.function == 59u && k.beta == 1e5f) row = &k;
    REQUIRE(row != nullptr);
    const size_t at = (size_t(59) * t.rows + row->row) * parity::out_words() + row->word;
    float w;
    std::memcpy(&w, &e.out[at], 4);
    REQUIRE(w > 0.3f);
    REQUIRE(w < 0.4f);
    for (float factor : {0.0f, 0.8f, 1.25f, 1.05f, 1.0f}) {
        std::vector<uint32_t> gpu = e.out;
        const float v = w * factor;
        std::memcpy(&gpu[at], &v, 4);
        const parity::Comparison c = parity::compare(t, e, gpu, 4);
        INFO("weight " << w << " x " << factor << ": " << c.first_mismatches);
        CHECK(c.per_function[59].mismatches == (factor == 0.0f || factor == 0.8f || factor == 1.25f ? 1u : 0u));
    }
}
