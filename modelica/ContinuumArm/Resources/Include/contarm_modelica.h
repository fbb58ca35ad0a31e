/*
 * contarm_modelica.h -- the C entry points that the Modelica library
 * ContinuumArm calls through `external "C"` (modelica/ContinuumArm/Functions).
 * They wrap the dynamics core (fmu_src/arm/arm.h) in the Modelica calling
 * convention: Real scalars as double, Real arrays as const double * (inputs)
 * or double * (outputs, written by the callee), the status as the int result.
 *
 * The parameters travel as one packed vector p[np]: every element of every
 * row of the core's parameter table (fmu_src/arm/arm_params_table.h), in
 * table order, Booleans as 0/1 and enumerations as their C values (the
 * generated Modelica class ContinuumArm.Components.BaseClasses.ArmParameters
 * builds it). q, qdot and tau are the three actuator values each (the
 * Modelica declarations fix their size at 3, so no size is passed).
 *
 * No state survives a call: each builds the core's model (arm_model_init)
 * on the stack from p, so the functions are pure, reentrant and need no
 * ExternalObject. There is no ModelicaError outside a Modelica tool: every
 * function returns a status and the Modelica wrapper asserts on it:
 *
 *   0                       success
 *   > 0                     that many invalid parameters (arm_params_validate)
 *   CONTARM_MO_BAD_SIZE     np is not CONTARM_MO_NP (library and binary differ)
 *   CONTARM_MO_UNPHYSICAL   q or qdot not finite, or an actuator at zero
 *                           length (L0 + q[i] <= 0), where the model ends
 *   CONTARM_MO_NO_RESULT    the result is not finite (tau not finite, or the
 *                           mass matrix not positive definite)
 *
 * On failure every output element is NaN, so that a caller that ignores the
 * status still cannot take the result for a number.
 */
#ifndef CONTARM_MODELICA_H
#define CONTARM_MODELICA_H

#ifdef __cplusplus
extern "C" {
#endif

/* Elements of the packed parameter vector (the table's element count). */
#define CONTARM_MO_NP 24

enum {
    CONTARM_MO_OK = 0,
    CONTARM_MO_BAD_SIZE = -1,
    CONTARM_MO_UNPHYSICAL = -2,
    CONTARM_MO_NO_RESULT = -3
};

/* The status of p alone: 0, the number of invalid parameters, or BAD_SIZE. */
int contarm_mo_check(const double *p, int np);

/* qddot[3]: the acceleration M^-1 (tau + tau_D - C qdot - D_F qdot - G). */
int contarm_mo_qddot(const double *p, int np, const double *q, const double *qdot,
                     const double *tau, double *qddot);

/* shape[3] = (s, phi, theta): neutral-axis length [m], bending angle [rad]
   and bending-plane angle [rad] (arm_shape_of). */
int contarm_mo_shape(const double *p, int np, const double *q, double *shape);

/* p_tip[3]: the tip position in the base frame [m] (arm_pose at xi = 1). */
int contarm_mo_tip(const double *p, int np, const double *q, double *p_tip);

/* energy[2] = (E_kin, E_pot) [J] (arm_energy_of). */
int contarm_mo_energy(const double *p, int np, const double *q, const double *qdot, double *energy);

#ifdef __cplusplus
}
#endif

#endif /* CONTARM_MODELICA_H */
