// scene_json.cpp - reading and validating scene files (docs/scenes.md has the schema).
//
// Every field is checked for type and range, unknown fields are rejected (a typo must not pass
// silently), and the first problem found is reported as "<origin>: <json path>: <what>", e.g.
// "scenes/x.json: objects[2].radius: must be > 0 (got -1)".
#include "geometry.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>

namespace vgb {
namespace {

using nlohmann::json;

// Thrown inside the parser only; parse_scene turns it into the error message.
struct FieldError
{
    std::string path;
    std::string what;
};

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw FieldError{path, what}; }

std::string number_text(double v)
{
    std::ostringstream s;
    s << v;
    return s.str();
}

std::string type_name(const json& j)
{
    return j.type_name();
}

void check_keys(const json& obj, const std::string& path, std::initializer_list<const char*> allowed)
{
    if (!obj.is_object()) fail(path, std::string("must be an object (got ") + type_name(obj) + ")");
    for (auto it = obj.begin(); it != obj.end(); ++it)
    {
        bool ok = false;
        for (const char* a : allowed)
            if (it.key() == a) ok = true;
        if (!ok)
        {
            std::string list;
            for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
            fail(path.empty() ? it.key() : path + "." + it.key(), "unknown field (allowed here: " + list + ")");
        }
    }
}

std::string join(const std::string& path, const char* key) { return path.empty() ? key : path + "." + key; }

// A finite number in [lo, hi] (lo_open / hi_open make the bound exclusive).
double read_number(const json& j, const std::string& path, double lo, double hi, bool lo_open = false, bool hi_open = false)
{
    if (!j.is_number()) fail(path, std::string("must be a number (got ") + type_name(j) + ")");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(path, "must be finite");
    const bool below = lo_open ? !(v > lo) : !(v >= lo);
    const bool above = hi_open ? !(v < hi) : !(v <= hi);
    if (below) fail(path, std::string("must be ") + (lo_open ? "> " : ">= ") + number_text(lo) + " (got " + number_text(v) + ")");
    if (above) fail(path, std::string("must be ") + (hi_open ? "< " : "<= ") + number_text(hi) + " (got " + number_text(v) + ")");
    return v;
}

uint32_t read_uint(const json& j, const std::string& path, uint32_t lo, uint32_t hi)
{
    if (!j.is_number_integer() && !(j.is_number_float() && std::isfinite(j.get<double>()) &&
                                    std::floor(j.get<double>()) == j.get<double>()))
        fail(path, std::string("must be an integer (got ") + type_name(j) + ")");
    const double v = j.get<double>();
    if (v < double(lo) || v > double(hi))
        fail(path, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + number_text(v) + ")");
    return uint32_t(v);
}

std::string read_string(const json& j, const std::string& path, size_t max_len = 256)
{
    if (!j.is_string()) fail(path, std::string("must be a string (got ") + type_name(j) + ")");
    std::string s = j.get<std::string>();
    if (s.size() > max_len) fail(path, "is longer than " + std::to_string(max_len) + " characters");
    return s;
}

template <int N>
glm::vec<N, float, glm::defaultp> read_vec(const json& j, const std::string& path, double lo, double hi, bool lo_open = false)
{
    if (!j.is_array() || j.size() != size_t(N))
        fail(path, "must be an array of " + std::to_string(N) + " numbers");
    glm::vec<N, float, glm::defaultp> v;
    for (int i = 0; i < N; ++i)
        v[i] = float(read_number(j[size_t(i)], path + "[" + std::to_string(i) + "]", lo, hi, lo_open));
    return v;
}

// Limits (docs/scenes.md): positions within 1e5 m keep fp32 spacing under 1 cm; sizes and
// radiance bounded so that no product overflows fp32 in the shaders.
constexpr double kMaxCoord = 1e5;      // m
constexpr double kMaxSize = 1e4;       // m
constexpr double kMinSize = 1e-4;      // m
constexpr double kMaxAngle = 1e5;      // degrees
constexpr double kMaxRadiance = 1e6;   // W m^-2 sr^-1
constexpr double kMaxTime = 1e6;       // s
constexpr double kMaxPatternScale = 1e4;  // cells or bumps per metre
constexpr size_t kMaxObjects = 4096;
constexpr size_t kMaxLights = 256;
constexpr size_t kMaxMaterials = 1024;
constexpr size_t kMaxKeys = 4096;

void read_transform_fields(const json& j, const std::string& path, Transform& t)
{
    if (j.contains("position")) t.position = read_vec<3>(j["position"], join(path, "position"), -kMaxCoord, kMaxCoord);
    if (j.contains("rotation_deg")) t.rotation_deg = read_vec<3>(j["rotation_deg"], join(path, "rotation_deg"), -kMaxAngle, kMaxAngle);
    if (j.contains("scale")) t.scale = read_vec<3>(j["scale"], join(path, "scale"), 1e-3, 1e3);
}

// "keyframes": [{time, position?, rotation_deg?, scale?}, ...]; missing fields take the base
// transform's values. No keyframes: one key at time 0 with the base transform.
std::vector<TransformKey> read_keys(const json& obj, const std::string& path, const Transform& base, bool allow_scale)
{
    std::vector<TransformKey> keys;
    if (!obj.contains("keyframes"))
    {
        keys.push_back(TransformKey{0.0f, base});
        return keys;
    }
    const json& arr = obj["keyframes"];
    const std::string kpath = join(path, "keyframes");
    if (!arr.is_array() || arr.empty()) fail(kpath, "must be a non-empty array");
    if (arr.size() > kMaxKeys) fail(kpath, "has more than " + std::to_string(kMaxKeys) + " entries");
    for (size_t i = 0; i < arr.size(); ++i)
    {
        const std::string p = kpath + "[" + std::to_string(i) + "]";
        if (allow_scale) check_keys(arr[i], p, {"time", "position", "rotation_deg", "scale"});
        else check_keys(arr[i], p, {"time", "position", "rotation_deg"});
        if (!arr[i].contains("time")) fail(join(p, "time"), "is required");
        TransformKey k;
        k.time = float(read_number(arr[i]["time"], join(p, "time"), 0.0, kMaxTime));
        k.transform = base;
        read_transform_fields(arr[i], p, k.transform);
        if (!keys.empty() && !(k.time > keys.back().time))
            fail(join(p, "time"), "must be greater than the previous keyframe's time (" + number_text(keys.back().time) + ")");
        keys.push_back(k);
    }
    return keys;
}

void read_camera(const json& j, Scene& scene)
{
    check_keys(j, "camera", {"position", "target", "up", "fov_x_deg", "keyframes"});
    CameraPose base;
    if (!j.contains("position")) fail("camera.position", "is required");
    if (!j.contains("target")) fail("camera.target", "is required");
    auto read_pose_fields = [](const json& o, const std::string& path, CameraPose& c) {
        if (o.contains("position")) c.position = read_vec<3>(o["position"], join(path, "position"), -kMaxCoord, kMaxCoord);
        if (o.contains("target")) c.target = read_vec<3>(o["target"], join(path, "target"), -kMaxCoord, kMaxCoord);
        if (o.contains("up")) c.up = read_vec<3>(o["up"], join(path, "up"), -1e3, 1e3);
        if (o.contains("fov_x_deg")) c.fov_x_deg = float(read_number(o["fov_x_deg"], join(path, "fov_x_deg"), 1.0, 170.0));
    };
    auto check_pose = [](const CameraPose& c, const std::string& path) {
        const glm::vec3 f = c.target - c.position;
        if (!(glm::length(f) > 1e-4f)) fail(path, "target must differ from position (by > 1e-4 m)");
        if (!(glm::length(c.up) > 1e-6f)) fail(join(path, "up"), "must not be the zero vector");
        const float s = glm::length(glm::cross(glm::normalize(f), glm::normalize(c.up)));
        if (!(s > 1e-3f)) fail(join(path, "up"), "must not be parallel to target - position");
    };
    read_pose_fields(j, "camera", base);
    check_pose(base, "camera");
    if (!j.contains("keyframes"))
    {
        scene.camera.push_back(CameraKey{0.0f, base});
        return;
    }
    const json& arr = j["keyframes"];
    if (!arr.is_array() || arr.empty()) fail("camera.keyframes", "must be a non-empty array");
    if (arr.size() > kMaxKeys) fail("camera.keyframes", "has more than " + std::to_string(kMaxKeys) + " entries");
    for (size_t i = 0; i < arr.size(); ++i)
    {
        const std::string p = "camera.keyframes[" + std::to_string(i) + "]";
        check_keys(arr[i], p, {"time", "position", "target", "up", "fov_x_deg"});
        if (!arr[i].contains("time")) fail(join(p, "time"), "is required");
        CameraKey k;
        k.time = float(read_number(arr[i]["time"], join(p, "time"), 0.0, kMaxTime));
        k.pose = base;
        read_pose_fields(arr[i], p, k.pose);
        check_pose(k.pose, p);
        if (!scene.camera.empty() && !(k.time > scene.camera.back().time))
            fail(join(p, "time"), "must be greater than the previous keyframe's time (" + number_text(scene.camera.back().time) + ")");
        scene.camera.push_back(k);
    }
    // Interpolated poses between two valid keys can still be degenerate (target crossing the
    // position); the camera at those times falls back in camera_at's consumers. Check a few.
    for (size_t i = 0; i + 1 < scene.camera.size(); ++i)
        for (int s = 1; s < 8; ++s)
        {
            const double t = scene.camera[i].time + (scene.camera[i + 1].time - scene.camera[i].time) * s / 8.0;
            check_pose(camera_at(scene, t), "camera.keyframes[" + std::to_string(i + 1) + "]");
        }
}

MaterialDesc read_material(const json& j, const std::string& path)
{
    check_keys(j, path, {"name", "albedo", "roughness", "metallic", "f0", "checker", "normal_perturbation"});
    MaterialDesc m;
    if (!j.contains("name")) fail(join(path, "name"), "is required");
    m.name = read_string(j["name"], join(path, "name"));
    if (m.name.empty()) fail(join(path, "name"), "must not be empty");
    if (j.contains("albedo")) m.albedo = read_vec<3>(j["albedo"], join(path, "albedo"), 0.0, 1.0);
    if (j.contains("roughness")) m.roughness = float(read_number(j["roughness"], join(path, "roughness"), 0.0, 1.0));
    if (j.contains("metallic")) m.metallic = float(read_number(j["metallic"], join(path, "metallic"), 0.0, 1.0));
    if (j.contains("f0")) m.f0 = float(read_number(j["f0"], join(path, "f0"), 0.0, 1.0));
    if (j.contains("checker"))
    {
        const std::string p = join(path, "checker");
        const json& c = j["checker"];
        check_keys(c, p, {"scale", "albedo", "roughness"});
        if (!c.contains("scale")) fail(join(p, "scale"), "is required");
        m.checker_scale = float(read_number(c["scale"], join(p, "scale"), 0.0, kMaxPatternScale, true));
        m.checker_albedo = m.albedo;
        m.checker_roughness = m.roughness;
        if (c.contains("albedo")) m.checker_albedo = read_vec<3>(c["albedo"], join(p, "albedo"), 0.0, 1.0);
        if (c.contains("roughness")) m.checker_roughness = float(read_number(c["roughness"], join(p, "roughness"), 0.0, 1.0));
    }
    if (j.contains("normal_perturbation"))
    {
        const std::string p = join(path, "normal_perturbation");
        const json& c = j["normal_perturbation"];
        check_keys(c, p, {"amplitude", "frequency"});
        if (!c.contains("amplitude")) fail(join(p, "amplitude"), "is required");
        if (!c.contains("frequency")) fail(join(p, "frequency"), "is required");
        m.normal_amplitude = float(read_number(c["amplitude"], join(p, "amplitude"), 0.0, 1.0));
        m.normal_frequency = float(read_number(c["frequency"], join(p, "frequency"), 0.0, kMaxPatternScale, true));
    }
    return m;
}

ObjectDesc read_object(const json& j, const std::string& path, const std::vector<MaterialDesc>& materials)
{
    check_keys(j, path, {"name", "shape", "material", "size", "radius", "segments", "position", "rotation_deg", "scale", "keyframes"});
    ObjectDesc o;
    if (j.contains("name")) o.name = read_string(j["name"], join(path, "name"));
    if (!j.contains("shape")) fail(join(path, "shape"), "is required (plane, rectangle, box or sphere)");
    const std::string shape = read_string(j["shape"], join(path, "shape"));
    if (shape == "plane") o.shape = ShapeType::plane;
    else if (shape == "rectangle") o.shape = ShapeType::rectangle;
    else if (shape == "box") o.shape = ShapeType::box;
    else if (shape == "sphere") o.shape = ShapeType::sphere;
    else fail(join(path, "shape"), "must be plane, rectangle, box or sphere (got \"" + shape + "\")");
    if (!j.contains("material")) fail(join(path, "material"), "is required (a material's name)");
    const std::string mat = read_string(j["material"], join(path, "material"));
    bool found = false;
    for (size_t i = 0; i < materials.size(); ++i)
        if (materials[i].name == mat) { o.material = uint32_t(i); found = true; }
    if (!found) fail(join(path, "material"), "names no material (\"" + mat + "\")");

    const bool sphere = o.shape == ShapeType::sphere;
    if (sphere)
    {
        if (j.contains("size")) fail(join(path, "size"), "does not apply to a sphere (use radius)");
        if (!j.contains("radius")) fail(join(path, "radius"), "is required for a sphere");
        o.radius = float(read_number(j["radius"], join(path, "radius"), 0.0, kMaxSize, true));
        if (o.radius < kMinSize) fail(join(path, "radius"), "must be >= " + number_text(kMinSize) + " (got " + number_text(o.radius) + ")");
        if (j.contains("segments")) o.segments = read_uint(j["segments"], join(path, "segments"), 4, kMaxSphereSegments);
    }
    else
    {
        if (j.contains("radius")) fail(join(path, "radius"), "applies to spheres only");
        if (j.contains("segments")) fail(join(path, "segments"), "applies to spheres only");
        if (o.shape == ShapeType::box)
        {
            if (!j.contains("size")) fail(join(path, "size"), "is required for a box ([x, y, z] in m)");
            o.size = read_vec<3>(j["size"], join(path, "size"), kMinSize, kMaxSize);
        }
        else
        {
            // Rectangles and planes: [x, z] extents. A plane defaults to 100 m x 100 m.
            glm::vec2 s(100.0f);
            if (j.contains("size")) s = read_vec<2>(j["size"], join(path, "size"), kMinSize, kMaxSize);
            else if (o.shape == ShapeType::rectangle) fail(join(path, "size"), "is required for a rectangle ([x, z] in m)");
            o.size = glm::vec3(s.x, 0.0f, s.y);
        }
    }
    Transform base;
    read_transform_fields(j, path, base);
    o.keys = read_keys(j, path, base, true);
    return o;
}

RectLightDesc read_light(const json& j, const std::string& path)
{
    check_keys(j, path, {"name", "type", "size", "radiance", "position", "rotation_deg", "keyframes"});
    RectLightDesc l;
    if (j.contains("name")) l.name = read_string(j["name"], join(path, "name"));
    if (j.contains("type"))
    {
        const std::string t = read_string(j["type"], join(path, "type"));
        if (t != "rect") fail(join(path, "type"), "must be \"rect\" (the only light type; got \"" + t + "\")");
    }
    if (!j.contains("size")) fail(join(path, "size"), "is required ([x, z] in m)");
    l.size = read_vec<2>(j["size"], join(path, "size"), kMinSize, kMaxSize);
    if (!j.contains("radiance")) fail(join(path, "radiance"), "is required ([r, g, b] in W m^-2 sr^-1)");
    l.radiance = read_vec<3>(j["radiance"], join(path, "radiance"), 0.0, kMaxRadiance);
    if (!(pdfsim::pdfsim_luminance(l.radiance) > 0.0f)) fail(join(path, "radiance"), "must have a positive luminance (a light that emits nothing)");
    Transform base;
    read_transform_fields(j, path, base);
    l.keys = read_keys(j, path, base, false);
    return l;
}

void read_scene(const json& root, Scene& scene)
{
    check_keys(root, "", {"name", "description", "frame_rate", "vpl_count", "camera", "materials", "objects", "lights"});
    if (!root.contains("name")) fail("name", "is required");
    scene.name = read_string(root["name"], "name");
    if (root.contains("description")) scene.description = read_string(root["description"], "description", 4096);
    if (root.contains("frame_rate")) scene.frame_rate = float(read_number(root["frame_rate"], "frame_rate", 0.0, 1000.0, true));
    if (root.contains("vpl_count")) scene.vpl_count = read_uint(root["vpl_count"], "vpl_count", 1, kMaxVplCount);
    if (!root.contains("camera")) fail("camera", "is required");
    read_camera(root["camera"], scene);

    if (!root.contains("materials")) fail("materials", "is required");
    const json& mats = root["materials"];
    if (!mats.is_array() || mats.empty()) fail("materials", "must be a non-empty array");
    if (mats.size() > kMaxMaterials) fail("materials", "has more than " + std::to_string(kMaxMaterials) + " entries");
    std::set<std::string> names;
    for (size_t i = 0; i < mats.size(); ++i)
    {
        const std::string p = "materials[" + std::to_string(i) + "]";
        MaterialDesc m = read_material(mats[i], p);
        if (!names.insert(m.name).second) fail(join(p, "name"), "repeats an earlier material's name (\"" + m.name + "\")");
        scene.materials.push_back(m);
    }

    if (!root.contains("objects")) fail("objects", "is required");
    const json& objs = root["objects"];
    if (!objs.is_array() || objs.empty()) fail("objects", "must be a non-empty array");
    if (objs.size() > kMaxObjects) fail("objects", "has more than " + std::to_string(kMaxObjects) + " entries");
    uint64_t triangles = 0;
    for (size_t i = 0; i < objs.size(); ++i)
    {
        const std::string p = "objects[" + std::to_string(i) + "]";
        scene.objects.push_back(read_object(objs[i], p, scene.materials));
        triangles += tessellated_triangle_count(scene.objects.back());
        if (triangles > kMaxTriangles)
            fail(p, "makes the scene more than " + std::to_string(kMaxTriangles) + " triangles");
    }

    if (!root.contains("lights")) fail("lights", "is required");
    const json& lights = root["lights"];
    if (!lights.is_array() || lights.empty()) fail("lights", "must be a non-empty array");
    if (lights.size() > kMaxLights) fail("lights", "has more than " + std::to_string(kMaxLights) + " entries");
    for (size_t i = 0; i < lights.size(); ++i)
        scene.lights.push_back(read_light(lights[i], "lights[" + std::to_string(i) + "]"));
    if (scene.vpl_count < scene.lights.size())
        fail("vpl_count", "must be at least the number of lights (" + std::to_string(scene.lights.size()) + ")");
}

}  // namespace

bool parse_scene(const std::string& json_text, const std::string& origin, Scene& scene, std::string& error)
{
    scene = Scene{};
    scene.source_path = origin;
    const std::string prefix = origin.empty() ? "" : origin + ": ";
    // Scene files nest 4 levels; refusing deep nesting up front keeps the parser's and the
    // destructor's recursion shallow whatever the input.
    int depth = 0;
    bool in_string = false;
    for (size_t i = 0; i < json_text.size(); ++i)
    {
        const char c = json_text[i];
        if (in_string) { if (c == '\\') ++i; else if (c == '"') in_string = false; continue; }
        if (c == '"') in_string = true;
        else if (c == '[' || c == '{') { if (++depth > 32) { error = prefix + "nested deeper than 32 levels: not a scene file"; return false; } }
        else if (c == ']' || c == '}') --depth;
    }
    json root;
    try
    {
        root = json::parse(json_text);
    }
    catch (const json::exception& e)
    {
        // nlohmann's message names the byte position ("parse error at line 3, column 7: ...").
        error = prefix + "not valid JSON: " + e.what();
        return false;
    }
    try
    {
        read_scene(root, scene);
    }
    catch (const FieldError& e)
    {
        error = prefix + (e.path.empty() ? "(top level)" : e.path) + ": " + e.what;
        scene = Scene{};
        return false;
    }
    catch (const json::exception& e)
    {
        error = prefix + "unexpected JSON value: " + e.what();
        scene = Scene{};
        return false;
    }
    return true;
}

bool load_scene(const std::string& path, Scene& scene, std::string& error)
{
    std::ifstream in(path, std::ios::binary);
    if (!in)
    {
        error = path + ": cannot open the scene file";
        return false;
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad())
    {
        error = path + ": cannot read the scene file";
        return false;
    }
    constexpr size_t kMaxFileBytes = size_t(64) << 20;
    if (text.str().size() > kMaxFileBytes)
    {
        error = path + ": larger than 64 MiB, not a scene file";
        return false;
    }
    return parse_scene(text.str(), path, scene, error);
}

}  // namespace vgb
