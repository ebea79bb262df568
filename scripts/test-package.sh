#!/usr/bin/env bash
# The C++ package as a user gets it: installs build/ (scripts/test.sh builds it) into a temporary
# prefix, checks that every installed header includes only installed headers as <gearopt/…> (or
# system ones) and that nothing installed names CLI11, builds examples/cpp/ against the installed
# package (find_package(gearopt)) with CLI11 out of reach, and checks that the PTP STE it prints
# for TEST-1 is the command line's, to the last digit.
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$(mktemp -d "${TMPDIR:-/tmp}/gearopt-package.XXXXXX")
trap 'rm -rf "$prefix"' EXIT
cmake --install build --prefix "$prefix" >/dev/null

# The installed headers include each other as <gearopt/…>, every one of them installed; none
# uses a quoted include (a consumer's include path holds include/ alone), and neither they nor the
# package's CMake files name CLI11 (the command line's, not the package's).
status=0
while IFS= read -r header; do
  if grep -q '^#include "' "$header"; then
    echo "package: $header has a quoted include: $(grep -m1 '^#include "' "$header")" >&2
    status=1
  fi
  while IFS= read -r included; do
    if [ ! -f "$prefix/include/$included" ]; then
      echo "package: $header includes <$included>, which is not installed" >&2
      status=1
    fi
  done < <(sed -n 's/^#include <\(gearopt\/.*\)>/\1/p' "$header")
done < <(find "$prefix/include" -type f)
config=$(dirname "$(find "$prefix" -name gearoptConfig.cmake)")
if grep -rl "CLI11\|CLI/CLI.hpp" "$prefix/include" "$config" >&2; then
  echo "package: the files above name CLI11" >&2
  status=1
fi
[ "$status" -eq 0 ] || exit 1

# The example builds as a user's program would on a machine without CLI11: find_package(CLI11)
# is disabled, so a package that still needed it would fail here.
cmake -S examples/cpp -B "$prefix/example-build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON --no-warn-unused-cli >/dev/null
cmake --build "$prefix/example-build" >/dev/null
example=$("$prefix/example-build/ste_ptp" configs/gears/TEST-1.yaml)
cli=$(build/gearopt static configs/gears/TEST-1.yaml --json - --quiet --out "$prefix/static" |
      sed -n 's/^  "ste_ptp_m": \(.*\),$/\1/p')
echo "package: examples/cpp prints PTP STE $example m; gearopt static --json: $cli m"
/usr/bin/python3 -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if a == b else 1)" \
  "$example" "$cli" || { echo "package: the example's PTP STE differs from the command line's" >&2; exit 1; }
