#!/usr/bin/env bash
# The whole test suite on a fresh machine: install dependencies, build Release with warnings as
# errors, run every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh -DGEAROPT_WERROR=ON
ctest --test-dir build --output-on-failure -j"$(nproc)"
