// scene.cpp - first version: the interface only; every function reports that it is not written yet.
#include "scene.hpp"

namespace vgb {

std::string resolve_scene_path(const std::string& name_or_path) { return name_or_path; }
std::vector<std::string> builtin_scene_names() { return {"contact", "glossy", "materials", "animated"}; }

bool load_scene(const std::string& path, Scene&, std::string& error)
{
    error = path + ": scene loading is not implemented yet";
    return false;
}

bool parse_scene(const std::string&, const std::string& origin, Scene&, std::string& error)
{
    error = origin + ": scene loading is not implemented yet";
    return false;
}

double scene_time(const Scene& scene, uint32_t frame) { return double(frame) / double(scene.frame_rate); }
bool scene_is_animated(const Scene&) { return false; }
CameraPose camera_at(const Scene& scene, double) { return scene.camera.empty() ? CameraPose{} : scene.camera[0].pose; }
SceneStaticData build_static_data(const Scene&) { return {}; }
SceneFrameData build_frame_data(const Scene&, uint32_t frame)
{
    SceneFrameData d;
    d.frame = frame;
    return d;
}

bool export_scene(const Scene&, uint32_t, const std::string& dir, std::string& error)
{
    error = dir + ": --export is not implemented yet";
    return false;
}

}  // namespace vgb
