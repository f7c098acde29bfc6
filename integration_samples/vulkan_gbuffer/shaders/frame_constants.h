// frame_constants.h - the renderer's per-frame constants and the descriptor bindings, one
// definition for GLSL, HLSL and the C++ host (renderer.cpp uploads a VgbFrameConstants as it is).
// Include pdfsim's entry header first (pdfsim.glsl / pdfsim.hlsli / pdfsim.hpp).
// Layout: PdfsimParams (a multiple of 16 bytes, see pdfsim/params.h) then 4-component vectors
// only, so std430 and C++ agree with no padding rules involved.
#ifndef VGB_FRAME_CONSTANTS_H
#define VGB_FRAME_CONSTANTS_H

// Every pass uses the same descriptor set layout (set 0, storage buffers only, all stages):
// one layout keeps the host simple, and a pass simply ignores the bindings it does not read.
// The G-buffer, lobe and reservoir bindings are slots of pdfsim::FrameContext (renderer.cpp,
// Renderer::bound): the host keeps one descriptor set per FrameContext binding set and binds
// this frame's. VGB_B_FRAME is a dynamic storage buffer: each pass sees its own block.
#define VGB_B_FRAME 0            // VgbFrameConstants[1]
#define VGB_B_VERTICES 1         // SceneVertex[]
#define VGB_B_TRIANGLES 2        // SceneTriangle[]
#define VGB_B_BVH_NODES 3        // SceneBvhNode[]
#define VGB_B_BVH_TRIANGLES 4    // SceneBvhTriangle[]
#define VGB_B_MATERIALS 5        // SceneMaterial[]
#define VGB_B_LIGHTS 6           // SceneRectLight[]
#define VGB_B_VPLS 7             // SceneVpl[]
#define VGB_B_ALIAS 8            // SceneAliasEntry[]
// The G-buffer planes (gbuffer_layout.h) have one buffer each, so no binding exceeds the 128 MiB
// storage-buffer range of lavapipe even at 1920 x 1080 (5 planes in one buffer would be 166 MB).
#define VGB_B_GBUFFER 9          // 9 .. 13: float4[pixels] per plane, this frame's G-buffer
#define VGB_B_GBUFFER_PREV 14    // 14 .. 18: the previous frame's planes
#define VGB_B_INITIAL 19         // PdfsimPackedReservoir[pixels]: initial sampling's reservoir
#define VGB_B_ESTIMATOR 20       // float4[pixels]: initial sampling's estimator sample (xyz dir, w weight)
#define VGB_B_TEMPORAL 21        // PdfsimPackedReservoir[pixels]: after temporal resampling (spatial input; the reservoir slot that is not the history)
#define VGB_B_LOBES 22           // PdfsimPackedLobeState[pixels]: this frame's lobe states
#define VGB_B_LOBES_PREV 23      // PdfsimPackedLobeState[pixels]: the previous frame's
#define VGB_B_RESERVOIRS 24      // PdfsimPackedReservoir[pixels]: this frame's final reservoirs (shading, next history)
#define VGB_B_RESERVOIRS_PREV 25 // PdfsimPackedReservoir[pixels]: the previous frame's (temporal history; the same slot as VGB_B_RESERVOIRS, read before the spatial pass overwrites it)
#define VGB_B_BEAUTY 26          // float4[pixels]: linear radiance (W m^-2 sr^-1), a = 1
#define VGB_B_DEBUG 27           // float4[VGB_DEBUG_PLANES * pixels]: debug views (VGB_DEBUG_*)
#define VGB_B_REFERENCE 28       // float4[2 * pixels]: reference sums (rgb, count) and (lum^2, 0, 0, 0)
#define VGB_B_LIGHT_TILES 29     // SceneLightTileEntry[tiles * tile size]: this frame's presampled light tiles (--light-tiles; 1 entry when off)
#define VGB_BINDING_COUNT 30
// The ray-query build (VGB_RAY_QUERY, --shadow-rays ray-query) adds one binding after the buffers:
#define VGB_B_TLAS 30            // acceleration structure: the BVH's triangles, one instance (acceleration_structure.hpp)
// Candidates one ray query visits at most: each is a hit except the origin's own triangle (seen
// once, or a few times where an implementation repeats a candidate), so 64 is never reached; it
// bounds the loop, and reaching it reports the segment occluded (as SCENE_BVH_MAX_STEPS).
#define VGB_RAY_QUERY_MAX_CANDIDATES 64u

// Debug planes (VGB_B_DEBUG, plane * pixels + pixel):
//   plane 0: lobe axis xyz (unit, 0 when empty), w: vMF sharpness
//   plane 1: x: mean acceptance weight of the visited spatial neighbours (-1: none visited),
//            y: rejected-neighbour count (visited minus used), z: final reservoir M, w: shadow rays traced
//   plane 2: x: age = frames since the pixel's history began (1 = this frame: first frame,
//            disocclusion or rejected reprojection; 0 = sky), counted by the sample itself
//            (planes 3, 4) because the lobe count is not an age: it restarts at a lobe's first
//            visible sample and the moving-light and visibility-change reductions shorten it;
//            y: the stored lobe state's count after the temporal pass (whole frames); z, w: 0
//   planes 3, 4: x: the age, written by the temporal pass into plane 3 + (frame_index & 1) and
//            read from the other one at the reprojected previous pixel (two planes, so no
//            invocation reads what another one writes in the same pass); y, z, w: 0
#define VGB_DEBUG_PLANES 5

// Largest reference batch per dispatch (the host splits the samples into batches of at most
// this, run.cpp): bounds the shader loop and keeps one dispatch well under a second on lavapipe
// at 640x360.
#define VGB_MAX_REFERENCE_BATCH 256u

// Random stream of the error trace's reference (--trace-reference; PDFSIM_RNG_STREAM_USER + it):
// one fixed stream, above every --reference stream (0 .. 0xffff), independent of --seed and of
// the frame, so the trace's reference noise is the same for every seed, method and frame (two
// frames with the same primary hits get the same reference: the flicker and change masks compare
// geometry and lighting, not reference noise).
#define VGB_TRACE_REFERENCE_STREAM 65536u

// Presampled light tiles (--light-tiles, scene_lights.h "Light tiles"): the presampling pass's
// random stream (PDFSIM_RNG_STREAM_USER + it, above the trace's), so a tile's draws never share
// numbers with a pixel's own streams.
#define VGB_LIGHT_TILE_STREAM 65537u
// The tile chooser's stream (one tile per block of pixels per frame): a hash of (block, frame).
#define VGB_LIGHT_TILE_CHOICE_STREAM 65538u
// Pixels per side of the block that shares one tile in a frame [chosen here: the compute
// workgroup, 8 x 8, so one workgroup reads one tile; Wyman and Panteleev 2021 share a tile per
// screen tile for the same reason].
#define VGB_LIGHT_TILE_BLOCK 8u

struct VgbFrameConstants
{
    PdfsimParams params;            // the SDK's parameters of this pass (FrameContext::params); frame_index = seed * 0x9E3779B9 + frame
    pdfsim_float4 view_proj[4];     // columns of clip-from-world (Vulkan clip space: y down, depth 0..1)
    pdfsim_float4 prev_view_proj[4];  // the previous frame's (motion vectors, frame 0: equal)
    pdfsim_float4 camera_position;  // xyz: eye (m); w: 0
    pdfsim_float4 prev_camera_position;
    pdfsim_uint4 sizes;             // x: width, y: height (pixels); z: VPL count; w: rect light count
    pdfsim_uint4 modes;             // x: final-ray quarters 0..4 (--rpp 1 -> 0 ... 2 -> 4); y: adaptive;
                                    // z: final-visibility write-back; w: visibility inside every target (--no-visibility-reuse)
    pdfsim_uint4 reference;         // x: first reference sample index, y: samples in this dispatch (--reference);
                                    // z: 1 when a previous frame exists (temporal history valid);
                                    // w: the reference's random stream (above PDFSIM_RNG_STREAM_USER)
    pdfsim_uint4 options;           // x: 1 = the spatial pass compares the previous frame's lobe states
                                    // (VGB_B_LOBES_PREV; FrameContext SpatialLobes::previous_frame,
                                    // --spatial-lobes previous), 0 = this frame's (VGB_B_LOBES);
                                    // y: presampled light tiles (--light-tiles; 0 = off: the initial pass
                                    // samples the alias table itself); z: entries per tile; w: 0
};

#endif  // VGB_FRAME_CONSTANTS_H
