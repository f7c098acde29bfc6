// scene_shaders.hpp - the scene's shader functions compiled as C++ (namespace vgb): the same text
// as the shaders (shaders/scene_brdf.h, scene_lights.h, scene_bvh.h), for CPU tests and host
// tools. scene_bvh.h needs the two load functions defined once per program in namespace vgb:
//   SceneBvhNode scene_load_bvh_node(pdfsim_uint i);
//   SceneBvhTriangle scene_load_bvh_triangle(pdfsim_uint i);
#ifndef VGB_SCENE_SHADERS_HPP
#define VGB_SCENE_SHADERS_HPP

#include "scene_gpu.hpp"

namespace vgb {
#include "scene_brdf.h"
#include "scene_lights.h"
#include "scene_bvh.h"
}  // namespace vgb

#endif  // VGB_SCENE_SHADERS_HPP
