#!/usr/bin/env bash
# End-to-end input speed on a Water Fish-sized binary PLY sequence (134,651 points x 127 frames,
# x y z vx vy vz id, about 476 MB): `mstamp info PATTERN` and `mstamp cluster --input PATTERN`
# against the in-memory time of the same clustering (cluster_bench BM_ClusterWaterFish, the same
# river and parameters), and against an older mstamp when one is given, run in turn (old, new,
# old, new ...) so a drifting machine load hits both alike. Prints every run, then medians of
# wall and CPU seconds, their ratios and peak RSS, and checks the tracks are the same bytes at 1
# and 2 threads (and as the old build's).
#
# Usage: tests/bench/cluster_from_files.sh [BUILD_DIR] [OLD_MSTAMP] [ROUNDS]
#   BUILD_DIR  holds tools/mstamp, tests/bench/cluster_bench and tests/bench/make_river_sequence
#   OLD_MSTAMP an older mstamp binary to compare with (optional; "" to skip)
#   ROUNDS     runs of each command (default 5)
# The sequence is written once to ${SEQ_DIR:-${TMPDIR:-/tmp}/mstamp_river_sequence} and kept.
# Peak RSS of `mstamp cluster` is also measured on the first half of the frames, to show memory
# grows with the tracks, not with the frames read.
set -euo pipefail
build=${1:-build}
old=${2:-}
rounds=${3:-5}
seq_dir=${SEQ_DIR:-${TMPDIR:-/tmp}/mstamp_river_sequence}
new="$build/tools/mstamp"
for exe in "$new" "$build/tests/bench/cluster_bench" "$build/tests/bench/make_river_sequence"; do
    [ -x "$exe" ] || { echo "$exe not built: cmake --build $build --target mstamp cluster_bench make_river_sequence"; exit 2; }
done
[ -z "$old" ] || [ -x "$old" ] || { echo "$old: not an executable"; exit 2; }
command -v /usr/bin/time >/dev/null || { echo "/usr/bin/time not found: apt-get install time"; exit 2; }

if [ ! -f "$seq_dir/river.0127.ply" ]; then
    echo "writing the sequence to $seq_dir ..."
    mkdir -p "$seq_dir"
    "$build/tests/bench/make_river_sequence" "$seq_dir" 127
fi
pattern="$seq_dir/river.####.ply"
echo "sequence: $pattern, $(du -sh "$seq_dir" | cut -f1), load average $(cut -d' ' -f1-3 /proc/loadavg)"
# The parameters cluster_bench uses for Water Fish: radius 1, tolerance 0.3, 3 x 0.06 x 24 /s.
cluster_args=(--input "$pattern" --radius 1.0 --tolerance 0.3 --max-velocity 4.32)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# run NAME COMMAND...: one timed run; appends "wall cpu peak_KB" to $out/NAME.
run() {
    local name=$1
    shift
    /usr/bin/time -o "$out/time" -f "%e %U %S %M" "$@" >/dev/null 2>"$out/stderr" ||
        { echo "failed: $*"; cat "$out/stderr"; exit 1; }
    awk '{printf "%.3f %.3f %d\n", $1, $2 + $3, $4}' "$out/time" >>"$out/$name"
}
# median FILE COLUMN
median() { sort -g -k"$2,$2" "$1" | awk -v c="$2" '{v[NR] = $c} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
# One cluster_bench run: "wall cpu" seconds of the in-memory clustering alone (its manual time
# and process CPU of add_frame and finish; generating the frames is not counted).
in_memory() {
    "$build/tests/bench/cluster_bench" --benchmark_filter='BM_ClusterWaterFish$|BM_ClusterWaterFish/' \
        --benchmark_format=csv 2>/dev/null | awk -F, '
        NR == 1 { for (i = 1; i <= NF; ++i) { gsub(/"/, "", $i); col[$i] = i } }
        /BM_ClusterWaterFish/ {
            scale = $col["time_unit"] == "s" ? 1 : $col["time_unit"] == "ms" ? 1e-3 : $col["time_unit"] == "us" ? 1e-6 : 1e-9
            printf "%.3f %.3f\n", $col["real_time"] * scale, $col["cluster_cpu_s"]
        }'
}

for i in $(seq "$rounds"); do
    [ -z "$old" ] || run info_old "$old" info "$pattern"
    run info_new "$new" info "$pattern"
    [ -z "$old" ] || run cluster_old "$old" cluster "${cluster_args[@]}" --out "$out/old.json"
    run cluster_new "$new" cluster "${cluster_args[@]}" --out "$out/new.json"
    in_memory >>"$out/memory"
    echo "round $i: info $(tail -1 "$out/info_new" | cut -d' ' -f1) s${old:+ (old $(tail -1 "$out/info_old" | cut -d' ' -f1) s)}," \
        "cluster $(tail -1 "$out/cluster_new" | cut -d' ' -f1) s${old:+ (old $(tail -1 "$out/cluster_old" | cut -d' ' -f1) s)}," \
        "in memory $(tail -1 "$out/memory" | cut -d' ' -f1) s"
done
run cluster_half "$new" cluster "${cluster_args[@]}" --frames 1-63 --out "$out/half.json"
run cluster_one_thread "$new" cluster "${cluster_args[@]}" --threads 1 --out "$out/one.json"

report() {  # NAME LABEL
    echo "$2: wall $(median "$out/$1" 1) s, cpu $(median "$out/$1" 2) s, peak $(($(median "$out/$1" 3) / 1024)) MiB"
}
echo "medians of $rounds runs:"
report info_new "mstamp info (new)"
[ -z "$old" ] || report info_old "mstamp info (old)"
report cluster_new "mstamp cluster (new)"
[ -z "$old" ] || report cluster_old "mstamp cluster (old)"
mem=$(median "$out/memory" 1)
echo "in-memory clustering (cluster_bench): wall $mem s, cpu $(median "$out/memory" 2) s"
awk -v a="$(median "$out/cluster_new" 1)" -v b="$mem" 'BEGIN {printf "cluster end to end / in memory, wall: %.2f (target <= 1.3)\n", a / b}'
awk -v a="$(median "$out/cluster_new" 2)" -v b="$(median "$out/memory" 2)" 'BEGIN {printf "cluster end to end / in memory, cpu: %.2f\n", a / b}'
if [ -n "$old" ]; then
    awk -v a="$(median "$out/info_new" 1)" -v b="$(median "$out/info_old" 1)" 'BEGIN {printf "info new / old wall: %.2f\n", a / b}'
    awk -v a="$(median "$out/cluster_new" 1)" -v b="$(median "$out/cluster_old" 1)" 'BEGIN {printf "cluster new / old wall: %.2f\n", a / b}'
fi
echo "peak RSS of mstamp cluster: 63 frames $(($(cut -d' ' -f3 "$out/cluster_half") / 1024)) MiB, 127 frames $(($(median "$out/cluster_new" 3) / 1024)) MiB"
cmp -s "$out/new.json" "$out/one.json" && echo "tracks: same bytes at 1 and 2 threads" || { echo "tracks DIFFER between 1 and 2 threads"; exit 1; }
if [ -n "$old" ]; then
    cmp -s "$out/new.json" "$out/old.json" && echo "tracks: same bytes as the old build" || { echo "tracks DIFFER from the old build"; exit 1; }
fi
