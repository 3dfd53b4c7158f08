#!/usr/bin/env bash
# Installs every Debian 12 package doline needs to build, test, benchmark and draw.
# Idempotent: when everything is present it installs nothing and does not touch apt.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git      # toolchain
  libgsl-dev                                # GSL: RNG, quadrature, fitting, statistics
  libopenblas-dev                           # BLAS + LAPACK (dense BEM systems)
  libsuitesparse-dev                        # CHOLMOD (sparse static solves)
  libhdf5-dev hdf5-tools                    # results, checkpoints; h5dump for inspection
  libinih-dev                               # case files (INI)
  libcairo2-dev                             # PNG figures drawn from C
  libopenmpi-dev openmpi-bin                # ensembles over MPI
  clang libclang-rt-14-dev                  # libFuzzer harnesses of the test command
)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi
echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: must run as root to install packages (or install them yourself: apt-get install -y ${missing[*]})" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
