// gbuffer.glsl - GLSL entry of the G-buffer raster pass: -DVGB_VERTEX (stage vert) or
// -DVGB_FRAGMENT (stage frag). The work is in gbuffer_raster.h.
#version 460
#extension GL_GOOGLE_include_directive : require
#define VGB_READ_ONLY 1
#include "bridge.glsl"
#include "gbuffer_raster.h"

#ifdef VGB_VERTEX
layout(location = 0) out vec3 o_world;
layout(location = 1) out vec3 o_prev_world;
layout(location = 2) out vec3 o_normal;
layout(location = 3) out vec4 o_tangent;
layout(location = 4) out vec2 o_uv;
layout(location = 5) flat out uint o_triangle;
void main()
{
    VgbVertexOut v = vgb_vertex(uint(gl_VertexIndex));
    gl_Position = v.clip;
    o_world = v.world;
    o_prev_world = v.prev_world;
    o_normal = v.normal;
    o_tangent = v.tangent;
    o_uv = v.uv;
    o_triangle = v.triangle_index;
}
#else
layout(location = 0) in vec3 i_world;
layout(location = 1) in vec3 i_prev_world;
layout(location = 2) in vec3 i_normal;
layout(location = 3) in vec4 i_tangent;
layout(location = 4) in vec2 i_uv;
layout(location = 5) flat in uint i_triangle;
layout(location = 0) out vec4 o_plane0;
layout(location = 1) out vec4 o_plane1;
layout(location = 2) out vec4 o_plane2;
layout(location = 3) out vec4 o_plane3;
layout(location = 4) out vec4 o_plane4;
void main()
{
    VgbGbufferOut g = vgb_fragment(i_world, i_prev_world, i_normal, i_tangent, i_uv, i_triangle);
    o_plane0 = g.plane0;
    o_plane1 = g.plane1;
    o_plane2 = g.plane2;
    o_plane3 = g.plane3;
    o_plane4 = g.plane4;
}
#endif
