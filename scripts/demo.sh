#!/usr/bin/env bash
# The pdfsim demo: the Vulkan G-buffer sample (integration_samples/vulkan_gbuffer) renders the
# default `contact` scene with the geometric heuristic and with the PDF-similarity hybrid at 1 ray
# per pixel with visibility reuse, plus the converged reference; writes the EXRs (and PNGs) and a
# side-by-side PNG (geometric | hybrid | reference, a zoomed contact-shadow inset, the error of
# each), and prints the per-pass GPU milliseconds and the SMAPE against the reference.
# Runs on any Vulkan 1.3 device; without a GPU on Mesa's lavapipe (a few minutes on 2 cores).
#
#   scripts/demo.sh [--out DIR] [--full-hd] [--frames N] [--reference-samples N] [--device D]
#   scripts/demo.sh --cpu-frame [args]   the second sample: the CPU end-to-end frame
#
# Default output: ${TMPDIR:-/tmp}/pdfsim_demo (outside the source tree).
set -euo pipefail
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

out="${TMPDIR:-/tmp}/pdfsim_demo"
width=640 height=360 frames=16 ref_samples=256 device=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --out) out="${2:?--out needs a folder}"; shift 2 ;;
        --full-hd) width=1920 height=1080; shift ;;
        --frames) frames="${2:?--frames needs a number}"; shift 2 ;;
        --reference-samples) ref_samples="${2:?--reference-samples needs a number}"; shift 2 ;;
        --device) device=(--device "${2:?--device needs a value}"); shift 2 ;;
        --cpu-frame)
            shift
            cd "$src"
            scripts/install-deps.sh
            cmake --preset default >/dev/null
            cmake --build --preset default --target pdfsim_cpu_frame >/dev/null
            exec build/default/integration_samples/cpu_frame/pdfsim_cpu_frame "$@" ;;
        -h|--help) sed -n '2,13p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "demo.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done
mkdir -p "$out"
out="$(cd "$out" && pwd)"  # relative to where the command was started, printed absolute

cd "$src"
scripts/install-deps.sh
log="$out/build.log"
echo "building (log: $log) ..."
if ! { cmake --preset default && cmake --build --preset default --target pdfsim_vulkan_gbuffer pdfsim_vgb_compare; } >"$log" 2>&1; then
    tail -n 40 "$log" >&2
    echo "demo.sh: the build failed; the whole log is $log" >&2
    exit 1
fi
bin="$src/build/default/integration_samples/vulkan_gbuffer"

common=(--scene contact --width "$width" --height "$height" --frames "$frames" --rpp 1 "${device[@]}")
for method in geometric hybrid; do
    echo "rendering $method ..."
    "$bin/pdfsim_vulkan_gbuffer" "${common[@]}" --method "$method" --out "$out/$method" >"$out/$method.log"
done
echo "rendering the reference ($ref_samples samples per pixel) ..."
"$bin/pdfsim_vulkan_gbuffer" "${common[@]}" --reference --reference-samples "$ref_samples" --out "$out/reference" >"$out/reference.log"

# The contact-shadow inset: the ball, the block and the small ball on the floor (fractions of the image).
inset=($((width * 3 / 8)) $((height / 2)) $((width / 4)) $((height * 5 / 18)))
echo
echo "per-pass GPU time (median after warm-up, ms) on $(grep -m1 '^device:' "$out/hybrid.log" | sed 's/^device: //')"
printf "%-10s %12s %12s\n" pass geometric hybrid
for pass in gbuffer initial temporal spatial shade frame; do
    g=$(awk -v p="$pass" '$1 == p {print $2; exit}' "$out/geometric.log")
    h=$(awk -v p="$pass" '$1 == p {print $2; exit}' "$out/hybrid.log")
    printf "%-10s %12s %12s\n" "$pass" "$g" "$h"
done
echo
"$bin/pdfsim_vgb_compare" --reference "$out/reference/reference.exr" --inset "${inset[@]}" --png "$out/side_by_side.png" \
    "$out/geometric/beauty.exr" "$out/hybrid/beauty.exr"
echo
echo "output: $out"
