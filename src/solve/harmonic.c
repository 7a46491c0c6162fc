/* solve/harmonic.c: frequency response (K + i Kh - w^2 M + i w C) X = F(w) on a planned grid. */
#include <complex.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "vibopt/harmonic.h"
#include "solve/assemble_impl.h"
#include "solve/harmonic_impl.h"
#include "solve/harmonic_modal.h"
#include "solve/harmonic_work.h"
#include "core/blas.h"

/* how many points go side by side at most on this processor: the one place the lanes'
 * instance is chosen (solve/harmonic_lanes2.c, solve/harmonic_lanes4.c) */
static size_t lanes_here(void)
{
#if VO_QUAD
    return __builtin_cpu_supports("avx2") ? 4 : 2;
#else
    return VO_LMAX;
#endif
}

/* ---- lifetime ---------------------------------------------------------------------- */

static int alloc_result(vibopt_harmonic_result *r, size_t cap, size_t n, size_t nmt)
{
    size_t m = nmt ? nmt : 1;
    r->n = n;
    r->nmounts = nmt;
    r->freq_hz = malloc(cap * sizeof(double));
    r->applied = malloc(cap * sizeof(double));
    r->amplitude = malloc(cap * n * sizeof(double));
    r->phase = malloc(cap * n * sizeof(double));
    r->deflection = malloc(cap * 3 * m * sizeof(double));
    r->force = malloc(cap * 3 * m * sizeof(double));
    r->transmissibility = malloc(cap * m * sizeof(double));
    r->total_transmissibility = malloc(cap * sizeof(double));
    r->natural_hz = malloc(n * sizeof(double));
    r->peaks = calloc(n, sizeof *r->peaks);
    r->mounts = calloc(m, sizeof *r->mounts);
    return r->freq_hz && r->applied && r->amplitude && r->phase && r->deflection &&
           r->force && r->transmissibility && r->total_transmissibility && r->natural_hz &&
           r->peaks && r->mounts;
}

static void free_result(vibopt_harmonic_result *r)
{
    free(r->freq_hz);
    free(r->applied);
    free(r->amplitude);
    free(r->phase);
    free(r->deflection);
    free(r->force);
    free(r->transmissibility);
    free(r->total_transmissibility);
    free(r->natural_hz);
    free(r->peaks);
    free(r->mounts);
    free(r->speed);
    free(r->isolation_db);
    free(r->own_deflection);
}

static size_t grid_capacity(const vibopt_problem *p, size_t i)
{
    size_t pts = p->harmonics[i].points ? p->harmonics[i].points : 1;
    return pts + 6 * p->nbodies;
}

/* the fixed point's storage for na amplitude axes (harmonic_work.h's ad, ab, aS; aS: Y's
 * axes, their positions, the axes' indices, the row swaps of I + W D's factors) */
static int ampl_alloc(vibopt_harmonic *w, size_t na)
{
    size_t n = w->n;
    w->ad = malloc((na + n) * sizeof *w->ad);
    w->ab = malloc((3 * na + n + n * na + 3 * na * na) * sizeof *w->ab);
    w->aS = malloc(4 * na * sizeof *w->aS);
    w->al = malloc(2 * na * sizeof *w->al);
    if (!w->ad || !w->ab || !w->aS || !w->al)
        return 0;
    for (size_t q = 0; q < na; q++)
        w->aS[2 * na + q] = vo_hampl_axis(w->ampl, q);
    return 1;
}

/* Every case's own_deflection (contract 10.2), where a problem with amplitude axes meets a
 * workspace made without: 1, 0 out of memory */
static int ampl_results(vibopt_harmonic *w, const vibopt_problem *p)
{
    for (size_t i = 0; i < w->nh; i++)
        if (!w->res[i].own_deflection &&
            !(w->res[i].own_deflection =
                  malloc(grid_capacity(p, i) * 3 * (p->nmounts ? p->nmounts : 1) * sizeof(double))))
            return 0;
    return 1;
}

/* The fixed point's axes are p's as this sweep finds them: the workspace was made from one
 * problem, but the optimiser's catalogue stage gives mounts parts whose amplitude lists
 * (contract 10.2) the mounts it was made from did not have, or other ones. Made again when
 * they differ (the settings and totals carried over). */
static vibopt_status ampl_refresh(vibopt_harmonic *w, const vibopt_problem *p)
{
    if (vo_hampl_matches(w->ampl, p))
        return VIBOPT_OK;
    vo_hampl *h = vo_problem_has_ampl(p) ? vo_hampl_create(p) : NULL;
    vo_hampl_inherit(h, w->ampl);
    vo_hampl_free(w->ampl);
    free(w->ad);
    free(w->ab);
    free(w->aS);
    free(w->al);
    w->ad = NULL;
    w->ab = NULL;
    w->aS = NULL;
    w->al = NULL;
    w->ampl = h;
    for (size_t i = 0; !vo_problem_has_ampl(p) && i < w->nh; i++) {   /* none left: none */
        free(w->res[i].own_deflection);
        w->res[i].own_deflection = NULL;
    }
    if (vo_problem_has_ampl(p) &&
        (!h || !ampl_alloc(w, vo_hampl_count(h)) || !ampl_results(w, p)))
        return VO_ERR(w, VIBOPT_ENOMEM, "harmonic: out of memory for the amplitude axes");
    return VIBOPT_OK;
}

vibopt_harmonic *vibopt_harmonic_create(const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    if (!p || p->nbodies == 0)
        return NULL;
    vibopt_harmonic *w = calloc(1, sizeof *w);
    if (!w)
        return NULL;
    size_t n = 6 * p->nbodies, m = p->nmounts ? p->nmounts : 1;
    w->n = n;
    w->nb = p->nbodies;
    w->nmt = p->nmounts;
    w->nh = p->nharmonics;
    w->dynamic = vo_problem_has_dynamic(p) || vo_problem_has_attach(p);
    w->linv = pow(1 + sqrt(2.0), (double)n - 1);
    w->G = malloc(m * 36 * sizeof(double));
    w->Gd = malloc(m * VO_GD * sizeof(double));
    w->T = malloc(m * 9 * sizeof(double));
    w->Kc = malloc(n * n * sizeof(double));
    w->Mc = malloc(n * n * sizeof(double));
    w->ev = malloc(n * sizeof(double));
    w->nat = malloc(n * sizeof(double));
    w->Z = malloc(n * n * sizeof *w->Z);
    w->X = malloc(n * sizeof *w->X);
    w->ipiv = malloc(n * sizeof *w->ipiv);
    w->cwork = malloc(2 * n * sizeof *w->cwork);
    w->rwork = malloc(2 * n * sizeof *w->rwork);
    w->F0 = malloc(n * sizeof(double));
    w->P = malloc(n * sizeof(double));
    w->Pc = malloc(n * sizeof(double));
    w->res = calloc(w->nh ? w->nh : 1, sizeof *w->res);
    w->rate = malloc(3 * m * sizeof *w->rate);
    w->fdep = malloc(3 * m * sizeof *w->fdep);
    w->csum = malloc(4 * sizeof *w->csum);
    w->fw = malloc(3 * m * sizeof *w->fw);
    if (w->dynamic) {
        w->Kd = malloc(n * n * sizeof(double));
        w->Khd = malloc(n * n * sizeof(double));
    }
    if (n <= SMALL_N)
        w->Zb = malloc(n * n * sizeof *w->Zb);
    w->lanes = VO_PAIRS ? vo_phase_lanes() : 1;
    w->lanes_max = n <= SMALL_N ? lanes_here() : 1;
    int lanes_ok = 1;
    if (VO_LMAX > 1 && n <= SMALL_N) {
        size_t L = VO_LMAX;
        w->Zp = malloc(2 * L * n * n * sizeof *w->Zp);
        w->basep = malloc(4 * VO_DUP * n * n * sizeof *w->basep);
        w->Xp = malloc(2 * L * n * sizeof *w->Xp);
        w->dinvp = malloc(2 * L * n * sizeof *w->dinvp);
        w->Xs = malloc((L - 1) * n * sizeof *w->Xs);
        w->F0s = malloc((L - 1) * n * sizeof *w->F0s);
        lanes_ok = w->Zp && w->basep && w->Xp && w->dinvp && w->Xs && w->F0s;
        for (size_t l = 1; l < L; l++)
            lanes_ok = lanes_ok && (w->rates[l] = malloc(3 * m * sizeof *w->rates[l])) != NULL;
    }
    int ok = (!w->dynamic || (w->Kd && w->Khd)) && (n > SMALL_N || w->Zb) && w->G && w->Gd && w->T &&
             lanes_ok &&
             w->Kc && w->Mc &&
             w->ev && w->nat && w->Z && w->X && w->ipiv && w->cwork && w->rwork && w->F0 &&
             w->P && w->Pc && w->res && w->rate && w->fdep && w->csum && w->fw;
    for (size_t i = 0; ok && i < w->nh; i++) {
        size_t cap = grid_capacity(p, i);
        ok = alloc_result(&w->res[i], cap, n, p->nmounts);
        if (ok && p->harmonics[i].is_order)
            ok = (w->res[i].speed = malloc(cap * sizeof(double))) != NULL;
        if (ok && vo_problem_has_attach(p))   /* contract 10.6 */
            ok = (w->res[i].isolation_db = malloc(cap * 3 * p->nmounts * sizeof(double))) != NULL;
        if (cap > w->gridcap)
            w->gridcap = cap;
    }
    if (ok) {
        w->grid = malloc((w->gridcap ? w->gridcap : 1) * sizeof(double));
        w->gridn = malloc((w->gridcap ? w->gridcap : 1) * sizeof(double));
        double q = 0;
        lapack_int ln = (lapack_int)n;
        ok = w->grid && w->gridn && LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'N', 'L', ln, w->Kc, ln, w->Mc,
                                           ln, w->ev, &q, -1) == 0;
        w->lwork = (size_t)q + 1;
        ok = ok && (w->work = malloc(w->lwork * sizeof(double))) != NULL;
    }
    if (ok && n >= VO_HMODAL_MIN_DOFS && w->nh)
        ok = (w->hm = vo_hmodal_create(n)) != NULL;
    if (ok && vo_problem_has_ampl(p))
        ok = (w->ampl = vo_hampl_create(p)) != NULL && ampl_alloc(w, vo_hampl_count(w->ampl)) &&
             ampl_results(w, p);
    if (!ok) {
        vibopt_harmonic_free(w);
        return NULL;
    }
    return w;
}

void vibopt_harmonic_free(vibopt_harmonic *w)
{
    if (!w)
        return;
    vo_hmodal_free(w->hm);
    vo_hampl_free(w->ampl);
    free(w->ad);
    free(w->ab);
    free(w->aS);
    free(w->al);
    free(w->G);
    free(w->Gd);
    free(w->T);
    free(w->Kc);
    free(w->Mc);
    free(w->Kd);
    free(w->Khd);
    free(w->Zb);
    free(w->Zp);
    free(w->basep);
    free(w->Xp);
    free(w->dinvp);
    free(w->Xs);
    free(w->F0s);
    for (size_t l = 1; l < VO_LMAX; l++)
        free(w->rates[l]);
    free(w->rate);
    free(w->fdep);
    free(w->csum);
    free(w->fw);
    free(w->ev);
    free(w->nat);
    free(w->work);
    free(w->Z);
    free(w->X);
    free(w->ipiv);
    free(w->cwork);
    free(w->rwork);
    free(w->F0);
    free(w->P);
    free(w->Pc);
    free(w->grid);
    free(w->gridn);
    if (w->res)
        for (size_t i = 0; i < w->nh; i++)
            free_result(&w->res[i]);
    free(w->res);
    free(w);
}

const char *vibopt_harmonic_errmsg(const vibopt_harmonic *w)
{
    return w ? w->errmsg : VO_NO_HANDLE;
}

const vibopt_harmonic_result *vibopt_harmonic_get(const vibopt_harmonic *w, size_t i)
{
    return (w && i < w->nh) ? &w->res[i] : NULL;
}

/* ---- planning: mount maps, natural frequencies, grid, load --------------------------- */

static vibopt_status natural_frequencies(vibopt_harmonic *w, const vibopt_system *s)
{
    size_t n = w->n;
    lapack_int ln = (lapack_int)n;
    memcpy(w->Kc, s->K, n * n * sizeof(double));
    memcpy(w->Mc, s->M, n * n * sizeof(double));
    lapack_int info = LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'N', 'L', ln, w->Kc, ln, w->Mc,
                                         ln, w->ev, w->work, (lapack_int)w->lwork);
    if (info != 0)
        return VO_ERR(w, VIBOPT_ENUMERIC, "harmonic: eigen-solve failed (info %d)", (int)info);
    for (size_t i = 0; i < n; i++)
        w->nat[i] = sqrt(fmax(w->ev[i], 0)) / (2 * VO_PI);
    return VIBOPT_OK;
}

/* pts abscissae equally spaced over [x0, x1] merged with the natural frequencies' own
 * abscissae nat[k] / div inside it (both ascending), near-duplicates dropped: x[] gets the
 * abscissae, f[] the frequencies (div * x, or the natural frequency itself). With div 1 the
 * abscissae are the frequencies (a frequency sweep), with div = order the engine speeds.
 * Bounded by construction whatever the numbers (the parser refuses a range whose points
 * cannot be formed, model/parse_orders.c): nat is read below nn only, and each pass takes
 * one equally spaced point or one natural frequency, so x[], f[] get at most pts + nn
 * entries (their capacity, vo_harmonic_grid) and nat_out at most nn. */
static size_t merge_grid(const double *nat, size_t nn, double x0, double x1, size_t pts,
                         double div, double *x, double *f, size_t *nnat, double *nat_out)
{
    size_t i = 0, k = 0, cnt = 0, cap = pts + nn;
    double tol = VO_HARMONIC_GRID_RTOL * fmax(fabs(x1), fabs(x0)), last_nat = 0;
    *nnat = 0;
    while (k < nn && nat[k] / div < x0)
        k++;
    while (cnt < cap) {
        int have_e = i < pts, have_n = k < nn && nat[k] / div <= x1;
        if (!have_e && !have_n)
            break;
        double xe = have_e ? (pts > 1 ? x0 + (x1 - x0) * (double)i / (double)(pts - 1) : x0)
                           : 0;
        double xn = have_n ? nat[k] / div : 0;
        double v, fv;
        if (have_n && (!have_e || xn <= xe)) {
            v = xn;
            fv = nat[k];
            if (nat_out && *nnat < nn && (*nnat == 0 || fabs(last_nat - v) > tol)) {
                nat_out[(*nnat)++] = fv;
                last_nat = v;
            }
            k++;
        } else {
            v = xe;
            fv = div * xe;
            i++;
        }
        if (cnt > 0 && fabs(v - x[cnt - 1]) <= tol)
            continue;
        x[cnt] = v;
        f[cnt++] = fv;
    }
    return cnt;
}

size_t vo_harmonic_grid(const vo_harmonic *h, const double *nat, size_t nn, double *f,
                        double *speed, size_t *nnat, double *nat_out)
{
    size_t pts = h->points ? h->points : 1;
    if (!h->is_order)
        return merge_grid(nat, nn, h->range[0], h->range[1], pts, 1.0, f, f, nnat, nat_out);
    return merge_grid(nat, nn, h->speed[0], h->speed[1], pts, h->order, speed, f, nnat,
                      nat_out);
}

void vo_harmonic_patterns(const vibopt_problem *p, const vo_harmonic *h, double *P,
                          double *Pc)
{
    const vo_body *b = &p->bodies[h->body];
    const double *at = h->has_at ? h->at : b->cog;
    double zero[3] = {0, 0, 0};
    size_t n = 6 * p->nbodies;
    memset(P, 0, n * sizeof(double));
    memset(Pc, 0, n * sizeof(double));
    if (h->kind == VO_HARM_UNBALANCE)
        vo_point_load(p, h->body, at, h->dir, zero, P);
    else
        vo_point_load(p, h->body, at, h->force, h->moment, P);
    if (h->ncrank)
        vo_point_load(p, h->body, at, zero, p->engine.crank_axis, Pc);
}

static void load_pattern(vibopt_harmonic *w, const vibopt_problem *p, const vo_harmonic *h)
{
    vo_harmonic_patterns(p, h, w->P, w->Pc);
}

/* Load scale of P and |applied force| at frequency f (Hz). */
static void load_scale(const vo_harmonic *h, double f, double *scale, double *applied)
{
    if (h->kind == VO_HARM_UNBALANCE) {
        double span = h->range[1] - h->range[0];
        double x = span != 0 ? (f - h->range[0]) / span : 0;
        double A = h->unbalance[0] + (h->unbalance[1] - h->unbalance[0]) * x;
        double om = 2 * VO_PI * f;
        *scale = A * om * om;
        *applied = fabs(*scale);
    } else {
        *scale = 1;
        *applied = sqrt(h->force[0] * h->force[0] + h->force[1] * h->force[1] +
                        h->force[2] * h->force[2]);
    }
}

static void dynamic_base(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s);
static void mount_rates(vibopt_harmonic *w, const vibopt_problem *p);
static void plan_bound(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s);

/* The load vector w->F0 of case h at frequency f (Hz) and engine speed n (rev/s, order
 * sweeps; the crank torque's table is over it), and |applied force| (the crank torque is a
 * moment: it adds none). Every part is in phase. */
void vo_harmonic_excitation(const vo_harmonic *h, double f, double n, double *scale,
                            double *torque, double *applied)
{
    load_scale(h, f, scale, applied);
    *torque = vo_harmonic_crank_torque(h, n);
}

static void point_load(vibopt_harmonic *w, const vo_harmonic *h, double f, double n,
                       double *applied)
{
    double scale, t;
    vo_harmonic_excitation(h, f, n, &scale, &t, applied);
    w->pt_scale = scale;
    if (!h->ncrank) {   /* F0 = scale P exactly, as before crank torques existed */
        for (size_t i = 0; i < w->n; i++)
            w->F0[i] = scale * w->P[i];
        return;
    }
    for (size_t i = 0; i < w->n; i++)
        w->F0[i] = scale * w->P[i] + t * w->Pc[i];
}

/* Check the case, map the mounts, build the load and take the natural frequencies: nat_hz
 * when the caller has them (the modal module solved the same K and M), else solved here. */
static vibopt_status prepare(vibopt_harmonic *w, const vibopt_problem *p,
                             const vibopt_system *s, size_t idx, const double *nat_hz)
{
    if (idx >= w->nh || idx >= p->nharmonics)
        return VO_ERR(w, VIBOPT_EARG, "harmonic: no case %zu", idx);
    if (!s || s->n != w->n || p->nmounts != w->nmt || p->nbodies != w->nb)
        return VO_ERR(w, VIBOPT_EARG, "harmonic: system does not match the problem");
    if (p->harmonics[idx].body >= p->nbodies)
        return VO_ERR(w, VIBOPT_EARG, "harmonic %s: no body", p->harmonics[idx].name);
    for (size_t i = 0; i < w->nmt; i++)
        vo_mount_map(p, &p->mounts[i], w->G + 36 * i, w->G + 36 * i + 18, w->T + 9 * i);
    for (size_t e = 0; e < 36 * w->nmt; e++)
        for (size_t c = 0; c < VO_GD / 36; c++)
            w->Gd[VO_GD / 36 * e + c] = w->G[e];
    w->hname = p->harmonics[idx].name;
    vibopt_status st = ampl_refresh(w, p);
    if (st != VIBOPT_OK)
        return st;
    load_pattern(w, p, &p->harmonics[idx]);
    mount_rates(w, p);
    if (w->dynamic)
        dynamic_base(w, p, s);
    plan_bound(w, p, s);
    w->grp_end = 0;
#if VO_PAIRS
    if (w->Zp)
        vo_lanes_plan(w, s);
#endif
    if (w->hm) { /* a sweep too short to repay the eigendecomposition stays direct, and so
                  * does one whose load is not one fixed pattern (a crank torque over speed) or
                  * whose rates depend on frequency */
        const vo_harmonic *h = &p->harmonics[idx];
        int fixed = h->points >= VO_HMODAL_MIN_POINTS && !h->ncrank && !w->dynamic;
        vo_hmodal_new_sweep(w->hm, fixed ? w->P : NULL, 2 * VO_PI * h->range[0],
                            2 * VO_PI * h->range[1]);
    }
    if (!nat_hz)
        return natural_frequencies(w, s);
    memcpy(w->nat, nat_hz, w->n * sizeof(double));
    return VIBOPT_OK;
}

/* The per-point loops below (assembly, LU, solves, mount outputs) do their complex
 * arithmetic by hand on the real and imaginary parts (a double complex is two doubles in a
 * row, C11 6.2.5), operation for operation as GCC expands the C99 operators they replace:
 * (a + ib)(c + id) = (ac - bd) + i(ad + bc), a real times a complex part by part, and
 * re + I im = (re + 0 im) + i im. So the numbers are the complex expressions' bit for bit,
 * signed zeros included (an exactly zero response's phase is 0, -0 or pi by them), without
 * the NaN check after every product and the reloads that complex pointers cost. */

/* ---- frequency-dependent rates (README 'Dynamic rates') -------------------------------- */

/* The complex rate of mount axis a at f (Hz): k g(f) with a dynamic rate, else k (1 + i eta). */
static inline double complex axis_rate(const vo_mount *mt, size_t a, double f)
{
    if (mt->att.present)   /* the series pair's, less the mount's damping C adds back */
        return vo_attach_axis_z(mt, (int)a, f) - I * (2 * VO_PI * f * mt->c[a]);
    if (mt->dyn[a].kind == VO_DYN_NONE)
        return mt->k[a] * (1 + I * mt->eta);
    double re, im;
    vo_dyn_g(&mt->dyn[a], f, &re, &im);
    return mt->k[a] * (re + I * im);
}

/* Zr + i Zi += z v v^T for the deflection row v of mount m's axis a: v is row a of Gb on
 * the body's six DOFs and of Gt on the other end's; Zr and Zi are n x n real. */
static void add_axis(double *Zr, double *Zi, size_t n, const vo_mount *mt, const double *Gb,
                     const double *Gt, size_t a, double complex z)
{
    size_t ends[2] = {mt->body, mt->to};
    const double *rows[2] = {Gb + 6 * a, Gt + 6 * a};
    int ne = mt->to == VO_GROUND ? 1 : 2;
    for (int e1 = 0; e1 < ne; e1++)
        for (int e2 = 0; e2 < ne; e2++)
            for (size_t c = 0; c < 6; c++) {
                size_t o = (6 * ends[e2] + c) * n + 6 * ends[e1];
                double zr = creal(z) * rows[e2][c], zi = cimag(z) * rows[e2][c];
                double *re = Zr + o, *im = Zi + o;
                for (size_t r = 0; r < 6; r++) {
                    re[r] += zr * rows[e1][r];
                    im[r] += zi * rows[e1][r];
                }
            }
}

/* Planned once per sweep: Kd + i Khd = K + i Kh with each frequency-independent dynamic axis
 * changed from its static rate (no loss: the reader keeps eta 0 on such mounts) to
 * k ratio (1 + i eta). */
static void dynamic_base(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s)
{
    size_t n = w->n;
    memcpy(w->Kd, s->K, n * n * sizeof(double));
    memcpy(w->Khd, s->Kh, n * n * sizeof(double));
    for (size_t m = 0; m < w->nmt; m++) {
        const vo_mount *mt = &p->mounts[m];
        const double *Gb = w->G + 36 * m, *Gt = Gb + 18;
        for (size_t a = 0; mt->att.present && a < 3; a++)   /* base k + i w c, as a dynamic axis' */
            add_axis(w->Kd, w->Khd, n, mt, Gb, Gt, a, vo_attach_base_change(mt, (int)a));
        for (size_t a = 0; mt->dynamic && !mt->att.present && a < 3; a++)
            if (mt->dyn[a].kind != VO_DYN_NONE && !vo_dyn_depends_on_f(&mt->dyn[a]))
                add_axis(w->Kd, w->Khd, n, mt, Gb, Gt, a, axis_rate(mt, a, 0) - mt->k[a]);
    }
}

/* Planned once per sweep: every mount axis' complex rate (those that vary with frequency
 * are set again at every point by point_rates), and the list of the varying ones. */
static void mount_rates(vibopt_harmonic *w, const vibopt_problem *p)
{
    w->nfdep = 0;
    for (size_t m = 0; m < w->nmt; m++)
        for (size_t a = 0; a < 3; a++) {
            const vo_mount *mt = &p->mounts[m];
            w->rate[3 * m + a] = axis_rate(mt, a, 0);
            for (size_t l = 1; l < VO_LMAX; l++)   /* the axes that do not vary: equal */
                if (w->rates[l])
                    w->rates[l][3 * m + a] = w->rate[3 * m + a];
            if (vo_dyn_depends_on_f(&mt->dyn[a]) || mt->att.present)
                w->fdep[w->nfdep++] = 3 * m + a;
        }
}

/* The rates of the frequency-dependent axes at f (Hz) into rate (3 nmounts). */
static void point_rates(const vibopt_harmonic *w, const vibopt_problem *p, double f,
                        double complex *rate)
{
    for (size_t q = 0; q < w->nfdep; q++) {
        size_t m = w->fdep[q] / 3, a = w->fdep[q] % 3;
        if (p->mounts[m].dyn[a].kind != VO_DYN_AMPL)   /* set by their fixed point */
            rate[w->fdep[q]] = axis_rate(&p->mounts[m], a, f);
    }
}

/* col[2 r] += zr v[r], col[2 r + 1] += zi v[r] for the six rows of one body's block */
static inline void add_column6(double *col, double zr, double zi, const double *v)
{
    /* loaded once: the compiler must assume that col may alias v */
    double v0 = v[0], v1 = v[1], v2 = v[2], v3 = v[3], v4 = v[4], v5 = v[5];
    col[0] += zr * v0;
    col[1] += zi * v0;
    col[2] += zr * v1;
    col[3] += zi * v1;
    col[4] += zr * v2;
    col[5] += zi * v2;
    col[6] += zr * v3;
    col[7] += zi * v3;
    col[8] += zr * v4;
    col[9] += zi * v4;
    col[10] += zr * v5;
    col[11] += zi * v5;
}

/* Z += z v v^T for the deflection row v of mount m's axis a (add_axis' complex form, its
 * arithmetic by hand: (zr + I zi) g = ((zr + 0 zi) g, zi g)). */
static void add_axis_point(double complex *Zc, size_t n, const vo_mount *mt, const double *Gb,
                           const double *Gt, size_t a, double complex z)
{
    size_t ends[2] = {mt->body, mt->to};
    const double *rows[2] = {Gb + 6 * a, Gt + 6 * a};
    int ne = mt->to == VO_GROUND ? 1 : 2;
    double *Z = (double *)Zc;
    for (int e1 = 0; e1 < ne; e1++) {
        const double *v = rows[e1];
        for (int e2 = 0; e2 < ne; e2++)
            for (size_t c = 0; c < 6; c++) {
                double *col = Z + 2 * ((6 * ends[e2] + c) * n + 6 * ends[e1]);
                double zi = cimag(z) * rows[e2][c], zr = creal(z) * rows[e2][c] + 0.0 * zi;
                add_column6(col, zr, zi, v);
            }
    }
}

/* add_axis_point for one body (n = 6; every mount goes to ground, so v is row a of Gb
 * alone): the same operations on the same elements, its loop unrolled, each complex entry
 * one pair (zr v_r, zi v_r). */
static VO_HOT_INLINE void add_axis_one_body(double *Z, const double *v, double complex z)
{
#if VO_PAIRS
    vo_pair vv[6];
    VO_UNROLL_SMALL
    for (size_t r = 0; r < 6; r++)
        vv[r] = (vo_pair){v[r], v[r]};
    VO_UNROLL_SMALL
    for (size_t c = 0; c < 6; c++) {
        double zi = cimag(z) * v[c], zr = creal(z) * v[c] + 0.0 * zi;
        vo_pair zz = {zr, zi};
        VO_UNROLL_SMALL
        for (size_t r = 0; r < 6; r++)
            pair_store(Z + 12 * c + 2 * r, pair_load(Z + 12 * c + 2 * r) + zz * vv[r]);
    }
#else
    for (size_t c = 0; c < 6; c++) {
        double *col = Z + 12 * c;
        double zi = cimag(z) * v[c], zr = creal(z) * v[c] + 0.0 * zi;
        add_column6(col, zr, zi, v);
    }
#endif
}

/* Z (the base, built from Kd, Khd) gets every frequency-dependent axis' k (g(f) - 1) v v^T,
 * at the rates point_rates set. */
static void dynamic_axes(const vibopt_harmonic *w, const vibopt_problem *p, double complex *Z)
{
    for (size_t q = 0; q < w->nfdep; q++) {
        size_t m = w->fdep[q] / 3, a = w->fdep[q] % 3;
        const vo_mount *mt = &p->mounts[m];
        if (!mt->dynamic && !mt->att.present)
            continue;
        if (w->n == 6)
            add_axis_one_body((double *)Z, w->G + 36 * m + 6 * a, w->rate[w->fdep[q]] - mt->k[a]);
        else
            add_axis_point(Z, w->n, mt, w->G + 36 * m, w->G + 36 * m + 18, a,
                           w->rate[w->fdep[q]] - mt->k[a]);
    }
}

/* ||Z||_1 */
static double z_norm1(const double complex *Zc, size_t n)
{
    const double *Z = (const double *)Zc;
    double nrm = 0;
    for (size_t j = 0; j < n; j++) {
        double col = 0;
        for (size_t i = 2 * j * n; i < 2 * (j * n + n); i += 2)
            col += sqrt(Z[i] * Z[i] + Z[i + 1] * Z[i + 1]);
        nrm = maxd(nrm, col);
    }
    return nrm;
}

/* Z = K - w^2 M + i (Kh + w C) entry by entry over nn entries (re + I im by hand; nn is
 * even: 36 per body squared). With pairs, two entries' real parts at once and two
 * imaginary parts at once, then interleaved. */
static VO_HOT_INLINE void assemble_base(double *Z, const double *K, const double *M,
                                        const double *Kh, const double *C, size_t nn,
                                        double om, double om2)
{
#if VO_PAIRS
    const vo_pair o = {om, om}, o2 = {om2, om2}, zero = {0.0, 0.0};
    VO_UNROLL_SMALL
    for (size_t i = 0; i < nn; i += 2) {
        vo_pair re = pair_load(K + i) - o2 * pair_load(M + i);
        vo_pair im = pair_load(Kh + i) + o * pair_load(C + i);
        re = re + zero * im;   /* re + I im */
        pair_store(Z + 2 * i, (vo_pair){re[0], im[0]});
        pair_store(Z + 2 * i + 2, (vo_pair){re[1], im[1]});
    }
#else
    for (size_t i = 0; i < nn; i++) {
        double re = K[i] - om2 * M[i], im = Kh[i] + om * C[i];
        Z[2 * i] = re + 0.0 * im;   /* re + I im */
        Z[2 * i + 1] = im;
    }
#endif
}

/* The dynamic stiffness K + i Kh - w^2 M + i w C at om into Z (with dynamic rates: from
 * Kd, Khd, plus the frequency-dependent axes at the current rates). */
static void assemble_point(const vibopt_harmonic *w, const vibopt_problem *p,
                           const vibopt_system *s, double om, double complex *Zc)
{
    size_t n = w->n;
    double om2 = om * om, *Z = (double *)Zc;
    const double *K = w->dynamic ? w->Kd : s->K, *Kh = w->dynamic ? w->Khd : s->Kh;
    if (n == 6)   /* one body: the loop at its constant length, unrolled */
        assemble_base(Z, K, s->M, Kh, s->C, 36, om, om2);
    else
        assemble_base(Z, K, s->M, Kh, s->C, n * n, om, om2);
    if (w->dynamic)
        dynamic_axes(w, p, Zc);
}

static double col_abs_sum(const double *A, size_t n, size_t j)
{
    double s = 0;
    for (size_t i = j * n; i < j * n + n; i++)
        s += fabs(A[i]);
    return s;
}

static double max_col_abs_sum(const double *A, size_t n)
{
    double up = 0;
    for (size_t j = 0; j < n; j++)
        up = maxd(up, col_abs_sum(A, n, j));
    return up;
}

/* Planned once per sweep: what norm1_bound needs (after mount_rates and dynamic_base):
 * ||K||_1, ||M||_1, ||Kh||_1, ||C||_1 (Kd, Khd with dynamic rates), and per
 * frequency-dependent axis ||v v^T||_1 = ||v||_1 max |v_c| of its deflection row v. */
static void plan_bound(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s)
{
    size_t n = w->n;
    const double *K = w->dynamic ? w->Kd : s->K, *Kh = w->dynamic ? w->Khd : s->Kh;
    w->csum[0] = max_col_abs_sum(K, n);
    w->csum[1] = max_col_abs_sum(s->M, n);
    w->csum[2] = max_col_abs_sum(Kh, n);
    w->csum[3] = max_col_abs_sum(s->C, n);
    for (size_t q = 0; q < w->nfdep; q++) {
        size_t m = w->fdep[q] / 3, a = w->fdep[q] % 3;
        const double *rows[2] = {w->G + 36 * m + 6 * a, w->G + 36 * m + 18 + 6 * a};
        int ne = p->mounts[m].to == VO_GROUND ? 1 : 2;
        double v1 = 0, vmax = 0;
        for (int e = 0; e < ne; e++)
            for (size_t c = 0; c < 6; c++) {
                v1 += fabs(rows[e][c]);
                vmax = maxd(vmax, fabs(rows[e][c]));
            }
        w->fw[q] = v1 * vmax;
    }
}

/* ---- one frequency --------------------------------------------------------------------- */

/* Factor w->Z (the dynamic stiffness at om) in place and estimate its reciprocal condition
 * number in the 1-norm: w->rcond, 0 when a pivot is exactly zero. A small system carries
 * w->X (the load) through the elimination, and first gets a certified lower bound on rcond,
 * with ||A^-1||_1 <= ||U^-1||_1 ||L^-1||_1 and ||L^-1||_1 <= (1 + sqrt 2)^(n-1) (pivoting
 * on |re| + |im| keeps |l_ij| <= sqrt 2; M(L)^-1 is largest with every |l_ij| at that):
 * when the bound clears the threshold the estimate could only say the same, and it would
 * cost some five solves more per point. */
static void factor_point(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s,
                         double om)
{
    size_t n = w->n;
    lapack_int ln = (lapack_int)n;
    w->rcond = 0;
    if (n > SMALL_N) {
        double anorm = LAPACKE_zlange_work(LAPACK_COL_MAJOR, '1', ln, ln, w->Z, ln, w->rwork);
        if (LAPACKE_zgetrf_work(LAPACK_COL_MAJOR, ln, ln, w->Z, ln, w->ipiv) != 0 ||
            LAPACKE_zgecon_work(LAPACK_COL_MAJOR, '1', ln, w->Z, ln, anorm, &w->rcond,
                                w->cwork, w->rwork) != 0)
            w->rcond = 0;
        return;
    }
    double complex *dinv = w->cwork + n;
    double uinv;
    int singular = n == 6 ? vo_small_lu_factor_6(w->Z, w->ipiv, dinv, w->rwork, &uinv, w->X)
                          : vo_small_lu_factor(w->Z, n, w->ipiv, dinv, w->rwork, &uinv, w->X);
    if (singular)
        return;
    w->rcond = 1 / (norm1_bound(w, p, om, w->rate) * uinv * w->linv);
    if (w->rcond >= VO_HARMONIC_RCOND_MIN)
        return;
    assemble_point(w, p, s, om, w->Zb);   /* for ||Z||_1: Z holds its factors by now */
    w->rcond = 1 / (z_norm1(w->Zb, n) * vo_small_inv_norm1(w->Z, n, w->ipiv, dinv, w->cwork));
}

/* The mode whose natural frequency is f, if one is (by the eigenvectors of K phi = lam M
 * phi, solved again here: the sweep itself needs only the frequencies), with the DOF
 * holding most of its kinetic energy, as the modal module's dominant DOF. */
static int resonant_mode(vibopt_harmonic *w, const vibopt_problem *p, const vibopt_system *s,
                         double f, size_t *mode, char *lab, size_t len)
{
    size_t n = w->n;
    lapack_int ln = (lapack_int)n;
    memcpy(w->Kc, s->K, n * n * sizeof(double));
    memcpy(w->Mc, s->M, n * n * sizeof(double));
    if (LAPACKE_dsygv_work(LAPACK_COL_MAJOR, 1, 'V', 'L', ln, w->Kc, ln, w->Mc, ln, w->ev,
                           w->work, (lapack_int)w->lwork) != 0)
        return 0;
    size_t k = 0;
    double om2 = (2 * VO_PI * f) * (2 * VO_PI * f);
    for (size_t r = 1; r < n; r++)
        if (fabs(w->ev[r] - om2) < fabs(w->ev[k] - om2))
            k = r;
    double fk = sqrt(fmax(w->ev[k], 0)) / (2 * VO_PI);
    if (!(fabs(fk - f) <= 1e-6 * f + 1e-9))
        return 0;
    const double *phi = w->Kc + k * n;
    double *Mphi = w->rwork, best = -1;
    size_t dof = 0;
    for (size_t i = 0; i < n; i++) {
        double acc = 0;
        for (size_t j = 0; j < n; j++)
            acc += s->M[j * n + i] * phi[j];
        Mphi[i] = acc;
        if (phi[i] * Mphi[i] > best) {
            best = phi[i] * Mphi[i];
            dof = i;
        }
    }
    *mode = k + 1;
    vo_dof_label(p, dof, lab, len);
    return 1;
}

static vibopt_status resonance_error(vibopt_harmonic *w, const vibopt_problem *p,
                                     const vibopt_system *s, double f)
{
    double rc = w->rcond;
    size_t mode = 0;
    char lab[160], what[256] = "a resonance with no damping";
    if (resonant_mode(w, p, s, f, &mode, lab, sizeof lab))
        snprintf(what, sizeof what, "undamped resonance of mode %zu (mostly in %s)", mode, lab);
    return VO_ERR(w, VIBOPT_ESINGULAR,
                  "dynamic stiffness is numerically singular at %.6g Hz (reciprocal condition "
                  "number %.2g < %g): %s; add damping or a loss_factor to the mounts",
                  f, rc, VO_HARMONIC_RCOND_MIN, what);
}

/* X = H(w) F0 * scale by LU of the complex symmetric dynamic stiffness at the rates in
 * w->rate, refused when the dynamic stiffness is too ill-conditioned for the solution to mean
 * anything. */
static vibopt_status solve_rates(vibopt_harmonic *w, const vibopt_problem *p,
                                 const vibopt_system *s, double f, double scale)
{
    size_t n = w->n;
    double om = 2 * VO_PI * f, *X = (double *)w->X;
    /* The one dispatch: a large system with frequency-independent matrices by complex modal
     * superposition (n^2 per point) of the sweep's pattern P times this point's factor, which
     * hands back the points and designs it cannot take (README, "How vibopt computes") */
    if (w->hm && vo_hmodal_point(w->hm, s, om, scale * w->pt_scale, w->X))
        return VIBOPT_OK;
    assemble_point(w, p, s, om, w->Z);
    for (size_t i = 0; i < n; i++) {
        X[2 * i] = scale * w->F0[i];
        X[2 * i + 1] = 0;
    }
    factor_point(w, p, s, om);   /* a small system's forward substitution included */
    if (!(w->rcond >= VO_HARMONIC_RCOND_MIN))
        return resonance_error(w, p, s, f);
    if (n == 6) {   /* one body: the unrolled copy at its constant size */
        vo_small_back_solve_6((const double *)w->Z, (const double *)(w->cwork + n), X);
        return VIBOPT_OK;
    }
    if (n <= SMALL_N) {
        vo_small_back_solve((const double *)w->Z, n, (const double *)(w->cwork + n), X);
        return VIBOPT_OK;
    }
    lapack_int ln = (lapack_int)n;
    if (LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', ln, 1, w->Z, ln, w->ipiv, w->X, ln) != 0)
        return VO_ERR(w, VIBOPT_ENUMERIC, "harmonic: solve failed at %.6g Hz", f);
    return VIBOPT_OK;
}

/* Local deflection d and transmitted local force fl of mount m for the solution X, each
 * three complex numbers as (re, im) pairs, at the rates of the current point. */
/* d += G x for the three rows of G (3 x 6) and the six complex DOFs x of one body, in
 * scalars: each axis' sum in the order j = 0..5, as written per axis */
static inline void deflect(const double *G, const double *x, double d[6])
{
#if VO_PAIRS   /* G's entries VO_DUP times over (w->Gd): each axis' (re, im) as one pair */
    vo_pair d0 = pair_load(d), d1 = pair_load(d + 2), d2 = pair_load(d + 4);
    VO_UNROLL_SMALL
    for (size_t j = 0; j < 6; j++) {
        vo_pair xj = pair_load(x + 2 * j);
        d0 += pair_load(G + VO_DUP * j) * xj;
        d1 += pair_load(G + VO_DUP * (6 + j)) * xj;
        d2 += pair_load(G + VO_DUP * (12 + j)) * xj;
    }
    pair_store(d, d0);
    pair_store(d + 2, d1);
    pair_store(d + 4, d2);
#else
    double d0r = d[0], d0i = d[1], d1r = d[2], d1i = d[3], d2r = d[4], d2i = d[5];
    for (size_t j = 0; j < 6; j++) {
        double xr = x[2 * j], xi = x[2 * j + 1];
        d0r += G[j] * xr;
        d0i += G[j] * xi;
        d1r += G[6 + j] * xr;
        d1i += G[6 + j] * xi;
        d2r += G[12 + j] * xr;
        d2i += G[12 + j] * xi;
    }
    d[0] = d0r;
    d[1] = d0i;
    d[2] = d1r;
    d[3] = d1i;
    d[4] = d2r;
    d[5] = d2i;
#endif
}

/* tot[a] += sum over b of T[3 a + b] fl[b] for the three complex (re, im) axes of a ground
 * mount: its local force in the global frame, added to the total */
static inline void rotate_add(const double *T, const double fl[6], double tot[6])
{
#if VO_PAIRS
    vo_pair f0 = pair_load(fl), f1 = pair_load(fl + 2), f2 = pair_load(fl + 4);
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 3; a++) {
        vo_pair t0 = {T[3 * a], T[3 * a]}, t1 = {T[3 * a + 1], T[3 * a + 1]},
                t2 = {T[3 * a + 2], T[3 * a + 2]};
        pair_store(tot + 2 * a, pair_load(tot + 2 * a) + (t0 * f0 + t1 * f1 + t2 * f2));
    }
#else
    for (size_t a = 0; a < 3; a++)
        for (size_t c = 0; c < 2; c++)
            tot[2 * a + c] += T[3 * a] * fl[c] + T[3 * a + 1] * fl[2 + c] +
                              T[3 * a + 2] * fl[4 + c];
#endif
}

static VO_HOT_INLINE void mount_response(const vibopt_harmonic *w, const vibopt_problem *p,
                                         size_t m, double f, double d[6], double fl[6])
{
    const vo_mount *mt = &p->mounts[m];
    const double *X = (const double *)w->X;
    double om = 2 * VO_PI * f;
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 6; a++)
        d[a] = 0;
    deflect(w->Gd + VO_GD * m, X + 12 * mt->body, d);
    if (mt->to != VO_GROUND)
        deflect(w->Gd + VO_GD * m + VO_GD / 2, X + 12 * mt->to, d);
    VO_UNROLL_SMALL
    for (size_t a = 0; a < 3; a++) {
        double complex z = w->rate[3 * m + a] + I * om * mt->c[a];
        double zr = creal(z), zi = cimag(z), vr = d[2 * a], vi = d[2 * a + 1];
        fl[2 * a] = zr * vr - zi * vi;
        fl[2 * a + 1] = zr * vi + zi * vr;
    }
}

/* ---- amplitude-dependent rates (contract 10.2) ----------------------------------------- */

typedef struct ampl_ctx {
    vibopt_harmonic *w;
    const vibopt_problem *p;
    const vibopt_system *s;
    double f, scale;
} ampl_ctx;

/* The fixed point's solves at one point share its first factorisation: the rates of the
 * axes r of S change by D_r = rate_r - rate0_r, Z = Z0 + V D V^T (V: their deflection rows
 * v_r as columns), so by Woodbury's identity X = X0 - Y D (I + W D)^-1 d0 with Y = Z0^-1 V,
 * W = V^T Y and d0 = V^T X0: every solve after the first (and after the Jacobian's Y) is an
 * exact update in |S| dimensions, the deflections of S's axes d0_S - W D e, the others'
 * v_q^T X. A pivot of I + W D below 1e-6 of its column (a large change) or an axis
 * outside S that moved: a new factorisation. */
/* position of amplitude axis q among Y's columns, ans when not there (the map after aS) */
static inline size_t ab_index(const vibopt_harmonic *w, size_t na, size_t q)
{
    return w->ans ? w->aS[na + q] : 0;
}

/* amplitude axis q's index 3 mount + axis (vo_hampl_axis, kept after the map) */
static inline size_t ab_axis(const vibopt_harmonic *w, size_t na, size_t q)
{
    return w->aS[2 * na + q];
}

static double complex *ab_rate(const vibopt_harmonic *w) { return w->ab; }
static double complex *ab_d(const vibopt_harmonic *w, size_t na) { return w->ab + na; }
static double complex *ab_X(const vibopt_harmonic *w, size_t na) { return w->ab + 2 * na; }
static double complex *ab_Y(const vibopt_harmonic *w, size_t na) { return w->ab + 2 * na + w->n; }
static size_t *ab_perm(const vibopt_harmonic *w, size_t na) { return w->aS + 3 * na; }
static double complex *ab_P(const vibopt_harmonic *w, size_t na)
{
    return w->ab + 2 * na + w->n + w->n * na;
}

/* U X = B (m x k) in place for csolve's U (reciprocal pivots on the diagonal), as parts */
static void back_solve(const double *A, double *B, size_t m, size_t k)
{
    for (size_t c = m; c-- > 0;)
        for (size_t j = 0; j < k; j++) {
            double vr = B[2 * (c * k + j)], vi = B[2 * (c * k + j) + 1];
            for (size_t i = c + 1; i < m; i++) {
                double ar = A[2 * (c * m + i)], ai = A[2 * (c * m + i) + 1];
                double br = B[2 * (i * k + j)], bi = B[2 * (i * k + j) + 1];
                vr -= ar * br - ai * bi;
                vi -= ar * bi + ai * br;
            }
            double ir = A[2 * (c * m + c)], ii = A[2 * (c * m + c) + 1];
            B[2 * (c * k + j)] = vr * ir - vi * ii;
            B[2 * (c * k + j) + 1] = vr * ii + vi * ir;
        }
}

/* A X = B for the m x m A (row-major, overwritten by its LU: L's multipliers below the
 * diagonal, U's reciprocal pivots on it, the rows swapped as perm[c] says) and k right-hand
 * sides B (m x k, row-major), partial pivoting on |re| + |im|, by hand on the parts; 0 when
 * a pivot falls below 1e-6 of its column's largest entry before elimination (or is zero) */
static int csolve(double complex *Ac, double complex *Bc, size_t m, size_t k, size_t *perm)
{
    double *A = (double *)Ac, *B = (double *)Bc;
    for (size_t c = 0; c < m; c++) {
        double big = 0, pv = -1;
        size_t piv = c;
        for (size_t i = 0; i < m; i++) {
            double a = fabs(A[2 * (i * m + c)]) + fabs(A[2 * (i * m + c) + 1]);
            big = maxd(big, a);
            if (i >= c && a > pv) {
                pv = a;
                piv = i;
            }
        }
        if (!(pv > 1e-6 * big) || !(pv > 0))
            return 0;
        perm[c] = piv;
        for (size_t j = 0; piv != c && j < 2 * m; j++) {
            double t = A[2 * c * m + j];
            A[2 * c * m + j] = A[2 * piv * m + j];
            A[2 * piv * m + j] = t;
        }
        for (size_t j = 0; piv != c && j < 2 * k; j++) {
            double t = B[2 * c * k + j];
            B[2 * c * k + j] = B[2 * piv * k + j];
            B[2 * piv * k + j] = t;
        }
        double ar = A[2 * (c * m + c)], ai = A[2 * (c * m + c) + 1], a2 = ar * ar + ai * ai;
        double ir = ar / a2, ii = -ai / a2;
        A[2 * (c * m + c)] = ir;   /* kept as its reciprocal for the back substitution */
        A[2 * (c * m + c) + 1] = ii;
        for (size_t i = c + 1; i < m; i++) {
            double xr = A[2 * (i * m + c)], xi = A[2 * (i * m + c) + 1];
            double lr = xr * ir - xi * ii, li = xr * ii + xi * ir;
            A[2 * (i * m + c)] = lr;
            A[2 * (i * m + c) + 1] = li;
            for (size_t j = c + 1; j < m; j++) {
                double yr = A[2 * (c * m + j)], yi = A[2 * (c * m + j) + 1];
                A[2 * (i * m + j)] -= lr * yr - li * yi;
                A[2 * (i * m + j) + 1] -= lr * yi + li * yr;
            }
            for (size_t j = 0; j < k; j++) {
                double yr = B[2 * (c * k + j)], yi = B[2 * (c * k + j) + 1];
                B[2 * (i * k + j)] -= lr * yr - li * yi;
                B[2 * (i * k + j) + 1] -= lr * yi + li * yr;
            }
        }
    }
    back_solve(A, B, m, k);
    return 1;
}

/* A X = B again for k other right-hand sides B (m x k) by csolve's factors of A and perm:
 * every row swap first, then L's columns, then U's back substitution */
static void csolve_again(const double complex *Ac, const size_t *perm, double complex *Bc,
                         size_t m, size_t k)
{
    const double *A = (const double *)Ac;
    double *B = (double *)Bc;
    for (size_t c = 0; c < m; c++)
        for (size_t j = 0; perm[c] != c && j < 2 * k; j++) {
            double t = B[2 * c * k + j];
            B[2 * c * k + j] = B[2 * perm[c] * k + j];
            B[2 * perm[c] * k + j] = t;
        }
    for (size_t c = 0; c < m; c++)
        for (size_t i = c + 1; i < m; i++) {
            double lr = A[2 * (i * m + c)], li = A[2 * (i * m + c) + 1];
            for (size_t j = 0; j < k; j++) {
                double yr = B[2 * (c * k + j)], yi = B[2 * (c * k + j) + 1];
                B[2 * (i * k + j)] -= lr * yr - li * yi;
                B[2 * (i * k + j) + 1] -= lr * yi + li * yr;
            }
        }
    back_solve(A, B, m, k);
}

/* The solve just made (w->X at w->rate) as the point's base: its rates and deflections
 * (into w->ad too), no Y yet */
static void ampl_rebase(vibopt_harmonic *w, const vibopt_problem *p)
{
    size_t na = vo_hampl_count(w->ampl);
    const double *X = (const double *)w->X;
    for (size_t q = 0; q < na; q++) {
        size_t j = ab_axis(w, na, q), m = j / 3, a = j % 3;
        const vo_mount *mt = &p->mounts[m];
        double dl[6] = {0, 0, 0, 0, 0, 0};
        deflect(w->Gd + VO_GD * m, X + 12 * mt->body, dl);
        if (mt->to != VO_GROUND)
            deflect(w->Gd + VO_GD * m + VO_GD / 2, X + 12 * mt->to, dl);
        w->ad[q] = dl[2 * a] + I * dl[2 * a + 1];
        ab_d(w, na)[q] = w->ad[q];
        ab_rate(w)[q] = w->rate[j];
    }
    memcpy(ab_X(w, na), w->X, w->n * sizeof *w->X);
    w->ans = 0;
    w->abase = 1;
}

/* v^T y for amplitude axis j's deflection row v (3 mount + axis) and n complex y (as 2n
 * doubles), into s[0], s[1] */
static void axis_dot_parts(const vibopt_harmonic *w, const vibopt_problem *p, size_t j,
                           const double *y, double *s)
{
    const vo_mount *mt = &p->mounts[j / 3];
    const double *v = w->G + 36 * (j / 3) + 6 * (j % 3), *yb = y + 12 * mt->body;
    double sr = 0, si = 0;
    for (size_t c = 0; c < 6; c++) {
        sr += v[c] * yb[2 * c];
        si += v[c] * yb[2 * c + 1];
    }
    if (mt->to != VO_GROUND) {
        const double *yt = y + 12 * mt->to;
        for (size_t c = 0; c < 6; c++) {
            sr += v[18 + c] * yt[2 * c];
            si += v[18 + c] * yt[2 * c + 1];
        }
    }
    s[0] = sr;
    s[1] = si;
}

/* e = (I + W D)^-1 d0_S into the scratch e, D the rate changes on Y's axes into g (the
 * same length); 0 when an axis outside them moved or I + W D is nearly singular */
static int ab_update_factor(vibopt_harmonic *w, double complex *g, double complex *e)
{
    size_t na = vo_hampl_count(w->ampl), ns = w->ans;
    const double complex *r0 = ab_rate(w);
    double complex *P = ab_P(w, na);
    double complex *M = P + na * na;
    for (size_t q = 0; q < na; q++)
        if (ab_index(w, na, q) == ns && w->rate[ab_axis(w, na, q)] != r0[q])
            return 0;
    for (size_t j = 0; j < ns; j++)
        g[j] = w->rate[ab_axis(w, na, w->aS[j])] - r0[w->aS[j]];
    const double *Pp = (const double *)P, *gp = (const double *)g;
    double *Mp = (double *)M;
    for (size_t i = 0; i < ns; i++) {
        for (size_t j = 0; j < ns; j++) {   /* I + W D, by hand on the parts */
            double pr = Pp[2 * (i * ns + j)], pi = Pp[2 * (i * ns + j) + 1];
            Mp[2 * (i * ns + j)] = (i == j) + pr * gp[2 * j] - pi * gp[2 * j + 1];
            Mp[2 * (i * ns + j) + 1] = pr * gp[2 * j + 1] + pi * gp[2 * j];
        }
        e[i] = ab_d(w, na)[w->aS[i]];
    }
    return csolve(M, e, ns, 1, ab_perm(w, na));
}

/* w->X and w->ad at w->rate by the update from the base; 0 when it cannot (see above).
 * The sums by hand on the parts, as the rest of the sweep (no NaN checks). */
static int ampl_update(vibopt_harmonic *w, const vibopt_problem *p)
{
    size_t na = vo_hampl_count(w->ampl), ns = w->ans, n = w->n;
    double complex *e = ab_P(w, na) + 2 * na * na, *g = e + na + na * na - na;
    if (!ab_update_factor(w, g, e))
        return 0;
    for (size_t j = 0; j < ns; j++)
        g[j] *= e[j];   /* D e */
    const double *P = (const double *)ab_P(w, na), *Y = (const double *)ab_Y(w, na),
                 *X0 = (const double *)ab_X(w, na), *d0 = (const double *)ab_d(w, na),
                 *gg = (const double *)g;
    double *ad = (double *)w->ad, *X = (double *)w->X;
    for (size_t i = 0; i < n; i++) {
        double vr = X0[2 * i], vi = X0[2 * i + 1];
        for (size_t j = 0; j < ns; j++) {
            double yr = Y[2 * (j * n + i)], yi = Y[2 * (j * n + i) + 1];
            vr -= yr * gg[2 * j] - yi * gg[2 * j + 1];
            vi -= yr * gg[2 * j + 1] + yi * gg[2 * j];
        }
        X[2 * i] = vr;
        X[2 * i + 1] = vi;
    }
    for (size_t q = 0; q < na; q++) {   /* Y's axes by W, the others from X */
        size_t k = ab_index(w, na, q);
        if (k == ns) {
            axis_dot_parts(w, p, ab_axis(w, na, q), X, ad + 2 * q);
            continue;
        }
        double vr = d0[2 * q], vi = d0[2 * q + 1];
        for (size_t j = 0; j < ns; j++) {
            double pr = P[2 * (k * ns + j)], pi = P[2 * (k * ns + j) + 1];
            vr -= pr * gg[2 * j] - pi * gg[2 * j + 1];
            vi -= pr * gg[2 * j + 1] + pi * gg[2 * j];
        }
        ad[2 * q] = vr;
        ad[2 * q + 1] = vi;
    }
    return 1;
}

/* Amplitude axis q's rate at log amplitude lnA into *rate: the mount's k_t g(f, A)
 * (vo_hampl_rate); on a mount with an attachment (contract 10.6) the series pair's, with the
 * mount's damping i w c_m in series and taken out again (C adds it back), as axis_rate.
 * *ds (may be NULL): d rate / d (k_t g), 1 without an attachment; *share: |k_b* / (k_m* +
 * k_b*)|, the mount's part of the pair's deflection (1 without one); *inv (may be NULL):
 * 1 / (k_m* + k_b*), 0 without one (d log share / d (k_t g) = -Re(inv ...)). */
static void ampl_rate(const vibopt_harmonic *w, const vibopt_problem *p, double f, size_t q,
                      double lnA, double complex *rate, double complex *ds, double *share,
                      double complex *inv)
{
    size_t na = vo_hampl_count(w->ampl), j = ab_axis(w, na, q);
    const vo_mount *mt = &p->mounts[j / 3];
    double re, im;
    vo_hampl_rate(w->ampl, q, lnA, &re, &im);
    if (ds)
        *ds = 1;
    *share = 1;
    if (inv)
        *inv = 0;
    if (!mt->att.present) {
        *rate = re + I * im;
        return;
    }
    double complex iwc = I * (2 * VO_PI * f * mt->c[j % 3]);
    double complex zm = re + I * im + iwc, zb = vo_attach_side_z(mt, (int)(j % 3), f);
    double complex t = zb / (zm + zb);
    *rate = vo_mount_series_rate(zm, zb) - iwc;
    *share = cabs(t);
    if (ds)
        *ds = t * t;
    if (inv)
        *inv = 1 / (zm + zb);
}

/* The fixed point's one solve (solve/harmonic_ampl.h): each amplitude axis' rate
 * k_t g(f, A_q) (ampl_rate: in series with an attachment), the point solved (the update of
 * its base where it can be, else factorised), d[q] = |local deflection| of axis q, the
 * mount's own: with an attachment its share of the pair's (the rubber's amplitude, which
 * its rate was measured at, as its curves take the mount's share in statics). */
static vibopt_status ampl_solve(void *ctx, const double *A, const double *lnA, double *d)
{
    (void)A;   /* the rates interpolate in log amplitude */
    const ampl_ctx *c = ctx;
    vibopt_harmonic *w = c->w;
    size_t na = vo_hampl_count(w->ampl);
    for (size_t q = 0; q < na; q++) {
        if (lnA[q] == w->al[q])   /* the same amplitude at this point: the same rate */
            continue;
        ampl_rate(w, c->p, c->f, q, lnA[q], w->rate + ab_axis(w, na, q), NULL, w->al + na + q,
                  NULL);
        w->al[q] = lnA[q];
    }
    if (!(w->abase && ampl_update(w, c->p))) {
        vibopt_status st = solve_rates(w, c->p, c->s, c->f, c->scale);
        if (st != VIBOPT_OK)
            return st;
        ampl_rebase(w, c->p);
    }
    for (size_t q = 0; q < na; q++)
        d[q] = mag(w->ad[q]) * w->al[na + q];
    return VIBOPT_OK;
}

/* B = Z^-1 B for k columns of n complex (column c at B + 2 n c, as doubles) by the small
 * factors in w->Z: vo_small_solve's row swaps, L and U, by hand, every factor entry applied
 * to all k columns at once (k independent chains) */
static void small_factors_solve(const vibopt_harmonic *w, double *B, size_t k)
{
    size_t n = w->n, s = 2 * n;
    const double *A = (const double *)w->Z, *dinv = (const double *)(w->cwork + n);
    for (size_t r = 0; r < n; r++) {
        size_t pr = (size_t)w->ipiv[r];
        for (size_t c = 0; pr != r && c < k; c++) {
            double *b = B + s * c, tr = b[2 * r], ti = b[2 * r + 1];
            b[2 * r] = b[2 * pr];
            b[2 * r + 1] = b[2 * pr + 1];
            b[2 * pr] = tr;
            b[2 * pr + 1] = ti;
        }
    }
    for (size_t r = 0; r < n; r++) {
        const double *cr = A + 2 * r * n;
        for (size_t i = r + 1; i < n; i++) {
            double lr = cr[2 * i], li = cr[2 * i + 1];
            for (size_t c = 0; c < k; c++) {
                double *b = B + s * c, br = b[2 * r], bi = b[2 * r + 1];
                b[2 * i] -= lr * br - li * bi;
                b[2 * i + 1] -= lr * bi + li * br;
            }
        }
    }
    for (size_t r = n; r-- > 0;) {
        for (size_t j = r + 1; j < n; j++) {
            double ar = A[2 * (j * n + r)], ai = A[2 * (j * n + r) + 1];
            for (size_t c = 0; c < k; c++) {
                double *b = B + s * c, xr = b[2 * j], xi = b[2 * j + 1];
                b[2 * r] -= ar * xr - ai * xi;
                b[2 * r + 1] -= ar * xi + ai * xr;
            }
        }
        double dr = dinv[2 * r], di = dinv[2 * r + 1];
        for (size_t c = 0; c < k; c++) {
            double *b = B + s * c, sr = b[2 * r], si = b[2 * r + 1];
            b[2 * r] = sr * dr - si * di;
            b[2 * r + 1] = sr * di + si * dr;
        }
    }
}

/* Y = Z0^-1 V and W = V^T Y (m x m, at ab_P) for the m axes S by the factors in w->Z (the
 * base's: the last factorisation); 0 when the solve fails */
static int ampl_columns(vibopt_harmonic *w, const vibopt_problem *p, const size_t *S, size_t m)
{
    size_t n = w->n, na = vo_hampl_count(w->ampl);
    double complex *Y = ab_Y(w, na), *P = ab_P(w, na);
    lapack_int ln = (lapack_int)n;
    for (size_t j = 0; j < m; j++) {
        size_t ax = ab_axis(w, na, S[j]);
        const vo_mount *mt = &p->mounts[ax / 3];
        const double *v = w->G + 36 * (ax / 3) + 6 * (ax % 3);
        double complex *y = Y + j * n;
        memset(y, 0, n * sizeof *y);
        for (size_t k = 0; k < 6; k++)
            y[6 * mt->body + k] = v[k];
        for (size_t k = 0; mt->to != VO_GROUND && k < 6; k++)
            y[6 * mt->to + k] += v[18 + k];
    }
    if (n <= SMALL_N)
        small_factors_solve(w, (double *)Y, m);
    else if (m && LAPACKE_zgetrs_work(LAPACK_COL_MAJOR, 'N', ln, (lapack_int)m, w->Z, ln,
                                      w->ipiv, Y, ln) != 0)
        return 0;
    for (size_t i = 0; i < m; i++)
        for (size_t j = 0; j < m; j++)
            axis_dot_parts(w, p, ab_axis(w, na, S[i]), (const double *)(Y + j * n),
                           (double *)(P + i * m + j));
    memcpy(w->aS, S, m * sizeof *S);
    for (size_t q = 0; q < na; q++)
        w->aS[na + q] = m;
    for (size_t j = 0; j < m; j++)
        w->aS[na + S[j]] = j;
    w->ans = m;
    return 1;
}

/* The fixed point's Jacobian at the last solve (solve/harmonic_ampl.h's vo_hampl_jac_fn):
 * Z holds rate_r v_r v_r^T for each amplitude axis r, so dX / drate_r = -Z^-1 v_r d_r and
 * d log|d_q| / d lnA_r = Re(-(v_q^T Z^-1 v_r) d_r s_r / d_q), s_r = drate_r / dlnA_r.
 * At the base Z^-1 v_r = Y_r; after updates Z^-1 V = Y T, T = I - D (I + W D)^-1 W. Axes
 * not among Y's: Y for S from a factorisation at the current rates (the base again). With
 * an attachment d_q is the mount's share of the pair's (ampl_solve), whose log adds
 * -Re(s_q / (k_m* + k_b*)) on the diagonal (s_q the slope of k_t g). */
static void ampl_jac(void *ctx, const size_t *S, size_t m, const double *lnA, double *J)
{
    const ampl_ctx *c = ctx;
    vibopt_harmonic *w = c->w;
    size_t na = vo_hampl_count(w->ampl), ns = w->ans;
    int covered = w->abase;
    for (size_t i = 0; covered && i < m; i++)
        covered = ab_index(w, na, S[i]) < ns;
    double complex *P = ab_P(w, na), *B = P + 2 * na * na + na;
    int moved = 0;
    for (size_t q = 0; covered && q < na; q++)
        moved |= w->rate[ab_axis(w, na, q)] != ab_rate(w)[q];
    if (covered && moved) {   /* V^T Z^-1 V = (I + W D)^-1 W by the last update's factors */
        const double complex *M = P + na * na;
        for (size_t i = 0; i < ns * ns; i++)
            B[i] = P[i];
        csolve_again(M, ab_perm(w, na), B, ns, ns);
    }
    if (!covered) {   /* a factorisation at the current rates, and Y for S */
        if (moved || !w->abase) {
            if (solve_rates(w, c->p, c->s, c->f, c->scale) != VIBOPT_OK) {
                memset(J, 0, m * m * sizeof *J);   /* Newton's step the plain one */
                return;
            }
            ampl_rebase(w, c->p);
        }
        moved = 0;
        if (!ampl_columns(w, c->p, S, m)) {
            w->ans = 0;
            memset(J, 0, m * m * sizeof *J);
            return;
        }
        ns = m;
    }
    const double *Wp = (const double *)(moved ? B : P), *ad = (const double *)w->ad;
    for (size_t jj = 0; jj < m; jj++) {   /* the products by hand on the parts */
        size_t r = S[jj], kr = ab_index(w, na, r);
        double sr, si;
        vo_hampl_slope(w->ampl, r, lnA[r], &sr, &si);
        double complex rr, ds, inv;   /* an attachment's series: the chain rule's d rate /
                                        * d (k g), and d log share / d u = -Re(inv s) */
        double share;
        ampl_rate(w, c->p, c->f, r, lnA[r], &rr, &ds, &share, &inv);
        double own = -creal(inv * (sr + I * si));
        double complex sl = ds * (sr + I * si);
        sr = creal(sl);
        si = cimag(sl);
        double dr = ad[2 * r] * sr - ad[2 * r + 1] * si, di = ad[2 * r] * si + ad[2 * r + 1] * sr;
        for (size_t ii = 0; ii < m; ii++) {
            size_t q = S[ii], kq = ab_index(w, na, q);
            double qr = ad[2 * q], qi = ad[2 * q + 1], a2 = qr * qr + qi * qi;
            double wr = Wp[2 * (kq * ns + kr)], wi = Wp[2 * (kq * ns + kr) + 1];
            double xr = wr * dr - wi * di, xi = wr * di + wi * dr;   /* wq ds */
            J[ii * m + jj] = a2 > 0 ? -(xr * qr + xi * qi) / a2 : 0;
            if (q == r)   /* the mount's share moves with its own rate */
                J[ii * m + jj] += own;
        }
    }
}

/* The fixed point's solves from here as the plain iteration's (solve/harmonic_ampl.h's
 * vo_hampl_reset_fn): no base, so each solve factorises at its own rates. */
static void ampl_reset(void *ctx)
{
    vibopt_harmonic *w = ((const ampl_ctx *)ctx)->w;
    w->abase = 0;
    w->ans = 0;
}

/* The solution of one grid point at f (Hz) into w->X, its rates into w->rate: with
 * amplitude-dependent axes their fixed point (each rate at its own |d|), else one solve. */
static vibopt_status solve_point(vibopt_harmonic *w, const vibopt_problem *p,
                                 const vibopt_system *s, double f, double scale)
{
    point_rates(w, p, f, w->rate);
    if (!w->ampl)
        return solve_rates(w, p, s, f, scale);
    ampl_ctx c = {w, p, s, f, scale};
    w->abase = 0;   /* a new frequency: a new factorisation, every rate set again */
    for (size_t q = 0; q < vo_hampl_count(w->ampl); q++)
        w->al[q] = NAN;
    char msg[VO_ERRMSG_MAX];
    msg[0] = '\0';
    vibopt_status st = vo_hampl_solve_newton(w->ampl, p, w->hname, f, ampl_solve, ampl_jac,
                                             ampl_reset, &c, msg, sizeof msg);
    return st != VIBOPT_OK && msg[0] ? VO_ERR(w, st, "%s", msg) : st;
}

/* |z|^2 of the pair z[0], z[1], as creal(z conj(z)) */
static inline double abs2(const double *z)
{
    return z[0] * z[0] + z[1] * z[1];
}

/* |sum over ground mounts of T f_local| for the solution X (fills per-mount data when
 * r != NULL, at row i). */
static double ground_force(const vibopt_harmonic *w, const vibopt_problem *p, double f,
                           vibopt_harmonic_result *r, size_t i, double applied)
{
    double tot[6] = {0, 0, 0, 0, 0, 0};
    for (size_t m = 0; m < w->nmt; m++) {
        int ground = p->mounts[m].to == VO_GROUND;
        if (!r && !ground)
            continue;
        double d[6], fl[6];
        mount_response(w, p, m, f, d, fl);
        if (ground)
            rotate_add(w->T + 9 * m, fl, tot);
        if (!r)
            continue;
        double *def = r->deflection + (i * w->nmt + m) * 3, *frc = r->force + (i * w->nmt + m) * 3;
        double f0 = abs2(fl), f1 = abs2(fl + 2), f2 = abs2(fl + 4);
        def[0] = sqrt(abs2(d));
        def[1] = sqrt(abs2(d + 2));
        def[2] = sqrt(abs2(d + 4));
        frc[0] = sqrt(f0);
        frc[1] = sqrt(f1);
        frc[2] = sqrt(f2);
        r->transmissibility[i * w->nmt + m] = applied > 0 ? sqrt(f0 + f1 + f2) / applied : NAN;
    }
    return sqrt(abs2(tot) + abs2(tot + 2) + abs2(tot + 4));
}

/* sum over ground mounts and local axes of |transmitted force|^2 for the solution X (the
 * local frame is a rotation of the global one, so the sum is the same in either), raising
 * peak[3 m + a] to each ground mount axis' |force| when peak != NULL. */
static double ground_force_squares(const vibopt_harmonic *w, const vibopt_problem *p, double f,
                                   double *peak)
{
    double sum = 0;
    for (size_t m = 0; m < w->nmt; m++) {
        if (p->mounts[m].to != VO_GROUND)
            continue;
        double d[6], fl[6];
        mount_response(w, p, m, f, d, fl);
        VO_UNROLL_SMALL
        for (size_t a = 0; a < 3; a++) {
            double f2 = abs2(fl + 2 * a);
            sum += f2;
            if (peak)
                peak[3 * m + a] = maxd(peak[3 * m + a], sqrt(f2));
        }
    }
    return sum;
}

#if VO_PAIRS
/* The lanes' rate arrays: w->rate for the first, then the others' */
static void lane_rates(vibopt_harmonic *w, double complex *rate[VO_LMAX])
{
    rate[0] = w->rate;
    for (size_t l = 1; l < VO_LMAX; l++)
        rate[l] = w->rates[l];
}
#endif

/* Points i.. i + L - 1 of grid f (Hz; engine speeds n in rev/s, or NULL) side by side, L 2
 * or 4 (solve/harmonic_lanes_source.c): their solutions in the lanes of w->Xp at the rates
 * of lane_rates, their |applied force| in applied[l]; 0 where they did not go through (w->F0
 * and w->rate are point i's all the same). */
static int solve_group(vibopt_harmonic *w, const vibopt_problem *p, const vo_harmonic *h,
                       const double *f, const double *n, size_t i, size_t L, double *applied)
{
#if VO_PAIRS
    const double *F[VO_LMAX];
    double complex *rate[VO_LMAX];
    lane_rates(w, rate);
    for (size_t l = L; l-- > 0;) {   /* point i's load last: it stays in w->F0 */
        point_load(w, h, f[i + l], n ? n[i + l] : 0, &applied[l]);
        F[l] = l ? memcpy(w->F0s + (l - 1) * w->n, w->F0, w->n * sizeof *w->F0) : w->F0;
        point_rates(w, p, f[i + l], rate[l]);
    }
    int ok;
#if VO_QUAD
    if (L == 4)
        ok = w->n == 6 ? vo_lanes4_solve6(w, p, f + i, F, rate)
                       : vo_lanes4_solven(w, p, f + i, F, rate);
    else
#endif
        ok = w->n == 6 ? vo_lanes2_solve6(w, p, f + i, F, rate)
                       : vo_lanes2_solven(w, p, f + i, F, rate);
    w->counts[L == 4 ? 2 : 1] += ok ? L : 0;
    return ok;
#else
    (void)w, (void)p, (void)h, (void)f, (void)n, (void)i, (void)L, (void)applied;
    return 0;
#endif
}

/* How many points from grid point i of np went side by side (4, 2, or 0 when none), tried
 * four first where the processor takes four, then two. */
static size_t solve_together(vibopt_harmonic *w, const vibopt_problem *p, const vo_harmonic *h,
                             const double *f, const double *n, size_t np, size_t i,
                             double *applied)
{
    if (w->hm || w->ampl)   /* amplitude-dependent rates: every point by its fixed point */
        return 0;
    for (size_t L = w->lanes_max; L >= 2; L /= 2)
        if (i + L <= np && solve_group(w, p, h, f, n, i, L, applied))
            return L;
    return 0;
}

/* The lanes' outputs of the L points from row i (vo_harmonic_run_nat's, after
 * solve_together). */
static void outputs_together(vibopt_harmonic *w, const vibopt_problem *p,
                             vibopt_harmonic_result *r, size_t i, size_t L, const double *applied)
{
#if VO_PAIRS
    double complex *rate[VO_LMAX];
    lane_rates(w, rate);
#if VO_QUAD
    if (L == 4) {
        vo_lanes4_outputs_of(w, p, r->freq_hz + i, rate, r, i, applied);
        return;
    }
#else
    (void)L;
#endif
    vo_lanes2_outputs_of(w, p, r->freq_hz + i, rate, r, i, applied);
#else
    (void)w, (void)p, (void)r, (void)i, (void)L, (void)applied;
#endif
}

/* amp[k] = |X_k| and ph[k] = arg X_k for the n complex X: the phases by vo_phases as
 * the lanes' outputs take them (with pairs), else carg. */
static void amplitudes_phases(const vibopt_harmonic *w, const double complex *X, size_t n,
                              double *amp, double *ph)
{
    for (size_t k = 0; k < n; k++)
        amp[k] = mag(X[k]);
#if VO_PAIRS
    for (size_t k = 0; k < n; k += 4) {   /* 4: a whole number of lanes */
        size_t m = n - k < 4 ? n - k : 4;
        double xr[4], xi[4];
        for (size_t j = 0; j < m; j++) {
            xr[j] = creal(X[k + j]);
            xi[j] = cimag(X[k + j]);
        }
        vo_phases(xi, xr, m, w->lanes, ph + k);
    }
#else
    (void)w;
    for (size_t k = 0; k < n; k++)
        ph[k] = carg(X[k]);
#endif
}

/* Grid point i solved alone into w->X (point_solution's names). */
static vibopt_status point_alone(vibopt_harmonic *w, const vibopt_problem *p,
                                 const vibopt_system *s, const vo_harmonic *h, const double *f,
                                 const double *n, size_t i, double *applied)
{
    w->counts[0]++;
    point_load(w, h, f[i], n ? n[i] : 0, applied);
    return solve_point(w, p, s, f[i], 1.0);
}

/* The lanes of w->Xp into w->X (the first) and w->Xs (the others) */
static void unpack_together(vibopt_harmonic *w, size_t L)
{
#if VO_PAIRS
    double complex *X[VO_LMAX];
    X[0] = w->X;
    for (size_t l = 1; l < VO_LMAX; l++)
        X[l] = w->Xs + (l - 1) * w->n;
#if VO_QUAD
    if (L == 4) {
        vo_lanes4_unpack(w, X);
        return;
    }
#else
    (void)L;
#endif
    vo_lanes2_unpack(w, X);
#else
    (void)w, (void)L;
#endif
}

/* The solution of grid point i (of np; frequencies f in Hz, engine speeds n in rev/s or
 * NULL) into w->X, at its rates in w->rate, with its |applied force|, for a sweep that takes
 * its points one by one: one of a group solved with an earlier point (kept in w->Xs and
 * w->rates), or a group from here where points can go together, else the point alone. Every
 * path gives the same numbers bit for bit. */
static vibopt_status point_solution(vibopt_harmonic *w, const vibopt_problem *p,
                                    const vibopt_system *s, const vo_harmonic *h,
                                    const double *f, const double *n, size_t np, size_t i,
                                    double *applied)
{
    if (i == w->grp_next && i < w->grp_end) {   /* lane l of the group */
        size_t l = i - w->grp_first;
        w->grp_next++;
        point_load(w, h, f[i], n ? n[i] : 0, applied);
        double complex *t = w->rate;   /* the arrays only trade places */
        w->rate = w->rates[l];
        w->rates[l] = t;
        memcpy(w->X, w->Xs + (l - 1) * w->n, w->n * sizeof *w->X);
        return VIBOPT_OK;
    }
    w->grp_end = 0;
    double a[VO_LMAX];
    size_t L = solve_together(w, p, h, f, n, np, i, a);
    if (L) {
        *applied = a[0];
        unpack_together(w, L);
        w->grp_first = i;
        w->grp_next = i + 1;
        w->grp_end = i + L;
        return VIBOPT_OK;
    }
    return point_alone(w, p, s, h, f, n, i, applied);
}

size_t vo_harmonic_lanes_here(void)
{
    return lanes_here();
}

void vo_harmonic_set_ampl_maxit(vibopt_harmonic *w, int maxit)
{
    vo_hampl_set_maxit(w->ampl, maxit);
}

void vo_harmonic_set_ampl_newton(vibopt_harmonic *w, int on)
{
    vo_hampl_set_newton(w->ampl, on);
}

int vo_harmonic_ampl_iterations(const vibopt_harmonic *w)
{
    return vo_hampl_iterations(w->ampl);
}

void vo_harmonic_ampl_totals(const vibopt_harmonic *w, size_t *solves, size_t *points)
{
    vo_hampl_totals(w->ampl, solves, points);
}

void vo_harmonic_set_lanes(vibopt_harmonic *w, size_t lanes)
{
    size_t here = w->n <= SMALL_N ? lanes_here() : 1;
    w->lanes_max = lanes >= 4 ? here : lanes >= 2 && here >= 2 ? 2 : 1;
}

void vo_harmonic_lane_counts(const vibopt_harmonic *w, size_t counts[3])
{
    memcpy(counts, w->counts, sizeof w->counts);
}

/* ---- sweeps ------------------------------------------------------------------------------- */

static void upd(double v, double f, double *best, double *fbest)
{
    if (v > *best) {
        *best = v;
        *fbest = f;
    }
}

static void reset_peaks(vibopt_harmonic_result *r)
{
    for (size_t k = 0; k < r->n; k++)
        r->peaks[k].amplitude = -1;
    for (size_t m = 0; m < r->nmounts; m++) {
        vibopt_harmonic_mount_peak *mp = &r->mounts[m];
        memset(mp, 0, sizeof *mp);
        for (int a = 0; a < 3; a++)
            mp->peak_deflection[a] = mp->peak_force[a] = -1;
        mp->peak_transmissibility = -1;
    }
    r->peak_transmissibility = -1;
    r->frequency_of_peak_transmissibility = NAN;
}

static void collect_peaks(vibopt_harmonic_result *r, size_t i)
{
    double f = r->freq_hz[i];
    size_t n = r->n, nm = r->nmounts;
    for (size_t k = 0; k < n; k++)
        upd(r->amplitude[i * n + k], f, &r->peaks[k].amplitude, &r->peaks[k].frequency_hz);
    for (size_t m = 0; m < nm; m++) {
        vibopt_harmonic_mount_peak *mp = &r->mounts[m];
        for (size_t a = 0; a < 3; a++) {
            upd(r->deflection[(i * nm + m) * 3 + a], f, &mp->peak_deflection[a],
                &mp->frequency_of_peak[a]);
            upd(r->force[(i * nm + m) * 3 + a], f, &mp->peak_force[a], &mp->frequency_of_force[a]);
        }
        upd(r->transmissibility[i * nm + m], f, &mp->peak_transmissibility,
            &mp->frequency_of_transmissibility);
    }
    upd(r->total_transmissibility[i], f, &r->peak_transmissibility,
        &r->frequency_of_peak_transmissibility);
}

static void finish_peaks(vibopt_harmonic_result *r)
{
    for (size_t m = 0; m < r->nmounts; m++)
        if (r->mounts[m].peak_transmissibility < 0) {
            r->mounts[m].peak_transmissibility = NAN;
            r->mounts[m].frequency_of_transmissibility = NAN;
        }
    if (r->peak_transmissibility < 0)
        r->peak_transmissibility = NAN;
}

vibopt_status vibopt_harmonic_run(vibopt_harmonic *w, const vibopt_problem *p,
                                  const vibopt_system *s, size_t idx)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(w, VIBOPT_EARG);
    VO_ARG_MSG(w, p && s, "vibopt_harmonic_run: no problem or system (NULL)");
    return vo_harmonic_run_nat(w, p, s, idx, NULL);
}

/* Grid point i's own_deflection: each amplitude axis' deflection its rate was taken at (the
 * fixed point's last solve), NaN on the other axes */
static void own_deflections(const vibopt_harmonic *w, const vibopt_problem *p,
                            vibopt_harmonic_result *r, size_t i)
{
    if (!r->own_deflection)
        return;
    double *o = r->own_deflection + i * 3 * p->nmounts;
    for (size_t k = 0; k < 3 * p->nmounts; k++)
        o[k] = NAN;
    for (size_t q = 0; q < vo_hampl_count(w->ampl); q++)
        o[vo_hampl_axis(w->ampl, q)] = vo_hampl_response(w->ampl, q);
}

vibopt_status vo_harmonic_run_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                  const vibopt_system *s, size_t idx, const double *nat_hz)
{
    vibopt_status st = prepare(w, p, s, idx, nat_hz);
    if (st != VIBOPT_OK)
        return st;
    const vo_harmonic *h = &p->harmonics[idx];
    vibopt_harmonic_result *r = &w->res[idx];
    r->valid = 0;
    r->npoints = vo_harmonic_grid(h, w->nat, w->n, r->freq_hz, r->speed, &r->nnatural,
                                  r->natural_hz);
    if (w->hm)
        vo_hmodal_expect(w->hm, r->freq_hz, r->npoints);
    r->is_order = h->is_order;
    r->order = h->is_order ? h->order : NAN; /* none: not an order sweep */
    reset_peaks(r);
    size_t n = w->n;
    for (size_t i = 0; i < r->npoints; i++) {
        double f = r->freq_hz[i], applied, a[VO_LMAX];
        size_t L = solve_together(w, p, h, r->freq_hz, r->speed, r->npoints, i, a);
        if (L) {
            outputs_together(w, p, r, i, L, a);
            for (size_t l = 0; l < L; l++)
                collect_peaks(r, i + l);
            i += L - 1;   /* and the loop's: past them all */
            continue;
        }
        st = point_alone(w, p, s, h, r->freq_hz, r->speed, i, &applied);
        if (st != VIBOPT_OK)
            return st;
        own_deflections(w, p, r, i);
        amplitudes_phases(w, w->X, n, r->amplitude + i * n, r->phase + i * n);
        r->applied[i] = applied;
        double g = ground_force(w, p, f, r, i, applied);
        r->total_transmissibility[i] = applied > 0 ? g / applied : NAN;
        collect_peaks(r, i);
    }
    finish_peaks(r);
    if (r->isolation_db)   /* at the rates the sweep ran on (an operating point's tangents) */
        vo_attach_isolation_grid(p, r->freq_hz, r->npoints, r->own_deflection, r->isolation_db);
    r->valid = 1;
    w->errmsg[0] = '\0';
    return VIBOPT_OK;
}

vibopt_status vo_harmonic_peak_transmissibility(vibopt_harmonic *w, const vibopt_problem *p,
                                                const vibopt_system *s, size_t idx,
                                                double *peak, double *freq_hz)
{
    return vo_harmonic_peak_transmissibility_nat(w, p, s, idx, NULL, peak, freq_hz);
}

vibopt_status vo_harmonic_peak_transmissibility_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                                    const vibopt_system *s, size_t idx,
                                                    const double *nat_hz, double *peak,
                                                    double *freq_hz)
{
    vibopt_status st = prepare(w, p, s, idx, nat_hz);
    if (st != VIBOPT_OK)
        return st;
    const vo_harmonic *h = &p->harmonics[idx];
    size_t nnat = 0, np = vo_harmonic_grid(h, w->nat, w->n, w->grid, w->gridn, &nnat, NULL);
    if (w->hm)
        vo_hmodal_expect(w->hm, w->grid, np);
    double best = -1, fbest = NAN;
    for (size_t i = 0; i < np; i++) {
        double f = w->grid[i], applied, scale, torque;
        vo_harmonic_excitation(h, f, w->gridn[i], &scale, &torque, &applied);
        if (!(applied > 0))
            continue;   /* no transmissibility here */
        st = point_solution(w, p, s, h, w->grid, w->gridn, np, i, &applied);
        if (st != VIBOPT_OK)
            return st;
        upd(ground_force(w, p, f, NULL, 0, applied) / applied, f, &best, &fbest);
    }
    if (best < 0)
        return VO_ERR(w, VIBOPT_EINPUT, "harmonic %s: no applied force", h->name);
    *peak = best;
    if (freq_hz)
        *freq_hz = fbest;
    return VIBOPT_OK;
}

vibopt_status vo_harmonic_ground_forces_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                            const vibopt_system *s, size_t idx,
                                            const double *nat_hz, double *rms, double *peak)
{
    vibopt_status st = prepare(w, p, s, idx, nat_hz);
    if (st != VIBOPT_OK)
        return st;
    const vo_harmonic *h = &p->harmonics[idx];
    size_t nnat = 0, np = vo_harmonic_grid(h, w->nat, w->n, w->grid, w->gridn, &nnat, NULL);
    if (w->hm)
        vo_hmodal_expect(w->hm, w->grid, np);
    double sum = 0;
    if (peak)
        memset(peak, 0, 3 * w->nmt * sizeof *peak);
    for (size_t i = 0; i < np; i++) {
        double f = w->grid[i], applied;
        st = point_solution(w, p, s, h, w->grid, w->gridn, np, i, &applied);
        if (st != VIBOPT_OK)
            return st;
        sum += ground_force_squares(w, p, f, peak);
    }
    if (rms)
        *rms = np ? sqrt(sum / (double)np) : 0;
    return VIBOPT_OK;
}

vibopt_status vo_harmonic_both_nat(vibopt_harmonic *w, const vibopt_problem *p,
                                   const vibopt_system *s, size_t idx, const double *nat_hz,
                                   double *tr_peak, double *tr_hz, double *rms, double *peak)
{
    vibopt_status st = prepare(w, p, s, idx, nat_hz);
    if (st != VIBOPT_OK)
        return st;
    const vo_harmonic *h = &p->harmonics[idx];
    size_t nnat = 0, np = vo_harmonic_grid(h, w->nat, w->n, w->grid, w->gridn, &nnat, NULL);
    if (w->hm)
        vo_hmodal_expect(w->hm, w->grid, np);
    double best = -1, fbest = NAN, sum = 0;
    memset(peak, 0, 3 * w->nmt * sizeof *peak);
    for (size_t i = 0; i < np; i++) {
        double f = w->grid[i], applied;
        st = point_solution(w, p, s, h, w->grid, w->gridn, np, i, &applied);
        if (st != VIBOPT_OK)
            return st;
        if (applied > 0)
            upd(ground_force(w, p, f, NULL, 0, applied) / applied, f, &best, &fbest);
        sum += ground_force_squares(w, p, f, peak);
    }
    *tr_peak = best;
    *tr_hz = fbest;
    *rms = np ? sqrt(sum / (double)np) : 0;
    return VIBOPT_OK;
}
