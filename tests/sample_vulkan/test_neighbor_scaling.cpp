// test_neighbor_scaling.cpp - the record of --neighbor-scaling-timing (integration_samples/
// vulkan_gbuffer/neighbor_scaling.cpp) and the order of Renderer::time_spatial_sets
// (interleaved_order), on hand-made timings whose answers are worked out here by hand. No GPU.
#include "interleaved_order.hpp"
#include "neighbor_scaling.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <vector>

namespace {

const std::vector<uint32_t> kK{1, 2, 3, 4, 5, 6, 7, 8};

double num(const nlohmann::json& r, const char* key) {
    REQUIRE(r[key].is_number());
    return r[key].get<double>();
}

}  // namespace

TEST_CASE("neighbor_scaling: the profile takes each round's level out", "[sample_vulkan][neighbor_scaling]") {
    // Rounds at speeds 1, 1.5 and 2 of a line a + b k; round 1 has one outlier (x2 at k = 3). The
    // raw per-k median then bends at k = 3 (it picks round 2's 2 (a + 3b)), the profile does not:
    // in log terms rounds 0 and 2 agree on every k's offset from their level, so the median
    // offset is the line's own, and the median level is round 1's, whose mean log is raised by
    // log(2) / 8 through its outlier. Profile = 1.5 * 2^(1/8) * (a + b k), a straight line.
    const double a = 20.0, b = 0.8;
    std::vector<std::vector<double>> ms;
    for (double speed : {1.0, 1.5, 2.0}) {
        std::vector<double> round;
        for (uint32_t k : kK) round.push_back(speed * (a + b * k));
        ms.push_back(round);
    }
    ms[1][2] *= 2.0;
    const nlohmann::json r = vgb::neighbor_scaling_record(kK, ms);
    CHECK(r["rounds"].get<int>() == 3);
    const double scale = 1.5 * std::pow(2.0, 1.0 / 8.0);
    REQUIRE(r["ms_profile"].size() == 8);
    for (size_t i = 0; i < 8; ++i) {
        INFO("k = " << kK[i]);
        CHECK(r["ms_profile"][i].get<double>() == Approx(scale * (a + b * kK[i])).epsilon(1e-12));
    }
    CHECK(r["ms_median"][2].get<double>() == Approx(2.0 * (a + 3.0 * b)).epsilon(1e-12));
    CHECK(r["ms_median"][3].get<double>() == Approx(1.5 * (a + 4.0 * b)).epsilon(1e-12));
    CHECK(num(r, "intercept_ms") == Approx(scale * a).epsilon(1e-10));
    CHECK(num(r, "per_neighbor_ms") == Approx(scale * b).epsilon(1e-10));
    CHECK(num(r, "r2") == Approx(1.0).epsilon(1e-12));
    CHECK(num(r, "max_residual_ms") < 1e-9);
    // Rounds 0 and 2 give b / a exactly, round 1 something else: an interval of nonzero width
    // around the rounds' mean, which the next case pins.
    REQUIRE(r["per_neighbor_fraction_ci95"].size() == 2);
    const double lo = r["per_neighbor_fraction_ci95"][0].get<double>(), hi = r["per_neighbor_fraction_ci95"][1].get<double>();
    CHECK(lo < num(r, "per_neighbor_fraction"));
    CHECK(num(r, "per_neighbor_fraction") < hi);
}

TEST_CASE("neighbor_scaling: one neighbour's share and its interval, worked out by hand", "[sample_vulkan][neighbor_scaling]") {
    // Three rounds, straight lines 10 + b k with b = 0.1, 0.2, 0.3: each round's slope over
    // intercept is 0.01, 0.02, 0.03; mean 0.02, standard deviation 0.01, standard error
    // 0.01 / sqrt(3); Student's t for 2 degrees of freedom 4.303 (not the normal 1.96): the
    // interval is 0.02 +- 4.303 * 0.01 / sqrt(3) = [-0.004844, 0.044844].
    std::vector<std::vector<double>> ms;
    for (double b : {0.1, 0.2, 0.3}) {
        std::vector<double> round;
        for (uint32_t k : kK) round.push_back(10.0 + b * k);
        ms.push_back(round);
    }
    const nlohmann::json r = vgb::neighbor_scaling_record(kK, ms);
    CHECK(num(r, "per_neighbor_fraction") == Approx(0.02).epsilon(1e-10));
    REQUIRE(r["per_neighbor_fraction_ci95"].size() == 2);
    const double half = 4.303 * 0.01 / std::sqrt(3.0);
    CHECK(r["per_neighbor_fraction_ci95"][0].get<double>() == Approx(0.02 - half).epsilon(1e-9));
    CHECK(r["per_neighbor_fraction_ci95"][1].get<double>() == Approx(0.02 + half).epsilon(1e-9));
}

TEST_CASE("neighbor_scaling: a curved profile, worked out by hand", "[sample_vulkan][neighbor_scaling]") {
    // ms = 10 + k^2 in both rounds, k = 1..8: mean k 4.5, Sxx 42, mean ms 35.5,
    // Sxy = sum k^3 - 4.5 sum k^2 = 1296 - 918 = 378, so the line is -5 + 9 k;
    // SS_tot = sum k^4 - 8 * 25.5^2 = 8772 - 5202 = 3570, SS_reg = 81 * 42 = 3402, R^2 = 3402 / 3570;
    // residuals k^2 - 9k + 15: largest |.| 7 at k = 1 and 8, the line's rise 9 * 7 = 63.
    std::vector<std::vector<double>> ms(2);
    for (auto& round : ms)
        for (uint32_t k : kK) round.push_back(10.0 + double(k) * k);
    const nlohmann::json r = vgb::neighbor_scaling_record(kK, ms);
    CHECK(num(r, "intercept_ms") == Approx(-5.0).epsilon(1e-10));
    CHECK(num(r, "per_neighbor_ms") == Approx(9.0).epsilon(1e-10));
    CHECK(num(r, "r2") == Approx(3402.0 / 3570.0).epsilon(1e-12));
    CHECK(num(r, "max_residual_ms") == Approx(7.0).epsilon(1e-10));
    CHECK(num(r, "max_residual_fraction") == Approx(1.0 / 9.0).epsilon(1e-10));
    CHECK(r["per_neighbor_fraction"].is_null());  // a negative intercept has no meaningful ratio
}

TEST_CASE("neighbor_scaling: degenerate timings give nulls, not NaN", "[sample_vulkan][neighbor_scaling]") {
    const nlohmann::json none = vgb::neighbor_scaling_record(kK, {});
    CHECK(none["rounds"].get<int>() == 0);
    CHECK(none["ms_profile"].is_null());
    CHECK(none["r2"].is_null());

    // One k: no line.
    const nlohmann::json one = vgb::neighbor_scaling_record({4}, {{3.0}, {3.5}});
    CHECK(one["ms_profile"].size() == 1);
    CHECK(one["per_neighbor_ms"].is_null());

    // Flat timings: a line of slope 0, no variance to explain, no rise.
    const nlohmann::json flat = vgb::neighbor_scaling_record({1, 2, 3}, {{5.0, 5.0, 5.0}, {6.0, 6.0, 6.0}});
    CHECK(num(flat, "per_neighbor_ms") == Approx(0.0).margin(1e-12));
    CHECK(flat["r2"].is_null());
    CHECK(flat["max_residual_fraction"].is_null());

    // A round with a zero (no timestamp) or the wrong length is left out of the profile and the
    // interval; a single remaining round has no interval.
    const nlohmann::json partial = vgb::neighbor_scaling_record({1, 2}, {{1.0, 2.0}, {0.0, 2.0}, {1.0}});
    CHECK(partial["rounds"].get<int>() == 3);
    CHECK(partial["ms_profile"][0].get<double>() == Approx(1.0));
    CHECK(partial["ms_profile"][1].get<double>() == Approx(2.0));
    CHECK(partial["per_neighbor_fraction_ci95"].is_null());
}

TEST_CASE("interleaved_order: a balanced Latin square", "[sample_vulkan][neighbor_scaling]") {
    // Two sets: the paired timing's alternation (0, 1), (1, 0), ...
    CHECK(vgb::interleaved_order(2, 0) == std::vector<uint32_t>{0, 1});
    CHECK(vgb::interleaved_order(2, 1) == std::vector<uint32_t>{1, 0});
    CHECK(vgb::interleaved_order(1, 5) == std::vector<uint32_t>{0});
    for (uint32_t n : {3u, 4u, 8u}) {
        INFO("sets " << n);
        const uint32_t rounds = n % 2 == 0 ? n : 2 * n;  // one whole design
        std::vector<std::vector<int>> position(n, std::vector<int>(n, 0)), follows(n, std::vector<int>(n, 0));
        for (uint32_t i = 0; i < rounds; ++i) {
            const std::vector<uint32_t> row = vgb::interleaved_order(n, i);
            REQUIRE(std::set<uint32_t>(row.begin(), row.end()).size() == n);  // every set once
            for (uint32_t j = 0; j < n; ++j) {
                REQUIRE(row[j] < n);
                position[row[j]][j] += 1;
                if (j > 0) follows[row[j - 1]][row[j]] += 1;
            }
        }
        const int per_position = int(rounds / n), per_follow = int(rounds / n);
        for (uint32_t s = 0; s < n; ++s)
            for (uint32_t t = 0; t < n; ++t) {
                CHECK(position[s][t] == per_position);
                if (s != t) CHECK(follows[s][t] == per_follow);
            }
    }
}
