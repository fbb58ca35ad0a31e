within ContinuumArm.Interfaces;
connector LengthOutput = output Real(unit="m", quantity="Length") "length output"
  annotation(Documentation(info="<html><p>A <a href=\"modelica://ContinuumArm.Interfaces.RealOutput\">RealOutput</a> in m (Length).</p></html>"));
