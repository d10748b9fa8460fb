#!/usr/bin/env bash
# Fuzzes scene parsing and validation (tests/fuzz/fuzz_scene.cpp) with
# libFuzzer under AddressSanitizer + UndefinedBehaviorSanitizer for $1 seconds
# (default 60). Fails on any crash, sanitizer report, leak, timeout (a hang) or
# out-of-memory. What it finds is kept as regression cases:
#   tests/fuzz/crashes/<kind>-<sha1>       the input byte for byte; replayed
#                                          first by every run, and by the unit
#                                          test FuzzRegressions.*
#   tests/bad_scenes/fuzz_<sha8>.toml      the input under an "# expect: error:"
#                                          line; refine the line once it is fixed
# The corpus grows in build-fuzz/corpus from the seeds scenes/*.toml and
# tests/bad_scenes/*.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
build="build-fuzz"
jobs=${WINGBEAT_JOBS:-2}

mkdir -p "$build"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_CXX_FLAGS= \
  -DWINGBEAT_FUZZ=ON >"$build/configure.log" 2>&1 || { cat "$build/configure.log"; exit 1; }
cmake --build "$build" -j "$jobs" --target fuzz_scene fuzz_gltf

# fuzz PREFIX FUZZER FLAGS...: replays the kept crashes tests/fuzz/crashes/PREFIX*
# (each once: any failing again is a regression), then FUZZER for $seconds over
# $build/PREFIXcorpus, seeded from $build/PREFIXseeds; fails on what it finds
# (kept by keep_PREFIX FILE KIND SHA1). Its log is $build/PREFIXfuzz.log.
fuzz() {
  local prefix=$1 fuzzer=$2
  shift 2
  local log=$build/${prefix}fuzz.log corpus=$build/${prefix}corpus artifacts=$build/${prefix}artifacts
  local regressions=(tests/fuzz/crashes/"${prefix//_/-}"*) rc=0
  if ((${#regressions[@]})); then
    echo "fuzz: replaying ${#regressions[@]} regression case(s) from tests/fuzz/crashes/"
    "$fuzzer" "${regressions[@]}" >"$build/${prefix}replay.log" 2>&1 || {
      cat "$build/${prefix}replay.log"
      echo "fuzz: FAILED: a case in tests/fuzz/crashes/ crashes again" >&2
      exit 1
    }
  fi
  "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 "$@" -artifact_prefix="$artifacts/" \
    -print_final_stats=1 "$corpus" "$build/${prefix}seeds" >"$log" 2>&1 || rc=$?
  stat() { sed -n "s/^stat::$1: *//p" "$log" | tail -n1; }
  local found=("$artifacts"/*) f sum
  echo "fuzz ${fuzzer##*_}: $(stat number_of_executed_units) executions in ${seconds} s" \
    "($(stat average_exec_per_sec)/s), corpus $(ls "$corpus" | wc -l) inputs," \
    "peak RSS $(stat peak_rss_mb) MB, ${#found[@]} failing input(s)"
  if ((rc != 0 || ${#found[@]})); then
    grep -E -A40 'ERROR|runtime error|SUMMARY|deadly|timeout|out-of-memory' "$log" | head -80 >&2
    for f in "${found[@]}"; do
      sum=$(sha1sum "$f" | cut -c1-40)
      "keep_${prefix}" "$f" "$(basename "$f" | cut -d- -f1)" "$sum"
    done
    echo "fuzz: FAILED (libFuzzer exit $rc); log in $log" >&2
    exit 1
  fi
}

# A scene crash is also a bad scene, under an "# expect: error:" line.
keep_() {
  cp "$1" "tests/fuzz/crashes/$2-$3"
  { printf '# expect: error:\n'; cat "$1"; } >"tests/bad_scenes/fuzz_${3:0:8}.toml"
  echo "fuzz: kept $1 as tests/fuzz/crashes/$2-$3 and tests/bad_scenes/fuzz_${3:0:8}.toml" >&2
}
keep_gltf_() {
  cp "$1" "tests/fuzz/crashes/gltf-$2-$3"
  echo "fuzz: kept $1 as tests/fuzz/crashes/gltf-$2-$3" >&2
}

rm -rf "$build/seeds" "$build/artifacts"
mkdir -p "$build/seeds" "$build/corpus" "$build/artifacts" tests/fuzz/crashes
cp scenes/*.toml tests/bad_scenes/* "$build/seeds"/
# The murmuration's 100 000 birds make every run of it slow, not new paths.
rm -f "$build/seeds/murmuration.toml"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
shopt -s nullglob
# The scene fuzzer replays every kept crash, the glTF ones too.
fuzz "" "$build/fuzz_scene" -dict=tests/fuzz/scene.dict

# The glTF readers, bird and prop (tests/fuzz/fuzz_gltf.cpp), for as long
# again, seeded with the tower prop and exported birds (one bird, one frame:
# what a user file looks like) when the Release build is there. Crashes are kept as
# tests/fuzz/crashes/gltf-<kind>-<sha1>, replayed first like the scene's.
gseeds=$build/gltf_seeds
rm -rf "$gseeds" "$build/gltf_artifacts"
mkdir -p "$gseeds" "$build/gltf_corpus" "$build/gltf_artifacts"
if [ -x build/wingbeat ]; then
  for species in 0 1 2; do
    build/wingbeat export scenes/lineup.toml --bird "$species" --no-route --no-camera --frames 1 \
      -o "$gseeds/bird$species.glb"
    build/wingbeat export scenes/lineup.toml --bird "$species" --no-route --no-camera --frames 1 \
      -o "$gseeds/bird$species.gltf"
  done
fi
# A prop as the build makes it: the tower (binary glTF with an embedded PNG).
python3 tools/props/make_tower.py "$gseeds/tower.glb"
fuzz gltf_ "$build/fuzz_gltf" -max_len=1048576
