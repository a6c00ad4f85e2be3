#!/usr/bin/env bash
# Installs the Debian packages granflow builds and runs with, only those missing.
set -euo pipefail
packages=(cmake g++ make pkg-config libtomlplusplus-dev libcli11-dev libfmt-dev googletest libgtest-dev
          libbenchmark-dev nlohmann-json3-dev python3 python3-numpy python3-matplotlib)
# --lammps adds LAMMPS, for bench/lammps/ (docs/lammps.md); the tests do not need it.
if [ "${1:-}" = "--lammps" ]; then packages+=(lammps); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${missing[@]}"
fi
