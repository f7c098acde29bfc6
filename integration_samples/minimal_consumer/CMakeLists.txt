# A standalone consumer of the installed pdfsim package (built by the ctest case
# package.install_and_consume; not part of the pdfsim build itself):
#   cmake -S integration_samples/minimal_consumer -B <dir> -DCMAKE_PREFIX_PATH=<pdfsim prefix>
cmake_minimum_required(VERSION 3.20)
project(pdfsim_minimal_consumer LANGUAGES CXX)

find_package(pdfsim CONFIG REQUIRED)

add_executable(pdfsim_minimal_consumer main.cpp)
target_link_libraries(pdfsim_minimal_consumer PRIVATE pdfsim::pdfsim)

pdfsim_add_shader(consumer_comp SOURCE consumer.comp LANG GLSL STAGE comp)
pdfsim_add_shader(consumer_hlsl SOURCE consumer.hlsl LANG HLSL STAGE comp ENTRY main)
