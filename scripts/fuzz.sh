#!/usr/bin/env bash
# Fuzzes the input readers: installs clang-14 and its libFuzzer runtime if missing, builds the
# libFuzzer targets (tests/fuzz/, ASan + UBSan) in build-fuzz/ and runs each for SECONDS
# (default 30; `scripts/fuzz.sh 600` is the long local run).
#
#   scripts/fuzz.sh [SECONDS] [TARGET...]    TARGET e.g. legacy_reader_fuzz; default: all of them
#   GEAROPT_FUZZ_JOBS=2 scripts/fuzz.sh 600  run two targets at a time
#   GEAROPT_FUZZ_ARGS="-dict=FILE ..."       more libFuzzer options (they override the ones below)
#
# Each target starts from its seed corpus (the models in configs/, hand-made seeds in
# tests/fuzz/corpus/READER/ where configs/ has none, the regression inputs in tests/data/fuzz/)
# plus what earlier runs on this machine found (build-fuzz/corpus/TARGET). Crash, hang (an input
# taking over 10 s), leak and sanitizer reports are written to a temporary folder, which is kept
# and named on failure; the exit code is then non-zero. A finding becomes a regression input
# under tests/data/fuzz/READER/ (tests/src/fuzz_regression_test.cpp reads it).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
if [ $# -gt 0 ]; then shift; fi
jobs=${GEAROPT_FUZZ_JOBS:-1}

packages=(clang-14 libclang-rt-14-dev llvm-14 cmake ninja-build libyaml-cpp-dev libeigen3-dev libnlopt-cxx-dev
          libceres-dev libboost-dev libpagmo-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGEAROPT_FUZZ=ON \
  -DCMAKE_CXX_COMPILER=clang++-14 >/dev/null
cmake --build build-fuzz -j"$(nproc)"

if [ $# -gt 0 ]; then
  targets=("$@")
else
  targets=()
  for bin in build-fuzz/tests/fuzz/*_fuzz; do targets+=("$(basename "$bin")"); done
fi

work=$(mktemp -d "${TMPDIR:-/tmp}/gearopt-fuzz.XXXXXX")
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export ASAN_SYMBOLIZER_PATH=${ASAN_SYMBOLIZER_PATH:-/usr/bin/llvm-symbolizer-14}

# The seed inputs of a target: its reader's files in configs/ and its regression inputs.
seeds() {
  local target=$1 reader=${1%_fuzz}
  case $reader in
    legacy_reader) ls configs/gears/*.IN ;;
    digitised_profile) ls configs/gears/*.MOD ;;
    yaml_reader) ls configs/gears/*.yaml ;;
    chart_csv) find configs tests/data -name '*.csv' -not -path 'tests/data/fuzz/*' ;;
    study) ls configs/studies/*.yaml ;;
  esac
  # Hand-made seeds where configs/ has none (tests/fuzz/corpus/READER/), then the regressions.
  for d in "tests/fuzz/corpus/$reader" "tests/data/fuzz/$reader"; do
    [ -d "$d" ] && find "$d" -type f
  done
  return 0
}

# Runs one target; its log is $work/TARGET.log, its findings go to $work/TARGET/.
run_target() {
  local target=$1 bin=build-fuzz/tests/fuzz/$1
  local corpus=build-fuzz/corpus/$target seed=$work/seeds/$target
  mkdir -p "$corpus" "$seed" "$work/$target"
  seeds "$target" | while read -r f; do cp "$f" "$seed/"; done
  local rc=0
  timeout $((seconds + 300)) "$bin" "$corpus" "$seed" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2560 -print_final_stats=1 -artifact_prefix="$work/$target/" ${GEAROPT_FUZZ_ARGS:-} \
    >"$work/$target.log" 2>&1 || rc=$?
  echo "$rc" >"$work/$target.rc"
}

if [ ! -x build-fuzz/tests/fuzz/"${targets[0]}" ]; then
  echo "fuzz: no such target: ${targets[0]}" >&2
  exit 2
fi
running=0
for target in "${targets[@]}"; do
  echo "fuzz: $target for $seconds s"
  run_target "$target" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then
    wait -n || true
    running=$((running - 1))
  fi
done
wait

status=0
for target in "${targets[@]}"; do
  rc=$(cat "$work/$target.rc" 2>/dev/null || echo 1)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$target.log" | tail -1)
  # -fork=N (via GEAROPT_FUZZ_ARGS) prints no final stats: its last "#N:" status line counts.
  [ -n "$runs" ] || runs=$(sed -n 's/^#\([0-9]*\): cov:.*/\1/p' "$work/$target.log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$work/$target.log" | tail -1)
  findings=$(find "$work/$target" -type f | wc -l)
  if [ "$rc" -eq 0 ] && [ "$findings" -eq 0 ]; then
    echo "fuzz: $target: ${runs:-?} executions in $seconds s (${rate:-?}/s), nothing found"
  else
    status=1
    echo "fuzz: $target: FAILED (exit $rc) after ${runs:-?} executions; log $work/$target.log" >&2
    grep -E '^(==[0-9]+==ERROR|SUMMARY|gearopt fuzz:|.*runtime error:|ALARM|artifact_prefix|Test unit written)' \
      "$work/$target.log" | head -20 >&2 || true
    find "$work/$target" -type f | sed 's/^/fuzz:   finding: /' >&2
  fi
done
if [ "$status" -eq 0 ]; then
  rm -rf "$work"
else
  echo "fuzz: findings and logs kept in $work" >&2
fi
exit "$status"
