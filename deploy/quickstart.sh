#!/usr/bin/env bash
# The README's main command: install missing dependencies, build, start mudcrackd on 127.0.0.1 with its
# embedded SQLite store under a data directory it creates, add a user, submit the `demo` case through
# the mudcrack CLI, stream its progress, print the result summary and where the outputs are, and say how
# to stop the daemon.
#   MUDCRACK_DATA=<dir> (default: ./.quickstart-data)   MUDCRACK_PORT=<port> (default 7878)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
bash deploy/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target mudcrackd mudcrack

DATA=${MUDCRACK_DATA:-$ROOT/.quickstart-data}
PORT=${MUDCRACK_PORT:-7878}
mkdir -p "$DATA"
BIN=$ROOT/build/bin

# a user for this quickstart (the token is printed once; keep it)
if [ ! -s "$DATA/quickstart.token" ]; then
  "$BIN/mudcrackd" --data "$DATA" user add quickstart --admin | tail -n 1 | awk '{print $NF}' > "$DATA/quickstart.token"
fi
export MUDCRACK_TOKEN=$(cat "$DATA/quickstart.token")
export MUDCRACK_SERVER=127.0.0.1:$PORT

if [ -s "$DATA/mudcrackd.pid" ] && kill -0 "$(cat "$DATA/mudcrackd.pid")" 2>/dev/null; then
  echo "quickstart: mudcrackd already running (pid $(cat "$DATA/mudcrackd.pid"))"
else
  "$BIN/mudcrackd" --listen "127.0.0.1:$PORT" --data "$DATA" --workers 1 > "$DATA/mudcrackd.log" 2>&1 &
  echo $! > "$DATA/mudcrackd.pid"
  for _ in $(seq 1 50); do
    "$BIN/mudcrack" jobs >/dev/null 2>&1 && break
    sleep 0.2
  done
  echo "quickstart: mudcrackd started on 127.0.0.1:$PORT (pid $(cat "$DATA/mudcrackd.pid")), log $DATA/mudcrackd.log"
fi

echo "quickstart: submitting the demo case and streaming its progress"
JOB=$("$BIN/mudcrack" submit demo --quiet)
"$BIN/mudcrack" watch "$JOB" || true
echo
"$BIN/mudcrack" results "$JOB"
"$BIN/mudcrack" download "$JOB" --out "$DATA/downloads/$JOB" >/dev/null && \
  echo "quickstart: outputs (summary.json, timeseries.csv, events.csv, result.h5 + result.xmf for ParaView, crack maps) in $DATA/downloads/$JOB"
echo
echo "quickstart: to use the CLI yourself:  export MUDCRACK_SERVER=$MUDCRACK_SERVER MUDCRACK_TOKEN=\$(cat $DATA/quickstart.token)"
echo "quickstart: to stop the daemon:       kill \$(cat $DATA/mudcrackd.pid)     (SIGTERM: running jobs checkpoint and requeue)"
