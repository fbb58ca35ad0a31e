/* generator.c -- the main of the generator programs (generator.h). */
#include "generator.h"

#include <stdlib.h>
#include <string.h>

int fmu_generator_main(const fmu_generator *g, int argc, char **argv)
{
    fmu_md md = g->md;
    double *start = (double *)calloc(md.vars->vr_end, sizeof *start);
    int rc;
    if (start == NULL) {
        perror("start values");
        return 1;
    }
    g->start_values(start);
    md.start = start;
    if (argc == 3 && strcmp(argv[1], "python") == 0)
        rc = fmu_py_write_file(argv[2], &g->py, md.vars->vars, start);
    else
        rc = fmu_md_main(&md, argc, argv);
    if (rc == 2) fprintf(stderr, "usage: %s xml OUT | html TEMPLATE OUT | python OUT\n", argv[0]);
    free(start);
    return rc;
}
