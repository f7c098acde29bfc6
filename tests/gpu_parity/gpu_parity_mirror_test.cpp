// tests/gpu_parity/gpu_parity_mirror_test.cpp - CPU checks of the parity test's host side (no
// Vulkan): the table holds the edge cases it claims, the C++ mirror evaluates every function on
// every row inside the buffers, deterministically, and reaches every stage path. Runs in the ASan
// build too, so the edge-case rows also exercise the C++ headers under the sanitizers.
#include <catch2/catch.hpp>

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

TEST_CASE("gpu_parity: the input table holds ordinary values and every edge case", "[cpu]")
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

TEST_CASE("gpu_parity: the C++ mirror evaluates every function on every row", "[cpu]")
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
