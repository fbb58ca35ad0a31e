within ContinuumArm.Functions;
function checkParameters "Status of a packed parameter vector (arm_params_validate)"
  input Real p[:] "packed parameters (ArmParameters.packed)";
  output Integer status "0 if valid; the number of invalid values; -1 wrong size";
algorithm
  status := Internal.check(p);
  annotation(Documentation(info="<html><p>The C core's validation of the parameters: each
table range, then the checks between parameters. Section asserts on it at initialisation,
with <a href=\"modelica://ContinuumArm.Functions.statusMessage\">statusMessage</a>.</p></html>"));
end checkParameters;
