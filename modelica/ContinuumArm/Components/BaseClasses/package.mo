within ContinuumArm.Components;
package BaseClasses "Parts of the components"
  annotation(Documentation(info="<html><p><a href=\"modelica://ContinuumArm.Components.BaseClasses.ArmParameters\">ArmParameters</a>
is generated from the C core's parameter table (fmu_src/modelica/gen_modelica.c): do not
edit it by hand.</p></html>"));
end BaseClasses;
