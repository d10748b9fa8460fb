#!/usr/bin/env bash
# Nothing lost. A real render process is stopped mid-sequence by SIGKILL, by
# SIGINT and by SIGTERM; each time the frames on disk must be whole (byte for
# byte those of an uninterrupted render), SIGINT/SIGTERM must exit 130 and leave
# no temporary file, and `--resume` must render exactly the frames that are
# missing or unreadable and finish a sequence identical to the uninterrupted one.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"

# 12 frames of about 0.1 s each (Release; several times that under ASan), so
# there is time to stop the render between frames and inside one.
frames=12
scene=$scratch/clip.toml
write_clip_scene "$scene" "$frames" "160, 90" 12 12 "15, 6, -25" "15, 6, 0"

render() {  # render DIR [flags...]
  local dir=$1
  shift
  timeout 600 "$bin" render "$scene" --out "$dir/frame.####.png" "$@"
}
names() { ls -A "$1" 2>/dev/null; }                       # every entry, hidden ones too
frames_in() { ls "$1" 2>/dev/null | grep -c '^frame\.[0-9]*\.png$'; }
temps_in() { ls -A "$1" 2>/dev/null | grep -E '\.tmp|wingbeat-probe' || true; }

# Every frame file in DIR is byte-identical to the reference's.
frames_match_reference() {
  local dir=$1 what=$2 f
  for f in "$dir"/frame.*.png; do
    [[ -e $f ]] || continue
    cmp -s "$f" "A/$(basename "$f")" || fail "$what: $(basename "$f") differs from the uninterrupted render"
  done
}

# Frame numbers in a progress log: those rendered, or those skipped.
rendered_in() { sed -E -n '/skipped$/d; s/^frame ([0-9]+)[ /(].*/\1/p' "$1" | sort -n | tr '\n' ' '; }
skipped_in() { sed -E -n '/skipped$/!d; s/^frame ([0-9]+)[ /(].*/\1/p' "$1" | sort -n | tr '\n' ' '; }

# Starts a render into DIR, sends SIGNAL once at least 3 frames are on disk,
# and sets `rc` to how it ended.
interrupt_render() {
  local dir=$1 signal=$2 pid polls=0
  "$bin" render "$scene" --out "$dir/frame.####.png" >"$scratch/$signal.out" 2>"$scratch/$signal.err" &
  pid=$!
  while (($(frames_in "$dir") < 3)) && kill -0 "$pid" 2>/dev/null && ((polls < 60000)); do
    sleep 0.01
    polls=$((polls + 1))
  done
  kill -s "$signal" "$pid" 2>/dev/null || fail "$signal: the render ended before it could be stopped"
  { wait "$pid"; } 2>/dev/null  # no "Killed" notice from bash
  rc=$?
}

cd "$scratch" || exit 1

# The reference: uninterrupted.
render A --quiet || fail "the uninterrupted render failed"
(($(frames_in A) == frames)) || fail "the uninterrupted render wrote $(frames_in A) frames, not $frames"
[[ -z $(temps_in A) ]] || fail "the uninterrupted render left $(temps_in A)"

# ---- SIGKILL, then --resume
interrupt_render B KILL
[[ $rc == 137 ]] || fail "SIGKILL: exit $rc, expected 137 (killed)"
kept=$(frames_in B)
echo "SIGKILL: $kept of $frames frames were on disk; left behind: $(temps_in B | tr '\n' ' ')"
((kept >= 3 && kept < frames)) || fail "SIGKILL landed after $kept frames; expected mid-sequence"
# What is visible is whole: every frame on disk is the finished frame.
frames_match_reference B "after SIGKILL"
(($(temps_in B | wc -l) <= 1)) || fail "SIGKILL left more than the one frame in flight: $(temps_in B)"

# Make some frames unreadable, as a crash of the disk or a careless copy would:
# frame 1 cut in half, frame 11 empty, frame 12 not an image. And a temporary
# that a killed writer (a process that no longer exists) left.
size=$(stat -c %s B/frame.0001.png)
truncate -s $((size / 2)) B/frame.0001.png
: >B/frame.0011.png
echo "not a png" >B/frame.0012.png
true &
dead=$!
wait "$dead"
head -c 100 A/frame.0005.png >"B/.frame.0005.tmp$dead.png"
expected=""
for ((f = 1; f <= frames; f++)); do
  name=$(printf 'frame.%04d.png' "$f")
  if ((f == 1 || f == 11 || f == 12)) || ! cmp -s "B/$name" "A/$name"; then expected+="$f "; fi
done

render B --resume >"$scratch/resume.out" 2>"$scratch/resume.err" || fail "--resume: exit $?: $(<"$scratch/resume.err")"
got=$(rendered_in "$scratch/resume.err")
[[ "$got" == "$expected" ]] || fail "--resume rendered frames '$got', expected exactly '$expected'"
skipped=$(skipped_in "$scratch/resume.err")
echo "--resume after SIGKILL rendered: $got; skipped: $skipped"
grep -q "removed B/.frame.0005.tmp$dead.png, left by a render that was killed" "$scratch/resume.err" ||
  fail "--resume did not report removing the dead writer's temporary: $(<"$scratch/resume.err")"
[[ -z $(temps_in B) ]] || fail "after --resume, temporary files remain: $(temps_in B)"
[[ "$(names A)" == "$(names B)" ]] || fail "after --resume B holds '$(names B | tr '\n' ' ')', A '$(names A | tr '\n' ' ')'"
for ((f = 1; f <= frames; f++)); do
  name=$(printf 'frame.%04d.png' "$f")
  cmp -s "A/$name" "B/$name" || fail "after --resume $name is not byte-identical to the uninterrupted render"
done

# A second --resume finds nothing to do and changes nothing.
render B --resume >/dev/null 2>"$scratch/resume2.err" || fail "second --resume failed"
[[ -z $(rendered_in "$scratch/resume2.err") ]] || fail "second --resume rendered $(rendered_in "$scratch/resume2.err")"
grep -q "resume: 0 frames rendered, $frames already complete on disk" "$scratch/resume2.err" ||
  fail "second --resume summary: $(<"$scratch/resume2.err")"

# --resume does not trust a frame made with other settings.
render B --resume --spp 4 --frames 2 >/dev/null 2>"$scratch/resume3.err" || fail "--resume --spp 4 failed"
[[ $(rendered_in "$scratch/resume3.err") == "2 " ]] || fail "--resume with another --spp kept frame 2 made with spp 12"

# ---- SIGINT and SIGTERM: exit 130, whole frames only, no temporary left.
for signal in INT TERM; do
  dir=$signal
  interrupt_render "$dir" "$signal"
  [[ $rc == 130 ]] || fail "SIG$signal: exit $rc, expected 130; stderr: $(<"$scratch/$signal.err")"
  grep -q "interrupted by SIG$signal" "$scratch/$signal.err" || fail "SIG$signal: no message: $(<"$scratch/$signal.err")"
  kept=$(frames_in "$dir")
  echo "SIG$signal: exit $rc after $kept of $frames frames; $(tail -n1 "$scratch/$signal.err")"
  ((kept >= 3 && kept < frames)) || fail "SIG$signal landed after $kept frames; expected mid-sequence"
  [[ -z $(temps_in "$dir") ]] || fail "SIG$signal left the frame in flight behind: $(temps_in "$dir")"
  frames_match_reference "$dir" "after SIG$signal"
  render "$dir" --resume >/dev/null 2>"$scratch/$signal.resume.err" || fail "--resume after SIG$signal failed"
  n=$(rendered_in "$scratch/$signal.resume.err" | wc -w)
  ((n == frames - kept)) || fail "--resume after SIG$signal rendered $n frames, expected $((frames - kept))"
  [[ "$(names A)" == "$(names "$dir")" ]] || fail "after SIG$signal and --resume: $(names "$dir" | tr '\n' ' ')"
  frames_match_reference "$dir" "after SIG$signal and --resume"
done

finish kill_resume
