#!/usr/bin/env python3
"""Generates fmu_src/arm/planar_slice.c: the per-slice integrand of the
equation of motion for an arm bent in the x-z plane (b = 0).

Why: the model is symmetric about the base z axis, so any configuration is
the planar one (a = phi, b = 0) rotated by theta (velocity_terms.c rotates in
and out). In the plane most entries of R, p and their derivatives vanish;
sympy finds which and writes the remaining arithmetic with common
subexpressions shared. The derivation is docs/model.md sections 2, 3 and 6 done
symbolically; tests check this file is what the script generates
(tests/test_core_generated.py) and that its results equal the core's other,
jet-based evaluation (arm_eval_terms) and the numpy twin.

    python scripts/gen_planar_slice.py [--check]
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Callable

import sympy as sp
from sympy.printing.c import C99CodePrinter

OUT = Path(__file__).resolve().parent.parent / "fmu_src" / "arm" / "planar_slice.c"

# Entries of the planar body Jacobian that vanish identically (in-plane motion of
# sigma and a stays in x-z, b moves out of plane along y); arm_planar_out leaves
# them unwritten, and fluid.c reads only the others.
ZERO_J = [(0, 2), (1, 0), (1, 1), (2, 2), (3, 0), (3, 1), (4, 0), (4, 2), (5, 0), (5, 1)]

# The six shape functions of y (arm_internal.h, ARM_SF_*), value and two derivatives.
SF = ["f1_rot", "f2_rot", "f1_pos_l0", "f1_pos_ext", "f2_pos_l0", "f2_pos_ext"]


class _Printer(C99CodePrinter):
    """Integer powers as products: exact, and no libm call in the hot loop."""

    def _print_Pow(self, expr):  # noqa: N802 (sympy's naming)
        base, exp = expr.args
        if exp.is_Integer and 1 < int(exp) <= 4:
            b = self.parenthesize(base, 100)
            return "*".join([b] * int(exp))
        return super()._print_Pow(expr)


def ccode(expr: sp.Expr) -> str:
    return _Printer().doprint(expr)


def vee(X: sp.Matrix) -> sp.Matrix:
    return sp.Matrix([X[2, 1] - X[1, 2], X[0, 2] - X[2, 0], X[1, 0] - X[0, 1]]) / 2


class Slice:
    """The slice at xi symbolically, in u = (sigma, a, b) with udot = (ud0, ud1, ud2): its pose
    R, p; the body Jacobian J; D, whose column k is Jdot_k - d(J udot)/du_k; and A = Jdot udot
    (the acceleration for uddot = 0). ``planar(expr)`` puts an expression in the plane b = 0
    with the shape functions and their derivatives as symbols (f1_rot_0, f1_rot_1, ...)."""

    def __init__(self) -> None:
        xi, L0, sigma, a, b = sp.symbols("xi L0 sigma a b", real=True)
        ud = sp.symbols("ud0 ud1 ud2", real=True)
        u = (sigma, a, b)
        y = xi**2 * (a**2 + b**2)
        funcs = {name: sp.Function(name) for name in SF}
        F = {name: f(y) for name, f in funcs.items()}

        F1 = xi * F["f1_rot"]
        F2 = xi**2 * F["f2_rot"]
        R = sp.Matrix([
            [1 - F2 * a * a, -F2 * a * b, F1 * a],
            [-F2 * a * b, 1 - F2 * b * b, F1 * b],
            [-F1 * a, -F1 * b, 1 - F2 * (a * a + b * b)],
        ])
        g1 = L0 * F["f1_pos_l0"] + sigma * F["f1_pos_ext"]
        g2 = xi**2 * (L0 * F["f2_pos_l0"] + sigma * F["f2_pos_ext"])
        p = sp.Matrix([a * g2, b * g2, xi * g1])

        def d(expr, k):
            return sp.diff(expr, u[k])

        def ddir(expr):  # derivative along udot
            return sum(ud[k] * d(expr, k) for k in range(3))

        dR = [R.applyfunc(lambda e, k=k: d(e, k)) for k in range(3)]
        dp = [p.applyfunc(lambda e, k=k: d(e, k)) for k in range(3)]
        Rd = R.applyfunc(ddir)
        Rdd = Rd.applyfunc(ddir)
        pd = p.applyfunc(ddir)
        pdd = pd.applyfunc(ddir)

        J = sp.zeros(6, 3)
        D = sp.zeros(6, 3)
        for k in range(3):
            J[0:3, k] = R.T * dp[k]
            J[3:6, k] = vee(R.T * dR[k])
            D[0:3, k] = Rd.T * dp[k] - dR[k].T * pd
            D[3:6, k] = 2 * vee(Rd.T * dR[k])
        A = sp.zeros(6, 1)
        A[0:3, 0] = Rd.T * pd + R.T * pdd
        A[3:6, 0] = vee(R.T * Rdd)

        self.ud, self.R, self.p, self.dp, self.J, self.D, self.A = ud, R, p, dp, J, D, A
        self.dR, self.Rdd, self.pdd = dR, Rdd, pdd
        self._b, self._y, self._funcs = b, y, funcs
        # the plane: b = 0, shape functions and their derivatives as symbols
        self._fsym = {name: sp.symbols(f"{name}_0 {name}_1 {name}_2", real=True) for name in SF}

    def planar(self, expr):
        expr = sp.sympify(expr)
        # derivatives of f(y(u)) appear as Subs(Derivative(f(_x), _x), _x, y)
        repl = {}
        for sub in expr.atoms(sp.Subs):
            der = sub.args[0]
            fname = der.expr.func.__name__
            order = sum(c for _, c in der.variable_count)
            repl[sub] = self._fsym[fname][order]
        expr = expr.xreplace(repl)
        expr = expr.xreplace({f(self._y): self._fsym[name][0] for name, f in self._funcs.items()})
        return expr.subs(self._b, 0)


def exact_mode(outputs: dict[str, sp.Expr]) -> dict[str, sp.Expr]:
    """Exact mode: one f1 and one f2 serve the rotation and both parts of p."""
    fs = {sp.Symbol(f"{src}_{o}", real=True): sp.Symbol(f"{dst}_{o}", real=True)
          for o in range(3)
          for src, dst in (("f1_pos_l0", "f1_rot"), ("f1_pos_ext", "f1_rot"),
                           ("f2_pos_l0", "f2_rot"), ("f2_pos_ext", "f2_rot"))}
    return {k: v.xreplace(fs) for k, v in outputs.items()}


def derive() -> tuple[list[sp.Symbol], dict[str, sp.Expr]]:
    sl = Slice()
    ud, J, D, A, p, dp, planar = sl.ud, sl.J, sl.D, sl.A, sl.p, sl.dp, sl.planar

    outputs: dict[str, sp.Expr] = {}
    Lsym = sp.symbols("L0_ L1_ L2_ L3_ L4_ L5_", real=True)
    dLsym = sp.symbols("dL0_ dL1_ dL2_ dL3_ dL4_ dL5_", real=True)
    for i in range(6):
        for k in range(3):
            outputs[f"J[{i}][{k}]"] = planar(J[i, k])
    # the entries of J that vanish in the plane are zeros, not symbols, so that
    # the terms built from J below lose them too
    Jp = sp.Matrix(6, 3, lambda i, k: 0 if outputs[f"J[{i}][{k}]"] == 0
                   else sp.Symbol(f"J{i}{k}", real=True))
    Dp = sp.Matrix(6, 3, lambda i, k: planar(D[i, k]))
    Ap = [planar(A[i, 0]) for i in range(6)]
    V = [sum(Jp[r, k] * ud[k] for k in range(3)) for r in range(6)]
    upper = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]
    for n, (i, k) in enumerate(upper):
        outputs[f"M[{n}]"] = sum(Lsym[r] * Jp[r, i] * Jp[r, k] for r in range(6))
    for i in range(3):
        c = sum(Jp[r, i] * (ud[0] * dLsym[r] * V[r] + Lsym[r] * Ap[r]) + Dp[r, i] * Lsym[r] * V[r]
                for r in range(6))
        if i == 0:
            c -= sp.Rational(1, 2) * sum(V[r] * dLsym[r] * V[r] for r in range(6))
        outputs[f"Cu[{i}]"] = c
    for e in range(3):
        outputs[f"pos[{e}]"] = planar(p[e])
        for k in range(3):
            outputs[f"dpos[{3 * k + e}]"] = planar(dp[k][e])
    return list(Jp), outputs


HEADER = """/*
 * planar_slice.c -- GENERATED by scripts/gen_planar_slice.py; do not edit.
 *
 * The slices' contributions to the equation of motion for the arm bent in
 * the x-z plane (b = 0, a = phi >= 0), in u = (sigma, a, b) coordinates:
 * body Jacobian, mass matrix (upper triangle), C_u udot, and the position
 * with its u-gradient, one node per loop iteration (straight-line code that
 * the compiler vectorises). velocity_terms.c turns every configuration into
 * this plane and the results back out.
 */
#include "arm_internal.h"
"""


def kernel(name: str, exact: bool) -> str:
    Jsyms, outputs = derive()
    if exact:
        outputs = exact_mode(outputs)
    used = sorted({str(sym) for e in outputs.values() for sym in e.free_symbols})
    lines = [f"\nARM_VECTOR_CLONES\nvoid {name}(const arm_planar_in *restrict in, arm_planar_out *restrict out)\n{{\n"]
    lines.append("    const double L0 = in->L0, sigma = in->sigma, a = in->a;\n")
    lines.append("    const double ud0 = in->udot[0], ud1 = in->udot[1], ud2 = in->udot[2];\n")
    for r in range(6):
        for prefix in ("L", "dL"):
            if f"{prefix}{r}_" in used:
                lines.append(f"    const double {prefix}{r}_ = in->{prefix}[{r}];\n")
    lines.append("    for (int j = 0; j < in->n; j++) {\n")
    lines.append("        const double xi = in->xi[j];\n")
    for k, fname in enumerate(SF):
        for order in range(3):
            if f"{fname}_{order}" in used:
                lines.append(f"        const double {fname}_{order} = in->f[{k}][{order}][j];\n")
    # structural zeros are not stored: their readers know the pattern (ZERO_J)
    zeros = {n for n, e in outputs.items() if n.startswith("J[") and e == 0}
    if zeros != {f"J[{i}][{k}]" for i, k in ZERO_J}:
        raise SystemExit(f"the planar Jacobian's zeros changed: {sorted(zeros)}; update ZERO_J "
                         "and the C code that relies on it (fluid.c)")
    j_names = [n for n in outputs if n.startswith("J[") and n not in zeros]
    rest_names = [n for n in outputs if not n.startswith("J[")]
    for names, prefix in ((j_names, "t"), (rest_names, "s")):
        exprs = [outputs[n] for n in names]
        subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols(prefix), optimizations="basic")
        for sym, expr in subs:
            lines.append(f"        const double {sym} = {ccode(expr)};\n")
        for out_name, expr in zip(names, reduced):
            if expr != 0:  # structural zeros: see arm_planar_nonzero
                lines.append(f"        out->{out_name}[j] = {ccode(expr)};\n")
        if prefix == "t":
            for i in range(6):
                for k in range(3):
                    if outputs[f"J[{i}][{k}]"] != 0:
                        lines.append(f"        const double J{i}{k} = out->J[{i}][{k}][j];\n")
    lines.append("    }\n}\n")
    return "".join(lines)


def tip_kernel(name: str) -> str:
    """The axial row of the body Jacobian at one slice (the top plate needs only
    v_z), for all six shape functions (exact mode passes f1 and f2 thrice)."""
    _, outputs = derive()
    exprs = [outputs[f"J[2][{k}]"] for k in range(3)]
    used = sorted({str(sym) for e in exprs for sym in e.free_symbols})
    lines = [f"\nvoid {name}(const arm_planar_in *in, double xi, double f[ARM_SF_COUNT][3],\n"
             f"{' ' * (len(name) + 6)}double J_axial[3])\n{{\n"]
    for var in ("L0", "sigma", "a"):
        if var in used:
            lines.append(f"    const double {var} = in->{var};\n")
    for k, fname in enumerate(SF):
        for order in range(3):
            if f"{fname}_{order}" in used:
                lines.append(f"    const double {fname}_{order} = f[{k}][{order}];\n")
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("t"), optimizations="basic")
    for sym, expr in subs:
        lines.append(f"    const double {sym} = {ccode(expr)};\n")
    for k, expr in enumerate(reduced):
        lines.append(f"    J_axial[{k}] = {ccode(expr)};\n")
    lines.append("}\n")
    return "".join(lines)


def nonzero_table() -> str:
    """Which rows of arm_planar_out the kernels write: the others are zero in the plane."""
    _, outputs = derive()
    flags = {name: [] for name in ("M", "pos", "dpos")}
    sizes = {"M": 6, "pos": 3, "dpos": 9}
    for name, size in sizes.items():
        flags[name] = [int(outputs[f"{name}[{i}]"] != 0) for i in range(size)]
    body = ", ".join(f".{name} = {{{', '.join(map(str, f))}}}" for name, f in flags.items())
    return f"\nconst arm_planar_rows arm_planar_nonzero = {{{body}}};\n"


def generate() -> str:
    return (HEADER + nonzero_table() + kernel("arm_planar_slices_exact", True)
            + kernel("arm_planar_slices_msf", False) + tip_kernel("arm_planar_axial_jacobian"))


def cli(doc: str, generate: Callable[[], str], out: Path) -> int:
    """The command line of a generator: write ``out``, or with --check exit 1 if it differs."""
    parser = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--check", action="store_true", help="exit 1 if the file is not up to date")
    args = parser.parse_args()
    text = generate()
    if args.check:
        if not out.exists() or out.read_text() != text:
            print(f"{out} is not what {Path(sys.argv[0]).name} generates: regenerate it", file=sys.stderr)
            return 1
        return 0
    out.write_text(text)
    print(f"wrote {out}")
    return 0


def main() -> int:
    return cli(__doc__, generate, OUT)


if __name__ == "__main__":
    sys.exit(main())
