within ContinuumArm.Examples;
model JointPIDDriven "The PID on driven inputs: a reference step and a measured response that overshoots"
  parameter Real t0(unit="s") = 0.05 "time of the reference step";
  parameter Real r1(unit="m") = 0.031 "reference after the step";
  parameter Real a(unit="1/s") = 12.0 "decay rate of the measured response";
  parameter Real w(unit="rad/s") = 40.0 "frequency of the measured response";
  Controllers.JointPID pid(T_f=2e-3, anti_windup=true)
    "FMU defaults, a 2 ms derivative filter, the optional anti-windup (to exercise its rule)";
protected
  Real tau(unit="s") = max(time - t0, 0.0) "time since the step";
equation
  pid.r = {if time >= t0 then r1 else 0.0, if time >= t0 then -r1 else 0.0, 0.0};
  pid.y[1] = r1 * (1.0 - exp(-a * tau) * (cos(w * tau) + a / w * sin(w * tau)));
  pid.y[2] = -pid.y[1];
  pid.y[3] = 0.002 * sin(30.0 * time);
  annotation(experiment(StartTime=0.0, StopTime=0.5, Interval=1e-3, Tolerance=1e-8),
    Documentation(info="<html><p>The inputs are functions of time, no plant: channel 1
steps its reference to r1 at t0 while its measurement follows an underdamped response
(overshoot near 35 %), so that the output saturates at u_max with the integral held, then at
u_min when the measurement overshoots; channel 2 is the mirror image (saturates at u_min
first); channel 3 follows a small sine. The tests of the contarm repository simulate this
model and compare it with the JointPID FMU's sampled law and with an independent
integration of the continuous law.</p></html>"));
end JointPIDDriven;
