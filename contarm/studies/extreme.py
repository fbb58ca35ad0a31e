"""The stiff and extreme suite (docs/report.md): every case through the ContinuumArm FMU.

Each case runs in its own Python subprocess (``python -m contarm.studies.extreme --case
NAME``), so a crash of the FMU (a signal) is caught and reported as FAIL, and a hang is cut by
a timeout.

PASS means: the run finished with finite outputs inside the case's physical bounds on l, or it
stopped with a clean fmi2Discard / fmi2Error that the FMU documented in its log (a message);
never a crash, a hang, or a non-finite output with fmi2OK. Cases with ``expect`` also check a
property (phi stays 0 in pure elongation, phi passes pi, energy drift below a bound).

The energy of the conservative case (no damping, in air, no fluid, a constant input tau) is
``H = E_kin + E_pot - tau . l`` (the constant input is a potential force); its drift is
``max |H(t) - H(0)|`` relative to ``max E_kin`` (the energy that is exchanged).

``python -m contarm extreme`` runs the full suite and writes out/report/extreme.md and
extreme.json; ``--fast`` runs the subset used by tests/test_report_extreme.py.
"""
from __future__ import annotations

import argparse
import json
import math
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from typing import Any, Sequence

import numpy as np

from .. import paths
from ..analysis.results import command_parser
from ..cosim.fmu import Status
from ..cosim.openloop import TIMEOUT, run_open_loop

OUT = paths.report_dir()

L_MAX, L_MIN, K1, K2 = 0.044, 0.0, 700.0, 1e6
CRASH = -2            # status of a case whose process died (TIMEOUT: it hung)
STATUS_LABELS = {TIMEOUT: "hang", CRASH: "crash"}
WATER: dict[str, Any] = {"in_water": True, "d": 15.0}


@dataclass(frozen=True)
class Case:
    name: str
    what: str
    params: dict[str, Any]
    switch_times: tuple[float, ...]
    taus: tuple[tuple[float, float, float], ...]
    stop: float = 1.0
    step: float = 1e-3
    conservative: bool = False
    expect: str = ""               # "phi0", "phi_gt_pi", "drift<1e-8", "error_ok"
    fast: bool = False
    timeout: float = 60.0
    seeds: int = 0                 # > 0: random piecewise-constant inputs, this many seeds

    def bounds(self) -> tuple[float, float]:
        """Physical bounds on l: the limits, widened by twice the static penetration of the
        largest force into the limit spring, plus 5 mm of dynamic overshoot."""
        p = self.params
        lmin, lmax = p.get("l_min", L_MIN), p.get("l_max", L_MAX)
        k2 = p.get("k2", K2)
        fpos = max([max(t) for t in self.taus] + [0.0])
        fneg = max([-min(t) for t in self.taus] + [0.0])
        if self.seeds:
            fpos, fneg = 500.0, 100.0
        return lmin - 2 * fneg / k2 - 5e-3, lmax + 2 * fpos / k2 + 5e-3


def _step_at(t0: float, tau: tuple[float, float, float]) -> dict[str, Any]:
    return {"switch_times": (t0,), "taus": ((0.0, 0.0, 0.0), tau)}


def cases() -> list[Case]:
    c: list[Case] = []
    add = c.append
    add(Case("paper_law_50N", "paper elastic law (limit_law=1), 50 N step into l_max, water",
             {**WATER, "limit_law": 1}, **_step_at(0.2, (50, 0, 0)), fast=True, timeout=20.0))
    add(Case("paper_law_500N", "paper elastic law, 500 N step into l_max, water",
             {**WATER, "limit_law": 1}, **_step_at(0.2, (500, 0, 0))))
    add(Case("paper_law_50N_noevents", "paper law, 50 N, limit_events off, water",
             {**WATER, "limit_law": 1, "limit_events": False}, **_step_at(0.2, (50, 0, 0))))
    add(Case("k2_1e8", "continuous law with k2 = 1e8 N/m, 50 N step into l_max, water",
             {**WATER, "k2": 1e8}, **_step_at(0.2, (50, 0, 0)), fast=True))
    add(Case("k2_1e8_adams", "k2 = 1e8 with CVODE Adams, 50 N step into l_max, water",
             {**WATER, "k2": 1e8, "solver": 1}, **_step_at(0.2, (50, 0, 0))))
    add(Case("k2_1e8_rk4", "k2 = 1e8 with fixed-step RK4, 10 substeps of 0.1 ms, 50 N on l1",
             {**WATER, "k2": 1e8, "solver": 2, "rk4_substeps": 10},
             **_step_at(0.2, (50, 0, 0)), fast=True))
    add(Case("k2_1e8_rk4_unstable", "k2 = 1e8, RK4 with 2 substeps of 0.5 ms, (50, 50, 50) N: "
             "beyond RK4's stability limit", {**WATER, "k2": 1e8, "solver": 2,
             "rk4_substeps": 2}, **_step_at(0.2, (50, 50, 50)), fast=True))
    add(Case("lmin_negative", "l_min = -0.02 m (contracting actuators), -30 N pulls l1 "
             "into it, water", {**WATER, "l_min": -0.02}, **_step_at(0.2, (-30, 0, 0)),
             fast=True))
    add(Case("lmin_negative_paper", "l_min = -0.02 m, paper law (jump at l_min), -30 N",
             {**WATER, "l_min": -0.02, "limit_law": 1}, **_step_at(0.2, (-30, 0, 0))))
    add(Case("no_damping_100s", "d = 0, air, rtol 1e-10: 100 s of free oscillation about "
             "tau = (20, 20, 20) N from l = (35, 25, 25) mm", {"in_water": False, "d": 0.0,
             "rtol": 1e-10, "atol": 1e-14, "l_start[1]": 0.035, "l_start[2]": 0.025,
             "l_start[3]": 0.025}, (), ((20.0, 20.0, 20.0),), stop=100.0, step=1e-2,
             conservative=True, expect="drift<1e-8", timeout=600.0))
    add(Case("no_damping_100s_adams", "the same with CVODE Adams", {"in_water": False,
             "d": 0.0, "solver": 1, "rtol": 1e-10, "atol": 1e-14, "l_start[1]": 0.035,
             "l_start[2]": 0.025, "l_start[3]": 0.025}, (), ((20.0, 20.0, 20.0),), stop=100.0,
             step=1e-2, conservative=True, expect="drift<1e-8", timeout=600.0))
    add(Case("no_damping_100s_rtol1e-12", "the same with BDF at rtol 1e-12", {"in_water": False,
             "d": 0.0, "rtol": 1e-12, "atol": 1e-16, "l_start[1]": 0.035,
             "l_start[2]": 0.025, "l_start[3]": 0.025}, (), ((20.0, 20.0, 20.0),), stop=100.0,
             step=1e-2, conservative=True, expect="drift<1e-8", timeout=600.0))
    add(Case("no_damping_1s", "the same, 1 s", {"in_water": False, "d": 0.0, "rtol": 1e-10,
             "atol": 1e-14, "l_start[1]": 0.035, "l_start[2]": 0.025, "l_start[3]": 0.025},
             (), ((20.0, 20.0, 20.0),), stop=1.0, step=1e-2, conservative=True,
             expect="drift<1e-8", fast=True))
    add(Case("pure_elongation_lmax", "straight start, (50, 50, 50) N: pure elongation into "
             "l_max, water", dict(WATER), **_step_at(0.2, (50, 50, 50)), expect="phi0",
             fast=True))
    add(Case("near_straight", "near-straight start (phi = 1e-9: l1 = 1.35e-11 m), "
             "(25, 25, 25) N, water", {**WATER, "l_start[1]": 1.35e-11},
             **_step_at(0.2, (25, 25, 25)), fast=True))
    add(Case("max_bending", "maximum bending: 50 N on l1 alone holds it at l_max "
             "(l2, l3 float up in water, so phi stays below 3.26 rad), water", dict(WATER),
             **_step_at(0.2, (50, 0, 0))))
    add(Case("beyond_pi_5kN", "forced beyond: 5 kN on l1 (phi > pi), water",
             dict(WATER), **_step_at(0.2, (5000, 0, 0)), expect="phi_gt_pi", fast=True))
    add(Case("beyond_pi_msf8", "5 kN on l1 with msf kinematics of order 8, water",
             {**WATER, "kinematics": 1, "msf_order": 8}, **_step_at(0.2, (5000, 0, 0)),
             expect="phi_gt_pi"))
    add(Case("water_x10", "water ten times denser (rho_w = 1e4), 25 N step",
             {**WATER, "rho_w": 1e4}, **_step_at(0.2, (25, 0, 0)), fast=True))
    add(Case("air", "air (in_water = false), 25 N step", {"in_water": False, "d": 15.0},
             **_step_at(0.2, (25, 0, 0))))
    add(Case("air_no_damping", "air, d = 0 (Fig. 4a), 25 N step, rtol 1e-10",
             {"in_water": False, "d": 0.0, "rtol": 1e-10, "atol": 1e-14},
             **_step_at(0.2, (25, 0, 0)), conservative=True, expect="drift<1e-8"))
    add(Case("step_1e4N", "step of 1e4 N on l1, water", dict(WATER),
             **_step_at(0.2, (1e4, 0, 0)), fast=True))
    add(Case("step_1e4N_all", "step of 1e4 N on all three, water", dict(WATER),
             **_step_at(0.2, (1e4, 1e4, 1e4))))
    add(Case("step_minus_1e4N", "step of -1e4 N on l1 (into l_min), water", dict(WATER),
             **_step_at(0.2, (-1e4, 0, 0))))
    add(Case("step_1e4N_adams", "1e4 N with CVODE Adams, water", {**WATER, "solver": 1},
             **_step_at(0.2, (1e4, 0, 0))))
    add(Case("comm_step_1s", "communication step 1 s (25 N from t = 0, 3 s), water",
             dict(WATER), (), ((25.0, 0.0, 0.0),), stop=3.0, step=1.0, fast=True))
    add(Case("comm_step_1e-7s", "communication step 1e-7 s (25 N from 5 ms, 10 ms), water",
             dict(WATER), **_step_at(0.005, (25, 0, 0)), stop=0.01, step=1e-7,
             timeout=300.0))
    add(Case("comm_step_1e-7s_short", "communication step 1e-7 s, 1 ms", dict(WATER),
             **_step_at(0.0005, (25, 0, 0)), stop=0.001, step=1e-7, fast=True))
    add(Case("random_200", "random piecewise-constant inputs, 200 seeds (1 s each, new "
             "values in [-100, 500] N every 50..200 ms; water/air, both limit laws)", {},
             (), ((0.0, 0.0, 0.0),), seeds=200, timeout=900.0))
    add(Case("random_5", "random piecewise-constant inputs, 5 seeds", {}, (),
             ((0.0, 0.0, 0.0),), seeds=5, fast=True))
    return c


def random_case(seed: int) -> tuple[dict[str, Any], list[float], list[list[float]]]:
    rng = np.random.default_rng(seed)
    params: dict[str, Any] = {"in_water": bool(seed % 2 == 0), "d": 15.0,
                              "limit_law": int(seed % 4 >= 2)}
    t, sw, taus = 0.0, [], [[0.0, 0.0, 0.0]]
    while True:
        t += float(rng.uniform(0.05, 0.2))
        if t >= 1.0:
            break
        sw.append(round(t, 3))
        taus.append([float(x) for x in rng.uniform(-100.0, 500.0, size=3)])
    return params, sw, taus


# ------------------------------------------------------------------------- one case

def _judge_run(case: Case, params: dict[str, Any], sw: Sequence[float],
               taus: Sequence[Sequence[float]]) -> dict[str, Any]:
    run = run_open_loop(params, sw, taus, case.stop, case.step,
                        out_every=max(1, int(round(1e-3 / case.step))) if case.step < 1e-3
                        else 1, logging=False, timeout=case.timeout * 0.9)
    Y = run.Y
    finite = bool(np.all(np.isfinite(Y))) if Y.size else True
    lo, hi = case.bounds()
    out: dict[str, Any] = {"status": run.status, "t_end": run.t_end, "wall": run.wall,
                           "steps": run.stats.get("n_steps", math.nan),
                           "rhs": run.stats.get("n_rhs_evals", math.nan),
                           "limit_events": run.stats.get("n_limit_events", math.nan),
                           "message": run.message, "log": run.log[-2:]}
    if Y.size:
        out["l_max"] = float(np.nanmax(Y[:, 0:3])) if finite else math.nan
        out["l_min"] = float(np.nanmin(Y[:, 0:3])) if finite else math.nan
        out["phi_max"] = float(np.nanmax(Y[:, 6])) if finite else math.nan
    ok = True
    why = []
    if run.status == TIMEOUT:
        ok = False
        why.append("hang (timeout)")
    elif run.status in (Status.DISCARD, Status.ERROR):
        if not run.log:
            ok = False
            why.append(f"{Status(run.status).fmi_name} without a log message")
        else:
            why.append(f"clean {Status(run.status).fmi_name}: {run.log[-1][:160]}")
    elif run.status > Status.ERROR:
        ok = False
        why.append(f"status {Status(run.status).fmi_name}")
    if not finite:
        ok = False
        why.append("non-finite output with fmi2OK")
    elif Y.size and (out["l_min"] < lo or out["l_max"] > hi):
        # every recorded row was returned with fmi2OK (a failed step is not recorded)
        ok = False
        why.append(f"l outside [{lo:.4g}, {hi:.4g}] m with fmi2OK"
                   + (" before the failure" if run.failed else ""))
    if case.conservative and finite and Y.size and not run.failed:
        # after the last input switch the input is constant: a potential force
        t_sw = max(sw) if len(sw) else 0.0
        sel = run.t >= t_sw - 1e-12
        tau = np.array(taus[len(sw)])
        H = Y[sel, 7] + Y[sel, 8] - Y[sel, 0:3] @ tau
        ek = float(np.max(Y[sel, 7]))
        dH = float(np.max(np.abs(H - H[0])))
        out["drift_rel"] = dH / ek if ek > 0 else math.nan
        out["drift_tot"] = dH / abs(Y[sel, 7][0] + Y[sel, 8][0])
        out["drift_abs_J"] = dH
    return {"ok": ok, "why": why, **out}


def _status_label(status: Any) -> Any:
    """The label of a case's status (an fmi2Status, or hang / crash), or the value itself."""
    if not isinstance(status, int):
        return status
    if status in STATUS_LABELS:
        return STATUS_LABELS[status]
    return Status(status).label if Status.OK <= status <= Status.ERROR else status


def run_seed(case: Case, seed: int) -> dict[str, Any]:
    """One seed of a random case (the subprocess side)."""
    params, sw, taus = random_case(seed)
    sub = Case(case.name, case.what, params, tuple(sw),
               tuple((float(t[0]), float(t[1]), float(t[2])) for t in taus), timeout=case.timeout)
    return _judge_run(sub, params, sw, taus)


def run_case(case: Case) -> dict[str, Any]:
    """Run one (non-random) case in this process (the subprocess side)."""
    r = _judge_run(case, case.params, case.switch_times, case.taus)
    if r["ok"] and case.expect:
        if case.expect == "phi0" and r.get("phi_max", 0.0) > 1e-9:
            r["ok"] = False
            r["why"].append(f"phi reached {r['phi_max']:.3g} rad in pure elongation")
        if case.expect == "phi_gt_pi" and r["status"] <= Status.WARNING \
                and not r.get("phi_max", 0) > math.pi:
            r["ok"] = False
            r["why"].append(f"phi_max = {r.get('phi_max')} does not pass pi")
    if case.expect.startswith("drift<") and "drift_rel" in r:
        bound = float(case.expect[6:])
        r["drift_ok"] = bool(r["drift_rel"] < bound)
        r["why"].append(f"energy drift {r['drift_rel']:.2e} of max E_kin "
                        f"({'below' if r['drift_ok'] else 'ABOVE'} {bound:g}), "
                        f"{r['drift_tot']:.2e} of |E_kin + E_pot| at t0")
    return r


def _random_in_subprocesses(case: Case) -> dict[str, Any]:
    """A random case: one subprocess per seed (a hang or crash is that seed's FAIL)."""
    t0 = time.perf_counter()
    agg: dict[str, Any] = {"steps": 0.0, "rhs": 0.0, "l_max": -math.inf, "l_min": math.inf,
                           "phi_max": -math.inf}
    statuses, whys, oks = [], [], []
    for seed in range(case.seeds):
        r = _child(case, ["--seed", str(seed)], per_seed_timeout(case))
        oks.append(r["ok"])
        statuses.append(r["status"])
        if not r["ok"]:
            whys.append(f"seed {seed} ({random_case(seed)[0]}): {'; '.join(r['why'])[:120]}")
        for k in ("steps", "rhs"):
            v = r.get(k)
            agg[k] += v if isinstance(v, (int, float)) and math.isfinite(v) else 0.0
        for k, fn in (("l_max", max), ("l_min", min), ("phi_max", max)):
            v = r.get(k)
            if isinstance(v, float) and math.isfinite(v):
                agg[k] = fn(agg[k], v)
    n_clean = sum(1 for s in statuses if s in (Status.DISCARD, Status.ERROR))
    n_fail = sum(1 for o in oks if not o)
    why = [f"{case.seeds} seeds: {case.seeds - n_clean - n_fail} finished, {n_clean} clean "
           f"fmi2Discard/fmi2Error, {n_fail} FAIL"] + whys[:4]
    return {"ok": all(oks), "why": why, "status": max(statuses), **agg,
            "wall": time.perf_counter() - t0, "t_end": case.stop, "message": ""}


def per_seed_timeout(case: Case) -> float:
    return 30.0


def _child(case: Case, extra: list[str], timeout: float) -> dict[str, Any]:
    t0 = time.perf_counter()
    try:
        cp = subprocess.run([sys.executable, "-m", "contarm.studies.extreme", "--case", case.name,
                             *extra, "--json"], capture_output=True, text=True,
                            timeout=timeout, cwd=str(paths.PACKAGE_DIR.parent))
    except subprocess.TimeoutExpired:
        return {"ok": False, "why": [f"hang: no result within {timeout} s"],
                "status": TIMEOUT, "wall": time.perf_counter() - t0}
    if cp.returncode != 0:
        return {"ok": False, "why": [f"crash: exit code {cp.returncode}; "
                                     f"{cp.stderr.strip()[-300:]}"],
                "status": CRASH, "wall": time.perf_counter() - t0}
    line = [ln for ln in cp.stdout.splitlines() if ln.startswith("{")][-1]
    return json.loads(line)


def run_in_subprocess(case: Case) -> dict[str, Any]:
    """Run a case in child processes (one per seed for a random case)."""
    if case.seeds:
        return _random_in_subprocesses(case)
    return _child(case, [], case.timeout)


# ------------------------------------------------------------------------- table

def _fmt(v: Any, f: str) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "-"
    return format(v, f)


def table(rows: list[tuple[Case, dict[str, Any]]]) -> str:
    head = ("| case | what | result | status | max l [m] | min l [m] | max phi [rad] | "
            "energy drift (rel.) | steps | RHS evals | wall [s] | note |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    lines = []
    for c, r in rows:
        lines.append(
            f"| {c.name} | {c.what} | {'PASS' if r['ok'] else 'FAIL'} | "
            f"{_status_label(r.get('status'))} | {_fmt(r.get('l_max'), '.5g')} | "
            f"{_fmt(r.get('l_min'), '.4g')} | {_fmt(r.get('phi_max'), '.4g')} | "
            f"{_fmt(r.get('drift_rel'), '.2e')} | {_fmt(r.get('steps'), '.0f')} | "
            f"{_fmt(r.get('rhs'), '.0f')} | {_fmt(r.get('wall'), '.2f')} | "
            f"{'; '.join(r.get('why', [])).replace('|', '/')[:220]} |")
    return head + "\n".join(lines) + "\n"


def run_suite(fast: bool = False, names: Sequence[str] | None = None,
              write: bool = True) -> list[tuple[Case, dict[str, Any]]]:
    sel = [c for c in cases() if (not fast or c.fast) and (not names or c.name in names)]
    rows = []
    for c in sel:
        print(f"  {c.name} ...", file=sys.stderr, end="", flush=True)
        r = run_in_subprocess(c)
        print(f" {'PASS' if r['ok'] else 'FAIL'} ({r.get('wall', 0):.1f} s)", file=sys.stderr)
        rows.append((c, r))
    if write:
        OUT.mkdir(parents=True, exist_ok=True)
        tag = "extreme_fast" if fast else "extreme"
        old = OUT / f"{tag}.json"
        if names and old.exists():
            # --only: replace those rows in the existing table, keep the others
            known = {c.name: c for c in cases()}
            prev = {d["case"]["name"]: d["result"] for d in json.loads(old.read_text())}
            new = {c.name: r for c, r in rows}
            order = [n for n in known if n in prev or n in new]
            rows = [(known[n], new[n] if n in new else prev[n]) for n in order]
        (OUT / f"{tag}.md").write_text(
            f"# Stiff and extreme suite ({'fast subset' if fast else 'full'})\n\n"
            "ContinuumArm FMU, CVODE BDF unless the case says otherwise, rtol 1e-6 unless "
            "said; each case in its own process.\n\n" + table(rows))
        (OUT / f"{tag}.json").write_text(json.dumps(
            [{"case": asdict(c), "result": r} for c, r in rows], indent=1, default=str))
    return rows


def main(argv: Sequence[str] | None = None) -> int:
    ap = command_parser("extreme", "Stiff and extreme suite of the arm FMU; writes "
                        "out/report/extreme.md (or extreme_fast.md).")
    ap.add_argument("--fast", action="store_true", help="only the fast subset (< 60 s)")
    ap.add_argument("--only", nargs="*", help="case names")
    ap.add_argument("--case", help=argparse.SUPPRESS)
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--seed", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--list", action="store_true", help="list the cases")
    a = ap.parse_args(argv)
    if a.list:
        for c in cases():
            print(f"{c.name:28s} {'fast ' if c.fast else '     '}{c.what}")
        return 0
    if a.case:
        c = {c.name: c for c in cases()}[a.case]
        r = run_seed(c, a.seed) if a.seed is not None else run_case(c)
        print(json.dumps(r, default=float))
        return 0
    try:
        paths.arm_fmu()
    except paths.MissingFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    rows = run_suite(a.fast, a.only)
    print(table(rows))
    return 0 if all(r["ok"] for _, r in rows) else 1


if __name__ == "__main__":      # the child process of run_in_subprocess
    raise SystemExit(main())
