#!/usr/bin/env bash
# Builds pdfsim and runs its tests: workflow preset "default" (RelWithDebInfo, CPU
# and GPU tests) and then "asan" (Debug, ASan+UBSan, CPU tests).
# GPU tests run on lavapipe unless VK_DRIVER_FILES is set (e.g. to a real GPU's ICD).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/install-deps.sh

lavapipe_icd=/usr/share/vulkan/icd.d/lvp_icd.x86_64.json
if [[ -z "${VK_DRIVER_FILES:-}" && -f "$lavapipe_icd" ]]; then
    export VK_DRIVER_FILES="$lavapipe_icd"
fi
if [[ -z "${XDG_RUNTIME_DIR:-}" ]]; then
    XDG_RUNTIME_DIR="$(mktemp -d)"
    chmod 700 "$XDG_RUNTIME_DIR"
    export XDG_RUNTIME_DIR
    trap 'rm -rf "$XDG_RUNTIME_DIR"' EXIT
fi

start=$SECONDS
results=()
failed=0
for preset in default asan; do
    echo "=== test.sh: workflow preset $preset ==="
    if cmake --workflow --preset "$preset"; then
        results+=("$preset=passed")
    else
        results+=("$preset=FAILED")
        failed=1
    fi
done

echo "test.sh: ${results[*]} (VK_DRIVER_FILES=${VK_DRIVER_FILES:-unset}, $((SECONDS - start)) s)"
exit "$failed"
