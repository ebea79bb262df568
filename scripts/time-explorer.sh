#!/usr/bin/env bash
# The explorer's static evaluation in WebAssembly against the native build (docs/performance.md):
# the same calls on TEST-1 (a slider move of the pinion's relief amount, then the static solution;
# and with a 15-torque Harris map, the page's static redraw) and on HELICAL-1's 48 slices,
# natively by bench/explorer_bench.cpp and in the WebAssembly module under Node by
# tests/explorer/evaluate.js. Expects the test build
# (build/gearopt, build/gearopt_bench: scripts/test.sh) and build/explorer (scripts/build-explorer.sh).
# Prints the medians in µs per call and their ratio, wall and CPU time.
# Usage: [GEAROPT_EXPLORER_DIR=DIR] bash scripts/time-explorer.sh [REPEAT]
set -euo pipefail
cd "$(dirname "$0")/.."
repeat=${1:-2000}
# The WebAssembly build to time (scripts/build-explorer.sh DIR writes one elsewhere).
explorer=${GEAROPT_EXPLORER_DIR:-build/explorer}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
./build/gearopt convert configs/gears/TEST-1.IN --quiet --json "$out/model.json"
printf '{"document": "%s", "cases": [{"relief": [["linear", "start_roll_deg", 24.5, 0.001], null], "torque": null}], "repeat": %d}\n' \
  "$out/model.json" "$repeat" >"$out/request.json"
node tests/explorer/evaluate.js "$explorer" "$out/request.json" >"$out/wasm.json"
# HELICAL-1 (48 slices): a tip relief of the pinion, µm; a fiftieth of the calls (each is ~50 spur ones).
./build/gearopt convert configs/gears/HELICAL-1.yaml --quiet --json "$out/helical.json"
printf '{"document": "%s", "cases": [{"relief": [["linear", "start_roll_deg", 27.0, 12.0], null], "torque": null}], "repeat": %d}\n' \
  "$out/helical.json" "$(( (repeat + 49) / 50 ))" >"$out/request-helical.json"
node tests/explorer/evaluate.js "$explorer" "$out/request-helical.json" >"$out/wasm-helical.json"
./build/gearopt_bench --benchmark_filter='BM_Explorer' --benchmark_repetitions=5 --benchmark_format=json \
  --benchmark_out="$out/native.json" >/dev/null
/usr/bin/python3 - "$out" <<'PY'
import json, statistics, sys
out = sys.argv[1]
wasms = {"": json.load(open(f"{out}/wasm.json")), "Helical": json.load(open(f"{out}/wasm-helical.json"))}
native = json.load(open(f"{out}/native.json"))
def native_us(name, field):
    runs = [b for b in native["benchmarks"] if b["name"] == name and b.get("run_type") == "iteration"]
    return statistics.median(b[field] * {"ns": 1e-3, "us": 1.0, "ms": 1e3}[b["time_unit"]] for b in runs)
# Wall time, and CPU time (less disturbed when other work shares the cores: the ratio to trust
# at load).
for model, label, key, bench in (
        ("", "TEST-1 static evaluation", "static", "BM_ExplorerStaticEvaluation"),
        ("", "TEST-1 static redraw (evaluation + 15-torque Harris map)", "redraw", "BM_ExplorerStaticRedraw"),
        ("Helical", "HELICAL-1 static evaluation (48 slices)", "static", "BM_ExplorerHelicalStaticEvaluation"),
        ("Helical", "HELICAL-1 evaluation + 15-torque Harris map", "redraw", "BM_ExplorerHelicalStaticRedraw")):
    wasm = wasms[model]
    w, n = statistics.median(wasm[key + "_us"]), native_us(bench, "real_time")
    wc, nc = statistics.median(wasm[key + "_cpu_us"]), native_us(bench, "cpu_time")
    print(f"{label}: WebAssembly {w:.1f} us, native {n:.1f} us, ratio {w / n:.2f}; "
          f"CPU time {wc:.1f} us / {nc:.1f} us, ratio {wc / nc:.2f}")
PY
echo "node $(node --version), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
