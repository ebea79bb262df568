#!/usr/bin/env bash
# Builds the relief explorer's assets (docs/explore.md) into build/explorer/ (or $1):
#   gearopt_explorer.wasm, gearopt_explorer.js  the evaluator: models/ and the yaml-free parts of
#                                               src/io with src/explorer/session, compiled   
#                                               by Debian's em++ (-std=c++20 -O2, Debian's Eigen
#                                               and nlohmann-json headers), embind glue;
#   uplot.iife.min.js, uPlot.min.css, uPlot.LICENSE  the chart library, from npm (`npm ci` of
#                                               src/explorer/web/package-lock.json);
#   page/                                       the page's own HTML, script and style.
# `gearopt explore` and `gearopt report` read them from there (the path is compiled into the
# binary; GEAROPT_EXPLORER_DIR overrides it). Part of the test command (scripts/test.sh), not of
# the lean main job. Objects are rebuilt only when their source or a header is newer.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-build/explorer}
mkdir -p "$out/obj" "$out/include"
# nlohmann-json from Debian's headers alone: /usr/include itself would put the host's C library
# headers before emscripten's.
ln -sfn /usr/include/nlohmann "$out/include/nlohmann"
# Debian's em++ runs its JavaScript optimiser on node with Debian's node modules (acorn): a
# node from elsewhere (e.g. NodeSource's) does not look in /usr/share/nodejs by itself.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
# The cache Debian's emscripten ships (its libc, libc++, embind) is read-only and frozen; nothing is
# built or fetched into it.
sources=(models/*.cpp src/io/model_document.cpp src/io/units.cpp src/io/numbers.cpp src/io/schema.cpp
         src/io/model_messages.cpp src/io/text.cpp src/io/display_units.cpp
         src/report/bevel_report.cpp src/explorer/session.cpp src/explorer/summary.cpp src/explorer/wasm/bindings.cpp src/explorer/wasm/sched.cpp)
# clang's -Wconversion includes -Wsign-conversion, which GCC's (the native build's) does not.
flags=(-std=c++20 -O2 -I. -isystem /usr/include/eigen3 -isystem "$out/include" -fwasm-exceptions
       -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion -Werror -DEIGEN_DONT_PARALLELIZE)
headers_newest=$(find models src/io src/report src/explorer -name '*.hpp' -newer "$out/obj" 2>/dev/null | head -1 || true)
objects=()
for src in "${sources[@]}"; do
  obj="$out/obj/$(echo "$src" | tr '/' '_' | sed 's/\.cpp$/.o/')"
  objects+=("$obj")
  if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ -n "$headers_newest" ]; then
    echo "em++ $src"
    em++ "${flags[@]}" -c "$src" -o "$obj" &
    # Two at a time: the machine has two cores.
    while [ "$(jobs -rp | wc -l)" -ge 2 ]; do wait -n; done
  fi
done
wait
touch "$out/obj"
em++ -O2 -fwasm-exceptions --bind "${objects[@]}" -o "$out/gearopt_explorer.js" \
  -sMODULARIZE=1 -sEXPORT_NAME=createGearoptExplorer -sENVIRONMENT=web,node -sALLOW_MEMORY_GROWTH=1 \
  -sDYNAMIC_EXECUTION=0 -sINCOMING_MODULE_JS_API=wasmBinary,print,printErr
# uPlot from npm, exactly the version in the lock file.
npm_dir="$out/npm"
mkdir -p "$npm_dir"
cp src/explorer/web/package.json src/explorer/web/package-lock.json "$npm_dir/"
if [ ! -f "$npm_dir/node_modules/uplot/package.json" ] || [ src/explorer/web/package-lock.json -nt "$npm_dir/node_modules" ]; then
  (cd "$npm_dir" && npm ci --no-audit --no-fund --loglevel=error)
fi
cp "$npm_dir/node_modules/uplot/dist/uPlot.iife.min.js" "$out/uplot.iife.min.js"
cp "$npm_dir/node_modules/uplot/dist/uPlot.min.css" "$out/uPlot.min.css"
cp "$npm_dir/node_modules/uplot/LICENSE" "$out/uPlot.LICENSE"
rm -rf "$out/page"
cp -r src/explorer/web/page "$out/page"
echo "explorer: $(du -b "$out/gearopt_explorer.wasm" | cut -f1) B wasm in $out"
