// Scene files: the built-in scenes load and are what docs/scenes.md says; malformed and
// out-of-range files are rejected with a message naming the field; tessellated shapes are closed,
// outward-facing, of the right size, with uv and tangents that agree.
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>

using namespace vgb;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A small valid scene to mutate by hand.
const char* kMinimal = R"({
  "name": "minimal",
  "camera": { "position": [0, 1, 3], "target": [0, 0, 0] },
  "materials": [ { "name": "m", "albedo": [0.5, 0.5, 0.5] } ],
  "objects": [ { "shape": "sphere", "material": "m", "radius": 0.5 } ],
  "lights": [ { "size": [1, 1], "radiance": [1, 1, 1], "position": [0, 2, 0] } ]
})";

std::string replace(std::string s, const std::string& from, const std::string& to)
{
    const size_t at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("The built-in scenes load and have what docs/scenes.md says", "[loader]")
{
    const std::vector<std::string> names = builtin_scene_names();
    REQUIRE(names.size() == 5);
    CHECK(names[0] == "contact");  // the default first
    std::map<std::string, Scene> scenes;
    for (const std::string& n : names)
    {
        Scene s;
        std::string error;
        INFO(n << ": " << error);
        REQUIRE(load_scene(resolve_scene_path(n), s, error));
        CHECK(error.empty());
        CHECK(s.name == n);
        CHECK(s.vpl_count == 1000000u);  // the talk's 1M
        scenes[n] = s;
    }
    CHECK_FALSE(scene_is_animated(scenes["contact"]));
    CHECK_FALSE(scene_is_animated(scenes["materials"]));
    CHECK_FALSE(scene_is_animated(scenes["detail"]));
    CHECK(scene_is_animated(scenes["glossy"]));
    CHECK(scene_is_animated(scenes["animated"]));
    // glossy: the camera moves, nothing else.
    CHECK(scenes["glossy"].camera.size() >= 2);
    // animated: a light and an object move.
    bool light_moves = false, object_moves = false;
    for (const RectLightDesc& l : scenes["animated"].lights) light_moves |= l.keys.size() >= 2;
    for (const ObjectDesc& o : scenes["animated"].objects) object_moves |= o.keys.size() >= 2;
    CHECK(light_moves);
    CHECK(object_moves);
    // materials: checker and normal perturbation are used.
    bool checker = false, bumps = false;
    for (const MaterialDesc& m : scenes["materials"].materials)
    {
        checker |= m.checker_scale > 0.0f;
        bumps |= m.normal_amplitude > 0.0f;
    }
    CHECK(checker);
    CHECK(bumps);
    // contact: thin legs (a box thinner than 3 cm) standing on the floor (bottom at y = 0).
    int legs = 0;
    for (const ObjectDesc& o : scenes["contact"].objects)
        if (o.shape == ShapeType::box && std::min(o.size.x, o.size.z) <= 0.03f &&
            std::abs(o.keys[0].transform.position.y - 0.5f * o.size.y) < 1e-6f)
            ++legs;
    CHECK(legs >= 4);
    // detail: at least 30 small things (a box or sphere under 8 cm in its smallest extent).
    int small = 0;
    for (const ObjectDesc& o : scenes["detail"].objects)
        if ((o.shape == ShapeType::box && std::min({o.size.x, o.size.y, o.size.z}) < 0.08f) ||
            (o.shape == ShapeType::sphere && 2.0f * o.radius < 0.08f))
            ++small;
    CHECK(small >= 30);
    // A path that is not a built-in name is returned unchanged.
    CHECK(resolve_scene_path("some/file.json") == "some/file.json");
}

TEST_CASE("Malformed and out-of-range scene files are rejected with the field named", "[loader]")
{
    Scene s;
    std::string error;
    REQUIRE(parse_scene(kMinimal, "min.json", s, error));
    struct Bad { std::string text; std::string expect; };
    const std::vector<Bad> cases = {
        {"{", "min.json: not valid JSON"},
        {"[1, 2]", "min.json: (top level): must be an object"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": -1"), "objects[0].radius: must be > 0 (got -1)"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": \"big\""), "objects[0].radius: must be a number"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"radiuss\": 1"), "objects[0].radiuss: unknown field"},
        {replace(kMinimal, "\"shape\": \"sphere\"", "\"shape\": \"torus\""), "objects[0].shape: must be plane, rectangle, box or sphere"},
        {replace(kMinimal, "\"material\": \"m\"", "\"material\": \"x\""), "objects[0].material: names no material"},
        {replace(kMinimal, "\"albedo\": [0.5, 0.5, 0.5]", "\"albedo\": [0.5, 1.5, 0.5]"), "materials[0].albedo[1]: must be <= 1 (got 1.5)"},
        {replace(kMinimal, "\"albedo\": [0.5, 0.5, 0.5]", "\"albedo\": [0.5, 0.5]"), "materials[0].albedo: must be an array of 3 numbers"},
        {replace(kMinimal, "\"radiance\": [1, 1, 1]", "\"radiance\": [0, 0, 0]"), "lights[0].radiance: must have a positive luminance"},
        {replace(kMinimal, "\"size\": [1, 1]", "\"size\": [1, 0]"), "lights[0].size[1]: must be >= 0.0001 (got 0)"},
        {replace(kMinimal, "\"target\": [0, 0, 0]", "\"target\": [0, 1, 3]"), "camera: target must differ from position"},
        {replace(kMinimal, "\"target\": [0, 0, 0]", "\"target\": [0, 0, 0], \"up\": [0, -1, -3]"), "camera.up: must not be parallel"},
        {replace(kMinimal, "\"target\": [0, 0, 0]", "\"target\": [0, 0, 0], \"fov_x_deg\": 180"), "camera.fov_x_deg: must be <= 170"},
        {replace(kMinimal, "\"name\": \"minimal\",", ""), "name: is required"},
        {replace(kMinimal, "\"name\": \"minimal\",", "\"name\": \"minimal\", \"vpl_count\": 0,"), "vpl_count: must be in [1, 4194304] (got 0)"},
        {replace(kMinimal, "\"name\": \"minimal\",", "\"name\": \"minimal\", \"vpl_count\": 2.5,"), "vpl_count: must be an integer"},
        {replace(kMinimal, "\"name\": \"minimal\",", "\"name\": \"minimal\", \"vpl_count\": 1e300,"), "vpl_count: must be in [1, 4194304]"},
        {replace(kMinimal, "\"name\": \"minimal\",", "\"name\": \"minimal\", \"frame_rate\": 0,"), "frame_rate: must be > 0 (got 0)"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"segments\": 100000"), "objects[0].segments: must be in [4, 512]"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"size\": [1, 1, 1]"), "objects[0].size: does not apply to a sphere"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"position\": [0, 1e9, 0]"), "objects[0].position[1]: must be <= 100000"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"scale\": [1, 0, 1]"), "objects[0].scale[1]: must be >= 0.001"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"keyframes\": [{\"time\": 1}, {\"time\": 1}]"),
         "objects[0].keyframes[1].time: must be greater than the previous keyframe's time"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"keyframes\": [{\"position\": [0, 0, 0]}]"), "objects[0].keyframes[0].time: is required"},
        {replace(kMinimal, "\"radius\": 0.5", "\"radius\": 0.5, \"keyframes\": []"), "objects[0].keyframes: must be a non-empty array"},
        {replace(kMinimal, "\"position\": [0, 2, 0]", "\"position\": [0, 2, 0], \"keyframes\": [{\"time\": 0, \"scale\": [2, 2, 2]}]"),
         "lights[0].keyframes[0].scale: unknown field"},
        {replace(kMinimal, "\"materials\": [ { \"name\": \"m\", \"albedo\": [0.5, 0.5, 0.5] } ]",
                 "\"materials\": [ { \"name\": \"m\" }, { \"name\": \"m\" } ]"), "materials[1].name: repeats an earlier material's name"},
        {replace(kMinimal, "{ \"name\": \"m\", \"albedo\": [0.5, 0.5, 0.5] }",
                 "{ \"name\": \"m\", \"checker\": { \"scale\": -2 } }"), "materials[0].checker.scale: must be > 0"},
        {replace(kMinimal, "{ \"name\": \"m\", \"albedo\": [0.5, 0.5, 0.5] }",
                 "{ \"name\": \"m\", \"normal_perturbation\": { \"amplitude\": 2, \"frequency\": 1 } }"),
         "materials[0].normal_perturbation.amplitude: must be <= 1"},
        {replace(kMinimal, "\"lights\": [ { \"size\": [1, 1], \"radiance\": [1, 1, 1], \"position\": [0, 2, 0] } ]", "\"lights\": []"),
         "lights: must be a non-empty array"},
        {replace(kMinimal, "{ \"position\": [0, 1, 3], \"target\": [0, 0, 0] }", "3"), "camera: must be an object"},
        {"{\"a\":" + std::string(100, '[') + std::string(100, ']') + "}", "nested deeper than 32 levels"},
        {replace(kMinimal, "\"objects\": [ {", "\"objects\": [ " + std::string(8, ' ') + "{"), ""},  // still valid
    };
    for (const Bad& b : cases)
    {
        Scene out;
        std::string msg;
        const bool ok = parse_scene(b.text, "min.json", out, msg);
        INFO("expected: " << b.expect << "\ngot: " << msg);
        if (b.expect.empty())
        {
            CHECK(ok);
            continue;
        }
        CHECK_FALSE(ok);
        CHECK(msg.rfind("min.json: ", 0) == 0);
        CHECK(msg.find(b.expect) != std::string::npos);
    }
    // A too-large scene: triangle limit.
    std::string big = replace(kMinimal, "\"objects\": [ ", "\"objects\": [ ");
    std::string objs;
    for (int i = 0; i < 10; ++i) objs += "{ \"shape\": \"sphere\", \"material\": \"m\", \"radius\": 0.5, \"segments\": 512 },";
    big = replace(big, "\"objects\": [ ", "\"objects\": [ " + objs);
    Scene out;
    std::string msg;
    CHECK_FALSE(parse_scene(big, "big.json", out, msg));
    CHECK(msg.find("makes the scene more than 1048576 triangles") != std::string::npos);
    // Files: missing, a directory.
    CHECK_FALSE(load_scene("/nonexistent/scene.json", out, msg));
    CHECK(msg == "/nonexistent/scene.json: cannot open the scene file");
    CHECK_FALSE(load_scene("/", out, msg));
    CHECK(!msg.empty());
}

TEST_CASE("Tessellation: closed, outward-facing, the right area and volume, consistent uv and tangents", "[loader][tessellation]")
{
    struct Shape { ObjectDesc o; double area, volume; bool closed; };
    std::vector<Shape> shapes;
    auto make = [](ShapeType t, glm::vec3 size, float r, uint32_t seg) {
        ObjectDesc o;
        o.shape = t;
        o.size = size;
        o.radius = r;
        o.segments = seg;
        o.keys.push_back(TransformKey{});
        return o;
    };
    shapes.push_back({make(ShapeType::box, glm::vec3(0.3f, 1.2f, 0.05f), 0, 0), 2 * (0.3 * 1.2 + 1.2 * 0.05 + 0.05 * 0.3), 0.3 * 1.2 * 0.05, true});
    shapes.push_back({make(ShapeType::rectangle, glm::vec3(2.0f, 0.0f, 0.5f), 0, 0), 1.0, 0.0, false});
    shapes.push_back({make(ShapeType::plane, glm::vec3(100.0f, 0.0f, 100.0f), 0, 0), 1e4, 0.0, false});
    for (uint32_t seg : {4u, 16u, 64u})
    {
        // A UV sphere inscribed polyhedron: area and volume below the sphere's, converging as
        // segments^-2; bounds from the exact polyhedron are computed below, here the sphere's.
        shapes.push_back({make(ShapeType::sphere, glm::vec3(0.0f), 0.7f, seg), 4 * kPi * 0.49, 4.0 / 3.0 * kPi * 0.343, true});
    }
    for (const Shape& sh : shapes)
    {
        const LocalMesh m = tessellate(sh.o);
        REQUIRE(uint64_t(m.triangles.size()) == tessellated_triangle_count(sh.o));
        double area = 0.0, volume = 0.0;
        std::map<std::pair<uint32_t, uint32_t>, int> edges;  // by position-quantized vertex ids
        auto key = [&](uint32_t i) {
            // Vertices are duplicated along seams and face borders: identify them by position.
            for (uint32_t j = 0; j < m.positions.size(); ++j)
                if (glm::length(m.positions[j] - m.positions[i]) < 1e-6f) return j;
            return i;
        };
        for (const glm::uvec3& t : m.triangles)
        {
            const glm::dvec3 a(m.positions[t.x]), b(m.positions[t.y]), c(m.positions[t.z]);
            const glm::dvec3 cr = glm::cross(b - a, c - a);
            REQUIRE(glm::length(cr) > 0.0);  // no degenerate triangle
            area += 0.5 * glm::length(cr);
            volume += glm::dot(a, glm::cross(b, c)) / 6.0;  // divergence theorem: outward => positive
            // The winding agrees with the shading normals (front = outside).
            const glm::dvec3 sn = glm::dvec3(m.normals[t.x]) + glm::dvec3(m.normals[t.y]) + glm::dvec3(m.normals[t.z]);
            REQUIRE(glm::dot(cr, sn) > 0.0);
            // uv gradient: the tangent points along +u and sign * cross(n, t) along +v.
            const glm::dvec2 ua(m.uvs[t.x]), ub(m.uvs[t.y]), uc(m.uvs[t.z]);
            const glm::dvec3 e1 = b - a, e2 = c - a;
            const glm::dvec2 d1 = ub - ua, d2 = uc - ua;
            const double det = d1.x * d2.y - d1.y * d2.x;
            if (std::abs(det) > 1e-12)
            {
                const glm::dvec3 dpdu = (e1 * d2.y - e2 * d1.y) / det;
                const glm::dvec3 dpdv = (e2 * d1.x - e1 * d2.x) / det;
                const glm::dvec3 tan(m.tangents[t.x]);
                const glm::dvec3 n(m.normals[t.x]);
                REQUIRE(glm::dot(glm::normalize(dpdu), tan) > 0.7);
                REQUIRE(glm::dot(glm::normalize(dpdv), glm::cross(n, tan) * double(m.tangents[t.x].w)) > 0.7);
                // uv in metres along the surface: |dp/du| = 1 for flat faces (and at the equator).
                if (sh.o.shape != ShapeType::sphere) REQUIRE(glm::length(dpdu) == Approx(1.0).epsilon(1e-5));
            }
            if (sh.closed)
                for (int e = 0; e < 3; ++e)
                {
                    const uint32_t i0 = key(t[e]), i1 = key(t[(e + 1) % 3]);
                    ++edges[{i0, i1}];
                }
        }
        INFO("shape " << int(sh.o.shape) << " segments " << sh.o.segments);
        if (sh.o.shape == ShapeType::sphere)
        {
            // Inscribed polyhedron: below the sphere, and within the chord error (1 - cos(pi/seg))^1 bound.
            const double e = 1.0 - std::cos(kPi / sh.o.segments * 2.0);
            CHECK(area < sh.area);
            CHECK(area > sh.area * (1.0 - 2.0 * e));
            CHECK(volume < sh.volume);
            CHECK(volume > sh.volume * (1.0 - 3.0 * e));
        }
        else
        {
            CHECK(area == Approx(sh.area).epsilon(1e-6));
            CHECK(volume == Approx(sh.volume).margin(1e-9));
        }
        if (sh.closed)
        {
            // Closed and consistently oriented: every directed edge once, its reverse once.
            for (const auto& kv : edges)
            {
                REQUIRE(kv.second == 1);
                REQUIRE(edges.count({kv.first.second, kv.first.first}) == 1);
            }
        }
    }
}

TEST_CASE("Placement: world = T R S with Euler angles applied x, then y, then z", "[loader][tessellation]")
{
    Transform t;
    t.position = glm::vec3(1.0f, 2.0f, 3.0f);
    t.rotation_deg = glm::vec3(90.0f, 0.0f, 0.0f);
    t.scale = glm::vec3(2.0f, 1.0f, 1.0f);
    // x rotation by 90 degrees: y -> z, z -> -y.
    glm::vec3 p = glm::vec3(transform_matrix(t) * glm::vec4(1.0f, 1.0f, 0.0f, 1.0f));
    CHECK(p.x == Approx(3.0f));
    CHECK(p.y == Approx(2.0f).margin(1e-6));
    CHECK(p.z == Approx(4.0f));
    // x then z: Rz(90) Rx(90) applied to +y: Rx gives +z, Rz leaves it.
    t = Transform{};
    t.rotation_deg = glm::vec3(90.0f, 0.0f, 90.0f);
    p = glm::vec3(transform_matrix(t) * glm::vec4(0.0f, 1.0f, 0.0f, 0.0f));
    CHECK(p.z == Approx(1.0f));
    // and +x: Rx leaves it, Rz(90) sends it to +y.
    p = glm::vec3(transform_matrix(t) * glm::vec4(1.0f, 0.0f, 0.0f, 0.0f));
    CHECK(p.y == Approx(1.0f));
    // A placed scene's normals stay unit and outward under non-uniform scale.
    Scene s;
    std::string error;
    REQUIRE(parse_scene(R"({"name": "t", "camera": {"position": [0, 1, 3], "target": [0, 0, 0]},
        "materials": [{"name": "m"}], "lights": [{"size": [1, 1], "radiance": [1, 1, 1], "position": [0, 3, 0]}],
        "objects": [{"shape": "sphere", "material": "m", "radius": 0.5, "scale": [3, 0.5, 1], "rotation_deg": [10, 20, 30], "position": [1, 1, 1]}]})",
                        "t", s, error));
    const SceneFrameData d = build_frame_data(s, 0);
    const SceneStaticData st = build_static_data(s);
    for (const SceneTriangle& tri : st.triangles)
    {
        const glm::vec3 a(d.vertices[tri.data.x].position), b(d.vertices[tri.data.y].position), c(d.vertices[tri.data.z].position);
        const glm::vec3 gn = glm::cross(b - a, c - a);
        const glm::vec3 n(d.vertices[tri.data.x].normal);
        REQUIRE(glm::length(n) == Approx(1.0f).epsilon(1e-5));
        REQUIRE(glm::dot(gn, n) > 0.0f);
        REQUIRE(std::abs(glm::dot(glm::vec3(d.vertices[tri.data.x].tangent), n)) < 1e-4f);
    }
}
