/* design/term_center_of_stiffness.c: the center_of_stiffness objective term: the mean over the
 * bodies of the distance of the least-squares centre of stiffness from the COG, per the RMS
 * distance of the body's mounts. */
#include <math.h>
#include "design/term_impl.h"
#include "solve/assemble_impl.h"

/* 3x3 symmetric solve by Cramer's rule; 0 when (numerically) singular. */
static int solve3(const double A[9], const double b[3], double x[3])
{
    double c0 = A[4] * A[8] - A[5] * A[7], c1 = A[5] * A[6] - A[3] * A[8],
           c2 = A[3] * A[7] - A[4] * A[6];
    double det = A[0] * c0 + A[1] * c1 + A[2] * c2;
    double scale = fabs(A[0]) + fabs(A[4]) + fabs(A[8]);
    if (!(fabs(det) > 1e-14 * scale * scale * scale))
        return 0;
    double inv[9] = {c0, A[2] * A[7] - A[1] * A[8], A[1] * A[5] - A[2] * A[4],
                     c1, A[0] * A[8] - A[2] * A[6], A[2] * A[3] - A[0] * A[5],
                     c2, A[1] * A[6] - A[0] * A[7], A[0] * A[4] - A[1] * A[3]};
    for (int i = 0; i < 3; i++)
        x[i] = (inv[i * 3] * b[0] + inv[i * 3 + 1] * b[1] + inv[i * 3 + 2] * b[2]) / det;
    return 1;
}

/* The least-squares centre of stiffness of README 'What the results mean' (as
 * vibopt_center_of_stiffness, whose LAPACKE_dgelsd allocates) through the 3x3 normal
 * equations of the same 9x3 system. */
int vo_center_of_stiffness_fast(const vibopt_problem *p, size_t body, double c[3])
{
    return vo_center_of_stiffness_sys(p, NULL, body, c);
}

int vo_center_of_stiffness_sys(const vibopt_problem *p, const vibopt_system *s, size_t body,
                               double c[3])
{
    double D[27], A[9];
    vo_cos_system_maps(p, s, body, D, A);
    double N[9] = {0}, rhs[3] = {0};
    /* D's row (a, b) is zero in column b (vo_cos_system_maps): those products are left out,
     * exact zeros all (unrolled, the test is the compiler's, not the loop's) */
#pragma GCC unroll 9
    for (int r = 0; r < 9; r++)
#pragma GCC unroll 3
        for (int i = 0; i < 3; i++) {
            if (r % 3 == i)
                continue;
            rhs[i] += D[r * 3 + i] * A[r];
#pragma GCC unroll 3
            for (int j = 0; j < 3; j++)
                if (r % 3 != j)
                    N[i * 3 + j] += D[r * 3 + i] * D[r * 3 + j];
        }
    return solve3(N, rhs, c);
}

/* Mean over bodies of |c - cog| / L, L the RMS distance of the body's mounts from its
 * COG; bodies without mounts or with a singular translational stiffness are skipped. */
double vo_term_center_of_stiffness(const vibopt_problem *p, const vibopt_system *s)
{
    double sum = 0;
    size_t cnt = 0;
    for (size_t b = 0; b < p->nbodies; b++) {
        const double *g = p->bodies[b].cog;
        double c[3], L = vo_body_mount_rms(p, b);
        if (L <= 0 || !vo_center_of_stiffness_sys(p, s, b, c))
            continue;
        double d = sqrt((c[0] - g[0]) * (c[0] - g[0]) + (c[1] - g[1]) * (c[1] - g[1]) +
                        (c[2] - g[2]) * (c[2] - g[2]));
        sum += d / L;
        cnt++;
    }
    return cnt ? sum / (double)cnt : 0.0;
}

static double eval(vibopt_objective *o, const vibopt_modes *m)
{
    (void)m;
    return vo_term_center_of_stiffness(o->lin, o->sys);
}

const vo_term_impl vo_term_impl_center_of_stiffness = {
    VO_NEEDS_MODES, "the RMS distance of the body's mounts from its COG", eval};
