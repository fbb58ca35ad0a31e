"""Hypothesis strategies of the FMI fuzzer: call sequences ("ops", the vocabulary of
tests/fuzz_worker.py) over every fmi2 function of an FMU. No tests here.

A sequence is a prefix that usually gets the instance initialised (so that the random
part reaches stepping and the FMU-state functions), then random ops. Values mix
plausible ones (around the start values) with extremes: NaN, +-Inf, +-1e300, 1e308,
subnormals, -0.0.
"""
from __future__ import annotations

import math
from typing import Any

from hypothesis import strategies as st

from fuzz_runner import FMU, Var
from fuzz_worker import ME_FUNCTIONS

NAN, INF = math.nan, math.inf
EXTREME_REALS = (0.0, -0.0, 1.0, -1.0, 1e-3, 0.5, 1e300, -1e300, 1e308, -1e308, 5e-324,
                 -5e-324, 1e-310, 2.2250738585072014e-308, 1.7976931348623157e308, NAN, INF,
                 -INF)
EXTREME_INTS = (0, 1, 2, 3, -1, 2**31 - 1, -2**31)
NULLARGS = ("getr", "geti", "getb", "gets", "setr", "seti", "setb", "sets", "vr", "getstate",
            "setstate", "statesize", "serialize", "deserialize", "realstatus", "debug", "inder")
GOOD_STEPS = (1e-5, 1e-4, 1e-3, 1e-3, 1e-2, 0.1)
BAD_STEPS = (0.0, -1e-3, NAN, INF, -INF, 5e-324, 1e300, 1e3)


FINITE_EXTREMES = (5e-324, 1e-310, 1e300, -1e300, 1e308, -1e308)


def plausible_reals(v: Var | None = None) -> st.SearchStrategy[float]:
    """Finite values: around the start value (a multiple of it), else small or moderate
    numbers; now and then a subnormal or a huge one."""
    core: st.SearchStrategy[float]
    if v is not None and isinstance(v.start, float) and v.start != 0.0:
        s = v.start
        near = st.sampled_from((1.0, 0.5, 2.0, 1.1, 0.9)).map(lambda k: s * k)
        far = st.sampled_from((0.0, -1.0, 10.0)).map(lambda k: s * k)
        core = st.one_of(near, near, near, far)
    else:
        core = st.floats(-0.05, 0.05) | st.floats(-100.0, 100.0)
    return st.one_of(core, core, core, core, core, st.sampled_from(FINITE_EXTREMES))


def real_values(v: Var | None = None) -> st.SearchStrategy[float]:
    return st.one_of(plausible_reals(v), plausible_reals(v), st.sampled_from(EXTREME_REALS),
                     st.floats())


def int_values() -> st.SearchStrategy[int]:
    return st.sampled_from(EXTREME_INTS) | st.integers(-3, 20)


def plausible_values(typ: str, v: Var) -> st.SearchStrategy[Any]:
    """Real: plausible_reals; Integer and Boolean: mostly the start value, else 0, 1, 2."""
    if typ == "r":
        return plausible_reals(v)
    start = v.start if isinstance(v.start, (bool, int)) else 0
    return st.one_of(st.just(int(start)), st.just(int(start)), st.sampled_from((0, 1, 2)))


def values_for(typ: str, v: Var | None) -> st.SearchStrategy[Any]:
    if typ == "r":
        return real_values(v)
    if typ == "s":
        return st.sampled_from(("", "x", "logAll"))
    if typ == "b":
        return st.sampled_from((0, 1, 1, 2, -1))
    return int_values()


class Ops:
    """The strategies for one FMU."""

    def __init__(self, fmu: FMU) -> None:
        self.fmu = fmu
        top = max(v.vr for v in fmu.variables)
        self.bad_vrs = (top + 1, 2**32 - 1, 2**31, 0 if min(v.vr for v in fmu.variables) else top + 7)

    def vars_of(self, typ: str, settable: bool = False) -> list[Var]:
        vs = [v for v in self.fmu.variables if v.type == typ]
        return [v for v in vs if v.causality in ("parameter", "input")] if settable else vs

    def vr_and_value(self, typ: str, settable: bool,
                     plausible: bool = False) -> st.SearchStrategy[tuple[int, Any]]:
        """(vr, value): with plausible, a known variable and a plausible value; else any
        variable or a bad value reference, any value."""
        good = self.vars_of(typ, settable)
        value = (lambda v: plausible_values(typ, v)) if plausible else (
            lambda v: values_for(typ, v))
        choices: list[st.SearchStrategy[tuple[int, Any]]] = [
            st.tuples(st.just(v.vr), value(v)) for v in good]
        if plausible and choices:
            return st.one_of(*choices)
        bad = st.tuples(st.sampled_from(self.bad_vrs + tuple(
            v.vr for v in self.fmu.variables if v.type != typ)), values_for(typ, None))
        return st.one_of(*choices, bad) if choices else bad

    def get(self, plausible: bool = False) -> st.SearchStrategy[list[Any]]:
        def one(typ: str) -> st.SearchStrategy[list[Any]]:
            pairs = st.lists(self.vr_and_value(typ, False, plausible), min_size=0, max_size=6)
            return pairs.map(lambda ps: ["get", typ, [vr for vr, _ in ps]])
        if plausible:
            return st.one_of(*(one(t) for t in ("r", "r", "r", "i", "b") if self.vars_of(t)))
        return st.one_of(*self.weighted(one, settable=False))

    def weighted(self, one: Any, settable: bool) -> list[st.SearchStrategy[list[Any]]]:
        """one(t) for each type: three times for a type with (settable) variables, Real
        three times more, once for a type without (all its value references are bad)."""
        return [one(t) for t in "ribs"
                for _ in range((3 if self.vars_of(t, settable) else 1) * (3 if t == "r" else 1))]

    def set(self, plausible: bool = False,
            inputs: bool = False) -> st.SearchStrategy[list[Any]]:
        """Set*: with inputs, of the inputs only (plausible values)."""
        def one(t: str) -> st.SearchStrategy[list[Any]]:
            pairs = st.lists(self.vr_and_value(t, True, plausible), min_size=1, max_size=4)
            return pairs.map(lambda ps: ["set", t, [vr for vr, _ in ps], [x for _, x in ps]])
        if inputs:
            vs = [v for v in self.vars_of("r") if v.causality == "input"]
            pairs = st.lists(st.tuples(st.sampled_from([v.vr for v in vs]), plausible_reals()),
                             min_size=1, max_size=3)
            return pairs.map(lambda ps: ["set", "r", [vr for vr, _ in ps], [x for _, x in ps]])
        if plausible:
            return st.one_of(*(one(t) for t in ("r", "r", "r", "i", "b") if self.vars_of(t, True)))
        return st.one_of(*self.weighted(one, settable=True))

    def setup(self, valid: bool) -> st.SearchStrategy[list[Any]]:
        if valid:
            return st.tuples(st.booleans(), st.sampled_from((1e-6, 1e-4)),
                             st.sampled_from((0.0, 0.0, 1.0, -2.5, 1e4)), st.just(False),
                             st.just(0.0)).map(lambda a: ["setup", *a])
        return st.tuples(st.booleans(), real_values(), real_values(), st.booleans(),
                         real_values()).map(lambda a: ["setup", *a])

    def step(self) -> st.SearchStrategy[list[Any]]:
        cur = st.tuples(st.just("cur"),
                        st.sampled_from((0.0,) * 8 + (1e-13, -1e-13, 1e-3, -1.0, 1e10)),
                        st.sampled_from(GOOD_STEPS * 3 + BAD_STEPS), st.booleans())
        absolute = st.tuples(st.just("abs"), real_values(), st.sampled_from(GOOD_STEPS),
                             st.booleans())
        return st.one_of(cur, cur, cur, absolute).map(lambda a: ["step", *a])

    def edit(self) -> st.SearchStrategy[list[Any]]:
        pos = st.integers(0, 4096)
        return st.one_of(
            st.tuples(st.just("byte"), pos, st.integers(0, 255)),
            st.tuples(st.just("i32"), pos, st.sampled_from(
                (0, 1, 2, 4, 8, 16, 32, 64, 128, -1, -2**31, 2**31 - 1)) | st.integers(-2**31, 2**31 - 1)),
            st.tuples(st.just("f64"), pos, real_values()),
        ).map(list)

    def state_ops(self) -> st.SearchStrategy[list[Any]]:
        slot, blob = st.integers(0, 2), st.integers(0, 1)
        return st.one_of(
            st.tuples(st.just("getstate"), slot, st.booleans()),
            st.tuples(st.just("setstate"), slot),
            st.tuples(st.just("setstate"), slot),
            st.tuples(st.just("freestate"), slot),
            st.tuples(st.just("serialize"), slot, blob, st.sampled_from((0,) * 6 + (-1, 1, 64))),
            st.tuples(st.just("deserialize"), blob, slot,
                      st.one_of(st.just([]), st.lists(self.edit(), min_size=1, max_size=3)),
                      st.sampled_from((0,) * 6 + (-1, 1, -8, 8)), st.booleans()),
        ).map(list)

    def rare(self) -> st.SearchStrategy[list[Any]]:
        reals_in = [v.vr for v in self.fmu.variables if v.type == "r" and v.causality == "input"]
        real_vrs = st.sampled_from([v.vr for v in self.vars_of("r")] + list(self.bad_vrs))
        cats = st.sampled_from(list(self.fmu.categories) + ["logAll", "bogus", ""])
        return st.one_of(
            st.tuples(st.just("instantiate"),
                      st.sampled_from(("cs", "me", "guid", "noname", "nologger", "nullfns")),
                      st.booleans()),
            st.tuples(st.just("debug"), st.booleans(), st.none() | st.lists(cats, max_size=3)),
            st.tuples(st.just("status"),
                      st.sampled_from(("status", "real", "integer", "boolean", "string")),
                      st.sampled_from((0, 1, 2, 3, 2, 3, -1, 7))),
            st.tuples(st.just("nullarg"), st.sampled_from(NULLARGS)),
            st.lists(st.tuples(st.sampled_from(reals_in + list(self.bad_vrs)),
                               st.sampled_from((1, 1, 2, 0, -1)), real_values()),
                     max_size=3).map(lambda ts: ("inder", [t[0] for t in ts], [t[1] for t in ts],
                                                 [t[2] for t in ts])),
            st.tuples(st.just("outder"), st.lists(real_vrs, max_size=2), st.just([1, 1])),
            st.tuples(st.just("dirder"), st.lists(real_vrs, max_size=2),
                      st.lists(real_vrs, max_size=2)),
            st.tuples(st.just("me"), st.sampled_from(ME_FUNCTIONS)),
            st.sampled_from((("cancel",), ("platform",))),
            self.setup(False),
        ).map(list).map(self._fix_outder)

    @staticmethod
    def _fix_outder(op: list[Any]) -> list[Any]:
        if op[0] == "outder":
            op[2] = [1] * len(op[1])
        return op

    def lifecycle(self) -> st.SearchStrategy[list[Any]]:
        return st.sampled_from((["enter"], ["exit"], ["terminate"], ["reset"], ["free"],
                                ["instantiate", "cs", False]))

    def good_chunk(self) -> st.SearchStrategy[list[list[Any]]]:
        """Ops a careful host makes while simulating: steps, reads, inputs, saving and
        restoring states, re-initialising after a failure."""
        step = st.tuples(st.just("step"), st.just("cur"), st.just(0.0),
                         st.sampled_from(GOOD_STEPS), st.booleans()).map(list)
        slot, blob = st.sampled_from((0, 0, 0, 1, 2)), st.integers(0, 1)
        roundtrip = st.tuples(slot, blob, slot, st.booleans()).map(lambda a: [
            ["getstate", a[0], False], ["serialize", a[0], a[1], 0],
            ["deserialize", a[1], a[2], [], 0, a[3]], ["setstate", a[2]]])
        outputs = [v.vr for v in self.vars_of("r") if v.causality == "output"]
        advance = st.lists(step, min_size=1, max_size=5).map(
            lambda steps: [*steps, ["get", "r", outputs]])
        return st.one_of(
            advance, advance, advance, self.get(True).map(lambda o: [o]),
            self.set(inputs=True).map(lambda o: [o]),
            st.tuples(st.just("getstate"), slot, st.booleans()).map(lambda o: [list(o)]),
            st.tuples(st.just("setstate"), slot).map(lambda o: [list(o)]),
            roundtrip, self.corrupted(), self.reinit(),
            st.just([["status", "real", 2]]))

    def corrupted(self) -> st.SearchStrategy[list[list[Any]]]:
        """A state saved, serialised, corrupted, deserialised and restored; then used."""
        after = st.lists(st.one_of(self.get(True), self.step(), st.just(["reset"]),
                                   st.sampled_from((["setup", False, 0.0, 0.0, False, 0.0],
                                                    ["enter"], ["exit"], ["terminate"]))),
                         max_size=4)
        edits = st.lists(self.edit(), min_size=1, max_size=3)
        return st.tuples(edits, st.sampled_from((0,) * 6 + (-1, 1, -8, 8)), after).map(
            lambda a: [["getstate", 0, False], ["serialize", 0, 0, 0],
                       ["deserialize", 0, 1, a[0], a[1], False], ["setstate", 1], *a[2]])

    def reinit(self) -> st.SearchStrategy[list[list[Any]]]:
        params = st.lists(self.set(plausible=True), max_size=3)
        return st.tuples(params, self.setup(True)).map(
            lambda a: [["reset"], *a[0], a[1], ["enter"], ["exit"]])

    def bad_op(self) -> st.SearchStrategy[list[Any]]:
        return st.one_of(self.step(), self.get(), self.set(), self.state_ops(),
                         self.lifecycle(), self.rare())

    def chunk(self) -> st.SearchStrategy[list[list[Any]]]:
        """Mostly good chunks; a bad op is followed half the time by a re-initialisation
        (a host that recovers), so that sequences go on past their first error."""
        good = self.good_chunk()
        bad = st.one_of(self.bad_op().map(lambda o: [o]),
                        st.tuples(self.bad_op(), self.reinit()).map(lambda a: [a[0], *a[1]]))
        return st.one_of(good, good, good, bad)

    def prefix(self) -> st.SearchStrategy[list[list[Any]]]:
        inst = st.tuples(st.just("instantiate"), st.just("cs"), st.booleans()).map(list)
        params = st.lists(self.set(plausible=True), max_size=2)
        any_params = st.lists(self.set(), max_size=2)
        happy = st.tuples(inst, params, self.setup(True), params).map(
            lambda a: [a[0], *a[1], a[2], ["enter"], *a[3], ["exit"]])
        rough = st.tuples(inst, any_params, self.setup(False), any_params).map(
            lambda a: [a[0], *a[1], a[2], ["enter"], *a[3], ["exit"]])
        return st.one_of(happy, happy, happy, happy, rough, inst.map(lambda o: [o]),
                         st.just([]))

    def sequences(self, max_ops: int) -> st.SearchStrategy[list[list[Any]]]:
        """A prefix, then chunks of ops: max_ops ops in all at most."""
        return st.tuples(self.prefix(), st.lists(self.chunk(), min_size=4, max_size=max_ops)).map(
            lambda a: (a[0] + [op for chunk in a[1] for op in chunk])[:max_ops])


class MeOps(Ops):
    """The strategies of Model Exchange sequences: an instance for model exchange, then what
    an importer's solver does (time, states, derivatives, event indicators, completed steps,
    event iterations), with the same bad ops as co-simulation and model-exchange calls in
    every state, with wrong lengths and with states the model cannot evaluate."""

    VECTORS = ("fmi2GetContinuousStates", "fmi2GetDerivatives",
               "fmi2GetNominalsOfContinuousStates", "fmi2GetEventIndicators")

    def n_of(self, fn: str) -> int:
        return self.fmu.n_indicators if fn == "fmi2GetEventIndicators" else self.fmu.n_states

    def states(self, extreme: bool = False) -> st.SearchStrategy[list[float]]:
        n = self.fmu.n_states
        small = st.floats(-0.02, 0.02, allow_subnormal=False)
        value = st.one_of(small, small, st.sampled_from(EXTREME_REALS)) if extreme else small
        return st.lists(value, min_size=n, max_size=n)

    def mex(self, fn: str, n: int | None = None, vals: list[float] | None = None
            ) -> list[Any]:
        return ["mex", fn, self.n_of(fn) if n is None else n, vals or []]

    def integrator_step(self) -> st.SearchStrategy[list[list[Any]]]:
        """SetTime, SetContinuousStates, the derivatives and indicators, a completed step."""
        t = st.floats(0.0, 10.0)
        return st.tuples(t, self.states(), st.booleans()).map(lambda a: [
            ["mex", "fmi2SetTime", 0, [a[0]]],
            self.mex("fmi2SetContinuousStates", vals=a[1]),
            self.mex("fmi2GetDerivatives"), self.mex("fmi2GetEventIndicators"),
            *([self.mex("fmi2GetContinuousStates")] if a[2] else []),
            self.mex("fmi2CompletedIntegratorStep")])

    def event_iteration(self) -> list[list[Any]]:
        return [self.mex("fmi2EnterEventMode"), self.mex("fmi2NewDiscreteStates"),
                self.mex("fmi2EnterContinuousTimeMode")]

    def me_good_chunk(self) -> st.SearchStrategy[list[list[Any]]]:
        outputs = [v.vr for v in self.vars_of("r") if v.causality == "output"]
        steps = st.lists(self.integrator_step(), min_size=1, max_size=3).map(
            lambda chunks: [op for c in chunks for op in c] + [["get", "r", outputs]])
        return st.one_of(
            steps, steps, steps, st.just(self.event_iteration()),
            self.get(True).map(lambda o: [o]), self.set(inputs=True).map(lambda o: [o]),
            st.just([self.mex("fmi2GetNominalsOfContinuousStates")]),
            st.just([["terminate"]]), self.me_reinit())

    def me_reinit(self) -> st.SearchStrategy[list[list[Any]]]:
        params = st.lists(self.set(plausible=True), max_size=3)
        return st.tuples(params, self.setup(True)).map(lambda a: [
            ["reset"], *a[0], a[1], ["enter"], self.mex("fmi2GetContinuousStates"),
            ["exit"], self.mex("fmi2NewDiscreteStates"),
            self.mex("fmi2EnterContinuousTimeMode")])

    def me_bad_op(self) -> st.SearchStrategy[list[Any]]:
        """Any model-exchange function with any length and any values, any time."""
        fns = st.sampled_from(ME_FUNCTIONS)

        def call(fn: str) -> st.SearchStrategy[list[Any]]:
            n = self.n_of(fn)
            lengths = st.sampled_from((n, n, n, n - 1, n + 1, 0))
            if fn == "fmi2SetTime":
                return real_values().map(lambda t: ["mex", fn, 0, [t]])
            if fn == "fmi2SetContinuousStates":
                return st.tuples(lengths, self.states(extreme=True)).map(
                    lambda a: ["mex", fn, a[0], a[1]])
            return lengths.map(lambda k: ["mex", fn, k, []])
        return fns.flatmap(call)

    def me_chunk(self) -> st.SearchStrategy[list[list[Any]]]:
        good = self.me_good_chunk()
        bad_one = st.one_of(self.me_bad_op(), self.me_bad_op(), self.me_bad_op(),
                            self.bad_op())
        bad = st.one_of(bad_one.map(lambda o: [o]),
                        st.tuples(bad_one, self.me_reinit()).map(lambda a: [a[0], *a[1]]))
        return st.one_of(good, good, bad)

    def me_prefix(self) -> st.SearchStrategy[list[list[Any]]]:
        inst = st.tuples(st.just("instantiate"), st.just("me"), st.booleans()).map(list)
        params = st.lists(self.set(plausible=True), max_size=2)
        nominals = st.sampled_from(([], [self.mex("fmi2GetNominalsOfContinuousStates")]))
        in_init = st.lists(self.me_bad_op(), max_size=1)      # any ME call there, now and then
        happy = st.tuples(inst, nominals, params, self.setup(True), params, in_init).map(
            lambda a: [a[0], *a[1], *a[2], a[3], ["enter"], *a[4], *a[5], ["exit"],
                       self.mex("fmi2NewDiscreteStates"),
                       self.mex("fmi2EnterContinuousTimeMode")])
        rough = st.tuples(inst, st.lists(self.set(), max_size=2), self.setup(False)).map(
            lambda a: [a[0], *a[1], a[2], ["enter"], ["exit"]])
        return st.one_of(happy, happy, happy, rough, inst.map(lambda o: [o]))

    def sequences(self, max_ops: int) -> st.SearchStrategy[list[list[Any]]]:
        return st.tuples(self.me_prefix(),
                         st.lists(self.me_chunk(), min_size=4, max_size=max_ops)).map(
            lambda a: (a[0] + [op for chunk in a[1] for op in chunk])[:max_ops])
