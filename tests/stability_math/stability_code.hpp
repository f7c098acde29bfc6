// tests/stability_math/stability_code.hpp - small helpers that build the code's inputs (lobe
// states, surfaces, neighbour records) for the stability tests. Only constructors: no expected
// value comes from here.
#ifndef PDFSIM_TESTS_STABILITY_CODE_HPP
#define PDFSIM_TESTS_STABILITY_CODE_HPP

#include <pdfsim/pdfsim.hpp>

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "stability_reference.hpp"

namespace stabcode {

using namespace pdfsim;

inline glm::vec3 to_f(stabref::D3 v) { return glm::vec3(float(v.x), float(v.y), float(v.z)); }
inline stabref::D3 to_d(glm::vec3 v) { return {v.x, v.y, v.z}; }

inline PdfsimSurfaceInfo surface(glm::vec3 n, float depth)
{
    PdfsimSurfaceInfo s;
    s.normal = n;
    s.linear_depth = depth;
    s.roughness = 0.5f;
    s.albedo_luminance = 0.5f;
    return s;
}

// A converged-looking state: mean as given, `count` frames, every one visible (weight = count).
inline PdfsimLobeState state(glm::vec3 mean, float count)
{
    PdfsimLobeState s;
    s.mean = mean;
    s.weight = count;
    s.count = count;
    return s;
}

inline PdfsimNeighborInfo neighbor(PdfsimSurfaceInfo s, PdfsimLobeState lobe, float m)
{
    PdfsimNeighborInfo n;
    n.surface = s;
    n.lobe = lobe;
    n.reservoir_m = m;
    n.connection_length = 5.0f;
    return n;
}

inline PdfsimParams params(pdfsim_uint heuristic)
{
    PdfsimParams p = pdfsim_params_default();
    p.heuristic = heuristic;
    return p;
}

inline uint32_t bits(float x)
{
    uint32_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
}

// The tables of docs/failure_modes.md are printed when PDFSIM_TEST_VERBOSE is set.
inline bool verbose()
{
    static const bool v = std::getenv("PDFSIM_TEST_VERBOSE") != nullptr;
    return v;
}

}  // namespace stabcode

#define STAB_PRINT(...)                  \
    do {                                 \
        if (stabcode::verbose())         \
        {                                \
            std::printf(__VA_ARGS__);    \
            std::fflush(stdout);         \
        }                                \
    } while (0)

#endif  // PDFSIM_TESTS_STABILITY_CODE_HPP
