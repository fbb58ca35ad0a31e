within ContinuumArm.Examples;
model Fig7 "Fig. 7: closed-loop step of r1 to 0.031 m at 0.2 s, in water"
  Controllers.JointPID pid(Kp=2e4, Ki=4e4, Kd=1e2, u_min=0.0, u_max=50.0, T_f=1e-5,
    anti_windup=false)
    "the scene's gains; T_f of the scene's communication step";
  Components.Section arm(d=15.0, in_water=true) "Table I, in water";
equation
  pid.r = {if time >= 0.2 then 0.031 else 0.0, 0.0, 0.0};
  connect(arm.l, pid.y);
  connect(pid.u, arm.tau_e);
  annotation(experiment(StartTime=0.0, StopTime=1.0, Interval=1e-4, Tolerance=1e-6),
    Documentation(info="<html><p>The closed-loop step of the paper's Fig. 7 as the scene
scenarios/fig7.toml runs it: the reference of actuator 1 steps to 0.031 m at 0.2 s, the
PID (Kp 2e4, Ki 4e4, Kd 1e2, u in [0, 50] N) drives the section (Table I, d = 15 N s/m,
in water). The scene's sampled PID differentiates over its 1e-5 s communication step
(T_f = 0); in continuous time the derivative needs its filter, here with the time
constant of that step. Plot <code>arm.l</code>, <code>arm.phi</code> and
<code>pid.u</code>.</p></html>"));
end Fig7;
