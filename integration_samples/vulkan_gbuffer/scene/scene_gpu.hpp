// scene_gpu.hpp - the scene's portable shader headers compiled as C++ (namespace vgb), with the
// layout checks that make the std::vectors of scene.hpp uploadable byte for byte.
//
// The same text as the shaders: shaders/scene_layout.h (buffers), and for host code and CPU tests
// shaders/scene_brdf.h, scene_lights.h, scene_bvh.h (included where needed, see those files).
#ifndef VGB_SCENE_GPU_HPP
#define VGB_SCENE_GPU_HPP

#include <pdfsim/pdfsim.hpp>

#include <cstddef>

namespace vgb {
using namespace pdfsim;
#include "scene_layout.h"

// std430 = HLSL structured buffer = C++ (scene_layout.h's rules); a change here is a change of the
// GPU contract.
static_assert(sizeof(SceneVertex) == 64, "SceneVertex: 4 x vec4");
static_assert(offsetof(SceneVertex, prev_position) == 16 && offsetof(SceneVertex, normal) == 32 &&
                  offsetof(SceneVertex, tangent) == 48, "SceneVertex layout");
static_assert(sizeof(SceneTriangle) == 16, "SceneTriangle: uvec4");
static_assert(sizeof(SceneBvhTriangle) == 48, "SceneBvhTriangle: 3 x vec4");
static_assert(sizeof(SceneBvhNode) == 32, "SceneBvhNode: 2 x vec4");
static_assert(sizeof(SceneMaterial) == 64, "SceneMaterial: 4 x vec4");
static_assert(offsetof(SceneMaterial, specular) == 16 && offsetof(SceneMaterial, checker_albedo_roughness) == 32 &&
                  offsetof(SceneMaterial, checker) == 48, "SceneMaterial layout");
static_assert(sizeof(SceneRectLight) == 128, "SceneRectLight: 8 x vec4");
static_assert(offsetof(SceneRectLight, prev_corner) == 48 && offsetof(SceneRectLight, radiance) == 96 &&
                  offsetof(SceneRectLight, vpls) == 112, "SceneRectLight layout");
static_assert(sizeof(SceneVpl) == 16 && offsetof(SceneVpl, light) == 8 && offsetof(SceneVpl, pmf) == 12, "SceneVpl layout");
static_assert(sizeof(SceneAliasEntry) == 8 && offsetof(SceneAliasEntry, alias) == 4, "SceneAliasEntry layout");
static_assert(sizeof(SceneLightTileEntry) == 20 && offsetof(SceneLightTileEntry, id) == 16,
              "SceneLightTileEntry layout (std430 and HLSL structured buffers: a SceneVpl and a uint, stride 20)");
}  // namespace vgb

#endif  // VGB_SCENE_GPU_HPP
