within ContinuumArm.Controllers;
block JointPID "Three-channel joint PID in continuous time (eq. 23): filtered derivative, output clamp, optional anti-windup"
  parameter Real Kp(unit="N/m", quantity="TranslationalSpringConstant", min=0.0) = 2e4
    "proportional gain";
  parameter Real Ki(unit="N/(m.s)", min=0.0) = 4e4 "integral gain";
  parameter Real Kd(unit="N.s/m", quantity="TranslationalDampingConstant", min=0.0) = 1e2
    "derivative gain";
  parameter Real u_min(unit="N", quantity="Force") = 0.0 "lower output bound";
  parameter Real u_max(unit="N", quantity="Force") = 50.0 "upper output bound";
  parameter Real T_f(unit="s", quantity="Time", min=0.0) = 1e-4
    "derivative filter time constant (> 0)";
  parameter Boolean derivative_on_measurement = false
    "derivative acts on -y instead of the error";
  parameter Boolean anti_windup = false
    "integral frozen while the output is clamped outward (false: the plain integral of eq. 23)";
  Interfaces.LengthInput r[3] "reference of each actuator extension";
  Interfaces.LengthInput y[3] "measured actuator extension";
  Interfaces.ForceOutput u[3] "actuator force";
  Real e[3](each unit="m") "error r - y";
  Real v[3](each unit="m") "derivative signal: e, or -y";
  Real x[3](each unit="m") "derivative filter state";
  Real I[3](each unit="m.s", each start=0.0, each fixed=true) "integral of e";
  Real D[3](each unit="N") "derivative term";
  Real u_raw[3](each unit="N") "output before the clamp";
  Boolean windup[3] "anti_windup and saturated outward: the integral stops";
initial equation
  x = v "no derivative kick at the start";
equation
  assert(Kp >= 0 and Ki >= 0 and Kd >= 0, "ContinuumArm.Controllers.JointPID: the gains must be >= 0");
  assert(u_min <= u_max, "ContinuumArm.Controllers.JointPID: u_min must be <= u_max");
  assert(T_f > 0, "ContinuumArm.Controllers.JointPID: T_f must be > 0 (a derivative of an input needs its filter in continuous time)");
  e = r - y;
  v = if derivative_on_measurement then -y else e;
  der(x) = (v - x) / T_f;
  D = Kd / T_f * (v - x);
  u_raw = Kp * e + Ki * I + D;
  for i in 1:3 loop
    windup[i] = anti_windup and ((u_raw[i] > u_max and Ki * e[i] > 0) or (u_raw[i] < u_min and Ki * e[i] < 0));
    der(I[i]) = if windup[i] then 0.0 else e[i];
    u[i] = min(max(u_raw[i], u_min), u_max);
  end for;
  annotation(Documentation(info="<html>
<p>The law of the JointPID FMU (fmu_src/pid/pid_law.h, docs/model.md sections 7 and 9 in
the contarm repository) in continuous time, per channel:</p>
<pre>  e = r - y;   v = if derivative_on_measurement then -y else e
  D = Kd/T_f (v - x),   der(x) = (v - x)/T_f,   x(0) = v(0)   (Kd s/(T_f s + 1) on v)
  u_raw = Kp e + Ki I + D;   u = min(max(u_raw, u_min), u_max)
  der(I) = e   (the paper's plain integral), except with anti_windup = true:
           0 while saturated outward (u_raw &gt; u_max and Ki e &gt; 0, or
           u_raw &lt; u_min and Ki e &lt; 0)</pre>
<p>The FMU samples: it holds r and y over each communication step, integrates I by
<code>h e</code> (or not, by the same rule) and the filter exactly; as the step goes to zero
its output tends to this block's (a test shows both, and an independent integration of the
equations above, agree). The FMU's <code>T_f = 0</code> (a backward difference over the last
step) has no continuous-time counterpart: an ideal derivative of an input is not a
state-space system, so here <code>T_f</code> must be &gt; 0; a T_f of the order of the
FMU's communication step gives its behaviour.</p>
<p>Parameters, names and units as in the FMU; the defaults are the FMU's except
<code>T_f</code>.</p>
</html>"));
end JointPID;
