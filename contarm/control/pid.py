"""The sampled joint-space PID law of docs/model.md sections 7 and 9, in Python.

This is the same law, operation for operation, as the JointPID FMU (``fmu_src/pid/pid_law.c``),
so that a scene can swap the FMU for this class and get the same trajectory to round-off.

The law, per channel i (three channels), for a co-simulation with communication points t_k and
steps h_k = t_{k+1} - t_k; the inputs r, y are sampled at t_k and *held* over [t_k, t_{k+1})
(zero-order hold: this is what an FMI 2.0 slave sees when no input derivatives are set):

- error ``e_k = r_k - y_k``; derivative signal ``v_k = e_k`` or, with
  ``derivative_on_measurement``, ``v_k = -y_k``;
- integral state ``I`` (integral of e): exact for the held input, ``I_{k+1} = I_k + h_k*e_k``
  (the paper's eq. 23: a plain integral). With ``anti_windup`` (off by default) the integral
  stops while the output is saturated outward (conditional integration): no integration when
  ``u_raw_k > u_max`` and ``Ki*e_k > 0``, or ``u_raw_k < u_min`` and ``Ki*e_k < 0``;
- derivative term ``D_k``:
  - ``T_f == 0``: backward difference over the last communication step,
    ``D_k = Kd*(v_k - v_{k-1})/h_{k-1}``;
  - ``T_f > 0``: the first-order filter ``Kd*s/(T_f*s + 1)`` written as
    ``D = Kd/T_f*(v - x)``, ``dx/dt = (v - x)/T_f``, with x integrated exactly for the held
    input: ``x_{k+1} = v_k + (x_k - v_k)*exp(-h_k/T_f)``;
  - before the first step D is 0 (``v_{-1} = v_0``, ``x_0 = v_0``): no derivative kick at t0;
- output with direct feedthrough: ``u_raw_k = Kp*e_k + Ki*I_k + D_k``,
  ``u_k = min(max(u_raw_k, u_min), u_max)``.

Every one of these values is finite or the call raises ValueError, as the FMU answers
fmi2Error: a NaN never becomes a clamp value and an overflowing integral never latches; the
parameters also need a finite filter gain ``Kd/T_f``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from typing import Collection

from .pid_params_table import PID_PARAM_ROWS, PIDParamsFields

__all__ = ["N_CHANNELS", "PID_PARAM_ROWS", "JointPID", "PIDParams"]

N_CHANNELS = 3


class PIDParams(PIDParamsFields):
    """Parameters of the JointPID FMU (names of docs/model.md section 9): the fields, types and
    defaults are the rows of the C law's table (fmu_src/pid/pid_params_table.h, through the
    generated pid_params_table module)."""

    def as_dict(self) -> dict[str, float | bool]:
        """{name: value} of every parameter (the FMU's parameter names)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    def validate(self) -> list[str]:
        """Messages naming each invalid value (empty when valid); the FMU's rules: the
        table's ranges, then u_min <= u_max."""
        msgs: list[str] = []
        for row in PID_PARAM_ROWS:
            v = getattr(self, row.name)
            reason = row.problem(float(v))
            if reason is not None:
                msgs.append(f"{row.name} = {v}: {reason}")
        if math.isfinite(self.u_min) and math.isfinite(self.u_max) and not self.u_min <= self.u_max:
            msgs.append(f"u_min = {self.u_min}: must be <= u_max = {self.u_max}")
        if math.isfinite(self.Kd) and self.T_f > 0.0 and not math.isfinite(self.Kd / self.T_f):
            msgs.append(f"T_f = {self.T_f}: the filter gain Kd/T_f = {self.Kd / self.T_f} "
                        "is not finite")
        return msgs


@dataclass
class JointPID:
    """Three-channel sampled PID with the FMU's calling pattern.

    ``set_inputs(r, y)`` then ``outputs()`` (direct feedthrough) then ``do_step(h)``.
    """

    params: PIDParams = field(default_factory=PIDParams)
    r: list[float] = field(default_factory=lambda: [0.0] * N_CHANNELS)
    y: list[float] = field(default_factory=lambda: [0.0] * N_CHANNELS)
    integral: list[float] = field(default_factory=lambda: [0.0] * N_CHANNELS)
    v_prev: list[float] = field(default_factory=lambda: [0.0] * N_CHANNELS)
    x_filt: list[float] = field(default_factory=lambda: [0.0] * N_CHANNELS)
    h_prev: float = 0.0
    started: bool = False
    time: float = 0.0

    def __post_init__(self) -> None:
        msgs = self.params.validate()
        if msgs:
            raise ValueError("JointPID: " + "; ".join(msgs))

    def set_inputs(self, r: Collection[float], y: Collection[float]) -> None:
        if len(r) != N_CHANNELS or len(y) != N_CHANNELS:
            raise ValueError("JointPID: r and y need 3 values each")
        for v in (*r, *y):
            if not math.isfinite(v):
                raise ValueError(f"JointPID: input {v} is not finite")
        self.r = [float(v) for v in r]
        self.y = [float(v) for v in y]

    def _channel(self, i: int) -> tuple[float, float, float]:
        """(e, v, u_raw) of channel i at the current inputs and state; ValueError if a term
        is not finite (the FMU's fmi2Error: no NaN or overflow becomes a clamp value)."""
        p = self.params
        e = self.r[i] - self.y[i]
        v = -self.y[i] if p.derivative_on_measurement else e
        if not self.started:
            d = 0.0
        elif p.T_f > 0.0:
            d = p.Kd / p.T_f * (v - self.x_filt[i])
        else:
            d = p.Kd * (v - self.v_prev[i]) / self.h_prev
        kp_e, ki_i = p.Kp * e, p.Ki * self.integral[i]
        u_raw = kp_e + ki_i + d
        if not all(math.isfinite(x) for x in (e, kp_e, ki_i, d, u_raw)):
            raise ValueError(f"JointPID: channel {i + 1}: e = {e:g}, Kp*e = {kp_e:g}, "
                             f"Ki*I = {ki_i:g}, D = {d:g}, u_raw = {u_raw:g}: not finite")
        return e, v, u_raw

    def outputs(self) -> list[float]:
        p = self.params
        out = []
        for i in range(N_CHANNELS):
            u_raw = self._channel(i)[2]
            out.append(min(max(u_raw, p.u_min), p.u_max))
        return out

    def do_step(self, h: float) -> None:
        """Advances the state over h; ValueError (the state unchanged) if a term or the new
        state is not finite, as the FMU's doStep fails."""
        if not (h > 0.0 and math.isfinite(h)):
            raise ValueError(f"JointPID: step size {h} must be positive and finite")
        p = self.params
        integral, x_filt, v_prev = list(self.integral), list(self.x_filt), list(self.v_prev)
        for i in range(N_CHANNELS):
            e, v, u_raw = self._channel(i)
            windup = p.anti_windup and ((u_raw > p.u_max and p.Ki * e > 0.0)
                                        or (u_raw < p.u_min and p.Ki * e < 0.0))
            if not windup:
                integral[i] += h * e
            if p.T_f > 0.0:
                x0 = self.x_filt[i] if self.started else v
                x_filt[i] = v + (x0 - v) * math.exp(-h / p.T_f)
            v_prev[i] = v
            if not all(math.isfinite(x) for x in (integral[i], x_filt[i], p.Ki * integral[i])):
                raise ValueError(f"JointPID: channel {i + 1}: the state after the step "
                                 f"(integral = {integral[i]:g}, x_filt = {x_filt[i]:g}) "
                                 "is not finite")
        self.integral, self.x_filt, self.v_prev = integral, x_filt, v_prev
        self.h_prev = h
        self.started = True
        self.time += h
