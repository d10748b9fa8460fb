#!/usr/bin/env bash
# Every tests/bad_scenes/*.toml through the real command, both ways a scene is
# used (`render` and `motion`): exit 2, the fragment of its first line
# ("# expect: <fragment>") in stderr, and nothing written at all.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
bin=$1 src=$2 scratch=$3
source "$(dirname "$0")/lib/setup.sh"
fresh_scratch "$scratch"
work=$scratch/out
checked=0

for scene in "$src"/tests/bad_scenes/*.toml; do
  name=$(basename "$scene")
  IFS= read -r first <"$scene" || true
  expect=${first#\# expect: }
  if [[ "$first" != "# expect: "* || -z "$expect" ]]; then
    fail "$name: its first line must be '# expect: <message fragment>'"
    continue
  fi
  for command in render motion; do
    rm -rf "$work"
    mkdir -p "$work"
    if [[ $command == render ]]; then
      args=(render "$scene" --out "$work/x/frame.####.png")
    else
      args=(motion "$scene" --csv "$work/x.csv")
    fi
    "$bin" "${args[@]}" >"$scratch/stdout" 2>"$scratch/stderr"
    rc=$?
    err=$(<"$scratch/stderr")
    checked=$((checked + 1))
    [[ $rc == 2 ]] || fail "$name ($command): exit $rc, expected 2; stderr: $err"
    [[ "$err" == *"$expect"* ]] || fail "$name ($command): stderr lacks '$expect'; it was: $err"
    [[ "$err" == *"$scene"* ]] || fail "$name ($command): the message does not name the file: $err"
    written=$(find "$work" -mindepth 1 | head -n 5)
    [[ -z "$written" ]] || fail "$name ($command): wrote $written"
    [[ ! -s "$scratch/stdout" ]] || fail "$name ($command): wrote to stdout: $(head -c 200 "$scratch/stdout")"
  done
done

((checked >= 60)) || fail "only $checked runs; expected at least 30 bad scenes, each run twice"
finish bad_scenes "$checked runs"
