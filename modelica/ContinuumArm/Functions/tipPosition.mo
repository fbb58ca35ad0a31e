within ContinuumArm.Functions;
function tipPosition "Tip position in the base frame (arm_pose at xi = 1)"
  input Real p[:] "packed parameters (ArmParameters.packed)";
  input Real q[3](each unit="m") "actuator extensions l";
  output Real p_tip[3](each unit="m") "tip position (x, y, z)";
protected
  Integer status;
algorithm
  (p_tip, status) := Internal.tip(p, q);
  assert(status == 0, "ContinuumArm.Functions.tipPosition: " + statusMessage(status));
  annotation(Documentation(info="<html><p>The centre of the top plate in the base frame (z up
along the straight section).</p></html>"));
end tipPosition;
