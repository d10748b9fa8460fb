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

fuzzer=$build/fuzz_scene
seeds=$build/seeds
corpus=$build/corpus
artifacts=$build/artifacts
rm -rf "$seeds" "$artifacts"
mkdir -p "$seeds" "$corpus" "$artifacts" tests/fuzz/crashes
cp scenes/*.toml tests/bad_scenes/* "$seeds"/
# The murmuration's 100 000 birds make every run of it slow, not new paths.
rm -f "$seeds/murmuration.toml"
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

# Old crashes first: each file is run once, and any of them failing again is
# a regression.
shopt -s nullglob
regressions=(tests/fuzz/crashes/*)
if ((${#regressions[@]})); then
  echo "fuzz: replaying ${#regressions[@]} regression case(s) from tests/fuzz/crashes/"
  "$fuzzer" "${regressions[@]}" >"$build/replay.log" 2>&1 || {
    cat "$build/replay.log"
    echo "fuzz: FAILED: a case in tests/fuzz/crashes/ crashes again" >&2
    exit 1
  }
fi

rc=0
"$fuzzer" -max_total_time="$seconds" -dict=tests/fuzz/scene.dict -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$artifacts/" -print_final_stats=1 "$corpus" "$seeds" >"$build/fuzz.log" 2>&1 ||
  rc=$?

stat() { sed -n "s/^stat::$1: *//p" "$build/fuzz.log" | tail -n1; }
found=("$artifacts"/*)
echo "fuzz: $(stat number_of_executed_units) executions in ${seconds} s" \
  "($(stat average_exec_per_sec)/s), corpus $(ls "$corpus" | wc -l) inputs," \
  "peak RSS $(stat peak_rss_mb) MB, ${#found[@]} failing input(s)"

if ((rc != 0 || ${#found[@]})); then
  grep -E -A40 'ERROR|runtime error|SUMMARY|deadly|timeout|out-of-memory' "$build/fuzz.log" | head -80 >&2
  for f in "${found[@]}"; do
    sum=$(sha1sum "$f" | cut -c1-40)
    kind=$(basename "$f" | cut -d- -f1)
    cp "$f" "tests/fuzz/crashes/$kind-$sum"
    { printf '# expect: error:\n'; cat "$f"; } >"tests/bad_scenes/fuzz_${sum:0:8}.toml"
    echo "fuzz: kept $f as tests/fuzz/crashes/$kind-$sum and tests/bad_scenes/fuzz_${sum:0:8}.toml" >&2
  done
  echo "fuzz: FAILED (libFuzzer exit $rc); log in $build/fuzz.log" >&2
  exit 1
fi

# The glTF readers, bird and prop (tests/fuzz/fuzz_gltf.cpp), for as long
# again, seeded with the tower prop and exported birds (one bird, one frame:
# what a user file looks like) when the Release build is there. Crashes are kept as
# tests/fuzz/crashes/gltf-<kind>-<sha1>, replayed first like the scene's.
gseeds=$build/gltf_seeds
gcorpus=$build/gltf_corpus
gartifacts=$build/gltf_artifacts
rm -rf "$gseeds" "$gartifacts"
mkdir -p "$gseeds" "$gcorpus" "$gartifacts"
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
gregressions=(tests/fuzz/crashes/gltf-*)
if ((${#gregressions[@]})); then
  "$build/fuzz_gltf" "${gregressions[@]}" >"$build/gltf_replay.log" 2>&1 || {
    cat "$build/gltf_replay.log"
    echo "fuzz: FAILED: a glTF case in tests/fuzz/crashes/ crashes again" >&2
    exit 1
  }
fi
rc=0
"$build/fuzz_gltf" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=1048576 \
  -artifact_prefix="$gartifacts/" -print_final_stats=1 "$gcorpus" "$gseeds" >"$build/gltf_fuzz.log" 2>&1 ||
  rc=$?
gstat() { sed -n "s/^stat::$1: *//p" "$build/gltf_fuzz.log" | tail -n1; }
gfound=("$gartifacts"/*)
echo "fuzz gltf: $(gstat number_of_executed_units) executions in ${seconds} s" \
  "($(gstat average_exec_per_sec)/s), corpus $(ls "$gcorpus" | wc -l) inputs," \
  "peak RSS $(gstat peak_rss_mb) MB, ${#gfound[@]} failing input(s)"
if ((rc != 0 || ${#gfound[@]})); then
  grep -E -A40 'ERROR|runtime error|SUMMARY|deadly|timeout|out-of-memory' "$build/gltf_fuzz.log" | head -80 >&2
  for f in "${gfound[@]}"; do
    sum=$(sha1sum "$f" | cut -c1-40)
    kind=$(basename "$f" | cut -d- -f1)
    cp "$f" "tests/fuzz/crashes/gltf-$kind-$sum"
    echo "fuzz: kept $f as tests/fuzz/crashes/gltf-$kind-$sum" >&2
  done
  echo "fuzz: FAILED (libFuzzer exit $rc); log in $build/gltf_fuzz.log" >&2
  exit 1
fi
