#!/usr/bin/env bash
# Installs the Debian 12 packages mstamp needs to build and test. Idempotent and unattended.
set -euo pipefail

packages=(
    cmake g++ make pkg-config
    libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev
    libtinygltf-dev libstb-dev libglm-dev libflann-dev libtbb-dev liblua5.4-dev
    libopencolorio-dev  # the OpenColorIO view of 8-bit outputs (render/ocio_display.cpp)
    nlohmann-json3-dev libopenvdb-dev libboost-iostreams-dev
    libgtest-dev libgmock-dev libbenchmark-dev
    embree-tools  # pathtracer, the reference of tests/bench/render_vs_embree.sh
    slurm-wlm slurm-client munge  # the private single-node Slurm of tools/slurm_local.sh and the farm test
    chromium  # headless, for the HTML report's browser test (tests/cli/report_html_test.cpp)
    blender python3-numpy  # Blender 3.4's own glTF importer (needs numpy), for tests/cli/export_cli_test.cpp
    clang-14 libclang-rt-14-dev   # the libFuzzer + ASan/UBSan build of .ci/run (libclang_rt.fuzzer)
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "setup: done"
