/* cli/main.c: the vibopt command, a thin shell over libvibopt. */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "vibopt.h"
#include "vibopt/export.h"
#ifdef VIBOPT_MPI
#include "cli/mpi.h"
#endif

/* The run under way, for the SIGINT handler (the command's only global). */
static vibopt_pipeline *volatile running_pipeline;

/* Ctrl-C stops an optimisation (its best design is written); at any other moment it ends
 * the command as usual. */
static void on_sigint(int sig)
{
    vibopt_pipeline *h = running_pipeline;
    if (!h || !vibopt_pipeline_request_stop(h)) { /* both async-signal-safe */
        signal(sig, SIG_DFL);
        raise(sig);
    }
}

static void progress(void *user, size_t evaluations, double best)
{
    fprintf(stderr, "\r%s: %zu evaluations, best objective %.6g   ", (const char *)user,
            evaluations, best);
}

/* Exit statuses (README, "Running it"; vibopt(1), EXIT STATUS). */
enum { EXIT_DONE = 0, EXIT_INPUT = 1, EXIT_USAGE = 2, EXIT_INFEASIBLE = 3, EXIT_NUMERIC = 4,
       EXIT_IO = 5 };
/* An interrupted study: the shell's convention for SIGINT (the format lists no code for it). */
enum { EXIT_INTERRUPTED = 130 };

typedef struct cli_opts {
    int check, analyze, json, quiet, resume, no_plots;
    int sensitivity;                /* --sensitivity (contract 12.1) */
    int jobs;                       /* --jobs N, default the online CPUs */
    int jobs_given;
    unsigned export_formats;        /* --export LIST (vibopt/export.h bits) */
    int summary_only;               /* --summary-only */
    const vibopt_distributor *dist; /* the MPI ranks (vibopt-mpi), else NULL */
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
            "  --sensitivity derivatives and elasticities of the metrics (as sensitivity: {})\n"
            "  --summary-only  reports of the executive summary alone (one page)\n"
            "  --export LIST also write finite-element decks: nastran (model.bdf),\n"
            "                calculix (model.inp), comma-separated\n"
            "  --jobs N      threads for multistart runs, samples, study variants and\n"
            "                Pareto points (default: the online CPUs, here %d); the\n"
            "                results are the same for every N\n"
            "  --help        this text\n"
            "  --version     print the version\n\n"
            "exit status: 0 done, 1 bad input, 2 usage, 3 optimisation ended infeasible,\n"
            "4 numerical failure, 5 results not written (an I/O failure: a full disk, ...),\n"
            "130 study interrupted\n", vibopt_default_jobs());
}

/* --jobs N: a whole number >= 1 (0 or junk is a usage error). */
static int parse_jobs(const char *v, int *jobs)
{
    char *end = NULL;
    long n = v && *v ? strtol(v, &end, 10) : 0;
    if (!v || !*v || *end || n < 1 || n > 1024) {
        fprintf(stderr, "vibopt: --jobs needs a whole number of threads from 1 to 1024, got "
                        "'%s'\n", v ? v : "");
        return EXIT_USAGE;
    }
    *jobs = (int)n;
    return 0;
}

/* The reproducibility line of the reports: the command as typed, less what cannot change
 * a result (--jobs N; vibopt-mpi is named vibopt, whose outputs it reproduces), so that the
 * reports too are the same for every thread and rank count. */
static void record_command(int argc, char **argv, cli_opts *o)
{
    for (int i = 0; i < argc; i++) {
        if (i > 0 && !strcmp(argv[i], "--jobs")) {
            i++;
            continue;
        }
        if (i > 0 && !strncmp(argv[i], "--jobs=", 7))
            continue;
        char name[1024];
        snprintf(name, sizeof name, "%s", argv[i]);
        size_t len = strlen(name);
        if (i == 0 && o->dist && len > 4 && !strcmp(name + len - 4, "-mpi"))
            name[len - 4] = '\0';
        size_t used = strlen(o->cmdline);
        int q = strchr(name, ' ') != NULL;
        snprintf(o->cmdline + used, sizeof o->cmdline - used, "%s%s%s%s", used ? " " : "",
                 q ? "'" : "", name, q ? "'" : "");
    }
}

/* o->dist is set by the caller (the MPI build) before. */
static int parse_args(int argc, char **argv, cli_opts *o)
{
    o->files = calloc((size_t)argc, sizeof *o->files);
    if (!o->files)
        return EXIT_NUMERIC;
    o->jobs = vibopt_default_jobs();
    record_command(argc, argv, o);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "--jobs") || !strncmp(a, "--jobs=", 7)) {
            int rc = parse_jobs(a[6] == '=' ? a + 7 : (i + 1 < argc ? argv[++i] : NULL),
                                &o->jobs);
            if (rc)
                return rc;
            o->jobs_given = 1;
        } else if (!strcmp(a, "--check"))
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
        else if (!strcmp(a, "--sensitivity"))
            o->sensitivity = 1;
        else if (!strcmp(a, "--summary-only"))
            o->summary_only = 1;
        else if (!strcmp(a, "--export") || !strncmp(a, "--export=", 9)) {
            const char *v = a[8] == '=' ? a + 9 : (i + 1 < argc ? argv[++i] : NULL);
            char msg[256];
            if (!v) {
                fprintf(stderr, "vibopt: --export needs a list of formats (%s)\n",
                        vibopt_export_known());
                return EXIT_USAGE;
            }
            if (vibopt_export_parse_list(v, &o->export_formats, msg, sizeof msg) != VIBOPT_OK) {
                fprintf(stderr, "vibopt: --export: %s\n", msg);
                return EXIT_USAGE;
            }
        }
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

/* The exit status of a library status (VIBOPT_EIO: writing the results failed). */
static int exit_code(vibopt_status st)
{
    switch (st) {
    case VIBOPT_OK: return EXIT_DONE;
    case VIBOPT_EINPUT: return EXIT_INPUT;
    case VIBOPT_EARG: return EXIT_USAGE;
    case VIBOPT_EIO: return EXIT_IO;
    case VIBOPT_EINFEASIBLE: return EXIT_INFEASIBLE;
    case VIBOPT_ENOMEM:
    case VIBOPT_ESINGULAR:
    case VIBOPT_ENUMERIC:
    case VIBOPT_EINTERRUPTED: return EXIT_NUMERIC;
    }
    return EXIT_NUMERIC;
}

/* Reading the problem file: a file that cannot be read is bad input, like one that is
 * not a valid problem. */
static int load_exit_code(vibopt_status st)
{
    return st == VIBOPT_EIO ? EXIT_INPUT : exit_code(st);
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
                            &study_stop, o->jobs, o->dist};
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
#ifdef VIBOPT_MPI
    cli_mpi_guard(s, sdir); /* a rank killed: the others say what --resume keeps */
#endif
    vibopt_status st = vibopt_study_run(s);
#ifdef VIBOPT_MPI
    cli_mpi_guard(NULL, NULL);
#endif
    sigaction(SIGINT, &old, NULL);
    if (st != VIBOPT_OK)
        fprintf(stderr, "vibopt: study: %s\n", vibopt_study_errmsg(s));
    if (!o->quiet) {
        FILE *say = o->json ? stderr : stdout; /* as print_run: stdout is JSON only */
        fputc('\n', say);
        vibopt_study_fprint(vibopt_study_get(s), p, say);
        fprintf(say, "Study: %s/study.html\n", sdir);
    }
    vibopt_study_free(s);
    return st == VIBOPT_EINTERRUPTED ? EXIT_INTERRUPTED : exit_code(st);
}

/* The console summary, --json and the "Results:/Report:" lines of a written run. */
static void print_run(const cli_opts *o, const vibopt_run *run, const char *dir)
{
    /* with --json, stdout carries only JSON so that scripts can parse it */
    FILE *say = o->json ? stderr : stdout;
    if (!o->quiet)
        vibopt_summary_fprint(run, say);
    if (o->json)
        vibopt_results_fprint(run, stdout);
    if (!o->quiet)
        fprintf(say, "\nResults: %s/results.json\nReport: %s/report.html\n", dir, dir);
}

/* The exit status of a failed run: a results directory that may not be used is a usage
 * error of --out (refused before anything is computed), a file that could not be written an
 * I/O failure; what else fails once both analyses have ended (the run exists) is a failed
 * output (out of memory, a non-finite value), a numerical-failure exit. */
static int failure_code(vibopt_status st, const vibopt_pipeline *h)
{
    if (st == VIBOPT_EARG || st == VIBOPT_EIO)
        return exit_code(st);
    return vibopt_pipeline_get(h) ? EXIT_NUMERIC : exit_code(st);
}

/* 1 on the rank that speaks (every run without MPI; rank 0 of an MPI run): the others
 * compute the same and print only their own failures. */
static int speaks(const cli_opts *o) { return !(o->dist && o->dist->rank > 0); }

/* After a written run: the study (when the file has one), then what the run ended with. */
static int finish(const cli_opts *o, const vibopt_problem *p, const vibopt_pipeline *h,
                  vibopt_status st)
{
    int rc = EXIT_DONE;
    print_run(o, vibopt_pipeline_get(h), vibopt_pipeline_dir(h));
    if (vibopt_problem_has_study(p) && !o->analyze)
        rc = run_study(o, p, vibopt_pipeline_dir(h));
    if (rc == EXIT_DONE && vibopt_pipeline_interrupted(h) && speaks(o))
        fprintf(stderr, "vibopt: %s: interrupted; the results hold the best design found so far\n",
                vibopt_problem_name(p));
    if (rc == EXIT_DONE && st == VIBOPT_EINFEASIBLE) {
        if (speaks(o))
            fprintf(stderr, "vibopt: %s\n", vibopt_pipeline_errmsg(h));
        rc = EXIT_INFEASIBLE;
    }
    return rc;
}

/* Optimise (unless --analyze), analyse and write p's results, then print them. */
static int run_problem(const cli_opts *o, const vibopt_problem *p)
{
    vibopt_pipeline_cfg cfg = {0};
    cfg.dir = o->out ? o->out : "results"; /* --out DIR itself for one file, else DIR/NAME */
    cfg.subdir = o->out && o->nfiles == 1 ? NULL : vibopt_problem_name(p);
    cfg.command_line = o->cmdline;
    cfg.analyze_only = o->analyze;
    cfg.no_plots = o->no_plots;
    cfg.sensitivity = o->sensitivity;
    cfg.export_formats = o->export_formats;
    cfg.summary_only = o->summary_only;
    cfg.stage_output = 1;
    cfg.keep_study = o->resume;
    cfg.jobs = o->jobs;
    cfg.dist = o->dist;
    if (vibopt_problem_has_design(p) && !o->analyze && !o->quiet && isatty(fileno(stderr))) {
        cfg.progress = progress;
        cfg.progress_user = (void *)vibopt_problem_name(p);
    }
    vibopt_pipeline *h = vibopt_pipeline_create(p, &cfg);
    if (!h) {
        fprintf(stderr, "vibopt: out of memory\n");
        return EXIT_NUMERIC;
    }
    running_pipeline = h;
    void (*old)(int) = signal(SIGINT, on_sigint);
    vibopt_status st = vibopt_pipeline_run(h);
    signal(SIGINT, old);
    running_pipeline = NULL;
    if (cfg.progress)
        fputc('\n', stderr);
    for (size_t i = 0; speaks(o) && i < vibopt_pipeline_warning_count(h); i++)
        fprintf(stderr, "vibopt: warning: %s: %s\n", vibopt_problem_name(p),
                vibopt_pipeline_warning(h, i));
    int rc;
    if (st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE) {
        rc = finish(o, p, h, st);
    } else {
        fprintf(stderr, "vibopt: %s\n", vibopt_pipeline_errmsg(h));
        rc = failure_code(st, h);
    }
    vibopt_pipeline_free(h);
    return rc;
}

/* --check also validates what only the optimiser knows (the algorithm name). */
static int check(const cli_opts *o, vibopt_problem *p)
{
    vibopt_pipeline *h = vibopt_pipeline_create(p, NULL);
    vibopt_status st = h ? vibopt_pipeline_check(h) : VIBOPT_ENOMEM;
    if (st != VIBOPT_OK)
        fprintf(stderr, "vibopt: %s\n", h ? vibopt_pipeline_errmsg(h) : "out of memory");
    vibopt_pipeline_free(h);
    if (st != VIBOPT_OK)
        return exit_code(st);
    if (!o->quiet)
        vibopt_problem_describe(p, stdout);
    return EXIT_DONE;
}

/* FNV-1a of the file's bytes (0 when unreadable): enough to tell two copies apart. */
static unsigned long long file_hash(const char *path)
{
    FILE *f = fopen(path, "rb");
    unsigned long long h = 14695981039346656037ull;
    int c;
    if (!f)
        return 0;
    while ((c = getc(f)) != EOF)
        h = (h ^ (unsigned char)c) * 1099511628211ull;
    fclose(f);
    return h;
}

/* An MPI run: every rank must have loaded the same file, or every rank stops with the
 * message of the lowest rank that could not (a node without the shared filesystem, a
 * copy that differs): no rank goes on alone to wait for the others forever. */
static vibopt_status ranks_agree(const cli_opts *o, const char *path, vibopt_status st,
                                 char *msg, size_t cap)
{
    const vibopt_distributor *d = o->dist;
    size_t n = (size_t)d->size;
    double *rows = calloc(2 * n, sizeof *rows);
    if (!rows)
        return VIBOPT_ENOMEM;
    unsigned long long h = file_hash(path);
    rows[2 * (size_t)d->rank] = (double)(h >> 32); /* two exact 32-bit halves */
    rows[2 * (size_t)d->rank + 1] = (double)(h & 0xffffffffull);
    int bad = d->allgather(d->ctx, rows, n, 2);
    if (!bad && st == VIBOPT_OK && (rows[0] != rows[2 * (size_t)d->rank] ||
                                    rows[1] != rows[2 * (size_t)d->rank + 1])) {
        st = VIBOPT_EINPUT;
        snprintf(msg, cap, "%s: this rank's copy is not rank 0's: every rank must read the "
                 "same file (on a cluster, from a shared filesystem)", path);
    }
    free(rows);
    char text[1024];
    snprintf(text, sizeof text, "rank %d: %.990s", d->rank, msg);
    size_t key = st == VIBOPT_OK ? (size_t)-1 : (size_t)d->rank;
    int s = (int)st;
    if (bad || d->agree(d->ctx, &key, &s, text, sizeof text) != 0) {
        snprintf(msg, cap, "MPI: the ranks could not compare their problem files");
        return VIBOPT_EIO;
    }
    if (key == (size_t)-1)
        return VIBOPT_OK;
    snprintf(msg, cap, "%.1000s", text);
    return (vibopt_status)s;
}

static int run_file(const cli_opts *o, const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    if (!p) {
        fprintf(stderr, "vibopt: out of memory\n");
        return EXIT_NUMERIC;
    }
    vibopt_status st = vibopt_problem_load(p, path);
    char msg[1024];
    snprintf(msg, sizeof msg, "%s", st == VIBOPT_OK ? "" : vibopt_errmsg(p));
    if (o->dist && o->dist->size > 1)
        st = ranks_agree(o, path, st, msg, sizeof msg);
    int rc;
    for (size_t i = 0; st == VIBOPT_OK && speaks(o) && i < vibopt_problem_warning_count(p); i++)
        fprintf(stderr, "vibopt: warning: %s\n", vibopt_problem_warning(p, i));
    if (st != VIBOPT_OK) {
        fprintf(stderr, "vibopt: %s\n", msg);
        rc = load_exit_code(st);
    } else if (o->check) {
        rc = check(o, p);
    } else {
        rc = run_problem(o, p);
    }
    vibopt_problem_free(p);
    return rc;
}

/* The command; o->dist already set in an MPI run. */
static int run_command(int argc, char **argv, cli_opts *o, int local_ranks)
{
    int rc = parse_args(argc, argv, o);
    if (rc != 0)
        return rc < 0 ? EXIT_DONE : rc;
    if (!o->jobs_given && local_ranks > 1) /* ranks sharing a node share its CPUs */
        o->jobs = o->jobs / local_ranks > 1 ? o->jobs / local_ranks : 1;
    if (o->dist && o->dist->rank > 0) { /* rank 0 speaks; the others only report failures */
        o->quiet = 1;
        o->json = 0;
    }
    for (int i = 0; i < o->nfiles; i++) {
        int r = run_file(o, o->files[i]);
        if (r > rc)
            rc = r;
    }
    return rc;
}

int main(int argc, char **argv)
{
    cli_opts o;
    int local = 1;
    memset(&o, 0, sizeof o);
#ifdef VIBOPT_MPI
    vibopt_distributor dist;
    char msg[512];
    if (cli_mpi_start(&argc, &argv, &dist, &local, msg, sizeof msg) != 0) {
        fprintf(stderr, "vibopt: %s\n", msg);
        return EXIT_NUMERIC;
    }
    o.dist = &dist;
#endif
    int rc = run_command(argc, argv, &o, local);
    free(o.files);
#ifdef VIBOPT_MPI
    cli_mpi_end();
#endif
    return rc;
}
