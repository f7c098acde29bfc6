// scene.hpp - the Vulkan sample's scenes on the host: load a JSON scene file, evaluate it at a
// frame, and hand the renderer flat arrays ready to upload (target vgb_scene).
//
// How the renderer uses it:
//   vgb::Scene scene; std::string error;
//   if (!vgb::load_scene(vgb::resolve_scene_path("contact"), scene, error)) { print(error); exit(2); }
//   vgb::SceneStaticData s = vgb::build_static_data(scene);      // upload once
//   for (uint32_t f = 0; f < frames; ++f) {
//       vgb::SceneFrameData d = vgb::build_frame_data(scene, f); // upload every frame (or once if
//       ...                                                       // !scene_is_animated(scene))
//   }
//   vgb::export_scene(scene, f, dir, error);                      // --export DIR
// The GPU structs (SceneVertex, ...) are in shaders/scene_layout.h; the formulas the shaders use
// (BRDF, lights, BVH traversal) are in shaders/scene_*.h and are the same text on the host.
//
// Conventions (docs/scenes.md): right-handed world space, y up, metres, seconds; radiance in
// W m^-2 sr^-1, linear RGB; angles in degrees in files and in these structs.
#ifndef VGB_SCENE_HPP
#define VGB_SCENE_HPP

#include "rect_irradiance.hpp"  // vgb::rect_light_irradiance(): the --reference test's closed form
#include "scene_gpu.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace vgb {

// ===========================================================================================
// The scene description: what the JSON file says (docs/scenes.md has the schema).
// ===========================================================================================

enum class ShapeType
{
    plane,      // a rectangle meant as ground: x and z extents `size.x`, `size.z`, normal +y (one quad)
    rectangle,  // x extent size.x, z extent size.z, at y = 0, normal +y (local space)
    box,        // axis-aligned in local space, extents size (m), centred at the origin
    sphere,     // radius `radius` (m), centred at the origin, `segments` longitude steps (latitude: half)
};

// A rigid placement: p_world = T(position) * R * S(scale) * p_local, R = Rz * Ry * Rx of
// rotation_deg (x applied first).
struct Transform
{
    glm::vec3 position{0.0f};
    glm::vec3 rotation_deg{0.0f};
    glm::vec3 scale{1.0f};
};

// Keyframes are linear in every component; before the first key the first holds, after the last
// the last holds. A thing with one key does not move.
struct TransformKey
{
    float time = 0.0f;  // seconds
    Transform transform;
};

// A pinhole camera. fov_x_deg is the full horizontal field of view.
struct CameraPose
{
    glm::vec3 position{0.0f, 1.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fov_x_deg = 60.0f;
};

struct CameraKey
{
    float time = 0.0f;  // seconds
    CameraPose pose;
};

// Lambert + GGX (shaders/scene_brdf.h). Procedural variation is over the shape's uv.
struct MaterialDesc
{
    std::string name;
    glm::vec3 albedo{0.8f};      // linear RGB in [0, 1]
    float roughness = 0.5f;      // perceptual roughness in [0, 1]; GGX alpha = roughness^2
    float metallic = 0.0f;       // [0, 1]
    float f0 = 0.04f;            // dielectric normal-incidence reflectance [0, 1]
    float checker_scale = 0.0f;  // checker cells per uv unit; 0 = no checker
    glm::vec3 checker_albedo{0.2f};
    float checker_roughness = 0.5f;
    float normal_amplitude = 0.0f;  // [0, 1]; 0 = no procedural normal perturbation
    float normal_frequency = 0.0f;  // bumps per uv unit
};

struct ObjectDesc
{
    std::string name;
    ShapeType shape = ShapeType::box;
    glm::vec3 size{1.0f};     // box: extents; rectangle, plane: x and z extents (y unused)
    float radius = 0.5f;      // sphere
    uint32_t segments = 32;   // sphere: longitude steps (>= 3); latitude steps are half
    uint32_t material = 0;    // index into Scene::materials
    std::vector<TransformKey> keys;  // at least one
};

// A one-sided rectangle light. Local space like `rectangle` (x extent size.x, z extent size.y,
// at y = 0) but it emits towards local -y, i.e. downwards when not rotated (ceiling lights).
struct RectLightDesc
{
    std::string name;
    glm::vec2 size{1.0f};        // local x and z extents (m)
    glm::vec3 radiance{1.0f};    // W m^-2 sr^-1, linear RGB, >= 0
    std::vector<TransformKey> keys;  // at least one
};

struct Scene
{
    std::string name;
    std::string description;
    std::string source_path;    // the file it was loaded from ("" when parsed from text)
    float frame_rate = 30.0f;   // animation frames per second: frame f is at time f / frame_rate
    uint32_t vpl_count = 1000000;  // VPLs over all lights (the talk's 1M), shared by area
    std::vector<CameraKey> camera;  // at least one
    std::vector<MaterialDesc> materials;
    std::vector<ObjectDesc> objects;
    std::vector<RectLightDesc> lights;
};

// Limits the loader enforces (they keep every buffer under lavapipe's 128 MiB storage-buffer
// range and the BVH within scene_bvh.h's stack).
constexpr uint32_t kMaxVplCount = 4u * 1024u * 1024u;   // 64 MiB of SceneVpl
constexpr uint32_t kMaxTriangles = 1u << 20;
constexpr uint32_t kMaxSphereSegments = 512;

// ===========================================================================================
// Loading.
// ===========================================================================================

// A built-in scene's name ("contact", "glossy", "materials", "animated") gives the path of its
// file in the source tree's scenes/ folder; anything else is returned unchanged (a path).
std::string resolve_scene_path(const std::string& name_or_path);

// The names of the built-in scenes, default ("contact") first.
std::vector<std::string> builtin_scene_names();

// Reads and validates a scene file. On failure returns false and `error` names the file and the
// field, e.g. "scenes/x.json: objects[2].radius: must be > 0 (got -1)"; the sample exits 2.
bool load_scene(const std::string& path, Scene& scene, std::string& error);

// The same from JSON text; `origin` prefixes error messages (e.g. the path).
bool parse_scene(const std::string& json_text, const std::string& origin, Scene& scene, std::string& error);

// ===========================================================================================
// Evaluation at a frame: flat arrays ready to upload (shaders/scene_layout.h).
// ===========================================================================================

// What does not change over time: upload once.
struct SceneStaticData
{
    uint32_t vertex_count = 0;                 // size of SceneFrameData::vertices
    std::vector<uint32_t> indices;             // 3 per triangle, in the order of `triangles`
    std::vector<SceneTriangle> triangles;      // vertex indices + material index
    std::vector<SceneMaterial> materials;
    std::vector<SceneVpl> vpls;                // grouped by light (SceneRectLight::vpls ranges)
    std::vector<SceneAliasEntry> alias_table;  // one entry per VPL, sampling by power
    double total_power = 0.0;                  // sum over VPLs of luminance(L) * area share * pi (W)
};

// What a frame sees. At frame 0 the "previous" values equal the current ones (no motion).
struct SceneFrameData
{
    uint32_t frame = 0;
    double time = 0.0;       // seconds
    double prev_time = 0.0;  // time of frame - 1 (frame 0: 0)
    CameraPose camera;
    CameraPose prev_camera;
    std::vector<SceneVertex> vertices;            // current and previous positions
    std::vector<SceneBvhNode> bvh_nodes;          // current frame, node 0 = root
    std::vector<SceneBvhTriangle> bvh_triangles;  // current frame, BVH leaf order
    std::vector<SceneRectLight> lights;           // current and previous pose
};

// Time (seconds) of a frame.
double scene_time(const Scene& scene, uint32_t frame);

// True when the camera, a light or an object has more than one distinct keyframe.
bool scene_is_animated(const Scene& scene);

// The camera at a time (keyframes interpolated).
CameraPose camera_at(const Scene& scene, double time);

// build_static_data uses scene.vpl_count clamped to [number of lights, kMaxVplCount] (a caller may
// override the file's count, e.g. from the command line).
SceneStaticData build_static_data(const Scene& scene);
SceneFrameData build_frame_data(const Scene& scene, uint32_t frame);

// ===========================================================================================
// Export (--export DIR): the scene exactly as the sample sees it at a frame.
// Writes DIR/scene.ply (binary little-endian PLY: vertices x y z nx ny nz u v, faces with a
// material_index property) and DIR/scene.json (materials, lights with their corners and VPL
// count, camera, frame and time). Creates DIR if needed. Returns false with a message on failure.
// ===========================================================================================
bool export_scene(const Scene& scene, uint32_t frame, const std::string& dir, std::string& error);

}  // namespace vgb

#endif  // VGB_SCENE_HPP
