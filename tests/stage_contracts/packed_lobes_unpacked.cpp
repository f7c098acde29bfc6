// tests/stage_contracts/packed_lobes_unpacked.cpp - the spatial stage built with the scene's bridge,
// without PDFSIM_BRIDGE_PACKED_LOBES (the bridge unpacks the 4-byte lobe states).
#include "packed_lobes_scene.hpp"

namespace unpacked_bridge {
using namespace pdfsim;
using packed_lobes::scene;

struct PdfsimBridgeSurface
{
    packed_lobes::Surface s;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
// (PDFSIM_BRIDGE_PACKED_LOBES left unset: today's path)
#include <pdfsim/stages.hpp>

#include "packed_lobes_bridge_common.inc"

pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PdfsimLobeState& lobe)
{
    lobe = pdfsim_lobe_state_reset();
    if (!scene().inside(pixel) || !scene().has_lobe[size_t(scene().index(pixel))]) return false;
    PdfsimPackedLobeState bits;
    bits.data = scene().lobes[size_t(scene().index(pixel))];
    lobe = pdfsim_lobe_state_unpack(bits, scene().alpha);
    return true;
}
}  // namespace unpacked_bridge

namespace packed_lobes {
SpatialOut spatial_unpacked(pdfsim::PdfsimReservoir canonical, pdfsim::PdfsimLobeState own,
                                             pdfsim::pdfsim_uint2 pixel, pdfsim::PdfsimParams p)
{
    return unpacked_bridge::out_of(unpacked_bridge::pdfsim_spatial_resampling(canonical, unpacked_bridge::own_surface(pixel), own, pixel, p));
}
}  // namespace packed_lobes
