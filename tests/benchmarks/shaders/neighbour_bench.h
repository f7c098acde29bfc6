// tests/benchmarks/shaders/neighbour_bench.h - the per-pixel body of the neighbour-rejection
// benchmark, written once in pdfsim's portable subset (GLSL, HLSL and C++ compile this text).
//
// For every pixel it visits BENCH_NEIGHBOURS neighbours on the golden-angle spiral of
// pdfsim_spatial_offset (radius p.spatial_radius, per-pixel rotation from the spatial random
// stream, neighbours outside the viewport skipped, as pdfsim_spatial_resampling does) and sums
// their acceptance weights under one of three variants:
//   BENCH_VARIANT_GEOMETRIC   pdfsim_accept_geometric on decoded G-buffer texels (16 B each)
//   BENCH_VARIANT_SIMILARITY  pdfsim_comparison_lobe_unpack of the 4-byte lobe states (the lobe
//                             the comparison needs, stored as such) and
//                             pdfsim_comparison_acceptance (S^beta); the pixel's own lobe once
//   BENCH_VARIANT_HYBRID      pdfsim_acceptance_with_lobes (p.heuristic, normally HYBRID) on both;
//                             the neighbour's G-buffer texel is loaded only where the blend factor
//                             (from the packed counts) is below 1, since only then is the
//                             geometric test run
// Only the data a variant needs is loaded; the shaders pass the variant as a compile-time
// constant, so the other branches are dead code for the driver's compiler.
//
// The including file defines, before including this one:
//   pdfsim_uint4 bench_load_gbuffer(pdfsim_uint index)  G-buffer texel (layout below)
//   pdfsim_uint bench_load_lobe(pdfsim_uint index)      PdfsimPackedLobeState.data
#ifndef PDFSIM_BENCH_NEIGHBOUR_H
#define PDFSIM_BENCH_NEIGHBOUR_H

// pdfsim_spatial_offset lives in the spatial stage, which needs an engine bridge. This kernel
// calls no stage, so a placeholder surface is enough: the bridge functions are declared by
// bridge.h and never called (glslang and C++ need bodies only for functions that are used).
struct PdfsimBridgeSurface
{
    pdfsim_uint unused;
};
#define PDFSIM_BRIDGE_SURFACE_DEFINED 1
#include "pdfsim/spatial_resampling.h"

PDFSIM_CONST pdfsim_uint BENCH_VARIANT_GEOMETRIC = 0u;
PDFSIM_CONST pdfsim_uint BENCH_VARIANT_SIMILARITY = 1u;
PDFSIM_CONST pdfsim_uint BENCH_VARIANT_HYBRID = 2u;
PDFSIM_CONST pdfsim_uint BENCH_NEIGHBOURS = 8u;

// G-buffer texel, 16 bytes: x = shading normal (pdfsim_pack_oct, 2 x 16 bits), y = linear
// depth (float bits; 0 = sky, which the geometric test rejects), z = linear roughness (float
// bits), w = albedo luminance (float bits).
PDFSIM_FUNC PdfsimSurfaceInfo bench_decode_surface(pdfsim_uint4 g)
{
    PdfsimSurfaceInfo s;
    s.normal = pdfsim_unpack_oct(g.x, 16u);
    s.linear_depth = pdfsim_asfloat(g.y);
    s.roughness = pdfsim_asfloat(g.z);
    s.albedo_luminance = pdfsim_asfloat(g.w);
    return s;
}

PDFSIM_FUNC PdfsimSurfaceInfo bench_load_surface(pdfsim_uint index)
{
    return bench_decode_surface(bench_load_gbuffer(index));
}

PDFSIM_FUNC PdfsimPackedLobeState bench_load_packed_lobe(pdfsim_uint index)
{
    PdfsimPackedLobeState packed;
    packed.data = bench_load_lobe(index);
    return packed;
}

// Sum of the acceptance weights of the pixel's neighbours, in [0, BENCH_NEIGHBOURS].
// `pixel` must be inside p.viewport_width x p.viewport_height.
PDFSIM_FUNC pdfsim_float bench_pixel(pdfsim_uint2 pixel, PdfsimParams p, pdfsim_uint variant)
{
    pdfsim_uint w = p.viewport_width;
    pdfsim_uint h = p.viewport_height;
    pdfsim_uint index = pixel.y * w + pixel.x;
    PdfsimRng rng = pdfsim_rng_init(pixel, p.frame_index, PDFSIM_RNG_STREAM_SPATIAL);
    pdfsim_float rotation = pdfsim_rng_next(rng);

    PdfsimNeighborInfo self_info;
    self_info.surface = bench_decode_surface(pdfsim_uint4(0u, 0u, 0u, 0u));
    self_info.lobe = pdfsim_lobe_state_reset();
    self_info.reservoir_m = 1.0f;
    self_info.connection_length = 0.0f;
    PdfsimVmf self_lobe = pdfsim_vmf_uniform();
    if (variant != BENCH_VARIANT_SIMILARITY) self_info.surface = bench_load_surface(index);
    if (variant != BENCH_VARIANT_GEOMETRIC)
    {
        // The pixel's own comparison lobe (and count), once per pixel.
        PdfsimPackedLobeState own = bench_load_packed_lobe(index);
        self_lobe = pdfsim_comparison_lobe_unpack(own, p);
        self_info.lobe.count = pdfsim_lobe_state_packed_count(own);
    }

    pdfsim_float sum = 0.0f;
    for (pdfsim_uint j = 0u; j < BENCH_NEIGHBOURS; ++j)
    {
        pdfsim_int2 off = pdfsim_spatial_offset(j, BENCH_NEIGHBOURS, p.spatial_radius, rotation);
        pdfsim_int qx = pdfsim_int(pixel.x) + off.x;
        pdfsim_int qy = pdfsim_int(pixel.y) + off.y;
        if (qx < 0 || qy < 0 || qx >= pdfsim_int(w) || qy >= pdfsim_int(h)) continue;
        pdfsim_uint q = pdfsim_uint(qy) * w + pdfsim_uint(qx);
        if (variant == BENCH_VARIANT_GEOMETRIC)
        {
            sum += pdfsim_accept_geometric(self_info.surface, bench_load_surface(q), p.normal_threshold,
                                           p.depth_threshold);
        }
        else if (variant == BENCH_VARIANT_SIMILARITY)
        {
            sum += pdfsim_comparison_acceptance(self_lobe, pdfsim_comparison_lobe_unpack(bench_load_packed_lobe(q), p), p);
        }
        else
        {
            PdfsimPackedLobeState packed = bench_load_packed_lobe(q);
            PdfsimNeighborInfo other;
            other.lobe = pdfsim_lobe_state_reset();
            other.lobe.count = pdfsim_lobe_state_packed_count(packed);
            other.reservoir_m = 1.0f;
            other.connection_length = 0.0f;
            other.surface = self_info.surface;
            // The G-buffer texel only where the geometric test runs (blend factor below 1).
            if (pdfsim_hybrid_factor(self_info.lobe.count, other.lobe.count, p.hybrid_count_scale) < 1.0f)
                other.surface = bench_load_surface(q);
            sum += pdfsim_acceptance_with_lobes(self_info, other, self_lobe, pdfsim_comparison_lobe_unpack(packed, p), p);
        }
    }
    return sum;
}

#endif  // PDFSIM_BENCH_NEIGHBOUR_H
