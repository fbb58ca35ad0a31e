/* vars.c -- the variable table's rows and start values, parameters from the
   variable values, outputs from the dynamics core. */
#include <math.h>
#include <stdio.h>

#include "arm_fmu.h"

#define T_R ARM_FMU_R
#define T_I ARM_FMU_I
#define T_B ARM_FMU_B
#define C_IN ARM_FMU_IN
#define C_OUT ARM_FMU_OUT
#define C_PAR ARM_FMU_PAR
#define V_CONT ARM_FMU_CONT
#define V_DISC ARM_FMU_DISC
#define V_FIXED ARM_FMU_FIXED
#define I_NONE ARM_FMU_NONE
#define I_EXACT ARM_FMU_EXACT
#define I_CALC ARM_FMU_CALC

const arm_fmu_var_info arm_fmu_vars[VR_COUNT] = {
#define ROW(id, name, type, caus, var, init, unit, start, desc) \
    {name, T_##type, C_##caus, V_##var, I_##init, unit, desc},
    ARM_FMU_VARIABLES(ROW)
#undef ROW
};

void arm_fmu_start_values(double v[VR_COUNT]) {
    arm_params dp;
    arm_params_default(&dp);
#define START(id, name, type, caus, var, init, unit, start, desc) v[VR_##id] = (double)(start);
    ARM_FMU_VARIABLES(START)
#undef START
}

void arm_fmu_params(const arm_instance *inst, arm_params *p) {
    const double *v = inst->v;
    arm_params_default(p);
    p->L0 = v[VR_L0];
    p->r = v[VR_R_PITCH];
    p->l_min = v[VR_L_MIN];
    p->l_max = v[VR_L_MAX];
    p->m0 = v[VR_M0];
    p->r_h = v[VR_R_H];
    p->k1 = v[VR_K1];
    p->k2 = v[VR_K2];
    p->K_b = v[VR_K_B];
    p->d = v[VR_D];
    p->rho_w = v[VR_RHO_W];
    p->g_vec[0] = v[VR_G_VEC_1];
    p->g_vec[1] = v[VR_G_VEC_2];
    p->g_vec[2] = v[VR_G_VEC_3];
    p->in_water = (int)v[VR_IN_WATER];
    p->C_n = v[VR_C_N];
    p->C_f = v[VR_C_F];
    p->C_top = v[VR_C_TOP];
    p->added_mass = (int)v[VR_ADDED_MASS];
    p->C_a = v[VR_C_A];
    p->kinematics = (int)v[VR_KINEMATICS];
    p->msf_order = (int)v[VR_MSF_ORDER];
    p->limit_law = (int)v[VR_LIMIT_LAW];
    p->n_quad = (int)v[VR_N_QUAD];
}

static size_t add_line(char *msg, size_t size, size_t used, const char *name, double value,
                       const char *reason) {
    int n;
    if (msg == NULL || used + 1 >= size) return used;
    n = snprintf(msg + used, size - used, "%s = %g: %s\n", name, value, reason);
    if (n < 0) return used;
    used += (size_t)n;
    return used < size ? used : size - 1;
}

int arm_fmu_check_solver(const arm_instance *inst, char *msg, size_t size) {
    const double *v = inst->v;
    const double rtol = inst->tolerance_defined ? inst->tolerance : v[VR_RTOL];
    int count = 0, i;
    size_t used = 0;
    static const arm_fmu_vr starts[] = {VR_L_START_1, VR_L_START_2, VR_L_START_3,
                                        VR_LDOT_START_1, VR_LDOT_START_2, VR_LDOT_START_3};
    if (msg != NULL && size > 0) msg[0] = '\0';
#define PROBLEM(name, value, reason)                                \
    do {                                                            \
        count++;                                                    \
        used = add_line(msg, size, used, name, value, reason);      \
    } while (0)
    if (v[VR_SOLVER] != 0 && v[VR_SOLVER] != 1 && v[VR_SOLVER] != 2)
        PROBLEM("solver", v[VR_SOLVER], "must be 0 (CVODE BDF), 1 (CVODE Adams) or 2 (RK4)");
    if (!(rtol > 0 && rtol < 1))
        PROBLEM(inst->tolerance_defined ? "tolerance (fmi2SetupExperiment)" : "rtol", rtol,
                "must be in (0, 1)");
    if (!(v[VR_ATOL] > 0 && isfinite(v[VR_ATOL]))) PROBLEM("atol", v[VR_ATOL], "must be > 0");
    if (!(v[VR_H_MAX] >= 0 && isfinite(v[VR_H_MAX])))
        PROBLEM("h_max", v[VR_H_MAX], "must be >= 0 (0: no limit)");
    if (!(v[VR_RK4_SUBSTEPS] >= 1 && v[VR_RK4_SUBSTEPS] <= 1000000))
        PROBLEM("rk4_substeps", v[VR_RK4_SUBSTEPS], "must be in 1..1000000");
    for (i = 0; i < 6; i++)
        if (!isfinite(v[starts[i]]))
            PROBLEM(arm_fmu_vars[starts[i]].name, v[starts[i]], "must be a finite number");
#undef PROBLEM
    return count;
}

void arm_fmu_update_state_outputs(arm_instance *inst) {
    int i;
    for (i = 0; i < ARM_NQ; i++) {
        inst->v[VR_L_1 + i] = inst->integ.y[i];
        inst->v[VR_LDOT_1 + i] = inst->integ.y[ARM_NQ + i];
    }
    inst->stale = ARM_FMU_STALE_SHAPE | ARM_FMU_STALE_ENERGY;
}

int arm_fmu_outputs_needed(arm_fmu_vr vr) {
    if (vr >= VR_PHI && vr <= VR_P_TIP_3) return ARM_FMU_STALE_SHAPE;
    if (vr >= VR_N_STEPS && vr <= VR_N_ROOTS) return ARM_FMU_STALE_SHAPE;
    if (vr == VR_E_KIN || vr == VR_E_POT) return ARM_FMU_STALE_ENERGY;
    return 0;
}

int arm_fmu_refresh_outputs(arm_instance *inst, int groups) {
    double *v = inst->v;
    const double *q = inst->integ.y, *qdot = inst->integ.y + ARM_NQ;
    int i;
    groups &= inst->stale;
    if (groups & ARM_FMU_STALE_SHAPE) {
        double R[9], p[3];
        arm_shape shape = arm_shape_of(&inst->model, q);
        arm_integ_stats st = arm_integ_get_stats(&inst->integ);
        arm_pose(&inst->model, q, 1.0, R, p);
        for (i = 0; i < ARM_NQ; i++) v[VR_P_TIP_1 + i] = p[i];
        v[VR_PHI] = shape.phi;
        v[VR_THETA] = shape.theta;
        v[VR_S] = shape.s;
        v[VR_N_STEPS] = (double)st.steps;
        v[VR_N_RHS] = (double)st.rhs_evals;
        v[VR_N_JAC] = (double)st.jac_evals;
        v[VR_N_ERR_FAILS] = (double)st.err_test_fails;
        v[VR_N_RESTARTS] = (double)st.restarts;
        v[VR_N_ROOTS] = (double)st.roots;
    }
    if (groups & ARM_FMU_STALE_ENERGY) {
        arm_energy e = arm_energy_of(&inst->model, q, qdot);
        v[VR_E_KIN] = e.E_kin;
        v[VR_E_POT] = e.E_pot;
    }
    inst->stale &= ~groups;
    for (i = VR_L_1; i <= VR_E_POT; i++)
        if (!isfinite(v[i])) return -1;
    return 0;
}

int arm_fmu_update_outputs(arm_instance *inst) {
    arm_fmu_update_state_outputs(inst);
    return arm_fmu_refresh_outputs(inst, ARM_FMU_STALE_SHAPE | ARM_FMU_STALE_ENERGY);
}
