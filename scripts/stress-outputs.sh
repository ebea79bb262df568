#!/usr/bin/env bash
# Stress test of the output transaction (docs/contract.md "Outputs land whole", issue 26): sends
# SIGNALS random SIGINT/SIGTERM (default 100) and KILLS kill -9 (default 20), in a seeded random
# order and at random moments, to the four long commands — sweep, map, report, optimise — each
# writing into a folder of its own that the trials share (so every run meets what the one before
# left), its JSON half the time inside the folder and half beside it. After every signal the run
# must have exited 130/143 (or 0 if it had finished) and left its folder consistent with no
# temporary; after every kill -9 a rerun of the same command must report what it cleaned up and
# leave its folder consistent with no temporary. A folder is consistent when its run.json lists
# exactly the files there with their sizes and SHA-256 (or it holds no manifest and no files).
# Temporaries: staging folders, lock files, .tmp files, chart scratch files, in the folders, beside
# the JSON files or in the children's $TMPDIR. Prints the figures; exits 1 on any inconsistent
# folder, orphaned temporary, unexpected exit code or hang. Builds first (scripts/build.sh), unless
# GEAROPT_BINARY names a gearopt to test.
# Usage: bash scripts/stress-outputs.sh [SIGNALS] [KILLS] [SEED]
set -euo pipefail
cd "$(dirname "$0")/.."
[ -n "${GEAROPT_BINARY:-}" ] || bash scripts/build.sh
signals="${1:-100}"
kills="${2:-20}"
seed="${3:-26}"
root="$PWD"
bin="$(realpath "${GEAROPT_BINARY:-$root/build/gearopt}")"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tmp"
export TMPDIR="$work/tmp"
cd "$work"

model="$root/configs/gears/TEST-1.yaml"
cat > map.yaml <<EOF
name: stress-map
model: $model
torque: 700
map:
  set: {modification.pinion.type: none, modification.gear.type: none, pinion.cutter_addendum: 1.25,
        gear.cutter_addendum: 1.25, pinion.cutter_edge_radius: 0.2, gear.cutter_edge_radius: 0.2}
  x: {keys: [pinion.outside_diameter, gear.outside_diameter], from: 3.69, to: 3.89, points: 12}
  y: {speed: {from: 1000, to: 14000, step: 500}}
  outputs: [dynamic_load_factor, ste_ptp]
EOF
cat > report.yaml <<EOF
name: stress-report
model: $model
torque: 700
speed_band: {rpm: [8000, 9000]}
design: {shapes: linear}
search: {max_evaluations: 3000, seed: 2}
dynamic_search: {algorithm: cobyla, max_evaluations: 30}
report: {speeds: [8000, 9000], survey: {from: 8000, to: 9000, step: 500},
         torque_band: {from_percent: 50, to_percent: 110, points: 3}, harris: {torques: [350, 700]}}
EOF
cat > optimise.yaml <<EOF
name: stress-optimise
model: $model
objective: dynamic-factor
speed_band: {from: 7000, to: 10000, step: 500}
search: {algorithm: crs2-lm, max_evaluations: 40, seed: 3}
EOF

# The command line of each job, its JSON at $2.
job() {
  case "$1" in
    sweep) echo "sweep $model --from 3000 --to 9000 --step 5 --plots all --quiet --out out-sweep --json $2" ;;
    map) echo "map map.yaml --plots all --quiet --out out-map --json $2" ;;
    report) echo "report report.yaml --quiet --out out-report --json $2" ;;
    optimise) echo "optimise optimise.yaml --quiet --out out-optimise --json $2" ;;
  esac
}

cat > check.py <<'EOF'
# check.py FOLDER [EXTRA...]: "ok", or what is wrong; then the temporaries found (one per line)
# under FOLDER, beside each EXTRA file and in $TMPDIR.
import hashlib, json, os, sys
folder, extras = sys.argv[1], sys.argv[2:]
def temporaries(where):
    found = []
    for base, dirs, files in os.walk(where):
        for name in dirs + files:
            if ".gearopt" in name or "gearopt-chart-" in name or ".tmp" in name:
                found.append(os.path.join(base, name))
    return found
problem = "ok"
if os.path.isdir(folder):
    present = set()
    for base, dirs, files in os.walk(folder):
        dirs[:] = [d for d in dirs if not d.startswith(".gearopt-staging-")]
        for name in files:
            present.add(os.path.relpath(os.path.join(base, name), folder))
    present = {p for p in present if not os.path.basename(p).startswith(".gearopt")}
    manifest = os.path.join(folder, "run.json")
    if os.path.exists(manifest):
        m = json.load(open(manifest))
        listed = {"run.json"}
        for f in m["files"]:
            listed.add(f["name"])
            data = open(os.path.join(folder, f["name"]), "rb").read() if os.path.exists(os.path.join(folder, f["name"])) else None
            if data is None or len(data) != f["bytes"] or hashlib.sha256(data).hexdigest() != f["sha256"]:
                problem = "%s: %s differs from its manifest" % (folder, f["name"])
        if problem == "ok" and present != listed:
            problem = "%s: files %s, manifest %s" % (folder, sorted(present ^ listed), "")
    elif present:
        problem = "%s: files without a manifest: %s" % (folder, sorted(present))
print(problem)
for t in temporaries(folder) + temporaries(os.environ["TMPDIR"]):
    print(t)
for e in extras:
    d = os.path.dirname(e) or "."
    for name in os.listdir(d):
        if name.startswith("." + os.path.basename(e) + ".gearopt"):
            print(os.path.join(d, name))
EOF

# The run id of a folder's manifest (empty without one).
runid() { [ -f "$1/run.json" ] && python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['run_id'])" "$1/run.json" || true; }

commands=(sweep map report optimise)
declare -A seconds
echo "calibrating: one complete run of each command"
for c in "${commands[@]}"; do
  start=$(date +%s.%N)
  $bin $(job "$c" "doc-$c.json") > /dev/null 2> "err-$c.txt" || { echo "calibration run of $c failed:"; cat "err-$c.txt"; exit 1; }
  seconds[$c]=$(echo "$(date +%s.%N) $start" | awk '{ printf "%.2f", $1 - $2 }')
  echo "  $c: ${seconds[$c]} s"
done

# The trials in a seeded order: 's' a signal, 'k' a kill -9.
plan=$(python3 -c "
import random; r = random.Random($seed); t = ['s'] * $signals + ['k'] * $kills; r.shuffle(t)
print(' '.join(t))")
RANDOM=$seed
inconsistent=0; orphaned=0; unexpected=0; hangs=0; trial=0
declare -A published nothing completed recovered
for kind in $plan; do
  trial=$((trial + 1))
  c=${commands[$((RANDOM % 4))]}
  if ((RANDOM % 2)); then doc="out-$c/doc.json"; else doc="doc-$c.json"; fi
  # A moment in the run, up to 20 % past its calibrated length (so some land after it).
  delay=$(awk -v s="${seconds[$c]}" -v r=$RANDOM 'BEGIN { printf "%.3f", s * 1.2 * r / 32767 }')
  sig=TERM; ((RANDOM % 2)) && sig=INT
  [ "$kind" = k ] && sig=KILL
  before=$(runid "out-$c")
  $bin $(job "$c" "$doc") > /dev/null 2> err.txt &
  pid=$!
  sleep "$delay"
  kill -s "$sig" "$pid" 2> /dev/null || true
  code=0
  waited=0
  while kill -0 "$pid" 2> /dev/null; do
    sleep 0.05
    waited=$((waited + 1))
    if [ $waited -gt 2400 ]; then kill -9 "$pid"; hangs=$((hangs + 1)); echo "trial $trial: $c hung after SIG$sig"; break; fi
  done
  wait "$pid" || code=$?
  printf 'trial %3d: %-8s SIG%-4s at %6.2f s of %6.2f s: exit %s\n' "$trial" "$c" "$sig" "$delay" "${seconds[$c]}" "$code"
  if [ "$kind" = k ]; then
    # What the kill left for the rerun to clean up: a staging folder, a temporary beside the JSON.
    leftovers=$( (ls -A "out-$c" 2> /dev/null | grep '^\.gearopt-staging-'; ls -A . | grep "^\.doc-$c\.json\.gearopt-.*\.tmp$") || true)
    $bin $(job "$c" "$doc") > /dev/null 2> recover.txt || { echo "trial $trial: the rerun of $c failed:"; cat recover.txt; unexpected=$((unexpected + 1)); }
    if [ -n "$leftovers" ]; then
      if grep -q "removed the unfinished files\|completed the publishing\|unfinished cop" recover.txt; then
        recovered[$c]=$(( ${recovered[$c]:-0} + 1 ))
      else
        echo "trial $trial: the rerun of $c after kill -9 said nothing about what it cleaned up"; cat recover.txt
        unexpected=$((unexpected + 1))
      fi
    fi
  else
    case $code in
      130|143)
        # A new manifest: the run published what it had completed.
        if [ "$(runid "out-$c")" != "$before" ]; then
          published[$c]=$(( ${published[$c]:-0} + 1 ))
        else
          nothing[$c]=$(( ${nothing[$c]:-0} + 1 ))
        fi ;;
      0) completed[$c]=$(( ${completed[$c]:-0} + 1 )) ;;
      *) echo "trial $trial: $c exited $code after SIG$sig at $delay s:"; cat err.txt; unexpected=$((unexpected + 1)) ;;
    esac
    if [[ ( $sig = INT && $code = 143 ) || ( $sig = TERM && $code = 130 ) ]]; then
      echo "trial $trial: $c exited $code after SIG$sig"; unexpected=$((unexpected + 1))
    fi
  fi
  result=$(python3 check.py "out-$c" "doc-$c.json")
  if [ "$(echo "$result" | head -1)" != ok ]; then
    inconsistent=$((inconsistent + 1)); echo "trial $trial ($c, SIG$sig at $delay s): $(echo "$result" | head -1)"
  fi
  if [ "$(echo "$result" | wc -l)" -gt 1 ]; then
    orphaned=$((orphaned + $(echo "$result" | tail -n +2 | wc -l)))
    echo "trial $trial ($c, SIG$sig at $delay s): temporaries left:"; echo "$result" | tail -n +2
  fi
done

echo
echo "$signals signals and $kills kill -9 over sweep, map, report, optimise (seed $seed)"
for c in "${commands[@]}"; do
  printf '  %-9s signals: %2d published what was completed, %2d had nothing to write yet, %2d had finished; kill -9 recovered by the rerun: %d\n' \
    "$c" "${published[$c]:-0}" "${nothing[$c]:-0}" "${completed[$c]:-0}" "${recovered[$c]:-0}"
done
echo "inconsistent folders: $inconsistent"
echo "orphaned temporaries: $orphaned"
echo "unexpected exit codes or silent reruns: $unexpected"
echo "hangs: $hangs"
[ $((inconsistent + orphaned + unexpected + hangs)) -eq 0 ]
