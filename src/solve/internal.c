/* solve/internal.c: mount internal forces and tangent stiffness for a deflected state. */
#include <string.h>
#include "solve/assemble_impl.h"
#include "solve/internal.h"

/* Kt += G1^T diag(k) G2 into block (bi, bj) of the column-major n x n matrix */
static void add_tangent(double *Kt, size_t n, size_t bi, size_t bj, const double G1[18],
                        const double G2[18], const double k[3])
{
    for (int a = 0; a < 6; a++)
        for (int c = 0; c < 6; c++)
            Kt[(6 * bj + (size_t)c) * n + 6 * bi + (size_t)a] +=
                k[0] * G1[a] * G2[c] + k[1] * G1[6 + a] * G2[6 + c] +
                k[2] * G1[12 + a] * G2[12 + c];
}

static void local_deflection(const vo_mount *m, const double Gb[18], const double Gt[18],
                             const double *q, double dl[3])
{
    const double *qb = q + 6 * m->body;
    for (int i = 0; i < 3; i++) {
        double s = 0;
        for (int j = 0; j < 6; j++)
            s += Gb[i * 6 + j] * qb[j];
        if (m->to != VO_GROUND)
            for (int j = 0; j < 6; j++)
                s += Gt[i * 6 + j] * q[6 * m->to + (size_t)j];
        dl[i] = s;
    }
}

static void add_force(double *fint, size_t b, const double G[18], const double fl[3])
{
    for (int j = 0; j < 6; j++)
        fint[6 * b + (size_t)j] += G[j] * fl[0] + G[6 + j] * fl[1] + G[12 + j] * fl[2];
}

static void add_pair(double *Kt, size_t n, const vo_mount *m, const double Gb[18],
                     const double Gt[18], const double k[3])
{
    add_tangent(Kt, n, m->body, m->body, Gb, Gb, k);
    if (m->to != VO_GROUND) {
        add_tangent(Kt, n, m->body, m->to, Gb, Gt, k);
        add_tangent(Kt, n, m->to, m->body, Gt, Gb, k);
        add_tangent(Kt, n, m->to, m->to, Gt, Gt, k);
    }
}

static void add_rotational(double *fint, double *Kt, size_t n, const vo_mount *m,
                           const double T[9], const double *q)
{
    double Hb[18], Ht[18], th[3], ml[3];
    vo_mount_rot_map(m, T, Hb, Ht);
    local_deflection(m, Hb, Ht, q, th);
    for (int a = 0; a < 3; a++)
        ml[a] = m->kr[a] * th[a];
    add_force(fint, m->body, Hb, ml);
    if (m->to != VO_GROUND)
        add_force(fint, m->to, Ht, ml);
    if (Kt)
        add_pair(Kt, n, m, Hb, Ht, m->kr);
}

void vo_internal_force(const vibopt_problem *p, const double *q, double *fint, double *Kt,
                       double *d, double *kt)
{
    size_t n = 6 * p->nbodies;
    memset(fint, 0, n * sizeof(double));
    if (Kt)
        memset(Kt, 0, n * n * sizeof(double));
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        double Gb[18], Gt[18], dl[3], fl[3], tl[3], T[9];
        vo_mount_map(p, m, Gb, Gt, T);
        local_deflection(m, Gb, Gt, q, dl);
        for (int a = 0; a < 3; a++)
            fl[a] = vo_attach_force(m, a, dl[a], &tl[a], NULL);   /* the series pair */
        add_force(fint, m->body, Gb, fl);
        if (m->to != VO_GROUND)
            add_force(fint, m->to, Gt, fl);
        if (d) {
            memcpy(d + 3 * i, dl, sizeof dl);
            if (kt)
                memcpy(kt + 3 * i, tl, sizeof tl);
        }
        if (Kt)
            add_pair(Kt, n, m, Gb, Gt, tl);
        if (m->rotational) /* contract 10.4: linear torsional springs kr */
            add_rotational(fint, Kt, n, m, T, q);
    }
    if (Kt) /* rounding of the block products may differ between (i, j) and (j, i) */
        for (size_t j = 0; j < n; j++)
            for (size_t r = j + 1; r < n; r++)
                Kt[j * n + r] = Kt[r * n + j] = 0.5 * (Kt[j * n + r] + Kt[r * n + j]);
}
