within ContinuumArm;
package Interfaces "Signal connectors"
  annotation(Documentation(info="<html>
<p>Causal Real signal connectors, declared as Modelica.Blocks.Interfaces declares its own
(<code>connector RealInput = input Real</code>): connectors of the same structure connect,
so a source or sensor block of the Modelica Standard Library connects to these directly,
while this library loads in a tool (or a checker) that has no Standard Library. The
physical ones only add a unit and a quantity.</p>
</html>"));
end Interfaces;
