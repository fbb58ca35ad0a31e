/*
 * arm_params_table.h -- the one declaration of each physical and numerical
 * parameter of the arm (names and units of docs/model.md; defaults of Table I).
 *
 * Made from it: the struct arm_params, arm_params_default, the range checks
 * of arm_params_validate and their messages (params.c), the row table
 * arm_params_rows that bindings read; in the FMU (fmu_src/arm_fmu/variables.h)
 * the parameter variables, their value references, start values, getters,
 * setters, modelDescription.xml and documentation; and the Python mirror
 * contarm/model/arm_params_table.py (ArmParams, the ctypes struct). Adding a
 * parameter is one row here plus its physics.
 *
 *   X(ctx, field, dims, type, default, lo, hi, unit, quantity, description)
 *
 *   ctx        passed through unchanged (lets another table embed this one)
 *   field      the C field and the FMI name (elements "field[k]", k from 1)
 *   dims       empty for a scalar, [n] for an array of n
 *   type       REAL, INT, BOOL or ENUM("label0|label1|..."), see param_rows.h
 *   default    an expression; i is the element index (0-based) where it is used
 *   lo, hi     UNBOUNDED, GT(x) / GE(x), LT(x) / LE(x): what validation enforces
 *              (every REAL must also be finite); checks between fields are
 *              written by hand in params.c
 *   unit       as in modelDescription.xml ("" dimensionless)
 *   quantity   Modelica-style quantity name ("" none)
 *
 * ARM_PARAMS_TABLE is the concatenation of ARM_PARAMS_SECTION_TABLE (what
 * each section of a multi-section arm has its own value of: ARM_PARAMS_NSECTION
 * scalar rows, first) and ARM_PARAMS_SHARED_TABLE (one value for the whole arm).
 *
 * Needs ARM_MAX_QUAD, ARM_MAX_MSF_ORDER and the enum constants of arm.h.
 */
#ifndef ARM_PARAMS_TABLE_H
#define ARM_PARAMS_TABLE_H

/* The parameters of one section: in an arm of several sections (chain.h,
   docs/model.md section 10) each section has its own value of each (all scalars). */
#define ARM_PARAMS_SECTION_TABLE(X, ctx)                                                  \
    X(ctx, L0, , REAL, 0.15, GT(0), UNBOUNDED, "m", "Length", "actuator length at l = 0") \
    X(ctx, r, , REAL, 0.009, GT(0), UNBOUNDED, "m", "Length",                             \
      "actuator pitch radius (and slice radius)")                                         \
    X(ctx, l_min, , REAL, 0.0, UNBOUNDED, UNBOUNDED, "m", "Length",                       \
      "lower mechanical limit of each l[i]")                                              \
    X(ctx, l_max, , REAL, 0.044, UNBOUNDED, UNBOUNDED, "m", "Length",                     \
      "upper mechanical limit of each l[i]")                                              \
    X(ctx, m0, , REAL, 0.05, GT(0), UNBOUNDED, "kg", "Mass", "construction mass")         \
    X(ctx, r_h, , REAL, 0.005, GE(0), UNBOUNDED, "m", "Length",                           \
      "actuator bore radius (water inside the actuators)")                                \
    X(ctx, k1, , REAL, 700.0, GE(0), UNBOUNDED, "N/m", "TranslationalSpringConstant",     \
      "actuator stiffness inside the limits")                                             \
    X(ctx, k2, , REAL, 1e6, GE(0), UNBOUNDED, "N/m", "TranslationalSpringConstant",       \
      "actuator stiffness beyond the limits")                                             \
    X(ctx, K_b, , REAL, 0.1, GE(0), UNBOUNDED, "N.m/rad", "RotationalSpringConstant",     \
      "bending stiffness")                                                                \
    X(ctx, d, , REAL, 15.0, GE(0), UNBOUNDED, "N.s/m", "TranslationalDampingConstant",    \
      "inherent joint-space damping")

/* The parameters of the whole arm: one value for every section. */
#define ARM_PARAMS_SHARED_TABLE(X, ctx)                                                            \
    X(ctx, rho_w, , REAL, 1000.0, GE(0), UNBOUNDED, "kg/m3", "Density", "density of water")        \
    X(ctx, g_vec, [3], REAL, ((i) == 2 ? -9.81 : 0.0), UNBOUNDED, UNBOUNDED, "m/s2",               \
      "Acceleration", "gravity in the base frame (x, y, z)")                                       \
    X(ctx, in_water, , BOOL, 0, UNBOUNDED, UNBOUNDED, "", "", "in water: buoyancy, drag and lift") \
    X(ctx, C_n, , REAL, 1.2, GE(0), UNBOUNDED, "", "", "normal (cross-flow) drag coefficient")     \
    X(ctx, C_f, , REAL, 0.02, GE(0), UNBOUNDED, "", "", "skin-friction coefficient")               \
    X(ctx, C_top, , REAL, 1.17, GE(0), UNBOUNDED, "", "", "drag coefficient of the top plate")     \
    X(ctx, added_mass, , BOOL, 0, UNBOUNDED, UNBOUNDED, "", "",                                    \
      "added mass of the entrained water (in water only)")                                         \
    X(ctx, C_a, , REAL, 1.0, GE(0), UNBOUNDED, "", "", "added-mass coefficient")                   \
    X(ctx, kinematics, , ENUM("exact|msf"), ARM_KINEMATICS_EXACT, GE(0), LE(1), "", "",            \
      "kinematics: 0 exact, 1 msf (modal Taylor form)")                                            \
    X(ctx, msf_order, , INT, 8, GE(1), LE(ARM_MAX_MSF_ORDER), "", "",                              \
      "total Taylor degree of the msf form")                                                       \
    X(ctx, limit_law, , ENUM("continuous|paper"), ARM_LIMIT_CONTINUOUS, GE(0), LE(1), "", "",      \
      "elastic law at the limits: 0 continuous, 1 paper")                                          \
    X(ctx, n_quad, , INT, 12, GE(4), LE(ARM_MAX_QUAD), "", "",                                     \
      "Gauss-Legendre nodes along the backbone")

/* Every parameter of a section's arm_params: the per-section rows first. */
#define ARM_PARAMS_TABLE(X, ctx) ARM_PARAMS_SECTION_TABLE(X, ctx) ARM_PARAMS_SHARED_TABLE(X, ctx)

#endif /* ARM_PARAMS_TABLE_H */
