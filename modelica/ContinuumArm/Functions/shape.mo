within ContinuumArm.Functions;
function shape "Neutral-axis length, bending angle and bending-plane angle (arm_shape_of)"
  input Real p[:] "packed parameters (ArmParameters.packed)";
  input Real q[3](each unit="m") "actuator extensions l";
  output Real y[3] "s [m], phi [rad], theta [rad]";
protected
  Integer status;
algorithm
  (y, status) := Internal.shape(p, q);
  assert(status == 0, "ContinuumArm.Functions.shape: " + statusMessage(status));
  annotation(Documentation(info="<html><p>The curve parameters of the section:
<code>s</code> the neutral-axis length, <code>phi &gt;= 0</code> the bending angle,
<code>theta</code> in (-pi, pi] the bending-plane angle (0 when straight).</p></html>"));
end shape;
