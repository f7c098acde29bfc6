// Keyframes: interpolation against hand values, clamping, and the previous-frame data the
// renderer's motion vectors and temporal pass rely on (previous = the frame before, exactly).
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace vgb;

TEST_CASE("Keyframes interpolate linearly and clamp at both ends", "[animation]")
{
    std::vector<TransformKey> keys(3);
    keys[0].time = 1.0f;
    keys[0].transform.position = glm::vec3(0.0f);
    keys[1].time = 2.0f;
    keys[1].transform.position = glm::vec3(2.0f, 0.0f, -4.0f);
    keys[1].transform.rotation_deg = glm::vec3(0.0f, 90.0f, 0.0f);
    keys[2].time = 4.0f;
    keys[2].transform.position = glm::vec3(2.0f, 6.0f, -4.0f);
    keys[2].transform.scale = glm::vec3(3.0f);
    CHECK(transform_at(keys, 0.0).position == glm::vec3(0.0f));
    CHECK(transform_at(keys, 1.5).position == glm::vec3(1.0f, 0.0f, -2.0f));
    CHECK(transform_at(keys, 1.5).rotation_deg.y == Approx(45.0f));
    CHECK(transform_at(keys, 3.0).position == glm::vec3(2.0f, 3.0f, -4.0f));
    CHECK(transform_at(keys, 3.0).scale.x == Approx(2.0f));
    CHECK(transform_at(keys, 3.0).rotation_deg.y == Approx(45.0f));
    CHECK(transform_at(keys, 9.0).position == glm::vec3(2.0f, 6.0f, -4.0f));
    CHECK(transform_at(keys, 2.0).position == glm::vec3(2.0f, 0.0f, -4.0f));
    CHECK(transform_at({}, 1.0).scale == glm::vec3(1.0f));

    Scene s;
    s.frame_rate = 24.0f;
    CHECK(scene_time(s, 48) == Approx(2.0));
    s.camera.resize(2);
    s.camera[0].pose.fov_x_deg = 40.0f;
    s.camera[1].time = 2.0f;
    s.camera[1].pose.fov_x_deg = 80.0f;
    s.camera[1].pose.position = glm::vec3(4.0f, 1.0f, 5.0f);
    CHECK(camera_at(s, 1.0).fov_x_deg == Approx(60.0f));
    CHECK(camera_at(s, 1.0).position.x == Approx(2.0f));
    CHECK(camera_at(s, -1.0).fov_x_deg == 40.0f);
    CHECK(scene_is_animated(s));
}

TEST_CASE("Previous-frame data equals the frame before, frame 0 has no motion", "[animation]")
{
    for (const char* name : {"animated", "glossy", "contact"})
    {
        Scene scene;
        std::string error;
        REQUIRE(load_scene(resolve_scene_path(name), scene, error));
        scene.vpl_count = 1000;
        const SceneFrameData f0 = build_frame_data(scene, 0);
        CHECK(f0.prev_time == f0.time);
        for (const SceneVertex& v : f0.vertices)
            REQUIRE(glm::vec3(v.prev_position) == glm::vec3(v.position));
        for (const SceneRectLight& l : f0.lights)
        {
            REQUIRE(glm::vec3(l.prev_corner) == glm::vec3(l.corner));
            REQUIRE(glm::vec3(l.prev_edge_u) == glm::vec3(l.edge_u));
        }
        const SceneFrameData a = build_frame_data(scene, 14), b = build_frame_data(scene, 15);
        CHECK(b.prev_time == a.time);
        CHECK(b.prev_camera.position == a.camera.position);
        CHECK(b.prev_camera.target == a.camera.target);
        REQUIRE(a.vertices.size() == b.vertices.size());
        size_t moved = 0;
        for (size_t i = 0; i < a.vertices.size(); ++i)
        {
            REQUIRE(glm::vec3(b.vertices[i].prev_position) == glm::vec3(a.vertices[i].position));
            // uv rides in position.w / prev_position.w and never changes.
            REQUIRE(b.vertices[i].position.w == a.vertices[i].position.w);
            REQUIRE(b.vertices[i].prev_position.w == a.vertices[i].prev_position.w);
            moved += glm::vec3(b.vertices[i].position) != glm::vec3(a.vertices[i].position) ? 1 : 0;
        }
        for (size_t i = 0; i < a.lights.size(); ++i)
        {
            REQUIRE(glm::vec3(b.lights[i].prev_corner) == glm::vec3(a.lights[i].corner));
            REQUIRE(glm::vec3(b.lights[i].prev_edge_v) == glm::vec3(a.lights[i].edge_v));
        }
        INFO(name << ": " << moved << " vertices moved");
        if (std::string(name) == "animated") CHECK(moved > 0);
        else CHECK(moved == 0);
        // The BVH follows the current frame: the sliding box's triangles are where the vertices are.
        if (std::string(name) == "animated")
        {
            const SceneStaticData st = build_static_data(scene);
            for (const SceneBvhTriangle& t : b.bvh_triangles)
            {
                uint32_t id;
                std::memcpy(&id, &t.v0.w, 4);
                REQUIRE(id < st.triangles.size());
                REQUIRE(glm::vec3(t.v0) == glm::vec3(b.vertices[st.triangles[id].data.x].position));
                REQUIRE(glm::vec3(t.v2) == glm::vec3(b.vertices[st.triangles[id].data.z].position));
            }
        }
    }
}
