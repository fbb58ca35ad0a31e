within ContinuumArm.Interfaces;
connector LengthInput = input Real(unit="m", quantity="Length") "length input"
  annotation(Documentation(info="<html><p>A <a href=\"modelica://ContinuumArm.Interfaces.RealInput\">RealInput</a> in m (Length).</p></html>"));
