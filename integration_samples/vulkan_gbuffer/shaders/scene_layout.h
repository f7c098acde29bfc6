// scene_layout.h - the Vulkan sample's scene buffers: one definition for GLSL, HLSL and C++.
//
// Every struct here is what one element of a storage buffer holds. The host (scene/scene.hpp)
// fills std::vectors of them and the renderer uploads those bytes as they are; the shaders read
// them through the load functions they define for scene_bvh.h and scene_lights.h.
//
// Layout rules (why): members are 32-bit scalars or 4-component vectors only, and every
// 4-component vector sits at a multiple of 16 bytes, so std430 (GLSL), HLSL structured buffers
// and C++ (GLM vectors, 4-byte aligned) give the same offsets and array strides with no padding
// rules involved. scene/scene_gpu.hpp checks sizes and offsets with static_assert.
// Integer data that rides in a float vector's w is stored as its bit pattern (pdfsim_asfloat),
// read back with pdfsim_asuint.
//
// Conventions: right-handed world space, y up, metres; radiance in W m^-2 sr^-1 (linear RGB);
// time in seconds. Include "pdfsim/pdfsim.glsl", "pdfsim/pdfsim.hlsli" or <pdfsim/pdfsim.hpp>
// first (this file uses the pdfsim portable types, docs/portability.md).
#ifndef SCENE_LAYOUT_H
#define SCENE_LAYOUT_H

#ifndef PDFSIM_PLATFORM_H
#error "scene_layout.h: include pdfsim/pdfsim.glsl, pdfsim/pdfsim.hlsli or pdfsim/pdfsim.hpp first"
#endif

// A triangle-mesh vertex in world space at the current frame, with its previous-frame position
// (motion vectors: the G-buffer pass projects both). uv is the shape's surface parametrization
// (procedural materials are functions of it, so patterns move with their objects).
struct SceneVertex
{
    pdfsim_float4 position;       // xyz: world position (m); w: u texture coordinate
    pdfsim_float4 prev_position;  // xyz: world position in the previous frame (m); w: v texture coordinate
    pdfsim_float4 normal;         // xyz: unit shading normal (world); w: 0
    pdfsim_float4 tangent;        // xyz: unit tangent along +u (world); w: bitangent sign (+1 or -1)
};

// One triangle of the mesh: three indices into the vertex buffer and its material. The raster
// pass reads the material through gl_PrimitiveID / SV_PrimitiveID (the index buffer lists the
// triangles in this same order).
struct SceneTriangle
{
    pdfsim_uint4 data;  // x, y, z: vertex indices (counter-clockwise seen from the front); w: material index
};

// A triangle as the shadow-ray BVH stores it: positions inline (one fetch per triangle), in the
// BVH's leaf order. Current frame only (shadow rays are traced in the current frame).
struct SceneBvhTriangle
{
    pdfsim_float4 v0;  // xyz: vertex 0 (m); w: asfloat(index of this triangle in the SceneTriangle buffer)
    pdfsim_float4 v1;  // xyz: vertex 1 (m); w: 0
    pdfsim_float4 v2;  // xyz: vertex 2 (m); w: 0
};

// One node of the BVH (binary, depth-first order, node 0 is the root).
// Interior node (count == 0): its children are nodes `first` and `first + 1`.
// Leaf (count > 0): triangles [first, first + count) of the SceneBvhTriangle buffer.
struct SceneBvhNode
{
    pdfsim_float4 bounds_min;  // xyz: box minimum (m); w: asfloat(first)
    pdfsim_float4 bounds_max;  // xyz: box maximum (m); w: asfloat(count)
};

// A material: Lambert diffuse plus GGX specular (scene_brdf.h has the formulas and conventions),
// with optional procedural variation over the surface's uv.
struct SceneMaterial
{
    pdfsim_float4 albedo_roughness;  // xyz: base colour (linear RGB, [0, 1]); w: roughness (perceptual, [0, 1]; GGX alpha = roughness^2)
    pdfsim_float4 specular;          // x: metallic [0, 1]; y: dielectric F0 [0, 1] (0.04 typical); z: normal perturbation
                                     // amplitude [0, 1] (0 = off); w: normal perturbation frequency (bumps per uv unit)
    pdfsim_float4 checker_albedo_roughness;  // the checker's second cell: xyz base colour, w roughness
    pdfsim_float4 checker;           // x: checker cells per uv unit (0 = off); y, z, w: 0
};

// A one-sided rectangular area light at the current and the previous frame. Its points are
// corner + s * edge_u + t * edge_v for (s, t) in [0, 1]^2; it emits on the side of
// normalize(cross(edge_u, edge_v)) only.
struct SceneRectLight
{
    pdfsim_float4 corner;       // xyz: corner (m); w: area (m^2)
    pdfsim_float4 edge_u;       // xyz: first edge (m); w: 0
    pdfsim_float4 edge_v;       // xyz: second edge (m); w: 0
    pdfsim_float4 prev_corner;  // the same three at the previous frame
    pdfsim_float4 prev_edge_u;
    pdfsim_float4 prev_edge_v;
    pdfsim_float4 radiance;     // xyz: emitted radiance (W m^-2 sr^-1, linear RGB); w: 0
    pdfsim_uint4 vpls;          // x: first VPL index; y: VPL count; z, w: 0
};

// A virtual point light: a fixed point (s, t) on one rect light, standing for an equal share
// (area / count) of it. Its position follows the light's pose (scene_lights.h).
struct SceneVpl
{
    pdfsim_float s;     // position on the light along edge_u, [0, 1]
    pdfsim_float t;     // position on the light along edge_v, [0, 1]
    pdfsim_uint light;  // index into the SceneRectLight buffer
    pdfsim_float pmf;   // probability that the alias table picks this VPL (power_i / total power)
};

// One bin of the alias table over the VPLs (Walker/Vose): bin i keeps VPL i with probability
// `keep`, otherwise gives VPL `alias`.
struct SceneAliasEntry
{
    pdfsim_float keep;   // [0, 1]
    pdfsim_uint alias;   // VPL index
};

// One entry of a presampled light tile (--light-tiles, scene_lights.h "Light tiles"): a VPL drawn
// from the alias table, with a copy of its data, so the initial pass reads the tile's contiguous
// entries instead of two random addresses (alias bin, VPL) per candidate.
struct SceneLightTileEntry
{
    SceneVpl vpl;     // a copy of g_vpls[id]; vpl.pmf is the probability of this draw (the candidate's source pmf)
    pdfsim_uint id;   // the VPL index (light_id)
};

#endif  // SCENE_LAYOUT_H
