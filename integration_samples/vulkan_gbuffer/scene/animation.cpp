// animation.cpp - keyframes: linear interpolation of transforms and cameras.
#include "geometry.hpp"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace vgb {
namespace {

// Index k of the segment [keys[k], keys[k+1]] that contains `time` and the blend weight in it;
// clamped to the ends.
template <class Key>
void find_segment(const std::vector<Key>& keys, double time, size_t& k, float& w)
{
    k = 0;
    w = 0.0f;
    if (keys.size() < 2 || !(time > double(keys.front().time)))
        return;
    if (time >= double(keys.back().time))
    {
        k = keys.size() - 1;
        return;
    }
    // First key strictly after `time`; the loader guarantees strictly increasing times.
    auto it = std::upper_bound(keys.begin(), keys.end(), time,
                               [](double t, const Key& key) { return t < double(key.time); });
    k = size_t(it - keys.begin()) - 1;
    const double t0 = keys[k].time, t1 = keys[k + 1].time;
    w = float((time - t0) / (t1 - t0));
}

}  // namespace

Transform transform_at(const std::vector<TransformKey>& keys, double time)
{
    if (keys.empty())
        return Transform{};
    size_t k;
    float w;
    find_segment(keys, time, k, w);
    if (w == 0.0f)
        return keys[k].transform;
    const Transform& a = keys[k].transform;
    const Transform& b = keys[k + 1].transform;
    Transform t;
    t.position = a.position * (1.0f - w) + b.position * w;
    t.rotation_deg = a.rotation_deg * (1.0f - w) + b.rotation_deg * w;
    t.scale = a.scale * (1.0f - w) + b.scale * w;
    return t;
}

glm::mat4 transform_matrix(const Transform& t)
{
    glm::mat4 m = glm::translate(glm::mat4(1.0f), t.position);
    m = glm::rotate(m, glm::radians(t.rotation_deg.z), glm::vec3(0, 0, 1));
    m = glm::rotate(m, glm::radians(t.rotation_deg.y), glm::vec3(0, 1, 0));
    m = glm::rotate(m, glm::radians(t.rotation_deg.x), glm::vec3(1, 0, 0));
    return glm::scale(m, t.scale);
}

CameraPose camera_at(const Scene& scene, double time)
{
    if (scene.camera.empty())
        return CameraPose{};
    size_t k;
    float w;
    find_segment(scene.camera, time, k, w);
    if (w == 0.0f)
        return scene.camera[k].pose;
    const CameraPose& a = scene.camera[k].pose;
    const CameraPose& b = scene.camera[k + 1].pose;
    CameraPose c;
    c.position = a.position * (1.0f - w) + b.position * w;
    c.target = a.target * (1.0f - w) + b.target * w;
    c.up = a.up * (1.0f - w) + b.up * w;
    c.fov_x_deg = a.fov_x_deg * (1.0f - w) + b.fov_x_deg * w;
    return c;
}

double scene_time(const Scene& scene, uint32_t frame)
{
    return double(frame) / double(scene.frame_rate > 0.0f ? scene.frame_rate : 30.0f);
}

namespace {
bool transforms_differ(const Transform& a, const Transform& b)
{
    return a.position != b.position || a.rotation_deg != b.rotation_deg || a.scale != b.scale;
}
bool keys_move(const std::vector<TransformKey>& keys)
{
    for (size_t i = 1; i < keys.size(); ++i)
        if (transforms_differ(keys[i].transform, keys[0].transform))
            return true;
    return false;
}
}  // namespace

bool scene_is_animated(const Scene& scene)
{
    for (size_t i = 1; i < scene.camera.size(); ++i)
    {
        const CameraPose& a = scene.camera[0].pose;
        const CameraPose& b = scene.camera[i].pose;
        if (a.position != b.position || a.target != b.target || a.up != b.up || a.fov_x_deg != b.fov_x_deg)
            return true;
    }
    for (const ObjectDesc& o : scene.objects)
        if (keys_move(o.keys))
            return true;
    for (const RectLightDesc& l : scene.lights)
        if (keys_move(l.keys))
            return true;
    return false;
}

}  // namespace vgb
