#!/usr/bin/env bash
# Installs the codes wingrock is compared with (not needed to build or test wingrock; scripts/setup.sh
# installs the build dependencies): OpenFOAM (Debian package openfoam: rhoSimpleFoam, checkMesh,
# postProcess) for scripts/openfoam-flatplate.sh, and python3-h5py / python3-scipy for the diagnostic
# scripts that read wingrock's HDF5 and CGNS files (scripts/coupled/mirror_asymmetry.py).
set -euo pipefail
packages=(openfoam python3-h5py python3-scipy)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup-comparison: all installed (${packages[*]})"
  exit 0
fi
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
"${sudo_cmd[@]}" apt-get update
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
