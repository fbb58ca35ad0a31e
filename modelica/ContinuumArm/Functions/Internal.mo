within ContinuumArm.Functions;
package Internal "The external \"C\" functions: the entry points of contarm_modelica.h"
  pure function qddot "contarm_mo_qddot"
    input Real p[:] "packed parameters";
    input Real q[3] "actuator extensions [m]";
    input Real qdot[3] "extension rates [m/s]";
    input Real tau[3] "actuator forces [N]";
    output Real a[3] "accelerations [m/s2] (NaN on failure)";
    output Integer status "0, or the failure (contarm_modelica.h)";
  external "C" status = contarm_mo_qddot(p, size(p, 1), q, qdot, tau, a)
    annotation(Library="contarm_modelica", Include="#include \"contarm_modelica.h\"",
      IncludeDirectory="modelica://ContinuumArm/Resources/Include",
      LibraryDirectory="modelica://ContinuumArm/Resources/Library");
    annotation(Documentation(info="<html><p>See <a href=\"modelica://ContinuumArm.Functions.qddot\">Functions.qddot</a>.</p></html>"));
  end qddot;

  pure function shape "contarm_mo_shape"
    input Real p[:] "packed parameters";
    input Real q[3] "actuator extensions [m]";
    output Real y[3] "s [m], phi [rad], theta [rad] (NaN on failure)";
    output Integer status "0, or the failure (contarm_modelica.h)";
  external "C" status = contarm_mo_shape(p, size(p, 1), q, y)
    annotation(Library="contarm_modelica", Include="#include \"contarm_modelica.h\"",
      IncludeDirectory="modelica://ContinuumArm/Resources/Include",
      LibraryDirectory="modelica://ContinuumArm/Resources/Library");
    annotation(Documentation(info="<html><p>See <a href=\"modelica://ContinuumArm.Functions.shape\">Functions.shape</a>.</p></html>"));
  end shape;

  pure function tip "contarm_mo_tip"
    input Real p[:] "packed parameters";
    input Real q[3] "actuator extensions [m]";
    output Real y[3] "tip position [m] (NaN on failure)";
    output Integer status "0, or the failure (contarm_modelica.h)";
  external "C" status = contarm_mo_tip(p, size(p, 1), q, y)
    annotation(Library="contarm_modelica", Include="#include \"contarm_modelica.h\"",
      IncludeDirectory="modelica://ContinuumArm/Resources/Include",
      LibraryDirectory="modelica://ContinuumArm/Resources/Library");
    annotation(Documentation(info="<html><p>See <a href=\"modelica://ContinuumArm.Functions.tipPosition\">Functions.tipPosition</a>.</p></html>"));
  end tip;

  pure function energy "contarm_mo_energy"
    input Real p[:] "packed parameters";
    input Real q[3] "actuator extensions [m]";
    input Real qdot[3] "extension rates [m/s]";
    output Real y[2] "E_kin, E_pot [J] (NaN on failure)";
    output Integer status "0, or the failure (contarm_modelica.h)";
  external "C" status = contarm_mo_energy(p, size(p, 1), q, qdot, y)
    annotation(Library="contarm_modelica", Include="#include \"contarm_modelica.h\"",
      IncludeDirectory="modelica://ContinuumArm/Resources/Include",
      LibraryDirectory="modelica://ContinuumArm/Resources/Library");
    annotation(Documentation(info="<html><p>See <a href=\"modelica://ContinuumArm.Functions.energy\">Functions.energy</a>.</p></html>"));
  end energy;

  pure function check "contarm_mo_check"
    input Real p[:] "packed parameters";
    output Integer status "0, the number of invalid values, or -1 (wrong size)";
  external "C" status = contarm_mo_check(p, size(p, 1))
    annotation(Library="contarm_modelica", Include="#include \"contarm_modelica.h\"",
      IncludeDirectory="modelica://ContinuumArm/Resources/Include",
      LibraryDirectory="modelica://ContinuumArm/Resources/Library");
    annotation(Documentation(info="<html><p>See <a href=\"modelica://ContinuumArm.Functions.checkParameters\">Functions.checkParameters</a>.</p></html>"));
  end check;
  annotation(Documentation(info="<html>
<p>One <code>external \"C\"</code> function per entry point of
<code>Resources/Include/contarm_modelica.h</code>, in the Modelica calling convention: the
packed parameters as <code>const double *</code> with their <code>size(p, 1)</code> as
<code>int</code>, the three-element inputs as <code>const double *</code>, the results in
output arrays, the status as the return value. They link <code>Library=\"contarm_modelica\"</code>
from <code>Resources/Library/&lt;platform&gt;/</code>. Call the asserting wrappers of
<a href=\"modelica://ContinuumArm.Functions\">Functions</a> instead.</p>
</html>"));
end Internal;
