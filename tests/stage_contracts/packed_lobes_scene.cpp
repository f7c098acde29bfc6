// tests/stage_contracts/packed_lobes_scene.cpp - the scene shared by the two stage builds.
#include "packed_lobes_scene.hpp"

#include <stdexcept>

namespace packed_lobes {

namespace {
const Scene* g_scene = nullptr;
}

void set_scene(const Scene* s) { g_scene = s; }
const Scene& scene()
{
    if (!g_scene) throw std::logic_error("packed_lobes: set_scene() first");
    return *g_scene;
}

float scene_target(const Surface& s, pdfsim::pdfsim_uint light_id)
{
    if (light_id >= 4u) return 0.0f;
    const glm::vec3 l = scene().lights[light_id] - s.position;
    const float d2 = glm::dot(l, l);
    if (!(d2 > 1e-6f)) return 0.0f;
    const float c = glm::dot(s.normal, l) / std::sqrt(d2);
    return c > 0.0f ? (1.0f + float(light_id)) * c / d2 : 0.0f;
}

glm::vec3 scene_sample_vector(const Surface& s, pdfsim::pdfsim_uint light_id)
{
    if (light_id >= 4u) return glm::vec3(0.0f);
    return scene().lights[light_id] - s.position;
}

bool scene_visible(const Surface& s, pdfsim::pdfsim_uint light_id)
{
    if (light_id >= 4u) return false;
    // A hash of the surface position and the light: the same answer for the same query in both builds.
    uint32_t h = uint32_t(int32_t(s.position.x * 97.0f)) * 0x9e3779b1u ^ uint32_t(int32_t(s.position.y * 89.0f)) * 0x85ebca77u ^
                 (light_id + 1u) * 0xc2b2ae3du;
    h ^= h >> 15;
    h *= 0x2c1b3c6du;
    h ^= h >> 12;
    return float(h & 0xffffu) / 65536.0f < scene().visible_fraction;
}

}  // namespace packed_lobes
