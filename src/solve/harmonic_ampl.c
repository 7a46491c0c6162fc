/* solve/harmonic_ampl.c: the amplitude fixed point of a harmonic grid point (contract 10.2).
 *
 * Each amplitude axis q has a rate k g(f, A_q) that belongs to its own response amplitude:
 * A_q = |d_q(A)|. The rate depends on A_q only through t_q = A_q clamped to the entries'
 * range [A_first, A_last] (the end entries hold outside), so the iteration runs on
 * u = log t in that box: from the first entries (u = log A_first), each step solves the point
 * at t = exp(u) (the caller's solve, with every entry's rate at f computed once a point and
 * interpolated in u) and takes g = log clamp(|d|), the residual f = g - u.
 * The first step is plain (u <- g); the following are Anderson mixing of depth up to 5 on the
 * whole vector (u <- g - dG gamma - (1 - beta)(f - dF gamma), gamma the least-squares fit
 * of f by the last differences dF; the log makes the rates linear in u between entries); an
 * axis whose proposal leaves the box takes its plain step g_q instead (clamping it stalls at
 * the box's end). A step after which |f| grew halves the mixing beta (down to 1/4; doubled
 * again after a decrease), and a second growth in a row restarts the history (a damped
 * plain step u + beta f); a step that would not move (a degenerate history) is the plain
 * one. The plain iteration alone diverges where rates soften strongly with amplitude near a
 * resonance (its slope below -1); the mixing converges there, and in a few steps where the
 * plain one would anyway.
 * Converged when every |g_q - u_q| <= 1e-8, so |clamp(|d_q|) - t_q| <= 1e-8
 * max(t_q, clamp(|d_q|)): the rate of every axis is that of its own |d| to 1e-8 (exactly
 * where |d| lies beyond an end entry), and the last solve is the answer.
 * The default (vo_hampl_solve_newton) starts from the same first entries and takes
 * Newton's steps (I - J) du = f with the caller's exact Jacobian J = dg/du, to the same
 * check; a step after which |f| did not fall is halved (3 times running at most, then
 * given up); where NEWTON_MAX solves do not converge, I - J is singular or a solve is, the
 * point goes by the iteration above, its solves as if alone (the caller's reset). No point
 * starts from another's answer: each is the fixed point reached from its first entries. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "solve/harmonic_ampl.h"
#include "model/problem_impl.h"

#define DEPTH 5   /* Anderson's history */
#define NEWTON_MAX 12   /* Newton's solves before the plain iteration from the first entries */
#define HALVINGS 3      /* Newton: the halvings of one step before that */

struct vo_hampl {
    size_t na;
    size_t *axis;      /* na: 3 mount + axis */
    double *lo, *hi;   /* na: log of the first and last entries' amplitudes (the box) */
    double *u, *u0, *t, *d;       /* na each: log t, Newton's accepted u, t, |d| */
    double *G, *F;     /* (DEPTH + 1) na each: the last iterates' g and f, ring by k */
    double *Q;         /* DEPTH na: the differences of f orthonormalised (anderson) */
    size_t *off;       /* na + 1: axis q's entries at off[q] .. off[q + 1] in gre, gim */
    double *gre, *gim; /* k_t g_e(f) of every entry at the current point (vo_hampl_solve) */
    double *la;        /* log of every entry's amplitude, by off */
    double *A0, *A1;   /* na: the first and last entries' amplitudes (m) */
    int maxit, iters;
    size_t total, points;   /* solves and points since create */
    /* Newton's steps (vo_hampl_solve_newton) */
    int newton;             /* 1: on (vo_hampl_set_newton) */
    size_t *S;              /* na: the axes of a Newton step */
    double *J, *A;          /* na x na: the Jacobian on S; I - J (eliminated) and na more */
    double *du;             /* na: the Newton step (0 off S) */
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
    h->newton = 1;
    size_t ne = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            if (p->mounts[i].dyn[a].kind == VO_DYN_AMPL)
                ne += p->mounts[i].dyn[a].nampl;
    h->axis = malloc(na * sizeof *h->axis);
    h->off = malloc((na + 1) * sizeof *h->off);
    h->gre = malloc((3 * ne + 2 * na) * sizeof(double));
    h->gim = h->gre ? h->gre + ne : NULL;
    h->la = h->gre ? h->gim + ne : NULL;
    h->A0 = h->gre ? h->la + ne : NULL;
    h->A1 = h->gre ? h->A0 + na : NULL;
    h->lo = malloc((6 + 2 * (DEPTH + 1) + DEPTH) * na * sizeof(double));
    h->du = malloc((2 + 2 * na) * na * sizeof(double));
    h->S = malloc(na * sizeof *h->S);
    if (!h->axis || !h->lo || !h->off || !h->gre || !h->du || !h->S) {
        vo_hampl_free(h);
        return NULL;
    }
    h->hi = h->lo + na;
    h->u = h->hi + na;
    h->u0 = h->u + na;
    h->t = h->u0 + na;
    h->d = h->t + na;
    h->G = h->d + na;
    h->F = h->G + (DEPTH + 1) * na;
    h->Q = h->F + (DEPTH + 1) * na;
    h->J = h->du + na;
    h->A = h->J + na * na;
    size_t q = 0;
    h->off[0] = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (size_t a = 0; a < 3; a++)
            if (p->mounts[i].dyn[a].kind == VO_DYN_AMPL) {
                const vo_dyn *d = &p->mounts[i].dyn[a];
                h->axis[q] = 3 * i + a;
                h->off[q + 1] = h->off[q] + d->nampl;
                for (size_t e = 0; e < d->nampl; e++)
                    h->la[h->off[q] + e] = log(d->ampl[e]);
                h->A0[q] = d->ampl[0];
                h->A1[q] = d->ampl[d->nampl - 1];
                h->lo[q] = log(d->ampl[0]);
                h->hi[q++] = log(d->ampl[d->nampl - 1]);
            }
    return h;
}

void vo_hampl_free(vo_hampl *h)
{
    if (!h)
        return;
    free(h->axis);
    free(h->off);
    free(h->gre);
    free(h->lo);
    free(h->du);
    free(h->S);
    free(h);
}

int vo_hampl_matches(const vo_hampl *h, const vibopt_problem *p)
{
    size_t q = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        for (size_t a = 0; a < 3; a++) {
            const vo_dyn *d = &p->mounts[i].dyn[a];
            if (d->kind != VO_DYN_AMPL)
                continue;
            if (!h || q >= h->na || h->axis[q] != 3 * i + a ||
                h->off[q + 1] - h->off[q] != d->nampl)
                return 0;
            for (size_t e = 0; e < d->nampl; e++)
                if (h->la[h->off[q] + e] != log(d->ampl[e]))
                    return 0;
            q++;
        }
    return q == vo_hampl_count(h);
}

void vo_hampl_inherit(vo_hampl *h, const vo_hampl *from)
{
    if (!h || !from)
        return;
    h->maxit = from->maxit;
    h->newton = from->newton;
    h->total = from->total;
    h->points = from->points;
}

size_t vo_hampl_count(const vo_hampl *h) { return h ? h->na : 0; }
size_t vo_hampl_axis(const vo_hampl *h, size_t q) { return h->axis[q]; }
int vo_hampl_iterations(const vo_hampl *h) { return h ? h->iters : 0; }
double vo_hampl_response(const vo_hampl *h, size_t q) { return h->d[q]; }

void vo_hampl_totals(const vo_hampl *h, size_t *solves, size_t *points)
{
    *solves = h ? h->total : 0;
    *points = h ? h->points : 0;
}

void vo_hampl_rate(const vo_hampl *h, size_t q, double lnA, double *re, double *im)
{
    /* vo_dyn_ampl_weight's interval and weight, in log amplitude */
    size_t e = h->off[q], last = h->off[q + 1] - 1;
    double t = 0;
    if (lnA >= h->la[last]) {
        e = last;
    } else if (lnA > h->la[e]) {
        while (e + 2 <= last && h->la[e + 1] <= lnA)
            e++;
        t = (lnA - h->la[e]) / (h->la[e + 1] - h->la[e]);
    }
    *re = h->gre[e];
    *im = h->gim[e];
    if (t != 0) {
        *re += t * (h->gre[e + 1] - h->gre[e]);
        *im += t * (h->gim[e + 1] - h->gim[e]);
    }
}

void vo_hampl_slope(const vo_hampl *h, size_t q, double lnA, double *re, double *im)
{
    size_t e = h->off[q], last = h->off[q + 1] - 1;
    if (e == last) {   /* one entry: the rate holds */
        *re = *im = 0;
        return;
    }
    while (e + 2 <= last && h->la[e + 1] <= lnA)   /* vo_hampl_rate's interval */
        e++;
    double span = h->la[e + 1] - h->la[e];
    *re = (h->gre[e + 1] - h->gre[e]) / span;
    *im = (h->gim[e + 1] - h->gim[e]) / span;
}

void vo_hampl_set_newton(vo_hampl *h, int on)
{
    if (h)
        h->newton = on != 0;
}

/* every entry's k_t g_e(f) of every axis into gre, gim */
static void entry_rates(vo_hampl *h, const vibopt_problem *p, double f)
{
    for (size_t q = 0; q < h->na; q++) {
        const vo_mount *mt = &p->mounts[h->axis[q] / 3];
        size_t a = h->axis[q] % 3;
        const vo_dyn *d = &mt->dyn[a];
        for (size_t e = 0; e < d->nampl; e++) {
            double re, im;
            vo_dyn_g(&d->entry[e], f, &re, &im);
            h->gre[h->off[q] + e] = mt->k[a] * re;
            h->gim[h->off[q] + e] = mt->k[a] * im;
        }
    }
}

void vo_hampl_set_maxit(vo_hampl *h, int maxit)
{
    if (h)
        h->maxit = maxit >= 1 ? maxit : 1;
}

static double clampd(double x, double lo, double hi)
{
    return x < lo ? lo : x > hi ? hi : x;
}

/* axis q's relative difference between its amplitude t and its clamped response */
static double rel(const vo_hampl *h, size_t q)
{
    double c = clampd(h->d[q], h->A0[q], h->A1[q]), s = fmax(h->t[q], c);
    return s > 0 ? fabs(c - h->t[q]) / s : 0;
}

static double norm2(const double *v, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += v[i] * v[i];
    return s;
}

/* The next u from the m (<= DEPTH) differences of the history ending at slot k, with mixing
 * beta: gamma the least-squares fit of F_k by the differences dF (modified Gram-Schmidt; a
 * difference the others already span to 1e-10 is left out), u = g_k - dG gamma -
 * (1 - beta)(F_k - dF gamma); m = 0 is the (damped) plain step u + beta F_k. An axis
 * whose proposal leaves the box takes its plain step g_k instead. */
static void anderson(vo_hampl *h, size_t k, size_t m, double beta)
{
    size_t n = h->na, R = DEPTH + 1;
    const double *Fk = h->F + (k % R) * n, *Gk = h->G + (k % R) * n;
    double Rm[DEPTH][DEPTH], c[DEPTH], gam[DEPTH];
    int keep[DEPTH];
    for (size_t j = 0; j < m; j++) {   /* column j: F_{k-j} - F_{k-j-1} */
        const double *a = h->F + ((k - j) % R) * n, *b = h->F + ((k - j - 1) % R) * n;
        double *qj = h->Q + j * n, n0 = 0, nj = 0;
        for (size_t q = 0; q < n; q++) {
            qj[q] = a[q] - b[q];
            n0 += qj[q] * qj[q];
        }
        for (size_t i = 0; i < j; i++) {
            Rm[i][j] = 0;
            if (!keep[i])
                continue;
            const double *qi = h->Q + i * n;
            double r = 0;
            for (size_t q = 0; q < n; q++)
                r += qi[q] * qj[q];
            Rm[i][j] = r;
            for (size_t q = 0; q < n; q++)
                qj[q] -= r * qi[q];
        }
        for (size_t q = 0; q < n; q++)
            nj += qj[q] * qj[q];
        keep[j] = nj > 1e-20 * n0 && nj > 0;
        Rm[j][j] = keep[j] ? sqrt(nj) : 1;
        for (size_t q = 0; keep[j] && q < n; q++)
            qj[q] /= Rm[j][j];
        c[j] = 0;
        for (size_t q = 0; keep[j] && q < n; q++)
            c[j] += qj[q] * Fk[q];
    }
    for (size_t j = m; j-- > 0;) {   /* R gamma = Q^T F_k over the kept columns */
        gam[j] = 0;
        if (!keep[j])
            continue;
        double v = c[j];
        for (size_t i = j + 1; i < m; i++)
            v -= keep[i] ? Rm[j][i] * gam[i] : 0;
        gam[j] = v / Rm[j][j];
    }
    for (size_t q = 0; q < n; q++) {
        double g = Gk[q], f = Fk[q];
        for (size_t j = 0; j < m; j++) {
            size_t s1 = ((k - j) % R) * n + q, s0 = ((k - j - 1) % R) * n + q;
            g -= (h->G[s1] - h->G[s0]) * gam[j];
            f -= (h->F[s1] - h->F[s0]) * gam[j];
        }
        double u = g - (1 - beta) * f;
        /* outside the box (or not finite): this axis' plain step, which lies inside */
        h->u[q] = isfinite(u) && u >= h->lo[q] && u <= h->hi[q] ? u : Gk[q];
    }
}

/* ---- Newton from the first entries (vo_hampl_solve_newton) ---------------------------- */

/* A x = b for the m x m A (row-major, overwritten) by Gaussian elimination with partial
 * pivoting, x into b; 0 when a pivot is zero or x not finite */
static int dense_solve(double *A, double *b, size_t m)
{
    for (size_t k = 0; k < m; k++) {
        size_t piv = k;
        for (size_t i = k + 1; i < m; i++)
            if (fabs(A[i * m + k]) > fabs(A[piv * m + k]))
                piv = i;
        if (!(fabs(A[piv * m + k]) > 0))
            return 0;
        if (piv != k) {
            for (size_t j = 0; j < m; j++) {
                double t = A[k * m + j];
                A[k * m + j] = A[piv * m + j];
                A[piv * m + j] = t;
            }
            double t = b[k];
            b[k] = b[piv];
            b[piv] = t;
        }
        for (size_t i = k + 1; i < m; i++) {
            double l = A[i * m + k] / A[k * m + k];
            for (size_t j = k + 1; j < m; j++)
                A[i * m + j] -= l * A[k * m + j];
            b[i] -= l * b[k];
        }
    }
    int ok = 1;
    for (size_t k = m; k-- > 0;) {
        double v = b[k];
        for (size_t j = k + 1; j < m; j++)
            v -= A[k * m + j] * b[j];
        b[k] = v / A[k * m + k];
        ok &= isfinite(b[k]);
    }
    return ok;
}

/* h->u = clamp(h->u0 + lam du) in the box, t = exp(u) (where u moves: off S, du = 0 and
 * u = u0 already) */
static void newton_move(vo_hampl *h, double lam)
{
    for (size_t q = 0; q < h->na; q++) {
        double u = clampd(h->u0[q] + lam * h->du[q], h->lo[q], h->hi[q]);
        if (u != h->u[q]) {
            h->u[q] = u;
            h->t[q] = exp(u);
        }
    }
}

/* Newton's step du (na, 0 off S) at the accepted iterate u0 from its residual F: (I - J) du
 * = F on the m axes S, J's rows from jac for those that follow u (|d| inside the box), the
 * row of I for those held at an end; 0 when I - J is singular */
static int newton_step(vo_hampl *h, vo_hampl_jac_fn jac, void *ctx, size_t m)
{
    jac(ctx, h->S, m, h->u0, h->J);
    double *b = h->A + m * m;
    for (size_t i = 0; i < m; i++) {
        size_t q = h->S[i];
        int follows = h->d[q] > h->A0[q] && h->d[q] < h->A1[q];
        for (size_t j = 0; j < m; j++)
            h->A[i * m + j] = (i == j) - (follows ? h->J[i * m + j] : 0);
        b[i] = h->F[q];
    }
    if (!dense_solve(h->A, b, m))
        return 0;
    memset(h->du, 0, h->na * sizeof *h->du);
    for (size_t i = 0; i < m; i++)
        h->du[h->S[i]] = b[i];
    return 1;
}

/* Newton from the first entries (at most NEWTON_MAX solves, within maxit): 1 converged
 * (the last solve at h->u), 0 not (the caller goes on by the plain iteration), -1 the solve
 * failed (*st). The axes S that move: those whose |d| lies inside their box and those not
 * yet at their clamped g. A step after which |f| did not fall is halved (from the same
 * iterate, at most HALVINGS times running). */
static int newton(vo_hampl *h, vo_hampl_solve_fn solve, vo_hampl_jac_fn jac, void *ctx,
                  vibopt_status *st)
{
    size_t n = h->na;
    double *G = h->G, *F = h->F, last = INFINITY, lam = 1;
    for (size_t q = 0; q < n; q++) {
        h->u[q] = h->lo[q];
        h->t[q] = h->A0[q];
    }
    for (int it = 0; it < NEWTON_MAX && h->iters < h->maxit; it++) {
        h->total++;
        h->iters++;
        *st = solve(ctx, h->t, h->u, h->d);
        if (*st != VIBOPT_OK)
            return -1;
        int done = 1;
        size_t m = 0;
        for (size_t q = 0; q < n; q++) {
            /* lo and hi are the end entries' log: no log where |d| is beyond them */
            int in = h->d[q] > h->A0[q] && h->d[q] < h->A1[q];
            G[q] = in ? clampd(log(h->d[q]), h->lo[q], h->hi[q])
                      : h->d[q] >= h->A1[q] ? h->hi[q] : h->d[q] <= h->A0[q] ? h->lo[q] : NAN;
            F[q] = G[q] - h->u[q];
            done &= fabs(F[q]) <= VO_HAMPL_TOL;
            if (in || F[q] != 0)
                h->S[m++] = q;
        }
        if (done)
            return 1;
        double now = norm2(F, n);
        if (!(now < last)) {   /* not fallen: half the step from the same iterate */
            if (lam <= 1.0 / (1 << HALVINGS) || !isfinite(now))
                return 0;
            lam *= 0.5;
            newton_move(h, lam);
            continue;
        }
        last = now;
        memcpy(h->u0, h->u, n * sizeof *h->u0);
        if (!newton_step(h, jac, ctx, m))
            return 0;
        lam = 1;
        newton_move(h, lam);
    }
    return 0;
}

vibopt_status vo_hampl_solve_newton(vo_hampl *h, const vibopt_problem *p, const char *name,
                                    double f, vo_hampl_solve_fn solve, vo_hampl_jac_fn jac,
                                    vo_hampl_reset_fn reset, void *ctx, char *msg, size_t len)
{
    if (!h->newton)
        return vo_hampl_solve(h, p, name, f, solve, ctx, msg, len);
    entry_rates(h, p, f);
    h->iters = 0;
    vibopt_status st = VIBOPT_OK;
    int r = newton(h, solve, jac, ctx, &st);
    if (r > 0) {
        h->points++;
        return VIBOPT_OK;
    }
    if (r < 0 && st != VIBOPT_ESINGULAR)   /* singular at a Newton iterate's rates: the
                                            * plain iteration's solves decide */
        return st;
    int spent = h->iters;   /* not there: the plain iteration from the first entries */
    if (reset)
        reset(ctx);
    st = vo_hampl_solve(h, p, name, f, solve, ctx, msg, len);
    h->iters += spent;
    return st;
}

vibopt_status vo_hampl_solve(vo_hampl *h, const vibopt_problem *p, const char *name,
                             double f, vo_hampl_solve_fn solve, void *ctx, char *msg,
                             size_t len)
{
    size_t n = h->na, R = DEPTH + 1, m = 0;
    for (size_t q = 0; q < n; q++)
        h->u[q] = h->lo[q];
    double last = INFINITY, beta = 1;
    int grew = 0;
    entry_rates(h, p, f);
    h->points++;
    for (h->iters = 1; h->iters <= h->maxit; h->iters++) {
        size_t k = (size_t)h->iters - 1;
        double *Gk = h->G + (k % R) * n, *Fk = h->F + (k % R) * n;
        for (size_t q = 0; q < n; q++)
            h->t[q] = exp(h->u[q]);
        h->total++;
        vibopt_status st = solve(ctx, h->t, h->u, h->d);
        if (st != VIBOPT_OK)
            return st;
        int done = 1;
        for (size_t q = 0; q < n; q++) {
            double c = clampd(h->d[q], h->A0[q], h->A1[q]);
            Gk[q] = clampd(log(c), h->lo[q], h->hi[q]);
            Fk[q] = Gk[q] - h->u[q];
            /* |c - t| / max(c, t) = 1 - exp(-|f|) <= |f| */
            done &= fabs(Fk[q]) <= VO_HAMPL_TOL;
        }
        if (done)
            return VIBOPT_OK;
        if (h->iters == h->maxit)
            break;
        double now = norm2(Fk, n);
        if (now > last) {   /* growth: less mixing; twice running, the history from here */
            beta = fmax(0.5 * beta, 0.25);
            m = grew ? 0 : m < DEPTH && m < k ? m + 1 : m;
            grew = 1;
        } else {
            beta = fmin(2 * beta, 1);
            m = m < DEPTH && m < k ? m + 1 : m;
            grew = 0;
        }
        last = now;
        double moved = 0;
        for (size_t q = 0; q < n; q++)
            h->t[q] = h->u[q];   /* t: scratch until the next solve */
        anderson(h, k, m, beta);
        for (size_t q = 0; q < n; q++)
            moved = fmax(moved, fabs(h->u[q] - h->t[q]));
        if (!(moved > 1e-14)) {   /* stalled (a degenerate history): the plain step */
            m = 0;
            anderson(h, k, 0, beta);
        }
    }
    size_t worst = 0;
    for (size_t q = 1; q < n; q++)
        if (rel(h, q) > rel(h, worst))
            worst = q;
    size_t mt = h->axis[worst] / 3, a = h->axis[worst] % 3;
    snprintf(msg, len, "the amplitude-dependent rates of harmonic %s do not converge at %.6g Hz: "
             "mount %s, axis %c: its rate taken at %.6g m gives a response of %.6g m (relative "
             "difference %.3g > %g) after %d solves", name, f, p->mounts[mt].name, "uvw"[a],
             h->t[worst], h->d[worst], rel(h, worst), VO_HAMPL_TOL, h->maxit);
    h->iters = h->maxit;
    return VIBOPT_ENUMERIC;
}
