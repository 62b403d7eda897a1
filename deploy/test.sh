#!/usr/bin/env bash
# The README's test command: install missing dependencies, configure, build, run every CTest test, those
# labelled `slow` included (about 160 s of CPU in all; 20 min of wall time on a 2-core machine shared with
# ten other processes). SKIP_SLOW=1 leaves them out. Ends with CTest's summary line. `.ci/run` calls
# exactly this.
#   BUILD_DIR=build (default)   MUDCRACK_SANITIZE=ON for an ASan+UBSan build   JOBS=<n> (default: nproc)
# The server and CLI tests under ASan+UBSan: deploy/test-sanitizers.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DMUDCRACK_SANITIZE="${MUDCRACK_SANITIZE:-OFF}"
cmake --build "$BUILD_DIR" -j "$JOBS"
cd "$BUILD_DIR"
labels=()
if [[ "${SKIP_SLOW:-0}" == 1 ]]; then labels=(-LE slow); fi
ctest --output-on-failure "${labels[@]}" -j "$JOBS" --timeout 1800
