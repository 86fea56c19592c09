#!/bin/bash
# Benchmark: the MPI executor's throughput with 1, 2, ... ranks on one sweep (default: 24 tfc3 runs at 193^2,
# adaptive, stiffness), in runs per minute, and whether every rank count gives the same table.
# usage: bench_sweep_mpi.sh <hdi> [runs] [ranks ...]     (ranks default: 1 2)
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
first=""
for n in "${ranks[@]}"; do
  t0=$(date +%s.%N)
  mpirun -n "$n" --oversubscribe "$hdi" sweep run "$work/sweep.toml" --out "$work/n$n" --without-wall-time > "$work/n$n.txt" 2>&1
  t1=$(date +%s.%N)
  same=""
  if [ -z "$first" ]; then first=$n; else cmp -s "$work/n$first/results.csv" "$work/n$n/results.csv" && same=", same table as $first rank(s)" || same=", TABLE DIFFERS"; fi
  awk -v n="$n" -v r="$runs" -v a="$t0" -v b="$t1" -v s="$same" \
    'BEGIN { printf "mpirun -n %d: %d runs in %.1f s, %.1f runs/min%s\n", n, r, b - a, 60 * r / (b - a), s }'
done
