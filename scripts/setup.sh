#!/usr/bin/env bash
# Installs every Debian 12 package bodyskel needs to build, test and benchmark.
# Idempotent and non-interactive; safe to run on every build.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  libtbb-dev                      # TBB: parallel loops, task groups
  libopenmesh-dev                 # OpenMesh: OBJ/PLY/STL/OFF readers and writers
  pocl-opencl-icd ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers  # OpenCL on the CPU
  libeigen3-dev                   # Eigen: small linear algebra, sparse Cholesky (skin weights)
  libpugixml-dev                  # Collada XML
  libtinygltf-dev nlohmann-json3-dev libstb-dev  # glTF 2.0 (tinygltf uses nlohmann-json and stb)
  libcli11-dev libfmt-dev         # command line, formatting
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  python3                         # shared/tools/score.py in the accuracy tests
  assimp-utils                    # third-party Collada check in the tests
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
