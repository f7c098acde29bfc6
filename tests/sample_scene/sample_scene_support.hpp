// sample_scene_support.hpp - shared helpers of the scene tests: the C++ binding of scene_bvh.h's
// load functions (global buffers, bound in sample_scene_support.cpp) and independent references.
#ifndef VGB_SAMPLE_SCENE_SUPPORT_HPP
#define VGB_SAMPLE_SCENE_SUPPORT_HPP

#include "geometry.hpp"
#include "scene_shaders.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace vgb_test {

// The buffers scene_load_bvh_node / scene_load_bvh_triangle read (one BVH at a time per test).
extern std::vector<vgb::SceneBvhNode> g_nodes;
extern std::vector<vgb::SceneBvhTriangle> g_tris;

// Builds the BVH over the triangles and binds it.
void bind_bvh(const std::vector<glm::vec3>& v0, const std::vector<glm::vec3>& v1, const std::vector<glm::vec3>& v2,
              vgb::BvhBuildStats* stats = nullptr);

// Independent reference: does the segment a -> b (excluding a small fraction `margin` at each end)
// cross the triangle? Double precision, plane intersection plus same-side tests on the three edges.
// Returns +1 for a clear hit, 0 for a clear miss, -1 when the hit point is within `edge_tol` of an
// edge or the segment lies near the triangle's plane (undecided: callers skip those cases).
int segment_hits_triangle_ref(glm::dvec3 a, glm::dvec3 b, glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 p2, double edge_tol);

// A small seeded RNG (splitmix64), so the tests do not depend on the standard library's engines.
struct Rng
{
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9e3779b97f4a7c15ull);
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    }
    double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
    float uniformf() { return float(next() >> 40) * (1.0f / 16777216.0f); }         // [0, 1)
};

std::string read_text(const std::string& path);

}  // namespace vgb_test

#endif
