// tests/host/test_host_params.cpp - host.hpp's validate_params viewport check, and the
// depth_threshold semantics the host documents (params.h, heuristics.h): 0 turns the depth test
// off, as RTXDI reads a threshold <= 0; any positive threshold is a relative test.
//
// Expected values: depths whose float arithmetic is exact (argued at each case).
#include <catch2/catch.hpp>

#include <pdfsim/host.hpp>

#include <cmath>
#include <limits>
#include <string>

using namespace pdfsim;

namespace {

PdfsimSurfaceInfo surface(glm::vec3 n, float depth)
{
    PdfsimSurfaceInfo s;
    s.normal = n;
    s.linear_depth = depth;
    s.roughness = 0.5f;
    s.albedo_luminance = 0.5f;
    return s;
}

PdfsimParams with_viewport(std::uint32_t w, std::uint32_t h)
{
    PdfsimParams p = pdfsim_params_default();
    p.viewport_width = w;
    p.viewport_height = h;
    return p;
}

}  // namespace

TEST_CASE("host.validate_params: a zero viewport is rejected with a message naming it", "[host]")
{
    // pdfsim_params_default() leaves the viewport 0: uploading it unchanged would skip every
    // neighbour as "outside the viewport".
    for (const PdfsimParams& p : {pdfsim_params_default(), with_viewport(0, 1080), with_viewport(1920, 0)})
    {
        const std::string e = validate_params(p);
        INFO("viewport " << p.viewport_width << " x " << p.viewport_height << ": \"" << e << "\"");
        CHECK(e.find("viewport") != std::string::npos);
    }
    CHECK(validate_params(with_viewport(1, 1)).empty());
    CHECK(validate_params(with_viewport(1920, 1080)).empty());
}

TEST_CASE("host.depth_threshold: 0 turns the depth test off, positive thresholds test on both sides", "[host]")
{
    const glm::vec3 up(0, 0, 1);
    const PdfsimSurfaceInfo near10 = surface(up, 10.0f);
    SECTION("0, negative, NaN and Inf: any depths pass (the normal test still applies)")
    {
        for (float t : {0.0f, -0.0f, -0.1f, std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()})
        {
            INFO("depth_threshold " << t);
            CHECK(pdfsim_accept_geometric(near10, surface(up, 1000.0f), 0.5f, t) == 1.0f);
            CHECK(pdfsim_accept_geometric(near10, surface(up, 0.001f), 0.5f, t) == 1.0f);
            CHECK(pdfsim_accept_geometric(near10, surface(glm::vec3(1, 0, 0), 10.0f), 0.5f, t) == 0.0f);
            // Invalid depths still reject.
            CHECK(pdfsim_accept_geometric(near10, surface(up, -1.0f), 0.5f, t) == 0.0f);
        }
    }
    SECTION("the smallest positive threshold is a strict test, not 'off'")
    {
        const float tiny = std::numeric_limits<float>::denorm_min();
        CHECK(pdfsim_accept_geometric(near10, surface(up, 10.0f), 0.5f, tiny) == 1.0f);
        CHECK(pdfsim_accept_geometric(near10, surface(up, std::nextafter(10.0f, 11.0f)), 0.5f, tiny) == 0.0f);
        CHECK(pdfsim_accept_geometric(near10, surface(up, 1000.0f), 0.5f, 1e-6f) == 0.0f);
    }
    SECTION("0.25: inside and outside the boundary")
    {
        // 0.25 * 8 = 2 and 8 - 6 = 2 are exact: 6 vs 8 is the inclusive boundary.
        const PdfsimSurfaceInfo d8 = surface(up, 8.0f);
        CHECK(pdfsim_accept_geometric(d8, surface(up, 6.0f), 0.5f, 0.25f) == 1.0f);
        CHECK(pdfsim_accept_geometric(surface(up, 6.0f), d8, 0.5f, 0.25f) == 1.0f);
        CHECK(pdfsim_accept_geometric(d8, surface(up, std::nextafter(6.0f, 0.0f)), 0.5f, 0.25f) == 0.0f);
        CHECK(pdfsim_accept_geometric(d8, surface(up, 6.5f), 0.5f, 0.25f) == 1.0f);
        CHECK(pdfsim_accept_geometric(d8, surface(up, 5.0f), 0.5f, 0.25f) == 0.0f);
    }
    SECTION("validate_params accepts 0 and rejects negative thresholds (one spelling of 'off')")
    {
        PdfsimParams p = with_viewport(64, 64);
        p.depth_threshold = 0.0f;
        CHECK(validate_params(p).empty());
        p.depth_threshold = -0.5f;
        CHECK(validate_params(p).find("depth_threshold") != std::string::npos);
    }
}
