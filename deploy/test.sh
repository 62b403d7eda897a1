#!/usr/bin/env bash
# The README's test command: install missing dependencies, configure, build, run every CTest test
# except those labelled `slow`. Ends with CTest's summary line. `.ci/run` calls exactly this.
#   BUILD_DIR=build (default)   MUDCRACK_SANITIZE=ON for an ASan+UBSan build   JOBS=<n> (default: nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DMUDCRACK_SANITIZE="${MUDCRACK_SANITIZE:-OFF}"
cmake --build "$BUILD_DIR" -j "$JOBS"
cd "$BUILD_DIR"
ctest --output-on-failure -LE slow -j "$JOBS" --timeout 600
