// passes.h - the sample's compute passes, one function per pass, one text for GLSL and HLSL
// (compute.comp / compute.hlsl select one with VGB_PASS and call it per pixel). Include after
// bridge.glsl / bridge.hlsl. Each pass reads what the previous one wrote (renderer.cpp puts a
// barrier between them); buffers are VGB_B_* of frame_constants.h.
#ifndef VGB_PASSES_H
#define VGB_PASSES_H

#define VGB_PASS_INITIAL 1
#define VGB_PASS_TEMPORAL 2
#define VGB_PASS_SPATIAL 3
#define VGB_PASS_SHADE 4
#define VGB_PASS_REFERENCE 5
#define VGB_PASS_PRESAMPLE 6

// VGB_MAX_REFERENCE_BATCH (frame_constants.h) bounds the reference loop.
// A pixel whose lobe history is shorter than this many frames counts as "short history" for
// --adaptive (the talk's adaptive mode gives such pixels the final ray first) [chosen here:
// a quarter of the estimator cap's default 20].
#define VGB_SHORT_HISTORY_FRAMES 5.0f

// Debug plane holding the pixel ages this frame writes (previous = false) or last frame wrote
// (frame_constants.h, planes 3 and 4).
pdfsim_uint vgb_age_plane(pdfsim_bool previous)
{
    return 3u + ((g_frame[0].params.frame_index + (previous ? 1u : 0u)) & 1u);
}

void vgb_add_rays(pdfsim_uint i, pdfsim_uint rays)
{
    pdfsim_uint n = vgb_pixel_count();
    pdfsim_float4 d = g_debug[n + i];
    d.w = d.w + pdfsim_float(rays);
    g_debug[n + i] = d;
}

// 1. Initial candidates: RIS over M candidates with visibility reuse (pdfsim_initial_sampling).
void vgb_pass_initial(pdfsim_uint2 pixel)
{
    pdfsim_uint i = vgb_pixel_index(pixel);
    pdfsim_uint n = vgb_pixel_count();
    PdfsimBridgeSurface s;
    g_debug[n + i] = pdfsim_float4(-1.0f, 0.0f, 0.0f, 0.0f);
    if (!pdfsim_bridge_load_surface(pdfsim_int2(pixel), false, s))
    {
        g_initial[i] = pdfsim_reservoir_pack(pdfsim_reservoir_empty());
        g_estimator[i] = pdfsim_float4(0.0f, 0.0f, 0.0f, 0.0f);
        return;
    }
    g_vgb_rays = 0u;
    // Presampled light tiles (--light-tiles): the 8 x 8 block draws its candidates from one tile,
    // picked afresh every frame by its own stream (independent of the candidates' numbers).
    pdfsim_uint tiles = g_frame[0].options.y;
    if (tiles > 0u)
    {
        PdfsimRng pick = pdfsim_rng_init(pixel / VGB_LIGHT_TILE_BLOCK, g_frame[0].params.frame_index,
                                         PDFSIM_RNG_STREAM_USER + VGB_LIGHT_TILE_CHOICE_STREAM);
        g_vgb_light_tile = scene_light_tile_pick(pdfsim_rng_next(pick), tiles);
    }
    PdfsimInitialResult r = pdfsim_initial_sampling(s, pixel, g_frame[0].params);
    g_initial[i] = pdfsim_reservoir_pack(r.reservoir);
    g_estimator[i] = pdfsim_float4(r.estimator_dir.x, r.estimator_dir.y, r.estimator_dir.z, r.estimator_weight);
    vgb_add_rays(i, g_vgb_rays);
}

// 2. Temporal: pdfsim_temporal_resampling finds the history itself (motion vector, previous
// G-buffer, previous reservoirs and lobes through the bridge), rejects disocclusions, caps M and
// advances the estimator.
void vgb_pass_temporal(pdfsim_uint2 pixel)
{
    pdfsim_uint i = vgb_pixel_index(pixel);
    pdfsim_uint n = vgb_pixel_count();
    PdfsimBridgeSurface s;
    if (!pdfsim_bridge_load_surface(pdfsim_int2(pixel), false, s))
    {
        g_temporal[i] = pdfsim_reservoir_pack(pdfsim_reservoir_empty());
        g_lobes[i] = vgb_lobe_pack(pdfsim_lobe_state_reset());
        g_debug[vgb_age_plane(false) * n + i] = pdfsim_float4(0.0f, 0.0f, 0.0f, 0.0f);
        return;
    }
    PdfsimTemporalInput h;
    h.history_valid = g_frame[0].reference.z != 0u;  // no previous frame yet: every pixel restarts
    pdfsim_float4 e = g_estimator[i];
    h.estimator_dir = pdfsim_float3(e.x, e.y, e.z);
    h.estimator_weight = e.w;
    g_vgb_rays = 0u;
    PdfsimTemporalResult r = pdfsim_temporal_resampling(pdfsim_reservoir_unpack(g_initial[i]), s, h, pixel, g_frame[0].params);
    g_temporal[i] = pdfsim_reservoir_pack(r.reservoir);
    g_lobes[i] = vgb_lobe_pack(r.lobe);
    vgb_add_rays(i, g_vgb_rays);
    // The pixel's age (debug planes 2..4): 1 where no history was merged, else the previous
    // pixel's plus one (saturating far above the trace's 16 bins).
    pdfsim_float age = 1.0f;
    if (!r.disoccluded && r.previous_pixel.x >= 0 && r.previous_pixel.y >= 0 && pdfsim_uint(r.previous_pixel.x) < vgb_width() &&
        pdfsim_uint(r.previous_pixel.y) < vgb_height())
        age = min(g_debug[vgb_age_plane(true) * n + vgb_pixel_index(pdfsim_uint2(r.previous_pixel))].x, 65535.0f) + 1.0f;
    g_debug[vgb_age_plane(false) * n + i] = pdfsim_float4(age, 0.0f, 0.0f, 0.0f);
}

// 3. Spatial: k neighbours under the heuristic (pdfsim_spatial_resampling). Debug plane 1 gets
// the mean acceptance weight over the k neighbour slots (off-screen and sky slots count 0) and
// the number of slots not used (rejected, off-screen or sky).
void vgb_pass_spatial(pdfsim_uint2 pixel)
{
    pdfsim_uint i = vgb_pixel_index(pixel);
    pdfsim_uint n = vgb_pixel_count();
    PdfsimBridgeSurface s;
    if (!pdfsim_bridge_load_surface(pdfsim_int2(pixel), false, s))
    {
        g_reservoirs[i] = pdfsim_reservoir_pack(pdfsim_reservoir_empty());
        return;
    }
    g_vgb_rays = 0u;
    // The pixel's own lobe state as stored, decoded like its neighbours' (PDFSIM_BRIDGE_PACKED_LOBES),
    // from the same slot as theirs (vgb_spatial_lobe: this frame's or the previous frame's).
    PdfsimSpatialResult r =
        pdfsim_spatial_resampling_packed(pdfsim_reservoir_unpack(g_temporal[i]), s, vgb_spatial_lobe(i), pixel, g_frame[0].params);
    g_reservoirs[i] = pdfsim_reservoir_pack(r.reservoir);
    pdfsim_uint k = min(g_frame[0].params.spatial_samples, PDFSIM_MAX_SPATIAL_SAMPLES);
    pdfsim_float4 d = g_debug[n + i];
    d.x = k > 0u ? r.acceptance_sum / pdfsim_float(k) : -1.0f;
    d.y = pdfsim_float(k - min(r.neighbors_used, k));
    d.w = d.w + pdfsim_float(g_vgb_rays);
    g_debug[n + i] = d;
}

// Which pixels trace the final shadow ray at --rpp 1 + q/4: a 2x2 Bayer order (0 2 / 3 1)
// rotated by one every frame, so exactly q of every aligned 2x2 block trace it and every pixel
// gets it q frames out of 4.
pdfsim_bool vgb_final_ray_mask(pdfsim_uint2 pixel, pdfsim_uint quarters, pdfsim_uint frame)
{
    pdfsim_uint cell = (pixel.x & 1u) + 2u * (pixel.y & 1u);
    pdfsim_uint bayer = cell == 0u ? 0u : (cell == 1u ? 2u : (cell == 2u ? 3u : 1u));
    return ((bayer + frame) & 3u) < quarters;
}

// 4. Shade: f L W of the final reservoir, the final shadow ray where the mask (or --adaptive)
// says, optional write-back of that visibility, and the debug views.
void vgb_pass_shade(pdfsim_uint2 pixel)
{
    pdfsim_uint i = vgb_pixel_index(pixel);
    pdfsim_uint n = vgb_pixel_count();
    PdfsimBridgeSurface s;
    PdfsimLobeState lobe = vgb_lobe_unpack(g_lobes[i]);
    PdfsimVmf vmf = pdfsim_lobe_state_to_vmf(lobe);
    pdfsim_bool has_lobe = dot(lobe.mean, lobe.mean) > 0.0f;
    g_debug[i] = has_lobe ? pdfsim_float4(vmf.axis.x, vmf.axis.y, vmf.axis.z, vmf.sharpness) : pdfsim_float4(0.0f, 0.0f, 0.0f, 0.0f);
    // The spatial pass does not change g_lobes: this is the state the temporal pass stored.
    pdfsim_float age = g_debug[vgb_age_plane(false) * n + i].x;
    g_debug[2u * n + i] = pdfsim_float4(age, lobe.count, 0.0f, 0.0f);
    if (!pdfsim_bridge_load_surface(pdfsim_int2(pixel), false, s))
    {
        g_beauty[i] = pdfsim_float4(0.0f, 0.0f, 0.0f, 1.0f);
        return;
    }
    PdfsimReservoir r = pdfsim_reservoir_unpack(g_reservoirs[i]);
    pdfsim_float3 radiance = pdfsim_float3(0.0f, 0.0f, 0.0f);
    g_vgb_rays = 0u;
    if (pdfsim_reservoir_has_sample(r))
    {
        radiance = vgb_contribution(s, r.light_id, false) * r.W;
        pdfsim_bool traced = vgb_final_ray_mask(pixel, g_frame[0].modes.x, g_frame[0].params.frame_index);
        if (g_frame[0].modes.y != 0u && lobe.count < VGB_SHORT_HISTORY_FRAMES) traced = true;
        if (traced && !pdfsim_bridge_visible(s, r.light_id, r.light_uv))
        {
            radiance = pdfsim_float3(0.0f, 0.0f, 0.0f);
            if (g_frame[0].modes.z != 0u)
            {
                r.W = 0.0f;  // the next frame's history remembers the occlusion
                g_reservoirs[i] = pdfsim_reservoir_pack(r);
            }
        }
    }
    if (!pdfsim_is_finite3(radiance)) radiance = pdfsim_float3(0.0f, 0.0f, 0.0f);
    g_beauty[i] = pdfsim_float4(radiance.x, radiance.y, radiance.z, 1.0f);
    pdfsim_float4 d = g_debug[n + i];
    d.z = r.M;
    d.w = d.w + pdfsim_float(g_vgb_rays);
    g_debug[n + i] = d;
}

// 5. Reference: independent light samples (alias table by power) with full visibility and no
// reuse, at this frame's primary hits. Adds sum(f L V / pmf) (rgb), the sample count, and
// sum(luminance^2) for the standard error. Samples reference.x .. reference.x + reference.y - 1
// use their own random stream, so batches never repeat a sample; the stream is
// PDFSIM_RNG_STREAM_USER + reference.w (the host's choice: per seed and frame for --reference,
// VGB_TRACE_REFERENCE_STREAM for the error trace).
void vgb_pass_reference(pdfsim_uint2 pixel)
{
    pdfsim_uint i = vgb_pixel_index(pixel);
    pdfsim_uint n = vgb_pixel_count();
    PdfsimBridgeSurface s;
    pdfsim_float4 sum = g_reference[i];
    pdfsim_float4 sum2 = g_reference[n + i];
    pdfsim_uint batch = min(g_frame[0].reference.y, VGB_MAX_REFERENCE_BATCH);
    pdfsim_bool hit = pdfsim_bridge_load_surface(pdfsim_int2(pixel), false, s);
    for (pdfsim_uint k = 0u; k < VGB_MAX_REFERENCE_BATCH; ++k)
    {
        if (k >= batch) break;
        pdfsim_float3 c = pdfsim_float3(0.0f, 0.0f, 0.0f);
        if (hit)
        {
            PdfsimRng rng = pdfsim_rng_init(pixel, g_frame[0].reference.x + k, PDFSIM_RNG_STREAM_USER + g_frame[0].reference.w);
            pdfsim_float u0 = pdfsim_rng_next(rng);
            pdfsim_float u1 = pdfsim_rng_next(rng);
            pdfsim_uint id;
            pdfsim_float2 uv;
            pdfsim_float pmf;
            if (pdfsim_bridge_sample_light(s, pdfsim_float3(u0, u1, 0.0f), id, uv, pmf) && pmf > 0.0f)
            {
                c = vgb_contribution(s, id, false);
                if (pdfsim_luminance(c) > 0.0f && pdfsim_bridge_visible(s, id, uv)) c = c / pmf;
                else c = pdfsim_float3(0.0f, 0.0f, 0.0f);
            }
        }
        pdfsim_float l = pdfsim_luminance(c);
        sum = sum + pdfsim_float4(c.x, c.y, c.z, 1.0f);
        sum2.x = sum2.x + l * l;
    }
    g_reference[i] = sum;
    g_reference[n + i] = sum2;
}

// 6. Presampling (--light-tiles, before the initial pass): entry `at.x` of tile `at.y` becomes a
// fresh alias-table draw with its VPL's data (scene_lights.h "Light tiles"), from its own stream
// (VGB_LIGHT_TILE_STREAM: no pixel's stream repeats it). Dispatched over (tile size, tiles).
void vgb_pass_presample(pdfsim_uint2 at)
{
    pdfsim_uint tiles = g_frame[0].options.y;
    pdfsim_uint size = g_frame[0].options.z;
    pdfsim_uint count = g_frame[0].sizes.z;
    if (at.x >= size || at.y >= tiles || count == 0u) return;
    PdfsimRng rng = pdfsim_rng_init(at, g_frame[0].params.frame_index, PDFSIM_RNG_STREAM_USER + VGB_LIGHT_TILE_STREAM);
    pdfsim_float u0 = pdfsim_rng_next(rng);
    pdfsim_float u1 = pdfsim_rng_next(rng);
    SceneLightTileEntry e;
    e.id = min(vgb_alias_draw(u0, u1), count - 1u);
    e.vpl = g_vpls[e.id];
    g_light_tiles[at.y * size + at.x] = e;
}

#endif  // VGB_PASSES_H
