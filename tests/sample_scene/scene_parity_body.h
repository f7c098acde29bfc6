// scene_parity_body.h - what the GPU parity test evaluates per query, one text for GLSL, HLSL and
// C++ (the C++ build is the reference): the material and bump normal at a surface point, one VPL's
// contribution and target, the shadow ray to it through the BVH, and an alias-table draw.
// Include pdfsim's entry and the scene headers first; the caller loads the structs by index.
#ifndef SCENE_PARITY_BODY_H
#define SCENE_PARITY_BODY_H

struct SceneParityQuery
{
    pdfsim_float4 position;  // xyz: surface point (m); w: asfloat(its SceneTriangle index)
    pdfsim_float4 normal;    // xyz: unit geometric normal; w: texture u (m)
    pdfsim_float4 tangent;   // xyz: unit tangent; w: texture v (m)
    pdfsim_float4 view;      // xyz: unit direction to the viewer; w: bitangent sign
    pdfsim_uint4 ids;        // x: VPL index; y: material index; z: 1 = the light's previous pose; w: VPL count
    pdfsim_float4 random;    // x, y: the alias table's two uniform numbers; z, w: 0
};

struct SceneParityResult
{
    pdfsim_float4 contribution;  // xyz: scene_vpl_contribution; w: scene_vpl_target
    pdfsim_float4 shading;       // xyz: the bump-mapped normal; w: 1 if visible, else 0
    pdfsim_float4 extra;         // x: asfloat(alias-chosen VPL); y: the VPL's pmf; z: base colour red; w: roughness
};

PDFSIM_FUNC SceneParityResult scene_parity_eval(SceneParityQuery q, SceneRectLight light, SceneVpl vpl, SceneMaterial mat,
                                                pdfsim_uint chosen)
{
    pdfsim_float3 p = pdfsim_float3(q.position.x, q.position.y, q.position.z);
    pdfsim_float3 ng = pdfsim_float3(q.normal.x, q.normal.y, q.normal.z);
    pdfsim_float3 t = pdfsim_float3(q.tangent.x, q.tangent.y, q.tangent.z);
    pdfsim_float3 v = pdfsim_float3(q.view.x, q.view.y, q.view.z);
    SceneShadingMaterial m = scene_material_at(mat, q.normal.w, q.tangent.w);
    pdfsim_float3 ns = scene_perturbed_normal(mat, q.normal.w, q.tangent.w, ng, t, q.view.w);
    pdfsim_bool previous = q.ids.z != 0u;
    pdfsim_float3 c = scene_vpl_contribution(light, vpl, previous, p, ns, v, m);
    pdfsim_float target = scene_vpl_target(light, vpl, previous, p, ns, v, m);
    pdfsim_bool vis = scene_visible(p, ng, pdfsim_asuint(q.position.w), scene_vpl_position(light, vpl, false));
    SceneParityResult r;
    r.contribution = pdfsim_float4(c.x, c.y, c.z, target);
    r.shading = pdfsim_float4(ns.x, ns.y, ns.z, vis ? 1.0f : 0.0f);
    r.extra = pdfsim_float4(pdfsim_asfloat(chosen), vpl.pmf, m.base_color.x, m.roughness);
    return r;
}

#endif  // SCENE_PARITY_BODY_H
