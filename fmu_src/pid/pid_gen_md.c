/*
 * pid_gen_md.c -- writes JointPID's modelDescription.xml and the variable
 * table of documentation/index.html through the shared writer
 * (fmu_src/common/md_writer.c) from pid_variables.h, and the Python mirror
 * of the law's parameter table (fmu_src/common/py_writer.c):
 *
 *   pid_gen_md xml OUT.xml | html TEMPLATE.html OUT.html | python OUT.py
 */
#include <stdio.h>
#include <string.h>

#include "md_writer.h"
#include "pid_variables.h"
#include "py_writer.h"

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

static int write_python(const char *path)
{
    pid_params dp;
    const fmu_py_record law = {pid_params_rows, &dp};
    const fmu_py_rows tables[] = {
        {"PID_PARAM_ROWS", "the fields of pid_params (the C law's), in table order",
         PID_PARAMS_NROWS, fmu_py_record_row, fmu_py_record_value, &law},
    };
    const fmu_py_module m = {
        "The joint PID's parameter rows and record fields, from the C law's table.",
        "fmu_src/pid/pid_gen_md.c",
        "fmu_src/pid/pid_params_table.h",
        "from ..param_rows import ParamRow",
        tables,
        1,
        "PIDParamsFields",
        "The fields of pid_params with the C defaults (docs/model.md section 7), in table order.",
    };
    pid_params_default(&dp);
    return fmu_py_write_file(path, &m);
}

int main(int argc, char **argv)
{
    double start[PID_VR_END];
    fmu_md md;
    int rc;
    pid_fmu_start_values(start);
    memset(&md, 0, sizeof md);
    md.model_name = PID_MODEL_NAME;
    md.guid = PID_GUID;
    md.description = "Three-channel sampled joint-space PID (Godage et al., ROBIO 2011, eq. 23; "
                     "docs/model.md section 7 of the contarm repository)";
    md.generated_by = "fmu_src/pid/pid_gen_md.c from pid_variables.h";
    md.generation_tool = "contarm pid_gen_md";
    md.can_interpolate_inputs = 0;
    md.stop_time = 1.0;
    md.tolerance = 0.0;
    md.step_size = 1e-5;
    md.category_descriptions = NULL;
    md.vars = &pid_fmu_table;
    md.start = start;
    md.deps = dependencies;
    if (argc == 3 && strcmp(argv[1], "python") == 0) return write_python(argv[2]);
    rc = fmu_md_main(&md, argc, argv);
    if (rc == 2) fprintf(stderr, "usage: %s xml OUT | html TEMPLATE OUT | python OUT\n", argv[0]);
    return rc;
}
