#!/usr/bin/env bash
# The README's main command: install missing dependencies, build, start mudcrackd on 127.0.0.1 with its
# embedded SQLite store under a data directory it creates, add a user, submit the `demo` case through
# the mudcrack CLI, stream its progress, print the result summary and where the outputs are, and say how
# to stop the daemon.
#   MUDCRACK_DATA=<dir> (default: ./.quickstart-data)   MUDCRACK_PORT=<port> (default 7878)
#   MUDCRACK_HTTP_PORT=<port> the dashboard's (default 9464; 0: none)
#   BUILD_DIR=<dir> (default: build; binaries in <dir>/bin)   JOBS=<n> build jobs (default: nproc)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$(pwd)
bash deploy/install-deps.sh
BUILD_DIR=${BUILD_DIR:-build}
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j "${JOBS:-$(nproc)}" --target mudcrackd mudcrack

DATA=${MUDCRACK_DATA:-$ROOT/.quickstart-data}
PORT=${MUDCRACK_PORT:-7878}
HTTP_PORT=${MUDCRACK_HTTP_PORT:-9464}
mkdir -p "$DATA"
DATA=$(cd "$DATA" && pwd)
BIN=$(cd "$BUILD_DIR/bin" && pwd)

# a user for this quickstart (the token is printed once, on stdout; keep it). When the store already
# has the user but the token file is gone, issue a new token.
if [ ! -s "$DATA/quickstart.token" ]; then
  rc=0
  "$BIN/mudcrackd" --data "$DATA" user add quickstart --admin > "$DATA/quickstart.token" 2> "$DATA/user.err" || rc=$?
  if [ "$rc" -eq 4 ]; then
    rc=0
    "$BIN/mudcrackd" --data "$DATA" user token quickstart > "$DATA/quickstart.token" 2> "$DATA/user.err" || rc=$?
  fi
  if [ "$rc" -ne 0 ]; then
    rm -f "$DATA/quickstart.token"
    echo "quickstart: cannot add the user 'quickstart' to the store in $DATA: $(cat "$DATA/user.err")" >&2
    exit 1
  fi
  rm -f "$DATA/user.err"
  echo "quickstart: the admin user 'quickstart' is ready; its token is in $DATA/quickstart.token"
  chmod 600 "$DATA/quickstart.token"
fi
MUDCRACK_TOKEN=$(cat "$DATA/quickstart.token")
export MUDCRACK_TOKEN MUDCRACK_SERVER=127.0.0.1:$PORT

if [ -s "$DATA/mudcrackd.pid" ] && kill -0 "$(cat "$DATA/mudcrackd.pid")" 2>/dev/null; then
  echo "quickstart: mudcrackd already running (pid $(cat "$DATA/mudcrackd.pid"))"
else
  # the dashboard on 127.0.0.1:HTTP_PORT, unless switched off or the port is taken
  http=()
  rm -f "$DATA/dashboard.url"
  if [ "$HTTP_PORT" != 0 ]; then
    if (exec 3<>"/dev/tcp/127.0.0.1/$HTTP_PORT") 2>/dev/null; then
      echo "quickstart: port $HTTP_PORT is in use: no dashboard (set MUDCRACK_HTTP_PORT to another port)"
    else
      http=(--http-listen "127.0.0.1:$HTTP_PORT")
      echo "http://127.0.0.1:$HTTP_PORT/" > "$DATA/dashboard.url"
    fi
  fi
  # engine threads sleep while they wait (README "Performance": spinning threads slow a shared box)
  OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive} \
    "$BIN/mudcrackd" --listen "127.0.0.1:$PORT" "${http[@]}" --data "$DATA" --workers 1 > "$DATA/mudcrackd.log" 2>&1 &
  pid=$!
  echo "$pid" > "$DATA/mudcrackd.pid"
  up=0
  for _ in $(seq 1 100); do
    if "$BIN/mudcrack" jobs >/dev/null 2>&1; then up=1; break; fi
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.2
  done
  if [ "$up" -ne 1 ]; then
    echo "quickstart: mudcrackd did not come up on 127.0.0.1:$PORT (port in use? try MUDCRACK_PORT=...); its log:" >&2
    tail -n 20 "$DATA/mudcrackd.log" >&2
    kill "$pid" 2>/dev/null || true
    rm -f "$DATA/mudcrackd.pid"
    exit 1
  fi
  echo "quickstart: mudcrackd started on 127.0.0.1:$PORT (pid $pid), log $DATA/mudcrackd.log"
fi

echo "quickstart: submitting the demo case and streaming its progress"
JOB=$("$BIN/mudcrack" submit demo --quiet)
"$BIN/mudcrack" watch "$JOB" || true
echo
"$BIN/mudcrack" results "$JOB"
"$BIN/mudcrack" download "$JOB" --out "$DATA/downloads/$JOB" >/dev/null && \
  echo "quickstart: outputs (summary.json, timeseries.csv, events.csv, result.h5 + result.xmf for ParaView, crack maps) in $DATA/downloads/$JOB"
echo
echo "quickstart: the paper's cases:      $BIN/mudcrack presets; SR1 at half the paper's particle size (timed with the estimated clay: w = 95 % in under a minute of one core; the whole preset, to the paper's late-stage 18.9 % at 94 h, in under 3; the paper's size dried to 20 % in about 27 minutes on 2 cores, README \"Performance\"):"
echo "                                      $BIN/mudcrack submit sr1 --set resolution=0.5 --watch"
echo "quickstart: the paper's size past its first macro-crack (the shipped clay's first line of micro-cracks at w 124.6 ± 2.7 % over 3 seeds; paper 124.2 %) in 8–12 minutes on one thread of a shared 2-core box, less with two (fidelity=quick; docs/calibration.md):"
echo "                                      $BIN/mudcrack submit sr1 --set fidelity=quick --set stop.end_w_pct=117 --set threads=2 --watch"
echo "quickstart: results beside the paper: docs/validation.md; what each speed knob costs: docs/speed-vs-error.md"
echo "quickstart: the paper side by side: docs/paper-report.md (SR1 and SC1 at the paper's size, 3 seeds, every row marked agrees or disagrees)"
echo "quickstart: many runs as one study: $BIN/mudcrack study submit demo --ensemble 4 --watch (packing seeds; --sweep FIELD=V1,V2 a grid; --reference/--variant speed against error), then $BIN/mudcrack study results ID; in the dashboard under Studies"
echo "quickstart: fit the clay to your own measurements: $BIN/mudcrack calibrate docs/calibration/sr1-disorder.json --validate (the spec of the shipped clay's SR1 calibration; docs/calibration.md)"
echo "quickstart: your own case:           $BIN/mudcrack preset sr1 > my.json, edit it, $BIN/mudcrack validate my.json; every field, its unit and range: docs/case-file.md"
echo "quickstart: the first macro-crack (time, w, where, which break) is in '$BIN/mudcrack results $JOB' above and in summary.json"
echo "quickstart: to use the CLI yourself:  export MUDCRACK_SERVER=$MUDCRACK_SERVER MUDCRACK_TOKEN=\$(cat $DATA/quickstart.token)"
if [ -s "$DATA/dashboard.url" ]; then
  echo "quickstart: in a browser:           $(cat "$DATA/dashboard.url") (sign in with the token in $DATA/quickstart.token; from another machine: ssh -L $HTTP_PORT:127.0.0.1:$HTTP_PORT HOST; README \"Dashboard\")"
else
  echo "quickstart: in a browser:           start mudcrackd with --http-listen 127.0.0.1:PORT and open http://127.0.0.1:PORT/ (README \"Dashboard\")"
fi
echo "quickstart: in Python (notebooks):  README \"Python client\" (mudcrack.Client reads the same MUDCRACK_SERVER and MUDCRACK_TOKEN)"
echo "quickstart: to stop the daemon:       kill \$(cat $DATA/mudcrackd.pid)     (SIGTERM: running jobs checkpoint and requeue)"
