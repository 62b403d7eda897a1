#!/bin/bash
# One benchmark session on one machine: mudcrack_bench, then the peers (Yade, LIGGGHTS), on the same
# packings, with the load before, between and after. Runs from a fresh clone.
#
# Usage: tests/benchmark/peers/bench_session.sh OUT_DIR
#   OUT_DIR             where the session goes (created): a writable copy of the peers' folder with
#                       its runs/ (mudcrack.csv, results.jsonl, summary.md, load.txt, logs)
# Environment (defaults in brackets):
#   MUDCRACK_PEERS      the peers' folder: packings, bench_yade.py, bench_liggghts.in, run_all.sh,
#                       summarize.py [<repo>/../shared/peers]
#   MUDCRACK_BENCH      the mudcrack_bench binary [<repo>/build/bin/mudcrack_bench]
#   MACHINE             the machine's name written in mudcrack.csv [dev-2core] (how busy it was is
#                       measured: the bench records the load average of every row, load.txt the uptimes)
#   STEPS, REPEAT       timed steps and repetitions [500, 3]
# Needs: yade, liggghts, mpirun (openmpi-bin), /usr/bin/time, python3 (Debian packages; see the peers'
# README.md). mudcrack_bench runs both its load cases (elastic, damage) and the memory-bandwidth triad.
# The session took about 15 minutes on 2 cores before the damage case was added; mudcrack_bench on
# pack60k alone, both cases, 3 repeats, took 7.5 minutes at load 7 (2026-12-24). Results of earlier
# sessions sit beside this script.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
peers="${MUDCRACK_PEERS:-$repo/../shared/peers}"
bench="${MUDCRACK_BENCH:-$repo/build/bin/mudcrack_bench}"
machine="${MACHINE:-dev-2core}"
steps="${STEPS:-500}"
repeat="${REPEAT:-3}"

if [ $# -ne 1 ]; then
  echo "usage: $0 OUT_DIR   (see the comment at the top of this script)" >&2
  exit 2
fi
out="$1"

missing=()
[ -x "$bench" ] || missing+=("mudcrack_bench at $bench (build it: cmake --build build, or set MUDCRACK_BENCH)")
for f in pack20k.spheres pack60k.spheres bench_yade.py bench_liggghts.in run_all.sh summarize.py spheres2lmp.py; do
  [ -f "$peers/$f" ] || missing+=("$f in the peers' folder $peers (set MUDCRACK_PEERS)")
done
for tool in yade liggghts mpirun python3; do
  command -v "$tool" > /dev/null 2>&1 || missing+=("$tool (not on PATH)")
done
[ -x /usr/bin/time ] || missing+=("/usr/bin/time (Debian package time)")
if [ ${#missing[@]} -gt 0 ]; then
  echo "bench_session.sh: cannot run, missing:" >&2
  printf '  - %s\n' "${missing[@]}" >&2
  echo "Install the peers with: apt-get install yade python3-yade liggghts openmpi-bin time" >&2
  exit 1
fi

mkdir -p "$out"
out="$(cd "$out" && pwd)"
# run_all.sh writes beside itself, so the session runs in a copy of the peers' folder
cp -r "$peers"/. "$out"/
rm -rf "$out/runs"
mkdir -p "$out/runs"
cd "$out"
[ -f data20k.lmp ] || python3 spheres2lmp.py pack20k.spheres data20k.lmp
[ -f data60k.lmp ] || python3 spheres2lmp.py pack20k.spheres data60k.lmp 3

uptime > runs/load.txt
for p in pack20k pack60k; do
  "$bench" --pack "$out/$p.spheres" --threads 1,2 --steps "$steps" --warm 50 --repeat "$repeat" \
    --csv "$out/runs/mudcrack.csv" --machine "$machine"
done
uptime >> runs/load.txt
bash run_all.sh "$steps" "$repeat"
uptime >> runs/load.txt
python3 summarize.py > runs/summary.md 2>&1
echo BENCHDONE >> runs/load.txt
echo "session in $out/runs (mudcrack.csv, results.jsonl, summary.md, load.txt)"
