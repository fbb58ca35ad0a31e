within ContinuumArm.Functions;
function statusMessage "What a status of the C entry points means"
  input Integer status "as an Internal function returned it";
  output String message;
algorithm
  message := if status == 0 then "no failure"
    elseif status > 0 then String(status) + " invalid parameter value(s): see the ranges of ArmParameters and the checks between them (l_min < l_max, L0 + l_min > 0)"
    elseif status == -1 then "the packed parameter vector has the wrong size: the library's Modelica files and its binary in Resources/Library differ (rebuild)"
    elseif status == -2 then "an actuator at zero length (L0 + l <= 0) or a state that is not finite: the model ends there"
    else "the result is not finite (a force that is not finite, or a mass matrix that is not positive definite)";
  annotation(Documentation(info="<html><p>The message for each status of
<code>contarm_modelica.h</code>: 0 success, &gt; 0 the number of invalid parameters,
-1 wrong size of the packed vector, -2 a state outside the model, -3 no finite result.</p></html>"));
end statusMessage;
