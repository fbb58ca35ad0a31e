/*
 * generator.h -- the one main of the FMUs' build-time generator programs
 * (arm_fmu/gen_model_description.c, pid/pid_gen_md.c). An FMU describes
 * what to write (its model description, its start values, the tuples of its
 * Python mirror); fmu_generator_main writes it:
 *
 *   <generator> xml OUT              modelDescription.xml (md_writer.h)
 *   <generator> html TEMPLATE OUT    the documentation: TEMPLATE with its line
 *                                    "<!-- VARIABLES -->" replaced by the
 *                                    variable table (md_writer.h)
 *   <generator> python OUT           the Python mirror of the parameter rows
 *                                    (py_writer.h)
 */
#ifndef FMU_GENERATOR_H
#define FMU_GENERATOR_H

#include "md_writer.h"
#include "py_writer.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    fmu_md md;                        /* md.start is filled by fmu_generator_main */
    void (*start_values)(double v[]); /* md.vars->vr_end values, by value reference */
    fmu_py_module py;                 /* its tuples are rows of md.vars */
} fmu_generator;

/* 0 on success, 1 on failure, 2 (usage on stderr) for other arguments. */
int fmu_generator_main(const fmu_generator *g, int argc, char **argv);

#ifdef __cplusplus
}
#endif

#endif /* FMU_GENERATOR_H */
