#!/usr/bin/env bash
# The README's main command: install dependencies, build, start mudcrackd on 127.0.0.1 with a data
# directory it creates, submit the `demo` case through the CLI, stream its progress, print the result
# summary and where the outputs are, and say how to stop the daemon.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)"
echo
echo "quickstart: build done; build/bin/mudcrackd and build/bin/mudcrack exist."
echo "quickstart: the daemon and the demo case are NOT BUILT YET (issues 4-6); nothing more to run."
exit 1
