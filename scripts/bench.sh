#!/usr/bin/env bash
# Builds pdfsim in Release (build/bench) and runs both benchmarks with their default sizes:
#   pdfsim_bench_cpu  core functions, ns per call, one CPU thread (Google Benchmark)
#   pdfsim_bench_gpu  neighbour-rejection compute pass at 1920x1080, ms per pass, GLSL + HLSL
# The GPU benchmark runs on lavapipe unless VK_DRIVER_FILES is set (e.g. to a real GPU's ICD).
# Extra arguments go to pdfsim_bench_gpu (e.g. --size 960x540 --repeats 9).
# Results: docs/performance.md. Timings are only comparable on a quiet machine: the script
# prints the load average before each benchmark.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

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

build_dir=build/bench
jobs="${BENCH_JOBS:-$(nproc)}"
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DPDFSIM_BUILD_TESTS=ON -DPDFSIM_GPU_TESTS=ON >/dev/null
cmake --build "$build_dir" --target pdfsim_bench_cpu pdfsim_bench_gpu -j "$jobs"

bench_dir="$build_dir/tests/benchmarks"

# Runs "$@" and then prints how busy the machine was meanwhile: the cores this benchmark used and
# the cores every other process used, on average over its wall time (from /proc/stat and this
# shell's child CPU time; the load average would count the benchmark itself).
cpu_busy() { awk '/^cpu /{print $2 + $3 + $4 + $7 + $8 + $9}' /proc/stat; }
child_cpu() { awk '{print $16 + $17}' "/proc/$$/stat"; }
measured() {
    local name="$1"; shift
    local b0 c0 t0 b1 c1 t1 rc=0
    b0="$(cpu_busy)"; c0="$(child_cpu)"; t0="$(date +%s.%N)"
    "$@" || rc=$?
    t1="$(date +%s.%N)"; b1="$(cpu_busy)"; c1="$(child_cpu)"
    awk -v n="$name" -v b="$((b1 - b0))" -v c="$((c1 - c0))" -v t0="$t0" -v t1="$t1" \
        -v hz="$(getconf CLK_TCK)" -v cores="$(nproc)" 'BEGIN {
        w = t1 - t0; if (w <= 0) w = 1e-9
        printf "=== %s: wall %.1f s; this benchmark used %.2f cores, other processes %.2f cores on average (of %d)\n",
               n, w, c / hz / w, (b - c) / hz / w, cores }'
    return "$rc"
}

echo
echo "=== machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
echo "=== VK_DRIVER_FILES=${VK_DRIVER_FILES:-unset}"
echo "=== load average before the CPU benchmark: $(cut -d' ' -f1-3 /proc/loadavg)"
measured pdfsim_bench_cpu \
    "$bench_dir/pdfsim_bench_cpu" --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
echo
echo "=== load average before the GPU benchmark: $(cut -d' ' -f1-3 /proc/loadavg)"
measured pdfsim_bench_gpu "$bench_dir/pdfsim_bench_gpu" "$@"
