#!/usr/bin/env bash
# Renders DESIGN.md's plane-and-sphere reference scene with Embree's tutorial path tracer
# (Debian package embree-tools) and with mstamp (render_bench), alternately, in one run, and
# prints both Mrays/s. Usage: tests/bench/render_vs_embree.sh [BUILD_DIR] [ROUNDS]
# PIN="taskset -c 1" runs both on one core (steadier on a loaded machine).
set -euo pipefail
build=${1:-build}
rounds=${2:-2}
pin=${PIN:-}
bench="$build/tests/bench/render_bench"
command -v pathtracer >/dev/null || { echo "pathtracer not found: install embree-tools (tools/setup.sh)"; exit 2; }
[ -x "$bench" ] || { echo "$bench not built: cmake --build $build --target render_bench"; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$rounds"); do
    embree=$($pin pathtracer --legacy --benchmark 2 8 --size 512 512 --triangle-plane -10 -1 -10 20 0 0 0 0 20 100 100 \
        --triangle-sphere 0 0 0 1 256 --directionallight -1 -1 -1 2 2 2 --spp 1 --max-path-length 4 \
        --vp 0 1 -4 --vi 0 0 0 -o "$out/embree.ppm" 2>&1 | awk '/BENCHMARK_RENDER_MRAYPS_AVG /{print $2}')
    mstamp=$($pin "$bench" --benchmark_filter='PlaneAndSphere512/transparent:0' --benchmark_format=csv 2>/dev/null |
        awk -F, '/PlaneAndSphere/{print $12}')  # the Mrays/s column
    echo "round $i: embree pathtracer ${embree} Mrays/s, mstamp ${mstamp} Mrays/s"
done
