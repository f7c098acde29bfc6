# Compiles the README's HLSL example (plus toy bridge bodies) with glslang and, when DXC and
# SLANG name the drivers (tests/tools), with DXC (SPIR-V and DXIL, -HV 2018 and 2021, -Wall -WX)
# and Slang (HLSL and Slang mode); every SPIR-V must pass spirv-val. REQUIRE_DXC_SLANG=1 with no
# drivers fails: the compilers are missing (scripts/install-deps.sh fetches them).
file(READ "${README}" text)
string(FIND "${text}" "```hlsl\n" open)
if(open LESS 0)
    message(FATAL_ERROR "README.md has no hlsl block")
endif()
string(SUBSTRING "${text}" ${open} -1 text)
string(LENGTH "```hlsl\n" skip)
string(SUBSTRING "${text}" ${skip} -1 text)
string(FIND "${text}" "\n```" close)
string(SUBSTRING "${text}" 0 ${close} code)
file(READ "${BODIES}" bodies)
file(MAKE_DIRECTORY "${WORK}")
set(src "${WORK}/readme_example.hlsl")
file(WRITE "${src}" "${code}\n${bodies}")

function(run what)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "README HLSL example: ${what} failed:\n${out}${err}")
    endif()
    if(NOT "${err}" STREQUAL "")
        message(FATAL_ERROR "README HLSL example: ${what} printed a diagnostic:\n${err}")
    endif()
endfunction()

run("glslang" "${GLSLANG}" -D -V -S comp -e main --target-env vulkan1.1 "-I${SHADER_INCLUDE}"
    -o "${WORK}/readme_example.spv" "${src}")
run("spirv-val of glslang's SPIR-V" "${SPIRV_VAL}" --target-env vulkan1.1 "${WORK}/readme_example.spv")
set(built "glslang")

if(REQUIRE_DXC_SLANG AND (NOT DXC OR NOT SLANG))
    message(FATAL_ERROR "DXC/Slang were not found at configure time: run scripts/install-deps.sh, "
                        "then configure again")
endif()
if(DXC)
    foreach(hv 2018 2021)
        set(o "${WORK}/readme_example.dxc-hv${hv}")
        run("DXC SPIR-V -HV ${hv}" "${DXC}" -T cs_6_0 -E main -HV ${hv} -Wall -WX -spirv
            -fspv-target-env=vulkan1.1 "-I${SHADER_INCLUDE}" -Fo "${o}.spv" "${src}")
        run("spirv-val of DXC's SPIR-V (-HV ${hv})" "${SPIRV_VAL}" --target-env vulkan1.1 "${o}.spv")
        # DXIL for D3D12: the register() bindings; [[vk::...]] attributes are ignored by design.
        run("DXC DXIL -HV ${hv}" "${DXC}" -T cs_6_0 -E main -HV ${hv} -Wall -WX -Wno-ignored-attributes
            "-I${SHADER_INCLUDE}" -Fo "${o}.dxil" "${src}")
        list(APPEND built "DXC SPIR-V and DXIL -HV ${hv}")
    endforeach()
endif()
if(SLANG)
    foreach(mode hlsl slang)
        set(o "${WORK}/readme_example.slang-${mode}.spv")
        run("Slang -lang ${mode}" "${SLANG}" -lang ${mode} -target spirv -profile spirv_1_3 -entry main
            -stage compute -warnings-as-errors all "-I${SHADER_INCLUDE}" -o "${o}" "${src}")
        run("the OpSource copy" "${SLANG}" --opsource-unknown "${o}" "${o}.opsource0")
        run("spirv-val of Slang's SPIR-V (-lang ${mode})" "${SPIRV_VAL}" --target-env vulkan1.1 "${o}.opsource0")
        list(APPEND built "Slang -lang ${mode}")
    endforeach()
endif()
string(REPLACE ";" ", " built "${built}")
message(STATUS "README HLSL example compiled and validated: ${built}")
