#!/usr/bin/env bash
# tools/fuzz.sh [SECONDS] — builds the fuzz preset's targets (tests/fuzz: clang, libFuzzer,
# address + undefined sanitizers) and, for each target, replays every reproducer under
# tests/fuzz/regressions/<target>/ and then fuzzes it for SECONDS (default 60) from seeds taken
# from the repository's own files. Exits non-zero on any crash, uncaught exception, sanitizer
# report, leak, timeout (> 10 s for one input) or OOM (> 2048 MB), printing the reproducer's
# path and the command that replays it. docs/fuzzing.md.
#
# Environment: FUZZ_TARGETS="scene_file sweep_spec" runs a subset; FUZZ_CMAKE_ARGS is passed to
# the configure step (e.g. -DCMAKE_CXX_COMPILER_LAUNCHER=ccache); FUZZ_ARGS is passed to every
# fuzzing run (e.g. -jobs=2).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
if ! [[ $seconds =~ ^[0-9]+$ ]]; then
  echo "usage: tools/fuzz.sh [SECONDS per target]" >&2
  exit 2
fi
read -r -a targets <<<"${FUZZ_TARGETS:-scene_file sdf_world mission_config sweep_spec}"

# shellcheck disable=SC2086  # FUZZ_CMAKE_ARGS is a list of words
cmake --preset fuzz ${FUZZ_CMAKE_ARGS:-} >/dev/null
cmake --build --preset fuzz

bin=$root/build/fuzz/fuzz
work=$root/build/fuzz/work
dict=$root/tests/fuzz/drnsim.dict
# The mission target writes each input to a file: a RAM-backed folder keeps that cheap.
tmp_parent=$work/tmp
if [[ -d /dev/shm && -w /dev/shm ]]; then tmp_parent=/dev/shm; fi
tmp=$(mktemp -d "$tmp_parent/drnsim-fuzz.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
export TMPDIR=$tmp
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
if [[ -z ${ASAN_SYMBOLIZER_PATH:-} ]] && command -v llvm-symbolizer >/dev/null; then
  ASAN_SYMBOLIZER_PATH=$(command -v llvm-symbolizer)
  export ASAN_SYMBOLIZER_PATH
fi
limits=(-timeout=10 -rss_limit_mb=2048 -max_len=4096)

# seed_corpus TARGET DIR: copies the target's seeds into its corpus folder.
seed_corpus() {
  local t=$1 dir=$2
  cp "$root"/tests/fuzz/seeds/"$t"/* "$dir"/
  case $t in
    scene_file) cp "$root"/scenes/*.yaml "$root"/tests/sweep/data/room.yaml "$dir"/ ;;
    sdf_world) cp "$root"/assets/*/*.world "$root"/assets/*/worlds/*.world "$dir"/ ;;
    sweep_spec)
      cp "$root"/tests/sweep/data/tiny.yaml "$dir"/
      # The sweep file of docs/scale-out.md (its first ```yaml block).
      awk '/^```yaml/{on=1; next} /^```/{if (on) exit} on' "$root"/docs/scale-out.md \
        >"$dir"/scale-out-doc.yaml
      ;;
  esac
}

mkdir -p "$work"
failed=()
for t in "${targets[@]}"; do
  exe=$bin/fuzz_$t
  [[ -x $exe ]] || { echo "fuzz: no target fuzz_$t in $bin" >&2; exit 2; }

  regressions=("$root"/tests/fuzz/regressions/"$t"/*)
  if [[ -e ${regressions[0]} ]]; then
    echo "== fuzz_$t: replaying ${#regressions[@]} reproducer(s) of tests/fuzz/regressions/$t"
    if ! "$exe" "${limits[@]}" "${regressions[@]}" >"$work/$t.replay.log" 2>&1; then
      tail -n 60 "$work/$t.replay.log"
      echo "fuzz: FAILED: fuzz_$t on a reproducer of tests/fuzz/regressions/$t" \
        "(log: $work/$t.replay.log)"
      failed+=("$t (regression)")
      continue
    fi
  fi

  corpus=$work/$t/corpus
  artifacts=$work/$t/artifacts
  mkdir -p "$corpus" "$artifacts"
  seed_corpus "$t" "$corpus"
  echo "== fuzz_$t: ${seconds} s from $(find "$corpus" -type f | wc -l) input(s) in $corpus"
  log=$work/$t.log
  # shellcheck disable=SC2086  # FUZZ_ARGS is a list of words
  if "$exe" "${limits[@]}" -max_total_time="$seconds" -dict="$dict" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" ${FUZZ_ARGS:-} "$corpus" >"$log" 2>&1; then
    grep -E '^(Done|stat::number_of_executed_units|stat::peak_rss_mb)' "$log" || true
  else
    tail -n 80 "$log"
    echo "fuzz: FAILED: fuzz_$t (log: $log)"
    sed -n 's/.*Test unit written to //p' "$log" | while read -r a; do
      echo "fuzz: reproducer: $a"
      echo "fuzz:   replay:   $exe $a"
      echo "fuzz:   keep it:  cp $a tests/fuzz/regressions/$t/"
    done
    failed+=("$t")
  fi
done

if ((${#failed[@]})); then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "fuzz: ${#targets[@]} target(s), ${seconds} s each: no crash, leak, timeout or OOM"
