// interleaved_order.cpp - see interleaved_order.hpp.
#include "interleaved_order.hpp"

#include <algorithm>

namespace vgb {

std::vector<uint32_t> interleaved_order(uint32_t sets, uint32_t round) {
    // A Williams design: row 0 is 0, 1, n-1, 2, n-2, ...; row r adds r (mod n); for an odd n the
    // second n rows are the first n reversed. Over n rounds (2n for an odd n) every set runs at
    // every position equally often and follows every other set equally often, so neither a warm
    // cache left by a set nor a core freed by it favours one set. Two sets: (0, 1), (1, 0), ...
    std::vector<uint32_t> row(sets);
    for (uint32_t j = 0, lo = 1, hi = sets - 1; j < sets; ++j)
        row[j] = j == 0 ? 0u : (j % 2 == 1 ? lo++ : hi--);
    for (uint32_t& v : row) v = (v + round) % sets;
    if (sets % 2 == 1 && (round / sets) % 2 == 1) std::reverse(row.begin(), row.end());
    return row;
}

}  // namespace vgb
