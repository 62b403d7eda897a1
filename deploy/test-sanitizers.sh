#!/usr/bin/env bash
# The server and CLI tests under AddressSanitizer + UndefinedBehaviorSanitizer: configures BUILD_DIR
# (default build-asan) with -DMUDCRACK_SANITIZE=ON, builds mudcrackd, mudcrack and the test executables
# of tests/server/ and tests/client_cli/ (the tests start the real binaries, so those are sanitized
# too), and runs those tests (CTest label `integration`: no other test executable is built here). Any
# ASan or UBSan report fails its test: UBSan does not recover (-fno-sanitize-recover) and a report makes
# the process exit non-zero. Ends with CTest's summary line.
# By default the engine library is not instrumented (SANITIZE_ENGINE=OFF: its objects are a plain
# build's, from ccache after deploy/test.sh); the server, CLI, proto conversion and test code are, and
# the runtime still checks every allocation. SANITIZE_ENGINE=ON instruments the engine too (slower).
#   BUILD_DIR=build-asan (default)   JOBS=<n> (default: nproc)   SANITIZE_ENGINE=OFF (default) | ON
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build-asan}
JOBS=${JOBS:-$(nproc)}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DMUDCRACK_SANITIZE=ON \
  -DMUDCRACK_SANITIZE_ENGINE="${SANITIZE_ENGINE:-OFF}"
targets=(mudcrackd mudcrack)
for src in tests/server/*_test.cpp tests/client_cli/*_test.cpp; do
  name=${src#tests/}
  name=${name%.cpp}
  targets+=("${name//\//_}")
done
cmake --build "$BUILD_DIR" -j "$JOBS" --target "${targets[@]}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
export OMP_WAIT_POLICY=passive
cd "$BUILD_DIR"
ctest --output-on-failure -L integration -LE slow -j "$JOBS" --timeout 1200
