/* test_problem_text.c: every model quantity by key (vibopt_problem_get / _set), key edits
 * by text (set_text, add, remove) and the problem written back out as a file
 * (vibopt_problem_text, vibopt_problem_write), through the public headers only. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>
#include "vibopt.h"

#define ENGINE "../problems/engine.problem"
#define PENDULUM "../problems/fwd-pendulum.problem"
#define ROBUST "../problems/engine-robust.problem"
#define ATTACH "problems/attach-sdof.problem"
#define FULL "problems/full.problem"
#define MAXKEYS 512
#define MAXMODES 64

static vibopt_problem *load(const char *path)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load(p, path) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

static vibopt_problem *load_text(const char *text, const char *name)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    if (vibopt_problem_load_string(p, text, strlen(text), name) != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    return p;
}

/* p written out and read back (as the file at name would be). */
static vibopt_problem *reload(const vibopt_problem *p, const char *name)
{
    char *t = vibopt_problem_text(p);
    if (!t)
        fail_msg("%s", vibopt_errmsg(p));
    vibopt_problem *q = load_text(t, name);
    vibopt_free(t);
    return q;
}

/* Every numeric key the problem has (items by name), into keys[]; returns the count. */
typedef struct keylist {
    size_t n;
    char key[MAXKEYS][128];
} keylist;

static void add_key(keylist *k, const char *fmt, const char *item, const char *what)
{
    assert_true(k->n < MAXKEYS);
    snprintf(k->key[k->n++], sizeof k->key[0], fmt, item, what);
}

static void keys_of(const vibopt_problem *p, keylist *k)
{
    static const char *const body[] = {"mass", "cog", "inertia"};
    static const char *const mount[] = {"position", "orientation", "stiffness", "damping",
                                        "loss_factor", "travel", "rotational_stiffness",
                                        "rotational_damping", "attachment.stiffness",
                                        "attachment.damping"};
    static const char *const load[] = {"force", "moment", "crank_torque"};
    static const char *const tol[] = {"stiffness", "mass", "inertia", "position",
                                      "orientation", "cog"};
    k->n = 0;
    add_key(k, "%sgravity%s", "", "");
    for (size_t i = 0; i < vibopt_problem_count(p, VIBOPT_BODIES); i++)
        for (size_t j = 0; j < 3; j++)
            add_key(k, "bodies[%s].%s", vibopt_problem_item_name(p, VIBOPT_BODIES, i), body[j]);
    for (size_t i = 0; i < vibopt_problem_count(p, VIBOPT_MOUNTS); i++)
        for (size_t j = 0; j < 10; j++)
            add_key(k, "mounts[%s].%s", vibopt_problem_item_name(p, VIBOPT_MOUNTS, i), mount[j]);
    for (size_t i = 0; i < vibopt_problem_count(p, VIBOPT_LOADS); i++)
        for (size_t j = 0; j < 3; j++)
            add_key(k, "loads[%s].%s", vibopt_problem_item_name(p, VIBOPT_LOADS, i), load[j]);
    for (size_t j = 0; j < 6; j++)
        add_key(k, "tolerances%s.%s", "", tol[j]);
}

/* Every numeric key of p and q: the same status and the same bits. */
static void assert_same_values(const vibopt_problem *p, const vibopt_problem *q)
{
    keylist *k = malloc(sizeof *k);
    assert_non_null(k);
    keys_of(p, k);
    for (size_t i = 0; i < k->n; i++) {
        double a[9], b[9];
        size_t na = 0, nb = 0;
        vibopt_status sa = vibopt_problem_get(p, k->key[i], a, 9, &na);
        vibopt_status sb = vibopt_problem_get(q, k->key[i], b, 9, &nb);
        if (sa != sb || na != nb || memcmp(a, b, na * sizeof *a))
            fail_msg("%s: status %d/%d, %zu/%zu values, first %.17g/%.17g", k->key[i], sa, sb,
                     na, nb, na ? a[0] : 0, nb ? b[0] : 0);
    }
    free(k);
}

static size_t modes_of(const vibopt_problem *p, double *f)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_MODES), VIBOPT_OK);
    if (vibopt_analysis_run(a, p) != VIBOPT_OK)
        fail_msg("%s", vibopt_analysis_errmsg(a));
    const vibopt_modes *m = vibopt_analysis_modes(a);
    size_t n = m->n < MAXMODES ? m->n : MAXMODES;
    memcpy(f, m->freq_hz, n * sizeof *f);
    vibopt_analysis_free(a);
    return n;
}

static void assert_same_modes(const vibopt_problem *p, const vibopt_problem *q, double rtol)
{
    double a[MAXMODES], b[MAXMODES];
    size_t na = modes_of(p, a), nb = modes_of(q, b);
    assert_int_equal(na, nb);
    for (size_t i = 0; i < na; i++)
        if (!(fabs(a[i] - b[i]) <= rtol * fabs(a[i])) && !(rtol == 0 && a[i] == b[i]))
            fail_msg("mode %zu: %.17g Hz, %.17g Hz", i + 1, a[i], b[i]);
}

/* A valid new value of key (scaled or shifted), 0 when the key is left alone. */
static int perturb(const char *key, double *v, size_t n)
{
    int shift = strstr(key, "position") || strstr(key, "orientation") || strstr(key, ".cog");
    int any = 0;
    if (strstr(key, "tolerances."))
        shift = 0;
    for (size_t i = 0; i < n; i++) {
        if (shift)
            v[i] += strstr(key, "orientation") ? 0.0123 : 0.00321;
        else
            v[i] *= 1.0625 + 0.01 * (double)i / 7;
        any |= shift || v[i] != 0;
    }
    if (strstr(key, ".inertia") && !strstr(key, "tolerances")) /* symmetric, scaled alike */
        for (size_t i = 0; i < 9; i++)
            v[i] = v[i] / (1.0625 + 0.01 * (double)i / 7) * 1.0625;
    return any;
}

/* For each numeric key: get, set a new value, get it back to the bit; the text read back
 * holds every value to the bit, and the modes to 1e-12. Keys refused with a reason (a link's
 * bushing, a dynamic mount's loss factor) must say so. */
static void round_trip_every_key(vibopt_problem *p, const char *name)
{
    keylist *k = malloc(sizeof *k);
    assert_non_null(k);
    keys_of(p, k);
    size_t set = 0;
    for (size_t i = 0; i < k->n; i++) {
        double v[9], w[9];
        size_t n = 0, m = 0;
        if (vibopt_problem_get(p, k->key[i], v, 9, &n) != VIBOPT_OK)
            continue;
        if (!perturb(k->key[i], v, n))
            continue;
        vibopt_status st = vibopt_problem_set(p, k->key[i], v, n);
        if (st != VIBOPT_OK) {
            const char *e = vibopt_errmsg(p);
            if (!strstr(e, k->key[i]) || !(strstr(e, "link") || strstr(e, "dynamic rates")))
                fail_msg("%s: %s", k->key[i], e);
            continue;
        }
        assert_int_equal(vibopt_problem_get(p, k->key[i], w, 9, &m), VIBOPT_OK);
        assert_int_equal(m, n);
        if (memcmp(v, w, n * sizeof *v))
            fail_msg("%s: set %.17g, got %.17g", k->key[i], v[0], w[0]);
        set++;
    }
    assert_true(set > 5);
    vibopt_problem *q = reload(p, name);
    assert_same_values(p, q);
    assert_same_modes(p, q, 1e-12);
    vibopt_problem_free(q);
    free(k);
}

static void every_key_should_round_trip_through_the_text(void **state)
{
    (void)state;
    /* engine and engine-robust without their design: a position moved alone would leave the
     * mirror links of their variables in disagreement, which no file can say */
    vibopt_problem *p = load(ENGINE);
    assert_int_equal(vibopt_problem_set_text(p, "design", "~"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_has_design(p), 0);
    round_trip_every_key(p, ENGINE);
    vibopt_problem_free(p);
    p = load(ROBUST);
    assert_int_equal(vibopt_problem_set_text(p, "robust", "~"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_set_text(p, "design", "~"), VIBOPT_OK);
    round_trip_every_key(p, ROBUST);
    vibopt_problem_free(p);
    p = load(PENDULUM); /* curves, dynamic forms, rotational rates, a link, crank torques */
    round_trip_every_key(p, PENDULUM);
    vibopt_problem_free(p);
    p = load(ATTACH); /* attachments */
    round_trip_every_key(p, ATTACH);
    vibopt_problem_free(p);
}

static void get_should_give_si_values_and_counts(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    double v[9];
    size_t n = 99;
    assert_int_equal(vibopt_problem_get(p, "mounts[front-left].stiffness", v, 9, &n),
                     VIBOPT_OK);
    assert_int_equal(n, 3);
    assert_true(v[0] == 150e3 && v[1] == 150e3 && v[2] == 300e3);
    assert_int_equal(vibopt_problem_get(p, "mounts[1].position", v, 2, &n), VIBOPT_OK);
    assert_int_equal(n, 3); /* two written, three there */
    assert_true(v[0] == 0.22 && v[1] == -0.18);
    assert_int_equal(vibopt_problem_get(p, "mounts[front-left].travel", NULL, 0, &n), VIBOPT_OK);
    assert_int_equal(n, 6);
    assert_int_equal(vibopt_problem_get(p, "load_cases[weight].force", v, 9, &n), VIBOPT_OK);
    assert_int_equal(vibopt_problem_get(p, "bodies[engine].inertia", v, 9, &n), VIBOPT_OK);
    assert_int_equal(n, 9);
    assert_true(v[0] == 45 && v[4] == 80 && v[8] == 110);
    /* structured keys are text; unknown ones are refused by name */
    assert_int_equal(vibopt_problem_get(p, "mounts[front-left].curves", v, 9, &n), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "vibopt_problem_get_text"));
    assert_int_equal(vibopt_problem_get(p, "mounts[nowhere].stiffness", v, 9, &n), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "mounts[nowhere].stiffness"));
    assert_int_equal(vibopt_problem_get(p, "tolerances.mass", v, 9, &n), VIBOPT_EARG);
    assert_int_equal(vibopt_problem_get(p, "mounts[front-left].attachment.stiffness", v, 9, &n),
                     VIBOPT_EARG);
    char *t = vibopt_problem_get_text(p, "mounts[front-left].stiffness");
    assert_non_null(t);
    assert_string_equal(t, "[150, 150, 300]");
    vibopt_free(t);
    assert_null(vibopt_problem_get_text(p, "mounts[front-left].nothing"));
    vibopt_problem_free(p);
}

/* A refused value: EARG, the key in the message, the problem as it was (text and values). */
static void expect_refused(vibopt_problem *p, const char *key, const double *v, size_t n,
                           const char *words)
{
    char *before = vibopt_problem_text(p);
    assert_non_null(before);
    assert_int_equal(vibopt_problem_set(p, key, v, n), VIBOPT_EARG);
    const char *e = vibopt_errmsg(p);
    if (!strstr(e, key) || !strstr(e, words))
        fail_msg("message '%s' lacks '%s' or '%s'", e, key, words);
    char *after = vibopt_problem_text(p);
    assert_non_null(after);
    assert_string_equal(before, after);
    vibopt_free(before);
    vibopt_free(after);
}

static void set_should_check_values_as_the_file_does(void **state)
{
    (void)state;
    vibopt_problem *p = load(PENDULUM);
    const char *k = "mounts[engine-hydromount].stiffness";
    expect_refused(p, k, (double[]){-1, 2e5, 3e5}, 3, ">= 0");
    expect_refused(p, k, (double[]){NAN, 2e5, 3e5}, 3, "finite");
    expect_refused(p, k, (double[]){INFINITY, 2e5, 3e5}, 3, "finite");
    expect_refused(p, k, (double[]){1e14, 2e5, 3e5}, 3, "N/m");   /* plausibility limit */
    expect_refused(p, k, (double[]){1e5, 2e5, 0}, 3, "curve");   /* w has a curve */
    expect_refused(p, k, (double[]){1e5, 2e5}, 2, "expected 3 numbers");
    expect_refused(p, "bodies[powertrain].mass", (double[]){-168}, 1, "> 0");
    expect_refused(p, "bodies[powertrain].inertia", (double[]){1, 0, 0, 0, 1, 0, 0, 0, 5}, 9,
                   "triangle");
    expect_refused(p, "bodies[powertrain].inertia", (double[]){1, 2, 0, 0, 1, 0, 0, 0, 1}, 9,
                   "symmetric");
    expect_refused(p, "mounts[engine-hydromount].loss_factor", (double[]){0.2}, 1,
                   "dynamic rates");
    expect_refused(p, "mounts[engine-hydromount].travel", (double[]){-1e-2, 0, -1e-2, 1e-2,
                   1e-2, 1e-2}, 6, "lo < 0 < hi");
    expect_refused(p, "mounts[torque-rod.from].position", (double[]){0, 0, 0}, 3, "link");
    expect_refused(p, "bodies[torque-rod].mass", (double[]){2}, 1, "link");
    expect_refused(p, "gravity", (double[]){0, 0, 0}, 3, "zero");
    expect_refused(p, "mounts[engine-hydromount].position", (double[]){2e3, 0, 0}, 3, "m");
    vibopt_problem_free(p);
}

/* The text of a file with one edit (from -> to), as a file the test writes beside it. */
static vibopt_problem *load_edited(const char *path, const char *from, const char *to)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 17], out[1 << 17];
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    char *at = strstr(buf, from);
    assert_non_null(at);
    snprintf(out, sizeof out, "%.*s%s%s", (int)(at - buf), buf, to, at + strlen(from));
    return load_text(out, path);
}

static void set_text_should_change_the_model_as_the_file_does(void **state)
{
    (void)state;
    static const struct {
        const char *key, *yaml, *from, *to;
    } edits[] = {
        {"mounts[transmission-mount].dynamic", "{ratio: 1.5, loss_factor: 0.2}",
         "dynamic: {ratio: 1.25, loss_factor: 0.1}", "dynamic: {ratio: 1.5, loss_factor: 0.2}"},
        {"links[torque-rod].bushings.to.curves.u", "{snubber: {gap: [-0.1, 8], rate: 3500}}",
         "u: {snubber: {gap: [-6, 8], rate: 3000}}", "u: {snubber: {gap: [-0.1, 8], rate: 3500}}"},
    };
    for (size_t i = 0; i < sizeof edits / sizeof edits[0]; i++) {
        vibopt_problem *p = load(PENDULUM);
        double before[MAXMODES], after[MAXMODES];
        size_t n = modes_of(p, before);
        assert_int_equal(vibopt_problem_set_text(p, edits[i].key, edits[i].yaml), VIBOPT_OK);
        assert_string_equal(vibopt_errmsg(p), "");
        vibopt_problem *q = load_edited(PENDULUM, edits[i].from, edits[i].to);
        assert_same_modes(p, q, 0);
        assert_int_equal(modes_of(p, after), n);
        int moved = 0;
        for (size_t j = 0; j < n; j++)
            moved |= after[j] != before[j];
        if (!moved)
            fail_msg("%s: the modes did not move", edits[i].key);
        vibopt_problem_free(q);
        vibopt_problem_free(p);
    }
}

/* A link's bushing is the mount NAME.from / NAME.to to the numeric keys: the text keys take
 * that name (and its index) too, editing links[NAME].bushings.from|to of the file. */
static void a_bushing_should_be_edited_by_its_mount_name(void **state)
{
    (void)state;
    static const char *const keys[] = {"mounts[torque-rod.to].rotational_stiffness",
                                       "mounts[3].rotational_stiffness"};
    for (size_t i = 0; i < 2; i++) {
        vibopt_problem *p = load(PENDULUM);
        assert_int_equal(vibopt_problem_find(p, VIBOPT_MOUNTS, "torque-rod.to"), 3);
        if (vibopt_problem_set_text(p, keys[i], "[12 N*m/deg, 15 N*m/deg, 16 N*m/deg]") !=
            VIBOPT_OK)
            fail_msg("%s: %s", keys[i], vibopt_errmsg(p));
        double k[3];
        size_t n = 0;
        assert_int_equal(vibopt_problem_get(p, "mounts[torque-rod.to].rotational_stiffness", k,
                                            3, &n), VIBOPT_OK);
        assert_int_equal(n, 3);
        assert_true(fabs(k[2] / (16 * 180 / 3.14159265358979323846) - 1) < 1e-12);
        char *t = vibopt_problem_get_text(p, keys[i]);
        if (!t)
            fail_msg("%s", vibopt_errmsg(p));
        assert_string_equal(t, "[12 N*m/deg, 15 N*m/deg, 16 N*m/deg]");
        vibopt_free(t);
        t = vibopt_problem_get_text(p, "links[torque-rod].bushings.to.rotational_stiffness");
        assert_non_null(t);
        assert_string_equal(t, "[12 N*m/deg, 15 N*m/deg, 16 N*m/deg]");
        vibopt_free(t);
        vibopt_problem_free(p);
    }
}

/* load_cases[..] names the load cases in the text keys too, as in the numeric ones. */
static void load_cases_should_name_the_loads_in_text_keys(void **state)
{
    (void)state;
    vibopt_problem *p = load(PENDULUM);
    if (vibopt_problem_set_text(p, "load_cases[braking-1g].force", "[1700 N, 0, 0]") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    double f[3];
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(p, "loads[braking-1g].force", f, 3, &n), VIBOPT_OK);
    assert_true(f[0] == 1700 && f[1] == 0);
    char *t = vibopt_problem_get_text(p, "load_cases[braking-1g].force");
    if (!t)
        fail_msg("%s", vibopt_errmsg(p));
    assert_string_equal(t, "[1700 N, 0, 0]");
    vibopt_free(t);
    vibopt_problem_free(p);
}

/* An item whose name is a number names itself before the index names another: the numeric
 * keys take mounts[1] as the mount called "1" (the first here), and so must the text written
 * from them, get_text and set_text (they took the list's item 1, the mount called "0"). */
static void a_numeric_name_should_name_its_own_item_in_the_text(void **state)
{
    (void)state;
    static const char *const text =
        "vibopt: 1\nname: digits\n"
        "bodies:\n  - {name: b, mass: 1000 kg, cog: [0, 0, 0],\n"
        "     inertia: {Ixx: 10, Iyy: 20, Izz: 30, Ixy: 0, Ixz: 0, Iyz: 0}}\n"
        "mounts:\n"
        "  - {name: '1', body: b, position: [1, 2, 0], stiffness: [10000, 20000, 30000]}\n"
        "  - {name: '0', body: b, position: [1, -2, 0], stiffness: [10000, 20000, 30000]}\n"
        "  - {name: m3, body: b, position: [-1, 2, 0], stiffness: [10000, 20000, 30000]}\n"
        "  - {name: m4, body: b, position: [-1, -2, 0], stiffness: [10000, 20000, 30000]}\n";
    vibopt_problem *p = load_text(text, "digits.problem");
    const double k[3] = {11000, 22000, 33000};
    assert_int_equal(vibopt_problem_set(p, "mounts[1].stiffness", k, 3), VIBOPT_OK);
    assert_int_equal(vibopt_problem_find(p, VIBOPT_MOUNTS, "1"), 0);
    char *t = vibopt_problem_get_text(p, "mounts[1].stiffness");
    if (!t)
        fail_msg("%s", vibopt_errmsg(p));
    assert_string_equal(t, "[11000 N/m, 22000 N/m, 33000 N/m]");
    vibopt_free(t);
    /* the text re-read: the mount called "1" has the rates set, "0" kept its own */
    char *all = vibopt_problem_text(p);
    assert_non_null(all);
    vibopt_problem *q = load_text(all, "digits.problem");
    vibopt_free(all);
    double v[3];
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(q, "mounts[1].stiffness", v, 3, &n), VIBOPT_OK);
    assert_true(v[0] == 11000 && v[1] == 22000 && v[2] == 33000);
    assert_int_equal(vibopt_problem_get(q, "mounts[0].stiffness", v, 3, &n), VIBOPT_OK);
    assert_true(v[0] == 10000 && v[1] == 20000 && v[2] == 30000);
    vibopt_problem_free(q);
    /* set_text names the same item */
    if (vibopt_problem_set_text(p, "mounts[0].damping", "[5, 6, 7]") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    assert_int_equal(vibopt_problem_get(p, "mounts[1].damping", v, 3, &n), VIBOPT_OK);
    assert_true(v[0] == 0 && v[1] == 0 && v[2] == 0);
    assert_int_equal(vibopt_problem_get(p, "mounts[0].damping", v, 3, &n), VIBOPT_OK);
    assert_true(v[0] == 5 && v[1] == 6 && v[2] == 7);
    vibopt_problem_free(p);
}

/* vibopt_problem_set writes a body's inertia back as inertia_tensor; setting the moments by
 * text afterwards replaces it (the reader takes one of the two), and the tensor likewise. */
static void an_inertia_text_should_replace_the_tensor_set_before(void **state)
{
    (void)state;
    vibopt_problem *p = load(PENDULUM);
    double J[9];
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(p, "bodies[powertrain].inertia", J, 9, &n), VIBOPT_OK);
    J[0] *= 1.1;
    assert_int_equal(vibopt_problem_set(p, "bodies[powertrain].inertia", J, 9), VIBOPT_OK);
    if (vibopt_problem_set_text(p, "bodies[powertrain].inertia",
                                "{Ixx: 14, Iyy: 8.1, Izz: 12.4, Ixy: 0.82, Ixz: -1.9, Iyz: 0.61}")
        != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    assert_int_equal(vibopt_problem_get(p, "bodies[powertrain].inertia", J, 9, &n), VIBOPT_OK);
    assert_true(J[0] == 14 && J[1] == -0.82);
    char *t = vibopt_problem_get_text(p, "bodies[powertrain].inertia_tensor");
    assert_null(t); /* the moments alone */
    if (vibopt_problem_set_text(p, "bodies[powertrain].inertia_tensor",
                                "[[15, 0, 0], [0, 9, 0], [0, 0, 13]]") != VIBOPT_OK)
        fail_msg("%s", vibopt_errmsg(p));
    assert_int_equal(vibopt_problem_get(p, "bodies[powertrain].inertia", J, 9, &n), VIBOPT_OK);
    assert_true(J[0] == 15 && J[1] == 0 && J[4] == 9);
    assert_null(vibopt_problem_get_text(p, "bodies[powertrain].inertia"));
    vibopt_problem_free(p);
}

/* An alias in an edited value: one to an anchor of the file is what it stands for; one
 * without its anchor, or inside its own, is the value's error (was "out of memory") */
static void an_edit_with_an_alias_should_resolve_or_say_why(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    char *before = vibopt_problem_text(p);
    assert_non_null(before);
    static const char *const bad[] = {"*nowhere", "[*nowhere, 1, 2]", "&a [1, *a, 3]"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        assert_int_equal(vibopt_problem_set_text(p, "mounts[front-left].damping", bad[i]),
                         VIBOPT_EARG);
        const char *e = vibopt_errmsg(p);
        if (strncmp(e, "mounts[front-left].damping: an alias", 36))
            fail_msg("%s: %s", bad[i], e);
    }
    assert_int_equal(vibopt_problem_add(p, VIBOPT_MOUNTS, "{name: m5, body: engine, "
                                        "position: *nowhere, stiffness: [1, 2, 3]}"),
                     VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "mounts: an alias"));
    char *after = vibopt_problem_text(p);
    assert_non_null(after);
    assert_string_equal(before, after);
    /* an anchor and its alias both in the value */
    assert_int_equal(vibopt_problem_set_text(p, "mounts[front-left].damping",
                                             "[&d 0.4, *d, 0.8]"), VIBOPT_OK);
    double d[3];
    size_t n = 0;
    assert_int_equal(vibopt_problem_get(p, "mounts[front-left].damping", d, 3, &n), VIBOPT_OK);
    assert_int_equal(n, 3);
    assert_true(d[0] == d[1] && d[0] > 0 && d[2] == 2 * d[0]);
    vibopt_free(before);
    vibopt_free(after);
    vibopt_problem_free(p);
}

static void a_bad_edit_should_leave_the_problem_unchanged(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE);
    char *before = vibopt_problem_text(p);
    assert_non_null(before);
    /* a bad value: the reader's FILE:LINE:COLUMN: key: message */
    assert_int_equal(vibopt_problem_set_text(p, "mounts[front-left].damping", "[1, -2, 3]"),
                     VIBOPT_EINPUT);
    const char *e = vibopt_errmsg(p);
    if (strncmp(e, ENGINE ":", strlen(ENGINE) + 1) || !strstr(e, "mounts[0].damping[1]: "))
        fail_msg("%s", e);
    /* a bad mapping added */
    assert_int_equal(vibopt_problem_add(p, VIBOPT_MOUNTS, "{name: m5, body: engine, "
                                        "position: [0, 0, 0], stiffness: [1, 2]}"),
                     VIBOPT_EINPUT);
    int line = 0, col = 0;
    e = vibopt_errmsg(p);
    if (sscanf(e + strlen(ENGINE), ":%d:%d:", &line, &col) != 2 || line < 1 || col < 1 ||
        !strstr(e, "mounts[4].stiffness"))
        fail_msg("%s", e);
    assert_int_equal(vibopt_problem_add(p, VIBOPT_MOUNTS, "[1, 2]"), VIBOPT_EARG);
    assert_int_equal(vibopt_problem_add(p, VIBOPT_SHOCKS, "{name: s}"), VIBOPT_EARG);
    assert_int_equal(vibopt_problem_set_text(p, "mounts[front-left].damping", "[1, 2"),
                     VIBOPT_EARG);
    assert_int_equal(vibopt_problem_remove(p, VIBOPT_MOUNTS, "front-centre"), VIBOPT_EARG);
    assert_non_null(strstr(vibopt_errmsg(p), "front-centre"));
    /* removing a mount a design variable names is the reader's refusal */
    assert_int_equal(vibopt_problem_remove(p, VIBOPT_MOUNTS, "front-left"), VIBOPT_EINPUT);
    char *after = vibopt_problem_text(p);
    assert_non_null(after);
    assert_string_equal(before, after);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_MOUNTS), 4);
    vibopt_free(before);
    vibopt_free(after);
    vibopt_problem_free(p);
}

static void add_then_remove_should_give_the_modes_back(void **state)
{
    (void)state;
    vibopt_problem *p = load(ENGINE), *o = load(ENGINE);
    assert_int_equal(vibopt_problem_add(p, VIBOPT_MOUNTS, "{name: m5, body: engine, position: "
                                        "[0, 0, -100], stiffness: [100, 100, 200]}"),
                     VIBOPT_OK);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_MOUNTS), 5);
    double v[3];
    size_t n;
    assert_int_equal(vibopt_problem_get(p, "mounts[m5].stiffness", v, 3, &n), VIBOPT_OK);
    assert_true(v[2] == 200e3); /* the file's units: N/mm */
    double a[MAXMODES], b[MAXMODES];
    modes_of(p, a);
    modes_of(o, b);
    assert_true(a[0] != b[0]);
    assert_int_equal(vibopt_problem_add(p, VIBOPT_LOADS, "{name: push, body: engine, "
                                        "force: [100 N, 0, 0]}"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_add(p, VIBOPT_BODIES, "{name: box, mass: 10 kg, cog: "
                                        "[0, 0, 500], inertia: {Ixx: 1, Iyy: 1, Izz: 1}}"),
                     VIBOPT_OK);
    assert_int_equal(vibopt_problem_add(p, VIBOPT_MOUNTS, "{name: m6, body: box, to: engine, "
                                        "position: [0, 0, 500], stiffness: [100, 100, 200]}"),
                     VIBOPT_OK);
    assert_int_equal(vibopt_problem_dofs(p), 12);
    assert_int_equal(vibopt_problem_remove(p, VIBOPT_MOUNTS, "m6"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_remove(p, VIBOPT_BODIES, "box"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_remove(p, VIBOPT_LOADS, "push"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_remove(p, VIBOPT_MOUNTS, "m5"), VIBOPT_OK);
    assert_int_equal(vibopt_problem_count(p, VIBOPT_MOUNTS), 4);
    assert_same_modes(p, o, 0);
    assert_same_values(p, o);
    vibopt_problem_free(p);
    vibopt_problem_free(o);
}

/* A temporary directory for the files a test writes. */
static void temp_dir(char *dir, size_t len)
{
    snprintf(dir, len, "/tmp/test_problem_text.XXXXXX");
    assert_non_null(mkdtemp(dir));
}

static void write_then_load_should_give_the_same_problem(void **state)
{
    (void)state;
    char dir[64], path[128], link[128];
    temp_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/out.problem", dir);
    /* full.problem: two bodies, a catalogue, a shock table by a relative path */
    vibopt_problem *p = load(FULL);
    assert_int_equal(vibopt_problem_set(p, "mounts[0].damping", (double[]){1, 2, 3}, 3),
                     VIBOPT_OK);
    assert_int_equal(vibopt_problem_write(p, path), VIBOPT_OK);
    vibopt_problem *q = load(path); /* the table is found from the file's own directory */
    assert_same_values(p, q);
    assert_same_modes(p, q, 0);
    vibopt_problem_free(q);
    /* atomic, and never through a link planted at the name: the link is replaced */
    snprintf(link, sizeof link, "%s/target", dir);
    FILE *f = fopen(link, "w");
    assert_non_null(f);
    fputs("keep\n", f);
    fclose(f);
    assert_int_equal(unlink(path), 0);
    assert_int_equal(symlink(link, path), 0);
    assert_int_equal(vibopt_problem_write(p, path), VIBOPT_OK);
    struct stat st;
    assert_int_equal(lstat(path, &st), 0);
    assert_true(S_ISREG(st.st_mode));
    char buf[16] = "";
    f = fopen(link, "r");
    assert_non_null(fgets(buf, sizeof buf, f));
    fclose(f);
    assert_string_equal(buf, "keep\n");
    /* a directory that is not there: EIO naming the file */
    assert_int_equal(vibopt_problem_write(p, "/nonexistent-dir/x.problem"), VIBOPT_EIO);
    assert_non_null(strstr(vibopt_errmsg(p), "/nonexistent-dir/"));
    unlink(path), unlink(link), rmdir(dir);
    vibopt_problem_free(p);
}

/* An optimiser's design (a view of the problem) written as a file: the same values. */
static void an_optimum_should_be_written_as_a_file(void **state)
{
    (void)state;
    static const char *const files[] = {ENGINE, PENDULUM};
    for (size_t f = 0; f < 2; f++) {
        vibopt_problem *p = load(files[f]);
        vibopt_objective *o = vibopt_objective_create(p);
        assert_non_null(o);
        size_t nv = vibopt_objective_nvars(o);
        double x[16];
        for (size_t i = 0; i < nv; i++) { /* 3/8 of the way from min to max */
            double lo = vibopt_problem_variable_get(p, i), v[1];
            (void)v;
            x[i] = vibopt_objective_initial(o)[i];
            x[i] = x[i] * (i % 2 ? 1.07 : 0.95);
            (void)lo;
        }
        assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
        const vibopt_problem *d = vibopt_objective_design(o);
        vibopt_problem *q = reload(d, files[f]);
        assert_same_values(d, q);
        assert_same_modes(d, q, 1e-12);
        vibopt_problem *c = vibopt_problem_copy(d); /* a copy carries the text too */
        vibopt_problem *r = reload(c, files[f]);
        assert_same_values(q, r);
        vibopt_problem_free(r);
        vibopt_problem_free(c);
        vibopt_problem_free(q);
        vibopt_objective_free(o);
        vibopt_problem_free(p);
    }
    /* with a catalogue: the part chosen reaches the text */
    vibopt_problem *p = load(ENGINE);
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    vibopt_optimize_set_max_evaluations(h, 150);
    vibopt_optimize_set_starts(h, 1);
    vibopt_status st = vibopt_optimize_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    const vibopt_problem *d = vibopt_optimize_design(h);
    vibopt_problem *q = reload(d, ENGINE);
    assert_same_values(d, q);
    assert_same_modes(d, q, 1e-12);
    char *t = vibopt_problem_text(d);
    assert_non_null(strstr(t, "part: EM-"));
    vibopt_free(t);
    vibopt_problem_free(q);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* The named link of a stiffness.scale: both targets' rates scale, the factor reads 1 after
 * (the rates are then as written), and the text says so. */
static void a_scale_variable_should_scale_its_targets(void **state)
{
    (void)state;
    vibopt_problem *p = load(PENDULUM), *o = load(PENDULUM);
    size_t i = vibopt_problem_find(p, VIBOPT_VARIABLES, "upper-k");
    assert_int_equal(vibopt_problem_variable_set(p, i, 1.25), VIBOPT_OK);
    assert_true(vibopt_problem_variable_get(p, i) == 1.0);
    static const char *const keys[] = {"mounts[engine-hydromount].stiffness",
                                       "mounts[transmission-mount].stiffness",
                                       "mounts[torque-rod.to].stiffness"};
    for (size_t k = 0; k < 3; k++) {
        double a[3], b[3];
        size_t n;
        assert_int_equal(vibopt_problem_get(p, keys[k], a, 3, &n), VIBOPT_OK);
        assert_int_equal(vibopt_problem_get(o, keys[k], b, 3, &n), VIBOPT_OK);
        for (size_t j = 0; j < 3; j++)
            assert_true(a[j] == (k < 2 ? 1.25 : 1.0) * b[j]);
    }
    assert_int_equal(vibopt_problem_variable_set(p, i, 1.7), VIBOPT_EARG); /* max 1.6 */
    assert_int_equal(vibopt_problem_variable_set(p, 99, 1.0), VIBOPT_EARG);
    vibopt_problem *q = reload(p, PENDULUM);
    assert_same_values(p, q);
    assert_same_modes(p, q, 1e-12);
    vibopt_problem_free(q);
    vibopt_problem_free(o);
    vibopt_problem_free(p);
}

/* A mount moved alone away from the mirror partner a variable links it to: the text is
 * there, but no file is written that the reader would refuse. */
static void a_file_the_reader_refuses_should_not_be_written(void **state)
{
    (void)state;
    char dir[64], path[128];
    temp_dir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/broken.problem", dir);
    vibopt_problem *p = load(ENGINE);
    assert_int_equal(vibopt_problem_set(p, "mounts[front-left].position",
                                        (double[]){0.23, 0.18, -0.06}, 3), VIBOPT_OK);
    double v[3];
    size_t n;
    assert_int_equal(vibopt_problem_get(p, "mounts[front-right].position", v, 3, &n), VIBOPT_OK);
    assert_true(v[0] == 0.22); /* the partner stays */
    char *t = vibopt_problem_text(p);
    assert_non_null(strstr(t, "0.23000000000000001 m"));
    vibopt_free(t);
    assert_int_equal(vibopt_problem_write(p, path), VIBOPT_EINPUT);
    assert_non_null(strstr(vibopt_errmsg(p), "linked mounts disagree"));
    assert_int_equal(access(path, F_OK), -1);
    /* moved together, it is written */
    assert_int_equal(vibopt_problem_variable_set(p, 0, 0.23), VIBOPT_OK);
    assert_int_equal(vibopt_problem_write(p, path), VIBOPT_OK);
    vibopt_problem *q = load(path);
    assert_same_values(p, q);
    assert_true(vibopt_problem_variable_get(q, 0) == 0.23);
    vibopt_problem_free(q);
    unlink(path), rmdir(dir);
    vibopt_problem_free(p);
}

/* The optimiser swaps every mount's part SOFT (rates, damping, travel) for HARD (rates
 * only): the model keeps SOFT's damping and travel, and so must the file. */
static const char catalogue_problem[] =
    "vibopt: 1\n"
    "name: cat\n"
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"
    "bodies:\n"
    "  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 12, Izz: 14}}\n"
    "mounts:\n"
    "  - {name: m1, position: [200, 150, 0], part: SOFT}\n"
    "  - {name: m2, position: [200, -150, 0], part: SOFT}\n"
    "  - {name: m3, position: [-200, 150, 0], part: SOFT}\n"
    "  - {name: m4, position: [-200, -150, 0], part: SOFT}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.5, max: 8}\n"
    "  catalogue:\n"
    "    - {part: SOFT, stiffness: [50, 50, 100], damping: [0.3, 0.3, 0.6], travel: [9, 9, 6]}\n"
    "    - {part: HARD, stiffness: [400, 400, 800]}\n"
    "  objective:\n"
    "    frequency_placement: {weight: 1, avoid: [[1 Hz, 12 Hz]]}\n"
    "  constraints:\n"
    "    frequency: {min: 13 Hz}\n"
    "  optimizer: {max_evaluations: 100, starts: 1}\n";

static void a_part_chosen_should_reach_the_file(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(catalogue_problem, "cat.problem");
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    assert_int_equal(vibopt_optimize_run(h), VIBOPT_OK);
    const vibopt_problem *d = vibopt_optimize_design(h);
    char *t = vibopt_problem_text(d);
    assert_non_null(t);
    assert_non_null(strstr(t, "part: HARD"));
    assert_non_null(strstr(t, "damping: [300 N*s/m, 300 N*s/m, 600 N*s/m]"));
    vibopt_free(t);
    vibopt_problem *q = reload(d, "cat.problem");
    assert_same_values(d, q);
    assert_same_modes(d, q, 1e-12);
    vibopt_problem_free(q);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

/* The optimiser gives every mount part BRACKETED: its inertia-track hydro, rotational rates
 * and attachment (with its own damping and dynamic form). m1 and m2 write an attachment and
 * a dynamic: of their own, m3 and m4 a loss factor and no attachment; the part replaces all
 * of them in the model, and so must the file (it could not be written at all: no place for
 * the attachment's rates; and the mounts' own attachment stayed, forms and all). */
static const char bracket_problem[] =
    "vibopt: 1\n"
    "name: bracket\n"
    "units: {length: mm, stiffness: N/mm, damping: N*s/mm}\n"
    "bodies:\n"
    "  - {name: b, mass: 100 kg, cog: [0, 0, 0], inertia: {Ixx: 10, Iyy: 12, Izz: 14}}\n"
    "mounts:\n"
    "  - {name: m1, position: [200, 150, 0], stiffness: [60, 60, 120], dynamic: {ratio: 1.1},\n"
    "     attachment: {stiffness: [900, 900, 900], dynamic: {ratio: 1.6, loss_factor: 0.3}}}\n"
    "  - {name: m2, position: [200, -150, 0], stiffness: [60, 60, 120], dynamic: {ratio: 1.1},\n"
    "     attachment: {stiffness: [900, 900, 900], dynamic: {ratio: 1.6, loss_factor: 0.3}}}\n"
    "  - {name: m3, position: [-200, 150, 0], stiffness: [60, 60, 120], loss_factor: 0.05}\n"
    "  - {name: m4, position: [-200, -150, 0], stiffness: [60, 60, 120], loss_factor: 0.05}\n"
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "harmonics:\n"
    "  - {name: shake, body: b, force: [0, 0, 100 N], range: [2 Hz, 40 Hz], points: 9}\n"
    "design:\n"
    "  variables:\n"
    "    - {name: k, mounts: [m1, m2, m3, m4], param: stiffness.scale, min: 0.5, max: 4}\n"
    "  catalogue:\n"
    "    - part: BRACKETED\n"
    "      stiffness: [80, 80, 150]\n"
    "      dynamic: {w: {hydro: {track_frequency: 30 Hz, track_damping: 0.3,\n"
    "                            notch_frequency: 20 Hz, high_frequency_ratio: 2}},\n"
    "                u: {ratio: 1.2, loss_factor: 0.1}}\n"
    "      rotational_stiffness: [5 N*m/deg, 6 N*m/deg, 7 N*m/deg]\n"
    "      rotational_damping: [0.01, 0.02, 0.03]\n"
    "      attachment:\n"
    "        stiffness: [3000, 3000, 4000]\n"
    "        damping: [0.1, 0.1, 0.2]\n"
    "        dynamic: {ratio: 1.05, loss_factor: 0.02}\n"
    "  objective:\n"
    "    frequency_placement: {weight: 1, avoid: [[1 Hz, 12 Hz]]}\n"
    "  optimizer: {max_evaluations: 60, starts: 1}\n";

/* The first harmonic's transmitted forces of p at every grid point and axis into f. */
static size_t harmonic_forces(const vibopt_problem *p, double *f, size_t cap)
{
    vibopt_analysis *a = vibopt_analysis_create(p);
    assert_non_null(a);
    assert_int_equal(vibopt_analysis_select(a, VIBOPT_ANALYSIS_HARMONIC), VIBOPT_OK);
    if (vibopt_analysis_run(a, p) != VIBOPT_OK)
        fail_msg("%s", vibopt_analysis_errmsg(a));
    const vibopt_harmonic_result *r = vibopt_harmonic_get(vibopt_analysis_harmonic(a), 0);
    assert_true(r && r->valid);
    size_t n = r->npoints * 3 * r->nmounts;
    assert_true(n <= cap);
    memcpy(f, r->force, n * sizeof *f);
    vibopt_analysis_free(a);
    return n;
}

static void a_part_with_an_attachment_should_reach_the_file_whole(void **state)
{
    (void)state;
    vibopt_problem *p = load_text(bracket_problem, "bracket.problem");
    vibopt_optimizer *h = vibopt_optimize_create(p, NULL);
    assert_non_null(h);
    vibopt_status st = vibopt_optimize_run(h);
    assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
    const vibopt_problem *d = vibopt_optimize_design(h);
    char *t = vibopt_problem_text(d);
    if (!t)
        fail_msg("no text: %s", vibopt_errmsg(d));
    assert_non_null(strstr(t, "part: BRACKETED"));   /* the catalogue stage ran */
    assert_null(strstr(t, "1.6")); /* m1's and m2's own attachment form is gone */
    vibopt_free(t);
    vibopt_problem *q = reload(d, "bracket.problem");
    assert_same_values(d, q);      /* rates, rotational rates, attachment rates */
    assert_same_modes(d, q, 1e-12); /* the storage rates of both forms */
    enum { FMAX = 32 * 3 * 4 }; /* grid points (9 and the modes) x axes x mounts */
    static double fd[FMAX], fq[FMAX];   /* and their losses */
    size_t n = harmonic_forces(d, fd, FMAX);
    assert_int_equal(harmonic_forces(q, fq, FMAX), n);
    for (size_t i = 0; i < n; i++)
        if (!(fabs(fd[i] - fq[i]) <= 1e-12 * fabs(fd[i])))
            fail_msg("force %zu: %.17g N, read back %.17g N", i, fd[i], fq[i]);
    /* an attachment rate set on a mount that has its part's writes the part's attachment
     * there as the mount's own, with the new rates */
    vibopt_problem *e = vibopt_problem_copy(q);
    double kb[3] = {2.5e6, 2.6e6, 3.5e6};
    assert_int_equal(vibopt_problem_set(e, "mounts[m3].attachment.stiffness", kb, 3), VIBOPT_OK);
    vibopt_problem *g = reload(e, "bracket.problem");
    assert_same_values(e, g);
    assert_same_modes(e, g, 1e-12);
    n = harmonic_forces(e, fd, FMAX);
    harmonic_forces(g, fq, FMAX);
    for (size_t i = 0; i < n; i++)
        if (!(fabs(fd[i] - fq[i]) <= 1e-12 * fabs(fd[i])))
            fail_msg("edited: force %zu: %.17g N, read back %.17g N", i, fd[i], fq[i]);
    vibopt_problem_free(g);
    vibopt_problem_free(e);
    vibopt_problem_free(q);
    vibopt_optimize_free(h);
    vibopt_problem_free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(get_should_give_si_values_and_counts),
        cmocka_unit_test(every_key_should_round_trip_through_the_text),
        cmocka_unit_test(set_should_check_values_as_the_file_does),
        cmocka_unit_test(set_text_should_change_the_model_as_the_file_does),
        cmocka_unit_test(a_bad_edit_should_leave_the_problem_unchanged),
        cmocka_unit_test(a_bushing_should_be_edited_by_its_mount_name),
        cmocka_unit_test(an_inertia_text_should_replace_the_tensor_set_before),
        cmocka_unit_test(load_cases_should_name_the_loads_in_text_keys),
        cmocka_unit_test(a_numeric_name_should_name_its_own_item_in_the_text),
        cmocka_unit_test(an_edit_with_an_alias_should_resolve_or_say_why),
        cmocka_unit_test(add_then_remove_should_give_the_modes_back),
        cmocka_unit_test(write_then_load_should_give_the_same_problem),
        cmocka_unit_test(an_optimum_should_be_written_as_a_file),
        cmocka_unit_test(a_scale_variable_should_scale_its_targets),
        cmocka_unit_test(a_part_chosen_should_reach_the_file),
        cmocka_unit_test(a_part_with_an_attachment_should_reach_the_file_whole),
        cmocka_unit_test(a_file_the_reader_refuses_should_not_be_written),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
