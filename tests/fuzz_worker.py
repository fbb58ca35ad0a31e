"""Child process of the FMI fuzzer (tests/test_fuzz_fmi.py): loads one FMU binary with
ctypes and runs call sequences ("ops") that it reads from stdin, answering each with
the record of every FMI call it made.

Standard library only, so that it starts fast and runs with libasan preloaded.

    python3 fuzz_worker.py <binaries/linux64/X.so> <guid>

Protocol, one JSON line each way per sequence:
    in   {"ops": [[name, arg...], ...]}
    out  {"calls": [{"op": i, "fn": "fmi2DoStep", "st": 0, "out": [...], "log": [...],
                     ...}, ...]}
"st" is the fmi2Status (None for void functions and fmi2Instantiate, which reports
"null"); "log" holds the [status, category, message] of every logger call made during
the call. The op vocabulary is documented at OPS below; an op that needs an instance
when there is none (or fmi2Instantiate when there is one) is recorded as fn "skip".

The worker is the host: it tracks the communication time as a host would (the start
time, then t + h after each accepted step, the saved time on fmi2SetFMUstate) and
resolves DoStep's "cur" to it; it frees its FMU states before fmi2FreeInstance and
frees whatever is left at the end of a sequence.
"""
from __future__ import annotations

import ctypes as C
import json
import os
import struct
import sys
import time
from typing import Any

VR = C.c_uint
STATUS_KINDS: dict[str, Any] = {"status": C.c_int, "real": C.c_double, "integer": C.c_int,
                "boolean": C.c_int, "string": C.c_char_p}
ARRAY_TYPES: dict[str, Any] = {"r": C.c_double, "i": C.c_int, "b": C.c_int, "s": C.c_char_p}
TYPE_NAMES = {"r": "Real", "i": "Integer", "b": "Boolean", "s": "String"}
ME_FUNCTIONS = ("fmi2EnterEventMode", "fmi2NewDiscreteStates", "fmi2EnterContinuousTimeMode",
                "fmi2CompletedIntegratorStep", "fmi2SetTime", "fmi2SetContinuousStates",
                "fmi2GetDerivatives", "fmi2GetEventIndicators", "fmi2GetContinuousStates",
                "fmi2GetNominalsOfContinuousStates")

LOGGER = C.CFUNCTYPE(None, C.c_void_p, C.c_char_p, C.c_int, C.c_char_p, C.c_char_p)


class Callbacks(C.Structure):
    _fields_ = [("logger", LOGGER), ("allocateMemory", C.c_void_p),
                ("freeMemory", C.c_void_p), ("stepFinished", C.c_void_p),
                ("componentEnvironment", C.c_void_p)]


class EventInfo(C.Structure):
    _fields_ = [("newDiscreteStatesNeeded", C.c_int), ("terminateSimulation", C.c_int),
                ("nominalsOfContinuousStatesChanged", C.c_int),
                ("valuesOfContinuousStatesChanged", C.c_int),
                ("nextEventTimeDefined", C.c_int), ("nextEventTime", C.c_double)]


def _text(b: bytes | None) -> str | None:
    return None if b is None else b.decode("utf-8", "replace")


class Host:
    """One sequence's host: the instance, its FMU states (slots) and serialised
    states (blobs, which outlive an instance)."""

    def __init__(self, lib: C.CDLL, guid: str) -> None:
        self.lib = lib
        self.guid = guid
        self.calls: list[dict[str, Any]] = []
        self.log: list[list[Any]] = []
        self.c: int | None = None
        self.slots: dict[int, C.c_void_p] = {}
        self.slot_time: dict[int, float] = {}
        self.blobs: dict[int, tuple[bytes, float]] = {}
        self.t = 0.0
        self.op = -1
        libc = C.CDLL(None)
        self._logger = LOGGER(self._on_log)   # kept alive as long as the host
        self.cb = Callbacks(self._logger, C.cast(libc.calloc, C.c_void_p).value,
                            C.cast(libc.free, C.c_void_p).value, None, None)
        self.cb_nologger = Callbacks(LOGGER(), self.cb.allocateMemory, self.cb.freeMemory,
                                     None, None)

    def _on_log(self, env: int, name: bytes, status: int, cat: bytes, msg: bytes) -> None:
        self.log.append([status, _text(cat), _text(msg)])

    def call(self, fn: str, *args: Any, restype: Any = C.c_int, **info: Any) -> Any:
        """Calls fn(args), records status, log and info; returns the raw result."""
        f = getattr(self.lib, fn)
        f.restype = restype
        self.log = []
        r = f(*args)
        rec: dict[str, Any] = {"op": self.op, "fn": fn, "log": self.log, **info}
        rec["st"] = r if restype is C.c_int else None
        self.calls.append(rec)
        return r

    def record(self, **info: Any) -> None:
        self.calls[-1].update(info)

    # ---- ops ----
    def run(self, ops: list[list[Any]]) -> list[dict[str, Any]]:
        for i, op in enumerate(ops):
            self.op = i
            name, args = op[0], op[1:]
            needs_instance = name not in ("instantiate", "platform", "__abort__", "__sleep__")
            if (needs_instance and self.c is None) or (name == "instantiate" and self.c):
                self.calls.append({"op": i, "fn": "skip", "st": None, "log": []})
                continue
            getattr(self, "op_" + name.strip("_"))(*args)
        self.op = len(ops)
        if self.c is not None:
            self.op_free()
        return self.calls

    def op_abort(self) -> None:          # self-test of crash detection
        os.abort()

    def op_sleep(self, seconds: float) -> None:   # self-test of hang detection
        time.sleep(seconds)

    def op_platform(self) -> None:
        for fn in ("fmi2GetTypesPlatform", "fmi2GetVersion"):
            r = self.call(fn, restype=C.c_char_p)
            self.record(out=[_text(r)])

    def op_instantiate(self, variant: str, logging_on: bool) -> None:
        fmu_type = 0 if variant == "me" else 1
        name = b"" if variant == "noname" else b"fuzz"
        guid = b"{not-the-guid}" if variant == "guid" else self.guid.encode()
        cb = None if variant == "nullfns" else C.byref(
            self.cb_nologger if variant == "nologger" else self.cb)
        r = self.call("fmi2Instantiate", name, fmu_type, guid, b"file:///nonexistent", cb,
                      0, int(logging_on), restype=C.c_void_p, variant=variant)
        self.record(null=r is None)
        if r is not None:
            self.c = r
            self.t = 0.0

    def op_free(self) -> None:
        for slot in sorted(self.slots):
            if self.slots[slot]:
                self.op_freestate(slot)
        self.slots.clear()
        self.call("fmi2FreeInstance", C.c_void_p(self.c), restype=None)
        self.c = None

    def op_setup(self, tol_defined: bool, tol: float, start: float, stop_defined: bool,
                 stop: float) -> None:
        st = self.call("fmi2SetupExperiment", C.c_void_p(self.c), int(tol_defined),
                       C.c_double(tol), C.c_double(start), int(stop_defined), C.c_double(stop))
        if st <= 1:
            self.t = start

    def op_enter(self) -> None:
        self.call("fmi2EnterInitializationMode", C.c_void_p(self.c))

    def op_exit(self) -> None:
        self.call("fmi2ExitInitializationMode", C.c_void_p(self.c))

    def op_terminate(self) -> None:
        self.call("fmi2Terminate", C.c_void_p(self.c))

    def op_reset(self) -> None:
        if self.call("fmi2Reset", C.c_void_p(self.c)) <= 1:
            self.t = 0.0

    def op_cancel(self) -> None:
        self.call("fmi2CancelStep", C.c_void_p(self.c))

    def op_get(self, typ: str, vrs: list[int]) -> None:
        n = len(vrs)
        values = (ARRAY_TYPES[typ] * max(n, 1))()
        self.call(f"fmi2Get{TYPE_NAMES[typ]}", C.c_void_p(self.c), (VR * max(n, 1))(*vrs),
                  C.c_size_t(n), values, vrs=vrs, typ=typ)
        out = [values[k] for k in range(n)]
        self.record(out=[_text(v) for v in out] if typ == "s" else out)

    def op_set(self, typ: str, vrs: list[int], vals: list[Any]) -> None:
        n = len(vrs)
        conv = [v.encode() for v in vals] if typ == "s" else vals
        values = (ARRAY_TYPES[typ] * max(n, 1))(*conv)
        self.call(f"fmi2Set{TYPE_NAMES[typ]}", C.c_void_p(self.c), (VR * max(n, 1))(*vrs),
                  C.c_size_t(n), values, vrs=vrs, typ=typ, vals=vals)

    def op_nullarg(self, fn: str) -> None:
        """fn with a NULL where it needs a pointer (nvr = 1)."""
        c = C.c_void_p(self.c)
        one = (VR * 1)(1)
        buf = (C.c_double * 1)()
        if fn in ("getr", "geti", "getb", "gets", "setr", "seti", "setb", "sets"):
            prefix = "fmi2Get" if fn[0] == "g" else "fmi2Set"
            self.call(prefix + TYPE_NAMES[fn[3]], c, None, C.c_size_t(1), None)
        elif fn == "vr":
            self.call("fmi2GetReal", c, None, C.c_size_t(1), buf)
        elif fn == "getstate":
            self.call("fmi2GetFMUstate", c, None)
        elif fn == "setstate":
            self.call("fmi2SetFMUstate", c, None)
        elif fn == "statesize":
            self.call("fmi2SerializedFMUstateSize", c, None, C.byref(C.c_size_t()))
        elif fn == "serialize":
            self.call("fmi2SerializeFMUstate", c, None, None, C.c_size_t(8))
        elif fn == "deserialize":
            self.call("fmi2DeSerializeFMUstate", c, None, C.c_size_t(8), C.byref(C.c_void_p()))
        elif fn == "realstatus":
            self.call("fmi2GetRealStatus", c, 2, None)
        elif fn == "debug":
            self.call("fmi2SetDebugLogging", c, 1, C.c_size_t(1), None)
        elif fn == "inder":
            self.call("fmi2SetRealInputDerivatives", c, one, C.c_size_t(1), None, buf)
        else:
            raise ValueError(f"unknown nullarg {fn}")

    def op_step(self, kind: str, t: float, h: float, no_set_prior: bool) -> None:
        t_call = self.t + t if kind == "cur" else t
        st = self.call("fmi2DoStep", C.c_void_p(self.c), C.c_double(t_call), C.c_double(h),
                       int(no_set_prior), t=t_call, h=h)
        if st <= 1:
            self.t = t_call + h

    def op_getstate(self, slot: int, reuse: bool) -> None:
        p = self.slots.get(slot) if reuse else None
        if not reuse and self.slots.get(slot):
            self.op_freestate(slot)         # replaced: free the old one first
        ptr = C.c_void_p(p.value if p else None)
        st = self.call("fmi2GetFMUstate", C.c_void_p(self.c), C.byref(ptr), slot=slot,
                       reused=bool(p))
        if st <= 1 and ptr.value:
            if p and p.value != ptr.value:
                self.record(moved=True)
            self.slots[slot] = ptr
            self.slot_time[slot] = self.t

    def op_setstate(self, slot: int) -> None:
        p = self.slots.get(slot)
        st = self.call("fmi2SetFMUstate", C.c_void_p(self.c), p if p else None, slot=slot,
                       null=not p)
        if st <= 1 and p:
            self.t = self.slot_time[slot]

    def op_freestate(self, slot: int) -> None:
        p = self.slots.get(slot) or C.c_void_p()
        self.call("fmi2FreeFMUstate", C.c_void_p(self.c), C.byref(p), slot=slot,
                  null=not p.value)
        self.record(freed=not p.value)
        if not p.value:
            self.slots.pop(slot, None)

    def op_serialize(self, slot: int, blob: int, delta: int) -> None:
        p = self.slots.get(slot)
        size = C.c_size_t(0)
        st = self.call("fmi2SerializedFMUstateSize", C.c_void_p(self.c), p if p else None,
                       C.byref(size), slot=slot, null=not p)
        if st > 1 or not p:
            return
        self.record(out=[size.value])
        n = max(int(size.value) + delta, 0)
        buf = C.create_string_buffer(n + 64)     # room beyond n: a write past it is caught
        st = self.call("fmi2SerializeFMUstate", C.c_void_p(self.c), p, buf, C.c_size_t(n),
                       slot=slot, blob=blob, size=n)
        if st <= 1:
            self.blobs[blob] = (buf.raw[:n], self.slot_time.get(slot, self.t))

    def op_deserialize(self, blob: int, slot: int, edits: list[list[Any]], delta: int,
                       reuse: bool) -> None:
        if blob not in self.blobs:
            self.calls.append({"op": self.op, "fn": "skip", "st": None, "log": []})
            return
        data, t_saved = self.blobs[blob]
        raw = bytearray(data)
        for kind, pos, value in edits:
            width = {"byte": 1, "i32": 4, "f64": 8}[kind]
            if len(raw) < width:
                continue
            if kind == "byte":
                raw[pos % len(raw)] = value & 0xFF
            else:
                off = 4 * (pos % ((len(raw) - width) // 4 + 1))
                raw[off:off + width] = struct.pack("<i" if kind == "i32" else "<d", value)
        raw = raw[:len(raw) + delta] if delta < 0 else raw + bytes(delta)
        p = self.slots.get(slot) if reuse else None
        if not reuse and self.slots.get(slot):
            self.op_freestate(slot)
        ptr = C.c_void_p(p.value if p else None)
        src = (C.c_char * max(len(raw), 1)).from_buffer_copy(bytes(raw) or b"\0")
        st = self.call("fmi2DeSerializeFMUstate", C.c_void_p(self.c), src,
                       C.c_size_t(len(raw)), C.byref(ptr), slot=slot, blob=blob,
                       reused=bool(p))
        if st <= 1 and ptr.value:
            self.slots[slot] = ptr
            self.slot_time[slot] = t_saved

    def op_peek(self, blob: int) -> None:
        """The bytes of a serialised state (hex), for tests of the state layouts."""
        data = self.blobs.get(blob, (b"", 0.0))[0]
        self.calls.append({"op": self.op, "fn": "peek", "st": None, "log": [],
                           "out": [data.hex()]})

    def op_status(self, which: str, kind: int) -> None:
        value = STATUS_KINDS[which]()
        fn = "fmi2Get" + ("Status" if which == "status" else which.capitalize() + "Status")
        self.call(fn, C.c_void_p(self.c), kind, C.byref(value), kind=kind)
        v = value.value
        self.record(out=[_text(v) if which == "string" else v])

    def op_debug(self, on: bool, cats: list[str] | None) -> None:
        names = cats or []
        arr = (C.c_char_p * max(len(names), 1))(*[s.encode() for s in names])
        self.call("fmi2SetDebugLogging", C.c_void_p(self.c), int(on), C.c_size_t(len(names)),
                  arr, cats=cats)

    def op_inder(self, vrs: list[int], orders: list[int], vals: list[float]) -> None:
        n = len(vrs)
        self.call("fmi2SetRealInputDerivatives", C.c_void_p(self.c), (VR * max(n, 1))(*vrs),
                  C.c_size_t(n), (C.c_int * max(n, 1))(*orders),
                  (C.c_double * max(n, 1))(*vals), vrs=vrs, vals=vals)

    def op_outder(self, vrs: list[int], orders: list[int]) -> None:
        n = len(vrs)
        out = (C.c_double * max(n, 1))()
        self.call("fmi2GetRealOutputDerivatives", C.c_void_p(self.c), (VR * max(n, 1))(*vrs),
                  C.c_size_t(n), (C.c_int * max(n, 1))(*orders), out, vrs=vrs)
        self.record(out=[out[k] for k in range(n)])

    def op_dirder(self, unknowns: list[int], knowns: list[int]) -> None:
        nu, nk = len(unknowns), len(knowns)
        dv = (C.c_double * max(nk, 1))(*([1.0] * nk))
        out = (C.c_double * max(nu, 1))()
        self.call("fmi2GetDirectionalDerivative", C.c_void_p(self.c),
                  (VR * max(nu, 1))(*unknowns), C.c_size_t(nu), (VR * max(nk, 1))(*knowns),
                  C.c_size_t(nk), dv, out)
        self.record(out=[out[k] for k in range(nu)])

    def op_me(self, fn: str) -> None:
        """A Model Exchange function, if the binary exports it, on this (CS) instance."""
        if not hasattr(self.lib, fn):
            self.calls.append({"op": self.op, "fn": "skip", "st": None, "log": []})
            return
        c = C.c_void_p(self.c)
        x = (C.c_double * 8)()
        flags = (C.c_int * 2)()
        args: dict[str, tuple[Any, ...]] = {
            "fmi2NewDiscreteStates": (C.byref(EventInfo()),),
            "fmi2CompletedIntegratorStep": (1, C.byref(flags, 0), C.byref(flags, 4)),
            "fmi2SetTime": (C.c_double(0.0),),
        }
        # the record of a SetTime carries its time, as op_mex's does (the model checks it)
        extra = {"t": 0.0} if fn == "fmi2SetTime" else {}
        self.call(fn, c, *args.get(fn, () if fn in ME_FUNCTIONS[:3] else (x, C.c_size_t(1))),
                  **extra)


    def op_mex(self, fn: str, n: int, vals: list[float]) -> None:
        """A Model Exchange function called as an importer would: the arrays of length n
        (the FMU's nx or ni, or a wrong length), vals the states to set (SetContinuousStates,
        padded with zeros) or [time] (SetTime)."""
        c = C.c_void_p(self.c)
        if fn == "fmi2SetTime":
            t = float(vals[0]) if vals else self.t
            if self.call(fn, c, C.c_double(t), t=t) <= 1:
                self.t = t
        elif fn == "fmi2NewDiscreteStates":
            info = EventInfo()
            self.call(fn, c, C.byref(info))
            self.record(out=[info.newDiscreteStatesNeeded, info.terminateSimulation,
                             info.nominalsOfContinuousStatesChanged,
                             info.valuesOfContinuousStatesChanged, info.nextEventTimeDefined])
        elif fn == "fmi2CompletedIntegratorStep":
            flags = (C.c_int * 2)(7, 7)
            self.call(fn, c, 1, C.byref(flags, 0), C.byref(flags, 4))
            self.record(out=[flags[0], flags[1]])
        elif fn in ("fmi2EnterEventMode", "fmi2EnterContinuousTimeMode"):
            self.call(fn, c)
        else:
            vals = list(vals[:max(n, 0)]) + [0.0] * max(n - len(vals), 0)
            arr = (C.c_double * max(n, 1))(*vals)
            self.call(fn, c, arr, C.c_size_t(n), n=n,
                      **({"vals": vals} if fn == "fmi2SetContinuousStates" else {}))
            if fn != "fmi2SetContinuousStates":
                self.record(out=[arr[k] for k in range(n)])


def main() -> int:
    lib = C.CDLL(os.path.abspath(sys.argv[1]))
    guid = sys.argv[2]
    out = sys.stdout
    for line in iter(sys.stdin.readline, ""):
        if not line.strip():
            continue
        ops = json.loads(line)["ops"]
        calls = Host(lib, guid).run(ops)
        out.write(json.dumps({"calls": calls}) + "\n")
        out.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
