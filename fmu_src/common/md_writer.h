/*
 * md_writer.h -- modelDescription.xml and the documentation's variable table
 * of an FMU, written from its variable table (fmu_vars.h). One writer for
 * every FMU here, so that both are laid out and escaped the same way. Runs
 * at build time in each FMU's generator program, never inside an FMU.
 */
#ifndef MD_WRITER_H
#define MD_WRITER_H

#include <stddef.h>
#include <stdio.h>

#include "fmu_vars.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fmu_md fmu_md;

/* The dependencies of output element (x, elem) in ModelStructure (initial:
   0 in <Outputs>, 1 in <InitialUnknowns>): writes space-separated
   ModelVariables indices into buf ("" for none) and returns 1, or returns 0
   for no attribute (it may depend on everything). */
typedef int (*fmu_md_deps_fn)(const fmu_md *md, const fmu_var *x, int elem, int initial, char *buf,
                              size_t size);

/* The nominal value of Real element (x, elem), or 0 for none. */
typedef double (*fmu_md_nominal_fn)(const fmu_md *md, const fmu_var *x, int elem);

/* Continuous states of model exchange: `count` consecutive elements from
   value reference `state`, their derivatives from `der`. The states are
   numbered in the order of these rows. */
typedef struct {
    fmi2ValueReference state, der;
    int count;
} fmu_md_states;

/* The dependencies of the derivative of state element (row, elem) in
   <Derivatives>, written as fmu_md_deps_fn; 0: no attribute. */
typedef int (*fmu_md_der_deps_fn)(const fmu_md *md, const fmu_md_states *row, int elem, char *buf,
                                  size_t size);

struct fmu_md {
    const char *model_name, *guid;
    const char *description;
    const char *license;      /* the license attribute: which licences, where their texts are */
    const char *generated_by; /* for the comment at the top */
    const char *generation_tool;
    int can_interpolate_inputs;
    double stop_time, tolerance, step_size; /* DefaultExperiment; tolerance 0: none */
    /* FMU_LOG_N of them, or NULL; a NULL entry (or array): the common
       description of a status or calls category, none for the others */
    const char *const *category_descriptions;
    const fmu_var_table *vars;
    const double *start; /* start values, indexed by value reference */
    fmu_md_deps_fn deps;
    fmu_md_nominal_fn nominal;   /* NULL: no nominal values */
    const char *generation_date; /* set by fmu_md_main (SOURCE_DATE_EPOCH or the release date) */
    /* model exchange: states (n_state_rows rows; none: co-simulation only),
       event indicators, dependencies of the derivatives */
    const fmu_md_states *states;
    int n_state_rows, n_event_indicators;
    fmu_md_der_deps_fn der_deps;
};

/* The .c files of the FMU's sources/ (names relative to it), NULL-terminated:
   written into each interface element as <SourceFiles>. Not kept by hand:
   cmake/fmu.cmake generates its definition for each generator program from
   the files add_fmu() packs into sources/. */
extern const char *const fmu_md_source_files[];

/* The ModelVariables index (1-based) of value reference vr. */
int fmu_md_index(const fmu_md *md, fmi2ValueReference vr);

/* Appends " <index of vr>" (no leading space at the start) to buf. */
void fmu_md_add_dep(const fmu_md *md, char *buf, size_t size, fmi2ValueReference vr);
/* Appends the indices of count consecutive value references from vr. */
void fmu_md_add_deps(const fmu_md *md, char *buf, size_t size, fmi2ValueReference vr, int count);

/* 0 if every row is well-formed and every unit known, else -1 (on stderr). */
int fmu_md_check(const fmu_md *md);

void fmu_md_write_xml(FILE *f, const fmu_md *md);

/* Copies template_path to out, replacing the line "<!-- VARIABLES -->" by
   a table of every variable element. 0, or -1 if the template is unreadable. */
int fmu_md_write_html(FILE *out, const char *template_path, const fmu_md *md);

/* The xml and html modes of a generator program (generator.h): "xml OUT"
   or "html TEMPLATE OUT"; 0 on success, 1 on failure, 2 for other arguments.
   The XML's generationDateAndTime is SOURCE_DATE_EPOCH from the environment
   if set, else the release date of the version. */
int fmu_md_main(const fmu_md *md, int argc, char **argv);

#ifdef __cplusplus
}
#endif

#endif /* MD_WRITER_H */
