#!/usr/bin/env bash
# Installs the Debian 12 packages hdisim needs, if any is missing (uses sudo when not root).
set -euo pipefail
# zlib/libpng/OpenSSL/nlohmann-json for pictures, digests and JSON; the Python module, its tests and plots:
# pybind11 and Debian's python3 packages
pkgs=(g++ cmake make libeigen3-dev libsuitesparse-dev catch2 libfmt-dev libcli11-dev libtomlplusplus-dev
      zlib1g-dev libpng-dev libssl-dev nlohmann-json3-dev git python3
      pybind11-dev python3-dev python3-numpy python3-matplotlib python3-pytest python3-vtk9
      libopenmpi-dev openmpi-bin slurm-wlm munge)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "hdisim: installing missing packages: ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
