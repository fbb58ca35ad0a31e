within ContinuumArm.Functions;
function energy "Kinetic and potential energy (arm_energy_of)"
  input Real p[:] "packed parameters (ArmParameters.packed)";
  input Real q[3](each unit="m") "actuator extensions l";
  input Real qdot[3](each unit="m/s") "extension rates";
  output Real y[2](each unit="J") "E_kin, E_pot";
protected
  Integer status;
algorithm
  (y, status) := Internal.energy(p, q, qdot);
  assert(status == 0, "ContinuumArm.Functions.energy: " + statusMessage(status));
  annotation(Documentation(info="<html><p><code>E_pot</code> is gravity and buoyancy, bending
and the actuators' elastic energy (the integral of the elastic force from l = 0).</p></html>"));
end energy;
