#!/usr/bin/env bash
# `wingbeat farm` on a real Slurm: a one-node cluster of the test's own
# (tools/slurm/cluster.sh: munged, slurmctld, slurmd, its own folder, 2 CPUs)
# renders a 12-frame clip as a 4-task array. Every frame must be byte for
# byte a local render's. Then one task is cancelled (scancel of its index)
# and, in another run, one task's render is SIGKILLed: `wingbeat check` must
# exit 1 naming only that task's frames, a second submission must render
# only what is missing (the other frames untouched), and the clip must then
# be the local render's again. The cluster is stopped whatever happens.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
bin=$(realpath "$1") src=$(realpath "$2") scratch=$(realpath -m "$3")
source "$src/tests/cli/lib/setup.sh"
fresh_scratch "$scratch"
start_cluster "$scratch/cluster" 2 || {
  fail "the one-node cluster did not start"
  finish farm.slurm
  exit 1
}
[[ -n ${SLURM_CONF:-} ]] || fail "cluster.sh printed no SLURM_CONF"

# 12 frames at 160x90, the camera close enough that the bird is in every
# frame; spp 96 makes a frame take about 0.3 s on one thread,
# so a task can be stopped between its first frame and its last.
scene=$scratch/clip.toml
write_clip_scene "$scene" 12 "160, 90" 96 12 "3, 3.5, -7" "3, 3, 0"
cd "$scratch" || exit 1

farm() {  # farm DIR [flags...]: the array and its check, into DIR
  local dir=$1
  shift
  timeout 600 "$bin" farm "$scene" --out "$scratch/$dir/f.####.png" --tasks 4 --cpus-per-task 1 "$@"
}
frames_in() { ls "$scratch/$1" 2>/dev/null | grep -c '^f\.[0-9]*\.png$'; }
matches_local() {  # matches_local DIR WHAT: all 12 frames byte-identical to the local render
  local f n
  for n in $(seq 12); do
    f=$(printf 'f.%04d.png' "$n")
    cmp -s "$scratch/$1/$f" "$scratch/local/$f" || fail "$2: $f is not the local render's"
  done
}
# squeue lines of this job: "ID_INDEX STATE REASON"
tasks_of() { squeue -h -r -o '%i %T %r' 2>/dev/null | grep -E "^$1(_|\s)" || true; }
wait_gone() {  # wait_gone JOB: until no task of JOB is left; a check job that can never run is cancelled
  local polls=0 line
  while [[ -n $(tasks_of "$1") ]] && ((polls < 600)); do
    while read -r line; do
      [[ $line == *DependencyNeverSatisfied* ]] && scancel "${line%% *}"
    done < <(squeue -h -r -o '%i %T %r' 2>/dev/null)
    sleep 0.2
    polls=$((polls + 1))
  done
}
snapshot() { (cd "$scratch/$1" && stat -c '%n %i %Y %s' f.*.png 2>/dev/null); }

# ---- the local reference, with the ISA the farm pins
farm plan --print-chunks >/dev/null || fail "--print-chunks failed"
farm plan >/dev/null 2>&1 || fail "writing the script failed"
isa=$(grep -o -- '--isa [a-z0-9.]*' "$scratch/plan/clip.sbatch" | head -1 | cut -d' ' -f2)
[[ -n $isa ]] || fail "the script pins no ISA"
timeout 600 "$bin" render "$scene" --out "$scratch/local/f.####.png" --isa "$isa" --quiet ||
  fail "the local render failed"

# ---- 1. a 4-task array, --submit --wait
farm A --submit --wait >"$scratch/A.out" 2>"$scratch/A.err"
rc=$?
[[ $rc == 0 ]] || fail "submit --wait: exit $rc ($(tail -3 "$scratch/A.err" | tr '\n' ' '))"
[[ $(head -1 "$scratch/A.out") =~ ^[0-9]+$ ]] || fail "submit: stdout is not the job id: $(cat "$scratch/A.out")"
(($(frames_in A) == 12)) || fail "submit --wait: $(frames_in A) frames, not 12"
matches_local A "4-task array"
[[ -s $scratch/A/clip.check.json ]] || fail "the check job wrote no clip.check.json"
grep -q '"whole": 12' "$scratch/A/clip.check.json" || fail "the check job did not find 12 whole frames"
ls "$scratch"/A/clip.*_[1-4].log >/dev/null 2>&1 || fail "no task logs next to the frames"

# kill_case DIR HOW: stops task 3 (frames 3, 7, 11) by HOW once its first
# frame is on disk, then checks, resubmits and compares.
kill_case() {
  local dir=$1 how=$2 job polls=0 pid
  job=$(farm "$dir" --submit 2>"$scratch/$dir.err" | head -1)
  [[ $job =~ ^[0-9]+$ ]] || { fail "$how: submit gave no job id"; return; }
  until [[ -e $scratch/$dir/f.0003.png ]] || ((polls > 3000)); do
    sleep 0.02
    polls=$((polls + 1))
  done
  [[ -e $scratch/$dir/f.0003.png ]] || { fail "$how: task 3 wrote no frame"; return; }
  if [[ $how == scancel ]]; then
    scancel "${job}_3" || fail "scancel ${job}_3 failed"
  else
    polls=0
    pid=""
    until [[ -n $pid ]] || ((polls > 1500)); do
      pid=$(pgrep -f -- "--out $scratch/$dir/f.####.png --frames 3-11x4" | head -1)
      sleep 0.02
      polls=$((polls + 1))
    done
    [[ -n $pid ]] || { fail "$how: task 3's render never ran"; return; }
    kill -KILL "$pid" || fail "$how: kill -KILL $pid failed"
  fi
  wait_gone "$job"
  local have=$(frames_in "$dir")
  "$bin" check "$scratch/$dir/f.####.png" --scene "$scene" --isa "$isa" >"$scratch/$dir.check" 2>&1
  rc=$?
  echo "$how: $have of 12 frames on disk after stopping task 3; check exit $rc"
  [[ $rc == 1 ]] || fail "$how: check exit $rc, expected 1: $(tail -1 "$scratch/$dir.check")"
  local named
  named=$(sed -E -n 's/^frame ([0-9]+): .*/\1/p' "$scratch/$dir.check" | tr '\n' ' ')
  [[ -n $named ]] || fail "$how: check named no frame"
  for n in $named; do
    [[ " 7 11 " == *" $n "* ]] || fail "$how: check named frame $n, not one task 3 had left to render"
  done
  before=$(snapshot "$dir")
  farm "$dir" --submit --wait >"$scratch/$dir.out2" 2>"$scratch/$dir.err2"
  rc=$?
  [[ $rc == 0 ]] || fail "$how: the second submission exited $rc"
  # Frames that were whole are untouched (same inode, time and size).
  while read -r name rest; do
    [[ -z $name ]] && continue
    [[ " $named " == *" $((10#${name//[^0-9]/})) "* ]] && continue
    grep -qxF "$name $rest" <(snapshot "$dir") || fail "$how: $name was rendered again"
  done <<<"$before"
  matches_local "$dir" "$how, resubmitted"
  [[ -z $(ls -A "$scratch/$dir" | grep '\.tmp') ]] || fail "$how: temporaries left: $(ls -A "$scratch/$dir" | grep '\.tmp')"
}

# ---- 2. scancel of one array index
kill_case B scancel
# ---- 3. SIGKILL of one task's render process
kill_case C SIGKILL

finish farm.slurm "$(frames_in A) frames on the cluster"
