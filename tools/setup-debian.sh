#!/usr/bin/env bash
# Installs what Delassus needs on a fresh Debian 12 machine (run as root, or with sudo
# available). Idempotent: packages already present are left as they are.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  petsc-dev               # PETSc 3.18 with SuiteSparse, MUMPS, HDF5 and Open MPI
  libeigen3-dev           # fixed-size per-contact algebra
  libsuitesparse-dev      # UMFPACK/KLU/CHOLMOD behind PETSc's LU
  libhdf5-openmpi-dev     # the HDF5 flavour PETSc links (never mix with the serial one)
  catch2                  # unit tests (2.13)
  python3 python3-numpy python3-matplotlib python3-h5py   # figures
  libsiconos-numerics-dev # the peer library, for perf/ and tests only
  clang libclang-rt-14-dev  # libFuzzer and clang's sanitizer runtimes (tools/run-tests.sh)
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all Debian packages present"
  exit 0
fi

as_root=()
[[ $(id -u) -eq 0 ]] || as_root=(sudo)
echo "setup: installing ${missing[*]}"
"${as_root[@]}" apt-get update
DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y "${missing[@]}"
