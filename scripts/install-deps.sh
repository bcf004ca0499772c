#!/usr/bin/env bash
# Installs magpile's build and run dependencies from Debian 12's packages (as root).
# Only what is missing is installed, so CI and repeated runs are quick.
set -euo pipefail
pkgs=(build-essential cmake pkg-config git
      libsundials-dev petsc-dev libeigen3-dev libhdf5-openmpi-dev libopenmpi-dev openmpi-bin
      catch2 libhwy-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev libboost-dev
      hdf5-tools python3-matplotlib python3-h5py python3-numpy)
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
