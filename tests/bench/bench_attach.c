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

static double attach_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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

/* seconds per objective evaluation of text's design, alternating two nearby points */
static double per_eval(const char *text, size_t reps, double *J)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p || vibopt_problem_load_string(p, text, strlen(text), PENDULUM) != VIBOPT_OK) {
        printf("bench_attach: %s\n", p ? vibopt_errmsg(p) : "out of memory");
        vibopt_problem_free(p);
        return -1;
    }
    vibopt_objective *o = vibopt_objective_create(p);
    size_t nv = o ? vibopt_objective_nvars(o) : 0;
    double x[2][16];
    for (size_t i = 0; o && i < nv && i < 16; i++)
        x[0][i] = x[1][i] = vibopt_objective_initial(o)[i];
    if (nv)
        x[1][0] *= 1.001;
    double t0 = attach_now(), t = -1;
    vibopt_status st = o ? VIBOPT_OK : VIBOPT_ENOMEM;
    for (size_t k = 0; st == VIBOPT_OK && k < reps; k++)
        st = vibopt_objective_run(o, x[k & 1]);
    if (st == VIBOPT_OK) {
        t = (attach_now() - t0) / (double)reps;
        *J = vibopt_objective_get(o)->objective;
    } else
        printf("bench_attach: %s\n", o ? vibopt_objective_errmsg(o) : "out of memory");
    vibopt_objective_free(o);
    vibopt_problem_free(p);
    return t;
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

void bench_attach(const char *unused)
{
    (void)unused;
    char *text = read_text(PENDULUM);
    if (!text) {
        printf("bench_attach: cannot read %s\n", PENDULUM);
        return;
    }
    char *att = with_attachments(text);
    double j0 = 0, j1 = 0;
    double t0 = per_eval(text, 200, &j0), t1 = att ? per_eval(att, 200, &j1) : -1;
    if (t0 > 0 && t1 > 0)
        printf("pendulum objective: %.1f us plain, %.1f us with attachments, ratio %.2f "
               "(target <= 1.5)\n", 1e6 * t0, 1e6 * t1, t1 / t0);
    free(att);
    free(text);
}
