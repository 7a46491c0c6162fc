/* main.c: the vibopt command, a thin shell over libvibopt. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "vibopt.h"

/* Exit statuses of spec section 5. */
enum { EXIT_DONE = 0, EXIT_INPUT = 1, EXIT_USAGE = 2, EXIT_INFEASIBLE = 3, EXIT_NUMERIC = 4 };

typedef struct cli_opts {
    int check, analyze, json, quiet;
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
            "  --help        this text\n"
            "  --version     print the version\n\n"
            "exit status: 0 done, 1 bad input, 2 usage, 3 optimisation ended infeasible,\n"
            "4 numerical failure\n");
}

static int parse_args(int argc, char **argv, cli_opts *o)
{
    memset(o, 0, sizeof *o);
    o->files = calloc((size_t)argc, sizeof *o->files);
    if (!o->files)
        return EXIT_NUMERIC;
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

/* Results directory of one problem. */
static void out_dir(const cli_opts *o, const vibopt_problem *p, char *buf, size_t len)
{
    if (o->out && o->nfiles == 1)
        snprintf(buf, len, "%s", o->out);
    else
        snprintf(buf, len, "%s/%s", o->out ? o->out : "results", vibopt_problem_name(p));
}

static int analyse(const cli_opts *o, vibopt_problem *p)
{
    char dir[4096], err[1024];
    vibopt_analysis *a = vibopt_analysis_create(p);
    if (!a) {
        fprintf(stderr, "vibopt: %s: out of memory or singular mass matrix\n",
                vibopt_problem_name(p));
        return EXIT_NUMERIC;
    }
    vibopt_status st = vibopt_analysis_run(a, p);
    if (st != VIBOPT_OK) {
        fprintf(stderr, "vibopt: %s: %s\n", vibopt_problem_name(p), vibopt_analysis_errmsg(a));
        vibopt_analysis_free(a);
        return exit_code(st);
    }
    for (size_t i = 0; i < vibopt_analysis_warning_count(a); i++)
        fprintf(stderr, "vibopt: warning: %s: %s\n", vibopt_problem_name(p),
                vibopt_analysis_warning(a, i));
    vibopt_run run = {p, p, a, NULL, NULL, 1};
    out_dir(o, p, dir, sizeof dir);
    st = vibopt_results_write(&run, dir, err, sizeof err);
    if (st == VIBOPT_OK)
        st = vibopt_analysis_write_csv(a, p, dir);
    if (st != VIBOPT_OK) {
        fprintf(stderr, "vibopt: %s\n", err);
        vibopt_analysis_free(a);
        return EXIT_NUMERIC;
    }
    /* with --json, stdout carries only JSON so that scripts can parse it */
    FILE *say = o->json ? stderr : stdout;
    if (!o->quiet)
        vibopt_summary_fprint(&run, say);
    if (o->json)
        vibopt_results_fprint(&run, stdout);
    if (!o->quiet)
        fprintf(say, "\nResults: %s/results.json\n", dir);
    vibopt_analysis_free(a);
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
        if (!o->quiet)
            vibopt_problem_describe(p, stdout);
        rc = EXIT_DONE;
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
