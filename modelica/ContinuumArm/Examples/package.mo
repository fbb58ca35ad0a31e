within ContinuumArm;
package Examples "The paper's scenes and the PID on driven inputs"
  annotation(Documentation(info="<html><p>Fig5Water and Fig7 are the scenes
scenarios/fig5_water.toml and scenarios/fig7.toml of the contarm repository (the same
parameters, inputs and times); they need the C core (Resources/Library).
JointPIDDriven is plain Modelica.</p></html>"));
end Examples;
