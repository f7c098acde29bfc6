// pdfsim/bridge.h - what the engine must provide before it includes the resampling stages.
//
// The stages (initial_sampling.h, temporal_resampling.h, spatial_resampling.h) call the engine
// only through the functions declared here. The engine defines, *before* including
// pdfsim/stages.h (or a single stage file):
//   1. a struct named PdfsimBridgeSurface with whatever it needs to evaluate lighting at a
//      pixel (position, normal, material, view direction ...);
//   2. the macro PDFSIM_BRIDGE_SURFACE_DEFINED;
// and defines the bodies of every function below, before or after the include. A missing body
// is an error that names the function: a link error in C++, "No function definition (body)
// found" in glslang. The engine implements the RTXDI-style split: pdfsim_ for what the SDK
// owns, pdfsim_bridge_ for what the engine owns. Complete bridges, each one portable text that
// compiles as GLSL and as HLSL: tests/gpu_parity/parity_bridge_bodies.h (an analytic G-buffer and
// two lights; struct in parity_bridge.h, entry points parity.comp and parity.hlsl) and the Vulkan
// sample's integration_samples/vulkan_gbuffer/shaders/sample_bridge.h (a rasterized G-buffer,
// VPLs, BVH shadow rays; buffers in bridge.glsl and bridge.hlsl). docs/integration.md walks
// through one frame.
//
// Option PDFSIM_BRIDGE_PACKED_LOBES (define it to 1 before the include; default 0, unset): the
// spatial pass reads each neighbour's lobe as the 4-byte packed state the temporal pass wrote
// (pdfsim_bridge_load_packed_lobe_state instead of pdfsim_bridge_load_lobe_state) and takes its
// comparison lobe straight from the bits (pdfsim_comparison_lobe_unpack: an octahedral decode
// and one exp, no unpacking, fitting or smoothing per neighbour). The acceptance weights then
// equal the unpacked path's within float rounding of that decode (docs/math.md s.7, "the
// spatial stage on the packed lobes"), and bit for bit where no lobe is read. An engine that
// stores PdfsimPackedLobeState (the default layout) wants it; one that keeps float states or the
// 8-byte layout leaves it unset.
#ifndef PDFSIM_BRIDGE_H
#define PDFSIM_BRIDGE_H
#include "heuristics.h"
#include "reservoir.h"

#ifndef PDFSIM_BRIDGE_PACKED_LOBES
#define PDFSIM_BRIDGE_PACKED_LOBES 0
#endif

#ifndef PDFSIM_BRIDGE_SURFACE_DEFINED
#error "pdfsim: define struct PdfsimBridgeSurface and #define PDFSIM_BRIDGE_SURFACE_DEFINED before including the pdfsim resampling stages (see pdfsim/bridge.h)"
#endif

// Loads the surface seen through `pixel` in the current (previous_frame = false) or previous
// frame's G-buffer. Returns false for sky, pixels outside the viewport or missing history; the
// stage then skips the pixel. Must be cheap: the spatial pass calls it twice per neighbour.
pdfsim_bool pdfsim_bridge_load_surface(pdfsim_int2 pixel, pdfsim_bool previous_frame, PDFSIM_OUT(PdfsimBridgeSurface) surface);

// The heuristics' view of a surface (normal, linear depth, roughness, albedo luminance).
PdfsimSurfaceInfo pdfsim_bridge_surface_info(PdfsimBridgeSurface surface);

// Draws one initial candidate from the engine's source distribution with the uniform numbers
// u in [0, 1)^3: writes the light index, the position on the light in [0, 1]^2 and source_pdf,
// the candidate's density in the same measure as the target function (so target / source_pdf
// is its RIS weight). Returns false when there is no light to sample.
pdfsim_bool pdfsim_bridge_sample_light(PdfsimBridgeSurface surface, pdfsim_float3 u, PDFSIM_OUT(pdfsim_uint) light_id,
                                       PDFSIM_OUT(pdfsim_float2) light_uv, PDFSIM_OUT(pdfsim_float) source_pdf);

// The target function p^ >= 0 of a light sample at a surface, without visibility (e.g. the
// luminance of BSDF * emitted radiance * geometry term). previous_frame selects the light's
// pose of the previous frame (temporal MIS evaluates the history's own target with it).
pdfsim_float pdfsim_bridge_target(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                  pdfsim_bool previous_frame);

// The vector from the surface to the light sample's point (not normalized: its length is the
// connection length, scene units), with the light's current or previous-frame pose.
pdfsim_float3 pdfsim_bridge_sample_vector(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                          pdfsim_bool previous_frame);

// One shadow ray from the surface to the light sample in the current frame: true when unoccluded.
pdfsim_bool pdfsim_bridge_visible(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv);

// A shadow ray for the bias correction's MIS weights (PdfsimParams.bias_correction = RAY_TRACED):
// true when the light sample is unoccluded from the surface. previous_frame = true: the surface is
// from the previous frame's G-buffer and the light in its previous pose; trace against the previous
// frame's geometry where the engine keeps it, else the current one (then occluders that moved
// between the frames bias the temporal weights there). Contract: it may be cheaper and coarser
// than pdfsim_bridge_visible (skip alpha testing or small occluders, a simpler acceleration
// structure, a shorter ray) but must be *conservative*: it may return true where
// pdfsim_bridge_visible returns false, never false where it returns true. The price of a false
// "visible": at that sample the correction is lost (the weights count an input that cannot produce
// the sample: the darkening of uncorrected pairwise MIS, there only) and an occluded sample may
// keep W > 0 (light leaks at 1 ray per pixel). A false "occluded" would brighten or drop light, so
// it is not allowed. Returning pdfsim_bridge_visible's answer is always correct.
pdfsim_bool pdfsim_bridge_visible_conservative(PdfsimBridgeSurface surface, pdfsim_uint light_id, pdfsim_float2 light_uv,
                                               pdfsim_bool previous_frame);

// The spatial pass's inputs at another pixel of the current frame: the reservoir after temporal
// resampling and the pixel's mean-direction state. Return false when unavailable.
pdfsim_bool pdfsim_bridge_load_reservoir(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir);
#if PDFSIM_BRIDGE_PACKED_LOBES
// With PDFSIM_BRIDGE_PACKED_LOBES = 1, in place of pdfsim_bridge_load_lobe_state: the lobe state at
// another pixel of the current frame as stored, the 4-byte PdfsimPackedLobeState that
// pdfsim_lobe_state_pack(state, PdfsimParams.vmf_alpha) wrote (the same alpha as the spatial
// pass's params: the sharpness code depends on it). Return false when unavailable (the neighbour
// is then compared as a reset state, as on the unpacked path). Any bit pattern is valid input.
pdfsim_bool pdfsim_bridge_load_packed_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimPackedLobeState) lobe);
#else
// Without PDFSIM_BRIDGE_PACKED_LOBES: the mean-direction state at another pixel of the current
// frame (e.g. pdfsim_lobe_state_unpack of the stored bits). Return false when unavailable (read as
// pdfsim_lobe_state_reset). The spatial pass sanitizes it and fits its comparison lobe.
pdfsim_bool pdfsim_bridge_load_lobe_state(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimLobeState) lobe);
#endif

// The motion of the surface point seen through `pixel` (its centre) back to the previous frame,
// as the engine's G-buffer pass writes it for TAA or upscaling:
//   xy: its screen position in the previous frame minus its position now, in pixels, on the
//       same axes as `pixel` (x grows with the column index, y with the row index), so the point
//       lay at (pixel + 0.5 + xy) last frame, pixel centres at +0.5. An engine that stores the
//       opposite sign (current minus previous) or UV units negates or scales it here.
//   z:  its linear depth (PdfsimSurfaceInfo.linear_depth, same units) in the previous frame
//       minus its linear depth now: > 0 when the camera moved towards it.
// (0, 0, 0) for a static camera and scene. The temporal pass calls it once per pixel; a
// non-finite value means "no history" for that pixel.
pdfsim_float3 pdfsim_bridge_motion_vector(pdfsim_int2 pixel, PdfsimBridgeSurface surface);

// The temporal pass's history at a pixel of the PREVIOUS frame: the final reservoir that frame
// produced there (after spatial resampling) and the lobe state its temporal pass wrote. Return
// false when unavailable (not written, outside the viewport). Called at most once per pixel, at
// the pixel the reprojection chose; the previous surface itself comes from
// pdfsim_bridge_load_surface(pixel, true, ...).
pdfsim_bool pdfsim_bridge_load_history(pdfsim_int2 pixel, PDFSIM_OUT(PdfsimReservoir) reservoir,
                                       PDFSIM_OUT(PdfsimLobeState) lobe);

#endif  // PDFSIM_BRIDGE_H
