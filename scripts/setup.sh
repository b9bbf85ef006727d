#!/usr/bin/env bash
# Installs every Debian package wingrock needs that is missing. Idempotent: does nothing (and needs no
# network) when all are present. Run as root (or with sudo available).
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsundials-dev libhdf5-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libceres-dev libnlopt-dev libnlopt-cxx-dev libcgns-dev cgns-convert libnanoflann-dev libmetis-dev
  libopenmpi-dev openmpi-bin
  python3 python3-matplotlib python3-numpy
  auto-07p gfortran
)
installed=$( (dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true) | awk '/install ok installed/ {print $1}')
missing=()
for p in "${packages[@]}"; do
  grep -qx "$p" <<<"$installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=()
  [[ $(id -u) -ne 0 ]] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
