within ContinuumArm.Interfaces;
connector RealOutput = output Real "\"Real\" output signal"
  annotation(Documentation(info="<html><p>A causal Real signal connector, structurally the same as <code>Modelica.Blocks.Interfaces.RealOutput</code>.</p></html>"));
