#!/bin/bash
# Benchmark: the MPI executor's throughput with 1, 2, ... ranks on one sweep (default: 24 tfc3 runs at 193^2,
# adaptive, stiffness), in runs per minute, and whether every rank count gives the same table.
# usage: [MPIRUN_ARGS="--bind-to none"] bench_sweep_mpi.sh <hdi> [runs] [ranks ...]     (ranks default: 1 2)
set -eu
hdi=$1 runs=${2:-24}
shift $(($# > 1 ? 2 : 1))
ranks=("$@")
[ ${#ranks[@]} -gt 0 ] || ranks=(1 2)
src=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d /tmp/hdisim_bench_sweep_mpi.XXXXXX)
trap 'rm -rf "$work"' EXIT
cat > "$work/sweep.toml" << TOML
[sweep]
base = "$src/examples/tfc3/case.toml"
[set]
"solution.save_pressure" = false
[[vary]]
radius = { from = "15 mm", to = "31 mm", count = $runs }
skew = { from = "-7.6 deg", to = "10.8 deg", count = $runs }
TOML
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "bench_sweep_mpi: $runs tfc3 runs at 193^2 on $(nproc) core(s)"
first="" k=0
for n in "${ranks[@]}"; do
  k=$((k + 1))  # a fresh output folder per measurement (an existing one would be resumed: nothing to run)
  TIMEFORMAT="%R %U %S"  # wall, user and system seconds of mpirun and its ranks
  { time mpirun -n "$n" --oversubscribe ${MPIRUN_ARGS:-} "$hdi" sweep run "$work/sweep.toml" --out "$work/m$k" \
      --without-wall-time > "$work/m$k.txt" 2>&1; } 2> "$work/time$k.txt"
  read -r wall user sys < "$work/time$k.txt"
  same=""
  if [ -z "$first" ]; then first=$k; else cmp -s "$work/m$first/results.csv" "$work/m$k/results.csv" && same=", same table as the first" || same=", TABLE DIFFERS"; fi
  awk -v n="$n" -v r="$runs" -v w="$wall" -v u="$user" -v y="$sys" -v s="$same" \
    'BEGIN { c = u + y; printf "mpirun -n %d: %d runs in %.1f s wall, %.1f runs/min; CPU %.1f s (%.2f s per run, %.2f cores busy)%s\n", n, r, w, 60 * r / w, c, c / r, c / w, s }'
done
