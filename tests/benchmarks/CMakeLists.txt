# Benchmarks (docs/performance.md, scripts/bench.sh) and the smoke tests that keep them building
# and running. The smoke tests check only that the programs run and exit 0: no timing assertions.
#
#   pdfsim_bench_cpu  Google Benchmark, core functions on one CPU thread          (label cpu)
#   pdfsim_bench_gpu  neighbour-rejection compute pass, GLSL and HLSL, timestamps  (label gpu,
#                     only with PDFSIM_GPU_TESTS)
#   pdfsim_bench_spatial_stage  the whole spatial stage, unpacked lobes against
#                     PDFSIM_BRIDGE_PACKED_LOBES, GLSL timed and HLSL checked      (label gpu)

find_package(benchmark REQUIRED)

add_executable(pdfsim_bench_cpu bench_cpu.cpp)
target_link_libraries(pdfsim_bench_cpu PRIVATE pdfsim::pdfsim pdfsim_warnings benchmark::benchmark)

add_test(NAME bench.cpu_smoke COMMAND pdfsim_bench_cpu --benchmark_min_time=0.01)
set_tests_properties(bench.cpu_smoke PROPERTIES LABELS cpu TIMEOUT 300)

# Bytes per pixel of the lobe state against the error they cost (docs/math.md, "Lobe state
# packing"; scripts/lobe_layout_chart.py draws docs/lobe_layout.png from its CSV). The smoke test
# runs it small: one seed, 10^4 pairs.
if(NOT TARGET pdfsim_cpu_scene)
    add_subdirectory("${PROJECT_SOURCE_DIR}/integration_samples/cpu_frame"
                     "${CMAKE_CURRENT_BINARY_DIR}/cpu_frame")
endif()
add_executable(pdfsim_lobe_layout_study lobe_layout_study.cpp)
target_link_libraries(pdfsim_lobe_layout_study PRIVATE pdfsim_cpu_scene pdfsim::pdfsim pdfsim_warnings)
add_test(NAME bench.lobe_layout_smoke
         COMMAND pdfsim_lobe_layout_study --seeds 1 --pairs 10000 --csv "${CMAKE_CURRENT_BINARY_DIR}/lobe_layout_smoke.csv")
set_tests_properties(bench.lobe_layout_smoke PROPERTIES LABELS cpu TIMEOUT 300)

if(DEFINED PDFSIM_GPU_TESTS AND NOT PDFSIM_GPU_TESTS)
    return()
endif()

# One SPIR-V per language and variant (0 geometric, 1 similarity, 2 hybrid) of the same kernel.
set(_bench_spv_defs "")
set(_bench_spv_targets "")
foreach(_lang GLSL HLSL)
    if(_lang STREQUAL "GLSL")
        set(_src shaders/neighbour_bench.comp)
    else()
        set(_src shaders/neighbour_bench.hlsl)
    endif()
    foreach(_variant 0 1 2)
        set(_t pdfsim_bench_${_lang}_${_variant})
        # HLSL: also through DXC and Slang (compiled and validated; the benchmark runs glslang's).
        set(_compilers GLSLANG)
        if(_lang STREQUAL "HLSL")
            set(_compilers ${PDFSIM_HLSL_COMPILERS})
        endif()
        pdfsim_add_shader(${_t}
            SOURCE ${_src}
            LANG ${_lang}
            STAGE comp
            DEFINES PDFSIM_BENCH_VARIANT=${_variant}
            COMPILERS ${_compilers}
            DXC_FLAGS ${PDFSIM_TEST_DXC_FLAGS}
            SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
        list(APPEND _bench_spv_targets ${_t})
        list(APPEND _bench_spv_defs
            "PDFSIM_BENCH_SPV_${_lang}_${_variant}=\"$<TARGET_PROPERTY:${_t},PDFSIM_SPIRV_FILE>\"")
    endforeach()
endforeach()

add_executable(pdfsim_bench_gpu bench_gpu.cpp)
target_include_directories(pdfsim_bench_gpu PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pdfsim_bench_gpu PRIVATE pdfsim::pdfsim pdfsim_warnings pdfsim_vk_test_support)
target_compile_definitions(pdfsim_bench_gpu PRIVATE ${_bench_spv_defs})
add_dependencies(pdfsim_bench_gpu ${_bench_spv_targets})

add_test(NAME bench.gpu_smoke COMMAND pdfsim_bench_gpu --size 64x64 --repeats 2)
set_tests_properties(bench.gpu_smoke PROPERTIES LABELS gpu TIMEOUT 600)

# The whole spatial stage with today's lobe path and with PDFSIM_BRIDGE_PACKED_LOBES
# (docs/performance.md, "The spatial stage on the packed lobes"): one SPIR-V per language and mode.
set(_stage_spv_defs "")
set(_stage_spv_targets "")
foreach(_lang GLSL HLSL)
    if(_lang STREQUAL "GLSL")
        set(_src shaders/spatial_stage_bench.comp)
        set(_compilers GLSLANG)
    else()
        set(_src shaders/spatial_stage_bench.hlsl)
        set(_compilers ${PDFSIM_HLSL_COMPILERS})
    endif()
    foreach(_mode 0 1)
        set(_t pdfsim_stage_bench_${_lang}_${_mode})
        pdfsim_add_shader(${_t}
            SOURCE ${_src}
            LANG ${_lang}
            STAGE comp
            INCLUDE_DIRS "${CMAKE_CURRENT_SOURCE_DIR}/shaders"
            DEFINES PDFSIM_BRIDGE_PACKED_LOBES=${_mode}
            COMPILERS ${_compilers}
            DXC_FLAGS ${PDFSIM_TEST_DXC_FLAGS}
            SLANG_FLAGS ${PDFSIM_TEST_SLANG_FLAGS})
        list(APPEND _stage_spv_targets ${_t})
        list(APPEND _stage_spv_defs
            "PDFSIM_STAGE_BENCH_SPV_${_lang}_${_mode}=\"$<TARGET_PROPERTY:${_t},PDFSIM_SPIRV_FILE>\"")
    endforeach()
endforeach()
add_executable(pdfsim_bench_spatial_stage bench_spatial_stage.cpp)
target_link_libraries(pdfsim_bench_spatial_stage PRIVATE pdfsim::pdfsim pdfsim_warnings pdfsim_vk_test_support)
target_compile_definitions(pdfsim_bench_spatial_stage PRIVATE ${_stage_spv_defs})
add_dependencies(pdfsim_bench_spatial_stage ${_stage_spv_targets})
add_test(NAME bench.spatial_stage_smoke COMMAND pdfsim_bench_spatial_stage --size 64x64 --repeats 2)
set_tests_properties(bench.spatial_stage_smoke PROPERTIES LABELS gpu TIMEOUT 600)
