within ContinuumArm;
package Functions "The C core's functions of one section"
  annotation(Documentation(info="<html>
<p>Each function calls the C core through one
<a href=\"modelica://ContinuumArm.Functions.Internal\">external \"C\" function</a> and
asserts on the status it returns (the C code has no ModelicaError outside a Modelica tool,
so it reports through its result, see <code>Resources/Include/contarm_modelica.h</code>).
<code>p</code> is the packed parameter vector of
<a href=\"modelica://ContinuumArm.Components.BaseClasses.ArmParameters\">ArmParameters</a>;
the C side builds the core's model from it on its stack at each call: the functions are
pure, no state is kept between calls, and an instance needs no ExternalObject.</p>
</html>"));
end Functions;
