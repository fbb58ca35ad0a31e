#!/usr/bin/env bash
# Fresh machine to results: setup, build, then every scene and the report.
#   scripts/main.sh [arguments of `python -m contarm run-all`]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"
bash "$ROOT/scripts/build.sh"
source "$ROOT/scripts/env.sh"
exec "$PYTHON" -m contarm run-all "$@"
