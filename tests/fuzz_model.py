"""The reference model of the FMI fuzzer: the FMI 2.0 state machines of Co-Simulation and
Model Exchange and the invariants that every recorded call sequence (tests/fuzz_worker.py)
must satisfy. No tests here.

State tables: STATE_TABLES[standard][interface] maps each function to the states it may
be called in: "fmi2" "cs" (FMI 2.0.4, section 4.2.4) and "fmi2" "me" (section 3.2.3:
eventMode and continuousTimeMode after initialisation; fmi2GetNominalsOfContinuousStates
also right after instantiation, neither it nor fmi2GetDerivatives in initialisation mode;
no co-simulation function). The transitions are the Model's on_<Function> methods. An FMI
3.0 edition adds STATE_TABLES["fmi3"] (its own states and function names) and the
on_<Function> methods of the functions that are new there; Model(standard="fmi3") then
checks against it. The model tracks the *set* of states the
instance may be in. It is one state, except after restoring a state that the host
corrupted, when it is every live state and narrows as calls succeed (a call that returns
OK cannot have been made in a state that forbids it). Transitions: fmi2Error from any
call -> error (only Reset, FreeInstance, the getters, SetDebugLogging and the FMU-state
functions allowed); fmi2Discard from DoStep -> stepFailed (from a model-exchange function:
the state stays); fmi2Fatal -> fatal.

Invariants (each violation names its kind):
  forbidden-ok        no OK (or Warning) for a call that the state machine forbids in
                      every state the instance may be in, nor a Set* of a variable that
                      may not be set there (outputs never, fixed parameters only before
                      fmi2ExitInitializationMode)
  bad-arg-ok          no OK for an unknown value reference, a non-finite Real, a NULL
                      pointer the call needs, a step size <= 0 or not finite, a
                      communication point off the current time, a truncated state, a
                      derivative the FMU does not provide, invalid instantiate arguments
  nonfinite-ok        no NaN or Inf in a value returned with OK
  readback            a variable read back with OK has the value last set (or started)
  status-time         fmi2LastSuccessfulTime is the time the host stepped to
  unlogged            every Error and Discard (and failed fmi2Instantiate) has a log
                      message of status Discard or worse
  log-exceeds-status  no call returns a status better than the worst message it logged
  log-category        messages use the categories of modelDescription.xml
  reset-failed        fmi2Reset returns OK in every live state (it is how a host recovers)
  instantiate-failed  fmi2Instantiate with valid arguments returns an instance
  fatal / pending     neither is ever returned
  (the next four do not apply in the error state, where values are for debugging only)
  u-bounds            JointPID: u_min <= u <= u_max
  u-twin              JointPID: u agrees with the Python twin of the law
                      (contarm/control/pid.py) while the model knows the law's state
  law-nan             JointPID: u returned with OK while the law's raw output is NaN
  law-state           JointPID: a step returned OK and left the law's state non-finite
  arm-length          ContinuumArm(3): L0 + l[i] > 0 (initial values and outputs, L0 of
                      actuator i's section), every phi >= 0,
                      solver statistics >= 0
  invalid-params-ok   JointPID: ExitInitializationMode accepted parameters that the law's
                      own rules reject
  (model exchange)
  bad-arg-ok          also: a state vector of the wrong length or with NaN/Inf, a time
                      that is not finite
  nonfinite-ok        also: states, derivatives, nominals (> 0 too), event indicators
  readback            also: fmi2GetContinuousStates gives the states last set
  refused             fmi2Error from a model-exchange call that the table allows in every
                      state the instance may be in and that cannot fail otherwise with the
                      arguments given (NEVER_FAILS_ME: the mode changes, the event
                      iteration, a completed step, the nominals with the right nx, a
                      finite time)
  discard-undefined   fmi2Discard from a function for which FMI 2.0 (section 2.1.3) does not
                      define it (in model exchange: Set*, SetContinuousStates, GetReal,
                      GetDerivatives, GetContinuousStates, GetEventIndicators only)

Known defects (DEFECTS): classify() names the defect a violation is an instance of;
OPEN lists the defects not fixed yet. tolerate=OPEN makes the model put up with D6 (the
state is kept after an "illegal call sequence" error), so that the fuzzer still checks
everything else.
"""
from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import Any

from fuzz_runner import FMU

# Defects of DEFECTS (D<n> from a review, F<n> found by the fuzzer) not fixed yet. Remove an
# id when its fix lands: the
# targeted test of that defect (tests/test_fuzz_fmi.py) then runs as a normal test and
# the fuzzer stops tolerating it.
OPEN: frozenset[str] = frozenset()

DEFECTS = {
    "D1": "JointPID: a restored state's contents are not checked",
    "D2": "ContinuumArm: doStep returns OK without integrating when CVODE's first step fails",
    "D3": "ContinuumArm: getters return non-finite values with OK in the error state",
    "D4": "JointPID: a NaN or Inf inside the law is returned as a clamp value / latched",
    "D5": "ContinuumArm: time, inputs and state of a restored state are not checked",
    "D6": "both: an illegal call sequence error leaves the instance usable",
    "D7": "ContinuumArm: l_start with L0 + l_start <= 0 initialises",
    # found by this fuzzer (not by the review)
    "F1": "ContinuumArm: L0 + l > 0 is not enforced while integrating (states with a "
          "negative actuator length are accepted and returned with OK)",
}

OK, WARNING, DISCARD, ERROR, FATAL, PENDING = range(6)

START, INST, INIT, DONE, FAILED, TERM, ERR, FATAL_ST = (
    "start", "instantiated", "initializationMode", "stepComplete", "stepFailed",
    "terminated", "error", "fatal")
EVENT, CT = "eventMode", "continuousTimeMode"      # model exchange
LIVE = frozenset({INST, INIT, DONE, FAILED, TERM, ERR})
READ = frozenset({INIT, DONE, FAILED, TERM, ERR})
WRITE = frozenset({INST, INIT, DONE})
LIVE_ME = frozenset({INST, INIT, EVENT, CT, TERM, ERR})
READ_ME = frozenset({INIT, EVENT, CT, TERM, ERR})
READ_ANY = READ | READ_ME
RUNNING = frozenset({DONE, EVENT, CT})          # after initialisation, before terminate

# The states in which each function may be called (stepInProgress and stepCanceled do
# not occur: doStep is synchronous).
ALLOWED: dict[str, frozenset[str]] = {
    "fmi2SetDebugLogging": LIVE, "fmi2FreeInstance": LIVE, "fmi2Reset": LIVE,
    "fmi2Instantiate": frozenset({START}),
    "fmi2SetupExperiment": frozenset({INST}), "fmi2EnterInitializationMode": frozenset({INST}),
    "fmi2ExitInitializationMode": frozenset({INIT}),
    "fmi2Terminate": frozenset({DONE, FAILED}),
    **{f"fmi2Get{t}": READ for t in ("Real", "Integer", "Boolean", "String")},
    **{f"fmi2Set{t}": WRITE for t in ("Real", "Integer", "Boolean", "String")},
    **{f: LIVE for f in ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                         "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                         "fmi2DeSerializeFMUstate")},
    "fmi2GetDirectionalDerivative": READ,
    "fmi2SetRealInputDerivatives": WRITE,
    "fmi2GetRealOutputDerivatives": frozenset({DONE, FAILED, TERM, ERR}),
    "fmi2DoStep": frozenset({DONE}),
    "fmi2CancelStep": frozenset(),
    **{f"fmi2Get{k}Status": frozenset({DONE, FAILED, TERM})
       for k in ("", "Real", "Integer", "Boolean", "String")},
}
# FMI 2.0, section 3.2.3 (the table of model exchange)
ALLOWED_ME: dict[str, frozenset[str]] = {
    "fmi2SetDebugLogging": LIVE_ME, "fmi2FreeInstance": LIVE_ME, "fmi2Reset": LIVE_ME,
    "fmi2Instantiate": frozenset({START}),
    "fmi2SetupExperiment": frozenset({INST}), "fmi2EnterInitializationMode": frozenset({INST}),
    "fmi2ExitInitializationMode": frozenset({INIT}),
    "fmi2Terminate": frozenset({EVENT, CT}),
    **{f"fmi2Get{t}": READ_ME for t in ("Real", "Integer", "Boolean", "String")},
    "fmi2SetReal": frozenset({INST, INIT, EVENT, CT}),
    **{f"fmi2Set{t}": frozenset({INST, INIT, EVENT}) for t in ("Integer", "Boolean", "String")},
    **{f: LIVE_ME for f in ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
                            "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate",
                            "fmi2DeSerializeFMUstate")},
    "fmi2GetDirectionalDerivative": READ_ME,
    "fmi2EnterEventMode": frozenset({EVENT, CT}),
    "fmi2NewDiscreteStates": frozenset({EVENT}),
    "fmi2EnterContinuousTimeMode": frozenset({EVENT}),
    "fmi2CompletedIntegratorStep": frozenset({CT}),
    "fmi2SetTime": frozenset({EVENT, CT}),
    "fmi2SetContinuousStates": frozenset({CT}),
    "fmi2GetEventIndicators": READ_ME, "fmi2GetContinuousStates": READ_ME,
    "fmi2GetDerivatives": frozenset({EVENT, CT, TERM, ERR}),
    "fmi2GetNominalsOfContinuousStates": frozenset({INST, EVENT, CT, TERM, ERR}),
}
# standard -> interface -> function -> the states it may be called in
STATE_TABLES: dict[str, dict[str, dict[str, frozenset[str]]]] = {
    "fmi2": {"cs": ALLOWED, "me": ALLOWED_ME},
}
# FMI 2.0, section 2.1.3: the model-exchange functions that may return fmi2Discard
DISCARD_ME = frozenset({"fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean", "fmi2SetString",
                        "fmi2SetContinuousStates", "fmi2GetReal", "fmi2GetDerivatives",
                        "fmi2GetContinuousStates", "fmi2GetEventIndicators"})
# model-exchange calls that, allowed and with valid arguments, have no reason to fail
NEVER_FAILS_ME = frozenset({"fmi2EnterEventMode", "fmi2EnterContinuousTimeMode",
                            "fmi2NewDiscreteStates", "fmi2CompletedIntegratorStep",
                            "fmi2GetNominalsOfContinuousStates", "fmi2SetTime"})
NO_STATE = ("fmi2GetTypesPlatform", "fmi2GetVersion")   # callable without an instance
TYPE_OF = {"Real": "r", "Integer": "i", "Boolean": "b", "String": "s"}
STEP_TIME_TOL = 1e-6        # a communication point further off than this is wrong


@dataclass
class Violation:
    kind: str
    call: int              # index into the call records
    fn: str
    message: str
    defect: str | None = None

    def __str__(self) -> str:
        tag = f" [{self.defect}]" if self.defect else ""
        return f"call {self.call} {self.fn}: {self.kind}{tag}: {self.message}"


@dataclass
class Snapshot:
    """What the model knows about a saved FMU state."""
    states: frozenset[str]
    time: float | None
    known: dict[tuple[str, int], tuple[Any, bool]]
    law: Any
    corrupt: bool = False
    error_illegal: bool = False
    taint: str | None = None


@dataclass
class Model:
    fmu: FMU
    tolerate: frozenset[str] = OPEN
    states: frozenset[str] = frozenset({START})
    time: float | None = 0.0
    # (type, vr) -> (value, exact): start values (exact False: printed in the XML),
    # values set with OK, parameters read back
    known: dict[tuple[str, int], tuple[Any, bool]] = field(default_factory=dict)
    law: Any = None                       # JointPID: the twin after initialisation
    slots: dict[int, Snapshot] = field(default_factory=dict)
    blobs: dict[int, Snapshot] = field(default_factory=dict)
    taint: str | None = None              # a defect that made the model unreliable
    error_illegal: bool = False           # in the error state through an illegal call
    standard: str = "fmi2"
    interface: str = "cs"                 # of the live instance: "cs" or "me"
    x: list[float] | None = None          # model exchange: the states last set with OK
    violations: list[Violation] = field(default_factory=list)
    index: int = 0
    rec: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.rules = RULES.get(self.fmu.name, Rules)(self)

    @property
    def table(self) -> dict[str, frozenset[str]]:
        return STATE_TABLES[self.standard][self.interface]

    @property
    def live(self) -> frozenset[str]:
        return LIVE_ME if self.interface == "me" else LIVE

    # ---- reporting ----
    def fail(self, kind: str, message: str) -> None:
        v = Violation(kind, self.index, self.rec.get("fn", "?"), message)
        illegal = kind == "forbidden-ok" and self.error_illegal
        v.defect = "D6" if illegal else self.taint or self.rules.classify(kind, message)
        self.violations.append(v)
        if kind == "forbidden-ok" and v.defect == "D6":
            self.taint = "D6"             # the instance is not where the model thinks

    # ---- the run ----
    def check(self, ops: list[list[Any]], calls: list[dict[str, Any]]) -> list[Violation]:
        for i, rec in enumerate(calls):
            if rec["fn"] in ("skip", "peek"):
                continue
            self.index, self.rec = i, rec
            op = ops[rec["op"]] if rec["op"] < len(ops) else ["free"]
            self.call(rec, op)
        return self.violations

    def start_values(self) -> None:
        self.known = {(v.type, v.vr): (v.start, False) for v in self.fmu.variables
                      if v.start is not None and v.causality in ("parameter", "input")}

    def call(self, rec: dict[str, Any], op: list[Any]) -> None:
        fn, st = rec["fn"], rec["st"]
        self.check_log(rec, st)
        if fn in NO_STATE:
            if rec["out"] != [{"fmi2GetTypesPlatform": "default"}.get(fn, "2.0")]:
                self.fail("bad-arg-ok", f"returned {rec['out']}")
            return
        if fn == "fmi2Instantiate":
            return self.instantiate(rec, op)
        if fn == "fmi2FreeInstance":
            self.states, self.slots, self.x = frozenset({START}), {}, None
            return
        if st in (FATAL, PENDING):
            self.fail("fatal" if st == FATAL else "pending", "returned")
        if st is None or st > DISCARD:
            return self.failed(rec, fn, st)
        if st == DISCARD:
            if fn == "fmi2DoStep":
                self.states, self.time, self.law = frozenset({FAILED}), None, None
            if self.interface == "me" and fn not in DISCARD_ME:
                self.fail("discard-undefined", "fmi2Discard is not defined for it in model "
                          "exchange")
            return
        ok_in = frozenset(s for s in self.states if self.allowed(fn, s, rec))
        if not ok_in:
            self.fail("forbidden-ok", f"returned OK in state {'/'.join(sorted(self.states))}")
            ok_in = self.states
        self.states = ok_in
        if op[0] == "nullarg":
            return self.fail("bad-arg-ok", "with a NULL argument that it needs")
        getattr(self, "on_" + fn[4:], lambda r, o: None)(rec, op)

    def check_log(self, rec: dict[str, Any], st: int | None) -> None:
        log = rec["log"]
        for s, cat, msg in log:
            if cat not in self.fmu.categories or not msg:
                self.fail("log-category", f"message {msg!r} of category {cat!r}")
        worst = max((s for s, _, _ in log), default=OK)
        if st is not None and st in (DISCARD, ERROR) and worst < DISCARD:
            self.fail("unlogged", f"status {st} without a Discard/Error message")
        if st is not None and st < worst:
            msgs = " | ".join(m for s, _, m in log if s > st)
            self.fail("log-exceeds-status", f"status {st} after logging status {worst}: {msgs}")

    def failed(self, rec: dict[str, Any], fn: str, st: int | None) -> None:
        """fmi2Error (or Fatal) from a function."""
        illegal = any("illegal call sequence" in m for _, _, m in rec["log"])
        if fn == "fmi2Reset" and self.states <= self.live:
            self.fail("reset-failed", f"status {st}")
        nx_ok = fn != "fmi2GetNominalsOfContinuousStates" or rec.get("n") == self.fmu.n_states
        if self.interface == "me" and fn in NEVER_FAILS_ME and nx_ok and \
                all(s in self.table.get(fn, frozenset()) for s in self.states) and \
                math.isfinite(rec.get("t", 0.0)):
            self.fail("refused", f"status {st} in state {'/'.join(sorted(self.states))}")
        if illegal and "D6" in self.tolerate:
            return                          # D6: the FMU keeps its state
        self.states = frozenset({FATAL_ST if st == FATAL else ERR})
        self.error_illegal = illegal
        self.law, self.x = None, None
        if fn in ("fmi2DoStep", "fmi2SetFMUstate"):
            self.time = None
        if fn == "fmi2SetFMUstate":
            self.known = {}
        for vr in rec.get("vrs", []) if fn[4:7] == "Set" and fn[7:] in TYPE_OF else []:
            self.known.pop((rec["typ"], vr), None)     # maybe applied, maybe not

    # ---- which calls are allowed ----
    def allowed(self, fn: str, s: str, rec: dict[str, Any]) -> bool:
        if s not in self.table.get(fn, frozenset()):
            return False
        if fn[4:7] == "Set" and fn[7:] in TYPE_OF and "vrs" in rec:
            return all(self.settable(TYPE_OF[fn[7:]], vr, s) for vr in rec["vrs"])
        return True

    def settable(self, typ: str, vr: int, s: str) -> bool:
        v = self.fmu.by_vr.get((typ, vr))
        if v is None:
            return True                      # unknown: a bad-arg-ok of its own
        if v.variability == "constant" or v.causality not in ("parameter", "input"):
            return False
        return s not in RUNNING or v.causality == "input" or v.variability == "tunable"

    # ---- transitions and checks of successful calls ----
    def instantiate(self, rec: dict[str, Any], op: list[Any]) -> None:
        variant = rec["variant"]
        valid = variant == "cs" or (variant == "me" and self.fmu.has_me)
        if valid and rec["null"]:
            self.fail("instantiate-failed", "NULL for valid arguments")
        if not valid and not rec["null"]:
            self.fail("bad-arg-ok", f"an instance for variant {variant}")
        if rec["null"] and variant not in ("nologger", "nullfns"):
            if max((s for s, _, _ in rec["log"]), default=OK) < ERROR:
                self.fail("unlogged", "NULL without an Error message")
        if not rec["null"]:
            self.interface = "me" if variant == "me" else "cs"
            self.states, self.time, self.law, self.x = frozenset({INST}), 0.0, None, None
            self.taint, self.error_illegal = None, False
            self.start_values()

    def on_SetupExperiment(self, rec: dict[str, Any], op: list[Any]) -> None:
        start = op[3]
        if not math.isfinite(start):
            self.fail("bad-arg-ok", f"startTime = {start}")
        self.time = start

    def on_EnterInitializationMode(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.states = frozenset({INIT})

    def on_ExitInitializationMode(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.states = frozenset({EVENT if self.interface == "me" else DONE})
        self.rules.initialised()

    def on_Terminate(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.states = frozenset({TERM})

    def on_Reset(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.states, self.time, self.law, self.x = frozenset({INST}), 0.0, None, None
        self.taint, self.error_illegal = None, False
        self.start_values()

    def on_DoStep(self, rec: dict[str, Any], op: list[Any]) -> None:
        t, h = rec["t"], rec["h"]
        if not (math.isfinite(h) and h > 0):
            self.fail("bad-arg-ok", f"communicationStepSize = {h}")
        if not math.isfinite(t):
            self.fail("bad-arg-ok", f"currentCommunicationPoint = {t}")
        elif self.time is not None and \
                abs(t - self.time) > STEP_TIME_TOL * max(1.0, abs(self.time)):
            self.fail("bad-arg-ok", f"currentCommunicationPoint = {t!r} at time {self.time!r}")
        self.states = frozenset({DONE})
        self.time = t + h if self.time is not None else None
        self.rules.stepped(h)

    def on_GetReal(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.got(rec)

    on_GetInteger = on_GetBoolean = on_GetString = on_GetReal

    def got(self, rec: dict[str, Any]) -> None:
        typ = rec["typ"]
        for vr, x in zip(rec["vrs"], rec["out"]):
            v = self.fmu.by_vr.get((typ, vr))
            if v is None:
                self.fail("bad-arg-ok", f"unknown value reference {vr} of type {typ}")
                continue
            if typ == "r" and not math.isfinite(x):
                self.fail("nonfinite-ok", f"{v.name} = {x}")
            if typ == "b" and x not in (0, 1):
                self.fail("readback", f"{v.name} = {x}: not fmi2True or fmi2False")
            if v.causality in ("parameter", "input"):
                self.readback(v, x)
        if ERR in self.states:
            return          # values for debugging only: no more than finite
        by_vr = self.fmu.by_vr
        self.rules.outputs({by_vr[(typ, vr)].name: x for vr, x in zip(rec["vrs"], rec["out"])
                            if (typ, vr) in by_vr and by_vr[(typ, vr)].causality == "output"})

    def readback(self, v: Any, x: Any) -> None:
        key = (v.type, v.vr)
        if key not in self.known:
            self.known[key] = (x, True)         # read from the FMU: believe it
            return
        if not self.states <= READ_ANY - {ERR}:
            return                              # values for debugging only
        want, exact = self.known[key]
        same = (bool(want) == bool(x)) if v.type == "b" else \
            (want == x or (not exact and math.isclose(want, x, rel_tol=1e-15)))
        if not same:
            self.fail("readback", f"{v.name} = {x!r}, set to {want!r}")

    def on_SetReal(self, rec: dict[str, Any], op: list[Any]) -> None:
        typ = rec["typ"]
        for vr, x in zip(rec["vrs"], rec["vals"]):
            v = self.fmu.by_vr.get((typ, vr))
            if v is None:
                self.fail("bad-arg-ok", f"unknown value reference {vr} of type {typ}")
            elif typ == "r" and not math.isfinite(x):
                self.fail("bad-arg-ok", f"{v.name} = {x}")
            else:
                self.known[(typ, vr)] = (x, True)
                self.rules.input_set(v, x)

    on_SetInteger = on_SetBoolean = on_SetString = on_SetReal

    def on_SetRealInputDerivatives(self, rec: dict[str, Any], op: list[Any]) -> None:
        _, vrs, orders, vals = op
        for vr, k, x in zip(vrs, orders, vals):
            v = self.fmu.by_vr.get(("r", vr))
            if v is None or v.causality != "input" or k < 1 or not math.isfinite(x):
                self.fail("bad-arg-ok", f"der order {k} of vr {vr} = {x}")
            if k > 1 or not self.fmu.can_interpolate_inputs:
                self.fail("bad-arg-ok", f"input derivative of order {k} accepted")

    def on_GetRealOutputDerivatives(self, rec: dict[str, Any], op: list[Any]) -> None:
        if op[1] and self.fmu.max_output_derivative_order == 0:
            self.fail("bad-arg-ok", "output derivatives while maxOutputDerivativeOrder = 0")

    def on_GetDirectionalDerivative(self, rec: dict[str, Any], op: list[Any]) -> None:
        if op[1] and not self.fmu.provides_directional_derivative:
            self.fail("bad-arg-ok", "directional derivatives while not provided")

    def on_GetRealStatus(self, rec: dict[str, Any], op: list[Any]) -> None:
        x = rec["out"][0]
        if op[2] != 2:
            self.fail("bad-arg-ok", f"status kind {op[2]} is not fmi2LastSuccessfulTime")
        elif not math.isfinite(x):
            self.fail("nonfinite-ok", f"fmi2LastSuccessfulTime = {x}")
        elif self.time is not None and x != self.time:
            self.fail("status-time", f"fmi2LastSuccessfulTime = {x!r}, host time {self.time!r}")
        if self.time is None and math.isfinite(x):
            self.time = x

    def on_GetBooleanStatus(self, rec: dict[str, Any], op: list[Any]) -> None:
        if op[2] != 3:
            self.fail("bad-arg-ok", f"status kind {op[2]} is not fmi2Terminated")

    def on_GetFMUstate(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.slots[rec["slot"]] = self.snapshot()

    def snapshot(self) -> Snapshot:
        return Snapshot(self.states, self.time, dict(self.known), copy.deepcopy(self.law),
                        self.taint in ("D1", "D5"), self.error_illegal, self.taint)

    def on_SetFMUstate(self, rec: dict[str, Any], op: list[Any]) -> None:
        snap = self.slots.get(rec.get("slot", -1))
        if rec.get("null") or snap is None:
            return self.fail("bad-arg-ok", "SetFMUstate of a NULL state")
        if snap.corrupt:
            self.states, self.time, self.known, self.law = self.live, None, {}, None
            self.taint = self.rules.restore_defect
            self.error_illegal = False
            return
        self.states, self.time = snap.states, snap.time
        self.known, self.law = dict(snap.known), copy.deepcopy(snap.law)
        self.taint, self.error_illegal = snap.taint, snap.error_illegal

    def on_FreeFMUstate(self, rec: dict[str, Any], op: list[Any]) -> None:
        if rec.get("freed"):
            self.slots.pop(rec["slot"], None)

    def on_SerializedFMUstateSize(self, rec: dict[str, Any], op: list[Any]) -> None:
        if rec.get("null"):
            self.fail("bad-arg-ok", "size of a NULL state")

    def on_SerializeFMUstate(self, rec: dict[str, Any], op: list[Any]) -> None:
        if op[3] < 0:
            self.fail("bad-arg-ok", f"serialised into a buffer {-op[3]} bytes short")
        snap = self.slots.get(rec["slot"])
        if snap is not None:
            self.blobs[rec["blob"]] = snap

    def on_DeSerializeFMUstate(self, rec: dict[str, Any], op: list[Any]) -> None:
        _, blob, slot, edits, delta, _ = op
        if delta < 0:
            self.fail("bad-arg-ok", f"a state {-delta} bytes short accepted")
        snap = copy.copy(self.blobs.get(blob) or Snapshot(LIVE, None, {}, None))
        snap.corrupt = snap.corrupt or bool(edits) or delta != 0
        self.slots[slot] = snap

    def on_SetDebugLogging(self, rec: dict[str, Any], op: list[Any]) -> None:
        for c in op[2] or []:
            if c not in self.fmu.categories and c != "logAll":
                self.fail("bad-arg-ok", f"unknown log category {c!r}")

    def on_GetStatus(self, rec: dict[str, Any], op: list[Any]) -> None:
        if op[2] not in (0, 1):
            self.fail("bad-arg-ok", f"fmi2GetStatus of kind {op[2]}")

    def on_GetIntegerStatus(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.fail("bad-arg-ok", f"fmi2GetIntegerStatus of kind {op[2]} (none is defined)")

    on_GetStringStatus = on_GetIntegerStatus

    # ---- model exchange ----
    def length(self, rec: dict[str, Any], want: int, what: str) -> bool:
        if rec["n"] != want:
            self.fail("bad-arg-ok", f"{what} = {rec['n']}: the FMU has {want}")
            return False
        return True

    def finite(self, rec: dict[str, Any], what: str, positive: bool = False) -> None:
        for k, x in enumerate(rec["out"]):
            if not math.isfinite(x) or (positive and not x > 0):
                self.fail("nonfinite-ok", f"{what}[{k}] = {x}")

    def on_SetTime(self, rec: dict[str, Any], op: list[Any]) -> None:
        if not math.isfinite(rec["t"]):
            self.fail("bad-arg-ok", f"time = {rec['t']}")
        self.time = rec["t"]

    def on_SetContinuousStates(self, rec: dict[str, Any], op: list[Any]) -> None:
        if not self.length(rec, self.fmu.n_states, "nx"):
            return
        bad = [x for x in rec["vals"] if not math.isfinite(x)]
        if bad:
            self.fail("bad-arg-ok", f"states {bad}")
        self.x = list(rec["vals"])

    def on_GetContinuousStates(self, rec: dict[str, Any], op: list[Any]) -> None:
        if self.length(rec, self.fmu.n_states, "nx"):
            self.finite(rec, "x")
            if self.x is not None and ERR not in self.states and rec["out"] != self.x:
                self.fail("readback", f"states {rec['out']}, set to {self.x}")

    def on_GetDerivatives(self, rec: dict[str, Any], op: list[Any]) -> None:
        if self.length(rec, self.fmu.n_states, "nx"):
            self.finite(rec, "der(x)")

    def on_GetNominalsOfContinuousStates(self, rec: dict[str, Any], op: list[Any]) -> None:
        if self.length(rec, self.fmu.n_states, "nx"):
            self.finite(rec, "x_nominal", positive=True)

    def on_GetEventIndicators(self, rec: dict[str, Any], op: list[Any]) -> None:
        if self.length(rec, self.fmu.n_indicators, "ni"):
            self.finite(rec, "z")

    def on_EnterEventMode(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.states = frozenset({EVENT})

    def on_EnterContinuousTimeMode(self, rec: dict[str, Any], op: list[Any]) -> None:
        self.states = frozenset({CT})

    def on_NewDiscreteStates(self, rec: dict[str, Any], op: list[Any]) -> None:
        if any(f not in (0, 1) for f in rec.get("out", [])):
            self.fail("readback", f"eventInfo flags {rec['out']}: not fmi2True or fmi2False")

    def on_CompletedIntegratorStep(self, rec: dict[str, Any], op: list[Any]) -> None:
        if any(f not in (0, 1) for f in rec.get("out", [])):
            self.fail("readback", f"enterEventMode, terminateSimulation = {rec['out']}: not "
                      "fmi2True or fmi2False")


class Rules:
    """FMU-specific invariants and defect classification (none by default)."""
    restore_defect: str | None = None

    def __init__(self, model: Model) -> None:
        self.m = model

    def classify(self, kind: str, message: str) -> str | None:
        return None

    def initialised(self) -> None: ...

    def stepped(self, h: float) -> None: ...

    def outputs(self, values: dict[str, Any]) -> None: ...

    def input_set(self, v: Any, x: Any) -> None: ...

    def value(self, name: str) -> Any:
        v = self.m.fmu.var(name)
        got = self.m.known.get((v.type, v.vr))
        return None if got is None else got[0]


class ArmRules(Rules):
    restore_defect = "D5"

    def classify(self, kind: str, message: str) -> str | None:
        if kind == "nonfinite-ok" and self.m.states <= {ERR}:
            return "D3"
        if kind == "arm-length":
            return "D7" if self.bad_start() else "F1"
        if kind == "log-exceeds-status" and "CVode" in message:
            return "D2"
        return super().classify(kind, message)

    def L0(self, k: int) -> Any:
        """L0 of actuator k's section (1-based k): the scalar L0 of ContinuumArm, the
        element L0[j] of an FMU of several sections (ContinuumArm3)."""
        if any(v.name == "L0" for v in self.m.fmu.variables):
            return self.value("L0")
        return self.value(f"L0[{(k - 1) // 3 + 1}]")

    def bad_start(self) -> bool:
        n = sum(v.name.startswith("l_start[") for v in self.m.fmu.variables)
        for k in range(1, n + 1):
            L0, l = self.L0(k), self.value(f"l_start[{k}]")
            if L0 is not None and l is not None and not L0 + l > 0:
                return True
        return False

    def initialised(self) -> None:
        if self.bad_start():
            self.m.fail("arm-length", "initialised with L0 + l_start <= 0")

    def outputs(self, values: dict[str, Any]) -> None:
        for name, x in values.items():
            if not math.isfinite(x):
                continue                         # a nonfinite-ok of its own
            if name.startswith("l[") and self.m.interface == "me":
                continue                         # the importer's states: any finite value
            if name.startswith("l["):
                L0 = self.L0(int(name[2:-1]))   # (an invalid L0: initialisation rejects it)
                if L0 is not None and L0 > 0 and not L0 + x > 0:
                    self.m.fail("arm-length", f"{name} = {x!r} with L0 = {L0!r}")
            if name.partition("[")[0] == "phi" and not x >= 0:
                self.m.fail("arm-length", f"{name} = {x!r}")
            if name.startswith("n_") and x < 0:
                self.m.fail("arm-length", f"{name} = {x}")


class PidRules(Rules):
    """JointPID: u within its bounds and equal to the twin of the law while known."""
    restore_defect = "D1"
    PARAMS = ("Kp", "Ki", "Kd", "u_min", "u_max", "T_f")

    def classify(self, kind: str, message: str) -> str | None:
        if kind in ("law-nan", "law-state"):
            return "D4"
        return super().classify(kind, message)

    def params(self) -> Any:
        from contarm.control.pid import PIDParams
        vals = {n: self.value(n) for n in self.PARAMS}
        dom = self.value("derivative_on_measurement")
        if any(x is None for x in vals.values()) or dom is None:
            return None
        return PIDParams(**{n: float(x) for n, x in vals.items()},
                         derivative_on_measurement=bool(dom))

    def fresh_law(self) -> Any:
        """The law before the first step, at the known parameters and inputs."""
        from contarm.control.pid import JointPID
        p = self.params()
        if p is None or p.validate():
            return None
        law = JointPID(p)
        for i in range(3):
            r, y = self.value(f"r[{i + 1}]"), self.value(f"y[{i + 1}]")
            if r is None or y is None:
                return None
            law.r[i], law.y[i] = float(r), float(y)
        return law

    def initialised(self) -> None:
        p = self.params()
        if p is not None and p.validate():
            self.m.fail("invalid-params-ok", "; ".join(p.validate()))
        # model exchange: the continuous law, which has no Python twin here
        self.m.law = self.fresh_law() if self.m.interface == "cs" else None

    def input_set(self, v: Any, x: Any) -> None:
        law = self.m.law
        if law is not None and v.name[:2] in ("r[", "y["):   # ydot: model exchange only
            (law.r if v.name[0] == "r" else law.y)[int(v.name[2]) - 1] = float(x)

    def stepped(self, h: float) -> None:
        law = self.m.law
        if law is None:
            return
        try:
            law.do_step(h)
        except (ValueError, OverflowError):
            self.m.law = None
            return
        state = [*law.integral, *law.v_prev, *law.x_filt]
        if not all(math.isfinite(x) for x in state):
            self.m.fail("law-state", f"the law's state is {state} after the step")

    def outputs(self, values: dict[str, Any]) -> None:
        us = {int(n[2]) - 1: x for n, x in values.items() if n.startswith("u[")}
        if not us:
            return
        lo, hi = self.value("u_min"), self.value("u_max")
        us = {i: u for i, u in us.items() if math.isfinite(u)}
        for i, u in us.items():
            if lo is not None and hi is not None and lo <= hi and not lo <= u <= hi:
                self.m.fail("u-bounds", f"u[{i + 1}] = {u!r} outside [{lo!r}, {hi!r}]")
        m = self.m
        law = None if m.interface == "me" else m.law if m.states <= {DONE, FAILED, TERM} else \
            self.fresh_law() if m.states == {INIT} else None
        if law is None:
            return
        want = law.outputs()
        for i, u in us.items():
            raw = law._channel(i)[2]
            if math.isnan(raw):
                self.m.fail("law-nan", f"u[{i + 1}] = {u!r} while the law's raw output is NaN")
            elif u != want[i]:
                self.m.fail("u-twin", f"u[{i + 1}] = {u!r}, the law gives {want[i]!r}")


RULES: dict[str, type[Rules]] = {"ContinuumArm": ArmRules, "ContinuumArm3": ArmRules,
                                 "JointPID": PidRules}


def check(fmu: FMU, ops: list[list[Any]], calls: list[dict[str, Any]],
          tolerate: frozenset[str] = OPEN) -> list[Violation]:
    """Every violation of the sequence; those with defect in `tolerate` are known."""
    return Model(fmu, tolerate).check(ops, calls)


def untolerated(violations: list[Violation], tolerate: frozenset[str]) -> list[Violation]:
    return [v for v in violations if v.defect is None or v.defect not in tolerate]
