#!/usr/bin/env bash
# Runs every libFuzzer target of a fuzz build (cmake -DMSTAMP_FUZZ=ON with clang) for a bounded
# time each: first over its committed corpus (tests/fuzz/corpus/<target>/: valid seeds and the
# regression input of every crash found so far), then mutating from it. Fails on any crash,
# leak, undefined behaviour, timeout or out-of-memory. The input that caused it is kept in
# FUZZ_ARTIFACTS (default FUZZ_BUILD_DIR/fuzz-artifacts/<target>/) and printed whole, base64,
# between "-----BEGIN <name>-----" and "-----END <name>-----" lines, so that it can be recovered
# from a CI log alone: cut those lines out and `base64 -d` them (the first 256 bytes also as
# hex, for reading). New inputs go to a scratch folder; the committed corpus is only read. The mutation seed is
# fixed (FUZZ_SEED, default 1) so that CI explores the same inputs each run and a finding
# reproduces; FUZZ_SEED=0 lets libFuzzer pick one (to explore further by hand).
#
# usage: run_fuzzers.sh FUZZ_BUILD_DIR [SECONDS_PER_TARGET (30)] [TARGET...]
set -euo pipefail

build=$1
seconds=${2:-30}
shift $(($# < 2 ? $# : 2))
src=$(cd "$(dirname "$0")/../.." && pwd)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(ply obj gltf scene tracks stamps selection exr_diff)

work=$(mktemp -d /tmp/mstamp_fuzz.XXXXXX)
kept=${FUZZ_ARTIFACTS:-$build/fuzz-artifacts}
trap 'rm -rf "$work"' EXIT
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$src/tests/lsan.supp:print_suppressions=0}

failed=()
for t in "${targets[@]}"; do
    bin=$build/tests/fuzz/${t}_fuzz
    [ -x "$bin" ] || { echo "fuzz: $bin is not built"; failed+=("$t"); continue; }
    mkdir -p "$work/$t/new" "$work/$t/artifacts"
    dict=()
    [ -f "$src/tests/fuzz/dict/$t.dict" ] && dict=(-dict="$src/tests/fuzz/dict/$t.dict")
    start=$SECONDS
    # -timeout: one input taking 25 s is a hang (OpenEXR alone takes seconds on some corrupt
    # headers under ASan); -rss_limit_mb: a reader must not allocate
    # gigabytes because a header says so.
    if "$bin" -seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
        -artifact_prefix="$work/$t/artifacts/" "${dict[@]}" "$work/$t/new" "$src/tests/fuzz/corpus/$t" \
        >"$work/$t/log" 2>&1; then
        runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t/log" | tail -1)
        cov=$(grep -o 'cov: [0-9]*' "$work/$t/log" | tail -1)
        echo "fuzz $t: ok, ${runs:-?} inputs in $((SECONDS - start)) s (${cov:-cov: ?})"
    else
        echo "fuzz $t: FAILED after $((SECONDS - start)) s"
        grep -E "ERROR|SUMMARY|runtime error|Test unit written|uncaught|deadly signal|#[0-9]+ 0x" "$work/$t/log" | head -40
        mkdir -p "$kept/$t"
        for a in "$work/$t"/artifacts/*; do
            [ -e "$a" ] || continue
            name=$(basename "$a")
            cp "$a" "$kept/$t/$name"
            echo "input $name ($(stat -c %s "$a") bytes), kept as $kept/$t/$name; first 256 bytes in hex:"
            head -c 256 "$a" | od -An -tx1
            echo "-----BEGIN $name-----"
            base64 -w 76 "$a"
            echo "-----END $name-----"
        done
        failed+=("$t")
    fi
done
if [ ${#failed[@]} -gt 0 ]; then
    echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}"
    exit 1
fi
echo "fuzz: all ${#targets[@]} targets ran ${seconds} s each without a finding"
