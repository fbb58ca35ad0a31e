within ContinuumArm.Interfaces;
connector RealInput = input Real "\"Real\" input signal"
  annotation(Documentation(info="<html><p>A causal Real signal connector, structurally the same as <code>Modelica.Blocks.Interfaces.RealInput</code>.</p></html>"));
