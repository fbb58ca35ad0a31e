/*
 * arm_fmu_sections.h -- the number of arm sections an arm FMU simulates.
 *
 * One set of sources builds every arm FMU: ContinuumArm (one section) and
 * ContinuumArm<N> (N sections, docs/model.md section 10). CMake writes for
 * each FMU a header arm_fmu_config.h that defines ARM_FMU_NSEC (it travels
 * in the FMU's sources/, so that a build from them needs no -D option).
 */
#ifndef ARM_FMU_SECTIONS_H
#define ARM_FMU_SECTIONS_H

#include "arm_fmu_config.h"
#include "chain.h"

#if !defined(ARM_FMU_NSEC) || ARM_FMU_NSEC < 1 || ARM_FMU_NSEC > 8
#error "arm_fmu_config.h must define ARM_FMU_NSEC in 1..8 (ARM_MAX_SECTIONS)"
#endif

enum {
    ARM_FMU_NQ = 3 * ARM_FMU_NSEC, /* joint space: three actuators per section */
    ARM_FMU_NU = ARM_FMU_NQ + 3    /* inputs: tau_e[1..NQ], then F_tip[1..3] */
};
typedef char arm_fmu_nsec_fits[ARM_FMU_NSEC <= ARM_MAX_SECTIONS ? 1 : -1];

#define ARM_FMU_STR_(x) #x
#define ARM_FMU_STR(x)  ARM_FMU_STR_(x)

/* ContinuumArm keeps its name and GUID; ContinuumArm<N> has its own. */
#if ARM_FMU_NSEC == 1
#define ARM_FMU_GUID       "{3f1c8a52-6b0e-4c8e-9a51-c0a7a1e5d201}"
#define ARM_FMU_MODEL_NAME "ContinuumArm"
#else
#define ARM_FMU_GUID       "{7b2e4d90-1c3a-4f6e-8d25-a9c3e0f1b30" ARM_FMU_STR(ARM_FMU_NSEC) "}"
#define ARM_FMU_MODEL_NAME "ContinuumArm" ARM_FMU_STR(ARM_FMU_NSEC)
#endif

#endif /* ARM_FMU_SECTIONS_H */
