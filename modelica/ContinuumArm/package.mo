within;
package ContinuumArm "Variable-length continuum arm section (Godage et al., ROBIO 2011) on the contarm C core"
  annotation(version="0.1.0", Documentation(info="<html>
<p>One section of a variable-length continuum arm (three extensible actuators in a ring;
Godage, Branson, Guglielmino, Medrano-Cerda and Caldwell, ROBIO 2011), with the dynamics
of the contarm C core: the same equations of motion, parameters and numbers as the
ContinuumArm FMU, but as a Modelica model whose solver is the tool's.</p>
<ul>
<li><a href=\"modelica://ContinuumArm.Interfaces\">Interfaces</a>: signal connectors
(input/output Real, as Modelica.Blocks.Interfaces declares them, so that the blocks of the
Modelica Standard Library connect to them; declared here, so that the library needs no other
library).</li>
<li><a href=\"modelica://ContinuumArm.Components.Section\">Components.Section</a>: one
section; <code>der(l) = ldot</code>, <code>der(ldot) = qddot(l, ldot, tau_e)</code> with
<code>qddot</code> evaluated by the C core through <code>external \"C\"</code> functions
(<a href=\"modelica://ContinuumArm.Functions\">Functions</a>).</li>
<li><a href=\"modelica://ContinuumArm.Controllers.JointPID\">Controllers.JointPID</a>: the
three-channel joint PID in plain Modelica: continuous time, filtered derivative, output clamp
and the plain integral of eq. 23, with the JointPID FMU's optional anti-windup rule.</li>
<li><a href=\"modelica://ContinuumArm.Examples\">Examples</a>: the Fig. 5 (open loop, water)
and Fig. 7 (closed loop, water) scenes, and the PID on driven inputs.</li>
</ul>
<p><b>The C core.</b> The external functions link <code>Resources/Library/&lt;platform&gt;/libcontarm_modelica.a</code>
(header <code>Resources/Include/contarm_modelica.h</code>), which the contarm build
(<code>bash scripts/build.sh</code> in the repository) puts there; the repository ships no
binaries. Only <code>linux64</code> is built.</p>
<p>The model, its parameters and its validation are documented in the contarm repository
(docs/model.md, docs/modelica.md).</p>
</html>"));
end ContinuumArm;
