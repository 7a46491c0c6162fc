/* solve/tra.c: the torque roll axis of the powertrain body and its roll mode (README, "What the results mean": torque roll axis). */
#include <math.h>
#include <string.h>
#include "vibopt/tra.h"
#include "model/problem_impl.h"
#include "core/blas.h"

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static void normalise3(double v[3])
{
    double n = sqrt(dot3(v, v));
    if (n > 0)
        for (int i = 0; i < 3; i++)
            v[i] /= n;
}

static double angle_between(const double a[3], const double b[3])
{
    double c = dot3(a, b) / sqrt(dot3(a, a) * dot3(b, b));
    return acos(c > 1 ? 1 : c < -1 ? -1 : c);
}

/* J^-1 e through the adjugate: J is a 3x3 inertia tensor (symmetric positive definite by
 * the reader's checks), so its determinant is positive and only the direction matters. */
static void inverse_times(const double J[9], const double e[3], double x[3])
{
    double adj[9] = {J[4] * J[8] - J[5] * J[7], J[2] * J[7] - J[1] * J[8],
                     J[1] * J[5] - J[2] * J[4], J[5] * J[6] - J[3] * J[8],
                     J[0] * J[8] - J[2] * J[6], J[2] * J[3] - J[0] * J[5],
                     J[3] * J[7] - J[4] * J[6], J[1] * J[6] - J[0] * J[7],
                     J[0] * J[4] - J[1] * J[3]};
    for (int i = 0; i < 3; i++)
        x[i] = dot3(adj + 3 * i, e);
}

/* The roll mode: eta_r = phi_r^T T, T the unit crank torque, which acts on the body's
 * rotational DOFs only (DOFs are at the COG), so eta_r = theta_r . e_c. eta_r is the modal
 * velocity a unit torque impulse gives mode r, so eta_r^2 / 2 is that mode's kinetic energy. */
static void roll_mode(const vibopt_modes *m, size_t body, vibopt_tra *t)
{
    double best = -1, sum = 0;
    size_t roll = 0;
    for (size_t r = 0; r < m->n; r++) {
        double eta = dot3(m->phi + r * m->n + 6 * body + 3, t->crank_axis);
        sum += eta * eta;
        if (eta * eta > best) {
            best = eta * eta;
            roll = r;
        }
    }
    if (!(best > 0))
        return; /* a torque excites no mode: no roll mode (0, its figures NaN) */
    t->roll_mode = roll + 1; /* the mode's number, 1-based (libvibopt(3), CONVENTIONS) */
    t->torque_decoupling = best / sum;
    t->roll_mode_frequency_hz = m->freq_hz[roll];
}

/* Angle and axis of the roll mode: the rigid motion u + theta x (x - cog) leaves the line
 * through cog + theta x u / |theta|^2 along theta moving only along itself. */
static void roll_axis(const vibopt_problem *p, const vibopt_modes *m, vibopt_tra *t)
{
    const double *q = m->phi + (t->roll_mode - 1) * m->n + 6 * t->body;
    double th[3] = {q[3], q[4], q[5]}, c[3];
    double th2 = dot3(th, th);
    const double *g = p->bodies[t->body].cog;
    cross3(th, q, c);
    for (int i = 0; i < 3; i++)
        t->axis_point[i] = g[i] + (th2 > 0 ? c[i] / th2 : 0);
    t->axis_offset = th2 > 0 ? sqrt(dot3(c, c)) / th2 : 0;
    memcpy(t->mode_axis, th, sizeof th);
    normalise3(t->mode_axis);
    if (dot3(t->mode_axis, t->direction) < 0)
        for (int i = 0; i < 3; i++)
            t->mode_axis[i] = -t->mode_axis[i];
    t->roll_mode_angle = th2 > 0 ? angle_between(t->mode_axis, t->direction) : acos(0.0);
}

/* Nothing computed: every number NaN, no body (VIBOPT_NOT_FOUND), no roll mode (0). */
static void none(vibopt_tra *t)
{
    memset(t, 0, sizeof *t);
    t->body = VIBOPT_NOT_FOUND;
    t->roll_mode = 0;
    t->angle_to_crank = t->roll_mode_frequency_hz = t->torque_decoupling = NAN;
    t->roll_mode_angle = t->axis_offset = NAN;
    for (int i = 0; i < 3; i++)
        t->crank_axis[i] = t->direction[i] = t->mode_axis[i] = t->axis_point[i] = NAN;
}

vibopt_status vibopt_tra_compute(const vibopt_problem *p, size_t body, const vibopt_modes *m,
                                 vibopt_tra *t)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(t, VIBOPT_EARG);
    none(t);
    if (!p || !m || body >= p->nbodies || m->n < 6 * (body + 1))
        return VIBOPT_EARG;
    t->body = body;
    memcpy(t->crank_axis, p->engine.crank_axis, sizeof t->crank_axis);
    if (dot3(t->crank_axis, t->crank_axis) == 0)
        t->crank_axis[0] = 1;
    normalise3(t->crank_axis);
    inverse_times(p->bodies[body].J, t->crank_axis, t->direction);
    normalise3(t->direction);
    if (dot3(t->direction, t->crank_axis) < 0)
        for (int i = 0; i < 3; i++)
            t->direction[i] = -t->direction[i];
    t->angle_to_crank = angle_between(t->direction, t->crank_axis);
    roll_mode(m, body, t);
    if (t->roll_mode)
        roll_axis(p, m, t);
    return VIBOPT_OK;
}
