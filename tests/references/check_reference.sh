#!/usr/bin/env bash
# One reference test: renders KIND/NAME (a scene or a still) the way its
# reference was made and compares the two with thresholds.txt. With
# WINGBEAT_UPDATE_REFERENCES=1 it writes the render into tests/references/
# instead (or into NAME-$WINGBEAT_REFERENCE_VARIANT.png, an alternate for
# another platform), replacing the file only if a pixel changed, so that an
# unchanged reference never shows up in review.
#   check_reference.sh WINGBEAT SOURCE SCRATCH scene|still NAME
set -uo pipefail
WINGBEAT=$1 SOURCE=$2 SCRATCH=$3 KIND=$4 NAME=$5
# shellcheck source=lib.sh
. "$SOURCE/tests/references/lib.sh"

mkdir -p "$SCRATCH"
reference="$REFERENCES/$KIND/$NAME.png"
render="$SCRATCH/$KIND-$NAME.png"
rm -f "$render"

if [ "${WINGBEAT_UPDATE_REFERENCES:-0}" = 1 ]; then
  # Another ISA than the pinned one makes an alternate named after it.
  variant=${WINGBEAT_REFERENCE_VARIANT:-}
  [ -z "$variant" ] && [ "$REFERENCE_ISA" != avx2 ] && variant=$REFERENCE_ISA
  target="$REFERENCES/$KIND/$NAME${variant:+-$variant}.png"
  # A scene keeps the frame its reference shows (an alternate, the main
  # reference's); a new one takes the middle.
  frame=""
  if [ "$KIND" = scene ]; then
    for shown in "$target" "$reference"; do
      [ -f "$shown" ] && frame=$(recorded_frame "$shown") && [ -n "$frame" ] && break
    done
  fi
  render_reference "$KIND" "$NAME" "$render" "$frame" || {
    echo "FAILED: could not render $KIND $NAME" >&2
    exit 1
  }
  # Kept when no pixel changed and it records the same Embree: a new file
  # for the same picture would be noise in review.
  made_with() { recorded_all "$1" | cut -f2- | grep '^wingbeat:embree_' | sort; }
  if [ -f "$target" ] && "$WINGBEAT" compare "$target" "$render" --fail 0 --warn 0 -q >/dev/null &&
    [ "$(made_with "$target")" = "$(made_with "$render")" ]; then
    echo "unchanged: ${target#"$SOURCE"/}"
  else
    mkdir -p "$(dirname "$target")"
    cp "$render" "$target.tmp" && mv "$target.tmp" "$target"
    echo "updated: ${target#"$SOURCE"/} ($(recorded "$target" wingbeat:embree_version)" \
      "$(recorded "$target" wingbeat:embree_isa))"
  fi
  exit 0
fi

if [ ! -f "$reference" ]; then
  echo "FAILED: no reference ${reference#"$SOURCE"/} for $KIND $NAME;" \
    "make it with tools/update-references.sh and commit it" >&2
  exit 1
fi
frame=""
if [ "$KIND" = scene ]; then
  frame=$(recorded_frame "$reference")
  [ -n "$frame" ] || {
    echo "FAILED: ${reference#"$SOURCE"/} has no wingbeat:frame attribute; regenerate it" >&2
    exit 1
  }
fi
# A scene that no longer renders fails here, loudly, never as a skip.
render_reference "$KIND" "$NAME" "$render" "$frame" || {
  echo "FAILED: $KIND $NAME does not render (see the error above)" >&2
  exit 1
}

# shellcheck disable=SC2207
thresholds=($(threshold_args))
while read -r candidate; do
  out=$("$WINGBEAT" compare "$candidate" "$render" "${thresholds[@]}" 2>&1)
  rc=$?
  if [ $rc -le 1 ]; then
    echo "$out"
    echo "matches ${candidate#"$SOURCE"/}$([ $rc = 1 ] && echo ', with differences within the thresholds')"
    exit 0
  fi
done < <(reference_candidates "$KIND" "$NAME")

# Failed against every candidate: the numbers, a heat map and a report
# against the main reference, and what each was made with.
report="$SCRATCH/$KIND-$NAME-report"
"$WINGBEAT" compare "$reference" "$render" "${thresholds[@]}" \
  --diff "$SCRATCH/$KIND-$NAME-diff.png" --report "$report"
echo "FAILED: $KIND $NAME differs from ${reference#"$SOURCE"/}" \
  "(made with Embree $(recorded "$reference" wingbeat:embree_version)" \
  "$(recorded "$reference" wingbeat:embree_isa); this run: Embree" \
  "$(recorded "$render" wingbeat:embree_version) $(recorded "$render" wingbeat:embree_isa))."
echo "  Look at $report/index.html. If the change is intended, run" \
  "tools/update-references.sh and commit the changed reference."
exit 1
