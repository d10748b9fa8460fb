# Shared by the reference tests and tools/update-references.sh: where the
# references live, how each is rendered, and the thresholds they are held to.
# Sourced with WINGBEAT (the binary) and SOURCE (the source tree) set.

REFERENCES="$SOURCE/tests/references"

# Embree's ISA is pinned because its kernels for different ISAs differ in a
# few edge pixels. A machine without AVX2 (where Embree refuses isa=avx2) can
# set WINGBEAT_REFERENCE_ISA=sse4.2 and keep alternates NAME-sse4.2.png.
REFERENCE_ISA=${WINGBEAT_REFERENCE_ISA:-avx2}

# Every scene reference is this render of the scene's middle frame: small and
# few samples, so that the whole suite stays well under two minutes on 2 cores.
SCENE_RENDER_ARGS=(--resolution 192x108 --spp 4 --isa "$REFERENCE_ISA")

# FLAG VALUE pairs (after the first argument) whose flag does not occur in
# the first argument: the fixed render flags that a test's own flags
# (--spp 5) replace.
without_flags_of() {
  local given=" $1 " kept=()
  shift
  while [ $# -ge 2 ]; do
    [[ $given == *" $1 "* ]] || kept+=("$1" "$2")
    shift 2
  done
  echo "${kept[@]}"
}

# The thresholds as arguments of `wingbeat compare` (comments and blank lines
# of thresholds.txt dropped).
threshold_args() {
  grep -v '^[[:space:]]*\(#\|$\)' "$REFERENCES/thresholds.txt" | tr '\n' ' '
}

# The frame a reference shows, from its wingbeat:frame attribute.
recorded_frame() {
  iinfo -v "$1" | sed -n 's/^ *wingbeat:frame: "\{0,1\}\([-0-9]*\)"\{0,1\}$/\1/p'
}

# One attribute of an image, for messages ("" when absent).
recorded() {
  iinfo -v "$1" | sed -n "s/^ *$2: \"\{0,1\}\([^\"]*\)\"\{0,1\}\$/\1/p"
}

# "FILE<TAB>ATTRIBUTE<TAB>VALUE" lines for the wingbeat attributes of many
# files, from one iinfo run (OpenImageIO takes a while to start).
recorded_all() {
  iinfo -v "$@" | awk '
    /^[^ ].* : +[0-9]+ x / { file = $0; sub(/ +: +[0-9]+ x .*/, "", file) }
    /^ *wingbeat:/ { name = $1; sub(/:$/, "", name); value = $0; sub(/^[^:]*:[^:]*: /, "", value)
                     gsub(/"/, "", value); print file "\t" name "\t" value }'
}

# The middle frame of a scene's clip, from the motion record (one CSV row per
# frame and bird, the frame first).
middle_frame() {
  local last
  last=$(cd "$SOURCE" && "$WINGBEAT" motion "scenes/$1.toml" | tail -n +2 | cut -d, -f1 | sort -n | tail -1)
  [ -n "$last" ] || return 1
  echo $(((last + 1) / 2))
}

# The `wingbeat still` arguments of a still reference, from stills.txt, with
# the ISA REFERENCE_ISA.
still_args() {
  awk -v name="$1" -v isa="$REFERENCE_ISA" '
    $1 == name { $1 = ""; for (i = 2; i < NF; ++i) if ($i == "--isa") $(i + 1) = isa
                 print; found = 1 }
    END { exit !found }' "$REFERENCES/stills.txt"
}

# Renders reference KIND/NAME into OUT (a .png), with any further flags
# (render_reference scene NAME OUT FRAME [flags]). Run from the source tree
# with relative scene paths, so that the wingbeat:scene attribute reads
# "scenes/x.toml" on every checkout. An empty FRAME (scenes only) is the
# middle of the clip.
render_reference() {
  local kind=$1 name=$2 out=$3 frame=$4
  shift 4
  if [ "$kind" = scene ]; then
    [ -n "$frame" ] || frame=$(middle_frame "$name") || return 1
    local tmp_dir
    tmp_dir=$(dirname "$out")/.render-$(basename "$out" .png)
    rm -rf "$tmp_dir"
    # shellcheck disable=SC2046  # the flags are words, split on purpose
    (cd "$SOURCE" && "$WINGBEAT" render "scenes/$name.toml" --frames "$frame" \
      $(without_flags_of "$*" "${SCENE_RENDER_ARGS[@]}") "$@" --quiet \
      --out "$tmp_dir/frame.####.png") || return 1
    mv "$tmp_dir"/frame.*.png "$out" && rm -rf "$tmp_dir"
  else
    local args
    args=$(still_args "$name") || { echo "no still '$name' in stills.txt" >&2; return 1; }
    # shellcheck disable=SC2086  # the arguments are words, as written in stills.txt
    (cd "$SOURCE" && "$WINGBEAT" still $args "$@" -o "$out") || return 1
  fi
}

# The committed reference of KIND/NAME and its platform alternates
# (NAME-<variant>.png), as OpenImageIO's test suite allows; an alternate is
# not another reference's own file.
reference_candidates() {
  local kind=$1 name=$2 file stem
  echo "$REFERENCES/$kind/$name.png"
  for file in "$REFERENCES/$kind/$name"-*.png; do
    [ -f "$file" ] || continue
    stem=$(basename "$file" .png)
    [ -f "$SOURCE/scenes/$stem.toml" ] && continue
    still_args "$stem" >/dev/null 2>&1 && continue
    echo "$file"
  done
}
