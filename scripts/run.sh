#!/usr/bin/env bash
# The main job on a fresh machine: installs, builds, and runs `bodyskel extract` on the
# given mesh (or on a generated sample body when none is given). Arguments go to extract.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$ROOT/scripts/build.sh"
exec "$ROOT/build/bodyskel" extract "$@"
