#!/usr/bin/env bash
# Same physics, checked (docs/lammps.md): granflow and LAMMPS start from one exported dense
# chute state, with fresh tangential springs and no spin, and must give the same per-grain
# forces and torques after one step (<= 1e-10 relative to each grain's sum of contact
# force magnitudes, for grains away from the periodic boundary, whose image round-off is
# reported beside); the script then prints how far the trajectories drift apart over STEPS
# steps, every step. Exit code 0 on PASS.
#
#   bench/lammps/compare_forces.sh [STATE.gfc] [STEPS]
#
# STATE defaults to results/lammps/dense_chute_steady.gfc (made by `granflow bench --state` when
# missing, ~10 min on two threads); STEPS to 100. Needs lmp (Debian package lammps) and python3.
# Environment: GRANFLOW (binary, default build/release/granflow), WORK (scratch directory).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
granflow=$(realpath "${GRANFLOW:-$root/build/release/granflow}")
state=$(realpath -m "${1:-$root/results/lammps/dense_chute_steady.gfc}")
steps=${2:-100}
work=$(realpath -m "${WORK:-$root/results/lammps/compare}")
tools="$root/bench/lammps/lammps_tools.py"
command -v lmp > /dev/null || { echo "compare_forces: lmp not found (scripts/install_deps.sh --lammps)" >&2; exit 2; }

if [ ! -f "$state" ]; then "$granflow" bench --state "$state" --steps 1; fi
rm -rf "$work" && mkdir -p "$work"
"$granflow" export --lammps "$state" -o "$work" > /dev/null
cd "$work"
# No spin at the start: LAMMPS's pair granular moves the contact point with the full radius
# r but applies torques at r - delta/2, which no single granflow lever arm reproduces; with
# omega = 0 at step 0 (and no tangential force in either code's setup) the step-1 forces do
# not depend on the first choice.
python3 "$tools" zero-spin data.lammps data_nospin.lammps
dt=$(sed -n 's/^timestep //p' in.lammps)

# LAMMPS: every step, forces, torques and each wall's contact force (fix wall/gran contacts)
walls=$(sed -n 's/^fix \(wall_[A-Za-z0-9_]*\) .*/\1/p' in.lammps)
wall_cols=""
for w in $walls; do wall_cols="$wall_cols f_$w[1] f_$w[2] f_$w[3] f_$w[4]"; done
sed -e '/^fix wall_.*wall\/gran/ s/$/ contacts/' -e '/^if "${dump_every} > 0"/d' in.lammps |
  sed -e "s|^run \${nsteps}|dump cmp all custom 1 lammps.dump id type x y z vx vy vz radius omegax omegay omegaz fx fy fz tqx tqy tqz$wall_cols\ndump_modify cmp format float %.17g sort id\nrun \${nsteps}|" > in.compare
lmp -in in.compare -var nsteps "$steps" -var data_file data_nospin.lammps -log lammps.log -screen none

status=0
for arm in mid_overlap full_radius; do
  python3 "$tools" set-config granflow.toml "granflow_$arm.toml" \
    input.lammps_data='"data_nospin.lammps"' output.dir="\"granflow_$arm\"" output.progress='"none"' \
    output.snapshot_interval="$dt" output.dump_format='"lammps"' output.dump_columns='"forces"' \
    output.checkpoint_interval=0.0 output.thermo_interval=1.0 contact.lever_arm="\"$arm\"" \
    run.duration="$(python3 -c "print(repr($steps * $dt))")"
  "$granflow" run "granflow_$arm.toml" > "granflow_$arm.log"
  echo
  echo "== granflow lever_arm = \"$arm\" vs LAMMPS 29Sep2021 (pair granular + fix wall/gran), $steps steps, dt = $dt"
  if [ "$arm" = mid_overlap ]; then
    python3 "$tools" compare . "granflow_$arm/snapshots/grains_*.lammpstrj" lammps.dump || status=1
  else
    # the full-radius run shows the size of the torque lever-arm difference (not a pass criterion)
    python3 "$tools" compare . "granflow_$arm/snapshots/grains_*.lammpstrj" lammps.dump --reference || true
  fi
done
exit $status
