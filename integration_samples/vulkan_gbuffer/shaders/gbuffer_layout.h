// gbuffer_layout.h - what the G-buffer pass writes per pixel and how the compute passes read it.
// The raster pass renders VGB_GBUFFER_PLANES RGBA32F colour targets (plus a D32 depth target);
// the host copies each target into its own storage buffer (float4[pixels], index y * width + x,
// top row first; bindings VGB_B_GBUFFER + p), so every compute pass reads plain buffers in GLSL
// and HLSL alike. Planes:
//   0: world position xyz (m); w: linear view depth (m) along the camera's forward axis, 0 = sky
//   1: shading normal xyz (unit, facing the camera, procedural perturbation applied); w: roughness
//   2: base colour rgb (procedural checker applied); w: metallic
//   3: xy: motion (pixels): the previous frame saw this surface point at pixel + xy; z: F0;
//      w: its linear depth in the previous frame minus now (m)
//   4: geometric normal xyz (unit, facing the camera; shadow-ray offsets); w: material index
#ifndef VGB_GBUFFER_LAYOUT_H
#define VGB_GBUFFER_LAYOUT_H
#define VGB_GBUFFER_PLANES 5
#endif
