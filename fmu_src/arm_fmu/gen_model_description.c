/*
 * gen_model_description.c -- writes ContinuumArm's modelDescription.xml, the
 * variable table of documentation/index.html (both through the shared
 * writer fmu_src/common/md_writer.c, from variables.h) and the Python mirror
 * of the core's parameter table (fmu_src/common/py_writer.c).
 *
 *   gen_model_description xml  OUT.xml
 *   gen_model_description html TEMPLATE.html OUT.html   (replaces the line
 *                                                        "<!-- VARIABLES -->")
 *   gen_model_description python OUT.py
 *
 * Tests compare the xml and python outputs with the committed copies
 * (modelDescription.xml at the top, contarm/model/arm_params_table.py), so
 * the tables, the C code, the XML and the Python side cannot drift apart.
 */
#include <stdio.h>
#include <string.h>

#include "arm_fmu.h"
#include "md_writer.h"
#include "py_writer.h"

static const char *const category_descriptions[FMU_LOG_N] = {
    "initialisation, limit events located by rootfinding",
    "messages of status fmi2Warning",
    "messages of status fmi2Discard (always passed on)",
    "messages of status fmi2Error (always passed on)",
    "messages of status fmi2Fatal (always passed on)",
    "every FMI function call and its status",
    "solver messages of CVODE",
};

/* No output depends directly on an input (all are functions of the state);
   at initialisation l and ldot are the start values, the statistics 0, and
   shape and energies functions of (nearly) every parameter. */
static int dependencies(const fmu_md *md, const fmu_var *x, int elem, int initial, char *buf,
                        size_t size)
{
    if (!initial) return 1;
    if (x->vr == VR_L)
        fmu_md_add_dep(md, buf, size, VR_L_START + (fmi2ValueReference)elem);
    else if (x->vr == VR_LDOT)
        fmu_md_add_dep(md, buf, size, VR_LDOT_START + (fmi2ValueReference)elem);
    else if (fmu_var_type(x) != FMU_INTEGER)
        return 0;
    return 1;
}

/* The rows of ARM_FMU_SETTINGS (start state and solver). */
static const int settings[] = {
#define SETTING(id, ...) ARM_FMU_ROW_##id,
    ARM_FMU_SETTINGS(SETTING)
#undef SETTING
};

static int write_python(const char *path, const double start[VR_COUNT])
{
    arm_params dp;
    const fmu_py_record core = {arm_params_rows, &dp};
    const fmu_py_vars own = {arm_fmu_vars, settings, start};
    const fmu_py_rows tables[] = {
        {"ARM_PARAM_ROWS", "the fields of arm_params (the C core's), in table order",
         ARM_PARAMS_NROWS, fmu_py_record_row, fmu_py_record_value, &core},
        {"ARM_FMU_SETTING_ROWS", "the FMU's own parameters (start state and solver)",
         (int)(sizeof settings / sizeof settings[0]), fmu_py_vars_row, fmu_py_vars_value, &own},
    };
    const fmu_py_module m = {
        "The arm's parameter rows and record fields, from the C tables.",
        "fmu_src/arm_fmu/gen_model_description.c",
        "fmu_src/arm/arm_params_table.h and fmu_src/arm_fmu/variables.h",
        "from ..param_rows import ParamRow",
        tables,
        2,
        "ArmParamsFields",
        "The fields of arm_params with the C defaults (Table I), in table order.",
    };
    arm_params_default(&dp);
    return fmu_py_write_file(path, &m);
}

int main(int argc, char **argv)
{
    double start[VR_COUNT];
    fmu_md md;
    int rc;
    arm_fmu_start_values(start);
    memset(&md, 0, sizeof md);
    md.model_name = ARM_FMU_MODEL_NAME;
    md.guid = ARM_FMU_GUID;
    md.description = "Variable-length continuum arm section (Godage et al., ROBIO 2011, made "
                     "exact in docs/model.md of the contarm repository): actuator forces in, shape "
                     "out; CVODE inside";
    md.generated_by = "fmu_src/arm_fmu/gen_model_description.c from variables.h";
    md.generation_tool = "contarm gen_model_description";
    md.can_interpolate_inputs = 1;
    md.stop_time = 1.0;
    md.tolerance = 1e-6;
    md.step_size = 1e-3;
    md.category_descriptions = category_descriptions;
    md.vars = &arm_fmu_table;
    md.start = start;
    md.deps = dependencies;
    if (argc == 3 && strcmp(argv[1], "python") == 0) return write_python(argv[2], start);
    rc = fmu_md_main(&md, argc, argv);
    if (rc == 2) fprintf(stderr, "usage: %s xml OUT | html TEMPLATE OUT | python OUT\n", argv[0]);
    return rc;
}
