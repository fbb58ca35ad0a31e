within ContinuumArm;
package Components "Arm sections"
  annotation(Documentation(info="<html><p><a href=\"modelica://ContinuumArm.Components.Section\">Section</a>:
one variable-length section, its dynamics from the C core.</p></html>"));
end Components;
