"""Benchmark of the ContinuumArm FMU on the Fig. 5 water scene (docs/fmu.md, "Benchmark").

    python -m contarm bench fmu [--fmu build/ContinuumArm.fmu] [--repeat 5] [--no-twin]

Scene: in water, tau_e = (25, 0, 0) N from t = 0.2 s, 1 s, communication step 1 ms,
rtol 1e-6. Prints
  (a) the real-time factor timed inside the process around the doStep calls: by a small
      C host (clock_gettime around each fmi2DoStep) and from Python through fmpy/ctypes;
  (b) the real-time factor end to end with fmpy.simulate_fmu (extract, instantiate, input
      table, output recording);
  (c) the numpy twin with scipy solve_ivp (Radau, LSODA) at matched accuracy: the largest
      rtol whose max error in l is no worse than the FMU's, both against a tight reference;
  (d) heap bytes held by one instance and per instance with 1000 live instances, and the
      number of malloc/calloc/realloc calls inside doStep after the first step (the C host
      counts them by wrapping glibc's allocator);
  (e) a closed-loop-like load (input changed at every 10 us step): CVODE, which restarts
      at every changed input, against RK4 with one sub-step.
"""
from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from ..analysis.results import command_line, command_parser, write_results
from .. import paths
from ..cosim.fmu import FMU, extracted


T_END, H, T_STEP, FORCE, RTOL = 1.0, 1e-3, 0.2, 25.0, 1e-6

HOST_C = r"""
#define _GNU_SOURCE
#include <dlfcn.h>
#include <malloc.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "fmi2Functions.h"

/* optional lists "vr:before:after,..." (inputs stepped at t_step besides vr_tau) and
   "vr:value,..." (parameters set before initialisation); "-" for none */
typedef struct { fmi2ValueReference vr; double a, b; } spec;
static int parse(const char *s, spec *out, int max) {
    int n = 0;
    while (s && *s && *s != '-' && n < max) {
        char *end;
        out[n].vr = (fmi2ValueReference)strtoul(s, &end, 10);
        out[n].a = strtod(end + 1, &end);
        out[n].b = *end == ':' ? strtod(end + 1, &end) : out[n].a;
        n++;
        s = *end == ',' ? end + 1 : end;
    }
    return n;
}

/* glibc's allocator, wrapped: counts calls and live bytes of the whole process */
extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void __libc_free(void *);
static long n_alloc = 0;
static long long live = 0;
void *malloc(size_t n) { void *p = __libc_malloc(n); n_alloc++; if (p) live += malloc_usable_size(p); return p; }
void *calloc(size_t a, size_t b) { void *p = __libc_calloc(a, b); n_alloc++; if (p) live += malloc_usable_size(p); return p; }
void *realloc(void *q, size_t n) {
    long long before = q ? (long long)malloc_usable_size(q) : 0;
    void *p = __libc_realloc(q, n); n_alloc++;
    if (p) live += (long long)malloc_usable_size(p) - before;
    return p;
}
void free(void *p) { if (p) live -= malloc_usable_size(p); __libc_free(p); }

static void logger(fmi2ComponentEnvironment e, fmi2String n, fmi2Status s, fmi2String c,
                   fmi2String m, ...) { (void)e; (void)n; (void)c; if (s >= fmi2Warning) fprintf(stderr, "%s\n", m); }
static void *cb_calloc(size_t a, size_t b) { return calloc(a, b); }
static void cb_free(void *p) { free(p); }

static double now(void) { struct timespec ts; clock_gettime(CLOCK_MONOTONIC, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }
/* the thread's CPU time: what a loaded (shared) machine does not inflate */
static double cpu(void) { struct timespec ts; clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts); return ts.tv_sec + 1e-9 * ts.tv_nsec; }

#define LOAD(name) static name##TYPE *name; name = (name##TYPE *)dlsym(lib, #name); \
    if (!name) { fprintf(stderr, "missing %s\n", #name); return 2; }

int main(int argc, char **argv) {
    void *lib;
    const char *guid = argv[2];
    fmi2ValueReference vr_tau = (fmi2ValueReference)atoi(argv[3]);
    fmi2ValueReference vr_l1 = (fmi2ValueReference)atoi(argv[4]);
    fmi2ValueReference vr_water = (fmi2ValueReference)atoi(argv[5]);
    fmi2ValueReference vr_over = (fmi2ValueReference)atoi(argv[13]);
    fmi2Boolean over = (fmi2Boolean)atoi(argv[14]);
    int repeat = atoi(argv[6]), n_live = atoi(argv[7]);
    double rtol = atof(argv[8]), t_end = atof(argv[9]), h = atof(argv[10]);
    double t_step = atof(argv[11]), force = atof(argv[12]);
    int steps = (int)(t_end / h + 0.5), r, k;
    double best = 1e30, best_cpu = 1e30, l1 = 0;
    long allocs_in_steps = -1;
    double c0;
    fmi2CallbackFunctions cb = {logger, cb_calloc, cb_free, NULL, NULL};
    fmi2Boolean water = fmi2True;
    fmi2Component *many;
    long long live0, live1;
    spec in[64], par[64];
    int n_in, n_par, j;
    if (argc < 17) return 2;
    n_in = parse(argv[15], in, 64);
    n_par = parse(argv[16], par, 64);
    lib = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
    if (!lib) { fprintf(stderr, "%s\n", dlerror()); return 2; }
    LOAD(fmi2Instantiate) LOAD(fmi2FreeInstance) LOAD(fmi2SetupExperiment)
    LOAD(fmi2EnterInitializationMode) LOAD(fmi2ExitInitializationMode) LOAD(fmi2DoStep)
    LOAD(fmi2SetReal) LOAD(fmi2GetReal) LOAD(fmi2SetBoolean)
    for (r = 0; r < 2 * repeat; r++) { /* repeat runs timed by each clock */
        fmi2Component c = fmi2Instantiate("bench", fmi2CoSimulation, guid, "", &cb, 0, 0);
        double total = 0, total_cpu = 0, f = 0;
        long a0 = 0;
        fmi2SetupExperiment(c, 1, rtol, 0.0, 0, 0.0);
        fmi2SetBoolean(c, &vr_water, 1, &water);
        fmi2SetBoolean(c, &vr_over, 1, &over);
        for (j = 0; j < n_par; j++) fmi2SetReal(c, &par[j].vr, 1, &par[j].a);
        fmi2EnterInitializationMode(c);
        if (fmi2ExitInitializationMode(c) != fmi2OK) return 1;
        c0 = cpu();
        for (k = 0; k < steps; k++) {
            double t = k * h, t0;
            f = t >= t_step - 1e-12 ? force : 0.0;
            fmi2SetReal(c, &vr_tau, 1, &f);
            for (j = 0; j < n_in; j++) {
                double x = t >= t_step - 1e-12 ? in[j].b : in[j].a;
                fmi2SetReal(c, &in[j].vr, 1, &x);
            }
            if (k == 1) a0 = n_alloc;
            /* wall time around each doStep in even runs; in odd runs the thread's CPU
               time of the whole loop (its clock is a system call, too slow to read
               around a microsecond step) */
            if (r % 2 == 0) {
                t0 = now();
                if (fmi2DoStep(c, t, h, fmi2True) != fmi2OK) return 1;
                total += now() - t0;
            } else if (fmi2DoStep(c, t, h, fmi2True) != fmi2OK) {
                return 1;
            }
            fmi2GetReal(c, &vr_l1, 1, &l1);
        }
        if (r == 0) allocs_in_steps = n_alloc - a0;
        if (r % 2 == 1) total_cpu = cpu() - c0;
        if (r % 2 == 0 && total < best) best = total;
        if (r % 2 == 1 && total_cpu < best_cpu) best_cpu = total_cpu;
        fmi2FreeInstance(c);
    }
    printf("{\"doStep_seconds\": %.9g, \"doStep_cpu_seconds\": %.9g, \"steps\": %d, \"l1_end\": %.17g, \"allocs_after_first_step\": %ld", best, best_cpu, steps, l1, allocs_in_steps);
    /* memory: one instance, then n_live live ones (initialised, one step taken) */
    many = (fmi2Component *)calloc((size_t)n_live, sizeof *many);
    for (r = 0; r < 2; r++) {
        int n = r == 0 ? 1 : n_live, i;
        live0 = live;
        for (i = 0; i < n; i++) {
            many[i] = fmi2Instantiate("m", fmi2CoSimulation, guid, "", &cb, 0, 0);
            fmi2SetupExperiment(many[i], 1, rtol, 0.0, 0, 0.0);
            fmi2SetBoolean(many[i], &vr_water, 1, &water);
            for (j = 0; j < n_par; j++) fmi2SetReal(many[i], &par[j].vr, 1, &par[j].a);
            fmi2EnterInitializationMode(many[i]);
            fmi2ExitInitializationMode(many[i]);
            fmi2DoStep(many[i], 0.0, h, fmi2True);
        }
        live1 = live;
        printf(", \"%s\": %.1f", r == 0 ? "bytes_one_instance" : "bytes_per_instance_of_many",
               (double)(live1 - live0) / n);
        for (i = 0; i < n; i++) fmi2FreeInstance(many[i]);
        printf(", \"%s\": %lld", r == 0 ? "bytes_left_after_free_one" : "bytes_left_after_free_many", live - live0);
    }
    printf(", \"n_live\": %d}\n", n_live);
    free(many);
    return 0;
}
"""


def c_host(fmu: Path, repeat: int, n_live: int, overstep: bool = False,
           force: tuple[str, float] = ("tau_e[1]", FORCE),
           inputs: dict[str, tuple[float, float]] | None = None,
           params: dict[str, float] | None = None, rtol: float = RTOL) -> dict[str, Any]:
    """(a) and (d): the C host, compiled on first use into build/bench/. By default the Fig. 5
    scene (``force``: the input stepped from 0 at T_STEP); ``inputs`` steps more inputs from
    their first to their second value, ``params`` sets Real parameters before initialisation."""
    import fmpy
    md, unzip_dir = extracted(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    exe = paths.build_dir() / "bench" / "bench_fmu_host"
    exe.parent.mkdir(parents=True, exist_ok=True)
    src = exe.with_suffix(".c")
    if not exe.exists() or not src.exists() or src.read_text() != HOST_C:
        src.write_text(HOST_C)
        subprocess.run(["gcc", "-std=c99", "-O2", f"-I{Path(fmpy.__file__).parent / 'c-code'}",
                        str(src), "-o", str(exe), "-ldl"], check=True)
    so = Path(unzip_dir) / "binaries" / "linux64" / f"{md.coSimulation.modelIdentifier}.so"
    ins = ",".join(f"{vr[k]}:{a!r}:{b!r}" for k, (a, b) in (inputs or {}).items()) or "-"
    pars = ",".join(f"{vr[k]}:{x!r}" for k, x in (params or {}).items()) or "-"
    out = subprocess.run([str(exe), str(so), md.guid, str(vr[force[0]]), str(vr["l[1]"]),
                          str(vr["in_water"]), str(repeat), str(n_live), str(rtol), str(T_END),
                          str(H), str(T_STEP), str(force[1]), str(vr["overstep"]),
                          str(int(overstep)), ins, pars],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


def memory_table(host: dict[str, Any]) -> list[str]:
    """(d) as Markdown rows, from c_host's figures."""
    return ["| (d) memory | value |", "|---|---|",
            f"| heap of one instance | {host['bytes_one_instance'] / 1024:.1f} kB |",
            f"| heap per instance, {host['n_live']} live | "
            f"{host['bytes_per_instance_of_many'] / 1024:.1f} kB |",
            f"| left after freeing one / all | {host['bytes_left_after_free_one']} B / "
            f"{host['bytes_left_after_free_many']} B |",
            f"| allocations inside doStep after the first step | "
            f"{host['allocs_after_first_step']} |"]


def _started(fmu: Path, name: str, rtol: float, params: dict[str, Any]) -> FMU:
    """An initialised instance (setupExperiment with rtol as the tolerance, params)."""
    f = FMU(fmu, name)
    st = f.setup(params, 0.0, None, tolerance=rtol)
    if st.failed:
        f.close()
        raise RuntimeError(f"{fmu}: initialisation returned {st.fmi_name}: {f.log[-1:]}")
    return f


def fmpy_in_process(fmu: Path, repeat: int, rtol: float = RTOL, atol: float | None = None,
                    overstep: bool = False) -> tuple[float, np.ndarray, dict[str, int]]:
    """(a) from Python: perf_counter around each doStep through fmpy; also the l trajectory."""
    best, traj, stats = np.inf, np.empty(0), {}
    stat_names = ["n_steps", "n_rhs_evals", "n_jac_evals", "n_err_test_fails", "n_restarts"]
    for _ in range(repeat):
        fmu_ = _started(fmu, "b", rtol, {"in_water": True, "overstep": overstep,
                                         **({"atol": atol} if atol is not None else {})})
        f, vr = fmu_.slave, fmu_.vr      # the raw FMU2Slave: time the ctypes call only
        l_vr = [vr["l[1]"], vr["l[2]"], vr["l[3]"]]
        n = int(round(T_END / H))
        rows = [f.getReal(l_vr)]
        total = 0.0
        do_step = f.doStep
        for k in range(n):
            t = k * H
            f.setReal([vr["tau_e[1]"]], [FORCE if t >= T_STEP - 1e-12 else 0.0])
            t0 = time.perf_counter()
            do_step(t, H)
            total += time.perf_counter() - t0
            rows.append(f.getReal(l_vr))
        stats = dict(zip(stat_names, f.getInteger([vr[s] for s in stat_names])))
        fmu_.close()
        best = min(best, total)
        traj = np.array(rows)
    return best, traj, stats


def fmpy_end_to_end(fmu: Path, repeat: int) -> float:
    """(b): fmpy.simulate_fmu with an input table, outputs recorded every step."""
    from fmpy import simulate_fmu
    sig = np.array([(0.0, 0.0, 0.0, 0.0), (T_STEP, 0.0, 0.0, 0.0), (T_STEP, FORCE, 0.0, 0.0),
                    (T_END, FORCE, 0.0, 0.0)],
                   dtype=[("time", float), ("tau_e[1]", float), ("tau_e[2]", float),
                          ("tau_e[3]", float)])
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        simulate_fmu(str(fmu), stop_time=T_END, step_size=H, output_interval=H,
                     relative_tolerance=RTOL, start_values={"in_water": True}, input=sig,
                     output=["l[1]", "l[2]", "l[3]", "phi"])
        best = min(best, time.perf_counter() - t0)
    return best


def twin_matched(target_err: float, ref: np.ndarray, methods: tuple[str, ...] = ("Radau", "LSODA")
                 ) -> dict[str, dict[str, float]]:
    """(c): for each method, the largest rtol in 1e-3..1e-10 whose error is <= target_err."""
    from ..model import twin
    from ..model.params import ArmParams
    p = ArmParams(in_water=True)
    t = np.linspace(0.0, T_END, int(round(T_END / H)) + 1)
    out: dict[str, dict[str, float]] = {}
    for method in methods:
        for rtol in [10.0 ** -k for k in range(3, 11)]:
            t0 = time.perf_counter()
            _, Y, info = twin.simulate_piecewise(p, t, np.zeros(6), [T_STEP],
                                                 np.array([[0.0, 0.0, 0.0], [FORCE, 0.0, 0.0]]), method=method,
                                                 rtol=rtol, atol=rtol * 1e-4)
            wall = time.perf_counter() - t0
            err = float(np.abs(Y[:, :3] - ref).max())
            if err <= target_err:
                out[method] = {"rtol": rtol, "wall": wall, "err": err, "nfev": info["nfev"]}
                break
        else:
            out[method] = {"rtol": float("nan"), "wall": float("nan"), "err": err, "nfev": 0}
    return out


def changing_input(fmu: Path, solver: int, substeps: int, h: float = 1e-5, n: int = 20000
                   ) -> tuple[float, float, float, float]:
    """(e): a closed-loop-like load: the input changes at every 10 us step, so CVODE restarts
    at every doStep. Returns (us per doStep from Python, internal steps and RHS evaluations
    per doStep, l[1] at the end)."""
    fmu_ = _started(fmu, "e", RTOL, {"in_water": True, "solver": solver,
                                     "rk4_substeps": substeps})
    f, vr = fmu_.slave, fmu_.vr
    total = 0.0
    for k in range(n):
        f.setReal([vr["tau_e[1]"]], [20.0 + 5.0 * (k % 7) / 7])
        t0 = time.perf_counter()
        f.doStep(k * h, h)
        total += time.perf_counter() - t0
    steps, rhs = f.getInteger([vr["n_steps"], vr["n_rhs_evals"]])
    l1 = f.getReal([vr["l[1]"]])[0]
    fmu_.close()
    return total / n * 1e6, steps / n, rhs / n, l1


def main(argv: list[str] | None = None) -> int:
    ap = command_parser("bench fmu", __doc__.splitlines()[0], measures=True)
    ap.add_argument("--fmu", type=Path, default=None, help="default: build/ContinuumArm.fmu")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--live", type=int, default=1000, help="instances for the memory figure")
    ap.add_argument("--no-twin", action="store_true", help="skip the scipy comparison")
    args = ap.parse_args(argv)
    try:
        args.fmu = paths.require(args.fmu, "the FMU to benchmark") if args.fmu else paths.arm_fmu()
    except paths.MissingFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 1
    scene = (f"Fig. 5 water scene: {T_END:g} s, step of ({FORCE:g}, 0, 0) N at {T_STEP:g} s, "
             f"communication step {H * 1e3:g} ms, rtol {RTOL:g}; best of {args.repeat}")
    print(scene)
    md = [scene + ".", "", "| (a), (b) real-time factor | overstep | wall [ms] | real-time "
          "factor | per doStep [us] |", "|---|---|---|---|---|"]
    host = c_host(args.fmu, args.repeat, args.live)
    trajs = {}
    for over in (False, True):
        label = "overstep=1 (interpolate; the default)" if over else \
            "overstep=0 (stop at each point)"
        h = host if not over else c_host(args.fmu, args.repeat, 1, overstep=True)
        print(f"{label}:")
        print(f"(a) doStep timed in a C host:      {h['doStep_seconds'] * 1e3:8.2f} ms  "
              f"real-time factor {T_END / h['doStep_seconds']:7.0f}x  "
              f"({h['doStep_seconds'] / h['steps'] * 1e6:.2f} us per doStep)")
        md.append(f"| doStep timed in a C host | {int(over)} | {h['doStep_seconds'] * 1e3:.2f} "
                  f"| {T_END / h['doStep_seconds']:.0f}x | "
                  f"{h['doStep_seconds'] / h['steps'] * 1e6:.2f} |")
        py, traj, stats = fmpy_in_process(args.fmu, args.repeat, overstep=over)
        trajs[over] = traj
        print(f"(a) doStep timed in Python (fmpy):  {py * 1e3:8.2f} ms  "
              f"real-time factor {T_END / py:7.0f}x  (ctypes call included)")
        print(f"    solver statistics: {stats}")
        md.append(f"| doStep timed in Python (fmpy, ctypes call included) | {int(over)} | "
                  f"{py * 1e3:.2f} | {T_END / py:.0f}x | {py / (T_END / H) * 1e6:.2f} |")
    traj = trajs[False]
    e2e = fmpy_end_to_end(args.fmu, args.repeat)
    print(f"(b) fmpy.simulate_fmu end to end (default: overstep=1):   {e2e * 1e3:8.2f} ms  "
          f"real-time factor {T_END / e2e:7.0f}x")
    md.append(f"| fmpy.simulate_fmu end to end (the defaults) | 1 | {e2e * 1e3:.2f} | "
              f"{T_END / e2e:.0f}x | "
              f"{e2e / (T_END / H) * 1e6:.2f} |")
    print(f"(d) heap per instance: one {host['bytes_one_instance'] / 1024:.1f} kB, "
          f"{host['n_live']} live {host['bytes_per_instance_of_many'] / 1024:.1f} kB each; "
          f"left after free: {host['bytes_left_after_free_one']} B / "
          f"{host['bytes_left_after_free_many']} B")
    print(f"    allocations inside doStep after the first step: "
          f"{host['allocs_after_first_step']}")
    md += ["", *memory_table(host)]
    print("(e) input changed at every 10 us communication step (as in a closed loop):")
    md += ["", "| (e) input changed at every 10 us step | per doStep [us] (Python) | "
           "solver steps per doStep | RHS evaluations per doStep | l[1](0.2 s) - BDF's [m] |",
           "|---|---|---|---|---|"]
    l_bdf = None
    for solver, sub, name in ((0, 1, "CVODE BDF (restart per step)"), (2, 1, "RK4, 1 sub-step")):
        us, st, rhs, l1 = changing_input(args.fmu, solver, sub)
        l_bdf = l1 if l_bdf is None else l_bdf
        print(f"    {name:29s} {us:6.1f} us per doStep (Python), {st:.2f} steps, "
              f"{rhs:.2f} RHS evaluations per doStep, l[1](0.2 s) - BDF's = {l1 - l_bdf:.1e} m")
        md.append(f"| {name} | {us:.1f} | {st:.2f} | {rhs:.2f} | {l1 - l_bdf:.1e} |")
    if not args.no_twin:
        _, ref, _ = fmpy_in_process(args.fmu, 1, rtol=1e-12, atol=1e-14)
        err = float(np.abs(traj - ref).max())
        err_over = float(np.abs(trajs[True] - ref).max())
        acc = (f"(c) accuracy of the FMU at rtol {RTOL:g}: max |l - l_ref| = {err:.2e} m "
               f"with overstep=0 (overstep=1, the default: {err_over:.2e} m; reference: the "
               f"FMU at rtol 1e-12)")
        print(acc)
        md += ["", acc[4:] + "; the numpy twin at the largest rtol that is as accurate:", "",
               "| (c) numpy twin, solve_ivp | rtol | wall [ms] | real-time factor | error [m] "
               "| RHS evaluations |", "|---|---|---|---|---|---|"]
        for method, r in twin_matched(err, ref).items():
            print(f"    numpy twin, solve_ivp {method:5s} rtol {r['rtol']:.0e}: "
                  f"{r['wall'] * 1e3:8.1f} ms  real-time factor {T_END / r['wall']:6.1f}x  "
                  f"(error {r['err']:.2e} m, {r['nfev']} RHS evaluations)")
            md.append(f"| {method} | {r['rtol']:.0e} | {r['wall'] * 1e3:.1f} | "
                      f"{T_END / r['wall']:.1f}x | {r['err']:.2e} | {r['nfev']} |")
    path = write_results("bench_fmu", "Speed and memory of the ContinuumArm FMU", "\n".join(md),
                         command_line("bench fmu", argv), args.results)
    print(f"written: {path}")
    return 0
