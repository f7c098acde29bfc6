// Seeded mutation fuzzing of the loader over the built-in scene files: byte edits (flip, delete,
// duplicate, insert JSON punctuation) and value edits (numbers replaced by extreme or wrong-typed
// values, keys deleted). Every input must either load into a scene whose GPU arrays are in range
// and finite, or fail with a message that starts with the origin. Never a crash (the asan preset
// runs this under ASan/UBSan). PDFSIM_FUZZ_ITERATIONS overrides the count per file.
#include "sample_scene_support.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <cstring>

using namespace vgb;
using vgb_test::Rng;

namespace {

std::string mutate(const std::string& in, Rng& rng)
{
    std::string s = in;
    const int edits = 1 + int(rng.next() % 4);
    static const char* kValues[] = {"-1", "0", "1e308", "-1e308", "1e-320", "1e40", "4294967296", "2147483648",
                                    "0.5", "\"x\"", "null", "true", "[]", "{}", "[1,2,3]", "-0", "1e400", "99999999999999999999"};
    static const char kPunct[] = "{}[]\",:-.0123456789eE \n";
    for (int e = 0; e < edits && !s.empty(); ++e)
    {
        const size_t at = size_t(rng.next() % s.size());
        switch (rng.next() % 7)
        {
        case 0: s[at] = char(rng.next() % 128); break;                                  // any ASCII byte
        case 1: s.erase(at, size_t(1 + rng.next() % 16)); break;                          // delete a run
        case 2: s.insert(at, s.substr(at, size_t(1 + rng.next() % 64))); break;           // duplicate a run
        case 3: s.insert(at, 1, kPunct[rng.next() % (sizeof(kPunct) - 1)]); break;        // JSON punctuation
        default:
        {
            // Replace the number (or literal) starting at the next digit with a hostile value.
            size_t p = s.find_first_of("0123456789", at);
            if (p == std::string::npos) p = s.find_first_of("0123456789");
            if (p == std::string::npos) break;
            while (p > 0 && (s[p - 1] == '-' || s[p - 1] == '.')) --p;
            size_t q = s.find_first_not_of("0123456789.eE+-", p);
            if (q == std::string::npos) q = s.size();
            s.replace(p, q - p, kValues[rng.next() % (sizeof(kValues) / sizeof(kValues[0]))]);
            break;
        }
        }
    }
    return s;
}

bool finite4(const glm::vec4& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z) && std::isfinite(v.w); }

}  // namespace

TEST_CASE("Fuzz: mutated built-in scene files load into valid data or fail with a message", "[fuzz][loader]")
{
    int iterations = 400;
    if (const char* env = std::getenv("PDFSIM_FUZZ_ITERATIONS")) iterations = std::max(1, std::atoi(env));
    int accepted = 0, rejected = 0;
    for (const std::string& name : builtin_scene_names())
    {
        const std::string original = vgb_test::read_text(resolve_scene_path(name));
        REQUIRE(!original.empty());
        Rng rng(0x5eed0000u + uint64_t(name.size()) * 7919u);
        for (int it = 0; it < iterations; ++it)
        {
            const std::string text = mutate(original, rng);
            Scene scene;
            std::string error;
            const bool ok = parse_scene(text, name + ".json", scene, error);
            if (!ok)
            {
                ++rejected;
                INFO(error);
                REQUIRE(error.rfind(name + ".json: ", 0) == 0);
                REQUIRE(error.size() > name.size() + 8);
                continue;
            }
            ++accepted;
            scene.vpl_count = std::min<uint32_t>(scene.vpl_count, 4096u);  // keep the loop fast
            if (scene.vpl_count < scene.lights.size()) scene.vpl_count = uint32_t(scene.lights.size());
            const SceneStaticData st = build_static_data(scene);
            REQUIRE(st.indices.size() == 3 * st.triangles.size());
            for (const SceneTriangle& t : st.triangles)
            {
                REQUIRE(t.data.x < st.vertex_count);
                REQUIRE(t.data.y < st.vertex_count);
                REQUIRE(t.data.z < st.vertex_count);
                REQUIRE(t.data.w < st.materials.size());
            }
            REQUIRE(st.vpls.size() == scene.vpl_count);
            REQUIRE(st.alias_table.size() == st.vpls.size());
            for (const SceneAliasEntry& a : st.alias_table) REQUIRE(a.alias < st.vpls.size());
            for (const SceneVpl& v : st.vpls)
            {
                REQUIRE(v.light < scene.lights.size());
                REQUIRE(std::isfinite(v.pmf));
            }
            REQUIRE(std::isfinite(st.total_power));
            for (uint32_t frame : {0u, 7u})
            {
                const SceneFrameData d = build_frame_data(scene, frame);
                REQUIRE(d.vertices.size() == st.vertex_count);
                for (const SceneVertex& v : d.vertices)
                {
                    REQUIRE(finite4(v.position));
                    REQUIRE(finite4(v.prev_position));
                    REQUIRE(finite4(v.normal));
                    REQUIRE(finite4(v.tangent));
                }
                for (const SceneRectLight& l : d.lights) REQUIRE((finite4(l.corner) && finite4(l.edge_u) && finite4(l.edge_v)));
                REQUIRE(d.bvh_triangles.size() == st.triangles.size());
                REQUIRE(std::isfinite(d.camera.fov_x_deg));
            }
        }
    }
    INFO("accepted " << accepted << " rejected " << rejected);
    // Both outcomes must be exercised, or the mutations are too weak or too strong.
    CHECK(accepted > iterations / 10);
    CHECK(rejected > iterations);
}
