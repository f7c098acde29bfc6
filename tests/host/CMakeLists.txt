# tests/host: the host-side C++ helpers (include/pdfsim/frame_context.hpp, host.hpp) and the
# geometric test's depth_threshold semantics that the host documents.
pdfsim_add_catch_test(host_frame_context LABEL cpu SOURCES test_frame_context.cpp)
pdfsim_add_catch_test(host_params LABEL cpu SOURCES test_host_params.cpp)
# The memory figures in docs/integration.md are checked against FrameContext (the docs stay true).
if(TARGET host_frame_context)
    target_compile_definitions(host_frame_context PRIVATE "PDFSIM_INTEGRATION_DOC=\"${PROJECT_SOURCE_DIR}/docs/integration.md\"")
endif()
