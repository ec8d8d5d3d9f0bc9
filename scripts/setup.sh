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
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
# Node.js with npm, for the Khronos glTF Validator the export tests run. Any install
# with an npm on PATH will do (e.g. NodeSource's nodejs, which bundles npm); otherwise
# Debian's.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi
if ((${#missing[@]})); then
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The glTF Validator itself (npm package gltf-validator, pinned by the lock file), into
# tests/export/node_modules where tests/export/validate_gltf.js looks for it.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ ! -f "$ROOT/tests/export/node_modules/gltf-validator/package.json" ] ||
   [ "$ROOT/tests/export/package-lock.json" -nt "$ROOT/tests/export/node_modules/.package-lock.json" ]; then
  npm ci --prefix "$ROOT/tests/export" --no-audit --no-fund --loglevel=error
fi
