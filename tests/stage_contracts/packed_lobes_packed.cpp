// tests/stage_contracts/packed_lobes_packed.cpp - the spatial stage built with the scene's bridge,
// with PDFSIM_BRIDGE_PACKED_LOBES = 1 (the bridge hands over the 4-byte lobe states).
#include "packed_lobes_scene.hpp"

namespace packed_bridge {
using namespace pdfsim;
using packed_lobes::scene;

struct PdfsimBridgeSurface
{
    packed_lobes::Surface s;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#define PDFSIM_BRIDGE_PACKED_LOBES 1
#include <pdfsim/stages.hpp>

#include "packed_lobes_bridge_common.inc"

pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PdfsimPackedLobeState& lobe)
{
    lobe.data = 0u;
    if (!scene().inside(pixel) || !scene().has_lobe[size_t(scene().index(pixel))]) return false;
    lobe.data = scene().lobes[size_t(scene().index(pixel))];
    return true;
}
}  // namespace packed_bridge

namespace packed_lobes {
SpatialOut spatial_packed_state(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimLobeState own,
                                                 pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p)
{
    return packed_bridge::out_of(packed_bridge::pdfsim_spatial_resampling(canonical, packed_bridge::own_surface(pixel), own, pixel, p));
}
SpatialOut spatial_packed_bits(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimPackedLobeState own,
                                                pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p)
{
    return packed_bridge::out_of(packed_bridge::pdfsim_spatial_resampling_packed(canonical, packed_bridge::own_surface(pixel), own, pixel, p));
}
}  // namespace packed_lobes
