#version 450
#extension GL_GOOGLE_include_directive : require
// tests/gpu_parity/params_layout.comp - reads a PdfsimParams from the push constants and from a
// storage buffer and writes every field back by name (words 0..31: push constant, 32..63:
// buffer), so the host can compare the layout field by field.
#include "pdfsim/pdfsim.glsl"
#include "params_fields.h"

layout(local_size_x = 1) in;
layout(std430, set = 0, binding = 0) readonly buffer ParamsBuffer { PdfsimParams params_buf; };
layout(std430, set = 0, binding = 1) writeonly buffer FieldsOut { uint fields_out[]; };
layout(push_constant) uniform ParamsPush { PdfsimParams params; } pc;

#define PARAMS_STORE(i, u) fields_out[(i)] = (u)
#define PARAMS_BITS(f) floatBitsToUint(f)

void main()
{
    PARAMS_WRITE_FIELDS(pc.params, 0u);
    PARAMS_WRITE_FIELDS(params_buf, 32u);
}
