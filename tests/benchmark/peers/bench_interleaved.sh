#!/bin/bash
# The peers side by side, interleaved run by run: on pack60k, for each repetition and thread count,
# Yade CohFrict, then LIGGGHTS, then mudcrack_bench (elastic and damage), so a change of the machine's
# load hits all three alike; the triad once at the end. Quicker than bench_session.sh (60k only, no JCFpm).
#
# Usage: tests/benchmark/peers/bench_interleaved.sh OUT_DIR [REPS]   (REPS default 3; about 12 minutes
#        for 3 on an idle 2-core box)
#   OUT_DIR gets a copy of the peers' folder; its runs/ holds side.jsonl (one line per peer run, with the
#   1-minute load average before it), bench-jT-rR.txt (mudcrack_bench's printout) and triad.txt.
# Environment: MUDCRACK_PEERS [<repo>/../shared/peers], MUDCRACK_BENCH [<repo>/build/bin/mudcrack_bench].
# Needs yade, liggghts, mpirun (openmpi-bin), python3 (the peers' README.md). Summary: summarize_interleaved.py.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../../.." && pwd)"
peers="${MUDCRACK_PEERS:-$repo/../shared/peers}"
bench="$(realpath "${MUDCRACK_BENCH:-$repo/build/bin/mudcrack_bench}")"
out=${1:?usage: bench_interleaved.sh OUT_DIR [REPS]}
reps=${2:-3}
steps=500 warm=50 strain=3e-4
mkdir -p "$out" && cp -r "$peers"/. "$out"/ && cd "$out" && rm -rf runs && mkdir runs
python3 spheres2lmp.py pack20k.spheres data60k.lmp 3 >/dev/null
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_WAIT_POLICY=passive
log=runs/side.jsonl
load() { cut -d' ' -f1 /proc/loadavg; }
for rep in $(seq 1 "$reps"); do
  for th in 1 2; do
    l0=$(load) tag=yade_60k_j${th}_r${rep}
    OMP_NUM_THREADS=$th PACK=pack60k.spheres STEPS=$steps WARM=$warm STRAIN=$strain MODEL=cohfrict \
      timeout 400 yade -n -x -j"$th" bench_yade.py > runs/$tag.log 2>&1
    line=$(grep '^RESULT' runs/$tag.log | sed 's/^RESULT //')
    echo "{\"tag\": \"$tag\", \"load\": $l0, \"result\": ${line:-null}}" >> $log
    l0=$(load) tag=liggghts_60k_np${th}_r${rep}
    (cd runs && timeout 300 mpirun -np "$th" liggghts -in ../bench_liggghts.in -var data ../data60k.lmp \
       -var steps $steps -var warm $warm -var strain $strain -log none -nocite > $tag.log 2>&1)
    loop=$(grep "Loop time" runs/$tag.log | tail -1 | awk '{print $4}')
    echo "{\"tag\": \"$tag\", \"load\": $l0, \"loop_s\": ${loop:-null}, \"particles\": 60000, \"steps\": $steps}" >> $log
    "$bench" --pack pack60k.spheres --threads "$th" --repeat 1 --no-triad --machine dev-2core \
      > runs/bench-j${th}-r${rep}.txt 2>&1
  done
done
"$bench" --triad --threads 1,2 > runs/triad.txt 2>&1
echo "done: $out/runs (python3 $here/summarize_interleaved.py $out/runs)"
