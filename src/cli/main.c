/* main.c: the vibopt command, a thin shell over libvibopt. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "vibopt.h"
/* internal until the run pipeline (src/run) takes the output stage over */
#include "core/fileio.h"
#include "output/csv.h"
#include "output/results.h"

/* The optimiser being run, for the SIGINT handler (the command's only global). */
static vibopt_optimizer *volatile running_optimizer;

static void on_sigint(int sig)
{
    (void)sig;
    if (running_optimizer)
        vibopt_optimize_request_stop(running_optimizer); /* async-signal-safe */
}

static void progress(void *user, size_t evaluations, double best)
{
    fprintf(stderr, "\r%s: %zu evaluations, best objective %.6g   ", (const char *)user,
            evaluations, best);
}

/* Exit statuses of spec section 5. */
enum { EXIT_DONE = 0, EXIT_INPUT = 1, EXIT_USAGE = 2, EXIT_INFEASIBLE = 3, EXIT_NUMERIC = 4 };
/* An interrupted study: the shell's convention for SIGINT (the spec lists no code). */
enum { EXIT_INTERRUPTED = 130 };

typedef struct cli_opts {
    int check, analyze, json, quiet, resume, no_plots;
    char cmdline[4096];             /* for the report's reproducibility line */
    const char *out;
    int nfiles;
    char **files;
} cli_opts;

static void usage(FILE *f)
{
    fprintf(f,
            "usage: vibopt [options] FILE...\n"
            "Design and analyse engine-mount layouts described in .problem files.\n\n"
            "  --check       validate the files only\n"
            "  --analyze     analyse the design as written, skip optimisation\n"
            "  --json        also print results.json to stdout\n"
            "  --out DIR     write results to DIR (default results/NAME; with several\n"
            "                files, DIR/NAME)\n"
            "  --quiet       print nothing but errors\n"
            "  --resume      a study keeps the variants finished by an earlier run\n"
            "  --no-plots    reports without plots\n"
            "  --help        this text\n"
            "  --version     print the version\n\n"
            "exit status: 0 done, 1 bad input, 2 usage, 3 optimisation ended infeasible,\n"
            "4 numerical failure, 130 study interrupted\n");
}

static int parse_args(int argc, char **argv, cli_opts *o)
{
    memset(o, 0, sizeof *o);
    o->files = calloc((size_t)argc, sizeof *o->files);
    if (!o->files)
        return EXIT_NUMERIC;
    for (int i = 0; i < argc; i++) {
        size_t used = strlen(o->cmdline);
        int q = strchr(argv[i], ' ') != NULL;
        snprintf(o->cmdline + used, sizeof o->cmdline - used, "%s%s%s%s", i ? " " : "",
                 q ? "'" : "", argv[i], q ? "'" : "");
    }
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--check"))
            o->check = 1;
        else if (!strcmp(a, "--analyze") || !strcmp(a, "--analyse"))
            o->analyze = 1;
        else if (!strcmp(a, "--json"))
            o->json = 1;
        else if (!strcmp(a, "--quiet") || !strcmp(a, "-q"))
            o->quiet = 1;
        else if (!strcmp(a, "--resume"))
            o->resume = 1;
        else if (!strcmp(a, "--no-plots"))
            o->no_plots = 1;
        else if (!strcmp(a, "--out")) {
            if (++i >= argc) {
                fprintf(stderr, "vibopt: --out needs a directory\n");
                return EXIT_USAGE;
            }
            o->out = argv[i];
        } else if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            usage(stdout);
            return -1;
        } else if (!strcmp(a, "--version")) {
            printf("vibopt %s\n", vibopt_version());
            return -1;
        } else if (!strcmp(a, "--")) {
            while (++i < argc)
                o->files[o->nfiles++] = argv[i];
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "vibopt: unknown option '%s'\n", a);
            usage(stderr);
            return EXIT_USAGE;
        } else
            o->files[o->nfiles++] = argv[i];
    }
    if (o->nfiles == 0) {
        fprintf(stderr, "vibopt: no problem file given\n");
        usage(stderr);
        return EXIT_USAGE;
    }
    return 0;
}

static int exit_code(vibopt_status st)
{
    switch (st) {
    case VIBOPT_OK: return EXIT_DONE;
    case VIBOPT_EINPUT:
    case VIBOPT_EIO: return EXIT_INPUT;
    case VIBOPT_EINFEASIBLE: return EXIT_INFEASIBLE;
    default: return EXIT_NUMERIC;
    }
}

/* Results directory of one problem: --out DIR itself for one file, else DIR/NAME. */
static vibopt_status out_dir(const cli_opts *o, const vibopt_problem *p, char *buf, size_t len,
                             char *err)
{
    if (o->out && o->nfiles == 1)
        return vo_output_dir(o->out, NULL, buf, len, err);
    return vo_output_dir(o->out ? o->out : "results", vibopt_problem_name(p), buf, len, err);
}

static volatile sig_atomic_t study_stop;
static void on_study_sigint(int sig)
{
    (void)sig;
    study_stop = 1;
}

static void study_progress(void *user, const vibopt_study_progress *p)
{
    char best[32] = "-";
    (void)user;
    if (!isnan(p->best))
        snprintf(best, sizeof best, "%.5g", p->best);
    fprintf(stderr, "\rstudy: %zu of %zu %-16.16s %7zu evaluations, best %-11s%s", p->index + 1,
            p->count, p->name, p->evaluations, best,
            p->finished ? (p->skipped ? " (kept)\n" : " done\n") : "");
}

/* The trade study: variants and Pareto sweep, each written as soon as it ends. */
static int run_study(const cli_opts *o, const vibopt_problem *p, const char *dir)
{
    char sdir[4200];
    snprintf(sdir, sizeof sdir, "%s/study", dir);
    vibopt_study_cfg cfg = {sdir, o->cmdline, o->resume, o->no_plots,
                            !o->quiet && isatty(STDERR_FILENO) ? study_progress : NULL, NULL,
                            &study_stop};
    vibopt_study *s = vibopt_study_create(p, &cfg);
    if (!s) {
        fprintf(stderr, "vibopt: out of memory\n");
        return EXIT_NUMERIC;
    }
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_study_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    vibopt_status st = vibopt_study_run(s);
    sigaction(SIGINT, &old, NULL);
    if (st != VIBOPT_OK)
        fprintf(stderr, "vibopt: study: %s\n", vibopt_study_errmsg(s));
    if (!o->quiet)
        printf("Study: %s/study.html\n", sdir);
    vibopt_study_free(s);
    return st == VIBOPT_EINTERRUPTED ? EXIT_INTERRUPTED : exit_code(st);
}

/* Write every output of one run into a staging directory, then swap it into place. */
static int write_outputs(const cli_opts *o, vibopt_run *run)
{
    char dir[4096], stage[4096], err[VO_ERRMSG_MAX];
    const vibopt_problem *p = run->problem;
    vibopt_status st = out_dir(o, p, dir, sizeof dir, err);
    if (st == VIBOPT_OK)
        st = vo_stage_create(dir, stage, sizeof stage, err);
    if (st != VIBOPT_OK) {
        /* a results directory that may not be used is a usage error of --out */
        fprintf(stderr, "vibopt: %s\n", err);
        return EXIT_USAGE;
    }
    st = vo_results_write(run, stage, err);
    if (st == VIBOPT_OK)
        st = vo_csv_write(run, stage, err);
    if (st == VIBOPT_OK) {
        vibopt_report_cfg rc = {o->cmdline, NULL, o->no_plots, err, sizeof err};
        st = vibopt_report_write(run, stage, &rc);
    }
    if (st == VIBOPT_OK && o->resume) { /* keep finished study variants across the swap */
        char olds[4200], news[4200];
        snprintf(olds, sizeof olds, "%s/study", dir);
        snprintf(news, sizeof news, "%s/study", stage);
        rename(olds, news); /* ENOENT when there is no study: fine */
    }
    if (st == VIBOPT_OK)
        st = vo_stage_commit(stage, dir, err);
    if (st != VIBOPT_OK)
        vo_rmtree(stage);
    if (st != VIBOPT_OK) {
        fprintf(stderr, "vibopt: %s\n", err);
        return EXIT_NUMERIC;
    }
    /* with --json, stdout carries only JSON so that scripts can parse it */
    FILE *say = o->json ? stderr : stdout;
    if (!o->quiet)
        vibopt_summary_fprint(run, say);
    if (o->json)
        vibopt_results_fprint(run, stdout);
    if (!o->quiet)
        fprintf(say, "\nResults: %s/results.json\nReport: %s/report.html\n", dir, dir);
    if (vibopt_problem_has_study(p) && !o->analyze)
        return run_study(o, p, dir);
    return EXIT_DONE;
}

/* Analyse p, or report why not; the analysis is returned in *out. */
static int analyse_design(const vibopt_problem *p, vibopt_analysis **out)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    *out = a;
    if (!a) {
        fprintf(stderr, "vibopt: %s: out of memory or singular mass matrix\n",
                vibopt_problem_name(p));
        return EXIT_NUMERIC;
    }
    vibopt_status st = vibopt_analysis_run(a, p);
    if (st != VIBOPT_OK) {
        fprintf(stderr, "vibopt: %s: %s\n", vibopt_problem_name(p), vibopt_analysis_errmsg(a));
        return exit_code(st);
    }
    for (size_t i = 0; i < vibopt_analysis_warning_count(a); i++)
        fprintf(stderr, "vibopt: warning: %s: %s\n", vibopt_problem_name(p),
                vibopt_analysis_warning(a, i));
    return EXIT_DONE;
}

static int analyse(const cli_opts *o, vibopt_problem *p)
{
    vibopt_analysis *a;
    int rc = analyse_design(p, &a);
    if (rc == EXIT_DONE) {
        vibopt_run run = {p, p, a, NULL, NULL, 1};
        rc = write_outputs(o, &run);
    }
    vibopt_analysis_free(a);
    return rc;
}

/* Optimise, then analyse the design as given and the optimised one and write both. */
static int optimise(const cli_opts *o, vibopt_problem *p)
{
    vibopt_optimize_cfg cfg = {0};
    if (!o->quiet && isatty(fileno(stderr))) {
        cfg.progress = progress;
        cfg.progress_user = (void *)vibopt_problem_name(p);
    }
    vibopt_optimizer *h = vibopt_optimize_create(p, &cfg);
    if (!h) {
        fprintf(stderr, "vibopt: out of memory\n");
        return EXIT_NUMERIC;
    }
    running_optimizer = h;
    void (*old)(int) = signal(SIGINT, on_sigint);
    vibopt_status st = vibopt_optimize_run(h);
    signal(SIGINT, old);
    running_optimizer = NULL;
    if (cfg.progress)
        fputc('\n', stderr);
    const vibopt_optimize_result *r = vibopt_optimize_result_get(h);
    if (st != VIBOPT_OK && st != VIBOPT_EINFEASIBLE) {
        fprintf(stderr, "vibopt: %s\n", vibopt_optimize_errmsg(h));
        vibopt_optimize_free(h);
        return exit_code(st);
    }
    vibopt_analysis *a0 = NULL, *a1 = NULL;
    const vibopt_problem *d = vibopt_optimize_design(h);
    int rc = analyse_design(p, &a0);
    if (rc == EXIT_DONE)
        rc = analyse_design(d, &a1);
    if (rc == EXIT_DONE) {
        vibopt_run run = {p, d, a1, a0, r, r->feasible};
        rc = write_outputs(o, &run);
    }
    if (rc == EXIT_DONE && r->interrupted)
        fprintf(stderr, "vibopt: %s: interrupted; the results hold the best design found so far\n",
                vibopt_problem_name(p));
    if (rc == EXIT_DONE && st == VIBOPT_EINFEASIBLE) {
        fprintf(stderr, "vibopt: %s\n", vibopt_optimize_errmsg(h));
        rc = EXIT_INFEASIBLE;
    }
    vibopt_analysis_free(a0);
    vibopt_analysis_free(a1);
    vibopt_optimize_free(h);
    return rc;
}

/* --check also validates what only the optimiser knows (the algorithm name). */
static int check(const cli_opts *o, vibopt_problem *p)
{
    if (vibopt_problem_has_design(p)) {
        vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
        vibopt_status st = h ? vibopt_optimize_check(h) : VIBOPT_ENOMEM;
        if (st != VIBOPT_OK)
            fprintf(stderr, "vibopt: %s\n", h ? vibopt_optimize_errmsg(h) : "out of memory");
        vibopt_optimize_free(h);
        if (st != VIBOPT_OK)
            return exit_code(st);
    }
    if (!o->quiet)
        vibopt_problem_describe(p, stdout);
    return EXIT_DONE;
}

static int run_file(const cli_opts *o, const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p) {
        fprintf(stderr, "vibopt: out of memory\n");
        return EXIT_NUMERIC;
    }
    vibopt_status st = vibopt_problem_load(p, path);
    int rc;
    if (st != VIBOPT_OK) {
        fprintf(stderr, "vibopt: %s\n", vibopt_errmsg(p));
        rc = exit_code(st);
    } else if (o->check) {
        rc = check(o, p);
    } else if (vibopt_problem_has_design(p) && !o->analyze) {
        rc = optimise(o, p);
    } else {
        rc = analyse(o, p);
    }
    vibopt_problem_free(p);
    return rc;
}

int main(int argc, char **argv)
{
    cli_opts o;
    int rc = parse_args(argc, argv, &o);
    if (rc != 0) {
        free(o.files);
        return rc < 0 ? EXIT_DONE : rc;
    }
    for (int i = 0; i < o.nfiles; i++) {
        int r = run_file(&o, o.files[i]);
        if (r > rc)
            rc = r;
    }
    free(o.files);
    return rc;
}
