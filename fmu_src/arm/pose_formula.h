/*
 * pose_formula.h -- the slice pose (MODEL.md section 2) written once and
 * instantiated for each jet type by kinematics.c, which defines:
 *   POSE_JET       the jet type (jet or djet)
 *   POSE_OP(name)  its operations (jet_mul, djet_mul, ...)
 *   POSE_RESULT    the struct with members POSE_JET R[9], p[3]
 *   POSE_FUNCTION  the name of the static function to define
 * Not a header of its own: included only by kinematics.c, twice.
 */
static POSE_JET POSE_OP(one_minus)(POSE_JET x)
{
    return POSE_OP(lin2)(POSE_OP(const)(1.0), 1.0, x, -1.0);
}

static void POSE_FUNCTION(const arm_model *model, const double u[3], const double udot[3],
                          double xi, POSE_RESULT *pose)
{
    const POSE_JET sigma = POSE_OP(var)(u[0], 0, udot[0]);
    const POSE_JET a = POSE_OP(var)(u[1], 1, udot[1]);
    const POSE_JET b = POSE_OP(var)(u[2], 2, udot[2]);
    const double xi2 = xi * xi;

    const POSE_JET aa = POSE_OP(mul)(a, a), ab = POSE_OP(mul)(a, b), bb = POSE_OP(mul)(b, b);
    const POSE_JET y = POSE_OP(scale)(POSE_OP(add)(aa, bb), xi2);

    /* exact mode: the six shape functions are two, f1 and f2 */
    const int exact = model->p.kinematics == ARM_KINEMATICS_EXACT;
    double f[ARM_SF_COUNT][3];
    arm_shape_functions_eval(model, y.v, f);
    POSE_JET F[ARM_SF_COUNT];
    for (int k = 0; k < (exact ? 2 : ARM_SF_COUNT); k++) {
        F[k] = POSE_OP(compose)(y, f[k][0], f[k][1], f[k][2]);
    }

    const POSE_JET F1 = POSE_OP(scale)(F[ARM_SF_F1_ROT], xi);
    const POSE_JET F2 = POSE_OP(scale)(F[ARM_SF_F2_ROT], xi2);
    const POSE_JET F1a = POSE_OP(mul)(F1, a), F1b = POSE_OP(mul)(F1, b);
    const POSE_JET F2aa = POSE_OP(mul)(F2, aa), F2ab = POSE_OP(mul)(F2, ab);
    const POSE_JET F2bb = POSE_OP(mul)(F2, bb);

    pose->R[0] = POSE_OP(one_minus)(F2aa);
    pose->R[1] = POSE_OP(scale)(F2ab, -1.0);
    pose->R[2] = F1a;
    pose->R[3] = pose->R[1];
    pose->R[4] = POSE_OP(one_minus)(F2bb);
    pose->R[5] = F1b;
    pose->R[6] = POSE_OP(scale)(F1a, -1.0);
    pose->R[7] = POSE_OP(scale)(F1b, -1.0);
    pose->R[8] = POSE_OP(one_minus)(POSE_OP(add)(F2aa, F2bb));

    /* g_i = L0 f_i + sigma f_i, each f_i its own series in msf mode */
    const double L0 = model->p.L0;
    POSE_JET g1, g2;
    if (exact) {
        const POSE_JET s = POSE_OP(add)(sigma, POSE_OP(const)(L0));
        g1 = POSE_OP(mul)(s, F[ARM_SF_F1_ROT]);
        g2 = POSE_OP(mul)(s, F2);
    } else {
        g1 = POSE_OP(add)(POSE_OP(scale)(F[ARM_SF_F1_POS_L0], L0),
                          POSE_OP(mul)(sigma, F[ARM_SF_F1_POS_EXT]));
        g2 = POSE_OP(scale)(POSE_OP(add)(POSE_OP(scale)(F[ARM_SF_F2_POS_L0], L0),
                                         POSE_OP(mul)(sigma, F[ARM_SF_F2_POS_EXT])), xi2);
    }
    pose->p[0] = POSE_OP(mul)(a, g2);
    pose->p[1] = POSE_OP(mul)(b, g2);
    pose->p[2] = POSE_OP(scale)(g1, xi);
}

#undef POSE_JET
#undef POSE_OP
#undef POSE_RESULT
#undef POSE_FUNCTION
