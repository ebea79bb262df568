#!/usr/bin/env bash
# How gearopt fit-profile's time grows with the chart (issue 26: 200 000 rows took 40 s, about
# quadratically): charts of 10 000, 100 000 and 1 000 000 rows (half pinion, half gear; a tip and a
# root relief plus 0.3 µm of Gaussian noise), each fitted once with the default tip-root shape;
# prints the wall-clock and CPU seconds and the peak memory. Builds first. The starts run on 2000
# points of each gear and the fit on at most 50 000 (docs/fit-profile.md "Large charts"), so the
# time is linear in the rows. GEAROPT_BINARY=PATH times that gearopt instead of building one.
# Usage: bash scripts/fit-profile-scaling.sh [ROWS...]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -n "${GEAROPT_BINARY:-}" ] || bash scripts/build.sh
bin="${GEAROPT_BINARY:-./build/gearopt}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
rows=("$@")
[ ${#rows[@]} -gt 0 ] || rows=(10000 100000 1000000)
for n in "${rows[@]}"; do
  python3 - "$n" "$work/chart-$n.csv" <<'PY'
import math, random, sys
n, path = int(sys.argv[1]) // 2, sys.argv[2]
random.seed(1)
with open(path, "w") as f:
    f.write("gear,roll_angle_deg,deviation_um\n")
    for gear in ("pinion", "gear"):
        for i in range(n):
            x = 8 + 26 * i / n
            y = 10 * max(0, (x - 25) / 9) ** 1.5 + 6 * max(0, (12 - x) / 4) ** 2 + random.gauss(0, 0.3)
            f.write(f"{gear},{x:.8f},{y:.5f}\n")
PY
  /usr/bin/time -f "%e %U %S %M" -o "$work/time" "$bin" fit-profile "$work/chart-$n.csv" --quiet --out "$work/out-$n"
  awk -v n="$n" '{ printf "%8d rows: %6.2f s wall, %6.2f s CPU, %5d MB peak\n", n, $1, $2 + $3, $4 / 1024 }' "$work/time"
done
