/*
 * pid_variables.h -- the variable table of the JointPID FMU: the one source of
 * truth for the value references (pid_fmu.c) and for modelDescription.xml
 * (generated from this table by pid_gen_md.c at build time).
 *
 * PID_VAR(name, vr, type, causality, variability, initial, start, unit, description)
 * Rows are in ModelVariables order (index = row + 1). vr are unique over all types.
 * start is used where initial is "exact" or for inputs; "" = no start attribute.
 */
#ifndef PID_VARIABLES_H
#define PID_VARIABLES_H

#define PID_GUID "{4b7c1f0e-5a3d-4d8e-9a61-2f3c0d6e9b17}"
#define PID_MODEL_NAME "JointPID"

#define PID_VARIABLES(PID_VAR)                                                                  \
    PID_VAR("r[1]", 1, Real, input, continuous, "", "0", "m", "reference length of actuator 1") \
    PID_VAR("r[2]", 2, Real, input, continuous, "", "0", "m", "reference length of actuator 2") \
    PID_VAR("r[3]", 3, Real, input, continuous, "", "0", "m", "reference length of actuator 3") \
    PID_VAR("y[1]", 4, Real, input, continuous, "", "0", "m", "measured length of actuator 1")  \
    PID_VAR("y[2]", 5, Real, input, continuous, "", "0", "m", "measured length of actuator 2")  \
    PID_VAR("y[3]", 6, Real, input, continuous, "", "0", "m", "measured length of actuator 3")  \
    PID_VAR("u[1]", 7, Real, output, continuous, "calculated", "", "N", "force on actuator 1")  \
    PID_VAR("u[2]", 8, Real, output, continuous, "calculated", "", "N", "force on actuator 2")  \
    PID_VAR("u[3]", 9, Real, output, continuous, "calculated", "", "N", "force on actuator 3")  \
    PID_VAR("Kp", 10, Real, parameter, fixed, "exact", "20000", "N/m", "proportional gain")     \
    PID_VAR("Ki", 11, Real, parameter, fixed, "exact", "40000", "N/(m.s)", "integral gain")     \
    PID_VAR("Kd", 12, Real, parameter, fixed, "exact", "100", "N.s/m", "derivative gain")       \
    PID_VAR("u_min", 13, Real, parameter, fixed, "exact", "0", "N", "lower output bound")       \
    PID_VAR("u_max", 14, Real, parameter, fixed, "exact", "50", "N", "upper output bound")      \
    PID_VAR("T_f", 15, Real, parameter, fixed, "exact", "0", "s",                               \
            "derivative filter time constant (0 = no filter: backward difference)")            \
    PID_VAR("derivative_on_measurement", 16, Boolean, parameter, fixed, "exact", "false", "",  \
            "derivative acts on -y instead of the error")

enum {
    PID_VR_R1 = 1, PID_VR_Y1 = 4, PID_VR_U1 = 7,
    PID_VR_KP = 10, PID_VR_KI, PID_VR_KD, PID_VR_U_MIN, PID_VR_U_MAX, PID_VR_T_F,
    PID_VR_DOM = 16,
    PID_VR_FIRST_REAL = 1, PID_VR_LAST_REAL = 15
};

#endif /* PID_VARIABLES_H */
