#!/usr/bin/env python3
"""Measures whether precomputed polynomial integrals beat quadrature for msf kinematics, and
writes docs/results/msf_precompute.md (docs/core.md explains the outcome).

The paper argues that in msf mode the integrals over xi are time-independent: every entry of
the modal pose is a polynomial in (xi, u), so M_u, C_u udot, int p dxi and its gradient are
polynomials in u with constant coefficients. This script derives them exactly (sympy:
integrated over xi in the bending plane, for one msf order and L0, coefficients as doubles,
Horner form in a and common subexpressions shared), and a kernel of only the planar Jacobian
at the quadrature nodes, which the fluid forces still need. It compiles them with
bench/msf_precompute.c and the core (gcc, the core's flags), runs the comparison and writes
the table.

    python scripts/msf_precompute.py [--orders 2 4 8 12] [--L0 0.15] [--evals 20000] [--results DIR]
"""
from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from pathlib import Path

import sympy as sp

import gen_planar_slice as gps

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from contarm.analysis.results import write_results  # noqa: E402

# degree in u of the monomial each shape function multiplies, and its family (f1 or f2):
# the msf truncation of shape_functions.c
DEGREE = {"f1_rot": 1, "f2_rot": 2, "f1_pos_l0": 0, "f1_pos_ext": 1, "f2_pos_l0": 1,
          "f2_pos_ext": 2}
FAMILY = {"f1_rot": 0, "f2_rot": 1, "f1_pos_l0": 0, "f1_pos_ext": 0, "f2_pos_l0": 1,
          "f2_pos_ext": 1}


def msf_series(order: int, y: sp.Expr) -> dict[sp.Symbol, sp.Expr]:
    """The truncated shape functions and two derivatives, as polynomials in y."""
    Y = sp.Symbol("Y")
    subs: dict[sp.Symbol, sp.Expr] = {}
    for name in gps.SF:
        n = max((order - DEGREE[name]) // 2 + 1, 0)
        poly = sum(sp.Integer(-1) ** k / sp.factorial(2 * k + 1 + FAMILY[name]) * Y ** k
                   for k in range(n))
        for o in range(3):
            subs[sp.Symbol(f"{name}_{o}", real=True)] = sp.diff(poly, Y, o).subs(Y, y)
    return subs


def integrals_c(order: int, L0: float) -> str:
    """msf_poly_integrals: the planar integrals as polynomials in (sigma, a)."""
    xi, L0s, a = sp.symbols("xi L0 a", real=True)
    subs = msf_series(order, xi ** 2 * a ** 2)
    subs[L0s] = sp.nsimplify(L0)
    _, outputs = gps.derive()
    J = {sp.Symbol(f"J{i}{k}", real=True): sp.expand(outputs[f"J[{i}][{k}]"].xreplace(subs))
         for i in range(6) for k in range(3) if outputs[f"J[{i}][{k}]"] != 0}
    names, exprs = [], []
    for name in ("M[0]", "M[1]", "M[3]", "M[5]", "Cu[0]", "Cu[1]", "Cu[2]", "pos[0]", "dpos[0]",
                 "dpos[3]", "dpos[7]", "pos[2]", "dpos[2]", "dpos[5]"):
        e = sp.expand(outputs[name].xreplace(J).xreplace(subs))
        e = sp.expand(sp.integrate(e, (xi, 0, 1)))
        e = sp.Add(*[sp.Float(c, 17) * m for c, m in (t.as_coeff_Mul() for t in sp.Add.make_args(e))])
        names.append(name)
        exprs.append(sp.horner(e, wrt=a) if e.has(a) else e)
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), optimizations="basic")
    lines = ["#include \"arm_internal.h\"\n\n",
             "void msf_poly_integrals(double sigma, double a, const double ud[3], const double L[6],\n"
             "                        const double dL[6], double o[14])\n{\n",
             "    const double ud0 = ud[0], ud1 = ud[1], ud2 = ud[2];\n"]
    lines += [f"    const double L{r}_ = L[{r}], dL{r}_ = dL[{r}];\n" for r in range(6)]
    lines += [f"    const double {s} = {gps.ccode(e)};\n" for s, e in temps]
    lines += [f"    o[{k}] = {gps.ccode(e)}; /* {n} */\n" for k, (n, e) in enumerate(zip(names, reduced))]
    lines.append("    (void)L0_; (void)dL0_; (void)L1_; (void)dL1_; (void)L2_; (void)dL2_;\n"
                 "    (void)L3_; (void)dL3_; (void)L4_; (void)dL4_; (void)L5_; (void)dL5_;\n"
                 "    (void)ud0; (void)ud1; (void)ud2; (void)sigma;\n}\n")
    return "".join(lines)


def jacobians_c() -> str:
    """msf_poly_jacobians: the planar body Jacobian at the nodes, msf shape functions."""
    _, outputs = gps.derive()
    names = [n for n in outputs if n.startswith("J[") and outputs[n] != 0]
    exprs = [outputs[n] for n in names]
    used = sorted({str(s) for e in exprs for s in e.free_symbols})
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), optimizations="basic")
    lines = ["#include \"arm_internal.h\"\n\nARM_VECTOR_CLONES\n",
             "void msf_poly_jacobians(const arm_planar_in *restrict in, arm_planar_out *restrict out)\n{\n",
             "    const double L0 = in->L0, sigma = in->sigma, a = in->a;\n",
             "    for (int j = 0; j < in->n; j++) {\n        const double xi = in->xi[j];\n"]
    for k, name in enumerate(gps.SF):
        for o in range(3):
            if f"{name}_{o}" in used:
                lines.append(f"        const double {name}_{o} = in->f[{k}][{o}][j];\n")
    lines += [f"        const double {s} = {gps.ccode(e)};\n" for s, e in temps]
    lines += [f"        out->{n}[j] = {gps.ccode(e)};\n" for n, e in zip(names, reduced)]
    lines.append("    }\n    (void)L0; (void)sigma; (void)a;\n}\n")
    return "".join(lines)


def measure(order: int, L0: float, evals: int) -> str:
    """Writes, compiles and runs the comparison for one order: its output lines."""
    core = ROOT / "fmu_src" / "arm"
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        (work / "integrals.c").write_text(integrals_c(order, L0))
        (work / "jacobians.c").write_text(jacobians_c())
        exe = work / "msf_precompute"
        sources = [str(ROOT / "bench" / "msf_precompute.c"), str(work / "integrals.c"),
                   str(work / "jacobians.c"), *map(str, sorted(core.glob("*.c"))),
                   str(ROOT / "fmu_src" / "rows" / "param_rows.c")]
        subprocess.run(["gcc", "-std=c99", "-O3", "-fno-math-errno", "-flto", f"-I{core}",
                        f"-I{ROOT / 'fmu_src' / 'rows'}", *sources, "-lm", "-o", str(exe)],
                       check=True)
        return subprocess.run([str(exe), str(evals), str(order), repr(L0)], check=True,
                              capture_output=True, text=True).stdout


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--orders", type=int, nargs="+", default=[2, 4, 8, 12],
                    help="msf orders to compare (the paper's is 8)")
    ap.add_argument("--L0", type=float, default=0.15, help="L0 [m] built into the polynomials")
    ap.add_argument("--evals", type=int, default=20000, help="evaluations per timed run")
    ap.add_argument("--results", default=None, help="directory of the measured tables")
    args = ap.parse_args()
    rows = ["| msf order | configuration | quadrature, n_quad = 12 [ns] | precomputed polynomials [ns] "
            "| ratio | largest relative difference |", "|---|---|---|---|---|---|"]
    for order in args.orders:
        for line in measure(order, args.L0, args.evals).splitlines():
            name, quad, poly, diff = line.split()
            rows.append(f"| {order} | {name} | {float(quad):.0f} | {float(poly):.0f} | "
                        f"{float(poly) / float(quad):.2f} | {float(diff):.1e} |")
            print(rows[-1], flush=True)
    body = ("The integrals of one qddot in msf kinematics (M_u, C_u udot, gravity; in water also "
            "the fluid forces, which still need the Jacobian at the nodes): quadrature "
            "(`arm_velocity_integrals_eval`, the core) against polynomials in u whose "
            "coefficients were integrated over xi in advance (scripts/msf_precompute.py, "
            f"bench/msf_precompute.c; L0 = {args.L0} m), best of 15 runs of "
            f"{args.evals} evaluations over 64 states.\n\n" + "\n".join(rows))
    command = "python scripts/msf_precompute.py" + "".join(f" {a}" for a in sys.argv[1:])
    path = write_results("msf_precompute", "msf: quadrature or precomputed polynomials", body,
                         command, args.results)
    print(f"written: {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
