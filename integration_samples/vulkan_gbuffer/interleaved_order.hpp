// interleaved_order.hpp - the order in which Renderer::time_spatial_sets runs its parameter sets in
// each round (--paired-spatial-timing, --neighbor-scaling-timing). Host code without Vulkan, so
// that the CPU tests check it (tests/sample_vulkan/test_neighbor_scaling.cpp).
#pragma once

#include <cstdint>
#include <vector>

namespace vgb {

// The order of `sets` parameter sets (0 .. sets-1) in round `round`: a balanced (Williams) Latin
// square, so that over one whole design (`sets` rounds, 2 x `sets` for an odd count) every set
// runs at every position, and right after every other set, equally often. Two sets alternate
// (0, 1), (1, 0), ...
std::vector<uint32_t> interleaved_order(uint32_t sets, uint32_t round);

}  // namespace vgb
