// tests/stage_contracts/packed_lobes_scene.hpp - a small scene that two builds of the spatial stage
// read through their bridges: packed_lobes_unpacked.cpp (today's path: the bridge unpacks each
// neighbour's 4-byte lobe state, pdfsim_bridge_load_lobe_state) and packed_lobes_packed.cpp
// (#define PDFSIM_BRIDGE_PACKED_LOBES 1: the bridge hands over the bits,
// pdfsim_bridge_load_packed_lobe_state). One bridge per translation unit (stages.hpp), so each
// build lives in its own file and exposes the stage through the functions below.
#pragma once

#include <pdfsim/pdfsim.hpp>

#include <cstdint>
#include <vector>

namespace packed_lobes {

struct Surface
{
    glm::vec3 position{0.0f};
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    float depth = 5.0f;
    float roughness = 0.5f;
    float albedo = 0.5f;
    bool valid = true;
};

// width x height pixels; light ids 0..3 are point lights at `lights` (target: radiance
// max(n.l, 0) / d^2), visibility a fixed hash of (pixel, light id) with `visible_fraction`.
struct Scene
{
    int width = 16, height = 16;
    std::vector<Surface> surfaces;
    std::vector<pdfsim::PdfsimReservoir> reservoirs;
    std::vector<uint8_t> has_reservoir;
    std::vector<uint32_t> lobes;      // PdfsimPackedLobeState.data, packed with `alpha`
    std::vector<uint8_t> has_lobe;
    float alpha = 100.0f;             // what the unpacking bridge decodes with
    glm::vec3 lights[4];
    float visible_fraction = 0.8f;
    int index(pdfsim::pdfsim_int2 q) const { return q.y * width + q.x; }
    bool inside(pdfsim::pdfsim_int2 q) const { return q.x >= 0 && q.y >= 0 && q.x < width && q.y < height; }
};

// The scene both bridges read (set before each run; not thread-safe).
void set_scene(const Scene* scene);
const Scene& scene();

// Shared bridge logic (packed_lobes_scene.cpp): the target, sample vector and visibility of light
// sample (id, uv) at a surface.
float scene_target(const Surface& s, pdfsim::pdfsim_uint light_id);
glm::vec3 scene_sample_vector(const Surface& s, pdfsim::pdfsim_uint light_id);
bool scene_visible(const Surface& s, pdfsim::pdfsim_uint light_id);

// PdfsimSpatialResult as each build returns it (that struct lives in the bridge's namespace).
struct SpatialOut
{
    pdfsim::PdfsimReservoir reservoir;
    pdfsim::pdfsim_uint neighbors_used = 0;
    float acceptance_sum = 0.0f;
    pdfsim::pdfsim_uint shadow_rays = 0;
};

// The spatial stage at `pixel`, with the pixel's own surface from the scene:
//   unpacked:        today's path, pdfsim_spatial_resampling(canonical, s, own, ...), neighbours
//                    through pdfsim_bridge_load_lobe_state = pdfsim_lobe_state_unpack(bits, alpha);
//   packed_state:    PDFSIM_BRIDGE_PACKED_LOBES, the same entry with the pixel's unpacked state;
//   packed_bits:     PDFSIM_BRIDGE_PACKED_LOBES, pdfsim_spatial_resampling_packed with its bits.
SpatialOut spatial_unpacked(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimLobeState own,
                                             pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p);
SpatialOut spatial_packed_state(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimLobeState own,
                                                 pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p);
SpatialOut spatial_packed_bits(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimPackedLobeState own,
                                                pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p);

}  // namespace packed_lobes
