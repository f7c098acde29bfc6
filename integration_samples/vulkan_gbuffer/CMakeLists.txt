# The Vulkan G-buffer sample (issue 6): a ReSTIR DI frame on the pdfsim stages, headless.
#   vgb_scene              the scenes (scene/, a static library)
#   pdfsim_vulkan_gbuffer  the sample: host (C++17) + shaders (GLSL and HLSL, SPIR-V in spirv/)
add_subdirectory(scene)

find_package(Vulkan REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(PNG REQUIRED)

set(_vgb_shader_dir "${CMAKE_CURRENT_SOURCE_DIR}/shaders")
set(_vgb_spirv_dir "${CMAKE_CURRENT_BINARY_DIR}/spirv")
set(_vgb_shader_targets "")
# Every pass from both languages: compute.comp / compute.hlsl once per pass (VGB_PASS, passes.h),
# gbuffer.glsl / gbuffer.hlsl once per stage. Outputs: spirv/<name>.<glsl|hlsl>.spv.
set(_vgb_passes initial=1 temporal=2 spatial=3 shade=4 reference=5 presample=6)
# HLSL also through DXC where the build has it (scripts/install-deps.sh fetches it; the
# compilers' CMake entry sets PDFSIM_HLSL_COMPILERS): --shader-lang dxc loads
# spirv/<name>.hlsl.dxc-hv2021.spv.
set(_vgb_hlsl_compilers GLSLANG)
if("DXC" IN_LIST PDFSIM_HLSL_COMPILERS)
    list(APPEND _vgb_hlsl_compilers DXC)
endif()
# Slang builds and validates the same HLSL (HLSL and Slang mode), as engines using Slang would;
# the sample does not load those binaries.
if("SLANG" IN_LIST PDFSIM_HLSL_COMPILERS)
    list(APPEND _vgb_hlsl_compilers SLANG)
endif()
set(VGB_HAVE_DXC OFF)
if("DXC" IN_LIST _vgb_hlsl_compilers)
    set(VGB_HAVE_DXC ON)
endif()
set(VGB_HAVE_DXC ${VGB_HAVE_DXC} PARENT_SCOPE)
foreach(_lang GLSL HLSL)
    string(TOLOWER "${_lang}" _l)
    if(_lang STREQUAL "GLSL")
        set(_compute compute.comp)
        set(_raster gbuffer.glsl)
        set(_compilers "")
    else()
        set(_compute compute.hlsl)
        set(_raster gbuffer.hlsl)
        set(_compilers COMPILERS ${_vgb_hlsl_compilers})
    endif()
    foreach(_p IN LISTS _vgb_passes)
        string(REPLACE "=" ";" _pv "${_p}")
        list(GET _pv 0 _name)
        list(GET _pv 1 _id)
        pdfsim_add_shader(vgb_${_name}_${_l} SOURCE "shaders/${_compute}" LANG ${_lang} STAGE comp
            DEFINES VGB_PASS=${_id} INCLUDE_DIRS "${_vgb_shader_dir}" ${_compilers}
            OUTPUT "${_vgb_spirv_dir}/${_name}.${_l}.spv")
        list(APPEND _vgb_shader_targets vgb_${_name}_${_l})
    endforeach()
    # The ray-query build of every compute pass (VGB_RAY_QUERY: shadow rays through the device's
    # acceleration structure, --shadow-rays): spirv/<name>.rq.glsl.spv from glslang, and
    # spirv/<name>.rq.hlsl.dxc-hv2021.spv (+ Slang) from DXC with shader model 6.5; glslang's
    # HLSL front end has no RayQuery, so `--shader-lang hlsl` traces through the BVH only.
    set(_rq_compilers "")
    if(_lang STREQUAL "HLSL")
        set(_rq_hlsl ${_vgb_hlsl_compilers})
        list(REMOVE_ITEM _rq_hlsl GLSLANG)
        set(_rq_compilers COMPILERS ${_rq_hlsl} SHADER_MODEL 6_5 SLANG_FLAGS -capability spvRayQueryKHR)
    endif()
    if(_lang STREQUAL "GLSL" OR _rq_hlsl)
        foreach(_p IN LISTS _vgb_passes)
            string(REPLACE "=" ";" _pv "${_p}")
            list(GET _pv 0 _name)
            list(GET _pv 1 _id)
            pdfsim_add_shader(vgb_${_name}_rq_${_l} SOURCE "shaders/${_compute}" LANG ${_lang} STAGE comp
                DEFINES VGB_PASS=${_id} VGB_RAY_QUERY=1 INCLUDE_DIRS "${_vgb_shader_dir}" TARGET_ENV vulkan1.2 ${_rq_compilers}
                OUTPUT "${_vgb_spirv_dir}/${_name}.rq.${_l}.spv")
            list(APPEND _vgb_shader_targets vgb_${_name}_rq_${_l})
        endforeach()
    endif()
    pdfsim_add_shader(vgb_gbuffer_vert_${_l} SOURCE "shaders/${_raster}" LANG ${_lang} STAGE vert
        DEFINES VGB_VERTEX=1 INCLUDE_DIRS "${_vgb_shader_dir}" ${_compilers} OUTPUT "${_vgb_spirv_dir}/gbuffer_vert.${_l}.spv")
    pdfsim_add_shader(vgb_gbuffer_frag_${_l} SOURCE "shaders/${_raster}" LANG ${_lang} STAGE frag
        DEFINES VGB_FRAGMENT=1 INCLUDE_DIRS "${_vgb_shader_dir}" ${_compilers} OUTPUT "${_vgb_spirv_dir}/gbuffer_frag.${_l}.spv")
    list(APPEND _vgb_shader_targets vgb_gbuffer_vert_${_l} vgb_gbuffer_frag_${_l})
endforeach()

add_executable(pdfsim_vulkan_gbuffer
    main.cpp
    cli.cpp
    vk_context.cpp
    acceleration_structure.cpp
    renderer.cpp
    outputs.cpp
    params_record.cpp
    reference_cache.cpp
    trace_metrics.cpp
    neighbor_scaling.cpp
    interleaved_order.cpp
    run.cpp)
target_include_directories(pdfsim_vulkan_gbuffer PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}" "${_vgb_shader_dir}")
target_link_libraries(pdfsim_vulkan_gbuffer PRIVATE
    vgb_scene pdfsim::pdfsim Vulkan::Vulkan OpenEXR::OpenEXR PNG::PNG nlohmann_json::nlohmann_json pdfsim_warnings)
# Vulkan structs are written `VkXxx info{VK_STRUCTURE_TYPE_XXX};` (the rest value-initialized).
target_compile_options(pdfsim_vulkan_gbuffer PRIVATE "$<$<CXX_COMPILER_ID:GNU,Clang>:-Wno-missing-field-initializers>")
# The sample finds its SPIR-V here (or in $PDFSIM_VGB_SPIRV_DIR).
target_compile_definitions(pdfsim_vulkan_gbuffer PRIVATE "VGB_SPIRV_DIR=\"${_vgb_spirv_dir}\"")
add_dependencies(pdfsim_vulkan_gbuffer ${_vgb_shader_targets})

# The demo's and the tests' image comparison (SMAPE against a reference, side-by-side PNG).
add_executable(pdfsim_vgb_compare compare.cpp outputs.cpp)
target_include_directories(pdfsim_vgb_compare PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pdfsim_vgb_compare PRIVATE OpenEXR::OpenEXR PNG::PNG pdfsim_warnings)
