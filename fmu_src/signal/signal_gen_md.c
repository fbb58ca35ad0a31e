/*
 * signal_gen_md.c -- what the Signal FMU's generator program writes (through
 * the shared main, fmu_src/common/generator.h, from signal_variables.h):
 * modelDescription.xml, the variable table of documentation/index.html and
 * the Python mirror of the signal's parameter table.
 *
 *   signal_gen_md xml OUT.xml | html TEMPLATE.html OUT.html | python OUT.py
 */
#include "generator.h"
#include "signal_variables.h"

/* logEvents and logSolver; the others: md_writer.c's common descriptions */
static const char *const category_descriptions[FMU_LOG_N] = {
    [FMU_LOG_EVENTS] = "initialisation",
    [FMU_LOG_SOLVER] = "not used (no solver)",
};

/* y depends on no input (there is none); at initialisation on every parameter. */
static int dependencies(const fmu_md *md, const fmu_var *x, int elem, int initial, char *buf,
                        size_t size)
{
    (void)md;
    (void)x;
    (void)elem;
    (void)buf;
    (void)size;
    return !initial;
}

static const int law_rows[] = {SIG_PARAMS_TABLE(PROW_X_INDEX, SIG_FMU_ROW_)};
static const fmu_py_rows py_tuples[] = {
    {"SIGNAL_PARAM_ROWS", "the fields of sig_params (the C signal's), in table order", law_rows,
     SIG_PARAMS_NROWS},
};

static const fmu_generator generator = {
    {SIG_MODEL_NAME,
     SIG_GUID,
     "A reference signal (constant, step, ramp, table or sum of sines) as an output: the input "
     "signals of a contarm scene for co-simulation tools (fmu_src/signal/signal_law.h)",
     "BSD-3-Clause (documentation/licenses/contarm-LICENSE.txt)",
     "fmu_src/signal/signal_gen_md.c from signal_variables.h",
     "contarm signal_gen_md",
     /* can_interpolate_inputs */ 0,
     /* DefaultExperiment (no tolerance) */ 1.0,
     0.0,
     1e-3,
     category_descriptions,
     &sig_fmu_table,
     NULL,
     dependencies,
     NULL,
     NULL,
     NULL,
     0,
     0,
     NULL},
    sig_fmu_start_values,
    {"The signal source's parameter rows and record fields, from the C table.",
     "fmu_src/signal/signal_gen_md.c", "fmu_src/signal/signal_params_table.h",
     "from ..param_rows import ParamRow", py_tuples, 1, "SignalParamsFields",
     "The fields of sig_params with the C defaults, in table order."},
};

int main(int argc, char **argv)
{
    return fmu_generator_main(&generator, argc, argv);
}
