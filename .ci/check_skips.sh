#!/usr/bin/env bash
# After ctest: prints every skipped test with its reason, and fails when this machine has what
# the suite's skips ask for — root (private Slurm, tmpfs mounts, dropping privileges) and Slurm
# (slurm-wlm, slurm-client, munge from tools/setup.sh) — as CI does: a skip there is a test that
# silently did not run. Elsewhere the skips are listed and do not fail.
#
# usage: check_skips.sh CTEST_OUTPUT BUILD_DIR   (CTEST_OUTPUT: what ctest printed)
set -euo pipefail
output=$1
log=$2/Testing/Temporary/LastTest.log

mapfile -t skipped < <(sed -n '/^The following tests did not run:/,/^$/ s/^[[:space:]]*[0-9]* - \(.*\) (Skipped)$/\1/p' "$output")
if [ ${#skipped[@]} -eq 0 ]; then
    echo "skips: none"
    exit 0
fi

# The reason a test gave: the line after gtest's "Skipped", or a script's "SKIPPED: ..." line.
reason() {
    [ -f "$log" ] || return 0
    awk -v name="\"$1\" start time:" '
        index($0, name) == 1 { inside = 1; next }
        inside && /^<end of output>$/ { exit }
        inside && after { print; exit }
        inside && /: Skipped$/ { after = 1 }
        inside && /^SKIPPED: / { sub(/^SKIPPED: /, ""); print; exit }
    ' "$log"
}

has_prerequisites=yes
[ "$(id -u)" -eq 0 ] || has_prerequisites=no
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo; do
    command -v "$tool" >/dev/null || has_prerequisites=no
done

echo "skips: ${#skipped[@]} test(s) did not run:"
for t in "${skipped[@]}"; do
    echo "  $t: $(reason "$t")"
done
if [ "$has_prerequisites" = yes ]; then
    echo "skips: this machine has root and Slurm, everything these tests need: a skip here is a failure"
    exit 1
fi
echo "skips: allowed here (not root, or Slurm is not installed)"
