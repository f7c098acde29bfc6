// gbuffer_raster.h - the G-buffer raster pass, one text for GLSL and HLSL (gbuffer.glsl and
// gbuffer.hlsl are the entry points). Vertex pulling: a non-indexed draw of 3 * triangles
// vertices; vertex v belongs to SceneTriangle v / 3, so the raster and the shadow rays read the
// very same buffers. The fragment writes the planes of gbuffer_layout.h.
#ifndef VGB_GBUFFER_RASTER_H
#define VGB_GBUFFER_RASTER_H

struct VgbVertexOut
{
    pdfsim_float4 clip;        // current clip-space position
    pdfsim_float3 world;       // current world position (m)
    pdfsim_float3 prev_world;  // previous-frame world position (m): motion vectors
    pdfsim_float3 normal;      // interpolated shading normal
    pdfsim_float4 tangent;     // xyz tangent along +u, w bitangent sign
    pdfsim_float2 uv;          // surface coordinates (m) of the procedural materials
    pdfsim_uint triangle_index;      // SceneTriangle index (flat)
};

struct VgbGbufferOut
{
    pdfsim_float4 plane0;
    pdfsim_float4 plane1;
    pdfsim_float4 plane2;
    pdfsim_float4 plane3;
    pdfsim_float4 plane4;
};

VgbVertexOut vgb_vertex(pdfsim_uint vertex_index)
{
    pdfsim_uint triangle_index = vertex_index / 3u;
    pdfsim_uint corner = vertex_index - 3u * triangle_index;
    pdfsim_uint4 t = vgb_load_triangle(triangle_index).data;
    SceneVertex v = vgb_load_vertex(corner == 0u ? t.x : (corner == 1u ? t.y : t.z));
    VgbVertexOut o;
    o.world = pdfsim_float3(v.position.x, v.position.y, v.position.z);
    o.prev_world = pdfsim_float3(v.prev_position.x, v.prev_position.y, v.prev_position.z);
    o.normal = pdfsim_float3(v.normal.x, v.normal.y, v.normal.z);
    o.tangent = v.tangent;
    o.uv = pdfsim_float2(v.position.w, v.prev_position.w);
    o.triangle_index = triangle_index;
    o.clip = vgb_project(o.world, false);
    return o;
}

// Pixel coordinates (x right, y down, pixel centres at .5) of a clip-space position.
pdfsim_float2 vgb_clip_to_pixel(pdfsim_float4 clip)
{
    pdfsim_float w = abs(clip.w) > 1e-20f ? clip.w : 1e-20f;
    return (pdfsim_float2(clip.x, clip.y) / w * 0.5f + pdfsim_float2(0.5f, 0.5f)) * pdfsim_float2(pdfsim_float(vgb_width()), pdfsim_float(vgb_height()));
}

VgbGbufferOut vgb_fragment(pdfsim_float3 world, pdfsim_float3 prev_world, pdfsim_float3 normal, pdfsim_float4 tangent,
                           pdfsim_float2 uv, pdfsim_uint triangle_index)
{
    pdfsim_uint4 t = vgb_load_triangle(triangle_index).data;
    SceneVertex a = vgb_load_vertex(t.x);
    SceneVertex b = vgb_load_vertex(t.y);
    SceneVertex c = vgb_load_vertex(t.z);
    pdfsim_float3 ng = scene_triangle_normal(pdfsim_float3(a.position.x, a.position.y, a.position.z),
                                             pdfsim_float3(b.position.x, b.position.y, b.position.z),
                                             pdfsim_float3(c.position.x, c.position.y, c.position.z));
    pdfsim_float4 eye = g_frame[0].camera_position;
    pdfsim_float3 to_eye = pdfsim_float3(eye.x, eye.y, eye.z) - world;
    // Both normals face the camera: planes and rectangles are two-sided in this sample.
    if (dot(ng, to_eye) < 0.0f) ng = -ng;
    pdfsim_float3 n = pdfsim_safe_normalize(normal, ng);
    if (dot(n, ng) < 0.0f) n = -n;
    SceneMaterial m = vgb_load_material(t.w);
    SceneShadingMaterial sm = scene_material_at(m, uv.x, uv.y);
    n = scene_perturbed_normal(m, uv.x, uv.y, n, pdfsim_float3(tangent.x, tangent.y, tangent.z), tangent.w);
    pdfsim_float4 clip = vgb_project(world, false);
    pdfsim_float4 prev_clip = vgb_project(prev_world, true);
    pdfsim_float2 motion = vgb_clip_to_pixel(prev_clip) - vgb_clip_to_pixel(clip);
    VgbGbufferOut o;
    o.plane0 = pdfsim_float4(world.x, world.y, world.z, max(clip.w, 1e-6f));  // clip.w = view depth
    o.plane1 = pdfsim_float4(n.x, n.y, n.z, sm.roughness);
    o.plane2 = pdfsim_float4(sm.base_color.x, sm.base_color.y, sm.base_color.z, sm.metallic);
    o.plane3 = pdfsim_float4(motion.x, motion.y, sm.f0, prev_clip.w - clip.w);
    o.plane4 = pdfsim_float4(ng.x, ng.y, ng.z, pdfsim_float(triangle_index));
    return o;
}

#endif  // VGB_GBUFFER_RASTER_H
