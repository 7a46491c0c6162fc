/* solve/harmonic_ampl.c: the amplitude fixed point of a harmonic grid point (contract 10.2).
 *
 * Each amplitude axis q has a rate k g(f, A_q) that belongs to its own response amplitude:
 * A_q = |d_q(A)|. From A = the first entries' amplitudes, every step solves the point at
 * the current A (the caller's solve) and takes the residual r = |d(A)| - A. The first step
 * is plain (A <- |d|); the others are secant steps on each axis' residual r_q(A_q) (Anderson
 * mixing of depth one, axis by axis), which converge where the plain iteration's slope is
 * steeper than 1 (strongly softening rates near a resonance) and in a few steps where it
 * converges anyway; after a secant step that made |r| grow, a damped half step. An amplitude a step would make negative is halved instead. Converged when every |r_q| <= 1e-8
 * max(A_q, |d_q|): the last solve is the answer. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "solve/harmonic_ampl.h"
#include "model/problem_impl.h"

struct vo_hampl {
    size_t na;
    size_t *axis;      /* na: 3 mount + axis */
    double *A0;        /* na: the first entries' amplitudes (the start at every point) */
    double *x, *d, *r, *xp, *rp;   /* na each: amplitudes, |d|, residual, the previous two */
    int maxit, iters;
};

vo_hampl *vo_hampl_create(const vibopt_problem *p)
{
    size_t na = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            na += p->mounts[i].dyn[a].kind == VO_DYN_AMPL;
    if (na == 0)
        return NULL;
    vo_hampl *h = calloc(1, sizeof *h);
    if (!h)
        return NULL;
    h->na = na;
    h->maxit = VO_HAMPL_MAXIT;
    h->axis = malloc(na * sizeof *h->axis);
    h->A0 = malloc(6 * na * sizeof(double));
    if (!h->axis || !h->A0) {
        vo_hampl_free(h);
        return NULL;
    }
    h->x = h->A0 + na;
    h->d = h->x + na;
    h->r = h->d + na;
    h->xp = h->r + na;
    h->rp = h->xp + na;
    size_t q = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (size_t a = 0; a < 3; a++)
            if (p->mounts[i].dyn[a].kind == VO_DYN_AMPL) {
                h->axis[q] = 3 * i + a;
                h->A0[q++] = p->mounts[i].dyn[a].ampl[0];
            }
    return h;
}

void vo_hampl_free(vo_hampl *h)
{
    if (!h)
        return;
    free(h->axis);
    free(h->A0);
    free(h);
}

size_t vo_hampl_count(const vo_hampl *h) { return h ? h->na : 0; }
size_t vo_hampl_axis(const vo_hampl *h, size_t q) { return h->axis[q]; }
int vo_hampl_iterations(const vo_hampl *h) { return h ? h->iters : 0; }

void vo_hampl_set_maxit(vo_hampl *h, int maxit)
{
    if (h)
        h->maxit = maxit >= 1 ? maxit : 1;
}

/* |r_q| relative to the larger of A_q and |d_q| (0 when both are 0) */
static double rel(const vo_hampl *h, size_t q)
{
    double s = fmax(fabs(h->x[q]), fabs(h->d[q]));
    return s > 0 ? fabs(h->r[q]) / s : 0;
}

static double norm2(const double *v, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += v[i] * v[i];
    return s;
}

/* The next amplitudes into h->x from the current x, r and (when mix) the previous xp, rp:
 * per axis a secant step on r_q(A_q) (the plain step where the secant is flat), or, when
 * damp, half the plain step; the current ones become the previous. */
static void step(vo_hampl *h, int mix, int damp)
{
    for (size_t q = 0; q < h->na; q++) {
        double x = h->x[q], r = h->r[q], dr = r - h->rp[q], next = x + r;
        if (damp)
            next = x + 0.5 * r;
        else if (mix && dr != 0)
            next = x - r * (x - h->xp[q]) / dr;
        if (!isfinite(next))
            next = h->d[q];
        if (next < 0)
            next = 0.5 * x;
        h->xp[q] = x;
        h->rp[q] = r;
        h->x[q] = next;
    }
}

vibopt_status vo_hampl_solve(vo_hampl *h, const vibopt_problem *p, const char *name,
                             double f, vo_hampl_solve_fn solve, void *ctx, char *msg,
                             size_t len)
{
    size_t n = h->na;
    for (size_t q = 0; q < n; q++)
        h->x[q] = h->A0[q];
    double last = INFINITY;
    int secant = 0;   /* the current amplitudes came from a secant step */
    for (h->iters = 1; h->iters <= h->maxit; h->iters++) {
        vibopt_status st = solve(ctx, h->x, h->d);
        if (st != VIBOPT_OK)
            return st;
        int done = 1;
        for (size_t q = 0; q < n; q++) {
            h->r[q] = h->d[q] - h->x[q];
            done &= rel(h, q) <= VO_HAMPL_TOL;
        }
        if (done)
            return VIBOPT_OK;
        if (h->iters == h->maxit)
            break;
        double now = norm2(h->r, n);
        int grew = secant && now > last;
        secant = h->iters > 1 && !grew;
        step(h, secant, grew);
        last = now;
    }
    h->iters = h->maxit;
    size_t worst = 0;
    for (size_t q = 1; q < n; q++)
        if (rel(h, q) > rel(h, worst))
            worst = q;
    size_t m = h->axis[worst] / 3, a = h->axis[worst] % 3;
    snprintf(msg, len, "harmonic %s: the amplitude-dependent rates do not converge at %.6g Hz: "
             "mount %s, axis %c: its rate taken at %.6g m gives a response of %.6g m (relative "
             "difference %.3g > %g) after %d solves", name, f, p->mounts[m].name, "uvw"[a],
             h->x[worst], h->d[worst], rel(h, worst), VO_HAMPL_TOL, h->maxit);
    return VIBOPT_ENUMERIC;
}
