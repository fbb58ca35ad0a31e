#!/usr/bin/env bash
# Copies the figures that README.md and docs/ show from out/ (where `python -m contarm run-all` and
# `python -m contarm report` write them) into docs/figures/, which is committed (PNG and SVG).
# `python -m contarm run-all --update-docs` copies the scenes' figures itself.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
mkdir -p docs/figures
for f in out/fig5.png out/fig7/fig7.png out/fig8/fig8.png out/fig9/fig9.png \
         out/arm3_scurve/arm3_scurve.png out/arm3_closed_loop/arm3_closed_loop.png \
         out/report/wp_fig5_water.png out/report/wp_fig7.png out/report/stability.png; do
    [[ -f "$f" ]] || { echo "missing $f: run python -m contarm run-all and python -m contarm report" >&2; exit 1; }
    cp "$f" docs/figures/
    # the vector copy beside it (every figure is written as PNG and SVG)
    if [[ -f "${f%.png}.svg" ]]; then cp "${f%.png}.svg" docs/figures/; fi
done
echo "docs/figures updated"
