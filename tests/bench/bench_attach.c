/* bench_attach.c: the objective of fwd-pendulum with and without attachments (no main). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "vibopt/problem.h"
#include "vibopt/objective.h"
#include "bench_attach.h"

#define PENDULUM "problems/fwd-pendulum.problem"
#define ATTACH "    attachment: {stiffness: [2000, 2000, 2000]}\n"
#define BATCHES 41    /* alternating between the two models: the best batch of each */
#define REPS 40       /* evaluations per batch */

static double attach_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static char *read_text(const char *path)
{
    FILE *f = fopen(path, "rb");
    char *t = f ? malloc(1 << 20) : NULL;
    size_t n = t ? fread(t, 1, (1 << 20) - 1, f) : 0;
    if (f)
        fclose(f);
    if (t)
        t[n] = '\0';
    return t;
}

/* the file's text with ATTACH after every mount's `    travel: {u:` line */
static char *with_attachments(const char *text)
{
    size_t n = strlen(text), cap = n + 4 * sizeof ATTACH + 1, o = 0;
    char *out = malloc(cap);
    if (!out)
        return NULL;
    for (const char *s = text; *s;) {
        const char *e = strchr(s, '\n');
        size_t len = e ? (size_t)(e - s) + 1 : strlen(s);
        memcpy(out + o, s, len);
        o += len;
        if (strncmp(s, "    travel: {u:", 15) == 0 && o + sizeof ATTACH < cap) {
            memcpy(out + o, ATTACH, sizeof ATTACH - 1);
            o += sizeof ATTACH - 1;
        }
        s += len;
    }
    out[o] = '\0';
    return out;
}

typedef struct model {
    vibopt_problem *p;
    vibopt_objective *o;
    double x[2][16];   /* the design as written and a nearby one, alternated */
    double best;       /* s per evaluation, the best batch */
} model;

static int model_open(model *m, const char *text)
{
    memset(m, 0, sizeof *m);
    m->best = -1;
    m->p = vibopt_problem_create();
    if (!m->p || vibopt_problem_load_string(m->p, text, strlen(text), PENDULUM) != VIBOPT_OK) {
        printf("bench_attach: %s\n", m->p ? vibopt_errmsg(m->p) : "out of memory");
        return 0;
    }
    m->o = vibopt_objective_create(m->p);
    size_t nv = m->o ? vibopt_objective_nvars(m->o) : 0;
    if (!m->o || nv == 0 || nv > 16)
        return 0;
    for (size_t i = 0; i < nv; i++)
        m->x[0][i] = m->x[1][i] = vibopt_objective_initial(m->o)[i];
    m->x[1][0] *= 1.001;
    return 1;
}

static int model_batch(model *m)
{
    double t0 = attach_now();
    for (size_t k = 0; k < REPS; k++)
        if (vibopt_objective_run(m->o, m->x[k & 1]) != VIBOPT_OK) {
            printf("bench_attach: %s\n", vibopt_objective_errmsg(m->o));
            return 0;
        }
    double t = (attach_now() - t0) / REPS;
    m->best = m->best < 0 || t < m->best ? t : m->best;
    return 1;
}

static void model_close(model *m)
{
    vibopt_objective_free(m->o);
    vibopt_problem_free(m->p);
}

void bench_attach(const char *unused)
{
    (void)unused;
    char *text = read_text(PENDULUM), *att = text ? with_attachments(text) : NULL;
    model a, b;
    memset(&a, 0, sizeof a);
    memset(&b, 0, sizeof b);
    int ok = att && model_open(&a, text) && model_open(&b, att);
    for (int k = 0; ok && k < BATCHES; k++)
        ok = model_batch(&a) && model_batch(&b);
    if (ok)
        printf("pendulum objective: %.1f us plain, %.1f us with attachments, ratio %.2f "
               "(target <= 1.5)\n", 1e6 * a.best, 1e6 * b.best, b.best / a.best);
    else if (!att)
        printf("bench_attach: cannot read %s\n", PENDULUM);
    if (att) {
        model_close(&a);
        model_close(&b);
    }
    free(att);
    free(text);
}
