#!/usr/bin/env bash
# Farm rendering through a real (private, single-node) Slurm:
#  1. a tiny shot (6 frames at 64×36, 4 spp) submitted in chunks of 2 renders to frames that are
#     byte-identical to a local `mstamp render` of the same frames, and gets its contact sheet;
#  2. a second submission with one array task cancelled in the middle of its chunk leaves no
#     partial frame under a final name; submitting again renders only the missing frames and
#     completes the shot, again identical to the local render. The task is caught there whatever
#     a frame costs: the array is held until prepared, and the task's process is stopped as soon
#     as it is seen and let run in short steps until its first frame is written;
#  3. a task that fails (a brush file removed after submission, while the partition is down) fails
#     its job, and `mstamp farm status` shows the error line from its log.
# Exit 77 (a ctest skip, with the reason printed) when Slurm or root is not available. Every wait
# is bounded (60 s each, about 6 minutes in the worst case; about 45 s when all goes well).
#
# usage: slurm_farm_test.sh MSTAMP_BINARY SOURCE_DIR
set -euo pipefail

mstamp=$1
src=$2
skip() {
    echo "SKIPPED: $*"
    exit 77
}
fail() {
    echo "FAILED: $*" >&2
    exit 1
}

[ "$(id -u)" -eq 0 ] || skip "the private Slurm of tools/slurm_local.sh needs root"
for tool in munged slurmctld slurmd sbatch squeue scancel sinfo; do
    command -v "$tool" >/dev/null || skip "$tool is not installed (tools/setup.sh installs slurm-wlm, slurm-client and munge)"
done

work=$(mktemp -d /tmp/mstamp_slurm_farm.XXXXXX)
state=$work/slurm
pid=""
cleanup() {
    [ -z "$pid" ] || kill -CONT "$pid" 2>/dev/null || true  # never leave a task's process stopped
    "$src/tools/slurm_local.sh" stop "$state" >/dev/null 2>&1 || true
    rm -rf "$work"
}
trap cleanup EXIT
trap "exit 1" INT TERM HUP  # so a ctest timeout still stops the daemons
started=$SECONDS

# A port of our own, so a private cluster of another test or helper on this machine does not answer.
export SLURM_LOCAL_PORT=$((20000 + (RANDOM % 5000) * 2))
export SLURM_LOCAL_TIMEOUT=60
"$src/tools/slurm_local.sh" start "$state" || fail "the private Slurm did not start (logs: $state/log)"
export SLURM_CONF=$state/slurm.conf

# The tiny shot: the demo wave's first 6 frames with the butterfly layer.
shot=$work/shot
mkdir -p "$shot/brushes"
cp "$src"/scenes/demo/wave.000[1-6].ply "$shot/"
cp "$src/scenes/brushes/butterfly.glb" "$shot/brushes/"
cat >"$shot/shot.json" <<EOF
{
    "format": "mstamp.scene/1",
    "frames": {"start": 1, "end": 6, "fps": 24},
    "input": {"type": "mesh", "path": "wave.####.ply"},
    "layers": [{
        "name": "butterflies",
        "select": {"feature": "P.y", "gt": 0.06},
        "cluster": {"radius": 0.2, "tolerance": 0.3, "max_velocity": 3.0, "velocity": "cluster"},
        "brushes": {"butterfly": {"path": "brushes/butterfly.glb"}},
        "shader": {"path": "$src/scenes/shaders/butterfly.lua"}
    }],
    "render": {
        "resolution": [64, 36], "samples": 4, "seed": 1,
        "camera": {"position": [0.5, 1.2, 2.2], "look_at": [0.5, 0, 0.5], "fov": 45},
        "lights": [{"type": "sun", "direction": [-1, -2, -1], "intensity": 3}],
        "output": "out/wave.####.exr"
    }
}
EOF

# Waits until none of the given jobs is queued or running (bounded), then prints their states.
wait_jobs() {
    local deadline=$((SECONDS + $1)) active
    shift
    while :; do
        active=$(for j in "$@"; do squeue -h -r -j "$j" -t PENDING,RUNNING,CONFIGURING,COMPLETING -o %i 2>/dev/null; done)
        [ -z "$active" ] && return 0
        [ $SECONDS -lt $deadline ] || fail "jobs still queued after $1 s: $(echo $active)"
        sleep 0.5
    done
}
job_state() { squeue -h -t all -j "$1" -o %T 2>/dev/null | head -1; }
# The partition of tools/slurm_local.sh: down, jobs queue but none starts; up, they run.
queue() { scontrol update PartitionName=main State="${1^^}" || fail "cannot set the partition $1"; }
# The pid of the mstamp process of a farm task rendering frames $2 into $1, if it runs (shell
# builtins first: a scan must take milliseconds, not a fork per process).
task_pid() {
    local p comm cmd
    for p in /proc/[0-9]*; do
        read -r comm 2>/dev/null <"$p/comm" || continue
        [ "$comm" = mstamp ] || continue
        cmd=$(tr '\0' ' ' 2>/dev/null <"$p/cmdline") || continue
        case $cmd in *" render "*"--frames $2 --out $1 "*) echo "${p#/proc/}" && return 0 ;; esac
    done
    return 1
}
# The process is stopped (state T).
is_stopped() {
    local key value
    while read -r key value; do
        [ "$key" = State: ] && { [ "${value:0:1}" = T ]; return; }
    done 2>/dev/null <"/proc/$1/status"
    return 1
}
# SIGTERM (15) pending for the process or its thread group.
sigterm_pending() {
    local key value
    while read -r key value; do
        case $key in SigPnd: | ShdPnd:) (((0x$value >> 14) & 1)) && return 0 ;; esac
    done 2>/dev/null <"/proc/$1/status"
    return 1
}
# Stops a process and waits until it is stopped; fails when it is gone.
stop_process() {
    kill -STOP "$1" 2>/dev/null || return 1
    local n
    for n in $(seq 200); do
        is_stopped "$1" && return 0
        [ -e "/proc/$1" ] || return 1
        sleep 0.01
    done
    return 1
}
ids_from() { sed -n "s/^  $1 *job \([0-9]*\).*/\1/p" "$2"; }

echo "--- local render of frames 1-6"
"$mstamp" render "$shot/shot.json" --frames 1-6 --out "$work/local" >"$work/local.log" 2>&1 ||
    fail "local render failed: $(tail -3 "$work/local.log")"

echo "--- farm submission 1"
"$mstamp" farm submit "$shot/shot.json" --chunk 2 --out "$work/farm1" | tee "$work/submit1.log"
prepare=$(ids_from prepare "$work/submit1.log")
array=$(ids_from render "$work/submit1.log")
finish=$(ids_from finish "$work/submit1.log")
[ -n "$prepare" ] && [ -n "$array" ] && [ -n "$finish" ] || fail "submit printed no job ids"
grep -q "(array 1-3)" "$work/submit1.log" || fail "6 frames in chunks of 2 should be 3 array tasks"
wait_jobs 60 "$prepare" "$array" "$finish"
"$mstamp" farm status "$work/farm1" | tee "$work/status1.log"
[ "$(job_state "$finish")" = COMPLETED ] || fail "finish job $finish is $(job_state "$finish"): $(cat "$work"/farm1/farm/logs/*)"
grep -q "frames: 6 of 6 done" "$work/status1.log" || fail "status does not show 6 frames done"
for f in 1 2 3 4 5 6; do
    cmp "$work/local/wave.000$f.exr" "$work/farm1/wave.000$f.exr" || fail "farm frame $f differs from the local render"
done
[ -s "$work/farm1/wave.contact.png" ] || fail "the finish job wrote no contact sheet"
echo "farm frames 1-6 are byte-identical to the local render; contact sheet written"

echo "--- farm submission 2 (frames of about a second), one task stopped mid-frame and cancelled"
heavy=(--resolution 160x90 --spp 128)
"$mstamp" render "$shot/shot.json" --frames 1-6 --out "$work/local2" "${heavy[@]}" >"$work/local2.log" 2>&1 ||
    fail "local render failed: $(tail -3 "$work/local2.log")"
# Submitted while the partition is down and the render array held, so no task starts unwatched.
queue down
"$mstamp" farm submit "$shot/shot.json" --chunk 2 --out "$work/farm2" "${heavy[@]}" | tee "$work/submit2.log"
prepare=$(ids_from prepare "$work/submit2.log")
array=$(ids_from render "$work/submit2.log")
finish=$(ids_from finish "$work/submit2.log")
scontrol hold "$array" || fail "cannot hold array $array"
queue up
wait_jobs 60 "$prepare"
[ "$(job_state "$prepare")" = COMPLETED ] || fail "prepare job $prepare is $(job_state "$prepare")"
scontrol release "$array" || fail "cannot release array $array"
# Catch a task in the middle of its chunk whatever a frame costs: once it writes the first frame
# of its chunk (the temporary file appears) its process is stopped (SIGSTOP), then let run in
# 20 ms steps until that frame has its final name; stopped there, it is cancelled. What exists
# when it is stopped is all it ever writes; a task that got past its second frame meanwhile is
# let go and another one is tried.
deadline=$((SECONDS + 60))
victim=""
while [ -z "$victim" ]; do
    for task in $(squeue -h -r -j "$array" -t RUNNING -o %K 2>/dev/null); do
        first=$((2 * task - 1)) cut_frame=$((2 * task))
        pid=$(task_pid "$work/farm2" "$first-$cut_frame") || continue
        while ! compgen -G "$work/farm2/.wave.000$first.tmp*" >/dev/null && [ ! -e "$work/farm2/wave.000$first.exr" ] &&
            [ -e "/proc/$pid" ] && [ $SECONDS -lt $deadline ]; do
            sleep 0.005
        done
        stop_process "$pid" || continue
        while [ ! -e "$work/farm2/wave.000$first.exr" ] && [ $SECONDS -lt $deadline ]; do
            kill -CONT "$pid" 2>/dev/null || break
            sleep 0.02
            stop_process "$pid" || break
        done
        if is_stopped "$pid" && [ -e "$work/farm2/wave.000$first.exr" ] && [ ! -e "$work/farm2/wave.000$cut_frame.exr" ]; then
            victim=${array}_$task
            break
        fi
        kill -CONT "$pid" 2>/dev/null || true  # it got past its chunk (or is gone): try another task
    done
    [ $SECONDS -lt $deadline ] || fail "no task of array $array was caught between the frames of its chunk"
    [ -n "$victim" ] || sleep 0.02
done
scancel "$victim"
# The cancel's SIGTERM reaches a stopped process only once it runs again: wait until it is
# pending (or Slurm continued the process itself), then continue it.
deadline=$((SECONDS + 60))
while [ -e "/proc/$pid" ]; do
    if is_stopped "$pid" && sigterm_pending "$pid"; then kill -CONT "$pid" 2>/dev/null || true; fi
    [ $SECONDS -lt $deadline ] || fail "task $victim (pid $pid) did not end after scancel"
    sleep 0.05
done
echo "cancelled task $victim stopped in frame $cut_frame (frame $first done)"
wait_jobs 60 "$prepare" "$array" "$finish"
"$mstamp" farm status "$work/farm2" | tee "$work/status2.log"
[ "$(job_state "$victim")" = CANCELLED ] || fail "task $victim is $(job_state "$victim"), not CANCELLED"
[ "$(job_state "$finish")" = CANCELLED ] || fail "finish job $finish should be cancelled (its dependency failed)"
[ ! -e "$work/farm2/wave.000$cut_frame.exr" ] || fail "frame $cut_frame exists although its task was cancelled mid-frame"
[ -e "$work/farm2/wave.000$first.exr" ] || fail "frame $first, done before the cancel, is gone"
# Every file under a final frame name is a complete EXR identical to the local one.
present=0
for file in "$work"/farm2/wave.*.exr; do
    [ -e "$file" ] || continue
    present=$((present + 1))
    cmp "$file" "$work/local2/$(basename "$file")" || fail "$(basename "$file") is partial or differs after the cancel"
done
missing=$((6 - present))
grep -q "^  render $victim frames .*: CANCELLED" "$work/status2.log" || fail "status does not show task $victim cancelled"
grep -q "^error: render $victim: .*CANCELLED" "$work/status2.log" || fail "status shows no error line for $victim"

echo "--- resubmission renders the $missing missing frame(s)"
"$mstamp" farm submit "$shot/shot.json" --chunk 2 --out "$work/farm2" "${heavy[@]}" | tee "$work/submit3.log"
grep -q "submission 2 of .*: $missing to render" "$work/submit3.log" || fail "the resubmission is not only the $missing missing frames"
grep -q "reusing the prepared cache" "$work/submit3.log" || fail "the resubmission did not reuse the prepared cache"
array=$(ids_from render "$work/submit3.log")
finish=$(ids_from finish "$work/submit3.log")
wait_jobs 60 "$array" "$finish"
[ "$(job_state "$finish")" = COMPLETED ] || fail "finish job $finish of the resubmission is $(job_state "$finish")"
for f in 1 2 3 4 5 6; do
    cmp "$work/local2/wave.000$f.exr" "$work/farm2/wave.000$f.exr" || fail "frame $f differs after the resubmission"
done
echo "resubmission completed the shot; frames identical to the local render"

echo "--- a failing task: the brush file disappears after submission"
rm -f "$work"/farm1/wave.000[34].exr
# The brush goes while the partition is down: the task cannot have loaded it before.
queue down
"$mstamp" farm submit "$shot/shot.json" --chunk 2 --out "$work/farm1" | tee "$work/submit4.log"
mv "$shot/brushes/butterfly.glb" "$shot/brushes/butterfly.moved"
queue up
array=$(ids_from render "$work/submit4.log")
finish=$(ids_from finish "$work/submit4.log")
wait_jobs 60 "$array" "$finish"
"$mstamp" farm status "$work/farm1" | tee "$work/status4.log"
[ "$(job_state "$array")" = FAILED ] || fail "the render task should have failed, is $(job_state "$array")"
grep -q "^error: render ${array}_1: .*butterfly.glb" "$work/status4.log" ||
    fail "status shows no error line naming the missing brush: $(cat "$work"/farm1/farm/logs/render-"$array"_1.log)"
mv "$shot/brushes/butterfly.moved" "$shot/brushes/butterfly.glb"

echo "slurm farm test passed in $((SECONDS - started)) s"
