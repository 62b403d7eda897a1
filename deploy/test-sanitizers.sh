#!/usr/bin/env bash
# The server and CLI tests under AddressSanitizer + UndefinedBehaviorSanitizer: configures BUILD_DIR
# (default build-asan) with -DMUDCRACK_SANITIZE=ON and only the test suites of tests/server/,
# tests/client_cli/, tests/proto/ and tests/python/ (MUDCRACK_TEST_AREAS), builds everything that
# configuration holds (mudcrackd, mudcrack, the Python stubs, those test executables) and runs every test
# it registered: the daemon's stores, queue, scheduler, auth, log format, HTTP and gRPC layers in process,
# mudcrackd and mudcrack as the integration tests start them (so the real binaries are sanitized too), the
# proto conversion and case parser fuzz tests, the Python client and the dashboard's browser test against
# a sanitized daemon. Any ASan or UBSan report fails its test: UBSan does not recover
# (-fno-sanitize-recover) and a report makes the process exit non-zero. Ends with CTest's summary line
# and the wall time of the build and of the tests.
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
  -DMUDCRACK_SANITIZE_ENGINE="${SANITIZE_ENGINE:-OFF}" "-DMUDCRACK_TEST_AREAS=server;client_cli;proto;python"
build_start=$SECONDS
cmake --build "$BUILD_DIR" -j "$JOBS"
build_s=$((SECONDS - build_start))
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:strict_string_checks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}
export OMP_WAIT_POLICY=passive
cd "$BUILD_DIR"
test_start=$SECONDS
status=0
ctest --output-on-failure -j "$JOBS" --timeout 1800 || status=$?
echo "test-sanitizers: build ${build_s} s, tests $((SECONDS - test_start)) s (wall)"
exit "$status"
