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
    }
    if (!s->M || !s->K || !s->C || !s->Kh || !s->maps || !s->maps->G || !s->maps->T) {
        vibopt_system_free(s);
        return NULL;
    }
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
        free(s->maps);
    }
    free(s);
}

/* E = [I3, R(r)] with R(r) = -[r]x, so that E q = x + alpha x r. Row-major 3x6. */
static void point_map(const double r[3], double E[18])
{
    memset(E, 0, 18 * sizeof(double));
    E[0] = E[7] = E[14] = 1.0;
    E[3] = 0;      E[4] = r[2];  E[5] = -r[1];
    E[9] = -r[2];  E[10] = 0;    E[11] = r[0];
    E[15] = r[1];  E[16] = -r[0]; E[17] = 0;
}

void vo_mount_map(const vibopt_problem *p, const vo_mount *m, double Gb[18], double Gt[18],
                  double T[9])
{
    double Tl[9], E[18], r[3];
    vo_rotation(m->orient, Tl);
    if (T)
        memcpy(T, Tl, sizeof Tl);
    const vo_body *b = &p->bodies[m->body];
    for (int i = 0; i < 3; i++)
        r[i] = m->pos[i] - b->cog[i];
    point_map(r, E);
    /* G = T^T E */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++)
            Gb[i * 6 + j] = Tl[0 * 3 + i] * E[0 * 6 + j] + Tl[1 * 3 + i] * E[1 * 6 + j] +
                            Tl[2 * 3 + i] * E[2 * 6 + j];
    if (m->to == VO_GROUND) {
        memset(Gt, 0, 18 * sizeof(double));
        return;
    }
    const vo_body *c = &p->bodies[m->to];
    for (int i = 0; i < 3; i++)
        r[i] = m->pos[i] - c->cog[i];
    point_map(r, E);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++)
            Gt[i * 6 + j] = -(Tl[0 * 3 + i] * E[0 * 6 + j] + Tl[1 * 3 + i] * E[1 * 6 + j] +
                              Tl[2 * 3 + i] * E[2 * 6 + j]);
}

static void local_from_map(const vo_mount *m, const double *Gb, const double *Gt,
                           const double *q, double out[3])
{
    const double *qb = q + 6 * m->body;
    for (int i = 0; i < 3; i++) {
        double s = 0;
        for (int j = 0; j < 6; j++)
            s += Gb[i * 6 + j] * qb[j];
        if (m->to != VO_GROUND) {
            const double *qt = q + 6 * m->to;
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

/* Add one mount's local diagonal property (stiffness or damping) to A. */
/* A diagonal block G^T diag(k) G is symmetric: one triangle computed, the other copied. */
static void add_diag_block(double *A, size_t n, size_t b, const double G[18], const double k[3],
                           double scale)
{
    double kg[18];
    for (int a = 0; a < 6; a++) {
        kg[a] = scale * k[0] * G[a];
        kg[6 + a] = scale * k[1] * G[6 + a];
        kg[12 + a] = scale * k[2] * G[12 + a];
    }
    double *D = A + 6 * b * n + 6 * b;
    for (size_t c = 0; c < 6; c++)
        for (size_t a = c; a < 6; a++) {
            double v = kg[a] * G[c] + kg[6 + a] * G[6 + c] + kg[12 + a] * G[12 + c];
            D[c * n + a] += v;
            if (a != c)
                D[a * n + c] += v;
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

/* Rounding in the block products can differ in the last bit between (i, j) and (j, i);
 * the eigen-solvers and the tests expect exact symmetry. */
static void symmetrize(double *A, size_t n)
{
    for (size_t j = 0; j < n; j++)
        for (size_t i = j + 1; i < n; i++) {
            double v = 0.5 * (A[j * n + i] + A[i * n + j]);
            A[j * n + i] = A[i * n + j] = v;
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

vibopt_status vibopt_system_run(vibopt_system *s, const vibopt_problem *p)
{
    size_t n = s->n;
    if (n != 6 * p->nbodies)
        return VIBOPT_EARG;
    assemble_mass(s, p);
    memset(s->K, 0, n * n * sizeof(double));
    memset(s->C, 0, n * n * sizeof(double));
    memset(s->Kh, 0, n * n * sizeof(double));
    if (!s->maps || s->maps->nmounts != p->nmounts)
        return VIBOPT_EARG;
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double *Gb = s->maps->G + 36 * i, *Gt = Gb + 18;
        vo_mount_map(p, m, Gb, Gt, s->maps->T + 9 * i);
        add_mount(s->K, n, m, Gb, Gt, m->k, 1.0);
        if (m->c[0] != 0 || m->c[1] != 0 || m->c[2] != 0)
            add_mount(s->C, n, m, Gb, Gt, m->c, 1.0);
        if (m->eta != 0)
            add_mount(s->Kh, n, m, Gb, Gt, m->k, m->eta);
    }
    symmetrize(s->K, n);
    symmetrize(s->C, n);
    symmetrize(s->Kh, n);
    return VIBOPT_OK;
}

/* R(r) = -[r]x of README 'What the results mean' (centre of stiffness), row-major. */
static void rmat(const double r[3], double R[9])
{
    R[0] = 0;     R[1] = r[2];  R[2] = -r[1];
    R[3] = -r[2]; R[4] = 0;     R[5] = r[0];
    R[6] = r[1];  R[7] = -r[0]; R[8] = 0;
}

static void global_k(const vo_mount *m, const double T[9], double Kp[9])
{
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            Kp[a * 3 + b] = T[a * 3 + 0] * m->k[0] * T[b * 3 + 0] +
                            T[a * 3 + 1] * m->k[1] * T[b * 3 + 1] +
                            T[a * 3 + 2] * m->k[2] * T[b * 3 + 2];
}

void vo_mount_global_k(const vo_mount *m, double Kp[9])
{
    double T[9];
    vo_rotation(m->orient, T);
    global_k(m, T, Kp);
}

/* sum_p K_p R(p - c) = A - Ktt R(c) is linear in c: the 9 equations vec(Ktt R(c)) = vec(A)
 * (R is linear in its argument; README 'How vibopt computes'). Column j of D is
 * vec(Ktt R(e_j)). */
void vo_cos_system_maps(const vibopt_problem *p, const vibopt_system *s, size_t body,
                        double D[27], double rhs[9])
{
    double Ktt[9] = {0};
    int cached = s && s->maps && s->maps->nmounts == p->nmounts;
    memset(rhs, 0, 9 * sizeof(double));
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        if (m->body != body && m->to != body)
            continue;
        double Kp[9], R[9];
        if (cached)
            global_k(m, s->maps->T + 9 * i, Kp);
        else
            vo_mount_global_k(m, Kp);
        rmat(m->pos, R);
        for (int a = 0; a < 9; a++)
            Ktt[a] += Kp[a];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                rhs[a * 3 + b] += Kp[a * 3] * R[b] + Kp[a * 3 + 1] * R[3 + b] +
                                  Kp[a * 3 + 2] * R[6 + b];
    }
    for (int j = 0; j < 3; j++) {
        double e[3] = {0, 0, 0}, R[9];
        e[j] = 1;
        rmat(e, R);
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                D[(a * 3 + b) * 3 + j] = Ktt[a * 3] * R[b] + Ktt[a * 3 + 1] * R[3 + b] +
                                         Ktt[a * 3 + 2] * R[6 + b];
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
