# The CPU frame sample: a synthetic scene rendered with the pdfsim stages through a C++ bridge,
# measured against a brute-force reference.
#   pdfsim_cpu_scene  header-only library (cpu_scene.hpp), also linked by tests/end_to_end
#   pdfsim_cpu_frame  the demo (scripts/demo.sh runs it)
if(TARGET pdfsim_cpu_scene)
    return()
endif()

add_library(pdfsim_cpu_scene INTERFACE)
target_include_directories(pdfsim_cpu_scene INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(pdfsim_cpu_scene INTERFACE pdfsim::pdfsim)

add_executable(pdfsim_cpu_frame main.cpp)
target_link_libraries(pdfsim_cpu_frame PRIVATE pdfsim_cpu_scene pdfsim::pdfsim pdfsim_warnings)
