/* test_parse.c: the .problem reader: a full round trip in SI, JSON, examples, every bad file. */
#include <dirent.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>
#include "model/problem_impl.h"

#define PI 3.14159265358979323846
#define LBF (0.45359237 * 9.80665)

static void near(double got, double want, const char *what)
{
    double tol = 1e-12 * fmax(fabs(want), 1.0);
    if (!(fabs(got - want) <= tol))
        fail_msg("%s: got %.17g, want %.17g", what, got, want);
}

static void near3(const double *got, double a, double b, double c, const char *what)
{
    near(got[0], a, what);
    near(got[1], b, what);
    near(got[2], c, what);
}

static vibopt_problem *load_ok(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    vibopt_status st = vibopt_problem_load(p, path);
    if (st != VIBOPT_OK)
        fail_msg("%s: status %d: %s", path, (int)st, vibopt_errmsg(p));
    return p;
}

static size_t mount_index(const vibopt_problem *p, const char *name)
{
    for (size_t i = 0; i < p->nmounts; i++)
        if (strcmp(p->mounts[i].name, name) == 0)
            return i;
    fail_msg("no mount %s", name);
    return 0;
}

static void check_full_model(const vibopt_problem *p)
{
    assert_string_equal(p->name, "full-test");
    near3(p->gravity, 0, 0, -9.81, "gravity");
    assert_int_equal(p->nbodies, 2);
    const vo_body *e = &p->bodies[0], *s = &p->bodies[1];
    assert_string_equal(e->name, "engine");
    near(e->mass, 551.2 * 0.45359237, "mass lb");
    near3(e->cog, 0.010, -0.020, 0.350, "cog mm");
    const double J[9] = {14.5, -0.6, 1.2, -0.6, 22.0, -0.4, 1.2, -0.4, 19.5};
    for (int i = 0; i < 9; i++)
        near(e->J[i], J[i], "engine J");
    near(s->mass, 40, "subframe mass");
    near(s->J[1], -0.1, "tensor J01");
    near(s->J[3], -0.1, "tensor J10");
    near(s->J[8], 4.5, "tensor kg*mm^2");
    assert_true(e->loc.line == 7 && e->loc.col == 5);

    assert_int_equal(p->nmounts, 6);
    const vo_mount *fl = &p->mounts[mount_index(p, "front-left")];
    assert_int_equal(fl->body, 0);
    assert_int_equal(fl->to, 1);
    near3(fl->pos, 0.22, 0.18, -0.06, "position mm");
    near3(fl->orient, 0, 0, PI / 4, "orientation deg");
    near3(fl->k, 150e3, 150e3, 300e3, "stiffness N/mm");
    near3(fl->c, 300, 300, 600, "damping N*s/mm");
    near(fl->eta, 0.1, "loss factor");
    assert_true(fl->has_travel);
    near3(fl->travel, 0.009, 0.009, 0.006, "travel");
    assert_null(fl->part);

    const vo_mount *fr = &p->mounts[mount_index(p, "front-right")];
    assert_string_equal(fr->part, "EM-150");
    assert_ptr_equal(fr->part, p->design.parts[0].name);
    near3(fr->k, 150e3, 160e3, 300e3, "stiffness from part");
    near3(fr->c, 300, 300, 600, "damping from part");
    assert_true(fr->has_travel);
    near3(fr->travel, 0.009, 0.009, 0.006, "travel from part");

    const vo_mount *r = &p->mounts[mount_index(p, "rear")];
    near3(r->pos, -0.3, 0, 0.1, "position mixed units");
    near3(r->orient, 0.1, 2 * PI / 180, 0, "orientation rad/deg");
    near3(r->k, 2e6, 850 * LBF / 0.0254, 1e5, "stiffness mixed units");
    assert_false(r->has_travel);
    near3(r->c, 0, 0, 0, "default damping");

    const vo_mount *b1 = &p->mounts[mount_index(p, "bush-1")];
    assert_int_equal(b1->body, 1);
    assert_true(b1->to == VO_GROUND);
    near3(b1->k, 1e6, 8e5, 0, "zero stiffness on one axis");
    assert_true(p->mounts[mount_index(p, "bush-2")].to == VO_GROUND);
}

static void check_full_analyses(const vibopt_problem *p)
{
    assert_int_equal(p->nloads, 2);
    assert_true(p->loads[0].gravity);
    assert_true(p->loads[0].body == VO_NONE);
    assert_false(p->loads[1].gravity);
    assert_int_equal(p->loads[1].body, 0);
    near3(p->loads[1].moment, 0, 320, 0, "moment");
    near3(p->loads[1].force, 10e3, 0, -5 * LBF, "force");
    assert_true(p->loads[1].has_at);
    near3(p->loads[1].at, 0, 0, 0.35, "at");

    assert_int_equal(p->nshocks, 3);
    const vo_shock *sh = &p->shocks[0];
    assert_int_equal(sh->pulse, VO_PULSE_HALF_SINE);
    near(sh->peak, 98.0665, "peak g");
    near(sh->duration, 0.01, "duration ms");
    near3(sh->dir, 0, 0.6, 0.8, "normalised direction");
    assert_int_equal(sh->input_force, 0);
    near(sh->t_end, 1, "t_end");
    near(sh->dt, 5e-4, "step");
    assert_int_equal(p->shocks[1].pulse, VO_PULSE_SAWTOOTH);
    assert_int_equal(p->shocks[1].input_force, 1);
    near3(p->shocks[1].dir, -1, 0, 0, "axis -x");
    near(p->shocks[1].duration, 0.2, "bare seconds");
    near(p->shocks[1].t_end, 0, "t_end default");
    const vo_shock *tb = &p->shocks[2];
    assert_int_equal(tb->pulse, VO_PULSE_TABLE);
    assert_string_equal(tb->file, "problems/pulse.csv");
    assert_int_equal(tb->ntable, 4);
    near(tb->table_t[1], 0.0015, "table t ms");
    near(tb->table_a[1], 2.5 * 9.80665, "table a g");
    near(tb->table_a[2], -4 * 9.80665, "table a negative");
    near(tb->peak, 4 * 9.80665, "table peak");
    near(tb->duration, 0.006, "table duration");

    assert_int_equal(p->nharmonics, 2);
    const vo_harmonic *h = &p->harmonics[0];
    assert_int_equal(h->kind, VO_HARM_UNBALANCE);
    near(h->unbalance[0], 0.2533, "unbalance start");
    near(h->unbalance[1], 0.002533, "unbalance end g*mm");
    near3(h->dir, 0, 1, 0, "axis y");
    assert_true(h->has_at);
    near(h->range[0], 0.5, "range Hz");
    near(h->range[1], 15, "range Hz");
    assert_int_equal(h->points, 300);
    const vo_harmonic *f = &p->harmonics[1];
    assert_int_equal(f->kind, VO_HARM_FORCE);
    assert_int_equal(f->body, 1);
    near3(f->force, 0, 0, 100, "harmonic force");
    near(f->range[0], 1, "range rpm default");
    near(f->range[1], 100, "range rpm default");
    assert_int_equal(f->points, 200);
}

static void check_full_engine(const vibopt_problem *p)
{
    const vo_engine *e = &p->engine;
    assert_true(e->present);
    assert_int_equal(e->cylinders, 4);
    assert_int_equal(e->strokes, 4);
    near3(e->crank_axis, 0, 1, 0, "crank axis");
    assert_true(e->has_idle && e->has_cruise);
    near(e->idle[0], 12.5, "idle rpm");
    near(e->idle[1], 850.0 / 60, "idle rpm");
    near(e->cruise[0], 2000.0 / 60, "cruise rpm");
    near(e->cruise[1], 50, "cruise Hz");
    assert_int_equal(e->norders, 3);
    near(e->orders[0], 2, "firing order");
    near(e->orders[2], 0.5, "half order");
    near(e->margin, 0.12, "margin");
    assert_int_equal(e->navoid, 2);
    near(e->avoid[0], 20, "avoid");
    near(e->avoid[3], 32, "objective avoid appended");
}

static void check_full_variables(const vo_design *d)
{
    assert_int_equal(d->nvars, 4);
    const vo_variable *v = &d->vars[0];
    assert_string_equal(v->name, "front-y");
    assert_int_equal(v->param, VO_PARAM_POS_Y);
    assert_int_equal(v->nmounts, 2);
    near(v->signs[0], 1, "sign");
    near(v->signs[1], -1, "sign");
    near(v->min, 0.15, "min");
    near(v->max, 0.25, "max");
    near(v->initial, 0.18, "initial");
    assert_int_equal(d->vars[1].param, VO_PARAM_K_U);
    assert_int_equal(d->vars[1].nmounts, 1);
    near(d->vars[1].min, 1e6, "min N/mm");
    near(d->vars[1].max, 3e6, "max kN/mm");
    near(d->vars[1].initial, 2e6, "initial stiffness");
    assert_int_equal(d->vars[2].param, VO_PARAM_K_SCALE);
    near(d->vars[2].initial, 1, "scale initial");
    near(d->vars[2].max, 2, "scale max");
    assert_int_equal(d->vars[3].param, VO_PARAM_ORI_B);
    near(d->vars[3].min, -10 * PI / 180, "angle min deg");
    near(d->vars[3].initial, 2 * PI / 180, "angle initial");
    assert_int_equal(d->nparts, 2);
    assert_true(d->parts[0].has_damping && d->parts[0].has_travel);
    assert_false(d->parts[1].has_damping || d->parts[1].has_travel);
    near3(d->parts[1].k, 3e5, 3e5, 6e5, "part stiffness default unit");
}

static void check_full_design(const vibopt_problem *p)
{
    const vo_design *d = &p->design;
    assert_true(d->present);
    check_full_variables(d);
    for (int t = 0; t < VIBOPT_NTERMS; t++)
        assert_true(d->terms[t].enabled);
    const vo_term *dec = &d->terms[VIBOPT_TERM_DECOUPLING];
    assert_int_equal(dec->ndofs, 3);
    assert_int_equal(dec->dofs[0], 2);
    assert_int_equal(dec->dofs[1], 3);
    assert_int_equal(dec->dofs[2], 11);
    near(d->terms[VIBOPT_TERM_CENTER_OF_STIFFNESS].weight, 0.2, "weight");
    assert_int_equal(d->terms[VIBOPT_TERM_TILT].load, 0);
    assert_int_equal(d->terms[VIBOPT_TERM_SHOCK_DEFLECTION].shock, 0);
    assert_int_equal(d->terms[VIBOPT_TERM_TRANSMISSIBILITY].harmonic, 1);
    near(d->terms[VIBOPT_TERM_TRANSMISSIBILITY].weight, 1, "default weight");
    near(d->terms[VIBOPT_TERM_TRA_ALIGNMENT].weight, 0.5, "scalar weight");
    assert_int_equal(d->terms[VIBOPT_TERM_ISOLATION].harmonic, 0);
    near(d->terms[VIBOPT_TERM_ISOLATION].weight, 0.3, "isolation weight");
    const vo_constraint *c = d->cons;
    /* one constraint of each of the first five kinds, stored in kind order */
    assert_int_equal(d->ncons, VIBOPT_CONS_SHOCK_DEFLECTION + 1);
    for (int k = 0; k <= VIBOPT_CONS_SHOCK_DEFLECTION; k++)
        assert_int_equal(c[k].kind, k);
    assert_true(c[VIBOPT_CONS_FREQUENCY].has_min && c[VIBOPT_CONS_FREQUENCY].has_max);
    near(c[VIBOPT_CONS_FREQUENCY].min, 5, "CPM");
    near(c[VIBOPT_CONS_FREQUENCY].max, 18, "Hz");
    near(c[VIBOPT_CONS_DECOUPLING].min, 0.85, "percent");
    assert_int_equal(c[VIBOPT_CONS_DECOUPLING].ndofs, 2);
    near(c[VIBOPT_CONS_STATIC_DEFLECTION].max, 0.005, "static max");
    assert_int_equal(c[VIBOPT_CONS_TILT].load, 0);
    near(c[VIBOPT_CONS_TILT].max, 0.5 * PI / 180, "tilt max");
    near(c[VIBOPT_CONS_SHOCK_DEFLECTION].max, 1, "100%");
    assert_string_equal(d->opt.algorithm, "LN_COBYLA");
    assert_int_equal(d->opt.max_evaluations, 5000);
    assert_int_equal(d->opt.starts, 16);
    assert_int_equal(d->opt.seed, 7);
    near(d->opt.xtol_rel, 1e-5, "xtol");
    near(d->opt.ftol_rel, 1e-8, "ftol");
    near(d->opt.max_time, 2.5, "max_time ms");
}

static void parse_should_read_every_key_of_the_full_problem_in_si(void **state)
{
    (void)state;
    vibopt_problem *p = load_ok("problems/full.problem");
    assert_string_equal(vibopt_errmsg(p), "");
    check_full_model(p);
    check_full_analyses(p);
    check_full_engine(p);
    check_full_design(p);
    assert_int_equal(vibopt_problem_has_design(p), 1);
    vibopt_problem_free(p);
}

static void parse_should_read_json_with_defaults(void **state)
{
    (void)state;
    vibopt_problem *p = load_ok("problems/minimal.json");
    assert_string_equal(vibopt_problem_name(p), "minimal");
    near(p->bodies[0].mass, 12.5, "mass");
    near(p->bodies[0].J[4], 0.5, "Iyy");
    near(p->bodies[0].J[1], 0, "default product");
    assert_int_equal(p->mounts[0].body, 0); /* the only body */
    assert_true(p->mounts[0].to == VO_GROUND);
    near3(p->mounts[0].pos, 0.1, 0, 0, "position string with unit");
    near3(p->mounts[0].k, 1.5e5, 1e5, 2e5, "stiffness");
    near(p->mounts[1].orient[2], PI / 2, "angle default deg");
    near3(p->gravity, 0, 0, -9.80665, "default gravity");
    assert_false(p->design.present);
    assert_false(p->engine.present);
    assert_string_equal(p->design.opt.algorithm, "auto");
    assert_int_equal(p->design.opt.max_evaluations, 20000);
    assert_int_equal(p->design.opt.seed, 1);
    vibopt_problem_free(p);
}

static void parse_should_read_the_example_problems(void **state)
{
    (void)state;
    vibopt_problem *p = load_ok("../problems/prism.problem");
    assert_string_equal(p->name, "prism");
    near(p->bodies[0].mass, 1000, "prism mass");
    near(p->bodies[0].J[0], 10, "Ixx");
    near(p->bodies[0].J[8], 30, "Izz (triangle equality allowed)");
    assert_int_equal(p->nmounts, 4);
    near3(p->mounts[3].pos, -1, -2, 0, "spring 4");
    near3(p->mounts[3].k, 1e4, 2e4, 3e4, "springs");
    assert_int_equal(p->nloads, 1);
    vibopt_problem_free(p);

    p = load_ok("../problems/engine-subframe.problem");
    assert_int_equal(p->nbodies, 2);
    assert_int_equal(p->nmounts, 7);
    assert_int_equal(p->mounts[0].to, 1);
    assert_true(p->mounts[6].to == VO_GROUND);
    assert_int_equal(p->nshocks, 1);
    assert_int_equal(p->nharmonics, 1);
    vibopt_problem_free(p);

    if (access("../problems/engine.problem", R_OK) == 0) {
        p = load_ok("../problems/engine.problem");
        vibopt_problem_free(p);
    }
}

/* The "# expect: ..." first line of a bad file. */
static int read_expect(const char *path, char *out, size_t len)
{
    char line[512];
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    int ok = fgets(line, sizeof line, f) != NULL && strncmp(line, "# expect: ", 10) == 0;
    fclose(f);
    if (!ok)
        return 0;
    line[strcspn(line, "\r\n")] = '\0';
    snprintf(out, len, "%s", line + 10);
    return 1;
}

/* message starts with "path:LINE:COL:" with LINE, COL > 0 */
static int has_location(const char *msg, const char *path)
{
    size_t n = strlen(path);
    long line, col;
    char *end;
    if (strncmp(msg, path, n) != 0 || msg[n] != ':')
        return 0;
    line = strtol(msg + n + 1, &end, 10);
    if (end == msg + n + 1 || *end != ':' || line <= 0)
        return 0;
    const char *c = end + 1;
    col = strtol(c, &end, 10);
    return end != c && *end == ':' && col > 0;
}

static int check_bad_file(const char *name)
{
    char path[512], expect[512];
    snprintf(path, sizeof path, "bad/%s", name);
    if (!read_expect(path, expect, sizeof expect)) {
        print_error("%s: first line must be '# expect: <text>'\n", path);
        return 1;
    }
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load(p, path);
    const char *msg = vibopt_errmsg(p);
    int bad = 0;
    if (st != VIBOPT_EINPUT && st != VIBOPT_EIO) {
        print_error("%s: expected VIBOPT_EINPUT, got status %d (%s)\n", path, (int)st, msg);
        bad = 1;
    } else if (!has_location(msg, path)) {
        print_error("%s: message lacks '%s:LINE:COL:': %s\n", path, path, msg);
        bad = 1;
    } else if (!strstr(msg, expect)) {
        print_error("%s: message lacks '%s': %s\n", path, expect, msg);
        bad = 1;
    }
    vibopt_problem_free(p);
    return bad;
}

static void parse_should_reject_every_bad_file_with_its_message(void **state)
{
    (void)state;
    DIR *dir = opendir("bad");
    struct dirent *de;
    size_t count = 0, failures = 0;
    assert_non_null(dir);
    while ((de = readdir(dir)) != NULL) {
        size_t n = strlen(de->d_name);
        if (n < 9 || strcmp(de->d_name + n - 8, ".problem") != 0)
            continue;
        count++;
        failures += (size_t)check_bad_file(de->d_name);
    }
    closedir(dir);
    if (failures)
        fail_msg("%zu of %zu bad files misbehaved", failures, count);
    assert_true(count >= 40);
}

static void parse_should_report_an_unreadable_file_as_eio(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "bad/no-such-file.problem"), VIBOPT_EIO);
    assert_string_equal(vibopt_errmsg(p),
                        "bad/no-such-file.problem: cannot read: No such file or directory");
    vibopt_problem_free(p);
    p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "bad"), VIBOPT_EIO);
    assert_non_null(strstr(vibopt_errmsg(p), "cannot read"));
    vibopt_problem_free(p);
}

static void parse_should_refuse_files_over_16_mib(void **state)
{
    char path[64];
    (void)state;
    snprintf(path, sizeof path, "/tmp/vibopt-test-big-%ld.problem", (long)getpid());
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fseek(f, (16L << 20) + 10, SEEK_SET), 0);
    fputc('\n', f);
    fclose(f);
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, path), VIBOPT_EINPUT);
    assert_non_null(strstr(vibopt_errmsg(p), "too large"));
    vibopt_problem_free(p);
    remove(path);
}

static const char small[] = "vibopt: 1\n"
                            "bodies: [{name: b, mass: 2, cog: [0, 0, 0],\n"
                            "          inertia: {Ixx: 1, Iyy: 1, Izz: 1}}]\n"
                            "mounts: [{name: m, position: [0, 0, 0], stiffness: [1, 2, 3]}]\n"
                            "shocks: [{name: s, pulse: table, file: pulse.csv, direction: z}]\n";

static void parse_should_load_from_memory_relative_to_the_file_name(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, small, strlen(small), "problems/mem.problem");
    if (st != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    assert_string_equal(p->name, "mem");
    assert_string_equal(p->shocks[0].file, "problems/pulse.csv");
    assert_int_equal(p->shocks[0].ntable, 4);
    /* loading into a used problem is refused */
    assert_int_equal(vibopt_problem_load_string(p, small, strlen(small), "x.problem"),
                     VIBOPT_EARG);
    vibopt_problem_free(p);
}

static void parse_should_locate_syntax_errors(void **state)
{
    (void)state;
    static const char text[] = "vibopt: 1\nbodies:\n  - name: b\n    mass: [1, 2\n";
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "mem.problem"),
                     VIBOPT_EINPUT);
    assert_true(has_location(vibopt_errmsg(p), "mem.problem"));
    assert_non_null(strstr(vibopt_errmsg(p), "YAML syntax error"));
    vibopt_problem_free(p);
}

static void parse_should_point_at_the_offending_value(void **state)
{
    (void)state;
    static const char text[] = "vibopt: 1\n"
                               "bodies:\n"
                               "  - name: engine\n"
                               "    mass: -250 kg\n";
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "neg.problem"),
                     VIBOPT_EINPUT);
    assert_string_equal(vibopt_errmsg(p),
                        "neg.problem:4:11: bodies[0].mass: must be positive, got -250 kg");
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(parse_should_read_every_key_of_the_full_problem_in_si),
        cmocka_unit_test(parse_should_read_json_with_defaults),
        cmocka_unit_test(parse_should_read_the_example_problems),
        cmocka_unit_test(parse_should_reject_every_bad_file_with_its_message),
        cmocka_unit_test(parse_should_report_an_unreadable_file_as_eio),
        cmocka_unit_test(parse_should_refuse_files_over_16_mib),
        cmocka_unit_test(parse_should_load_from_memory_relative_to_the_file_name),
        cmocka_unit_test(parse_should_locate_syntax_errors),
        cmocka_unit_test(parse_should_point_at_the_offending_value),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
