#!/usr/bin/env bash
# A frame does not depend on the run that made it: rendered twice, and with 1
# and with 2 threads, every channel of every pixel (beauty and the EXR AOVs)
# is the same, bit for bit.
#   determinism.sh WINGBEAT SOURCE SCRATCH twice|threads
set -uo pipefail
WINGBEAT=$1 SOURCE=$2 SCRATCH=$3 CASE=$4
rm -rf "${SCRATCH:?}/$CASE"
mkdir -p "$SCRATCH/$CASE"
render() {  # SCENE FRAME OUT-PATTERN [extra flags]
  local scene=$1 frame=$2 out=$3
  shift 3
  (cd "$SOURCE" && "$WINGBEAT" render "scenes/$scene.toml" --frames "$frame" \
    --resolution 192x108 --spp 4 --isa avx2 --quiet --out "$out" "$@")
}
case $CASE in
  twice)
    a="$SCRATCH/$CASE/a.####.exr" b="$SCRATCH/$CASE/b.####.exr"
    render fig5_2_natural 20 "$a" && render fig5_2_natural 20 "$b" || exit 1
    ;;
  threads)
    a="$SCRATCH/$CASE/one.####.exr" b="$SCRATCH/$CASE/two.####.exr"
    render fig5_3_paper 40 "$a" --threads 1 && render fig5_3_paper 40 "$b" --threads 2 || exit 1
    ;;
  *) echo "unknown case $CASE" >&2; exit 1 ;;
esac
# --fail 0 --warn 0: any difference in any channel is a failure.
"$WINGBEAT" compare "$a" "$b" --fail 0 --warn 0 --hardfail 0 \
  --diff "$SCRATCH/$CASE/diff.####.png" || {
  echo "FAILED: the two renders differ (heat map in $SCRATCH/$CASE/)" >&2
  exit 1
}
