// vpl.cpp - rectangle lights as virtual point lights, and the alias table that samples them by
// power. The convention the shaders use is in shaders/scene_lights.h.
#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace vgb {

std::vector<uint32_t> vpl_counts_by_area(const std::vector<double>& areas, uint32_t vpl_count)
{
    const size_t n = areas.size();
    std::vector<uint32_t> counts(n, 0);
    if (n == 0) return counts;
    const double total = std::accumulate(areas.begin(), areas.end(), 0.0);
    // Every light first gets one VPL; the rest is shared by area, largest remainder first.
    const uint64_t rest = vpl_count > n ? uint64_t(vpl_count) - n : 0;
    std::vector<double> remainder(n, 0.0);
    uint64_t given = 0;
    for (size_t i = 0; i < n; ++i)
    {
        const double share = total > 0.0 ? double(rest) * areas[i] / total : double(rest) / double(n);
        const double whole = std::floor(share);
        counts[i] = 1 + uint32_t(whole);
        remainder[i] = share - whole;
        given += uint64_t(whole);
    }
    std::vector<size_t> idx(n);
    std::iota(idx.begin(), idx.end(), size_t(0));
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return remainder[a] > remainder[b]; });
    for (size_t k = 0; given < rest && k < n; ++k, ++given)
        ++counts[idx[k]];
    return counts;
}

glm::vec2 vpl_point(uint32_t j, uint32_t n)
{
    uint32_t bits = j;  // radical inverse in base 2: reverse the bits
    bits = (bits << 16) | (bits >> 16);
    bits = ((bits & 0x00ff00ffu) << 8) | ((bits & 0xff00ff00u) >> 8);
    bits = ((bits & 0x0f0f0f0fu) << 4) | ((bits & 0xf0f0f0f0u) >> 4);
    bits = ((bits & 0x33333333u) << 2) | ((bits & 0xccccccccu) >> 2);
    bits = ((bits & 0x55555555u) << 1) | ((bits & 0xaaaaaaaau) >> 1);
    const double s = (double(j) + 0.5) / double(n == 0 ? 1 : n);
    const double t = double(bits) * (1.0 / 4294967296.0);
    return glm::vec2(float(s), float(t));
}

void build_alias_table(const std::vector<double>& weights, std::vector<SceneAliasEntry>& table, std::vector<float>& pmf)
{
    const size_t n = weights.size();
    table.assign(n, SceneAliasEntry{1.0f, 0u});
    pmf.assign(n, 0.0f);
    if (n == 0) return;
    double total = 0.0;
    for (double w : weights) total += (w > 0.0 && std::isfinite(w)) ? w : 0.0;
    if (!(total > 0.0))
    {
        for (size_t i = 0; i < n; ++i) table[i] = SceneAliasEntry{1.0f, uint32_t(i)};
        return;
    }
    // Vose: scaled probabilities n p_i; bins under 1 ("small") are topped up by one "large" bin.
    std::vector<double> q(n);
    std::vector<uint32_t> small, large;
    small.reserve(n);
    large.reserve(n);
    for (size_t i = 0; i < n; ++i)
    {
        const double w = (weights[i] > 0.0 && std::isfinite(weights[i])) ? weights[i] : 0.0;
        pmf[i] = float(w / total);
        q[i] = w / total * double(n);
        (q[i] < 1.0 ? small : large).push_back(uint32_t(i));
    }
    while (!small.empty() && !large.empty())
    {
        const uint32_t s = small.back();
        small.pop_back();
        const uint32_t l = large.back();
        table[s] = SceneAliasEntry{float(q[s]), l};
        q[l] -= 1.0 - q[s];
        if (q[l] < 1.0)
        {
            large.pop_back();
            small.push_back(l);
        }
    }
    // What is left is 1 up to rounding: keep itself.
    for (uint32_t i : large) table[i] = SceneAliasEntry{1.0f, i};
    for (uint32_t i : small) table[i] = SceneAliasEntry{1.0f, i};
}

}  // namespace vgb
