// sample_scene_support.cpp - the BVH buffers of the C++ build of scene_bvh.h, and references.
#include "sample_scene_support.hpp"

#include <fstream>
#include <sstream>

namespace vgb {
// scene_bvh.h's load functions, bound to the tests' global buffers (out of range: an empty node /
// a degenerate triangle, as a robust shader binding would do).
SceneBvhNode scene_load_bvh_node(pdfsim_uint i)
{
    if (i < vgb_test::g_nodes.size()) return vgb_test::g_nodes[i];
    SceneBvhNode n;
    n.bounds_min = glm::vec4(1.0f, 1.0f, 1.0f, 0.0f);
    n.bounds_max = glm::vec4(-1.0f, -1.0f, -1.0f, 0.0f);
    return n;
}
SceneBvhTriangle scene_load_bvh_triangle(pdfsim_uint i)
{
    if (i < vgb_test::g_tris.size()) return vgb_test::g_tris[i];
    return SceneBvhTriangle{glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f)};
}
}  // namespace vgb

namespace vgb_test {

std::vector<vgb::SceneBvhNode> g_nodes;
std::vector<vgb::SceneBvhTriangle> g_tris;

void bind_bvh(const std::vector<glm::vec3>& v0, const std::vector<glm::vec3>& v1, const std::vector<glm::vec3>& v2,
              vgb::BvhBuildStats* stats)
{
    vgb::build_bvh(v0, v1, v2, g_nodes, g_tris, stats);
}

int segment_hits_triangle_ref(glm::dvec3 a, glm::dvec3 b, glm::dvec3 p0, glm::dvec3 p1, glm::dvec3 p2, double edge_tol)
{
    const glm::dvec3 n = glm::cross(p1 - p0, p2 - p0);
    const double nl = glm::length(n);
    if (!(nl > 0.0)) return 0;
    const glm::dvec3 un = n / nl;
    const double da = glm::dot(un, a - p0), db = glm::dot(un, b - p0);
    const double seg = glm::length(b - a);
    if (std::abs(da) < 1e-9 * (1.0 + seg) && std::abs(db) < 1e-9 * (1.0 + seg)) return -1;  // in the plane
    if ((da > 0.0) == (db > 0.0) && da != 0.0 && db != 0.0) return 0;
    const double t = da / (da - db);
    const glm::dvec3 x = a + (b - a) * t;
    // Signed distances of x to the three edge lines, inside the triangle's plane.
    const glm::dvec3 q[3] = {p0, p1, p2};
    double dmin = 1e300;
    for (int i = 0; i < 3; ++i)
    {
        const glm::dvec3 e = q[(i + 1) % 3] - q[i];
        const double d = glm::dot(glm::cross(e, x - q[i]), un) / glm::length(e);
        dmin = std::min(dmin, d);
    }
    if (dmin <= -edge_tol) return 0;             // clearly outside
    if (dmin < edge_tol) return -1;              // on an edge: undecided
    if (t < 1e-4 || t > 1.0 - 1e-4) return -1;  // hit near an end of the segment: undecided
    return 1;
}

std::string read_text(const std::string& path)
{
    std::ifstream f(path, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

}  // namespace vgb_test
