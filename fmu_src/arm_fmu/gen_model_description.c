/*
 * gen_model_description.c -- what an arm FMU's generator program writes
 * (through the shared main, fmu_src/common/generator.h, from variables.h):
 * modelDescription.xml, the variable table of documentation/index.html and
 * the Python mirror of the core's parameter table and the FMU's own
 * parameters.
 *
 *   gen_model_description xml OUT.xml | html TEMPLATE.html OUT.html | python OUT.py
 *
 * Tests compare the xml and python outputs with the committed copies
 * (modelDescription.xml at the top, contarm/model/arm_params_table.py), so
 * the tables, the C code, the XML and the Python side cannot drift apart.
 */
#include "arm_fmu.h"
#include "generator.h"

/* logEvents and logSolver; the others: md_writer.c's common descriptions */
static const char *const category_descriptions[FMU_LOG_N] = {
    [FMU_LOG_EVENTS] = "initialisation, limit events located by rootfinding",
    [FMU_LOG_SOLVER] = "solver messages of CVODE",
};

/* No output depends directly on an input: all are functions of the state
   (l, ldot), the shape and potential energy of l alone, the statistics of
   none. At initialisation l and ldot are the start values, the statistics
   0, and shape, energies and lddot functions of (nearly) every parameter. */
static int dependencies(const fmu_md *md, const fmu_var *x, int elem, int initial, char *buf,
                        size_t size)
{
    if (initial) {
        if (x->vr == VR_L)
            fmu_md_add_dep(md, buf, size, VR_L_START + (fmi2ValueReference)elem);
        else if (x->vr == VR_LDOT)
            fmu_md_add_dep(md, buf, size, VR_LDOT_START + (fmi2ValueReference)elem);
        else if (fmu_var_type(x) != FMU_INTEGER)
            return 0;
        return 1;
    }
    if (x->vr == VR_L || x->vr == VR_LDOT)
        fmu_md_add_dep(md, buf, size, x->vr + (fmi2ValueReference)elem);
    else if (fmu_var_type(x) == FMU_INTEGER)
        return 1;
    else
        fmu_md_add_deps(md, buf, size, VR_L, ARM_FMU_NQ);
    if (x->vr == VR_E_KIN) fmu_md_add_deps(md, buf, size, VR_LDOT, ARM_FMU_NQ);
    return 1;
}

/* Model exchange: the states l, ldot with der(l) = ldot, der(ldot) = lddot
   (fmi2_arm_me.c); lddot depends on every state and input (tau_e, F_tip). */
static const fmu_md_states states[] = {{VR_L, VR_LDOT, ARM_FMU_NQ},
                                       {VR_LDOT, VR_LDDOT, ARM_FMU_NQ}};

static int der_dependencies(const fmu_md *md, const fmu_md_states *row, int elem, char *buf,
                            size_t size)
{
    if (row->der == VR_LDOT) {
        fmu_md_add_dep(md, buf, size, VR_LDOT + (fmi2ValueReference)elem);
        return 1;
    }
    fmu_md_add_deps(md, buf, size, VR_TAU_E, ARM_FMU_NQ);
    fmu_md_add_deps(md, buf, size, VR_L, ARM_FMU_NQ);
    fmu_md_add_deps(md, buf, size, VR_LDOT, ARM_FMU_NQ);
    fmu_md_add_deps(md, buf, size, VR_F_TIP, 3);
    return 1;
}

/* The states' scale for error control (FMI's nominal), for the default
   parameters: arm_fmu_nominal_l for l and l_start, _ldot for ldot and
   ldot_start (what fmi2GetNominalsOfContinuousStates gives for them). */
static double nominal(const fmu_md *md, const fmu_var *x, int elem)
{
    arm_params p;
    arm_params_default(&p);
    (void)md;
    (void)elem;
    if (x->vr == VR_L || x->vr == VR_L_START) return arm_fmu_nominal_l(&p);
    if (x->vr == VR_LDOT || x->vr == VR_LDOT_START) return arm_fmu_nominal_ldot(&p);
    return 0.0;
}

/* The Python mirror: the core's rows, then the FMU's own parameters. */
static const int core_rows[] = {ARM_PARAMS_TABLE(PROW_X_INDEX, ARM_FMU_ROW_)};
static const fmu_py_rows py_tuples[] = {
    {"ARM_PARAM_ROWS", "the fields of arm_params (the C core's), in table order", core_rows,
     ARM_PARAMS_NROWS},
    {"ARM_FMU_SETTING_ROWS", "the FMU's own parameters (start state and solver)",
     arm_fmu_setting_rows, ARM_FMU_N_SETTINGS},
};

#if ARM_FMU_NSEC == 1
#define DESCRIPTION                                                                    \
    "Variable-length continuum arm section (Godage et al., ROBIO 2011, made exact in " \
    "docs/model.md of the contarm repository): actuator forces in, shape out; CVODE inside"
#else
#define DESCRIPTION                                                                        \
    "Continuum arm of " ARM_FMU_STR(                                                       \
        ARM_FMU_NSEC) " variable-length sections (Godage et al., "                         \
                      "ROBIO 2011, chained as in docs/model.md section 10 of the contarm " \
                      "repository): actuator "                                             \
                      "forces in, shape out; CVODE inside"
#endif

static const fmu_generator generator = {
    {ARM_FMU_MODEL_NAME,
     ARM_FMU_GUID,
     DESCRIPTION,
     "BSD-3-Clause (documentation/licenses/contarm-LICENSE.txt); SUNDIALS CVODE, linked in: "
     "BSD-3-Clause (documentation/licenses/)",
     "fmu_src/arm_fmu/gen_model_description.c from variables.h",
     "contarm gen_model_description",
     /* can_interpolate_inputs */ 1,
     /* DefaultExperiment */ 1.0,
     1e-6,
     1e-3,
     category_descriptions,
     &arm_fmu_table,
     NULL,
     dependencies,
     nominal,
     NULL,
     states,
     2,
     ARM_INTEG_NROOTS,
     der_dependencies},
    arm_fmu_start_values,
    {"The arm's parameter rows and record fields, from the C tables.",
     "fmu_src/arm_fmu/gen_model_description.c",
     "fmu_src/arm/arm_params_table.h and fmu_src/arm_fmu/variables.h",
     "from ..param_rows import ParamRow", py_tuples, 2, "ArmParamsFields",
     "The fields of arm_params with the C defaults (Table I), in table order."},
};

int main(int argc, char **argv)
{
    return fmu_generator_main(&generator, argc, argv);
}
