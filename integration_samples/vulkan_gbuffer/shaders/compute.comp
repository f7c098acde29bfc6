// compute.comp - GLSL entry of every compute pass: built once per pass with -DVGB_PASS=<n>
// (passes.h), 8 x 8 pixels per workgroup (the presampling pass: 8 x 8 tile entries).
#version 460
#extension GL_GOOGLE_include_directive : require
#ifdef VGB_RAY_QUERY
#extension GL_EXT_ray_query : require  // shadow rays through the acceleration structure (bridge.glsl)
#endif
#include "bridge.glsl"
#include "passes.h"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
void main()
{
    uvec2 pixel = gl_GlobalInvocationID.xy;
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
#error "compute.comp: define VGB_PASS (passes.h)"
#endif
#endif
}
