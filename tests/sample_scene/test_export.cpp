// --export DIR: the PLY and JSON read back (a PLY reader written from the format's specification,
// Turk 1994) give exactly the triangles, materials, lights and camera the sample renders.
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

using namespace vgb;

namespace {

struct Ply
{
    std::vector<std::string> vertex_props;
    size_t vertices = 0, faces = 0;
    std::vector<float> vdata;
    std::vector<glm::uvec4> fdata;  // i0 i1 i2 material
};

bool read_ply(const std::string& bytes, Ply& ply, std::string& why)
{
    const size_t end = bytes.find("end_header\n");
    if (bytes.rfind("ply\nformat binary_little_endian 1.0\n", 0) != 0 || end == std::string::npos)
    {
        why = "bad header";
        return false;
    }
    std::istringstream header(bytes.substr(0, end));
    std::string line, current;
    std::vector<std::string> face_props;
    while (std::getline(header, line))
    {
        std::istringstream ls(line);
        std::string w;
        ls >> w;
        if (w == "element")
        {
            size_t n;
            ls >> current >> n;
            (current == "vertex" ? ply.vertices : ply.faces) = n;
        }
        else if (w == "property")
        {
            std::string type, name;
            ls >> type;
            if (type == "list")
            {
                std::string ct, it;
                ls >> ct >> it >> name;
                if (ct != "uchar" || it != "uint") { why = "list types"; return false; }
                face_props.push_back("list:" + name);
            }
            else
            {
                ls >> name;
                if (type != (current == "vertex" ? "float" : "uint")) { why = "property type " + type; return false; }
                (current == "vertex" ? ply.vertex_props : face_props).push_back(name);
            }
        }
    }
    if (face_props != std::vector<std::string>{"list:vertex_indices", "material_index"}) { why = "face properties"; return false; }
    size_t at = end + std::strlen("end_header\n");
    const size_t need = ply.vertices * ply.vertex_props.size() * 4 + ply.faces * (1 + 16);
    if (bytes.size() != at + need) { why = "size"; return false; }
    auto u32 = [&](size_t o) {
        return uint32_t(uint8_t(bytes[o])) | uint32_t(uint8_t(bytes[o + 1])) << 8 | uint32_t(uint8_t(bytes[o + 2])) << 16 |
               uint32_t(uint8_t(bytes[o + 3])) << 24;
    };
    for (size_t i = 0; i < ply.vertices * ply.vertex_props.size(); ++i, at += 4)
    {
        const uint32_t u = u32(at);
        float f;
        std::memcpy(&f, &u, 4);
        ply.vdata.push_back(f);
    }
    for (size_t i = 0; i < ply.faces; ++i)
    {
        if (bytes[at] != 3) { why = "not a triangle"; return false; }
        ply.fdata.push_back(glm::uvec4(u32(at + 1), u32(at + 5), u32(at + 9), u32(at + 13)));
        at += 17;
    }
    return true;
}

}  // namespace

TEST_CASE("Export round trip: PLY and JSON give back the frame the sample renders", "[export]")
{
    namespace fs = std::filesystem;
    const fs::path dir = fs::temp_directory_path() / ("pdfsim_export_test_" + std::to_string(getpid()));
    fs::remove_all(dir);
    for (const char* name : {"animated", "materials"})
    {
        Scene scene;
        std::string error;
        REQUIRE(load_scene(resolve_scene_path(name), scene, error));
        scene.vpl_count = 5000;
        const uint32_t frame = 17;
        const fs::path out = dir / name / "nested";  // created as needed
        REQUIRE(export_scene(scene, frame, out.string(), error));
        const SceneStaticData st = build_static_data(scene);
        const SceneFrameData d = build_frame_data(scene, frame);

        Ply ply;
        std::string why;
        REQUIRE(read_ply(vgb_test::read_text((out / "scene.ply").string()), ply, why));
        INFO(why);
        REQUIRE(ply.vertex_props == std::vector<std::string>{"x", "y", "z", "nx", "ny", "nz", "u", "v"});
        REQUIRE(ply.vertices == d.vertices.size());
        REQUIRE(ply.faces == st.triangles.size());
        for (size_t i = 0; i < ply.vertices; ++i)
        {
            const float* v = &ply.vdata[i * 8];
            REQUIRE(glm::vec3(v[0], v[1], v[2]) == glm::vec3(d.vertices[i].position));  // bit-exact
            REQUIRE(glm::vec3(v[3], v[4], v[5]) == glm::vec3(d.vertices[i].normal));
            REQUIRE(v[6] == d.vertices[i].position.w);
            REQUIRE(v[7] == d.vertices[i].prev_position.w);
        }
        for (size_t i = 0; i < ply.faces; ++i) REQUIRE(ply.fdata[i] == st.triangles[i].data);

        const nlohmann::json j = nlohmann::json::parse(vgb_test::read_text((out / "scene.json").string()));
        CHECK(j["scene"] == name);
        CHECK(j["frame"] == frame);
        CHECK(j["time_s"].get<double>() == Approx(scene_time(scene, frame)));
        CHECK(j["camera"]["position"][0].get<float>() == d.camera.position.x);
        CHECK(j["camera"]["target"][2].get<float>() == d.camera.target.z);
        CHECK(j["camera"]["fov_x_deg"].get<float>() == d.camera.fov_x_deg);
        REQUIRE(j["materials"].size() == scene.materials.size());
        for (size_t i = 0; i < scene.materials.size(); ++i)
        {
            CHECK(j["materials"][i]["name"] == scene.materials[i].name);
            CHECK(j["materials"][i]["roughness"].get<float>() == scene.materials[i].roughness);
            CHECK(j["materials"][i]["albedo"][1].get<float>() == scene.materials[i].albedo.y);
            CHECK(j["materials"][i].contains("checker") == (scene.materials[i].checker_scale > 0.0f));
        }
        REQUIRE(j["lights"].size() == d.lights.size());
        uint32_t vpls = 0;
        for (size_t i = 0; i < d.lights.size(); ++i)
        {
            const auto& l = j["lights"][i];
            for (int c = 0; c < 3; ++c)
            {
                CHECK(l["corner"][c].get<float>() == d.lights[i].corner[c]);
                CHECK(l["corners"][2][c].get<float>() == Approx(d.lights[i].corner[c] + d.lights[i].edge_u[c] + d.lights[i].edge_v[c]));
                CHECK(l["radiance"][c].get<float>() == d.lights[i].radiance[c]);
            }
            vpls += l["vpl_count"].get<uint32_t>();
        }
        CHECK(vpls == 5000u);
        CHECK(j["vpls"]["count"] == 5000);
    }
    // A folder that cannot be created: an error naming it.
    Scene scene;
    std::string error;
    REQUIRE(load_scene(resolve_scene_path("contact"), scene, error));
    scene.vpl_count = 100;
    const fs::path blocker = dir / "file";
    { std::ofstream(blocker.string()) << "x"; }
    CHECK_FALSE(export_scene(scene, 0, (blocker / "sub").string(), error));
    CHECK(error.find("file") != std::string::npos);
    fs::remove_all(dir);
}
