within ContinuumArm.Components;
model Section "One variable-length continuum arm section: actuator forces in, lengths and shape out (C core)"
  extends BaseClasses.ArmParameters;
  parameter Real l_start[3](each unit="m", each quantity="Length") = {0.0, 0.0, 0.0}
    "extension of each actuator at the start";
  parameter Real ldot_start[3](each unit="m/s", each quantity="Velocity") = {0.0, 0.0, 0.0}
    "extension rate of each actuator at the start";
  Interfaces.ForceInput tau_e[3] "force of each actuator (pressure force)";
  Interfaces.LengthOutput l[3](start=l_start, each fixed=true) "extension of each actuator";
  Interfaces.RealOutput ldot[3](start=ldot_start, each fixed=true, each unit="m/s",
    each quantity="Velocity") "extension rate of each actuator";
  Interfaces.RealOutput phi(unit="rad", quantity="Angle") "bending angle (>= 0)";
  Interfaces.RealOutput theta(unit="rad", quantity="Angle") "bending-plane angle (0 when straight)";
  Interfaces.LengthOutput s "neutral-axis length";
  Interfaces.LengthOutput p_tip[3] "tip position (base frame: x, y, z)";
  Interfaces.LengthOutput p_end[3] "centre of the end plate (base frame: x, y, z; equals p_tip)";
  Interfaces.RealOutput E_kin(unit="J", quantity="Energy") "kinetic energy";
  Interfaces.RealOutput E_pot(unit="J", quantity="Energy")
    "potential energy: gravity and buoyancy, bending, elastic";
equation
  assert(Functions.checkParameters(packed) == 0,
    "ContinuumArm.Components.Section: " + Functions.statusMessage(Functions.checkParameters(packed)));
  der(l) = ldot;
  der(ldot) = Functions.qddot(packed, l, ldot, tau_e);
  {s, phi, theta} = Functions.shape(packed, l);
  p_tip = Functions.tipPosition(packed, l);
  p_end = p_tip;
  {E_kin, E_pot} = Functions.energy(packed, l, ldot);
  annotation(Documentation(info="<html>
<p>The joint space is <code>q = l</code>, the extensions of the three actuators from their
length <code>L0</code>; the state is <code>(l, ldot)</code> and the equation of motion</p>
<pre>  M(l) der(ldot) + C(l, ldot) ldot + D_F ldot + G(l) = tau_e + tau_D(l, ldot)</pre>
<p>is solved for <code>der(ldot)</code> by the C core
(<a href=\"modelica://ContinuumArm.Functions.qddot\">Functions.qddot</a>); the outputs are
the core's shape, tip position (and <code>p_end</code>, the end plate's centre: the
same point, as in the FMU) and energies. The parameters, with their names, units,
defaults (Table I of the paper, in air) and ranges, are those of the core's table
(<a href=\"modelica://ContinuumArm.Components.BaseClasses.ArmParameters\">ArmParameters</a>),
the same as the ContinuumArm FMU's; <code>l_start</code> and <code>ldot_start</code> are the
start state, as in the FMU. The solver settings of the FMU (solver, rtol, ...) have no
counterpart: the tool's solver integrates.</p>
<p>Invalid parameters stop the simulation at initialisation with the number of invalid
values; a state where an actuator has no length (<code>L0 + l &lt;= 0</code>) stops it
with that message (a tool may first retry with a smaller step).</p>
<p>The actuator limits (<code>l_min</code>, <code>l_max</code>) switch the elastic law at
<code>l = l_min, l_max</code>; inside the C function, so a tool sees no event there (the
continuous law is continuous in value; the paper's law is not: prefer
<code>limit_law = continuous</code> with a variable-step solver).</p>
</html>"));
end Section;
