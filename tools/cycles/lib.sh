# Shared by tools/bench-vs-cycles.sh and tools/quality-vs-cycles.sh: the
# frame as wingbeat renders it and as Blender's Cycles does
# (tools/cycles/wingbeat_scene.py builds the Blender scene).

cycles_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
repo=$(cd "$cycles_dir/../.." && pwd)
bin=${WINGBEAT:-$repo/${WINGBEAT_BUILD_DIR:-build}/wingbeat}

die() {
  echo "$(basename "$0"): $*" >&2
  exit 1
}

[[ -x $bin ]] || die "no wingbeat binary at $bin (build first, or set WINGBEAT=...)"
command -v blender >/dev/null || die "blender is not installed (tools/install-deps.sh)"

# read_options "NAME..." ARGS...: each `--NAME VALUE` of ARGS sets the variable
# NAME (a '-' in it read as '_'), defaults set before the call; an option not
# in the list, or one without a value, ends the script. Then --resolution WxH
# gives $w and $h.
read_options() {
  local names=" $1 " name
  shift
  while (($#)); do
    name=${1#--}
    [[ $1 == --* && $names == *" $name "* ]] || die "unknown argument '$1' (see the comment at the top)"
    (($# >= 2)) || die "$1 needs a value"
    printf -v "${name//-/_}" '%s' "$2"
    shift 2
  done
  [[ $resolution =~ ^([0-9]+)x([0-9]+)$ ]] || die "--resolution: expected WxH, got '$resolution'"
  w=${BASH_REMATCH[1]} h=${BASH_REMATCH[2]}
}

# scene_with SRC DST TABLE KEY VALUE...: DST is SRC with KEY = VALUE set in
# [TABLE] (replacing the key where the table has it, adding the table if need be).
scene_with() {
  local src=$1 dst=$2 table=$3
  shift 3
  awk -v table="$table" -v pairs="$*" '
    BEGIN { n = split(pairs, kv, " "); for (i = 1; i < n; i += 2) want[kv[i]] = kv[i + 1] }
    function flush() { if (inside && !done) { for (k in want) print k " = " want[k]; done = 1 } }
    /^\[/ { flush(); inside = ($0 == "[" table "]") }
    { if (inside) { split($0, w, /[ =]/); if (w[1] in want) next } print }
    END { flush(); if (!done) { print "[" table "]"; for (k in want) print k " = " want[k] } }
  ' "$src" >"$dst"
}

# The frame's seconds as wingbeat's progress log reports it (update +
# integrate; not the file write, as Cycles' render call is timed without
# its write), the fastest of `repeat` runs, and that run's CPU seconds (user
# + system of the whole process: loading and writing too, so an upper bound).
# wingbeat_seconds SCENE FRAME W H SPP THREADS REPEAT OUT.png → "SECONDS CPU"
wingbeat_seconds() {
  local scene=$1 frame=$2 w=$3 h=$4 spp=$5 threads=$6 repeat=$7 out=$8 best="" cpu="" s c k
  for ((k = 0; k < repeat; k++)); do
    s=$( { TIMEFORMAT='cpu %U %S'; time "$bin" render "$scene" --frames "$frame" \
      --resolution "${w}x$h" --spp "$spp" --threads "$threads" --out "${out%.png}.####.png" \
      2>&1 >/dev/null; } 2>&1)
    c=$(sed -n 's/^cpu \([0-9.]*\) \([0-9.]*\)$/\1 \2/p' <<<"$s")
    s=$(sed -n -E 's/^frame [0-9]+ \([0-9]+\/[0-9]+\) .* ([0-9.]+) s [0-9.]+ Mrays\/s$/\1/p' <<<"$s")
    [[ -n $s && -n $c ]] || die "wingbeat render of $scene printed no frame time"
    read -r best cpu < <(python3 -c "import sys; s, u, y, b, c = sys.argv[1:]; s = float(s)
print(*((s, float(u) + float(y)) if s < float(b) else (b, c)))" "$s" $c "${best:-inf}" "${cpu:-inf}")
  done
  mv "$(printf '%s.%04d.png' "${out%.png}" "$frame")" "$out"
  echo "$best $cpu"
}

# cycles_run LOGFILE ARGS...: wingbeat_scene.py in Blender; prints its JSON.
cycles_run() {
  local log=$1
  shift
  blender -b --factory-startup -noaudio --python-exit-code 1 -P "$cycles_dir/wingbeat_scene.py" \
    -- --threads "$threads" "$@" >"$log" 2>&1 || die "Blender failed: $(tail -n 5 "$log")"
  sed -n 's/^cycles: //p' "$log" | tail -n 1 | grep . || die "no result line from Blender in $log"
}
