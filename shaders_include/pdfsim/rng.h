// pdfsim/rng.h - counter-based random numbers with one independent stream per routine.
//
// The talk (section "Estimation Error of the Average Direction") asks for different random
// numbers in every resampling routine: when the mean-direction estimate and the lighting share
// random numbers, the similarity's noise correlates with the lighting's noise and biases the
// rejection. A counter-based generator makes that cheap: the state is a hash of
// (pixel, frame, stream), so each stream is a different sequence and no state is stored.
// The hash is PCG's output permutation (O'Neill 2014) as used by Jarzynski and Olano,
// "Hash Functions for GPU Rendering" (JCGT 2020), which found it the best quality/speed trade.
#ifndef PDFSIM_RNG_H
#define PDFSIM_RNG_H
#include "math.h"

// Stream identifiers: pass one to pdfsim_rng_init per routine. Engines may use values from
// PDFSIM_RNG_STREAM_USER upwards for their own routines.
PDFSIM_CONST pdfsim_uint PDFSIM_RNG_STREAM_INITIAL = 0u;     // initial candidate generation and RIS
PDFSIM_CONST pdfsim_uint PDFSIM_RNG_STREAM_TEMPORAL = 1u;    // temporal merge
PDFSIM_CONST pdfsim_uint PDFSIM_RNG_STREAM_SPATIAL = 2u;     // neighbour offsets and spatial merge
PDFSIM_CONST pdfsim_uint PDFSIM_RNG_STREAM_SIMILARITY = 3u;  // the mean-direction estimator's own selection
PDFSIM_CONST pdfsim_uint PDFSIM_RNG_STREAM_REPROJECTION = 4u;  // the temporal pass's search for a previous surface
PDFSIM_CONST pdfsim_uint PDFSIM_RNG_STREAM_USER = 16u;

struct PdfsimRng
{
    pdfsim_uint state;
};

// PCG-RXS-M-XS 32-bit hash of one word.
PDFSIM_FUNC pdfsim_uint pdfsim_hash_u32(pdfsim_uint v)
{
    pdfsim_uint s = v * 747796405u + 2891336453u;
    pdfsim_uint w = ((s >> ((s >> 28u) + 4u)) ^ s) * 277803737u;
    return (w >> 22u) ^ w;
}

// Generator for one pixel, frame and stream. Any inputs are valid.
PDFSIM_FUNC PdfsimRng pdfsim_rng_init(pdfsim_uint2 pixel, pdfsim_uint frame, pdfsim_uint stream)
{
    PdfsimRng r;
    pdfsim_uint h = pdfsim_hash_u32(pixel.x ^ pdfsim_hash_u32(pixel.y ^ 0x9e3779b9u));
    h = pdfsim_hash_u32(h ^ frame * 0x85ebca6bu);
    r.state = pdfsim_hash_u32(h ^ (stream + 1u) * 0xc2b2ae35u);
    return r;
}

// Next 32 random bits (advances the state by a Weyl step, hashes the counter).
PDFSIM_FUNC pdfsim_uint pdfsim_rng_next_u32(PDFSIM_INOUT(PdfsimRng) r)
{
    r.state = r.state + 0x9e3779b9u;
    return pdfsim_hash_u32(r.state);
}

// Uniform float in [0, 1) with 24 random bits (never returns 1.0).
PDFSIM_FUNC pdfsim_float pdfsim_rng_next(PDFSIM_INOUT(PdfsimRng) r)
{
    return pdfsim_float(pdfsim_rng_next_u32(r) >> 8u) * 5.9604644775390625e-8f;
}

#endif  // PDFSIM_RNG_H
