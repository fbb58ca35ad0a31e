#!/usr/bin/env bash
# The long FMI fuzzing run (docs/fmu.md, "Fuzzing"): the fuzz tests of tests/test_fuzz_fmi.py with the
# Hypothesis profile "long" (random sequences; EXAMPLES per fuzz test before the file's
# scaling, default 20000), then its summary into docs/results/fuzz.md (or
# $CONTARM_RESULTS_DIR/fuzz.md): date, machine, commit, sequences, calls, statuses seen,
# known defects met, failures.
#   scripts/fuzz.sh [EXAMPLES]
# Needs the FMUs and their sanitizer builds (scripts/build.sh).
set -uo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$ROOT"
export CONTARM_FUZZ_EXAMPLES="${1:-20000}"
work="$ROOT/build/fuzz"
results="${CONTARM_RESULTS_DIR:-$ROOT/docs/results}"
mkdir -p "$work" "$results"
export CONTARM_FUZZ_STATS="$work/stats.json"
rm -f "$CONTARM_FUZZ_STATS"
start=$(date +%s)
"$PYTHON" -m pytest -q -p no:cacheprovider tests/test_fuzz_fmi.py --hypothesis-profile=long \
    -k "fuzz_jointpid or fuzz_continuum_arm" 2>&1 | tee "$work/pytest.log"
rc=${PIPESTATUS[0]}
if [[ ! -f "$CONTARM_FUZZ_STATS" ]]; then
    echo "fuzz.sh: no statistics written (pytest exit code $rc)" >&2
    exit 1
fi
(cd "$ROOT/tests" && "$PYTHON" fuzz_report.py "$CONTARM_FUZZ_STATS" "$work/pytest.log" "$rc" \
    "$(( $(date +%s) - start ))") > "$work/fuzz.md" && mv "$work/fuzz.md" "$results/fuzz.md"
echo "fuzz.sh: summary in $results/fuzz.md (pytest exit code $rc)"
exit "$rc"
