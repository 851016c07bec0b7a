#!/usr/bin/env bash
# Installs the Debian 12 packages Sinew builds and tests with, skipping those already present.
# Runs apt-get through sudo when not root. Nothing is downloaded except Debian's packages.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libtbb-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-meshio
  pybind11-dev python3-dev python3-pytest python3-scipy python3-matplotlib python3-venv
  libassimp-dev zlib1g-dev
  # muParser evaluates the spatial expressions of per-element material parameters
  libmuparser-dev
  # Pictures: headless OpenGL through EGL on Mesa (llvmpipe when there is no GPU), libpng;
  # ffmpeg encodes videos (sinew render --video)
  libegl-dev libgl1-mesa-dri libpng-dev ffmpeg
  # The interactive viewer (sinew view; optional: -DSINEW_WITH_VIEWER=OFF omits it): GLFW and
  # Dear ImGui; Xvfb and xauth run its test without a display (xvfb-run)
  libglfw3-dev libimgui-dev xvfb xauth
  # TetGen (AGPL-3.0) for tetrahedralizing surfaces; optional: -DSINEW_WITH_TETGEN=OFF omits it
  libtet1.5-dev
  # clang with libFuzzer and the sanitizer runtimes for the fuzz targets (fuzz/README.md)
  clang libclang-rt-14-dev
  # PETSc with OpenMPI for distributed solves (mpirun -n N sinew run); optional: -DSINEW_WITH_PETSC=OFF
  petsc-dev openmpi-bin
  # METIS, the distributed path's "metis" partitioner (Debian's PETSc has no METIS of its own)
  libmetis-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "dependencies: all ${#packages[@]} Debian packages present"
  exit 0
fi

echo "dependencies: installing ${missing[*]}"
sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "error: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
export DEBIAN_FRONTEND=noninteractive
if ! $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"; then
  # A fresh machine may have no package lists yet.
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
