#!/usr/bin/env bash
# Installs the dependencies (scripts/setup.sh) and builds bodyskel, its tests and its
# benchmarks in build/ (Release). Extra arguments go to cmake's configure step.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$ROOT/scripts/setup.sh"
cmake -S "$ROOT" -B "$ROOT/build" -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
cmake --build "$ROOT/build" -j "$(nproc)"
