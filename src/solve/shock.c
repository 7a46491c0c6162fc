/* solve/shock.c: exact shock response by complex-mode convolution of piecewise pulses. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt/shock.h"
#include "solve/assemble_impl.h"
#include "solve/cmodes.h"
#include "solve/shock_impl.h"
#include "core/blas.h"

/* Method. In complex modal coordinates every output (body DOF or mount deflection) is
 *   y_k(t) = Re sum_j c_kj h_j(t),  h_j' = lambda_j h_j + a(t),  h_j(0) = 0,
 * and every pulse is a chain of segments on which a(t) is linear or a sine, so h_j has a
 * closed form over any sub-interval: h(t0 + tau) = e^{lambda tau} h(t0) + forced(tau),
 * forced = a0 tau phi1(lambda tau) + a1 tau^2 phi2(lambda tau) (linear) or a combination
 * of (e^{+-i W tau} - e^{lambda tau}) / (+-i W - lambda) (sine; phi1 form near resonance,
 * so undamped modes at the pulse frequency do not divide by zero). Stepping with these
 * closed forms on a uniform grid per segment is exact (no integration error). Peaks are
 * located between grid points from the exact derivative y' = Re sum c lambda h + a sum c
 * (sign change bracketed, cubic Hermite root on exact y, y' at both ends). Each output
 * keeps its largest positive and most negative value (the sides of a mount's travel); the
 * peak |y| is the larger in size. After the pulse, |y_k| <= sum_j |c_kj| |h_j(t)| and |h_j|
 * never grows, so the scan stops as soon as that bound is below every peak found (for a
 * mount deflection: below both of its sides). */


#define PTS_PER_PERIOD 24   /* scan points per shortest modal period (>= 20) */
#define PTS_PER_PULSE 20    /* scan points per analytic pulse segment, at least */
#define MAX_ROWS 20000
#define ENVELOPE_EVERY 16

/* ---- lifetime ---------------------------------------------------------------------- */

static size_t seg_capacity(const vibopt_problem *p)
{
    size_t cap = 4;
    for (size_t i = 0; i < p->nshocks; i++)
        if (p->shocks[i].pulse == VO_PULSE_TABLE && p->shocks[i].ntable + 3 > cap)
            cap = p->shocks[i].ntable + 3;
    return cap;
}

static int alloc_results(vibopt_shock *w)
{
    w->res = calloc(w->nshocks ? w->nshocks : 1, sizeof *w->res);
    if (!w->res)
        return 0;
    for (size_t i = 0; i < w->nshocks; i++) {
        w->res[i].nmounts = w->nmt;
        w->res[i].nbodies = w->nb;
        w->res[i].mounts = calloc(w->nmt ? w->nmt : 1, sizeof *w->res[i].mounts);
        w->res[i].bodies = calloc(w->nb ? w->nb : 1, sizeof *w->res[i].bodies);
        if (!w->res[i].mounts || !w->res[i].bodies)
            return 0;
    }
    return 1;
}

vibopt_shock *vibopt_shock_create(const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    return p && p->nbodies ? vo_shock_create_slots(p, p->nshocks, seg_capacity(p)) : NULL;
}

vibopt_shock *vo_shock_create_slots(const vibopt_problem *p, size_t nslots, size_t segcap)
{
    if (!p || p->nbodies == 0)
        return NULL;
    vibopt_shock *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    w->n = 6 * p->nbodies;
    w->N = 2 * w->n;
    w->nb = p->nbodies;
    w->nmt = p->nmounts;
    w->nout = w->n + 3 * p->nmounts;
    w->nshocks = nslots;
    w->segcap = segcap < 4 ? 4 : segcap;
    w->cur = VO_NONE;
    size_t N = w->N, no = w->nout, nsc = w->segcap * N, ns = w->nshocks ? w->nshocks : 1;
    w->cm = vo_cmodes_create(w->n);
    w->G = malloc((w->nmt ? w->nmt : 1) * 36 * sizeof(double));
    w->ends = malloc((w->nmt ? w->nmt : 1) * 2 * sizeof *w->ends);
    w->dop = calloc((w->nmt ? w->nmt : 1) * 9, sizeof(double));   /* dop, kplan, kdyn */
    if (w->dop) {
        w->kplan = w->dop + 3 * w->nmt;
        w->kdyn = w->kplan + 3 * w->nmt;
        for (size_t j = 0; j < 3 * w->nmt; j++)
            w->kplan[j] = NAN;
    }
    w->qop = calloc(w->n, sizeof(double));
    w->node = malloc(3 * (w->nmt ? w->nmt : 1) * sizeof *w->node);
    w->M = malloc(w->n * w->n * sizeof(double));
    w->C = malloc(w->n * w->n * sizeof(double));
    w->g = malloc(w->n * sizeof(double));
    w->beta = malloc(N * sizeof *w->beta);
    w->c = malloc(N * no * sizeof *w->c);
    w->cr_all = malloc(ns * N * no * sizeof(double));
    w->ci_all = malloc(ns * N * no * sizeof(double));
    w->dr = malloc(N * no * sizeof(double));
    w->di = malloc(N * no * sizeof(double));
    w->cab = malloc(N * no * sizeof(double));
    w->habs = malloc(N * sizeof(double));
    w->sa = malloc(no * sizeof(double));
    w->seg_all = malloc(ns * w->segcap * sizeof *w->seg_all);
    w->nreached = calloc(ns, sizeof *w->nreached);
    w->E = malloc(nsc * sizeof *w->E);
    w->F1 = malloc(nsc * sizeof *w->F1);
    w->F2 = malloc(nsc * sizeof *w->F2);
    w->hseg_all = malloc(ns * nsc * sizeof *w->hseg_all);
    w->mx = malloc(4 * no * sizeof(double));   /* mx, tmx, mn, tmn in one block */
    if (w->mx) {
        w->tmx = w->mx + no;
        w->mn = w->mx + 2 * no;
        w->tmn = w->mx + 3 * no;
    }
    int ok = w->cm && w->G && w->g && w->beta && w->c && w->cr_all && w->ci_all && w->dr &&
             w->di && w->cab && w->habs && w->sa && w->seg_all && w->nreached && w->E &&
             w->F1 && w->F2 && w->hseg_all && w->mx && w->ends && w->dop && w->qop && w->M &&
             w->C && w->node;
    for (int i = 0; i < 3; i++) {
        w->hb[i] = malloc(N * sizeof *w->hb[i]);
        w->yb[i] = malloc(no * sizeof(double));
        ok = ok && w->hb[i] && w->yb[i];
    }
    if (!ok || !alloc_results(w)) {
        vibopt_shock_free(w);
        return NULL;
    }
    return w;
}

void vibopt_shock_free(vibopt_shock *w)
{
    if (!w)
        return;
    vo_cmodes_free(w->cm);
    vo_shock_nl_free(w->nl);
    free(w->G);
    free(w->ends);
    free(w->dop);
    free(w->qop);
    free(w->node);
    free(w->M);
    free(w->C);
    free(w->g);
    free(w->beta);
    free(w->c);
    free(w->cr_all);
    free(w->ci_all);
    free(w->dr);
    free(w->di);
    free(w->cab);
    free(w->habs);
    free(w->sa);
    free(w->seg_all);
    free(w->nreached);
    free(w->E);
    free(w->F1);
    free(w->F2);
    free(w->hseg_all);
    free(w->mx);
    for (int i = 0; i < 3; i++) {
        free(w->hb[i]);
        free(w->yb[i]);
    }
    if (w->res)
        for (size_t i = 0; i < w->nshocks; i++) {
            free(w->res[i].mounts);
            free(w->res[i].bodies);
        }
    free(w->res);
    free(w);
}

const char *vibopt_shock_errmsg(const vibopt_shock *w) { return w ? w->errmsg : VO_NO_HANDLE; }

#define routed vo_shock_of   /* the workspace holding shock i (contract 11.1) */

const vibopt_shock_result *vibopt_shock_get(const vibopt_shock *w, size_t i)
{
    return (w && i < w->nshocks) ? &routed(w, i)->res[i] : NULL;
}

vibopt_status vibopt_shock_plan(vibopt_shock *w, const vibopt_problem *p,
                                const vibopt_system *s)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(w, VIBOPT_EARG);
    VO_ARG_MSG(w, p && s, "vibopt_shock_plan: no problem or system (NULL)");
    w->planned = 0;
    w->cur = VO_NONE;
    for (size_t i = 0; i < w->nshocks; i++)
        w->nreached[i] = 0;   /* stored responses belong to the previous design */
    if (!s || s->n != w->n || p->nmounts != w->nmt || p->nbodies != w->nb)
        return VO_ERR(w, VIBOPT_EARG, "shock: system does not match the problem");
    vo_shock_nl_forget(w->nl, VO_NONE);
    for (size_t i = 0; i < w->nmt; i++) {
        vo_mount_map(p, &p->mounts[i], w->G + 36 * i, w->G + 36 * i + 18, NULL);
        w->ends[2 * i] = p->mounts[i].body;
        w->ends[2 * i + 1] = p->mounts[i].to;
    }
    memcpy(w->M, s->M, w->n * w->n * sizeof *w->M);
    memcpy(w->C, s->C, w->n * w->n * sizeof *w->C);
    vo_shock_nodes_plan(w, p);   /* series pairs with an internal node: C without their share */
    if (w->nl && vo_shock_nl_width(w->nl) != w->N + w->nxode) {
        vo_shock_nl_free(w->nl);   /* another number of node states: a new integrator */
        w->nl = NULL;
    }
    vo_shock_plan_rates(w, p);
    w->plan_id++;
    vibopt_status st = vo_cmodes_compute(w->cm, s->M, s->K, w->C, w->errmsg);
    if (st != VIBOPT_OK)
        return st;
    w->planned = 1;
    w->errmsg[0] = '\0';
    return VIBOPT_OK;
}

/* ---- per-shock setup --------------------------------------------------------------- */

/* Output row k of [I; G] applied to a complex DOF vector v. */
static double complex output_of(const vibopt_shock *w, const vibopt_problem *p, size_t k,
                                const double complex *v)
{
    if (k < w->n)
        return v[k];
    size_t m = (k - w->n) / 3, a = (k - w->n) % 3;
    const vo_mount *mt = &p->mounts[m];
    const double *Gb = w->G + 36 * m + 6 * a, *Gt = w->G + 36 * m + 18 + 6 * a;
    double complex s = 0;
    for (size_t j = 0; j < 6; j++)
        s += Gb[j] * v[6 * mt->body + j];
    if (mt->to != VO_GROUND)
        for (size_t j = 0; j < 6; j++)
            s += Gt[j] * v[6 * mt->to + j];
    return s;
}

/* g = -M r (base) or +M r (force), r the unit rigid translation along dir. */
static void load_pattern(vibopt_shock *w, const vibopt_problem *p, const vo_shock *sh)
{
    double sign = sh->input_force ? 1.0 : -1.0;
    memset(w->g, 0, w->n * sizeof(double));
    for (size_t b = 0; b < w->nb; b++)
        for (size_t i = 0; i < 3; i++)
            w->g[6 * b + i] = sign * p->bodies[b].mass * sh->dir[i];
}

static void modal_outputs(vibopt_shock *w, const vibopt_problem *p)
{
    const vo_cmodes *cm = w->cm;
    size_t no = w->nout;
    for (size_t k = 0; k < no; k++)
        w->sa[k] = 0;
    for (size_t j = 0; j < cm->nm; j++) {
        double complex f = cm->weight[j] * w->beta[j];
        for (size_t k = 0; k < no; k++) {
            double complex c = f * output_of(w, p, k, cm->Vq + j * w->n);
            double complex d = c * cm->lam[j];
            w->c[j * no + k] = c;
            w->cr[j * no + k] = creal(c);
            w->ci[j * no + k] = cimag(c);
            w->dr[j * no + k] = creal(d);
            w->di[j * no + k] = cimag(d);
            w->cab[j * no + k] = cabs(c);
            w->sa[k] += creal(c);
        }
    }
}

/* Exact coefficients over tau of segment s for mode lambda: h(t0+tau) = E h(t0) + forced,
 * forced = a(t0) F1 + a1 F2 (linear), P (sin th0 F1 + cos th0 F2) (sine). */
static void seg_coeffs(const vo_seg *s, double complex lam, double tau, double complex *E,
                       double complex *F1, double complex *F2)
{
    double complex e = cexp(lam * tau);
    *E = e;
    if (!s->sine) {
        double complex p1, p2;
        vo_phi12(lam * tau, &p1, &p2);
        *F1 = tau * p1;
        *F2 = tau * tau * p2;
        return;
    }
    double complex J[2];
    for (int k = 0; k < 2; k++) {
        double complex mu = (k == 0 ? 1.0 : -1.0) * I * s->W;
        double complex z = (mu - lam) * tau;
        if (cabs(z) < 0.5) {
            double complex p1, p2;
            vo_phi12(z, &p1, &p2);
            J[k] = e * tau * p1;
        } else {
            J[k] = (cexp(mu * tau) - e) / (mu - lam);
        }
    }
    *F1 = 0.5 * (J[0] + J[1]);          /* int e^{lam(tau-s)} cos(W s) ds */
    *F2 = (J[0] - J[1]) / (2.0 * I);    /* int e^{lam(tau-s)} sin(W s) ds */
}

/* Step counts and shared step coefficients of every segment. */
static void plan_steps(vibopt_shock *w, double step, double table_step, size_t npulse)
{
    const vo_cmodes *cm = w->cm;
    size_t ncoef = 0;
    for (size_t i = 0; i < w->nseg; i++) {
        vo_seg *s = &w->seg[i];
        double len = s->t1 - s->t0, hmax = step;
        size_t nmin = 1;
        if (i < npulse) {
            if (table_step > 0)
                hmax = fmin(step, table_step);
            else
                nmin = PTS_PER_PULSE;
        }
        double ns = ceil(len / hmax);
        s->nsteps = ns < (double)nmin ? nmin : (size_t)ns;
        s->h = len / (double)s->nsteps;
        if (i > 0 && !s->sine && !w->seg[i - 1].sine && s->h == w->seg[i - 1].h) {
            s->coef = w->seg[i - 1].coef;   /* uniformly sampled records share them */
            continue;
        }
        s->coef = ncoef++;
        for (size_t j = 0; j < cm->nm; j++)
            seg_coeffs(s, cm->lam[j], s->h, &w->E[s->coef * w->N + j],
                       &w->F1[s->coef * w->N + j], &w->F2[s->coef * w->N + j]);
    }
}

static void default_times(const vibopt_shock *w, const vo_shock *sh, double pulse_end,
                          double *t_end, double *dt)
{
    double Tlow = 2 * VO_PI / w->cm->omega_min;
    *t_end = sh->t_end > 0 ? sh->t_end : pulse_end + 5 * Tlow;
    double d = sh->dt > 0 ? sh->dt : fmin(pulse_end > 0 ? pulse_end / 20 : Tlow / 50,
                                          Tlow / 50);
    if (*t_end / d > MAX_ROWS)
        d = *t_end / MAX_ROWS;
    *dt = d;
}

/* Segments, modal participations and step coefficients of shock idx. */
/* Upper bound on steps x modes x outputs of one scan (about ten seconds of work). */
#define VO_SHOCK_MAX_WORK 2e10

static vibopt_status setup_shock(vibopt_shock *w, const vibopt_problem *p, size_t idx)
{
    const vo_shock *sh = &p->shocks[idx];
    const vo_cmodes *cm = w->cm;
    vibopt_shock_result *r = &w->res[idx];
    size_t no = w->nout;
    w->seg = w->seg_all + idx * w->segcap;
    w->hseg = w->hseg_all + idx * w->segcap * w->N;
    w->cr = w->cr_all + idx * w->N * no;
    w->ci = w->ci_all + idx * w->N * no;
    load_pattern(w, p, sh);
    vo_cmodes_beta(w->cm, w->g, w->beta);
    modal_outputs(w, p);
    w->nseg = 0;
    double pulse_end = vo_shock_pulse_segments(w, sh);
    default_times(w, sh, pulse_end, &r->t_end, &r->dt_output);
    /* clip the pulse to t_end, then free vibration to t_end */
    size_t npulse = 0;
    for (size_t i = 0; i < w->nseg; i++) {
        if (w->seg[i].t0 >= r->t_end)
            break;
        if (w->seg[i].t1 > r->t_end)
            w->seg[i].t1 = r->t_end;
        npulse = i + 1;
    }
    w->nseg = npulse;
    double tfree = npulse ? w->seg[npulse - 1].t1 : 0;
    vo_shock_add_seg(w, tfree, r->t_end, 0, 0, 0, 0, 0, 0);
    /* scan step from the fastest mode; a non-oscillating (overdamped) mode counts at most
     * a few times the fastest oscillating one, it only decays */
    double wosc = 0, wmax = 0;
    for (size_t j = 0; j < cm->nm; j++) {
        double m = cabs(cm->lam[j]);
        if (cimag(cm->lam[j]) != 0)
            wosc = fmax(wosc, m);
        wmax = fmax(wmax, m);
    }
    if (wosc > 0)
        wmax = fmin(wmax, 4 * wosc);
    r->step = 2 * VO_PI / wmax / PTS_PER_PERIOD;
    /* The scan costs (steps) x (modes) x (outputs); a mount of absurd stiffness or a very
     * long t_end would make it run for minutes in an unattended study: refuse instead. */
    double work = r->t_end / r->step * (double)cm->nm * (double)w->nout;
    if (!(work <= VO_SHOCK_MAX_WORK))
        return VO_ERR(w, VIBOPT_ENUMERIC,
                      "shock %s: the fastest mode (%.4g Hz) over t_end %.4g s needs %.3g scan "
                      "steps; shorten t_end or check the stiffnesses",
                      sh->name, wmax / (2 * VO_PI), r->t_end, r->t_end / r->step);
    double table_step = 0;
    if (sh->pulse == VO_PULSE_TABLE && pulse_end > 0)
        table_step = pulse_end / PTS_PER_PULSE;
    plan_steps(w, r->step, table_step, npulse);
    w->cur = idx;
    return VIBOPT_OK;
}

static size_t modal_state_at(const vibopt_shock *w, size_t idx, double t, double complex *h);

/* ---- the scan ------------------------------------------------------------------------ */

static void outputs_at(const vibopt_shock *w, const double complex *h, double *y)
{
    size_t no = w->nout, nm = w->cm->nm;
    for (size_t k = 0; k < no; k++)
        y[k] = 0;
    for (size_t j = 0; j < nm; j++) {
        double hr = creal(h[j]), hi = cimag(h[j]);
        const double *cr = w->cr + j * no, *ci = w->ci + j * no;
        for (size_t k = 0; k < no; k++)
            y[k] += cr[k] * hr - ci[k] * hi;
    }
}

static double deriv_at(const vibopt_shock *w, const double complex *h, double a, size_t k)
{
    size_t no = w->nout;
    double s = a * w->sa[k];
    for (size_t j = 0; j < w->cm->nm; j++)
        s += w->dr[j * no + k] * creal(h[j]) - w->di[j * no + k] * cimag(h[j]);
    return s;
}

/* Record value v at time t in output k's signed extremes. */
static void note_value(vibopt_shock *w, size_t k, double v, double t)
{
    if (v > w->mx[k]) {
        w->mx[k] = v;
        w->tmx[k] = t;
    } else if (v < w->mn[k]) {
        w->mn[k] = v;
        w->tmn[k] = t;
    }
}

/* Extremum of the cubic Hermite interpolant on [ta, ta + hh] when y' changes sign, noted
 * on the side of its sign. */
static void hermite_peak(vibopt_shock *w, size_t k, double p0, double d0, double p1, double d1,
                         double ta, double hh)
{
    if ((d0 > 0) == (d1 > 0) || hh <= 0)
        return;
    double m0 = d0 * hh, m1 = d1 * hh;
    double qa = 6 * p0 + 3 * m0 - 6 * p1 + 3 * m1;
    double qb = -6 * p0 - 4 * m0 + 6 * p1 - 2 * m1;
    double qc = m0, s;
    if (fabs(qa) <= 1e-12 * (fabs(qb) + fabs(qc))) {
        s = qb != 0 ? -qc / qb : 0.5;
    } else {
        double disc = fmax(qb * qb - 4 * qa * qc, 0);
        double q = -0.5 * (qb + copysign(sqrt(disc), qb));
        double r1 = q / qa, r2 = q != 0 ? qc / q : r1;
        s = (r1 >= -1e-12 && r1 <= 1 + 1e-12) ? r1 : r2;
    }
    s = fmin(fmax(s, 0), 1);
    double s2 = s * s, s3 = s2 * s;
    double v = (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
               (s3 - s2) * m1;
    note_value(w, k, v, ta + s * hh);
}

/* Samples i-1, i, i+1 are in slots 0, 1, 2 (ntot of them valid): refine around sample 1
 * when it is a sampled local maximum of y near the running largest value, or a sampled
 * local minimum near the running most negative one. */
static void refine_candidates(vibopt_shock *w, int ntot)
{
    const double *y0 = w->yb[0], *y1 = w->yb[1], *y2 = w->yb[2];
    for (size_t k = 0; k < w->nout; k++) {
        double v1 = y1[k], v2 = y2[k];
        note_value(w, k, v1, w->tb[1]);
        note_value(w, k, v2, w->tb[2]);
        /* a body DOF keeps only its peak |y|: near that on either side */
        double top = w->mx[k], bot = w->mn[k];
        if (k < w->n)
            top = -(bot = bot < -top ? bot : -top);
        int crest = v1 > 0 && v1 >= 0.8 * top && v1 >= v2 && (ntot <= 2 || v1 >= y0[k]);
        int trough = v1 < 0 && v1 <= 0.8 * bot && v1 <= v2 && (ntot <= 2 || v1 <= y0[k]);
        if (!crest && !trough)
            continue;
        double d1 = deriv_at(w, w->hb[1], w->ab[1], k);
        double d2 = deriv_at(w, w->hb[2], w->ab[2], k);
        hermite_peak(w, k, v1, d1, v2, d2, w->tb[1], w->tb[2] - w->tb[1]);
        if (ntot > 2) {
            double d0 = deriv_at(w, w->hb[0], w->ab[0], k);
            hermite_peak(w, k, y0[k], d0, v1, d1, w->tb[0], w->tb[1] - w->tb[0]);
        }
    }
}

static void rotate_slots(vibopt_shock *w)
{
    double complex *h = w->hb[0];
    double *y = w->yb[0];
    w->hb[0] = w->hb[1];
    w->hb[1] = w->hb[2];
    w->hb[2] = h;
    w->yb[0] = w->yb[1];
    w->yb[1] = w->yb[2];
    w->yb[2] = y;
    w->tb[0] = w->tb[1];
    w->tb[1] = w->tb[2];
    w->ab[0] = w->ab[1];
    w->ab[1] = w->ab[2];
}

/* No later |y_k| can exceed sum_j |c_kj| |h_j| (|h_j| decays in free vibration): stop when
 * that bound is below the peak |y| of every body DOF and below both sides of every mount
 * deflection (its smaller side may still grow otherwise). */
static int envelope_below(vibopt_shock *w, const double complex *h)
{
    size_t no = w->nout, nm = w->cm->nm;
    double scale = 0;
    for (size_t j = 0; j < nm; j++)
        w->habs[j] = cabs(h[j]);
    for (size_t k = 0; k < no; k++)
        scale = fmax(scale, fmax(w->mx[k], -w->mn[k]));
    for (size_t k = 0; k < no; k++) {
        double hi = w->mx[k], lo = -w->mn[k];
        double lim = (k < w->n) == (hi > lo) ? hi : lo;   /* body: larger; mount: smaller */
        double b = 0;
        for (size_t j = 0; j < nm; j++)
            b += w->cab[j * no + k] * w->habs[j];
        if (b > lim * (1 + 1e-12) + 1e-12 * scale)
            return 0;
    }
    return 1;
}

/* One closed-form step of segment s from t (slot 1) into slot 2. */
static void advance(vibopt_shock *w, const vo_seg *s, double t, double tn)
{
    size_t nm = w->cm->nm, o = s->coef * w->N;
    const double complex *hp = w->hb[1];
    double complex *h = w->hb[2];
    if (s->zero) {
        for (size_t j = 0; j < nm; j++)
            h[j] = w->E[o + j] * hp[j];
    } else if (s->sine) {
        double th = s->W * t + s->ph, sn = s->P * sin(th), cs = s->P * cos(th);
        for (size_t j = 0; j < nm; j++)
            h[j] = w->E[o + j] * hp[j] + sn * w->F1[o + j] + cs * w->F2[o + j];
    } else {
        double a = vo_shock_seg_accel(s, t);
        for (size_t j = 0; j < nm; j++)
            h[j] = w->E[o + j] * hp[j] + a * w->F1[o + j] + s->a1 * w->F2[o + j];
    }
    w->tb[2] = tn;
    w->ab[2] = vo_shock_seg_accel(s, tn);
    outputs_at(w, h, w->yb[2]);
}

static void scan(vibopt_shock *w)
{
    size_t nm = w->cm->nm;
    for (size_t k = 0; k < w->nout; k++) {
        w->mx[k] = w->tmx[k] = w->mn[k] = w->tmn[k] = 0;
        w->yb[1][k] = 0;
    }
    for (size_t j = 0; j < nm; j++)
        w->hb[1][j] = 0;
    w->tb[1] = 0;
    w->ab[1] = w->nseg ? vo_shock_seg_accel(&w->seg[0], 0) : 0;
    int ntot = 1;
    size_t *nreached = &w->nreached[w->cur];
    *nreached = 0;
    for (size_t si = 0; si < w->nseg; si++) {
        const vo_seg *s = &w->seg[si];
        memcpy(w->hseg + si * w->N, w->hb[1], nm * sizeof *w->hseg);
        *nreached = si + 1;
        for (size_t i = 0; i < s->nsteps; i++) {
            double t = s->t0 + (double)i * s->h;
            double tn = i + 1 == s->nsteps ? s->t1 : t + s->h;
            advance(w, s, t, tn);
            ntot++;
            refine_candidates(w, ntot);
            rotate_slots(w);
            if (s->zero && si + 1 == w->nseg && (i + 1) % ENVELOPE_EVERY == 0 &&
                envelope_below(w, w->hb[1]))
                goto done;
        }
    }
done:
    /* the last sample may sit on a rising flank: check its left interval */
    for (size_t k = 0; k < w->nout && ntot > 1; k++) {
        double d0 = deriv_at(w, w->hb[0], w->ab[0], k), d1 = deriv_at(w, w->hb[1], w->ab[1], k);
        hermite_peak(w, k, w->yb[0][k], d0, w->yb[1][k], d1, w->tb[0], w->tb[1] - w->tb[0]);
    }
}

/* One exact Newton step on y' = 0 from a refined extremum (*v at *t, signed): h(t*) in
 * closed form gives y, y' and y'' = Re sum c lambda (lambda h + a); the crest is
 * y - y'^2 / (2 y''). This removes the (already small, ~1e-5) error of the Hermite
 * estimate. */
static void polish_one(vibopt_shock *w, size_t k, double t_end, double *v, double *t,
                       double *tlast, size_t *si)
{
    size_t no = w->nout, nm = w->cm->nm;
    double complex *h = w->hb[2];   /* h(*tlast), kept from the previous call */
    if (*v == 0 || *t <= 0 || *t >= t_end)
        return;
    if (*t != *tlast) {
        *si = modal_state_at(w, w->cur, *t, h);
        *tlast = *t;
    }
    double a = vo_shock_seg_accel(&w->seg[*si], *t);
    double y = 0, d1 = a * w->sa[k], d2 = 0;
    for (size_t j = 0; j < nm; j++) {
        double complex c = w->c[j * no + k], lh = w->cm->lam[j] * h[j];
        y += creal(c * h[j]);
        d1 += creal(c * lh);
        d2 += creal(c * w->cm->lam[j] * (lh + a));
    }
    if (d2 == 0 || !(fabs(y) > 0))
        return;
    double dt = -d1 / d2;
    if (fabs(dt) > 0.5 * w->res[w->cur].step || *t + dt <= 0 || *t + dt >= t_end)
        return;
    double c = y - 0.5 * d1 * d1 / d2;
    if ((c > 0) == (*v > 0) && fabs(fabs(c) - fabs(*v)) <= 1e-3 * fabs(*v)) {
        *v = c;
        *t += dt;
    }
}

/* Whether output k's peak |y| is its negative side (the earlier on a tie). */
static int peak_is_min(const vibopt_shock *w, size_t k)
{
    return -w->mn[k] > w->mx[k] || (-w->mn[k] == w->mx[k] && w->tmn[k] < w->tmx[k]);
}

/* Polish every output's peak side, and the other side of a mount deflection unless it is
 * negligible (below 1e-9 of the largest peak: rounding noise of an axis that does not move).
 * Mount axes go axis by axis, so that mirror-image mounts (equal times) share one h(t). */
static void polish_peaks(vibopt_shock *w, double t_end)
{
    size_t no = w->nout, nmt = w->nmt, si = 0;
    double scale = 0, tlast = -1;
    for (size_t k = 0; k < no; k++)
        scale = fmax(scale, fmax(w->mx[k], -w->mn[k]));
    for (size_t i = 0; i < no; i++) {
        size_t k = i < w->n ? i : w->n + 3 * ((i - w->n) % nmt) + (i - w->n) / nmt;
        int lo = peak_is_min(w, k), mount = k >= w->n;
        if (!lo || (mount && w->mx[k] > 1e-9 * scale))
            polish_one(w, k, t_end, &w->mx[k], &w->tmx[k], &tlast, &si);
        if (lo || (mount && -w->mn[k] > 1e-9 * scale))
            polish_one(w, k, t_end, &w->mn[k], &w->tmn[k], &tlast, &si);
    }
}

/* Peak |y_k| and its time: the larger side. */
static double peak_of(const vibopt_shock *w, size_t k, double *t)
{
    int lo = peak_is_min(w, k);
    *t = lo ? w->tmn[k] : w->tmx[k];
    return lo ? -w->mn[k] : w->mx[k];
}

/* Mount m's signed extremes, their share of the travel on their side (the larger in size,
 * negative on the rebound side) and the peak over the symmetric travel. Travel shares and
 * forces are of the total deflection: the operating point's plus the dynamic extremes (a
 * law increases through 0, so |f| is largest at one of the two extremes). */
static void store_mount(const vibopt_shock *w, const vibopt_problem *p, size_t m,
                        vibopt_shock_mount_peak *mp)
{
    const vo_mount *mt = &p->mounts[m];
    const double *dop = vo_shock_operating_deflection(w, m);
    mp->has_travel = mt->has_travel;
    for (int a = 0; a < 3; a++) {
        size_t k = w->n + 3 * m + (size_t)a;
        mp->peak_deflection[a] = peak_of(w, k, &mp->time_of_peak[a]);
        mp->max_deflection[a] = w->mx[k];
        mp->time_of_max[a] = w->tmx[k];
        mp->min_deflection[a] = w->mn[k];
        mp->time_of_min[a] = w->tmn[k];
        mp->total_max[a] = w->has_op ? dop[a] + w->mx[k] : w->mx[k];
        mp->total_min[a] = w->has_op ? dop[a] + w->mn[k] : w->mn[k];
        mp->peak_force[a] = fmax(fabs(vo_shock_mount_force(w, p, m, a, w->mx[k])),
                                 fabs(vo_shock_mount_force(w, p, m, a, w->mn[k])));
        mp->utilisation[a] = NAN;      /* not available: no travel on the axis */
        mp->peak_travel_used[a] = NAN; /* not available: no limit on the axis */
        if (!mt->has_travel)
            continue;
        if (mt->travel[a] > 0)
            mp->utilisation[a] = mp->peak_deflection[a] / mt->travel[a];
        int hj = 0, hr = 0;
        double uj = vo_travel_used(&mt->limits, a, mp->total_max[a], &hj);
        double ur = vo_travel_used(&mt->limits, a, mp->total_min[a], &hr);
        if (!hr && !hj)
            continue;
        mp->peak_travel_used[a] = (hr && -ur > uj) ? ur : uj;
    }
}

void vo_shock_store_result(vibopt_shock *w, const vibopt_problem *p, size_t idx)
{
    vibopt_shock_result *r = &w->res[idx];
    r->max_utilisation = NAN; /* none until an axis has them (fmax keeps a number) */
    r->max_travel_used = NAN;
    for (size_t b = 0; b < w->nb; b++)
        for (size_t a = 0; a < 3; a++) {
            vibopt_shock_body_peak *bp = &r->bodies[b];
            bp->peak_translation[a] = peak_of(w, 6 * b + a, &bp->time_of_translation[a]);
            bp->peak_rotation[a] = peak_of(w, 6 * b + 3 + a, &bp->time_of_rotation[a]);
        }
    for (size_t m = 0; m < w->nmt; m++) {
        vibopt_shock_mount_peak *mp = &r->mounts[m];
        store_mount(w, p, m, mp);
        for (int a = 0; a < 3; a++) {
            r->max_utilisation = fmax(r->max_utilisation, mp->utilisation[a]);
            r->max_travel_used = fmax(r->max_travel_used, fabs(mp->peak_travel_used[a]));
        }
    }
    r->valid = 1;
}

vibopt_status vibopt_shock_run(vibopt_shock *w, const vibopt_problem *p, size_t idx)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(w, VIBOPT_EARG);
    VO_ARG_MSG(w, p, "vibopt_shock_run: no problem (NULL)");
    if (routed(w, idx) != w) {   /* planned at the shock's own operating point */
        vibopt_shock *r = w->route[idx];
        vibopt_status st = vibopt_shock_run(r, p, idx);
        if (st != VIBOPT_OK)
            return VO_ERR(w, st, "%s", r->errmsg);
        return VIBOPT_OK;
    }
    if (!w->planned)
        return VO_ERR(w, VIBOPT_EARG, "shock: vibopt_shock_plan has not succeeded");
    if (idx >= w->nshocks || idx >= p->nshocks)
        return VO_ERR(w, VIBOPT_EARG, "shock: no shock %zu", idx);
    const vo_shock *sh = &p->shocks[idx];
    if (sh->pulse != VO_PULSE_TABLE && !(sh->duration > 0))
        return VO_ERR(w, VIBOPT_EINPUT, "shock %s: duration must be positive", sh->name);
    if (sh->pulse == VO_PULSE_TABLE && sh->ntable + 3 > w->segcap)
        return VO_ERR(w, VIBOPT_EARG, "shock %s: table larger than planned", sh->name);
    w->res[idx].valid = 0;
    w->nreached[idx] = 0;
    vibopt_status st = setup_shock(w, p, idx);
    if (st != VIBOPT_OK)
        return st;
    vibopt_shock_result *r = &w->res[idx];
    vo_shock_dynamic_rates(w, p);
    r->integrated = vo_shock_needs_integration(w, p);
    r->steps = 0;
    if (r->integrated) {
        if ((st = vo_shock_nl_run(w, p, idx)) != VIBOPT_OK)
            return st;
    } else {
        vo_shock_nl_forget(w->nl, idx);
        scan(w);
        polish_peaks(w, r->t_end);
    }
    vo_shock_store_result(w, p, idx);
    return VIBOPT_OK;
}

/* ---- exact evaluation ------------------------------------------------------ */

/* h(t) of shock idx exactly, from its stored segment-start states (t clamped into the
 * scanned span); returns the segment. */
static size_t modal_state_at(const vibopt_shock *w, size_t idx, double t, double complex *h)
{
    size_t nm = w->cm->nm, si = 0, N = w->N;
    const vo_seg *seg = w->seg_all + idx * w->segcap;
    const double complex *hseg = w->hseg_all + idx * w->segcap * N;
    while (si + 1 < w->nreached[idx] && t > seg[si].t1)
        si++;
    const vo_seg *s = &seg[si];
    double tau = fmin(fmax(t - s->t0, 0), s->t1 - s->t0);
    double a0 = vo_shock_seg_accel(s, s->t0);
    double th = s->W * s->t0 + s->ph;
    if (s->zero) {
        for (size_t j = 0; j < nm; j++)
            h[j] = cexp(w->cm->lam[j] * tau) * hseg[si * N + j];
        return si;
    }
    for (size_t j = 0; j < nm; j++) {
        double complex E, F1, F2;
        seg_coeffs(s, w->cm->lam[j], tau, &E, &F1, &F2);
        double complex f = 0;
        if (s->sine)
            f = s->P * (sin(th) * F1 + cos(th) * F2);
        else if (!s->zero)
            f = a0 * F1 + s->a1 * F2;
        h[j] = E * hseg[si * N + j] + f;
    }
    return si;
}

/* An integrated shock's response: q from the stored states, d through the mount maps. */
static vibopt_status nl_response(const vibopt_shock *w, size_t idx, double t, double *q,
                                 double *d)
{
    double *qq = w->yb[0];   /* scratch of nout >= n: the scan is over */
    vo_shock_nl_response(w, idx, t, qq);
    if (q)
        memcpy(q, qq, w->n * sizeof *q);
    for (size_t m = 0; d && m < w->nmt; m++) {
        const double *G = w->G + 36 * m;
        size_t b = w->ends[2 * m], to = w->ends[2 * m + 1];
        for (size_t a = 0; a < 3; a++) {
            double v = 0;
            for (size_t j = 0; j < 6; j++) {
                v += G[6 * a + j] * qq[6 * b + j];
                if (to != VO_GROUND)
                    v += G[18 + 6 * a + j] * qq[6 * to + j];
            }
            d[3 * m + a] = v;
        }
    }
    return VIBOPT_OK;
}

vibopt_status vibopt_shock_response(const vibopt_shock *w, size_t idx, double t, double *q,
                                    double *d)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    if (!w || idx >= w->nshocks)
        return VIBOPT_EARG;
    if (routed(w, idx) != w)
        return vibopt_shock_response(routed(w, idx), idx, t, q, d);
    VO_ARG(isfinite(t) && t >= 0, VIBOPT_EARG);
    if (vo_shock_nl_has(w->nl, idx))
        return nl_response(w, idx, t, q, d);
    if (w->nreached[idx] == 0)
        return VIBOPT_EARG;
    double complex *h = w->hb[0];   /* scratch: the scan is over */
    modal_state_at(w, idx, t, h);
    size_t no = w->nout, nm = w->cm->nm;
    const double *cr = w->cr_all + idx * w->N * no, *ci = w->ci_all + idx * w->N * no;
    for (size_t k = 0; k < no; k++) {
        double v = 0;
        for (size_t j = 0; j < nm; j++)
            v += cr[j * no + k] * creal(h[j]) - ci[j * no + k] * cimag(h[j]);
        if (k < w->n) {
            if (q)
                q[k] = v;
        } else if (d) {
            d[k - w->n] = v;
        }
    }
    return VIBOPT_OK;
}
