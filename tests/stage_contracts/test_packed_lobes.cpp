// tests/stage_contracts/test_packed_lobes.cpp - the spatial stage on the 4-byte lobe states
// (PDFSIM_BRIDGE_PACKED_LOBES = 1: neighbours' comparison lobes decoded from the bits,
// pdfsim_comparison_lobe_unpack) against today's path (the bridge unpacks each state,
// pdfsim_bridge_load_lobe_state, and the stage fits its comparison lobe), on random scenes
// (packed_lobes_scene.hpp) and random parameters. Both read the same stored bits, so what may
// differ is only the float rounding of the two decodes of one comparison lobe (docs/math.md s.7).
//
// Contracts checked:
//  1. bit for bit where the stage reads no lobe (NONE, GEOMETRIC, MATERIAL, LIN, an unknown
//     heuristic; the hybrid at blend factor c = 0, which runs the geometric test alone);
//  2. bit for bit on lobes the layout represents exactly: uniform lobes (sharpness codes 0 and 1,
//     k' = 0), and every pixel holding the same bits with pdfsim_spatial_resampling_packed (both
//     sides decoded alike: acceptance exactly 1, as when both are fitted alike);
//  3. within tolerance elsewhere (SIMILARITY, HYBRID, soft and hard, both similarity forms,
//     alpha 1..1000, beta 1..100): per neighbour |w_packed - w_unpacked| <= kTol, hard decisions
//     equal unless the soft weight lies within kTol of the threshold, and the whole result
//     bit-identical whenever the acceptance weights are.
// Mutations that made it fail: see docs/performance.md ("The spatial stage on the packed lobes").
#include <catch2/catch.hpp>

#include "packed_lobes_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <random>

using namespace pdfsim;
using packed_lobes::Scene;
using packed_lobes::SpatialOut;

namespace {

// |w_packed - w_unpacked| per neighbour. The two decodes of one comparison lobe differ by float
// rounding: measured over every sharpness code, 2.5e-5 relative in k' at alpha = 100 and 2.5e-4 at
// alpha = 1000 (the unpacked path's mean length 1 - r loses digits as r -> 1), 2.6e-7 in the axis;
// S^beta then moves by at most 1.1e-3 (alpha 1000, beta 100). kTol = 2e-3 is 1/50 of the 4-byte
// layout's own worst S^beta change (0.10, docs/math.md s.7) and a third of its mean (0.0058).
constexpr float kTol = 2e-3f;

bool same_bits(float a, float b)
{
    uint32_t x, y;
    std::memcpy(&x, &a, 4);
    std::memcpy(&y, &b, 4);
    return x == y;
}
bool identical(const SpatialOut& a, const SpatialOut& b)
{
    const PdfsimReservoir &r = a.reservoir, &s = b.reservoir;
    return r.light_id == s.light_id && same_bits(r.light_uv.x, s.light_uv.x) && same_bits(r.light_uv.y, s.light_uv.y) &&
           same_bits(r.target, s.target) && same_bits(r.weight_sum, s.weight_sum) && same_bits(r.W, s.W) &&
           same_bits(r.M, s.M) && a.neighbors_used == b.neighbors_used && same_bits(a.acceptance_sum, b.acceptance_sum) &&
           a.shadow_rays == b.shadow_rays;
}

// What kind of lobe states the scene holds.
enum class Lobes { random, near_own, uniform_only, all_same };

struct Case
{
    Scene scene;
    PdfsimParams p;
    pdfsim_uint2 pixel;
    PdfsimReservoir canonical;
};

uint32_t random_bits(std::mt19937& g, Lobes kind, uint32_t own)
{
    uint32_t axis = uint32_t(g()) & 0xfffffu, code = uint32_t(g() % 128u), count = uint32_t(g() % 32u);
    switch (kind)
    {
    case Lobes::random: break;
    case Lobes::near_own:  // a neighbour close to the pixel's own lobe: where S^beta is steepest
        axis = (own & 0xfffffu) ^ (g() % 4u) ^ ((g() % 4u) << 10);
        code = std::min(127u, ((own >> 20) & 127u) + uint32_t(g() % 3u));
        code = code > 0u ? code - (g() % 2u) : code;
        break;
    case Lobes::uniform_only: code = g() % 2u; break;
    case Lobes::all_same: return own;
    }
    return axis | (code << 20) | (count << 27);
}

Case make_case(std::mt19937& g, Lobes kind, pdfsim_uint heuristic)
{
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    Case c;
    Scene& s = c.scene;
    s.width = 16;
    s.height = 16;
    const size_t n = size_t(s.width * s.height);
    s.surfaces.resize(n);
    s.reservoirs.resize(n);
    s.has_reservoir.resize(n);
    s.lobes.resize(n);
    s.has_lobe.resize(n);
    const float alphas[] = {1.0f, 10.0f, 100.0f, 100.0f, 1000.0f};
    s.alpha = alphas[g() % 5u];
    for (int i = 0; i < 4; ++i) s.lights[i] = glm::vec3(8.0f * u(g) - 4.0f, 8.0f * u(g) - 4.0f, 3.0f + 4.0f * u(g));
    s.visible_fraction = 0.5f + 0.5f * u(g);
    const uint32_t own_bits = (random_bits(g, Lobes::random, 0u) & ~(127u << 20)) | (uint32_t(2u + g() % 126u) << 20);
    packed_lobes::set_scene(&s);  // (scene_target reads the lights)
    for (size_t i = 0; i < n; ++i)
    {
        packed_lobes::Surface& f = s.surfaces[i];
        f.position = glm::vec3(float(i % 16u) * 0.1f, float(i / 16u) * 0.1f, 0.0f);
        f.normal = glm::normalize(glm::vec3(0.3f * (u(g) - 0.5f), 0.3f * (u(g) - 0.5f), 1.0f));
        f.depth = 5.0f * (u(g) < 0.2f ? 1.5f : 1.0f) * (1.0f + 0.05f * u(g));
        f.roughness = u(g);
        f.albedo = u(g);
        f.valid = u(g) > 0.05f;
        PdfsimReservoir r = pdfsim_reservoir_empty();
        r.light_id = u(g) < 0.1f ? PDFSIM_INVALID_LIGHT : g() % 4u;
        r.light_uv = pdfsim_float2(u(g), u(g));
        r.target = packed_lobes::scene_target(f, r.light_id);
        r.W = u(g) < 0.2f ? 0.0f : 2.0f * u(g);
        r.weight_sum = r.W * r.target;
        r.M = float(g() % 30u) + (u(g) < 0.5f ? 0.0f : u(g));
        s.reservoirs[i] = r;
        s.has_reservoir[i] = u(g) > 0.05f;
        s.lobes[i] = random_bits(g, kind, own_bits);
        s.has_lobe[i] = kind == Lobes::all_same || u(g) > 0.05f;  // (all_same: no reset state among them)
    }
    PdfsimParams& p = c.p;
    p = pdfsim_params_default();
    p.viewport_width = 16u;
    p.viewport_height = 16u;
    p.vmf_alpha = s.alpha;
    const float betas[] = {1.0f, 30.0f, 30.0f, 100.0f};
    p.vmf_beta = betas[g() % 4u];
    p.heuristic = heuristic;
    p.normalization = g() % 3u;
    p.acceptance = g() % 2u;
    p.hybrid_count = g() % 2u;
    p.large_sharpness_approx = g() % 2u;
    p.visibility_reuse = g() % 2u;
    p.bias_correction = g() % 2u;
    p.spatial_samples = 1u + g() % 16u;
    const float radii[] = {1.5f, 4.0f, 10.0f, 30.0f};
    p.spatial_radius = radii[g() % 4u];
    p.frame_index = g();
    c.pixel = pdfsim_uint2(g() % 16u, g() % 16u);
    const int own = s.index(pdfsim_int2(c.pixel));
    s.surfaces[size_t(own)].valid = true;
    s.lobes[size_t(own)] = own_bits;
    c.canonical = s.reservoirs[size_t(own)];
    packed_lobes::set_scene(nullptr);
    return c;
}

PdfsimLobeState unpacked(uint32_t bits, float alpha)
{
    PdfsimPackedLobeState pk;
    pk.data = bits;
    return pdfsim_lobe_state_unpack(pk, alpha);
}

struct Runs
{
    SpatialOut old_path, packed_state, packed_bits;
};
Runs run(Case& c)
{
    packed_lobes::set_scene(&c.scene);
    const uint32_t own = c.scene.lobes[size_t(c.scene.index(pdfsim_int2(c.pixel)))];
    Runs r;
    r.old_path = packed_lobes::spatial_unpacked(c.canonical, unpacked(own, c.scene.alpha), c.pixel, c.p);
    r.packed_state = packed_lobes::spatial_packed_state(c.canonical, unpacked(own, c.scene.alpha), c.pixel, c.p);
    PdfsimPackedLobeState pk;
    pk.data = own;
    r.packed_bits = packed_lobes::spatial_packed_bits(c.canonical, pk, c.pixel, c.p);
    packed_lobes::set_scene(nullptr);
    return r;
}

}  // namespace

TEST_CASE("stage contracts: packed lobes: bit for bit where the stage reads no lobe", "[stages][cpu][packed_lobes]")
{
    // Heuristics that read no lobe, and the hybrid at c = 0: the pixel's own count (LOBE) or its
    // reservoir's M (RESERVOIR) is at most 1, so min(n_a, n_b) - 1 <= 0 for every neighbour.
    std::mt19937 g(0x9ac4ed01u);
    int cases = 0, hybrid_zero = 0, with_neighbours = 0;
    const pdfsim_uint heuristics[] = {PDFSIM_HEURISTIC_NONE, PDFSIM_HEURISTIC_GEOMETRIC, PDFSIM_HEURISTIC_MATERIAL,
                                      PDFSIM_HEURISTIC_LIN, 6u, PDFSIM_HEURISTIC_HYBRID};
    for (int i = 0; i < 6000; ++i)
    {
        const pdfsim_uint h = heuristics[i % 6];
        Case c = make_case(g, Lobes::random, h);
        if (h == PDFSIM_HEURISTIC_HYBRID)
        {
            const size_t own = size_t(c.scene.index(pdfsim_int2(c.pixel)));
            if (c.p.hybrid_count == PDFSIM_HYBRID_COUNT_LOBE)
                c.scene.lobes[own] = (c.scene.lobes[own] & 0x07ffffffu) | (uint32_t(g() % 2u) << 27);  // count 0 or 1
            else
                c.canonical.M = float(g() % 2u);
            ++hybrid_zero;
        }
        const Runs r = run(c);
        ++cases;
        with_neighbours += r.old_path.neighbors_used > 0u ? 1 : 0;
        INFO("case " << i << " heuristic " << h << " normalization " << c.p.normalization << " alpha " << c.p.vmf_alpha);
        REQUIRE(identical(r.old_path, r.packed_state));
        REQUIRE(identical(r.old_path, r.packed_bits));
    }
    std::printf("[packed lobes] no lobe read: %d cases (%d hybrid at c = 0), %d with neighbours used: all bit-identical\n",
                cases, hybrid_zero, with_neighbours);
    CHECK(with_neighbours > cases / 2);
}

TEST_CASE("stage contracts: packed lobes: bit for bit on lobes the layout represents exactly", "[stages][cpu][packed_lobes]")
{
    std::mt19937 g(0x51a7e5u);
    int uniform_cases = 0, same_cases = 0, ones = 0;
    for (int i = 0; i < 4000; ++i)
    {
        const pdfsim_uint h = (i % 2) ? PDFSIM_HEURISTIC_SIMILARITY : PDFSIM_HEURISTIC_HYBRID;
        // Uniform lobes (codes 0 and 1 decode to k' = 0 both ways; the axis of a k = 0 lobe
        // enters no formula), the pixel's own included.
        Case c = make_case(g, Lobes::uniform_only, h);
        const size_t own = size_t(c.scene.index(pdfsim_int2(c.pixel)));
        c.scene.lobes[own] = (c.scene.lobes[own] & ~(127u << 20)) | ((g() % 2u) << 20);
        Runs r = run(c);
        INFO("uniform case " << i << " heuristic " << h);
        REQUIRE(identical(r.old_path, r.packed_state));
        REQUIRE(identical(r.old_path, r.packed_bits));
        ++uniform_cases;
        // Every pixel holds the pixel's own bits: with the packed entry both sides decode alike,
        // so each comparison gives exactly 1, as two equal fitted lobes do on today's path.
        Case d = make_case(g, Lobes::all_same, h);
        r = run(d);
        INFO("same-bits case " << i);
        REQUIRE(identical(r.old_path, r.packed_bits));
        ++same_cases;
        if (d.p.heuristic == PDFSIM_HEURISTIC_SIMILARITY && r.old_path.neighbors_used > 0u &&
            r.old_path.acceptance_sum == std::floor(r.old_path.acceptance_sum))
            ++ones;
    }
    std::printf("[packed lobes] exact lobes: %d uniform-lobe cases, %d same-bits cases bit-identical (%d similarity "
                "cases with whole acceptance sums)\n",
                uniform_cases, same_cases, ones);
    CHECK(ones > 0);
}

TEST_CASE("stage contracts: packed lobes: the acceptance weights within float rounding of the decode", "[stages][cpu][packed_lobes]")
{
    std::mt19937 g(0x7011e5u);
    double worst = 0.0, worst_state = 0.0;
    int single = 0, differing = 0, hard_flips = 0, multi = 0, used_differs = 0;
    for (int i = 0; i < 20000; ++i)
    {
        const pdfsim_uint h = (i % 2) ? PDFSIM_HEURISTIC_SIMILARITY : PDFSIM_HEURISTIC_HYBRID;
        Case c = make_case(g, (i % 4 < 2) ? Lobes::near_own : Lobes::random, h);
        const bool one = (i % 3) != 0;  // one neighbour: acceptance_sum is its weight
        if (one) c.p.spatial_samples = 1u;
        const Runs r = run(c);
        const float w_old = r.old_path.acceptance_sum;
        INFO("case " << i << " heuristic " << h << " alpha " << c.p.vmf_alpha << " beta " << c.p.vmf_beta << " acceptance "
                     << c.p.acceptance << " large " << c.p.large_sharpness_approx << " k " << c.p.spatial_samples);
        const float k = float(c.p.spatial_samples);
        for (const SpatialOut* f : {&r.packed_state, &r.packed_bits})
        {
            const double d = std::fabs(double(f->acceptance_sum) - double(w_old));
            // A bit-identical weight must leave the whole result bit-identical (the rest of the stage
            // is the same code). With several neighbours equal sums can hide unequal terms.
            if (same_bits(f->acceptance_sum, w_old))
            {
                if (one) REQUIRE(identical(*f, r.old_path));
                continue;
            }
            ++differing;
            if (c.p.acceptance == PDFSIM_ACCEPTANCE_HARD)
            {
                // A decision flipped: allowed only where the soft similarity weight S^beta sits
                // within kTol of the threshold. One neighbour, and the neighbour a run visits does
                // not depend on the heuristic, so the soft similarity run compares the same pair.
                REQUIRE(one);
                Case soft = c;
                soft.p.acceptance = PDFSIM_ACCEPTANCE_SOFT;
                soft.p.heuristic = PDFSIM_HEURISTIC_SIMILARITY;
                const float w_soft = run(soft).old_path.acceptance_sum;
                ++hard_flips;
                INFO("hard decision flipped; soft weight " << w_soft);
                REQUIRE(std::fabs(w_soft - c.p.hard_threshold) <= kTol);
                continue;
            }
            (f == &r.packed_bits ? worst : worst_state) = std::max(f == &r.packed_bits ? worst : worst_state, d / k);
            REQUIRE(d <= double(kTol) * k);
        }
        if (!one)
        {
            ++multi;
            if (r.packed_bits.neighbors_used != r.old_path.neighbors_used) ++used_differs;
        }
        else ++single;
    }
    std::printf("[packed lobes] tolerance: %d single-neighbour and %d multi-neighbour cases, %d results not bit-identical, "
                "worst |dw| per neighbour %.3g (own bits) %.3g (own state), bound %.3g; %d hard decisions flipped at the "
                "threshold; neighbours used differ in %d multi cases\n",
                single, multi, differing, worst, worst_state, double(kTol), hard_flips, used_differs);
    CHECK(differing > 0);  // the test sees rounding differences at all
    CHECK(used_differs <= multi / 200);
}
