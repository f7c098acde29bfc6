// geometry.hpp - the host-side building blocks behind scene.hpp, public so tests/sample_scene can
// check each one alone: keyframes, tessellation, the BVH builder, VPLs and the alias table.
#ifndef VGB_GEOMETRY_HPP
#define VGB_GEOMETRY_HPP

#include "scene.hpp"

#include <glm/glm.hpp>

#include <cstdint>
#include <vector>

namespace vgb {

// ---- keyframes (animation.cpp) ----------------------------------------------------------------
// The transform at `time`: keys linear in every component (position, Euler angles, scale), clamped
// before the first and after the last key. keys must be non-empty and sorted by time.
Transform transform_at(const std::vector<TransformKey>& keys, double time);
// p_world = T(position) * Rz * Ry * Rx * S(scale) * p_local (angles in degrees).
glm::mat4 transform_matrix(const Transform& t);

// ---- tessellation (tessellate.cpp) ------------------------------------------------------------
// A shape in its local space: positions, unit normals, unit tangents along +u with the bitangent
// sign, uv in metres along the surface, counter-clockwise triangles seen from outside.
struct LocalMesh
{
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;
    std::vector<glm::vec4> tangents;  // xyz tangent, w bitangent sign
    std::vector<glm::vec2> uvs;
    std::vector<glm::uvec3> triangles;
};
LocalMesh tessellate(const ObjectDesc& object);
// Triangle count of tessellate(object) without building it (the loader's limit check).
uint64_t tessellated_triangle_count(const ObjectDesc& object);

// ---- BVH (bvh.cpp) ----------------------------------------------------------------------------
// Builds the shadow-ray BVH over triangles given by their three world positions (triangle i of
// `tris` has SceneTriangle index i). Binned SAH for the top 8 levels, then object-median splits,
// so depth <= SCENE_BVH_MAX_DEPTH for up to kMaxTriangles triangles; leaves <= 4 triangles
// (<= SCENE_BVH_MAX_LEAF). Node boxes are padded by a relative 1e-6 of their coordinates so
// float rounding in the slab test never loses a triangle that touches a box face.
// An empty input gives one node with an empty box (lo > hi), which no ray touches.
struct BvhBuildStats
{
    uint32_t depth = 0;      // levels below the root
    uint32_t max_leaf = 0;   // largest leaf
};
void build_bvh(const std::vector<glm::vec3>& v0, const std::vector<glm::vec3>& v1, const std::vector<glm::vec3>& v2,
               std::vector<SceneBvhNode>& nodes, std::vector<SceneBvhTriangle>& tris, BvhBuildStats* stats = nullptr);

// ---- VPLs and the alias table (vpl.cpp) ---------------------------------------------------------
// The number of VPLs of each light: vpl_count shared in proportion to the lights' areas (largest
// remainder), at least one each. Requires vpl_count >= number of lights.
std::vector<uint32_t> vpl_counts_by_area(const std::vector<double>& areas, uint32_t vpl_count);
// The j-th of n VPL points on the unit square: the Hammersley point ((j + 0.5) / n, radical
// inverse base 2 of j) (Keller 1997, "Instant Radiosity"; a (0, m, 2)-net for n = 2^m).
glm::vec2 vpl_point(uint32_t j, uint32_t n);
// Walker/Vose alias table for the given non-negative weights (Vose 1991, "A Linear Algorithm for
// Generating Random Numbers with a Given Distribution"), built in double precision. All-zero or
// empty weights give a uniform table. pmf receives weight_i / sum (0 when the sum is 0).
void build_alias_table(const std::vector<double>& weights, std::vector<SceneAliasEntry>& table, std::vector<float>& pmf);

}  // namespace vgb

#endif  // VGB_GEOMETRY_HPP
