// tests/gpu_parity/parity_layout.h - the buffer layout shared by the parity shaders (GLSL, HLSL)
// and the C++ mirror. Portable subset: only #defines.
//
// binding 0  inputs: PARITY_ROW_WORDS 32-bit words per table row; words 0..23 are floats (as
//            bits), words 24..31 are uints. Function f reads row r's words as documented at its
//            case in parity_body.h.
// binding 1  outputs: PARITY_OUT_WORDS words per (function, row), at
//            (f * rows + r) * PARITY_OUT_WORDS; slots a function does not write keep the
//            sentinel the host filled in.
// binding 2  the analytic scene of the bridge (parity_bridge.h): PARITY_SCENE_WORDS words per
//            pixel of the PARITY_GB_SIZE x PARITY_GB_SIZE G-buffer.
#ifndef PARITY_LAYOUT_H
#define PARITY_LAYOUT_H

#define PARITY_ROW_WORDS 32u
#define PARITY_ROW_FLOATS 24u
#define PARITY_OUT_WORDS 32u
#define PARITY_GROUP_SIZE 64u

#define PARITY_GB_SIZE 16
// Per pixel: packed reservoir (4 words), packed lobe state (2), flags (bit 0: reservoir
// available, bit 1: lobe state available), 1 unused.
#define PARITY_SCENE_WORDS 8

#define PARITY_FUNCTION_COUNT 103u
// The GPU shader is built in this many parts (see parity_body.h); each part's pipeline runs over
// every (row, function) and writes only the functions it holds.
#define PARITY_PARTS 6

#endif
