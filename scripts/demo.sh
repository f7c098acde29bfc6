#!/usr/bin/env bash
# Builds and runs the CPU reference frame sample; arguments go to pdfsim_cpu_frame.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/install-deps.sh
cmake --preset default
cmake --build --preset default --target pdfsim_cpu_frame
exec build/default/integration_samples/cpu_frame/pdfsim_cpu_frame "$@"
