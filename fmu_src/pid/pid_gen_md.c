/*
 * pid_gen_md.c -- what JointPID's generator program writes (through the
 * shared main, fmu_src/common/generator.h, from pid_variables.h):
 * modelDescription.xml, the variable table of documentation/index.html and
 * the Python mirror of the law's parameter table.
 *
 *   pid_gen_md xml OUT.xml | html TEMPLATE.html OUT.html | python OUT.py
 */
#include "generator.h"
#include "pid_variables.h"

/* logEvents and logSolver; the others: md_writer.c's common descriptions */
static const char *const category_descriptions[FMU_LOG_N] = {
    [FMU_LOG_EVENTS] = "initialisation",
    [FMU_LOG_SOLVER] = "not used (the law has no solver)",
};

/* u[k] feeds through from r[k] and y[k]; at initialisation also from every
   parameter. */
static int dependencies(const fmu_md *md, const fmu_var *x, int elem, int initial, char *buf,
                        size_t size)
{
    int k;
    (void)x;
    fmu_md_add_dep(md, buf, size, PID_VR_R + (fmi2ValueReference)elem);
    fmu_md_add_dep(md, buf, size, PID_VR_Y + (fmi2ValueReference)elem);
    if (initial)
        for (k = 0; k < pid_fmu_table.n_vars; k++)
            if (pid_fmu_vars[k].causality == FMU_PARAMETER)
                fmu_md_add_dep(md, buf, size, pid_fmu_vars[k].vr);
    return 1;
}

/* The Python mirror: the law's rows. */
static const int law_rows[] = {PID_PARAMS_TABLE(PROW_X_INDEX, PID_FMU_ROW_)};
static const fmu_py_rows py_tuples[] = {
    {"PID_PARAM_ROWS", "the fields of pid_params (the C law's), in table order", law_rows,
     PID_PARAMS_NROWS},
};

static const fmu_generator generator = {
    {PID_MODEL_NAME, PID_GUID,
     "Three-channel sampled joint-space PID (Godage et al., ROBIO 2011, eq. 23; docs/model.md "
     "section 7 of the contarm repository)",
     "BSD-3-Clause (documentation/licenses/contarm-LICENSE.txt)",
     "fmu_src/pid/pid_gen_md.c from pid_variables.h", "contarm pid_gen_md",
     /* can_interpolate_inputs */ 0, /* DefaultExperiment (no tolerance) */ 1.0, 0.0, 1e-5,
     category_descriptions, &pid_fmu_table, NULL, dependencies, NULL, NULL},
    pid_fmu_start_values,
    {"The joint PID's parameter rows and record fields, from the C law's table.",
     "fmu_src/pid/pid_gen_md.c", "fmu_src/pid/pid_params_table.h",
     "from ..param_rows import ParamRow", py_tuples, 1, "PIDParamsFields",
     "The fields of pid_params with the C defaults (docs/model.md section 7), in table order."},
};

int main(int argc, char **argv)
{
    return fmu_generator_main(&generator, argc, argv);
}
