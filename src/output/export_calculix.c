/* output/export_calculix.c: model.inp, the CalculiX/Abaqus deck of the mount model (contract
 * 12.4), SI units. CalculiX (2.20) has no rotary inertia on a node, so each body is a
 * *RIGID BODY whose REF NODE is the COG (translations) and whose ROT NODE carries the
 * rotations as its translations, holding half the mass at the COG and six point masses of
 * m/12 at +-d_k along the principal axes q_k of S = tr(J)/2 I - J, d_k = sqrt(6 s_k / m):
 * together exactly the mass m and the inertia tensor J about the COG. Each mount is two
 * coincident nodes (one on its body, one on the body to: or fixed), SPRING2 elements per axis
 * in an *ORIENTATION of the mount axes u v w, the rotational rates as SPRING2 elements
 * between the bodies' ROT NODEs in the same axes, and the viscous damping as DASHPOTA
 * elements along each axis from the mount's node to a node one metre further along the
 * axis that moves as the other end does (*EQUATION, or fixed). A *FREQUENCY step, then a
 * *STATIC step per load case with the generalised load at the COG and ROT NODE. */
#include <math.h>
#include <string.h>
#include "output/export.h"
#include "solve/jacobi.h"
#include "core/error.h"

/* Node numbers beyond vo_export_cog/end: ROT NODE of body b, inertia point j of body b,
 * dashpot node of mount i axis a (0-2 translation, 3-5 rotation). */
static int rot_node(const vo_export_model *x, size_t b)
{
    return (int)(x->p->nbodies + 2 * x->p->nmounts + 1 + b);
}
static int point_node(const vo_export_model *x, size_t b, int j)
{
    return (int)(2 * x->p->nbodies + 2 * x->p->nmounts + 1 + 6 * b) + j;
}
static int dash_node(const vo_export_model *x, size_t i, int a)
{
    return (int)(8 * x->p->nbodies + 2 * x->p->nmounts + 1 + 6 * i) + a;
}

/* Body b's inertia points: offsets (6 x 3) and whether each pair is used (s_k > 0). */
static void inertia_points(const vo_body *b, double off[6][3], int used[3])
{
    double S[9], w[3];
    double tr = b->J[0] + b->J[4] + b->J[8];
    for (int i = 0; i < 9; i++)
        S[i] = -b->J[i];
    for (int i = 0; i < 3; i++)
        S[4 * i] += tr / 2;
    if (vo_jacobi_eigen(3, S, w) != 0) { /* a checked tensor: cannot happen; no points */
        memset(off, 0, 18 * sizeof(double));
        used[0] = used[1] = used[2] = 0;
        return;
    }
    for (int k = 0; k < 3; k++) {
        double d = w[k] > 0 ? sqrt(6 * w[k] / b->mass) : 0;
        used[k] = d > 0;
        for (int i = 0; i < 3; i++) { /* column k of S (column-major) is q_k */
            off[2 * k][i] = d * S[3 * k + i];
            off[2 * k + 1][i] = -d * S[3 * k + i];
        }
    }
}

/* The padding oscillators: CalculiX's eigen-solver (ARPACK, 2.20) needs about five
 * equations per mode asked for (measured: 15 equations give 3 modes, not 4; 51 give 10,
 * not 11), and the mount model has exactly 6 per body, so 12 nb + 2 nodes of 1 kg on
 * springs to the ground at ten times the highest mode (joined to nothing else) add 36 nb + 6
 * modes above every mode of the model, leaving those unchanged. */
static size_t npad(const vo_export_model *x) { return 12 * x->p->nbodies + 2; }

static int pad_node(const vo_export_model *x, size_t j)
{
    return dash_node(x, x->p->nmounts, 0) + (int)j;
}

static double pad_rate(const vo_export_model *x)
{
    double f = x->f_max > 0 ? 10 * x->f_max : 1e4;
    return 4 * VO_PI * VO_PI * f * f;
}

static void pad(const vo_export_model *x, FILE *f, int *eid)
{
    fprintf(f, "** padding oscillators (nodes %d to %d): 1 kg on springs to the ground at %.6g "
               "Hz, ten times the highest mode, only so that *FREQUENCY has the equations "
               "per mode CalculiX needs; they move the model's modes by nothing\n",
            pad_node(x, 0), pad_node(x, npad(x) - 1), sqrt(pad_rate(x)) / (2 * VO_PI));
    fprintf(f, "*ELEMENT, TYPE=MASS, ELSET=MPAD\n");
    for (size_t j = 0; j < npad(x); j++)
        fprintf(f, "%d, %d\n", (*eid)++, pad_node(x, j));
    fprintf(f, "*MASS, ELSET=MPAD\n1.\n");
    for (int k = 1; k <= 3; k++) {
        fprintf(f, "*ELEMENT, TYPE=SPRING1, ELSET=KPAD%d\n", k);
        for (size_t j = 0; j < npad(x); j++)
            fprintf(f, "%d, %d\n", (*eid)++, pad_node(x, j));
        fprintf(f, "*SPRING, ELSET=KPAD%d\n%d\n%.12E\n", k, k, pad_rate(x));
    }
}

static void node(FILE *f, int id, const double x[3])
{
    fprintf(f, "%d, %.12E, %.12E, %.12E\n", id, x[0], x[1], x[2]);
}

static void nodes(const vo_export_model *x, FILE *f)
{
    const vibopt_problem *p = x->p;
    fprintf(f, "*NODE, NSET=NALL\n");
    for (size_t b = 0; b < p->nbodies; b++)
        node(f, vo_export_cog(x, b), p->bodies[b].cog);
    for (size_t i = 0; i < p->nmounts; i++) {
        node(f, vo_export_end(x, i, 0), p->mounts[i].pos);
        node(f, vo_export_end(x, i, 1), p->mounts[i].pos);
    }
    for (size_t b = 0; b < p->nbodies; b++)
        node(f, rot_node(x, b), p->bodies[b].cog);
    for (size_t b = 0; b < p->nbodies; b++) {
        double off[6][3];
        int used[3];
        inertia_points(&p->bodies[b], off, used);
        for (int j = 0; j < 6; j++) {
            double q[3];
            for (int i = 0; i < 3; i++)
                q[i] = p->bodies[b].cog[i] + off[j][i];
            node(f, point_node(x, b, j), q);
        }
    }
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        const double *T = x->T + 9 * i;
        for (int a = 0; a < 6; a++) {
            double q[3];
            const double *o = a < 3 ? m->pos : p->bodies[m->body].cog;
            for (int k = 0; k < 3; k++)
                q[k] = o[k] + T[3 * k + a % 3];
            node(f, dash_node(x, i, a), q);
        }
    }
    double o[3] = {0, 0, 0};
    for (size_t j = 0; j < npad(x); j++)
        node(f, pad_node(x, j), o);
}

/* The rigid bodies: body b's mount ends and inertia points follow its COG and ROT NODE. */
static void rigid(const vo_export_model *x, FILE *f)
{
    const vibopt_problem *p = x->p;
    for (size_t b = 0; b < p->nbodies; b++) {
        double off[6][3];
        int used[3];
        inertia_points(&p->bodies[b], off, used);
        fprintf(f, "*NSET, NSET=RB%zu\n", b + 1);
        for (int j = 0; j < 6; j++)
            if (used[j / 2])
                fprintf(f, "%d,\n", point_node(x, b, j));
        for (size_t i = 0; i < p->nmounts; i++) {
            if (p->mounts[i].body == b)
                fprintf(f, "%d,\n", vo_export_end(x, i, 0));
            if (p->mounts[i].to == b)
                fprintf(f, "%d,\n", vo_export_end(x, i, 1));
        }
        fprintf(f, "*RIGID BODY, NSET=RB%zu, REF NODE=%d, ROT NODE=%d\n", b + 1,
                vo_export_cog(x, b), rot_node(x, b));
    }
}

static void masses(const vo_export_model *x, FILE *f, int *eid)
{
    const vibopt_problem *p = x->p;
    for (size_t b = 0; b < p->nbodies; b++) {
        const vo_body *bd = &p->bodies[b];
        double off[6][3];
        int used[3];
        inertia_points(bd, off, used);
        int npairs = used[0] + used[1] + used[2];
        fprintf(f, "** body '%s': %.12E kg at the COG (node %d) and its inertia points\n",
                bd->name, bd->mass, vo_export_cog(x, b));
        fprintf(f, "*ELEMENT, TYPE=MASS, ELSET=MC%zu\n%d, %d\n", b + 1, (*eid)++,
                vo_export_cog(x, b));
        fprintf(f, "*MASS, ELSET=MC%zu\n%.12E\n", b + 1, bd->mass - npairs * bd->mass / 6);
        if (!npairs)
            continue;
        fprintf(f, "*ELEMENT, TYPE=MASS, ELSET=MP%zu\n", b + 1);
        for (int j = 0; j < 6; j++)
            if (used[j / 2])
                fprintf(f, "%d, %d\n", (*eid)++, point_node(x, b, j));
        fprintf(f, "*MASS, ELSET=MP%zu\n%.12E\n", b + 1, bd->mass / 12);
    }
}

/* One SPRING2 (kind "SPRING") of rate v on DOF d (1-3) between n1 and n2. */
static void spring(FILE *f, int *eid, size_t i, int a, int n1, int n2, double v)
{
    fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=K%zu_%d\n%d, %d, %d\n", i + 1, a + 1, (*eid)++,
            n1, n2);
    fprintf(f, "*SPRING, ELSET=K%zu_%d, ORIENTATION=OM%zu\n%d, %d\n%.12E\n", i + 1, a + 1, i + 1,
            a % 3 + 1, a % 3 + 1, v);
}

static void dashpot(FILE *f, int *eid, size_t i, int a, int n1, int n2, double v)
{
    fprintf(f, "*ELEMENT, TYPE=DASHPOTA, ELSET=C%zu_%d\n%d, %d, %d\n", i + 1, a + 1, (*eid)++,
            n1, n2);
    fprintf(f, "*DASHPOT, ELSET=C%zu_%d\n%.12E\n", i + 1, a + 1, v);
}

/* Dashpot node of mount i axis a moves as the mount's other end: fixed on the ground, else
 * (translation) the other body's COG plus its rotation x r, r the mount from that COG, or
 * (rotation) that body's ROT NODE. */
static void dash_tie(const vo_export_model *x, FILE *f, size_t i, int a)
{
    const vibopt_problem *p = x->p;
    const vo_mount *m = &p->mounts[i];
    int dn = dash_node(x, i, a);
    if (m->to == VO_GROUND) {
        fprintf(f, "*BOUNDARY\n%d, 1, 3\n", dn);
        return;
    }
    int c = vo_export_cog(x, m->to), r = rot_node(x, m->to);
    const double *g = p->bodies[m->to].cog;
    double d[3] = {m->pos[0] - g[0], m->pos[1] - g[1], m->pos[2] - g[2]};
    for (int k = 0; k < 3; k++) {
        if (a >= 3) {
            fprintf(f, "*EQUATION\n2\n%d, %d, 1., %d, %d, -1.\n", dn, k + 1, r, k + 1);
            continue;
        }
        int k1 = (k + 1) % 3, k2 = (k + 2) % 3; /* (theta x d)_k = t_k1 d_k2 - t_k2 d_k1 */
        fprintf(f, "*EQUATION\n4\n%d, %d, 1., %d, %d, -1., %d, %d, %.12E, %d, %d, %.12E\n", dn,
                k + 1, c, k + 1, r, k1 + 1, -d[k2], r, k2 + 1, d[k1]);
    }
}

static void mounts(const vo_export_model *x, FILE *f, int *eid)
{
    const vibopt_problem *p = x->p;
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        const double *T = x->T + 9 * i;
        int na = vo_export_end(x, i, 0), nb = vo_export_end(x, i, 1);
        int ra = rot_node(x, m->body);
        int rb = m->to == VO_GROUND ? nb : rot_node(x, m->to);
        fprintf(f, "** mount '%s': axes u v w, rates N/m, N m/rad, N s/m, N m s/rad\n", m->name);
        fprintf(f, "*ORIENTATION, NAME=OM%zu, SYSTEM=RECTANGULAR\n%.12E, %.12E, %.12E, %.12E, "
                   "%.12E, %.12E\n",
                i + 1, T[0], T[3], T[6], T[1], T[4], T[7]);
        double k[3], c[3];   /* with an attachment, the series pair's (export.h) */
        vo_export_mount_rates(m, k, c);
        if (m->att.present)
            fprintf(f, "** in series with its attachment: the pair's static rates and "
                       "low-frequency damping\n");
        for (int a = 0; a < 3; a++) {
            if (k[a] != 0)
                spring(f, eid, i, a, na, nb, k[a]);
            if (m->kr[a] != 0)
                spring(f, eid, i, a + 3, ra, rb, m->kr[a]);
            if (c[a] != 0) {
                dashpot(f, eid, i, a, na, dash_node(x, i, a), c[a]);
                dash_tie(x, f, i, a);
            }
            if (m->cr[a] != 0) {
                dashpot(f, eid, i, a + 3, ra, dash_node(x, i, a + 3), m->cr[a]);
                dash_tie(x, f, i, a + 3);
            }
        }
        if (m->to == VO_GROUND)
            fprintf(f, "*BOUNDARY\n%d, 1, 3\n", nb);
    }
}

static void header(const vo_export_model *x, FILE *f)
{
    const vibopt_problem *p = x->p;
    fprintf(f, "** vibopt mount model of '%s' (contract 12.4): SI units, kg m s N.\n", p->name);
    if (x->tangent)
        fprintf(f, "** Rates: the tangent rates at the operating point '%s'.\n", x->op_name);
    else
        fprintf(f, "** Rates: the mounts' linear rates (no operating point).\n");
    fprintf(f, "** Nodes: body COGs (set NCOG, 1..%zu), mount ends (on the body, then on the "
               "other body or the ground), ROT NODEs (set NROT: their U are the rotations).\n",
            p->nbodies);
}

static void steps(const vo_export_model *x, FILE *f)
{
    const vibopt_problem *p = x->p;
    size_t nb = p->nbodies;
    fprintf(f, "*NSET, NSET=NCOG\n");
    for (size_t b = 0; b < nb; b++)
        fprintf(f, "%d,\n", vo_export_cog(x, b));
    fprintf(f, "*NSET, NSET=NROT\n");
    for (size_t b = 0; b < nb; b++)
        fprintf(f, "%d,\n", rot_node(x, b));
    fprintf(f, "*STEP\n*FREQUENCY\n%zu\n*END STEP\n", 6 * nb);
    for (size_t l = 0; l < p->nloads; l++) {
        fprintf(f, "** load case '%s'\n*STEP\n*STATIC\n*CLOAD, OP=NEW\n", p->loads[l].name);
        const double *F = x->F + 6 * nb * l;
        for (size_t b = 0; b < nb; b++)
            for (int k = 0; k < 3; k++) {
                fprintf(f, "%d, %d, %.12E\n", vo_export_cog(x, b), k + 1, F[6 * b + (size_t)k]);
                fprintf(f, "%d, %d, %.12E\n", rot_node(x, b), k + 1, F[6 * b + 3 + (size_t)k]);
            }
        fprintf(f, "*NODE PRINT, NSET=NCOG\nU\n*NODE PRINT, NSET=NROT\nU\n*END STEP\n");
    }
}

vibopt_status vo_export_calculix(const vo_export_model *x, FILE *f, char *err)
{
    (void)err;
    int eid = 1;
    header(x, f);
    nodes(x, f);
    masses(x, f, &eid);
    mounts(x, f, &eid);
    pad(x, f, &eid);
    rigid(x, f);
    steps(x, f);
    return ferror(f) ? VIBOPT_EIO : VIBOPT_OK;
}
