# vgb_scene: the Vulkan sample's scenes on the host (scene.hpp): JSON loading and validation,
# tessellation, VPLs and their alias table, keyframes, the BVH, --export. The portable headers in
# ../shaders/scene_*.h are the same text for the shaders and for this library's C++.
if(TARGET vgb_scene)
    return()
endif()

find_package(nlohmann_json 3 CONFIG REQUIRED)

add_library(vgb_scene STATIC
    animation.cpp
    bvh.cpp
    export.cpp
    scene.cpp
    scene_json.cpp
    tessellate.cpp
    vpl.cpp)
target_include_directories(vgb_scene PUBLIC
    "${CMAKE_CURRENT_SOURCE_DIR}"
    "${CMAKE_CURRENT_SOURCE_DIR}/../shaders")
target_link_libraries(vgb_scene
    PUBLIC pdfsim::pdfsim
    PRIVATE nlohmann_json::nlohmann_json pdfsim_warnings)
# Where resolve_scene_path() finds the built-in scenes.
target_compile_definitions(vgb_scene PRIVATE
    "VGB_SCENES_DIR=\"${CMAKE_CURRENT_SOURCE_DIR}/../scenes\"")
