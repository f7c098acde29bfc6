// The scene headers on the GPU (lavapipe by default; VK_DRIVER_FILES picks another driver): the
// GLSL and HLSL builds (glslang, and DXC where the build has it) evaluate 4096 surface/VPL queries
// on the contact scene (material, bump normal, contribution, target, shadow ray through the BVH,
// alias draw) and must agree with the C++ build of the same text. Zero validation messages.
#include "sample_scene_support.hpp"
#include "vk_compute.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

namespace vgb {
#include "scene_parity_body.h"
}

using namespace vgb;
using vgb_test::Rng;

namespace {

static_assert(sizeof(SceneParityQuery) == 96 && sizeof(SceneParityResult) == 48, "parity layout: vec4s only");

float as_float(uint32_t u)
{
    float f;
    std::memcpy(&f, &u, 4);
    return f;
}
uint32_t as_uint(float f)
{
    uint32_t u;
    std::memcpy(&u, &f, 4);
    return u;
}

struct Setup
{
    SceneStaticData st;
    SceneFrameData fr;
    std::vector<SceneParityQuery> queries;
};

Setup make_setup()
{
    Scene scene;
    std::string error;
    REQUIRE(load_scene(resolve_scene_path("contact"), scene, error));
    scene.vpl_count = 65536;
    Setup s;
    s.st = build_static_data(scene);
    s.fr = build_frame_data(scene, 3);
    Rng rng(99);
    for (int i = 0; i < 4096; ++i)
    {
        const uint32_t t = uint32_t(rng.next() % s.st.triangles.size());
        const SceneTriangle& tri = s.st.triangles[t];
        const SceneVertex& a = s.fr.vertices[tri.data.x];
        const SceneVertex& b = s.fr.vertices[tri.data.y];
        const SceneVertex& c = s.fr.vertices[tri.data.z];
        float u = rng.uniformf(), v = rng.uniformf();
        if (u + v > 1.0f) { u = 1.0f - u; v = 1.0f - v; }
        const glm::vec3 pa(a.position), pb(b.position), pc(c.position);
        const glm::vec3 p = pa + (pb - pa) * u + (pc - pa) * v;
        const glm::vec3 ng = scene_triangle_normal(pa, pb, pc);
        glm::vec3 view = glm::normalize(ng + glm::vec3(rng.uniformf() - 0.5f, rng.uniformf() - 0.5f, rng.uniformf() - 0.5f));
        if (glm::dot(view, ng) < 0.05f) view = ng;
        const float tu = a.position.w + (b.position.w - a.position.w) * u + (c.position.w - a.position.w) * v;
        const float tv = a.prev_position.w + (b.prev_position.w - a.prev_position.w) * u + (c.prev_position.w - a.prev_position.w) * v;
        SceneParityQuery q;
        q.position = glm::vec4(p, as_float(t));
        q.normal = glm::vec4(ng, tu);
        q.tangent = glm::vec4(glm::vec3(a.tangent), tv);
        q.view = glm::vec4(view, a.tangent.w);
        q.ids = glm::uvec4(uint32_t(rng.next() % s.st.vpls.size()), tri.data.w, uint32_t(i & 1), uint32_t(s.st.vpls.size()));
        q.random = glm::vec4(rng.uniformf(), rng.uniformf(), 0.0f, 0.0f);
        s.queries.push_back(q);
    }
    return s;
}

std::vector<SceneParityResult> cpu_results(const Setup& s)
{
    vgb_test::g_nodes = s.fr.bvh_nodes;
    vgb_test::g_tris = s.fr.bvh_triangles;
    std::vector<SceneParityResult> out;
    for (const SceneParityQuery& q : s.queries)
    {
        const SceneVpl& vpl = s.st.vpls[q.ids.x];
        const uint32_t bin = scene_alias_bin(q.random.x, q.ids.w);
        const uint32_t chosen = scene_alias_choose(s.st.alias_table[bin], bin, q.random.y);
        out.push_back(scene_parity_eval(q, s.fr.lights[vpl.light], vpl, s.st.materials[q.ids.y], chosen));
    }
    return out;
}

void compare(const char* what, const std::vector<SceneParityResult>& gpu, const std::vector<SceneParityResult>& cpu)
{
    REQUIRE(gpu.size() == cpu.size());
    int vis_mismatch = 0, visible = 0;
    double worst_c = 0.0, worst_n = 0.0;
    for (size_t i = 0; i < cpu.size(); ++i)
    {
        const SceneParityResult& g = gpu[i];
        const SceneParityResult& c = cpu[i];
        INFO(what << " query " << i);
        REQUIRE(as_uint(g.extra.x) == as_uint(c.extra.x));  // alias draw: exact
        REQUIRE(g.extra.y == c.extra.y);
        REQUIRE(g.extra.z == c.extra.z);  // checker cell and roughness: exact
        REQUIRE(g.extra.w == c.extra.w);
        for (int k = 0; k < 4; ++k)
        {
            REQUIRE(std::isfinite(g.contribution[k]));
            const double scale = std::max(1e-6, double(std::abs(c.contribution[k])));
            worst_c = std::max(worst_c, std::abs(double(g.contribution[k]) - double(c.contribution[k])) / scale);
        }
        for (int k = 0; k < 3; ++k) worst_n = std::max(worst_n, double(std::abs(g.shading[k] - c.shading[k])));
        vis_mismatch += (g.shading.w != c.shading.w) ? 1 : 0;
        visible += c.shading.w > 0.5f ? 1 : 0;
    }
    INFO(what << ": worst relative contribution difference " << worst_c << ", worst normal difference " << worst_n
              << ", visibility mismatches " << vis_mismatch << " of " << cpu.size() << " (" << visible << " visible)");
    CHECK(worst_c < 2e-4);
    CHECK(worst_n < 1e-4);
    CHECK(vis_mismatch <= int(cpu.size()) / 500);  // borderline rays may round the other way (<= 0.2 %)
    CHECK(visible > int(cpu.size()) / 5);         // both answers occur
    CHECK(visible < int(cpu.size()) * 95 / 100);
}

}  // namespace

TEST_CASE("Scene headers on the GPU agree with their C++ build (GLSL, HLSL)", "[gpu][parity]")
{
    const Setup s = make_setup();
    const std::vector<SceneParityResult> cpu = cpu_results(s);
    pdfsim_test::VulkanCompute vk;
    struct Build { const char* name; const char* path; };
    std::vector<Build> builds = {{"GLSL", SCENE_PARITY_GLSL_SPV}, {"HLSL (glslang)", SCENE_PARITY_HLSL_SPV}};
    if (std::strlen(SCENE_PARITY_DXC_SPV) > 0) builds.push_back({"HLSL (DXC)", SCENE_PARITY_DXC_SPV});
    for (const Build& b : builds)
    {
        pdfsim_test::ComputeBuffer nodes = pdfsim_test::make_buffer(s.fr.bvh_nodes);
        pdfsim_test::ComputeBuffer tris = pdfsim_test::make_buffer(s.fr.bvh_triangles);
        pdfsim_test::ComputeBuffer lights = pdfsim_test::make_buffer(s.fr.lights);
        pdfsim_test::ComputeBuffer vpls = pdfsim_test::make_buffer(s.st.vpls);
        pdfsim_test::ComputeBuffer alias = pdfsim_test::make_buffer(s.st.alias_table);
        pdfsim_test::ComputeBuffer mats = pdfsim_test::make_buffer(s.st.materials);
        pdfsim_test::ComputeBuffer queries = pdfsim_test::make_buffer(s.queries);
        pdfsim_test::ComputeBuffer results = pdfsim_test::make_buffer(std::vector<SceneParityResult>(s.queries.size()));
        vk.run(pdfsim_test::load_spirv(b.path), {&nodes, &tris, &lights, &vpls, &alias, &mats, &queries, &results}, nullptr, 0,
               uint32_t((s.queries.size() + 63) / 64), 1, 1);
        compare(b.name, pdfsim_test::read_buffer<SceneParityResult>(results), cpu);
    }
    CHECK(vk.validation_messages() == 0);
}
