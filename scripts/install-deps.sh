#!/usr/bin/env bash
# Installs the Debian 12 packages that pdfsim's build, tests and tools need, only
# those that are missing. Quiet when everything is present. Not root and something
# missing: prints the apt-get command to run and exits 1.
set -euo pipefail

packages=(
    build-essential cmake ninja-build git pkg-config
    libglm-dev glslang-tools glslang-dev libvulkan-dev
    mesa-vulkan-drivers vulkan-validationlayers spirv-tools vulkan-tools
    catch2 libbenchmark-dev python3
    # Vulkan sample: EXR, JSON, PNG
    libopenexr-dev libimath-dev python3-imath nlohmann-json3-dev libpng-dev
    # charts and the test tooling's wheel download (DXC, Slang)
    python3-matplotlib python3-numpy python3-pip
)

missing=()
for pkg in "${packages[@]}"; do
    status="$(dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null || true)"
    if [[ "$status" != "install ok installed" ]]; then
        missing+=("$pkg")
    fi
done

if (( ${#missing[@]} == 0 )); then
    exit 0
fi

install_cmd=(apt-get install -y --no-install-recommends "${missing[@]}")
if [[ "$(id -u)" -ne 0 ]]; then
    echo "install-deps.sh: missing packages: ${missing[*]}" >&2
    echo "install-deps.sh: run as root:" >&2
    echo "  sudo apt-get update && sudo DEBIAN_FRONTEND=noninteractive ${install_cmd[*]}" >&2
    exit 1
fi

echo "install-deps.sh: installing ${missing[*]}"
apt-get update
DEBIAN_FRONTEND=noninteractive "${install_cmd[@]}"
