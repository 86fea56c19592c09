#!/bin/bash
# hdi sweep: the tfc3 sweep of 12 radius/skew pairs x 3 crowns (tests/sweep/tfc3-36.toml, 49 x 49 grid) gives
# the same table, byte for byte (results.csv and results.json without the wall-time column), with the local
# executor and with another: `mpi` (mpirun -n 2, Debian's OpenMPI, runs handed out by rank 0 to both ranks) or
# `slurm` (a one-node Slurm started and stopped here, running the sbatch array script of hdi sweep slurm).
# Exit status 77 (a skip) with a message when the other executor's tools are missing.
# usage: sweep_executors.sh <hdi> <sweep file> <work folder> mpi|slurm <hdi has MPI: 1|0>
set -u
hdi=$1 sweep=$2 mode=$4 has_mpi=$5 work=$3/sweep_$4
here=$(cd "$(dirname "$0")" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
# shellcheck source=slurm_local.sh
source "$here/slurm_local.sh"
# daemons of an earlier run of this test that was killed before it could stop them: stopped by their pid files
[ -d "$work/cluster" ] && SLURM_DIR=$work/cluster slurm_stop
rm -rf "$work" && mkdir -p "$work" || fail "cannot make $work"

# the other executor's tools first: a skip costs nothing
if [ "$mode" = mpi ]; then
  [ "$has_mpi" = 1 ] || { echo "SKIP: hdi was built without MPI (install libopenmpi-dev openmpi-bin: bash tools/deps.sh)"; exit 77; }
  command -v mpirun > /dev/null || { echo "SKIP: no mpirun (install openmpi-bin: bash tools/deps.sh)"; exit 77; }
else
  missing=$(slurm_missing)
  [ -z "$missing" ] || { echo "SKIP: no $missing (install slurm-wlm and munge: bash tools/deps.sh)"; exit 77; }
fi

"$hdi" sweep run "$sweep" --out "$work/local" --without-wall-time > "$work/local.txt" 2>&1 || { cat "$work/local.txt"; fail "local sweep failed"; }
rows=$(tail -n +2 "$work/local/results.csv" | wc -l)
[ "$rows" = 36 ] || fail "local: $rows rows instead of 36"
[ "$(tail -n +2 "$work/local/results.csv" | cut -d, -f5 | sort -u)" = ok ] || fail "local: a run did not converge"

if [ "$mode" = mpi ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  timeout 300 mpirun -n 2 --oversubscribe "$hdi" sweep run "$sweep" --out "$work/other" --without-wall-time \
    > "$work/other.txt" 2>&1 || { cat "$work/other.txt"; fail "mpirun -n 2 hdi sweep run failed"; }
  grep -q "on 2 MPI rank(s): ran 36 run(s)" "$work/other.txt" || { cat "$work/other.txt"; fail "not 36 runs on 2 ranks"; }
  # dynamic hand-out: both ranks ran runs (rank 0 in its worker thread)
  for r in 0 1; do grep -q "^hdi: rank $r: run" "$work/other.txt" || fail "rank $r ran no run"; done
  echo "runs per rank: $(grep -c '^hdi: rank 0: run' "$work/other.txt") on rank 0, $(grep -c '^hdi: rank 1: run' "$work/other.txt") on rank 1"
else
  trap slurm_stop EXIT
  slurm_start "$work/cluster" || fail "the local Slurm did not start"
  "$hdi" sweep slurm "$sweep" --out "$work/other" --tasks 4 > "$work/other.txt" 2>&1 || { cat "$work/other.txt"; fail "hdi sweep slurm failed"; }
  grep -q "^#SBATCH --array=0-3$" "$work/other/sweep.sbatch" || fail "no 4-task array in the script"
  timeout 300 sbatch --wait "$work/other/sweep.sbatch" >> "$work/other.txt" 2>&1 || { cat "$work/other.txt" "$work"/other/slurm/*; fail "the array job failed"; }
  for t in 0 1 2 3; do
    grep -q "ran 9 run(s) (0 failed)" "$work/other/slurm/task-$t.out" || { cat "$work/other/slurm/task-$t.out"; fail "task $t did not run its 9 runs"; }
  done
  [ -f "$work/other/results.csv" ] && fail "an array task wrote the table (collect's job)"
  "$hdi" sweep collect "$sweep" --out "$work/other" --without-wall-time >> "$work/other.txt" 2>&1 || { cat "$work/other.txt"; fail "collect failed"; }
fi
cmp "$work/local/results.csv" "$work/other/results.csv" || fail "results.csv differs between local and $mode"
cmp "$work/local/results.json" "$work/other/results.json" || fail "results.json differs between local and $mode"
ls -a "$work/other/runs" | grep -q '^\.0' && fail "scratch folders left in $work/other/runs"
echo "PASS: local and $mode give the same 36-row table"
