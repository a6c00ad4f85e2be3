#!/usr/bin/env bash
# granflow vs LAMMPS on the same dense flowing chute, same dt, same number of steps, one
# core each (docs/performance.md, "granflow vs LAMMPS"; docs/lammps.md for the physics).
#
#   bench/lammps/bench_vs_lammps.sh [STEPS] [STATE.gfc]
#
# STEPS defaults to 2000; STATE to results/lammps/dense_chute_steady.gfc, prepared by
# `granflow bench --state` when missing (the seed's chute, 15 000 flowing grains, ~10 min on two threads).
# Prints grain-steps/s of each code and their ratio, then granflow with OMP_NUM_THREADS=2.
# Environment: GRANFLOW (binary, default build/release/granflow), WORK (scratch directory),
# REPEAT (default 1): that many rounds of LAMMPS then granflow (1 thread, 2 threads), each
# round's ratio printed, then the median ratio. On a noisy host a ratio from one round can
# be off by 30 %: interleaved rounds see the same noise.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
granflow=$(realpath "${GRANFLOW:-$root/build/release/granflow}")
steps=${1:-2000}
state=$(realpath -m "${2:-$root/results/lammps/dense_chute_steady.gfc}")
work=$(realpath -m "${WORK:-$root/results/lammps/bench}")
command -v lmp > /dev/null || { echo "bench_vs_lammps: lmp not found (scripts/install_deps.sh --lammps)" >&2; exit 2; }

if [ ! -f "$state" ]; then "$granflow" bench --state "$state" --steps 1 > /dev/null; fi
mkdir -p "$work"
"$granflow" export --lammps "$state" -o "$work" > /dev/null

# granflow bench prints "... N grains ..., T s: R grain-steps/s"
rate_of() { sed -n 's/.*: \([0-9.e+]*\) grain-steps\/s$/\1/p'; }
ratios=()
for round in $(seq 1 "${REPEAT:-1}"); do
  # LAMMPS serial (one MPI rank, one OpenMP thread): its own "Loop time" of the run
  (cd "$work" && OMP_NUM_THREADS=1 lmp -in in.lammps -var nsteps "$steps" -var thermo_every "$steps" \
     -log lammps_bench.log -screen none)
  read -r loop atoms < <(sed -n 's/^Loop time of \([0-9.e+-]*\) on 1 procs for [0-9]* steps with \([0-9]*\) atoms/\1 \2/p' \
    "$work/lammps_bench.log" | tail -1)
  l1=$(python3 -c "print(f'{$atoms * $steps / $loop:.4g}')")
  g1=$(OMP_NUM_THREADS=1 "$granflow" bench --state "$state" --steps "$steps" | tee "$work/granflow_1.log" | rate_of)
  g2=$(OMP_NUM_THREADS=2 "$granflow" bench --state "$state" --steps "$steps" | tee "$work/granflow_2.log" | rate_of)

  [ "$round" = 1 ] && echo "dense chute: $atoms grains (glued included), $steps steps, dt = $(sed -n 's/^timestep //p' "$work/in.lammps")"
  [ "${REPEAT:-1}" = 1 ] || echo "round $round:"
  echo "LAMMPS $(lmp -h | sed -n 's/^Large-scale.*Simulator - //p' | head -1), 1 core: $l1 grain-steps/s (loop $loop s)"
  echo "granflow 1 thread:  $g1 grain-steps/s"
  python3 -c "print(f'ratio granflow / LAMMPS on 1 core: {$g1 / $l1:.2f}')"
  echo "granflow 2 threads: $g2 grain-steps/s ($(sed -n 's/^threads: \(core-to-core round trip [0-9a-z]* ns\).*/\1/p' "$work/granflow_2.log"))"
  python3 -c "print(f'speed-up 1 -> 2 threads: {$g2 / $g1:.2f}')"
  ratios+=("$(python3 -c "print($g1 / $l1)")")
done
if [ "${REPEAT:-1}" != 1 ]; then
  python3 -c "import statistics, sys; r = [float(x) for x in sys.argv[1:]]; print(f'median ratio over {len(r)} rounds: {statistics.median(r):.2f} (range {min(r):.2f}-{max(r):.2f})')" "${ratios[@]}"
fi
