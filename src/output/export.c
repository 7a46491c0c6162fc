/* output/export.c: the export formats (contract 12.4) as a table, the list parser of
 * --export and export:, and the dispatch that writes each chosen deck into the results. */
#include <stdlib.h>
#include <string.h>
#include "output/export.h"
#include "solve/analysis_impl.h"
#include "vibopt/modal.h"
#include "solve/static_impl.h"
#include "core/error.h"
#include "core/fileio.h"

/* A format: its name (model/export_names.c gives it its bit), its deck and its writer. */
typedef struct vo_export_format {
    const char *name;     /* as --export and export: spell it */
    const char *file;     /* the deck it writes into the results directory */
    vo_export_fn write;
} vo_export_format;

static const vo_export_format formats[] = {
    {"nastran", "model.bdf", vo_export_nastran},
    {"calculix", "model.inp", vo_export_calculix},
};
#define NFORMATS (sizeof formats / sizeof formats[0])

static void model_free(vo_export_model *x)
{
    free(x->T);
    free(x->F);
}

/* The rates of run's final design as its analysis linearised them, the mounts' rotations
 * and every load case's generalised load. */
static vibopt_status model_make(const vibopt_run *run, vo_export_model *x, char *err)
{
    const vibopt_analysis *a = run->final;
    const vibopt_problem *p = a && a->lin ? a->lin : run->final_design;
    memset(x, 0, sizeof *x);
    x->p = p;
    /* the modes' state (slot 0, contract 11.1): the decks' modes are the report's */
    size_t lc = a && a->slots ? a->slots[0].load : VO_NONE;
    x->tangent = a && a->lin && a->lin != a->p && lc < p->nloads;
    if (x->tangent)
        x->op_name = p->loads[lc].name;
    size_t nb = p->nbodies;
    x->T = malloc((p->nmounts ? p->nmounts : 1) * 9 * sizeof(double));
    x->F = malloc((p->nloads ? p->nloads : 1) * 6 * nb * sizeof(double));
    if (!x->T || !x->F) {
        model_free(x);
        return vo_set_error(err, VIBOPT_ENOMEM, "export: out of memory");
    }
    const vibopt_modes *md = a && a->modal ? vibopt_modal_get(a->modal) : NULL;
    for (size_t r = 0; md && r < md->n; r++) {
        double fr = md->dynamic && md->static_rate_hz ? md->static_rate_hz[r] : md->freq_hz[r];
        if (fr > x->f_max)
            x->f_max = fr;
    }
    for (size_t i = 0; i < p->nmounts; i++)
        vo_rotation(p->mounts[i].orient, x->T + 9 * i);
    for (size_t l = 0; l < p->nloads; l++)
        vo_static_load_vector(p, &p->loads[l], x->F + 6 * nb * l);
    return VIBOPT_OK;
}

static vibopt_status write_one(const vo_export_format *fm, const vo_export_model *x,
                               const char *dir, char *err)
{
    vo_outfile o;
    vibopt_status st = vo_outfile_open(&o, dir, fm->file, err);
    if (st != VIBOPT_OK)
        return st;
    if ((st = fm->write(x, o.f, err)) != VIBOPT_OK) {
        vo_outfile_abort(&o);
        return st;
    }
    return vo_outfile_commit(&o, err);
}

vibopt_status vo_export_write(const vibopt_run *run, unsigned mask, const char *dir, char *err)
{
    if (!mask)
        return VIBOPT_OK;
    vo_export_model x;
    vibopt_status st = model_make(run, &x, err);
    if (st != VIBOPT_OK)
        return st;
    for (size_t i = 0; i < NFORMATS && st == VIBOPT_OK; i++) {
        const char *nm = formats[i].name;
        if (mask & vibopt_export_format(nm, strlen(nm)))
            st = write_one(&formats[i], &x, dir, err);
    }
    model_free(&x);
    return st;
}
