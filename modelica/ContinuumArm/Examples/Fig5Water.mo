within ContinuumArm.Examples;
model Fig5Water "Fig. 5: open-loop step in water (d = 15 N s/m)"
  Components.Section arm(d=15.0, in_water=true) "Table I, in water";
equation
  arm.tau_e = {if time >= 0.2 then 25.0 else 0.0, 0.0, 0.0};
  annotation(experiment(StartTime=0.0, StopTime=1.0, Interval=1e-3, Tolerance=1e-6),
    Documentation(info="<html><p>The open-loop step of the paper's Fig. 5 as the scene
scenarios/fig5_water.toml runs it: <code>tau_e = (25, 0, 0) N</code> from
<code>t = 0.2 s</code> (the step has its new value at 0.2 s), Table I with
<code>d = 15 N s/m</code>, in water. Plot <code>arm.l</code> and <code>arm.phi</code>.</p></html>"));
end Fig5Water;
