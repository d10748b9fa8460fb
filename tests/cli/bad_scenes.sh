#!/usr/bin/env bash
# Every tests/bad_scenes/*.toml through the real command, both ways a scene is
# used (`render` and `motion`): exit 2, the fragment of its first line
# ("# expect: <fragment>") in stderr, and nothing written at all.
# Arguments: the wingbeat binary, the source dir, a scratch dir.
set -uo pipefail
source "$(dirname "$0")/lib/setup.sh"
cli_test "$@"
checked=0

for scene in "$src"/tests/bad_scenes/*.toml; do
  name=$(basename "$scene")
  IFS= read -r first <"$scene" || true
  expect=${first#\# expect: }
  if [[ "$first" != "# expect: "* || -z "$expect" ]]; then
    fail "$name: its first line must be '# expect: <message fragment>'"
    continue
  fi
  for args in "render --out $work/x/frame.####.png" "motion --csv $work/x.csv"; do
    command=${args%% *}
    # shellcheck disable=SC2086  # $args: the command and its flags, no spaces in a word
    expect_bad "$expect" "$bin" $command "$scene" ${args#* }
    checked=$((checked + 1))
    [[ "$err" == *"$scene"* ]] || fail "$name ($command): the message does not name the file: $err"
    [[ ! -s "$scratch/stdout" ]] || fail "$name ($command): wrote to stdout: $(head -c 200 "$scratch/stdout")"
  done
done

((checked >= 60)) || fail "only $checked runs; expected at least 30 bad scenes, each run twice"
finish bad_scenes "$checked runs"
