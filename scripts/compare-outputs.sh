#!/usr/bin/env bash
# Byte-identity of the outputs between two gearopt binaries: the main job (report of
# configs/studies/TEST-1-report.yaml), a refined sweep, a map, a robust optimise (duty cycle and
# tolerances), and static, harris, dynamic, a Pareto optimise and fit-profile. Every file each run
# writes is compared byte for byte, except what records the run itself: the JSON "run" sections
# (timings, paths, commit) are dropped before comparing, and the durations the report pages state
# are masked.
#
#   bash scripts/compare-outputs.sh BASE_BINARY [NEW_BINARY]
#   bash scripts/compare-outputs.sh --main [NEW_BINARY]   # BASE built from git's main in a temporary tree
#
# NEW_BINARY defaults to build/gearopt. Prints each run's verdict; exits 1 on any difference.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
work=$(mktemp -d "${TMPDIR:-/tmp}/gearopt-compare.XXXXXX")
trap 'rm -rf "$work"' EXIT

if [ "${1:-}" = "--main" ]; then
  echo "compare: building main's gearopt in $work/main"
  git archive main | tar -x -C "$work" --one-top-level=main
  cmake -S "$work/main" -B "$work/main/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGEAROPT_BUILD_TESTS=OFF \
    -DGEAROPT_BUILD_BENCH=OFF -DGEAROPT_BUILD_PYTHON=OFF \
    ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} >/dev/null
  cmake --build "$work/main/build" --target gearopt >/dev/null
  base="$work/main/build/gearopt"
else
  base=${1:?usage: compare-outputs.sh BASE_BINARY|--main [NEW_BINARY]}
fi
new=${2:-build/gearopt}
base=$(realpath "$base")
new=$(realpath "$new")
# Both binaries take the explorer's assets from the same folder, so that the report's explore.html
# is compared too (neither writes it when the folder has no assets).
export GEAROPT_EXPLORER_DIR=${GEAROPT_EXPLORER_DIR:-$root/build/explorer}

# runs NAME ARGS...: each binary runs `gearopt ARGS --out OUT --json OUT/out.json --quiet` in its own
# folder (from the repository root, so that the studies' relative model paths resolve).
runs=()
run() {
  local name=$1
  shift
  runs+=("$name")
  for side in base new; do
    local bin=$base
    [ "$side" = new ] && bin=$new
    local out="$work/$side/$name"
    mkdir -p "$out"
    local code=0
    "$bin" "$@" --out "$out/files" --json "$out/out.json" --quiet >"$out/stdout.txt" 2>"$out/stderr.txt" || code=$?
    echo "$code" >"$out/exit-code.txt"
  done
}

run static static configs/gears/TEST-1.IN
run harris harris configs/gears/TEST-1.IN --torques 100,350,700,1000
run dynamic dynamic configs/gears/TEST-1.IN --rpm 6000
run sweep sweep configs/gears/TEST-3.IN --from 3000 --to 8000 --step 500
run sweep-refined sweep configs/gears/TEST-1.yaml --from 6000 --to 11000 --step 250
run map map configs/studies/TEST-1-contact-ratio-map.yaml
run optimise optimise configs/studies/TEST-1-static.yaml
run optimise-robust optimise configs/studies/TEST-1-robust.yaml
run fit-profile fit-profile configs/gears/TEST-3.MOD --write-model configs/gears/TEST-3.IN
run report report configs/studies/TEST-1-report.yaml

# The files as compared: JSON without "run", the manifest by its file names, the durations of the
# report pages masked, every other file as it is.
normalise() {
  local file=$1
  case "$file" in
    */run.json)
      # The manifest (docs/contract.md "Outputs land whole"): the run's id, and the sizes and
      # digests of files that hold timings, differ from run to run; its command, its flag and its
      # file names must not.
      /usr/bin/python3 - "$file" <<'EOF'
import json, sys
with open(sys.argv[1]) as f:
    doc = json.load(f)
print(doc.get("command"), doc.get("interrupted"), sorted(entry["name"] for entry in doc.get("files", [])))
EOF
      ;;
    *.json)
      /usr/bin/python3 - "$file" <<'EOF'
import json, sys
with open(sys.argv[1]) as f:
    doc = json.load(f)
if isinstance(doc, dict):
    doc.pop("run", None)
print(json.dumps(doc, indent=1))
EOF
      ;;
    *.html | *.md)
      # Durations ("… evaluations in 1.23 s", "Run time 4.5 s") become "# s".
      sed -E 's/[0-9][0-9.e+-]* s([ ,.;)<]|$)/# s\1/g' "$file"
      ;;
    *) cat "$file" ;;
  esac
}

status=0
for name in "${runs[@]}"; do
  a="$work/base/$name" b="$work/new/$name"
  differences=()
  while IFS= read -r rel; do
    if [ ! -e "$b/$rel" ]; then
      differences+=("$rel: only in the base")
    elif ! cmp -s <(normalise "$a/$rel") <(normalise "$b/$rel"); then
      differences+=("$rel")
    fi
  done < <(cd "$a" && find . -type f | sort)
  while IFS= read -r rel; do
    [ -e "$a/$rel" ] || differences+=("$rel: only in the new")
  done < <(cd "$b" && find . -type f | sort)
  files=$(cd "$a" && find . -type f | wc -l)
  if [ "${#differences[@]}" -eq 0 ]; then
    echo "compare: $name: identical ($files files, exit code $(cat "$a/exit-code.txt"))"
  else
    status=1
    echo "compare: $name: DIFFERENT: ${differences[*]}"
    for rel in "${differences[@]:0:3}"; do
      [ -e "$b/$rel" ] && [ -e "$a/$rel" ] && diff <(normalise "$a/$rel") <(normalise "$b/$rel") | head -10
    done
  fi
done
exit "$status"
