within ContinuumArm.Interfaces;
connector ForceOutput = output Real(unit="N", quantity="Force") "force output"
  annotation(Documentation(info="<html><p>A <a href=\"modelica://ContinuumArm.Interfaces.RealOutput\">RealOutput</a> in N (Force).</p></html>"));
