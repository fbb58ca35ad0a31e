#!/usr/bin/env bash
# Fresh machine to green tests: setup, build, then the whole pytest suite.
#   scripts/test.sh [pytest arguments]
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"
bash "$ROOT/scripts/build.sh"
source "$ROOT/scripts/env.sh"
set +e
"$PYTHON" -m pytest -q "$@"
rc=$?
set -e
if [[ $rc -eq 5 ]]; then
    echo "test.sh: pytest collected no tests" >&2
    exit 1
fi
exit $rc
