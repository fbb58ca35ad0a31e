within ContinuumArm.Interfaces;
connector ForceInput = input Real(unit="N", quantity="Force") "force input"
  annotation(Documentation(info="<html><p>A <a href=\"modelica://ContinuumArm.Interfaces.RealInput\">RealInput</a> in N (Force).</p></html>"));
