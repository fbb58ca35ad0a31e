within ContinuumArm.Functions;
function qddot "Actuator accelerations of one section (arm_qddot of the C core)"
  input Real p[:] "packed parameters (ArmParameters.packed)";
  input Real q[3](each unit="m") "actuator extensions l";
  input Real qdot[3](each unit="m/s") "extension rates";
  input Real tau[3](each unit="N") "actuator forces";
  output Real a[3](each unit="m/s2") "accelerations";
protected
  Integer status;
algorithm
  (a, status) := Internal.qddot(p, q, qdot, tau);
  assert(status == 0, "ContinuumArm.Functions.qddot: " + statusMessage(status));
  annotation(Documentation(info="<html><p>Solves <code>M(q) a = tau + tau_D(q, qdot) - C(q, qdot) qdot
- D_F qdot - G(q)</code> (mass matrix with added mass if on, Coriolis, damping, gravity, buoyancy,
bending and actuator elasticity, fluid drag and lift in water): the equation of motion of
docs/model.md in the contarm repository.</p></html>"));
end qddot;
