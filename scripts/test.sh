#!/usr/bin/env bash
# The whole test suite on a fresh machine: installs every dependency (scripts/setup.sh --test),
# builds everything in build/ (Release, warnings as errors: the executable, the tests, the
# benchmarks, the Python module; with MPI, which outside mpirun runs as one process and whose
# tests run `mpirun -n 2`) and the relief explorer's WebAssembly evaluator and page assets in
# build/explorer/ (scripts/build-explorer.sh: em++, npm ci), then runs
#   1. the C++ tests through ctest,
#   2. the Python module's tests (pytest, tests/python/) with Debian's python3, one worker per core
#      (pytest-xdist), each within its time limit (pytest-timeout) and the whole run within 20
#      minutes; among them the explorer's:
#      its WebAssembly evaluator under Node against the native build, and its page in headless
#      Chromium,
#   3. the installed package: cmake --install into a temporary prefix, examples/cpp/ built
#      against it (scripts/test-package.sh),
#   4. the Python example (examples/python/), headless, into results/python-example/,
#   5. docs/validation.md regenerated from the tests' XML reports (scripts/validation-page.py):
#      if the committed page was stale, the diff is printed, the page is rewritten and the test
#      command fails at the end, so that a change that moves a figure is seen and committed.
# Each step's time is printed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --test
python=/usr/bin/python3
times=()
step() {  # step NAME COMMAND...: runs and times one step
  local name=$1 start=$SECONDS
  shift
  "$@"
  times+=("$name: $((SECONDS - start)) s")
}
build() {
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release -DGEAROPT_WERROR=ON -DGEAROPT_BUILD_TESTS=ON \
    -DGEAROPT_BUILD_BENCH=ON -DGEAROPT_BUILD_PYTHON=ON -DGEAROPT_MPI=ON -DPython_EXECUTABLE="$python" >/dev/null
  cmake --build build -j"$(nproc)"
}
step build build
step explorer bash scripts/build-explorer.sh
rm -rf build/test-xml  # each test writes its report here (CMakeLists.txt, XML_OUTPUT_DIR)
step ctest ctest --test-dir build --output-on-failure -j"$(nproc)"
# Each Python test has a limit of its own (tests/python/pytest.ini: 300 s, the thread method, which
# ends a test stuck inside C++ too); the whole step has 20 min, so a lost interrupt fails instead of hanging.
# One pytest worker per core (pytest-xdist): each test writes only into its own tmp_path, or into
# a file of results/ no other test writes.
step pytest timeout --kill-after=30 1200 env PYTHONPATH="$PWD/build/python" "$python" -m pytest -q -p no:cacheprovider \
  -n "$(nproc)" tests/python --junitxml=build/test-xml/pytest.xml
step package bash scripts/test-package.sh
step python-example env PYTHONPATH="$PWD/build/python" MPLBACKEND=Agg "$python" examples/python/harris_and_sweep.py
validation=0 start=$SECONDS
"$python" scripts/validation-page.py build/test-xml --out docs/validation.md || validation=$?
times+=("validation-page: $((SECONDS - start)) s")
printf 'test: %s\n' "${times[@]}"
case $validation in
  0) ;;
  3) echo "test: docs/validation.md was stale: regenerated (the diff is above); review it and commit it" >&2; exit 1 ;;
  *) echo "test: docs/validation.md could not be generated (the problems are above)" >&2; exit 1 ;;
esac
