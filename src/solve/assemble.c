/* solve/assemble.c: M, K, C and Kh of rigid bodies on zero-length mounts (handbook section 8.2). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <lapacke.h>
#include "vibopt/assemble.h"
#include "core/blas.h"
#include "solve/assemble_impl.h"

vibopt_system *vibopt_system_create(const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(p, NULL);
    if (!p->nbodies)
        return NULL;  /* an empty problem (never loaded): no system */
    vo_blas_single_thread(); /* every analysis and objective starts with a system */
    vibopt_system *s = calloc(1, sizeof *s);
    if (!s)
        return NULL;
    s->n = 6 * p->nbodies;
    size_t nn = s->n ? s->n * s->n : 1;
    s->M = calloc(nn, sizeof(double));
    s->K = calloc(nn, sizeof(double));
    s->C = calloc(nn, sizeof(double));
    s->Kh = calloc(nn, sizeof(double));
    s->maps = calloc(1, sizeof *s->maps);
    size_t nm = p->nmounts ? p->nmounts : 1;
    if (s->maps) {
        s->maps->nmounts = p->nmounts;
        s->maps->G = malloc(36 * nm * sizeof(double));
        s->maps->T = malloc(9 * nm * sizeof(double));
        s->maps->orient = malloc(3 * nm * sizeof(double));
    }
    if (!s->M || !s->K || !s->C || !s->Kh || !s->maps || !s->maps->G || !s->maps->T ||
        !s->maps->orient) {
        vibopt_system_free(s);
        return NULL;
    }
    for (size_t i = 0; i < 3 * nm; i++)
        s->maps->orient[i] = NAN; /* no rotation computed yet */
    s->maps->damping = 1;         /* C and Kh: zero, as calloc left them */
    return s;
}

void vibopt_system_free(vibopt_system *s)
{
    if (!s)
        return;
    free(s->M);
    free(s->K);
    free(s->C);
    free(s->Kh);
    if (s->maps) {
        free(s->maps->G);
        free(s->maps->T);
        free(s->maps->orient);
        free(s->maps);
    }
    free(s);
}

/* G = sign T^T E with E = [I3, R(r)], R(r) = -[r]x (so that E q = x + alpha x r): row i of
 * G is column i of T, then t x r in the rotation columns. T row-major, G row-major 3x6.
 * The products with E's zeros are left out: only zero terms go, so G is the full
 * product's to the bit (but for the sign of an exact zero). */
static void point_map(const double T[9], const double r[3], double sign, double G[18])
{
    for (int i = 0; i < 3; i++) {
        double t0 = T[0 * 3 + i], t1 = T[1 * 3 + i], t2 = T[2 * 3 + i];
        double *g = G + 6 * i;
        g[0] = sign * t0;
        g[1] = sign * t1;
        g[2] = sign * t2;
        g[3] = sign * (t1 * -r[2] + t2 * r[1]);
        g[4] = sign * (t0 * r[2] + t2 * -r[0]);
        g[5] = sign * (t0 * -r[1] + t1 * r[0]);
    }
}

static void local_from_map(const vo_mount *m, const double *Gb, const double *Gt,
                           const double *q, double out[3]);

void vo_mount_rot_map(const vo_mount *m, const double T[9], double Hb[18], double Ht[18])
{
    memset(Hb, 0, 18 * sizeof(double));
    memset(Ht, 0, 18 * sizeof(double));
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            Hb[6 * i + 3 + j] = T[3 * j + i];
            if (m->to != VO_GROUND)
                Ht[6 * i + 3 + j] = -T[3 * j + i];
        }
}

void vo_mount_rot_local(const vibopt_problem *p, const vo_mount *m, const double *q,
                        double out[3])
{
    double T[9], Hb[18], Ht[18];
    (void)p;
    vo_rotation(m->orient, T);
    vo_mount_rot_map(m, T, Hb, Ht);
    local_from_map(m, Hb, Ht, q, out);
}

/* vo_mount_map with m's rotation T (row-major) already at hand. */
static void mount_map_t(const vibopt_problem *p, const vo_mount *m, const double T[9],
                        double Gb[18], double Gt[18])
{
    const double *cb = p->bodies[m->body].cog;
    double r[3] = {m->pos[0] - cb[0], m->pos[1] - cb[1], m->pos[2] - cb[2]};
    point_map(T, r, 1.0, Gb);
    if (m->to == VO_GROUND) {
        memset(Gt, 0, 18 * sizeof(double));
        return;
    }
    const double *ct = p->bodies[m->to].cog;
    double rt[3] = {m->pos[0] - ct[0], m->pos[1] - ct[1], m->pos[2] - ct[2]};
    point_map(T, rt, -1.0, Gt);
}

void vo_mount_map(const vibopt_problem *p, const vo_mount *m, double Gb[18], double Gt[18],
                  double T[9])
{
    double Tl[9];
    vo_rotation(m->orient, Tl);
    if (T)
        memcpy(T, Tl, sizeof Tl);
    mount_map_t(p, m, Tl, Gb, Gt);
}

static void local_from_map(const vo_mount *m, const double *Gb, const double *Gt,
                           const double *q, double out[3])
{
    const double *qb = q + 6 * m->body, *qt = m->to != VO_GROUND ? q + 6 * m->to : NULL;
#pragma GCC unroll 3
    for (int i = 0; i < 3; i++) {
        double s = 0;
#pragma GCC unroll 6
        for (int j = 0; j < 6; j++)
            s += Gb[i * 6 + j] * qb[j];
        if (qt) {
#pragma GCC unroll 6
            for (int j = 0; j < 6; j++)
                s += Gt[i * 6 + j] * qt[j];
        }
        out[i] = s;
    }
}

void vo_mount_local(const vibopt_problem *p, const vo_mount *m, const double *q, double out[3])
{
    double Gb[18], Gt[18];
    vo_mount_map(p, m, Gb, Gt, NULL);
    local_from_map(m, Gb, Gt, q, out);
}

void vo_system_mount_local(const vibopt_system *s, const vibopt_problem *p, size_t i,
                           const double *q, double out[3])
{
    if (s->maps && s->maps->nmounts == p->nmounts) {
        const double *G = s->maps->G + 36 * i;
        local_from_map(&p->mounts[i], G, G + 18, q, out);
    } else {
        vo_mount_local(p, &p->mounts[i], q, out);
    }
}

void vo_point_load(const vibopt_problem *p, size_t b, const double P[3], const double f[3],
                   const double mo[3], double *F)
{
    const double *g = p->bodies[b].cog;
    double r[3] = {P[0] - g[0], P[1] - g[1], P[2] - g[2]};
    double *Fb = F + 6 * b;
    for (int i = 0; i < 3; i++)
        Fb[i] += f[i];
    Fb[3] += r[1] * f[2] - r[2] * f[1] + mo[0];
    Fb[4] += r[2] * f[0] - r[0] * f[2] + mo[1];
    Fb[5] += r[0] * f[1] - r[1] * f[0] + mo[2];
}

/* A += s * G1^T diag(k) G2 into the (row block i, column block j) of the n x n matrix. */
static void add_block(double *A, size_t n, size_t bi, size_t bj, const double G1[18],
                      const double G2[18], const double k[3], double scale)
{
    double kg[18]; /* s diag(k) G1, row-major 3x6 */
    for (int a = 0; a < 6; a++) {
        kg[a] = scale * k[0] * G1[a];
        kg[6 + a] = scale * k[1] * G1[6 + a];
        kg[12 + a] = scale * k[2] * G1[12 + a];
    }
    for (int c = 0; c < 6; c++) {
        /* column-major: element (row, col) at col * n + row */
        double *col = A + (6 * bj + (size_t)c) * n + 6 * bi;
        for (int a = 0; a < 6; a++)
            col[a] += kg[a] * G2[c] + kg[6 + a] * G2[6 + c] + kg[12 + a] * G2[12 + c];
    }
}

/* Add one mount's local diagonal property (stiffness or damping) to A: the diagonal block
 * G^T diag(k) G, symmetric, into its lower triangle only (symmetrize copies it up). */
static void add_diag_block(double *restrict A, size_t n, size_t b, const double G[18],
                           const double k[3], double scale)
{
    double kg[18];
    double k0 = scale * k[0], k1 = scale * k[1], k2 = scale * k[2];
    for (int a = 0; a < 6; a++) {
        kg[a] = k0 * G[a];
        kg[6 + a] = k1 * G[6 + a];
        kg[12 + a] = k2 * G[12 + a];
    }
    double *D = A + 6 * b * n + 6 * b;
    /* unrolled whole, the compiler pairs the column's entries in vector registers */
#pragma GCC unroll 6
    for (size_t c = 0; c < 6; c++) {
        double g0 = G[c], g1 = G[6 + c], g2 = G[12 + c];
        double *col = D + c * n;
#pragma GCC unroll 6
        for (size_t a = c; a < 6; a++)
            col[a] += kg[a] * g0 + kg[6 + a] * g1 + kg[12 + a] * g2;
    }
}

static void add_mount(double *A, size_t n, const vo_mount *m, const double Gb[18],
                      const double Gt[18], const double k[3], double scale)
{
    add_diag_block(A, n, m->body, Gb, k, scale);
    if (m->to == VO_GROUND)
        return;
    add_block(A, n, m->body, m->to, Gb, Gt, k, scale);
    add_block(A, n, m->to, m->body, Gt, Gb, k, scale);
    add_diag_block(A, n, m->to, Gt, k, scale);
}

/* The upper triangle from the lower: copied in the diagonal blocks (add_diag_block fills
 * only their lower triangle), averaged elsewhere, where rounding in the block products can
 * differ in the last bit between (i, j) and (j, i); the eigen-solvers and the tests expect
 * exact symmetry. */
static void symmetrize(double *A, size_t n)
{
    for (size_t j = 0; j < n; j++) {
        size_t bend = j - j % 6 + 6; /* end of j's diagonal block */
        for (size_t i = j + 1; i < bend; i++)
            A[i * n + j] = A[j * n + i];
        for (size_t i = bend; i < n; i++) {
            double v = 0.5 * (A[j * n + i] + A[i * n + j]);
            A[j * n + i] = A[i * n + j] = v;
        }
    }
}

static void assemble_mass(vibopt_system *s, const vibopt_problem *p)
{
    size_t n = s->n;
    memset(s->M, 0, n * n * sizeof(double));
    for (size_t b = 0; b < p->nbodies; b++) {
        size_t o = 6 * b;
        for (size_t i = 0; i < 3; i++) {
            s->M[(o + i) * n + o + i] = p->bodies[b].mass;
            for (size_t j = 0; j < 3; j++)
                s->M[(o + 3 + j) * n + o + 3 + i] = p->bodies[b].J[i * 3 + j];
        }
    }
}

/* Contract 10.4: Kr = E_r^T T diag(kr) T^T E_r on the rotation difference of the two ends,
 * and the damping cr likewise; no loss factor, no dynamic form (frequency-independent). */
static void add_rotational(vibopt_system *s, const vo_mount *m, const double T[9], int damping)
{
    double Hb[18], Ht[18];
    vo_mount_rot_map(m, T, Hb, Ht);
    add_mount(s->K, s->n, m, Hb, Ht, m->kr, 1.0);
    if (damping)
        add_mount(s->C, s->n, m, Hb, Ht, m->cr, 1.0);
}

/* M, K and the maps of p's design; C and Kh too when damping, else both NaN (read by
 * mistake they show in every result instead of passing for a design's damping). */
static vibopt_status system_run(vibopt_system *s, const vibopt_problem *p, int damping)
{
    size_t n = s->n, nn = n * n;
    if (n != 6 * p->nbodies || !s->maps || s->maps->nmounts != p->nmounts)
        return VIBOPT_EARG;
    assemble_mass(s, p);
    memset(s->K, 0, nn * sizeof(double));
    if (damping) {
        memset(s->C, 0, nn * sizeof(double));
        memset(s->Kh, 0, nn * sizeof(double));
    } else if (s->maps->damping) { /* once: they stay NaN until a full run */
        for (size_t i = 0; i < nn; i++)
            s->C[i] = s->Kh[i] = NAN;
    }
    s->maps->damping = damping;
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double *Gb = s->maps->G + 36 * i, *Gt = Gb + 18, *T = s->maps->T + 9 * i;
        double *key = s->maps->orient + 3 * i;
        if (memcmp(key, m->orient, sizeof m->orient) != 0) { /* a design moves it */
            vo_rotation(m->orient, T);
            memcpy(key, m->orient, sizeof m->orient);
        }
        mount_map_t(p, m, T, Gb, Gt);
        double ke[3];   /* with an attachment, the series pair's rates (contract 10.6) */
        add_mount(s->K, n, m, Gb, Gt, vo_attach_static_rates(m, ke), 1.0);
        if (damping && (m->c[0] != 0 || m->c[1] != 0 || m->c[2] != 0))
            add_mount(s->C, n, m, Gb, Gt, m->c, 1.0);
        if (damping && m->eta != 0)
            add_mount(s->Kh, n, m, Gb, Gt, m->k, m->eta);
        if (m->rotational)
            add_rotational(s, m, T, damping);
    }
    symmetrize(s->K, n);
    if (damping) {
        symmetrize(s->C, n);
        symmetrize(s->Kh, n);
    }
    return VIBOPT_OK;
}

/* st, or VIBOPT_ENUMERIC when an assembled matrix holds a non-finite entry: every solver
 * hands them to LAPACK, where a NaN or an infinity is an argument error (vibopt(5),
 * "Plausibility limits": within the load-time limits the sums cannot overflow). */
static vibopt_status finite_system(const vibopt_system *s, vibopt_status st, int damping)
{
    size_t nn = s->n * s->n;
    int ok = vo_all_finite(s->M, nn) && vo_all_finite(s->K, nn) &&
             (!damping || (vo_all_finite(s->C, nn) && vo_all_finite(s->Kh, nn)));
    return st == VIBOPT_OK && !ok ? VIBOPT_ENUMERIC : st;
}

vibopt_status vibopt_system_run(vibopt_system *s, const vibopt_problem *p)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(s && p && s->n == 6 * p->nbodies, VIBOPT_EARG);
    return finite_system(s, system_run(s, p, 1), 1);
}

vibopt_status vo_system_run_stiffness(vibopt_system *s, const vibopt_problem *p)
{
    return finite_system(s, system_run(s, p, 0), 0);
}

static void global_k(const vo_mount *m, const double T[9], double Kp[9])
{
    double ke[3];   /* with an attachment, the series pair's rates (contract 10.6) */
    const double *k = vo_attach_static_rates(m, ke);
    double tk[9], k0 = k[0], k1 = k[1], k2 = k[2]; /* T diag(k), row-major */
    for (int a = 0; a < 3; a++) {
        tk[a * 3 + 0] = T[a * 3 + 0] * k0;
        tk[a * 3 + 1] = T[a * 3 + 1] * k1;
        tk[a * 3 + 2] = T[a * 3 + 2] * k2;
    }
#pragma GCC unroll 3
    for (int a = 0; a < 3; a++)
#pragma GCC unroll 3
        for (int b = 0; b < 3; b++)
            Kp[a * 3 + b] = tk[a * 3 + 0] * T[b * 3 + 0] + tk[a * 3 + 1] * T[b * 3 + 1] +
                            tk[a * 3 + 2] * T[b * 3 + 2];
}

void vo_mount_global_k(const vo_mount *m, double Kp[9])
{
    double T[9];
    vo_rotation(m->orient, T);
    global_k(m, T, Kp);
}

/* sum_p K_p R(p - c) = A - Ktt R(c) is linear in c: the 9 equations vec(Ktt R(c)) = vec(A)
 * (R is linear in its argument; README 'How vibopt computes'). Column j of D is
 * vec(Ktt R(e_j)). R's zeros (its diagonal; all but two entries of R(e_j)) are left out of
 * the products: only zero terms go, so the sums are the full products' to the bit (but for
 * the sign of an exact zero). */
void vo_cos_system_maps(const vibopt_problem *p, const vibopt_system *s, size_t body,
                        double D[27], double rhs[9])
{
    double K[9] = {0}; /* Ktt, row-major */
    int cached = s && s->maps && s->maps->nmounts == p->nmounts;
    memset(rhs, 0, 9 * sizeof(double));
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        if (m->body != body && m->to != body)
            continue;
        double Kp[9];
        const double *r = m->pos;
        if (cached)
            global_k(m, s->maps->T + 9 * i, Kp);
        else
            vo_mount_global_k(m, Kp);
#pragma GCC unroll 9
        for (int a = 0; a < 9; a++)
            K[a] += Kp[a];
#pragma GCC unroll 3
        for (int a = 0; a < 3; a++) { /* rhs += Kp R(r), R(r) = -[r]x (README 'What the
                                        * results mean', centre of stiffness) */
            const double *k = Kp + 3 * a;
            rhs[a * 3 + 0] += k[1] * -r[2] + k[2] * r[1];
            rhs[a * 3 + 1] += k[0] * r[2] + k[2] * -r[0];
            rhs[a * 3 + 2] += k[0] * -r[1] + k[1] * r[0];
        }
    }
    for (int a = 0; a < 3; a++) {
        const double *k = K + 3 * a;
        double *d = D + 9 * a; /* rows (a, b), b = 0..2, of three columns j */
        d[0 * 3 + 0] = 0;     d[0 * 3 + 1] = k[2];  d[0 * 3 + 2] = -k[1];
        d[1 * 3 + 0] = -k[2]; d[1 * 3 + 1] = 0;     d[1 * 3 + 2] = k[0];
        d[2 * 3 + 0] = k[1];  d[2 * 3 + 1] = -k[0]; d[2 * 3 + 2] = 0;
    }
}

void vo_cos_system(const vibopt_problem *p, size_t body, double D[27], double rhs[9])
{
    vo_cos_system_maps(p, NULL, body, D, rhs);
}

/* Solved in the least-squares sense with an SVD (dgelsd), robust to a poorly conditioned
 * stiffness; the optimiser's allocation-free variant uses the normal equations. */
vibopt_status vibopt_center_of_stiffness(const vibopt_problem *p, size_t body, double c[3])
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    VO_ARG(p && c && body < p->nbodies, VIBOPT_EARG);
    double D[27], rhs[9], sv[3];
    vo_cos_system(p, body, D, rhs);
    lapack_int rank;
    lapack_int info = LAPACKE_dgelsd(LAPACK_ROW_MAJOR, 9, 3, 1, D, 3, rhs, 1, sv, 1e-12, &rank);
    if (info != 0 || rank < 3)
        return VIBOPT_ESINGULAR;
    for (int j = 0; j < 3; j++)
        c[j] = rhs[j];
    return VIBOPT_OK;
}
