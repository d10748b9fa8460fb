#!/usr/bin/env bash
# Every scene in scenes/ and every still in stills.txt has a reference, and
# every reference file belongs to one: a new scene cannot slip by without a
# reference test, nor a deleted one leave a stale image behind.
#   complete.sh WINGBEAT SOURCE SCRATCH
set -uo pipefail
SOURCE=$2  # $1, the binary, is not needed here
# shellcheck source=lib.sh
. "$SOURCE/tests/references/lib.sh"
status=0
for scene in "$SOURCE"/scenes/*.toml; do
  name=$(basename "$scene" .toml)
  [ -f "$REFERENCES/scene/$name.png" ] || {
    echo "missing: tests/references/scene/$name.png (scene $name)"
    status=1
  }
done
while read -r name _; do
  [ -f "$REFERENCES/still/$name.png" ] || {
    echo "missing: tests/references/still/$name.png (still $name in stills.txt)"
    status=1
  }
done < <(grep -v '^[[:space:]]*\(#\|$\)' "$REFERENCES/stills.txt")
files=()
for file in "$REFERENCES"/scene/*.png "$REFERENCES"/still/*.png; do
  [ -f "$file" ] && files+=("$file")
done
attributes=$(recorded_all "${files[@]}")
for file in "${files[@]}"; do
  kind=$(basename "$(dirname "$file")") stem=$(basename "$file" .png) owned=0
  # NAME.png or an alternate NAME-<variant>.png of a scene or still.
  while [ -n "$stem" ]; do
    if { [ "$kind" = scene ] && [ -f "$SOURCE/scenes/$stem.toml" ]; } ||
      { [ "$kind" = still ] && still_args "$stem" >/dev/null 2>&1; }; then
      owned=1
      break
    fi
    [ "${stem%-*}" = "$stem" ] && break
    stem=${stem%-*}
  done
  [ $owned = 1 ] || {
    echo "stale: ${file#"$SOURCE"/} belongs to no scene or still"
    status=1
  }
  # What made a reference, so that a failure on another machine can be told
  # from a change. `wingbeat still` does not record Embree yet: a note, not a
  # failure, for stills until it does.
  for attribute in wingbeat:embree_version wingbeat:embree_isa; do
    grep -q "^$file	$attribute	." <<<"$attributes" && continue
    if [ "$kind" = scene ]; then
      echo "unrecorded: ${file#"$SOURCE"/} has no $attribute attribute"
      status=1
    else
      echo "note: ${file#"$SOURCE"/} has no $attribute attribute (wingbeat still does not write it)"
    fi
  done
done
[ $status = 0 ] && echo "every scene and still has its reference"
exit $status
