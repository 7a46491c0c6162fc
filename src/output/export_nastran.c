/* output/export_nastran.c: model.bdf, the Nastran bulk data of the mount model (contract
 * 12.4): SOL 103 with EIGRL, in SI units (kg, m, s, N), in large-field format throughout
 * (16-character fields, 10 significant digits: 8-character fields would keep 5, too few for
 * modes to 1e-6). Per body a GRID at the COG with a CONM2 (mass, full inertia), per mount
 * two coincident GRIDs joined by a CBUSH whose PBUSH gives the rates (K1-K3 along u v w,
 * K4-K6 the rotational rates, B the viscous damping) in a CORD2R of the mount's axes (origin
 * at the mount, z along w, x along u), an RBE2 per body from its COG to its mount ends, an
 * SPC1 on the ground ends, and FORCE/MOMENT cards of every load case at the COGs. */
#include <math.h>
#include <string.h>
#include "output/export.h"

typedef char vo_field[24];

/* A real in 16 characters (10 significant digits), 0 as "0.0". */
static void real(vo_field out, double v)
{
    if (v == 0)
        snprintf(out, sizeof(vo_field), "0.0");
    else if (fabs(v) >= 1e100 || fabs(v) < 1e-99)
        snprintf(out, sizeof(vo_field), "%.8E", v);
    else
        snprintf(out, sizeof(vo_field), "%.9E", v);
}

static void integer(vo_field out, long v) { snprintf(out, sizeof(vo_field), "%ld", v); }

/* One card in large-field format: NAME* then the fields 4 a line, each continuation line
 * opening with "*" (blank continuation fields: the next line continues the card). nf is a
 * multiple of 8 where a field must open a small-field continuation (PBUSH's "B"). */
static void card(FILE *f, const char *name, vo_field *fl, size_t nf)
{
    char head[16];
    snprintf(head, sizeof head, "%s*", name);
    fprintf(f, "%-8s", head);
    for (size_t i = 0; i < nf; i++) {
        if (i > 0 && i % 4 == 0)
            fprintf(f, "\n%-8s", "*");
        fprintf(f, "%-16s", fl[i]);
    }
    fputc('\n', f);
}

static void grid(FILE *f, int id, const double x[3])
{
    vo_field fl[8];
    integer(fl[0], id);
    snprintf(fl[1], sizeof fl[1], " ");
    for (int i = 0; i < 3; i++)
        real(fl[2 + i], x[i]);
    snprintf(fl[5], sizeof fl[5], " ");
    card(f, "GRID", fl, 6);
}

/* CONM2: Nastran's inertia matrix is [I11 -I21 -I31; -I21 I22 -I32; -I31 -I32 I33], so the
 * products I21 I31 I32 are minus the tensor's off-diagonal entries. */
static void conm2(FILE *f, int eid, int g, const vo_body *b)
{
    vo_field fl[16];
    integer(fl[0], eid);
    integer(fl[1], g);
    integer(fl[2], 0);
    real(fl[3], b->mass);
    for (int i = 4; i < 8; i++)
        real(fl[i], 0.0);   /* X1 X2 X3 offset 0, then the blank field 9 as 0.0 */
    snprintf(fl[7], sizeof fl[7], " ");
    const double *J = b->J;
    real(fl[8], J[0]);
    real(fl[9], -J[3]);
    real(fl[10], J[4]);
    real(fl[11], -J[6]);
    real(fl[12], -J[7]);
    real(fl[13], J[8]);
    card(f, "CONM2", fl, 14);
}

/* CORD2R cid: origin A at the mount, B on its w axis, C in its u-w plane (on u). */
static void cord2r(FILE *f, int cid, const double pos[3], const double T[9])
{
    vo_field fl[12];
    integer(fl[0], cid);
    integer(fl[1], 0);
    for (int i = 0; i < 3; i++) {
        real(fl[2 + i], pos[i]);
        real(fl[5 + i], pos[i] + T[3 * i + 2]);
        real(fl[8 + i], pos[i] + T[3 * i + 0]);
    }
    card(f, "CORD2R", fl, 11);
}

static void pbush(FILE *f, int pid, const vo_mount *m)
{
    vo_field fl[16];
    double k[3], c[3];   /* with an attachment, the series pair's (export.h) */
    vo_export_mount_rates(m, k, c);
    integer(fl[0], pid);
    snprintf(fl[1], sizeof fl[1], "K");
    for (int i = 0; i < 3; i++) {
        real(fl[2 + i], k[i]);
        real(fl[5 + i], m->kr[i]);
    }
    snprintf(fl[8], sizeof fl[8], "B");   /* field 2 of the continuation */
    for (int i = 0; i < 3; i++) {
        real(fl[9 + i], c[i]);
        real(fl[12 + i], m->cr[i]);
    }
    card(f, "PBUSH", fl, 15);
}

static void cbush(FILE *f, int eid, int pid, int ga, int gb, int cid)
{
    vo_field fl[12];
    integer(fl[0], eid);
    integer(fl[1], pid);
    integer(fl[2], ga);
    integer(fl[3], gb);
    for (int i = 4; i < 7; i++)
        snprintf(fl[i], sizeof fl[i], " ");  /* GO/X1 X2 X3 blank: the axes are CID's */
    integer(fl[7], cid);
    card(f, "CBUSH", fl, 8);
}

/* RBE2 eid: independent GN (the COG), all six DOFs, the dependent mount ends of body b. */
static void rbe2(FILE *f, int eid, const vo_export_model *x, size_t b)
{
    const vibopt_problem *p = x->p;
    vo_field fl[8];
    size_t nf = 0;
    integer(fl[nf++], eid);
    integer(fl[nf++], vo_export_cog(x, b));
    integer(fl[nf++], 123456);
    fprintf(f, "%-8s", "RBE2*");
    size_t col = 0;
    for (size_t i = 0; i < nf; i++, col++)
        fprintf(f, "%-16s", fl[i]);
    for (size_t i = 0; i < p->nmounts; i++)
        for (int e = 0; e < 2; e++) {
            size_t on = e == 0 ? p->mounts[i].body : p->mounts[i].to;
            if (on != b)
                continue;
            vo_field g;
            integer(g, vo_export_end(x, i, e));
            if (col > 0 && col % 4 == 0)
                fprintf(f, "\n%-8s", "*");
            fprintf(f, "%-16s", g);
            col++;
        }
    fputc('\n', f);
}

static void spc1(FILE *f, int sid, int g)
{
    vo_field fl[3];
    integer(fl[0], sid);
    integer(fl[1], 123456);
    integer(fl[2], g);
    card(f, "SPC1", fl, 3);
}

/* FORCE or MOMENT sid at g: magnitude 1, the vector in the basic system. */
static void vec_load(FILE *f, const char *name, int sid, int g, const double v[3])
{
    if (v[0] == 0 && v[1] == 0 && v[2] == 0)
        return;
    vo_field fl[8];
    integer(fl[0], sid);
    integer(fl[1], g);
    integer(fl[2], 0);
    real(fl[3], 1.0);
    for (int i = 0; i < 3; i++)
        real(fl[4 + i], v[i]);
    card(f, name, fl, 7);
}

static void header(const vo_export_model *x, FILE *f)
{
    const vibopt_problem *p = x->p;
    fprintf(f, "$ vibopt mount model of '%s' (contract 12.4): SI units, kg m s N.\n", p->name);
    if (x->tangent)
        fprintf(f, "$ Rates: the tangent rates at the operating point '%s'.\n", x->op_name);
    else
        fprintf(f, "$ Rates: the mounts' linear rates (no operating point).\n");
    fprintf(f, "$ Large-field format (16-character fields). Node numbering:\n");
    for (size_t b = 0; b < p->nbodies; b++)
        fprintf(f, "$   GRID %d: COG of body '%s' (CONM2 %d, RBE2 %zu)\n", vo_export_cog(x, b),
                p->bodies[b].name, (int)b + 1, p->nbodies + p->nmounts + b + 1);
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        fprintf(f, "$   GRID %d, %d: mount '%s' on '%s' and on %s%s%s (CBUSH %zu, PBUSH %zu, "
                   "CORD2R %zu)\n",
                vo_export_end(x, i, 0), vo_export_end(x, i, 1), m->name, p->bodies[m->body].name,
                m->to == VO_GROUND ? "the ground" : "'",
                m->to == VO_GROUND ? "" : p->bodies[m->to].name, m->to == VO_GROUND ? "" : "'",
                p->nbodies + i + 1, i + 1, i + 1);
        if (m->att.present)
            fprintf(f, "$     in series with its attachment: PBUSH %zu holds the pair's static "
                       "rates and low-frequency damping\n", i + 1);
    }
    for (size_t l = 0; l < p->nloads; l++)
        fprintf(f, "$   LOAD SET %zu: load case '%s' (FORCE/MOMENT at the COGs; for SOL 101)\n",
                l + 1, p->loads[l].name);
    fprintf(f, "SOL 103\nCEND\nTITLE = vibopt %s\nMETHOD = 1\nSPC = 1\nDISPLACEMENT = ALL\n"
               "BEGIN BULK\n",
            p->name);
}

vibopt_status vo_export_nastran(const vo_export_model *x, FILE *f, char *err)
{
    (void)err;
    const vibopt_problem *p = x->p;
    size_t nb = p->nbodies, nm = p->nmounts;
    header(x, f);
    vo_field fl[4];
    integer(fl[0], 1);
    snprintf(fl[1], sizeof fl[1], " ");
    snprintf(fl[2], sizeof fl[2], " ");
    integer(fl[3], (long)(6 * nb));
    card(f, "EIGRL", fl, 4);
    for (size_t b = 0; b < nb; b++) {
        grid(f, vo_export_cog(x, b), p->bodies[b].cog);
        conm2(f, (int)b + 1, vo_export_cog(x, b), &p->bodies[b]);
    }
    for (size_t i = 0; i < nm; i++) {
        const vo_mount *m = &p->mounts[i];
        grid(f, vo_export_end(x, i, 0), m->pos);
        grid(f, vo_export_end(x, i, 1), m->pos);
        cord2r(f, (int)i + 1, m->pos, x->T + 9 * i);
        pbush(f, (int)i + 1, m);
        cbush(f, (int)(nb + i + 1), (int)i + 1, vo_export_end(x, i, 0), vo_export_end(x, i, 1),
              (int)i + 1);
        if (m->to == VO_GROUND)
            spc1(f, 1, vo_export_end(x, i, 1));
    }
    for (size_t b = 0; b < nb; b++)
        rbe2(f, (int)(nb + nm + b + 1), x, b);
    for (size_t l = 0; l < p->nloads; l++)
        for (size_t b = 0; b < nb; b++) {
            const double *F = x->F + 6 * nb * l + 6 * b;
            vec_load(f, "FORCE", (int)l + 1, vo_export_cog(x, b), F);
            vec_load(f, "MOMENT", (int)l + 1, vo_export_cog(x, b), F + 3);
        }
    fputs("ENDDATA\n", f);
    return ferror(f) ? VIBOPT_EIO : VIBOPT_OK;
}
