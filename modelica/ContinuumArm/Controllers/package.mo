within ContinuumArm;
package Controllers "Controllers of the actuators"
  annotation(Documentation(info="<html><p><a href=\"modelica://ContinuumArm.Controllers.JointPID\">JointPID</a>:
the joint-space PID in plain Modelica.</p></html>"));
end Controllers;
