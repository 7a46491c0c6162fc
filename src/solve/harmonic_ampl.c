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
 * starts from another's answer: each is the fixed point reached from its first entries.
 * Where both fail (the plain iteration's maxit solves, its message written), the fallback
 * (continuation) follows the branch that raising the excitation from zero reaches, again
 * from the point's own start and its solves as if alone: the response is linear in the load
 * at fixed rates, so at load factor exp(s) the residual is f(u; s) = clamp(log|d(u)| + s) -
 * u; at s0 = min_q (lo_q - log|d_q(lo)|) every |d| e^s is at most its first entry and u = lo
 * is exact. The curve f = 0 in (u, s) is followed from there by pseudo-arclength steps
 * (Newton's corrections on [I - J | 1] and the step's condition, the same exact Jacobian,
 * which does not depend on s; the next tangent that of the curve at the accepted point),
 * which pass the folds where the load a softening branch carries turns back; where an axis
 * starts or stops being held at an end of its box the curve has a corner, and a step halved
 * below 1/64 there turns back once along the tangent. The first accepted step reaching s >= 0
 * starts Newton at s = 0 from the chord's point there, to the same check (the last solve is
 * the answer). At most 2 maxit more solves; not converging, the plain iteration's message
 * stands (VIBOPT_ENUMERIC). A point that converges by Newton or the plain iteration never
 * comes here: its bits are theirs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "solve/harmonic_ampl.h"
#include "model/problem_impl.h"

#define DEPTH 5   /* Anderson's history */
#define NEWTON_MAX 12   /* Newton's solves before the plain iteration from the first entries */
#define HALVINGS 3      /* Newton: the halvings of one step before that */
#define CORR_MAX 8      /* the continuation: Newton's solves at one load factor */
#define CONT_TOL 1e-6   /* the continuation: |f| of a load factor below 1 */
#define CONT_MIN 1e-6   /* the continuation: the smallest step, relative to |s0| */
#define CONT_MAX 1.0    /* the continuation: the longest step along the curve (log units) */
#define CONT_ACC 0.5    /* the continuation: its corrector moves at most CONT_ACC the step */
#define CONT_FLIP (1.0 / 64)   /* the continuation: a step halved below it turns back once */

struct vo_hampl {
    size_t na;
    size_t *axis;      /* na: 3 mount + axis */
    double *lo, *hi;   /* na: log of the first and last entries' amplitudes (the box) */
    double *u, *u0, *t, *d;       /* na each: log t, Newton's accepted u, t, |d| */
    double *G, *F;     /* (DEPTH + 1) na each: the last iterates' g and f, ring by k */
    double *Q;         /* DEPTH na: the differences of f orthonormalised (anderson) */
    double *uc, *up;   /* na each: the continuation's accepted u and its predictor */
    size_t *off;       /* na + 1: axis q's entries at off[q] .. off[q + 1] in gre, gim */
    double *gre, *gim; /* k_t g_e(f) of every entry at the current point (vo_hampl_solve) */
    double *la;        /* log of every entry's amplitude, by off */
    double *A0, *A1;   /* na: the first and last entries' amplitudes (m) */
    int maxit, iters;
    int failed;        /* 1: the last vo_hampl_solve did not converge (its message written) */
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
    h->lo = malloc((8 + 2 * (DEPTH + 1) + DEPTH) * na * sizeof(double));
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
    h->uc = h->Q + DEPTH * na;
    h->up = h->uc + na;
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
 * = F on the m axes S, J's rows from jac for those that follow u (lam |d| inside the box,
 * lam the load factor: 1 but in the continuation), the row of I for those held at an end;
 * 0 when I - J is singular */
static int newton_step(vo_hampl *h, vo_hampl_jac_fn jac, void *ctx, size_t m, double lam)
{
    jac(ctx, h->S, m, h->u0, h->J);
    double *b = h->A + m * m;
    for (size_t i = 0; i < m; i++) {
        size_t q = h->S[i];
        double dl = h->d[q] * lam;
        int follows = dl > h->A0[q] && dl < h->A1[q];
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
        if (!newton_step(h, jac, ctx, m, 1))
            return 0;
        lam = 1;
        newton_move(h, lam);
    }
    return 0;
}

/* ---- the continuation in the load from zero (the fallback of vo_hampl_solve_newton) ---- */

/* The residual at load factor exp(s) from the last solve (the response is linear in the
 * load at fixed rates: |d| exp(s)): G = clamp(log|d| + s), F = G - u, the axes S that move
 * into h->S (*m of them: those inside their box and those not at their G); 1 when every
 * |F_q| <= tol. At s = 0 this is newton()'s G and check. */
static int cont_residual(vo_hampl *h, double s, double tol, size_t *m)
{
    int done = 1;
    *m = 0;
    for (size_t q = 0; q < h->na; q++) {
        double x = h->d[q] > 0 ? log(h->d[q]) + s : -INFINITY;
        h->G[q] = clampd(x, h->lo[q], h->hi[q]);
        h->F[q] = h->G[q] - h->u[q];
        done &= fabs(h->F[q]) <= tol;
        if ((x > h->lo[q] && x < h->hi[q]) || h->F[q] != 0)
            h->S[(*m)++] = q;
    }
    return done;
}

/* One solve at h->u within the continuation's budget *left: 1 done (h->d), 0 none left or
 * singular, -1 the solve failed otherwise (*st) */
static int cont_solve(vo_hampl *h, vo_hampl_solve_fn solve, void *ctx, int *left,
                      vibopt_status *st)
{
    if (*left <= 0)
        return 0;
    (*left)--;
    h->total++;
    h->iters++;
    for (size_t q = 0; q < h->na; q++)
        h->t[q] = exp(h->u[q]);
    *st = solve(ctx, h->t, h->u, h->d);
    return *st == VIBOPT_OK ? 1 : *st == VIBOPT_ESINGULAR ? 0 : -1;
}

/* Newton's corrector at load factor exp(s) from h->u (newton()'s steps, the same exact
 * Jacobian, which does not depend on s): 1 converged to tol (the last solve at h->u), 0 not
 * within CORR_MAX solves (or the budget, or I - J singular), -1 a solve failed (*st);
 * *used: its solves */
static int cont_correct(vo_hampl *h, double s, double tol, vo_hampl_solve_fn solve,
                        vo_hampl_jac_fn jac, void *ctx, int *left, int *used,
                        vibopt_status *st)
{
    double last = INFINITY, lam = 1;
    for (*used = 0; *used < CORR_MAX;) {
        int r = cont_solve(h, solve, ctx, left, st);
        if (r <= 0)
            return r;
        ++*used;
        size_t m;
        if (cont_residual(h, s, tol, &m))
            return 1;
        double now = norm2(h->F, h->na);
        if (!(now < last)) {   /* not fallen: half the step from the same iterate */
            if (lam <= 1.0 / (1 << HALVINGS) || !isfinite(now))
                return 0;
            lam *= 0.5;
            newton_move(h, lam);
            continue;
        }
        last = now;
        memcpy(h->u0, h->u, h->na * sizeof *h->u0);
        if (!newton_step(h, jac, ctx, m, exp(s)))
            return 0;
        lam = 1;
        newton_move(h, lam);
    }
    return 0;
}

/* 1 when at the last solve an axis is held at an end of its box with its log|d| + s within
 * 2 CONT_FLIP of it: near a corner of the curve F(u, s) = 0, where the axis starts or stops
 * following u (the tangent there may be the other piece's) */
static int at_corner(const vo_hampl *h, double s)
{
    for (size_t q = 0; q < h->na; q++) {
        double x = h->d[q] > 0 ? log(h->d[q]) + s : -INFINITY;
        if ((h->u[q] == h->hi[q] && x >= h->hi[q] && x - h->hi[q] <= 2 * CONT_FLIP) ||
            (h->u[q] == h->lo[q] && x <= h->lo[q] && h->lo[q] - x <= 2 * CONT_FLIP))
            return 1;
    }
    return 0;
}

/* |(h->u, s) - (v, sv)| */
static double dist(const vo_hampl *h, const double *v, double sv, double s)
{
    double e = (s - sv) * (s - sv);
    for (size_t q = 0; q < h->na; q++)
        e += (h->u[q] - v[q]) * (h->u[q] - v[q]);
    return sqrt(e);
}

/* The (n + 1) x (n + 1) matrix of the curve F(u, s) = 0 at the last solve into M: the rows
 * d F_q / d (u, s) = [J_q - e_q, 1] where q follows u (|d| e^s inside the box; J the
 * caller's exact Jacobian on every axis), [-e_q, 0] where it is held at an end; the last
 * row (tu, ts). */
static void arc_matrix(vo_hampl *h, double s, vo_hampl_jac_fn jac, void *ctx, const double *tu,
                       double ts, double *M)
{
    size_t n = h->na, k = n + 1;
    for (size_t q = 0; q < n; q++)
        h->S[q] = q;
    jac(ctx, h->S, n, h->u, h->J);
    for (size_t i = 0; i < n; i++) {
        double x = h->d[i] > 0 ? log(h->d[i]) + s : -INFINITY;
        int follows = x > h->lo[i] && x < h->hi[i];
        for (size_t j = 0; j < n; j++)
            M[i * k + j] = (follows ? h->J[i * n + j] : 0) - (i == j);
        M[i * k + n] = follows;
    }
    for (size_t j = 0; j < n; j++)
        M[n * k + j] = tu[j];
    M[n * k + n] = ts;
}

/* Newton on the curve F(u, s) = 0 from the predictor (h->u, *s), with the pseudo-arclength
 * condition tu.(u - uc) + ts (s - sc) = hs ((tu, ts) the unit tangent at the accepted
 * (uc, sc)), u kept in the box. 1 converged (every |F_q| and the condition's <= CONT_TOL;
 * then the curve's unit tangent there, oriented as (tu, ts), into tn), 0 not (CORR_MAX
 * solves, the budget, a growth of the residual, a singular system), -1 a solve failed
 * (*st). M: (n + 1) (n + 2) scratch. */
static int arc_correct(vo_hampl *h, double *s, double sc, const double *tu, double ts,
                       double hs, double *tn, double *M, vo_hampl_solve_fn solve,
                       vo_hampl_jac_fn jac, void *ctx, int *left, int *used, vibopt_status *st)
{
    size_t n = h->na, k = n + 1;
    double last = INFINITY, *b = M + k * k;
    for (*used = 0; *used < CORR_MAX;) {
        int r = cont_solve(h, solve, ctx, left, st);
        if (r <= 0)
            return r;
        ++*used;
        size_t m;
        int done = cont_residual(h, *s, CONT_TOL, &m);
        double arc = ts * (*s - sc) - hs;
        for (size_t q = 0; q < n; q++)
            arc += tu[q] * (h->u[q] - h->uc[q]);
        double now = norm2(h->F, n) + arc * arc;
        if (!done || fabs(arc) > CONT_TOL) {
            if (!(now < last))
                return 0;
            last = now;
        }
        arc_matrix(h, *s, jac, ctx, tu, ts, M);
        for (size_t q = 0; q < n; q++)
            b[q] = done && fabs(arc) <= CONT_TOL ? 0 : -h->F[q];
        b[n] = done && fabs(arc) <= CONT_TOL ? 1 : -arc;
        if (!dense_solve(M, b, k))
            return 0;
        if (done && fabs(arc) <= CONT_TOL) {   /* the tangent: dF t = 0, (tu, ts).t = 1 */
            double nt = sqrt(norm2(b, k));
            for (size_t q = 0; q < k; q++)
                tn[q] = b[q] / nt;
            return 1;
        }
        for (size_t q = 0; q < n; q++)
            h->u[q] = clampd(h->u[q] + b[q], h->lo[q], h->hi[q]);
        *s += b[n];
    }
    return 0;
}

/* The branch that raising the load from zero reaches: at load factor exp(s0), s0 = min_q
 * (lo_q - log|d_q(lo)|) < 0, every |d| is at most its first entry and u = lo is exact. From
 * there the curve F(u, s) = 0 in (u, s) is followed by pseudo-arclength steps hs along its
 * unit tangent (the first min(-s0 / 4, CONT_MAX) along (1, ..., 1), every log amplitude as
 * the load's; then the tangent at the point accepted last), each corrected by arc_correct
 * and accepted when that moved the point at most CONT_ACC hs from the predictor (else it
 * may have reached another part of the curve): a step accepted after at most 3 solves
 * doubles (up to CONT_MAX), one not accepted is halved (given up below CONT_MIN |s0|), so
 * the folds where the load the branch carries turns back are passed. The first accepted
 * step that reaches s >= 0 gives the start, interpolated to s = 0 on the chord between its
 * two ends, of newton()'s steps at s = 0 to VO_HAMPL_TOL (the same check as everywhere;
 * not converging, or moving more than CONT_ACC hs: that step halved). At most 2 maxit
 * solves. 1 converged at s = 0 (the last solve at h->u), 0 not, -1 a solve failed (*st). */
static int continuation(vo_hampl *h, vo_hampl_solve_fn solve, vo_hampl_jac_fn jac,
                        void *ctx, vibopt_status *st)
{
    size_t n = h->na;
    int left = 2 * h->maxit, used;
    memcpy(h->u, h->lo, n * sizeof *h->u);
    int r = cont_solve(h, solve, ctx, &left, st);
    if (r <= 0)
        return r;
    double sc = 0;
    for (size_t q = 0; q < n; q++)
        if (h->d[q] > 0)
            sc = fmin(sc, h->lo[q] - log(h->d[q]));
    if (sc == 0)   /* lo at full load already */
        return cont_correct(h, 0, VO_HAMPL_TOL, solve, jac, ctx, &left, &used, st);
    double *M = malloc((n + 1) * (n + 4) * sizeof *M), *tu = M ? M + (n + 1) * (n + 2) : NULL;
    double *tn = M ? tu + n + 1 : NULL;
    if (!M) {
        *st = VIBOPT_ENOMEM;
        return -1;
    }
    double ts = 1 / sqrt((double)n + 1), hs = fmin(-sc / 4, CONT_MAX), hmin = -sc * CONT_MIN;
    for (size_t q = 0; q < n; q++)   /* at first: every log amplitude as the load's */
        tu[q] = ts;
    memcpy(h->uc, h->lo, n * sizeof *h->uc);
    int flipped = 0, corner = 0;
    for (r = 0; r == 0 && hs > hmin;) {
        double s = sc + hs * ts;
        for (size_t q = 0; q < n; q++)   /* the predictor along the tangent, into the box */
            h->u[q] = clampd(h->uc[q] + hs * tu[q], h->lo[q], h->hi[q]);
        double s1 = s;
        memcpy(h->up, h->u, n * sizeof *h->up);
        int a = arc_correct(h, &s, sc, tu, ts, hs, tn, M, solve, jac, ctx, &left, &used, st);
        if (a > 0 && !(dist(h, h->up, s1, s) <= CONT_ACC * hs))   /* another part of it */
            a = 0;
        if (a < 0) {
            r = a;
            break;
        }
        if (a > 0 && s >= 0) {   /* across s = 0: Newton there from between the ends */
            for (size_t q = 0; q < n; q++)
                h->u[q] = h->uc[q] + (h->u[q] - h->uc[q]) * (-sc / (s - sc));
            memcpy(h->up, h->u, n * sizeof *h->up);
            r = cont_correct(h, 0, VO_HAMPL_TOL, solve, jac, ctx, &left, &used, st);
            if (r > 0 && !(dist(h, h->up, 0, 0) <= CONT_ACC * hs))
                r = 0;
            a = 0;
        } else if (a > 0) {   /* accepted: the curve's tangent there the next one */
            memcpy(tu, tn, n * sizeof *tu);
            memcpy(h->uc, h->u, n * sizeof *h->uc);
            ts = tn[n];
            sc = s;
            flipped = 0;
            corner = at_corner(h, s);
            hs = used <= 3 ? fmin(2 * hs, CONT_MAX) : hs;
        }
        if (a == 0 && r == 0) {
            if (left <= 0)
                break;
            hs *= 0.5;
            if (hs < CONT_FLIP && corner && !flipped) {   /* the other way along the piece */
                for (size_t q = 0; q < n; q++)
                    tu[q] = -tu[q];
                ts = -ts;
                flipped = 1;
            }
        }
    }
    free(M);
    return r;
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
    if (st == VIBOPT_OK || !h->failed)
        return st;
    spent = h->iters;   /* neither: the continuation in the load from zero */
    h->iters = 0;
    if (reset)
        reset(ctx);
    r = continuation(h, solve, jac, ctx, &st);
    h->iters += spent;
    if (r > 0)
        return VIBOPT_OK;
    if (r < 0) {   /* its solve's own failure, passed on */
        msg[0] = '\0';
        return st;
    }
    size_t l = strlen(msg);   /* the plain iteration's message, and what else was tried */
    snprintf(msg + l, len > l ? len - l : 0, " of the plain iteration, nor by Newton's steps or "
             "the continuation in the load from zero (%d solves in all)", h->iters);
    return VIBOPT_ENUMERIC;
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
    h->failed = 0;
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
    h->failed = 1;
    return VIBOPT_ENUMERIC;
}
