// neighbor_scaling.hpp - the record of --neighbor-scaling-timing R: the spatial pass timed at
// k = 0 .. kScalingNeighbors neighbours, interleaved in one submission (Renderer::time_spatial_sets),
// and how well a straight line in k describes it (issue 7: "cost should grow linearly in
// neighbours"). Separate runs per k on a shared CPU device scatter by more than one neighbour costs
// (docs/results.md "Scaling"); interleaved, every k of a round shares what slows the device down.
// Computed on the host in double precision; tested on hand-made timings
// (tests/sample_vulkan/test_neighbor_scaling.cpp).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace vgb {

// The largest k timed: the issue asks for 1..8 (the sample's --neighbors allows 0..16); k = 0,
// the pass without neighbours, is timed with them.
constexpr uint32_t kScalingNeighbors = 8;

// neighbors[i]: the k of set i; ms[round][i]: its spatial-pass milliseconds in that round (every
// round holds neighbors.size() positive values). A shared CPU device changes speed from one second
// to the next (by 30 % in one measured run), which moves every k of a round alike, so the profile
// over k is taken within rounds: each round's level is removed on a log scale (the mean log ms of
// its k), and the per-k medians of what is left are put back at the median round's level. The
// record (sample README "Neighbour scaling"):
//   rounds, neighbors, ms (per k, the rounds' values), ms_median (per k, raw)
//   ms_profile (per k)              exp(median_r(log ms[r][k] - level_r) + median_r(level_r))
//   intercept_ms, per_neighbor_ms   least-squares line through (k, ms_profile)
//   r2                              its coefficient of determination (1 - SS_res / SS_tot)
//   max_residual_ms                 the largest |ms_profile - line|
//   max_residual_fraction           that over the line's rise from the smallest k to the largest
//   per_neighbor_fraction           one neighbour's cost against the pass without neighbours:
//                                   each round's own least-squares line gives slope / intercept
//                                   (free of the round's speed); their mean over the rounds
//   per_neighbor_fraction_ci95      its 95 % interval: mean +- t(0.975, rounds - 1) standard
//                                   errors (null below 2 rounds)
// Values that cannot be computed (fewer than 2 distinct k, no spread, a value <= 0) are null.
nlohmann::json neighbor_scaling_record(const std::vector<uint32_t>& neighbors,
                                       const std::vector<std::vector<double>>& ms);

}  // namespace vgb
