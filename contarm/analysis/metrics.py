"""Step-response metrics (docs/model.md section 8) and the paper-comparison summary.

For a response y(t) to a step at ``step_time``:

- ``initial``: y at the step time (the last sample at or before it); ``final``: y at the end;
- ``peak``: the extreme of y after the step in the direction of the step;
- ``overshoot`` [%] = 100*(peak - final)/(final - initial), 0 when the peak is the final value;
- ``rise_time`` [s]: from the first time y crosses 10 % of the step to the first time it
  crosses 90 % (linear interpolation between samples);
- ``settling_time`` [s]: time after the step time from which y stays within 2 % of the step
  size (|y - final| <= 0.02*|final - initial|) up to the end.
A step smaller than ``min_step`` gives no metrics (None).
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

import numpy as np


@dataclass(frozen=True)
class StepMetrics:
    initial: float
    final: float
    peak: float
    overshoot: float        # [%]
    rise_time: float        # [s]
    settling_time: float    # [s] after the step time

    def as_dict(self) -> dict[str, float]:
        return asdict(self)


def _crossing(t: np.ndarray, y: np.ndarray, level: float, sign: float) -> float:
    """First time sign*(y - level) >= 0, interpolated; nan if never."""
    above = sign * (y - level) >= 0.0
    idx = np.flatnonzero(above)
    if idx.size == 0:
        return float("nan")
    j = int(idx[0])
    if j == 0:
        return float(t[0])
    y0, y1 = y[j - 1], y[j]
    frac = (level - y0) / (y1 - y0) if y1 != y0 else 1.0
    return float(t[j - 1] + frac * (t[j] - t[j - 1]))


def step_metrics(t: np.ndarray, y: np.ndarray, step_time: float,
                 min_step: float = 1e-12) -> StepMetrics | None:
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    k0 = int(np.searchsorted(t, step_time, side="right")) - 1
    k0 = max(k0, 0)
    initial = float(y[k0])
    final = float(y[-1])
    amp = final - initial
    if abs(amp) <= min_step:
        return None
    sign = 1.0 if amp > 0 else -1.0
    ts, ys = t[k0:], y[k0:]
    peak = float(ys.max() if sign > 0 else ys.min())
    overshoot = 100.0 * (peak - final) / amp
    rise = _crossing(ts, ys, initial + 0.9 * amp, sign) - _crossing(ts, ys, initial + 0.1 * amp,
                                                                    sign)
    outside = np.flatnonzero(np.abs(ys - final) > 0.02 * abs(amp))
    if outside.size == 0:
        settle = 0.0
    else:
        j = int(outside[-1])
        settle = float(ts[min(j + 1, ts.size - 1)] - step_time)
    return StepMetrics(initial, final, peak, overshoot, rise, settle)


def scene_metrics(t: np.ndarray, columns: dict[str, np.ndarray], step_time: float
                  ) -> dict[str, dict[str, float] | None]:
    out: dict[str, dict[str, float] | None] = {}
    for name, y in columns.items():
        m = step_metrics(t, y, step_time)
        out[name] = None if m is None else m.as_dict()
    return out


def energy_drift(t: np.ndarray, columns: dict[str, np.ndarray]) -> dict[str, float] | None:
    """With no damping and no fluid, H = E_kin + E_pot - tau_e . l is conserved while tau_e is
    constant (docs/model.md section 6). Over the samples after the last change of tau_e: the range
    of H, and that range over the largest E_kin. None unless E_kin, E_pot, tau_e[1..3] and
    l[1..3] of the arm are all recorded."""
    names = ["arm.E_kin", "arm.E_pot"] + [f"arm.tau_e[{i}]" for i in (1, 2, 3)] + \
        [f"arm.l[{i}]" for i in (1, 2, 3)]
    if not all(n in columns for n in names):
        return None
    tau = np.column_stack([columns[f"arm.tau_e[{i}]"] for i in (1, 2, 3)])
    l = np.column_stack([columns[f"arm.l[{i}]"] for i in (1, 2, 3)])
    changed = np.flatnonzero(np.any(tau[1:] != tau[:-1], axis=1))
    k0 = int(changed[-1]) + 1 if changed.size else 0
    h = columns["arm.E_kin"] + columns["arm.E_pot"] - np.sum(tau * l, axis=1)
    h = h[k0:]
    ek = float(np.max(columns["arm.E_kin"][k0:]))
    rng = float(h.max() - h.min())
    return {"from_time": float(t[k0]), "H_range_J": rng, "E_kin_max_J": ek,
            "relative": rng / ek if ek > 0 else float("nan")}


# ---- the summary against the paper -------------------------------------------------------

_LABELS = {"overshoot": ("overshoot", "%"), "rise_time": ("rise time 10-90 %", "s"),
           "settling_time": ("settling time (2 %)", "s"), "final": ("steady state", "")}


def _agrees(ours: float, paper: float) -> bool:
    return abs(ours) < 0.5 if paper == 0.0 else abs(ours - paper) <= 0.15 * abs(paper)


def summary_markdown(results: dict[str, dict[str, Any]]) -> str:
    """``results``: scene name -> {"metrics": {var: metrics or None},
    "paper": {var: {metric: value}}, "title": str}."""
    lines = ["# Our numbers beside the paper's", "",
             "Metrics of docs/model.md section 8 (overshoot = (peak - final)/(final - initial); rise "
             "time 10-90 %; settling time: staying within 2 % of the step, counted from the "
             "step time). Generated by `python -m contarm run-all`. \"paper (text)\" is the "
             "number the paper's text states, \"paper (plot)\" the same read off its plotted "
             "curve where the two disagree: the text's phi overshoots of Fig. 5 (21.34 %, "
             "4.34 %) are smaller than its plotted phi curves show (docs/model.md section 8).",
             "",
             "| scene | variable | metric | ours | paper (text) | paper (plot) | note |",
             "|---|---|---|---|---|---|---|"]
    for scene, res in results.items():
        metrics = res.get("metrics") or {}
        paper = res.get("paper") or {}
        notes = res.get("notes") or {}
        plotted = res.get("paper_plot") or {}
        for var, m in metrics.items():
            if m is None:
                lines.append(f"| {scene} | `{var}` | step | (no step) | | | |")
                continue
            for metric in ("overshoot", "rise_time", "settling_time", "final"):
                label, unit = _LABELS[metric]
                ours = m[metric]
                want = paper.get(var, {}).get(metric)
                ptxt = "-" if want is None else f"{want:g} {unit}".strip()
                read = plotted.get(var, {}).get(metric)
                pplot = "" if read is None else f"about {read:g} {unit}".strip()
                note = notes.get(var, {}).get(metric, "")
                if not note and want is not None:
                    note = ("Agrees within 15 % of the paper's number." if _agrees(ours, want)
                            else "Differs from the paper's number (no explanation recorded).")
                lines.append(f"| {scene} | `{var}` | {label} | {ours:.4g} {unit} | {ptxt} | "
                             f"{pplot} | {note} |".replace("  |", " |"))
    drift = {k: v["energy"] for k, v in results.items() if v.get("energy")}
    if drift:
        lines += ["", "Energy balance (no damping, no fluid): H = E_kin + E_pot - tau_e . l while "
                  "tau_e is constant:", "", "| scene | from t [s] | range of H [J] | max E_kin [J] "
                  "| range / max E_kin |", "|---|---|---|---|---|"]
        for k, e in drift.items():
            lines.append(f"| {k} | {e['from_time']:g} | {e['H_range_J']:.3g} | "
                         f"{e['E_kin_max_J']:.3g} | {e['relative']:.2e} |")
    others = {k: v for k, v in results.items() if not v.get("metrics")}
    if others:
        lines += ["", "Scenes without a step (extremes over the run):", "",
                  "| scene | variable | min | max |", "|---|---|---|---|"]
        for scene, res in others.items():
            for var, (lo, hi) in (res.get("extremes") or {}).items():
                if var.startswith("arm."):
                    lines.append(f"| {scene} | `{var}` | {lo:.4g} | {hi:.4g} |")
    lines.append("")
    return "\n".join(lines)
