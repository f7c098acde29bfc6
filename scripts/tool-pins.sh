# scripts/tool-pins.sh - the folders (under the pdfsim tools folder, PDFSIM_TOOLS_DIR) that hold
# the pinned test tools, written once: sourced by scripts/install-deps.sh, which fills them, and
# read by tests/tools/hlsl_compilers.cmake (one NAME="value" per line, no other syntax), which
# finds them. A new pin changes the folder name, so an old unpacked tool is never taken for it.
pdfsim_dxc_folder="dxc-1.8-fd7e54bc"         # DXC 1.8, commit fd7e54bc (libdxcompiler.so, dxcapi.h)
pdfsim_slang_version="2026.12"               # Slang: the version in its library names
pdfsim_slang_folder="slang-2026.12"          # libslang-compiler.so.0.<version> and its headers
pdfsim_lavapipe_rq_folder="lavapipe-rq-25.0.7"  # bookworm-backports' Mesa 25 lavapipe (ray queries): lvp_icd.json
