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
    [FMU_LOG_EVENTS] = "initialisation; clamp and anti-windup switches in model exchange",
    [FMU_LOG_SOLVER] = "not used (the law has no solver)",
};

/* u[k] feeds through from r[k], y[k] and ydot[k] and depends on the
   states integral[k] and x_filt[k]; at initialisation on every parameter and
   those inputs. The rates are locals (InitialUnknowns: may depend on all). */
static int dependencies(const fmu_md *md, const fmu_var *x, int elem, int initial, char *buf,
                        size_t size)
{
    const fmi2ValueReference e = (fmi2ValueReference)elem;
    int k;
    if (x->causality == FMU_LOCAL) return 0;
    fmu_md_add_dep(md, buf, size, PID_VR_R + e);
    fmu_md_add_dep(md, buf, size, PID_VR_Y + e);
    if (initial) {
        for (k = 0; k < pid_fmu_table.n_vars; k++)
            if (pid_fmu_vars[k].causality == FMU_PARAMETER)
                fmu_md_add_deps(md, buf, size, pid_fmu_vars[k].vr, pid_fmu_vars[k].p.count);
        fmu_md_add_dep(md, buf, size, PID_VR_YDOT + e);
        return 1;
    }
    fmu_md_add_dep(md, buf, size, PID_VR_YDOT + e);
    fmu_md_add_dep(md, buf, size, PID_VR_INTEGRAL + e);
    fmu_md_add_dep(md, buf, size, PID_VR_X_FILT + e);
    return 1;
}

/* Model exchange: the states integral and x_filt (pid_me.c). */
static const fmu_md_states states[] = {{PID_VR_INTEGRAL, PID_VR_INTEGRAL_RATE, PID_N},
                                       {PID_VR_X_FILT, PID_VR_X_FILT_RATE, PID_N}};

/* der(integral[k]) depends on r[k], y[k], ydot[k] and both states of k (the
   windup rule reads u_raw); der(x_filt[k]) on r[k], y[k] and x_filt[k]. */
static int der_dependencies(const fmu_md *md, const fmu_md_states *row, int elem, char *buf,
                            size_t size)
{
    const fmi2ValueReference e = (fmi2ValueReference)elem;
    fmu_md_add_dep(md, buf, size, PID_VR_R + e);
    fmu_md_add_dep(md, buf, size, PID_VR_Y + e);
    if (row->state == PID_VR_INTEGRAL) {
        fmu_md_add_dep(md, buf, size, PID_VR_YDOT + e);
        fmu_md_add_dep(md, buf, size, PID_VR_INTEGRAL + e);
    }
    fmu_md_add_dep(md, buf, size, PID_VR_X_FILT + e);
    return 1;
}

/* The Python mirror: the law's rows. */
static const int law_rows[] = {PID_PARAMS_TABLE(PROW_X_INDEX, PID_FMU_ROW_)};
static const fmu_py_rows py_tuples[] = {
    {"PID_PARAM_ROWS", "the fields of pid_params (the C law's), in table order", law_rows,
     PID_PARAMS_NROWS},
};

static const fmu_generator generator = {
    {PID_MODEL_NAME,
     PID_GUID,
     "Three-channel joint-space PID (Godage et al., ROBIO 2011, eq. 23; docs/model.md "
     "section 7 of the contarm repository): the sampled law in co-simulation, its "
     "continuous-time limit in model exchange",
     "BSD-3-Clause (documentation/licenses/contarm-LICENSE.txt)",
     "fmu_src/pid/pid_gen_md.c from pid_variables.h",
     "contarm pid_gen_md",
     /* can_interpolate_inputs */ 0,
     /* DefaultExperiment (no tolerance) */ 1.0,
     0.0,
     1e-5,
     category_descriptions,
     &pid_fmu_table,
     NULL,
     dependencies,
     NULL,
     NULL,
     states,
     2,
     PID_CT_NZ,
     der_dependencies},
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
