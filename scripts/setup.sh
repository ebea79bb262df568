#!/usr/bin/env bash
# Installs GearOpt's dependencies from Debian's archive. Idempotent: installs only what is
# missing, so it is cheap to call before every build.
#
#   bash scripts/setup.sh          what the gearopt executable and the C++ package need (the main job)
#   bash scripts/setup.sh --test   that plus what the tests, benchmarks, the Python module, its
#                                  tests and examples need (the test command, scripts/test.sh)
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config git
          libeigen3-dev libnlopt-cxx-dev libceres-dev libcli11-dev libyaml-cpp-dev nlohmann-json3-dev
          libboost-dev libpagmo-dev   # Sobol tolerance samples; NSGA-II for the Pareto front
          libplplot-dev plplot-driver-cairo)
if [ "${1:-}" = "--test" ]; then
  packages+=(libgtest-dev libgmock-dev libbenchmark-dev
             libpng-dev libexpat1-dev    # the chart tests decode the PNGs and parse the SVGs
             chromium                    # headless, for the report's and the explorer's browser tests
             python3-websocket           # the explorer's browser test drives Chromium over DevTools
             emscripten                  # em++: the explorer's WebAssembly evaluator (scripts/build-explorer.sh)
             nodejs                      # runs em++'s JavaScript tools and the WebAssembly module in tests
             python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
             python3-pytest-timeout      # a hung Python test fails after its limit instead of hanging the run
             python3-pytest-xdist        # the Python tests on both cores (CI's budget)
             libopenmpi-dev openmpi-bin)  # the test build has MPI; its tests run mpirun -n 2
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# npm fetches the explorer's chart library (uPlot, by its lock file). Debian packages it apart
# from nodejs; a nodejs from elsewhere (e.g. NodeSource's) brings its own npm, which Debian's npm
# package would conflict with.
if [ "${1:-}" = "--test" ] && ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
