// compute.hlsl - HLSL entry of every compute pass: built once per pass with -DVGB_PASS=<n>
// (passes.h), 8 x 8 pixels per workgroup (the presampling pass: 8 x 8 tile entries).
#include "bridge.hlsl"
#include "passes.h"

[numthreads(8, 8, 1)]
void main(uint3 id : SV_DispatchThreadID)
{
    uint2 pixel = id.xy;
#if VGB_PASS == VGB_PASS_PRESAMPLE
    vgb_pass_presample(pixel);  // over (entries, tiles), not pixels: it checks its own bounds
#else
    if (pixel.x >= vgb_width() || pixel.y >= vgb_height()) return;
#if VGB_PASS == VGB_PASS_INITIAL
    vgb_pass_initial(pixel);
#elif VGB_PASS == VGB_PASS_TEMPORAL
    vgb_pass_temporal(pixel);
#elif VGB_PASS == VGB_PASS_SPATIAL
    vgb_pass_spatial(pixel);
#elif VGB_PASS == VGB_PASS_SHADE
    vgb_pass_shade(pixel);
#elif VGB_PASS == VGB_PASS_REFERENCE
    vgb_pass_reference(pixel);
#else
#error "compute.hlsl: define VGB_PASS (passes.h)"
#endif
#endif
}
