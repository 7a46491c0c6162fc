/* test_links.c: links (torque rods, contract 10.5) against the same rods written as bodies
 * and mounts by hand, and the reader's errors on them. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>
#include "vibopt/problem.h"
#include "vibopt/assemble.h"
#include "vibopt/static.h"
#include "vibopt/modal.h"
#include "vibopt/harmonic.h"
#include "vibopt/objective.h"
#include "model/problem_impl.h"

static vibopt_problem *load_text(const char *text)
{
    vibopt_problem *p = vibopt_problem_create();
    assert_non_null(p);
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "links.problem");
    if (st != VIBOPT_OK)
        fail_msg("status %d: %s\n%s", (int)st, vibopt_errmsg(p), text);
    return p;
}

static void near(double got, double want, double rtol, double atol, const char *what)
{
    if (!(fabs(got - want) <= atol + rtol * fabs(want)))
        fail_msg("%s: got %.17g, want %.17g", what, got, want);
}

/* The model around the links: a powertrain and a subframe (SI). */
static const char head[] =
    "vibopt: 1\n"
    "bodies:\n"
    "  - {name: pt, mass: 150, cog: [0.01, -0.02, 0.03],\n"
    "     inertia: {Ixx: 10.5, Iyy: 8.2, Izz: 12.1, Ixy: 0.4, Ixz: -0.9, Iyz: 0.3}}\n"
    "  - {name: sub, mass: 35, cog: [-0.2, 0, -0.35], inertia: {Ixx: 2.1, Iyy: 1.4, Izz: 3.0}}\n";
static const char mounts[] =
    "mounts:\n"
    "  - {name: m1, body: pt, position: [0.1, 0.3, 0.15], stiffness: [2e5, 1.5e5, 2.5e5],\n"
    "     damping: [100, 100, 300]}\n"
    "  - {name: m2, body: pt, position: [-0.05, -0.35, 0.14], stiffness: [1.8e5, 1.4e5, 2.2e5],\n"
    "     damping: [100, 100, 300], orientation: [-20 deg, 0, 0]}\n"
    "  - {name: s1, body: sub, position: [0.1, 0.4, -0.4], stiffness: [6e5, 6e5, 9e5]}\n"
    "  - {name: s2, body: sub, position: [0.1, -0.4, -0.4], stiffness: [6e5, 6e5, 9e5]}\n"
    "  - {name: s3, body: sub, position: [-0.5, 0, -0.4], stiffness: [6e5, 6e5, 9e5]}\n";
static const char tail[] =
    "loads:\n"
    "  - {name: weight, gravity: true}\n"
    "  - {name: drive, gravity: true, body: pt, moment: [40, -300, 25], force: [200, 0, 0]}\n"
    "harmonics:\n"
    "  - {name: shake, body: pt, force: [30, 10, 50], moment: [4, -3, 2], range: [3 Hz, 300 Hz],\n"
    "     points: 40}\n";

/* The two links: a rod from the powertrain to ground (default inertia) and one from the
 * powertrain to the subframe (inertia given); bushings with curves, damping, rotational. */
static const char links[] =
    "links:\n"
    "  - name: rod\n"
    "    from: {body: pt, position: [-0.3, 0.05, -0.25]}\n"
    "    to: {body: ground, position: [-0.48, 0.06, -0.29]}\n"
    "    mass: 1.3 kg\n"
    "    bushings:\n"
    "      from: {stiffness: [8e5, 6e4, 6e4], damping: [200, 20, 20],\n"
    "             rotational_stiffness: [20, 5, 5], rotational_damping: [0.01, 0, 0]}\n"
    "      to: {stiffness: [1.2e6, 9e4, 9e4], curves: {u: {snubber: {gap: [-0.004, 0.003],\n"
    "           rate: 5e6}}}, rotational_stiffness: [0, 4, 6]}\n"
    "  - name: lower\n"
    "    from: {body: pt, position: [0.2, -0.1, -0.2]}\n"
    "    to: {body: sub, position: [0.25, -0.05, -0.38]}\n"
    "    mass: 0.9\n"
    "    inertia: {Ixx: 0.003, Iyy: 0.0031, Izz: 0.0007}\n"
    "    bushings:\n"
    "      from: {stiffness: [5e5, 5e4, 5e4], rotational_stiffness: [15, 3, 3]}\n"
    "      to: {stiffness: [5e5, 5e4, 5e4], damping: [80, 8, 8]}\n";

/* The same written by hand: u along the rod by b = -asin(e_z), c = atan2(e_y, e_x); the
 * rod's inertia I_t (1 - e e^T) + I_r e e^T. */
typedef struct hand_link {
    const char *name, *from_body, *to_body;
    double a[3], b[3], mass;
    int default_inertia;
    const char *inertia, *from_props, *to_props;
} hand_link;

static const hand_link hand[2] = {
    {"rod", "pt", "ground", {-0.3, 0.05, -0.25}, {-0.48, 0.06, -0.29}, 1.3, 1, NULL,
     "stiffness: [8e5, 6e4, 6e4], damping: [200, 20, 20], rotational_stiffness: [20, 5, 5], "
     "rotational_damping: [0.01, 0, 0]",
     "stiffness: [1.2e6, 9e4, 9e4], curves: {u: {snubber: {gap: [-0.004, 0.003], rate: 5e6}}}, "
     "rotational_stiffness: [0, 4, 6]"},
    {"lower", "pt", "sub", {0.2, -0.1, -0.2}, {0.25, -0.05, -0.38}, 0.9, 0,
     "inertia: {Ixx: 0.003, Iyy: 0.0031, Izz: 0.0007}",
     "stiffness: [5e5, 5e4, 5e4], rotational_stiffness: [15, 3, 3]",
     "stiffness: [5e5, 5e4, 5e4], damping: [80, 8, 8]"},
};

static size_t put(char *buf, size_t at, size_t len, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int w = vsnprintf(buf + at, len - at, fmt, ap);
    va_end(ap);
    assert_true(w >= 0 && (size_t)w < len - at);
    return at + (size_t)w;
}

static char *hand_text(void)
{
    size_t len = 16384, at = 0;
    char *t = malloc(len);
    at = put(t, at, len, "%s", head);
    for (int i = 0; i < 2; i++) {
        const hand_link *h = &hand[i];
        double e[3], L = 0, cog[3];
        for (int k = 0; k < 3; k++) {
            e[k] = h->b[k] - h->a[k];
            L += e[k] * e[k];
            cog[k] = (h->a[k] + h->b[k]) / 2;
        }
        L = sqrt(L);
        for (int k = 0; k < 3; k++)
            e[k] /= L;
        at = put(t, at, len, "  - {name: %s, mass: %.17g, cog: [%.17g, %.17g, %.17g], ", h->name,
                 h->mass, cog[0], cog[1], cog[2]);
        if (!h->default_inertia) {
            at = put(t, at, len, "%s}\n", h->inertia);
            continue;
        }
        double It = h->mass * L * L / 12, Ir = h->mass * 0.01 * 0.01 / 2, J[9];
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++)
                J[3 * r + c] = It * ((r == c) - e[r] * e[c]) + Ir * e[r] * e[c];
        at = put(t, at, len, "inertia_tensor: [[%.17g, %.17g, %.17g], [%.17g, %.17g, %.17g], "
                 "[%.17g, %.17g, %.17g]]}\n", J[0], J[1], J[2], J[3], J[4], J[5], J[6], J[7],
                 J[8]);
    }
    at = put(t, at, len, "%s", mounts);
    for (int i = 0; i < 2; i++) {
        const hand_link *h = &hand[i];
        double e[3], L = 0;
        for (int k = 0; k < 3; k++) {
            e[k] = h->b[k] - h->a[k];
            L += e[k] * e[k];
        }
        L = sqrt(L);
        double bb = -asin(e[2] / L), cc = atan2(e[1], e[0]);
        for (int end = 0; end < 2; end++) {
            const double *P = end ? h->b : h->a;
            at = put(t, at, len, "  - {name: %s.%s, body: %s, to: %s, position: [%.17g, %.17g, "
                     "%.17g], orientation: [0 rad, %.17g rad, %.17g rad], %s}\n", h->name,
                     end ? "to" : "from", h->name, end ? h->to_body : h->from_body, P[0], P[1],
                     P[2], bb, cc, end ? h->to_props : h->from_props);
        }
    }
    at = put(t, at, len, "%s", tail);
    return t;
}

static char *link_text(void)
{
    size_t len = 16384;
    char *t = malloc(len);
    put(t, 0, len, "%s%s%s%s", head, mounts, links, tail);
    return t;
}

typedef struct run {
    vibopt_problem *p;
    vibopt_system *s;
    vibopt_modal *md;
    vibopt_static *st;
    vibopt_harmonic *h;
} run;

static void run_all(run *r, char *text)
{
    r->p = load_text(text);
    free(text);
    r->s = vibopt_system_create(r->p);
    assert_int_equal(vibopt_system_run(r->s, r->p), VIBOPT_OK);
    r->md = vibopt_modal_create(r->s);
    assert_int_equal(vibopt_modal_run(r->md, r->s), VIBOPT_OK);
    r->st = vibopt_static_create(r->p);
    if (vibopt_static_run(r->st, r->p, r->s) != VIBOPT_OK)
        fail_msg("%s", vibopt_static_errmsg(r->st));
    r->h = vibopt_harmonic_create(r->p);
    assert_int_equal(vibopt_harmonic_run(r->h, r->p, r->s, 0), VIBOPT_OK);
}

static void run_free(run *r)
{
    vibopt_harmonic_free(r->h);
    vibopt_static_free(r->st);
    vibopt_modal_free(r->md);
    vibopt_system_free(r->s);
    vibopt_problem_free(r->p);
}

static void link_should_match_the_rod_written_as_a_body_and_two_mounts(void **state)
{
    (void)state;
    run a, b;
    run_all(&a, link_text());
    run_all(&b, hand_text());
    assert_int_equal(a.p->nbodies, 4);
    assert_int_equal(a.p->nmounts, 9);
    assert_string_equal(a.p->bodies[2].name, "rod");
    assert_string_equal(a.p->mounts[6].name, "rod.to");
    assert_int_equal(a.p->mounts[6].link_end, 2);
    assert_true(a.p->mounts[6].to == VO_GROUND && a.p->mounts[6].body == 2);
    size_t n = a.s->n;
    const double tol = 1e-12;
    for (size_t i = 0; i < n * n; i++) {
        near(a.s->M[i], b.s->M[i], tol, 1e-15, "M");
        near(a.s->K[i], b.s->K[i], tol, 1e-9, "K");
        near(a.s->C[i], b.s->C[i], tol, 1e-12, "C");
    }
    const vibopt_modes *ma = vibopt_modal_get(a.md), *mb = vibopt_modal_get(b.md);
    for (size_t r = 0; r < n; r++)
        near(ma->freq_hz[r], mb->freq_hz[r], tol, 0, "modes");
    /* the rod's own modes are there: 24 DOFs, the top ones mostly the links' */
    assert_true(ma->freq_hz[n - 1] > 50);
    for (size_t c = 0; c < 2; c++) {
        const vibopt_static_case *ca = vibopt_static_get(a.st, c), *cb = vibopt_static_get(b.st, c);
        for (size_t k = 0; k < n; k++)
            near(ca->q[k], cb->q[k], tol, 1e-15, "static DOFs");
        for (size_t m = 0; m < a.p->nmounts; m++)
            for (int k = 0; k < 3; k++) {
                near(ca->mounts[m].force[k], cb->mounts[m].force[k], tol, 1e-9, "force");
                near(ca->mounts[m].moment[k], cb->mounts[m].moment[k], tol, 1e-12, "moment");
            }
    }
    /* the drive case snubs the rod's far bushing: Newton's path */
    assert_true(vibopt_static_get(a.st, 1)->iterations > 0);
    const vibopt_harmonic_result *ha = vibopt_harmonic_get(a.h, 0), *hb = vibopt_harmonic_get(b.h, 0);
    assert_int_equal(ha->npoints, hb->npoints);
    /* 1e-12 of each DOF's largest amplitude over the sweep: the two texts differ in the
     * last bits of the angles and the inertia, which a resonance amplifies pointwise */
    for (size_t k = 0; k < n; k++) {
        double big = 0;
        for (size_t i = 0; i < ha->npoints; i++)
            big = fmax(big, hb->amplitude[i * n + k]);
        for (size_t i = 0; i < ha->npoints; i++) {
            near(ha->freq_hz[i], hb->freq_hz[i], tol, 0, "grid");
            near(ha->amplitude[i * n + k], hb->amplitude[i * n + k], 0, tol * big, "|X|");
        }
    }
    run_free(&a);
    run_free(&b);
}

/* The default inertia: m L^2 / 12 across the rod, m r^2 / 2 (r = 10 mm) about it. */
static void link_default_inertia_should_be_the_slender_rods(void **state)
{
    (void)state;
    char *t = link_text();
    vibopt_problem *p = load_text(t);
    free(t);
    const vo_body *b = &p->bodies[2];
    double e[3] = {-0.18, 0.01, -0.04}, L = sqrt(0.18 * 0.18 + 0.01 * 0.01 + 0.04 * 0.04);
    double Je[3] = {0, 0, 0}, eJe = 0;
    for (int i = 0; i < 3; i++)
        e[i] /= L;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++)
            Je[i] += b->J[3 * i + j] * e[j];
    }
    for (int i = 0; i < 3; i++)
        eJe += e[i] * Je[i];
    near(eJe, 1.3 * 0.01 * 0.01 / 2, 1e-12, 0, "about the rod");
    near(b->J[0] + b->J[4] + b->J[8], 1.3 * 0.01 * 0.01 / 2 + 2 * 1.3 * L * L / 12, 1e-12, 0,
         "trace");
    near(b->cog[0], -0.39, 1e-15, 0, "COG at the midpoint");
    vibopt_problem_free(p);
}

/* A text with the links block replaced; the load must fail with msg at line:col. */
static void expect_error(const char *links_text, const char *msg)
{
    char text[8192];
    snprintf(text, sizeof text, "%s%s%s", head, mounts, links_text);
    vibopt_problem *p = vibopt_problem_create();
    vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "links.problem");
    if (st != VIBOPT_EINPUT || !strstr(vibopt_errmsg(p), msg) ||
        !strstr(vibopt_errmsg(p), "links.problem:"))
        fail_msg("status %d, message '%s', wanted '%s'", (int)st, vibopt_errmsg(p), msg);
    vibopt_problem_free(p);
}

#define LINK_HEAD "links:\n  - name: rod\n"
#define ENDS "    from: {body: pt, position: [-0.3, 0, -0.25]}\n" \
             "    to: {body: ground, position: [-0.5, 0, -0.25]}\n"
#define BUSH_OK "    bushings: {from: {stiffness: [8e5, 6e4, 6e4], rotational_stiffness: [20, 5, 5]},\n" \
                "               to: {stiffness: [8e5, 6e4, 6e4]}}\n"

static void link_errors_should_name_the_link_and_the_key(void **state)
{
    (void)state;
    expect_error(LINK_HEAD ENDS "    mass: 1\n"
                 "    bushings: {from: {stiffness: [8e5, 6e4, 6e4], rotational_stiffness: [0, 5, 5]},\n"
                 "               to: {stiffness: [8e5, 6e4, 6e4]}}\n",
                 ":15:5: links[0]: link 'rod' spins freely about its own axis (no bushing "
                 "restrains it): give a bushing a rotational_stiffness about u");
    expect_error(LINK_HEAD "    from: {body: pt, position: [-0.3, 0, -0.25]}\n"
                 "    to: {body: ground, position: [-0.3, 0, -0.25]}\n    mass: 1\n" BUSH_OK,
                 "links[0].to.position: the link has zero length");
    expect_error(LINK_HEAD ENDS "    mass: -1\n" BUSH_OK, "links[0].mass");
    expect_error(LINK_HEAD "    from: {body: engine, position: [-0.3, 0, -0.25]}\n"
                 "    to: {body: ground, position: [-0.5, 0, -0.25]}\n    mass: 1\n" BUSH_OK,
                 "links[0].from.body: unknown body 'engine'");
    expect_error(LINK_HEAD ENDS "    mass: 1\n"
                 "    bushings: {from: {stiffness: [8e5, 6e4, 6e4], position: [0, 0, 0]},\n"
                 "               to: {stiffness: [8e5, 6e4, 6e4]}}\n",
                 "links[0].bushings.from");
    expect_error(LINK_HEAD ENDS "    mass: 1\n"
                 "    bushings: {from: {stiffness: [8e5, 6e4, 6e4], rotational_stiffness: [-1, 5, 5]},\n"
                 "               to: {stiffness: [8e5, 6e4, 6e4]}}\n",
                 "links[0].bushings.from.rotational_stiffness");
    expect_error(LINK_HEAD ENDS "    mass: 1\n"
                 "    bushings: {from: {stiffness: [8e5, 6e4, 6e4], rotational_stiffness: [20, 5, 5]}}\n",
                 "links[0].bushings: missing required key 'to'");
    expect_error("links:\n  - name: pt\n" ENDS "    mass: 1\n" BUSH_OK,
                 "links[0].name: duplicate body or link name 'pt'");
    expect_error(LINK_HEAD "    from: {body: ground, position: [-0.3, 0, -0.25]}\n"
                 "    to: {body: ground, position: [-0.5, 0, -0.25]}\n    mass: 1\n" BUSH_OK,
                 "a link needs a body at one end at least");
}

/* Design variables reach a bushing's rates by its name, not its place. */
static void design_should_vary_a_bushings_rates_but_not_move_it(void **state)
{
    (void)state;
    char text[8192];
    snprintf(text, sizeof text, "%s%s" LINK_HEAD ENDS "    mass: 1\n" BUSH_OK
             "design:\n  variables:\n"
             "    - {name: rk, mounts: [rod.from, rod.to], param: stiffness.scale, min: 0.5, "
             "max: 2}\n"
             "  objective: {frequency_placement: {avoid: [[9.5 Hz, 11 Hz]]}}\n", head, mounts);
    vibopt_problem *p = load_text(text);
    assert_int_equal(p->design.nvars, 1);
    assert_int_equal(p->design.vars[0].mounts[0], 5);
    vibopt_problem_free(p);
    snprintf(text, sizeof text, "%s%s" LINK_HEAD ENDS "    mass: 1\n" BUSH_OK
             "design:\n  variables:\n"
             "    - {name: rz, mount: rod.from, param: position.z, min: -0.3, max: -0.2}\n"
             "  objective: {frequency_placement: {avoid: [[9.5 Hz, 11 Hz]]}}\n", head, mounts);
    p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load_string(p, text, strlen(text), "links.problem"),
                     VIBOPT_EINPUT);
    if (!strstr(vibopt_errmsg(p), "design.variables[0].param: mount 'rod.from' is a link's "
                                  "bushing"))
        fail_msg("%s", vibopt_errmsg(p));
    vibopt_problem_free(p);
}

/* The catalogue stage puts a part on every mount, a link's bushings too, the part's
 * rotational rates replacing the bushing's (contract 10.5): a part with rotational rates
 * but none about u could leave the rod spinning freely, so --check refuses it at the part's
 * key; a part without rotational rates (the bushing keeps its own) or with one about u is
 * accepted. */
static void catalogue_should_not_leave_a_links_spin_free(void **state)
{
    (void)state;
    static const char *const parts[4] = {
        "rotational_stiffness: [0, 5, 5]", "rotational_damping: [1, 0, 0]", "damping: [9, 9, 9]",
        "rotational_stiffness: [20, 0, 0]"};
    static const char *const want[2] = {
        "links.problem:24:75: design.catalogue[1].rotational_stiffness: part 'soft' has no "
        "rotational_stiffness about u, yet its rotational rates replace a bushing's where the "
        "catalogue stage puts it: on both bushings of link 'rod' it leaves the link spinning "
        "freely about its own axis: give the part a rotational_stiffness about u",
        "links.problem:24:73: design.catalogue[1].rotational_damping: part 'soft' has no "
        "rotational_stiffness about u"};
    for (int i = 0; i < 4; i++) {
        char text[8192];
        snprintf(text, sizeof text, "%s%s" LINK_HEAD ENDS "    mass: 1\n" BUSH_OK
                 "design:\n  catalogue:\n"
                 "    - {part: stiff, stiffness: [8e5, 6e4, 6e4]}\n"
                 "    - {part: soft, stiffness: [2e5, 1.5e5, 2.5e5], %s}\n"
                 "  variables:\n"
                 "    - {name: k1, mount: m1, param: stiffness.scale, min: 0.5, max: 2}\n"
                 "  objective: {frequency_placement: {avoid: [[9.5 Hz, 11 Hz]]}}\n",
                 head, mounts, parts[i]);
        vibopt_problem *p = vibopt_problem_create();
        vibopt_status st = vibopt_problem_load_string(p, text, strlen(text), "links.problem");
        if (i < 2 && (st != VIBOPT_EINPUT || !strstr(vibopt_errmsg(p), want[i])))
            fail_msg("part %d: status %d, message '%s', wanted '%s'", i, (int)st,
                     vibopt_errmsg(p), want[i]);
        if (i >= 2 && st != VIBOPT_OK)
            fail_msg("part %d: status %d: %s", i, (int)st, vibopt_errmsg(p));
        vibopt_problem_free(p);
    }
}

/* vibopt_problem_set checks a bushing's rotational rates as the reader does: the rod's spin
 * needs one bushing's rate about u (before, the set went through and the analysis failed on
 * a singular stiffness matrix). */
static void set_should_not_leave_a_links_spin_free(void **state)
{
    (void)state;
    char text[8192];
    snprintf(text, sizeof text, "%s%s" LINK_HEAD ENDS "    mass: 1\n" BUSH_OK, head, mounts);
    vibopt_problem *p = load_text(text);
    const double free_u[3] = {0, 5, 5}, held[3] = {30, 0, 0};
    assert_int_equal(vibopt_problem_set(p, "mounts[rod.from].rotational_stiffness", free_u, 3),
                     VIBOPT_EARG);
    if (!strstr(vibopt_errmsg(p), "mounts[rod.from].rotational_stiffness: link 'rod' would "
                                  "spin freely about its own axis (no bushing restrains it): "
                                  "give a bushing a rotational_stiffness about u"))
        fail_msg("%s", vibopt_errmsg(p));
    assert_true(p->mounts[5].kr[0] == 20);   /* unchanged */
    /* the other bushing restrains it first: then the first may let go */
    assert_int_equal(vibopt_problem_set(p, "mounts[rod.to].rotational_stiffness", held, 3),
                     VIBOPT_OK);
    assert_int_equal(vibopt_problem_set(p, "mounts[rod.from].rotational_stiffness", free_u, 3),
                     VIBOPT_OK);
    assert_int_equal(vibopt_problem_set(p, "mounts[rod.to].rotational_stiffness", free_u, 3),
                     VIBOPT_EARG);
    /* a mount that is no link's bushing may have none */
    assert_int_equal(vibopt_problem_set(p, "mounts[m1].rotational_stiffness", free_u, 3),
                     VIBOPT_OK);
    vibopt_problem_free(p);
}

/* Warnings of the reader name a bushing by its place in the file, and a light rod is no
 * "very light powertrain". */
static void warnings_should_name_the_links_bushing(void **state)
{
    (void)state;
    char text[8192];
    snprintf(text, sizeof text, "%s%s" LINK_HEAD ENDS "    mass: 0.3\n"
             "    bushings: {from: {stiffness: [8e5, 6e4, 6e4], rotational_stiffness: [20, 5, 5]},\n"
             "               to: {stiffness: [800, 600, 600]}}\n", head, mounts);
    vibopt_problem *p = load_text(text);
    size_t n = vibopt_problem_warning_count(p);
    assert_int_equal(n, 1);
    const char *w = vibopt_problem_warning(p, 0);
    if (!strstr(w, "links.problem:20:21: links[0].bushings.to.stiffness: rates of at most 800 N/m"))
        fail_msg("%s", w);
    vibopt_problem_free(p);
}

/* The shipped example's link against the same rod written out as a body and two mounts
 * (tests/problems/fwd-pendulum-rod-body.problem, generated with the independent formulas
 * of hand_text): the objective and every constraint value at the design as written and at
 * a moved one agree. */
static void objective_should_match_for_the_link_written_out(void **state)
{
    (void)state;
    const char *files[2] = {"../problems/fwd-pendulum.problem",
                            "../tests/problems/fwd-pendulum-rod-body.problem"};
    double val[2][2][64];
    size_t ng = 0;
    for (int f = 0; f < 2; f++) {
        vibopt_problem *p = vibopt_problem_create();
        if (vibopt_problem_load(p, files[f]) != VIBOPT_OK)
            fail_msg("%s", vibopt_errmsg(p));
        vibopt_objective *o = vibopt_objective_create(p);
        assert_non_null(o);
        size_t nv = vibopt_objective_nvars(o);
        double x[8];
        assert_true(nv == 3);
        memcpy(x, vibopt_objective_initial(o), nv * sizeof *x);
        for (int k = 0; k < 2; k++) {
            if (k)
                x[0] *= 1.37, x[1] *= 0.81; /* rod-k and rod-eye-k */
            assert_int_equal(vibopt_objective_run(o, x), VIBOPT_OK);
            const vibopt_objective_result *r = vibopt_objective_get(o);
            ng = r->ng;
            assert_true(ng + 1 <= 64);
            val[f][k][0] = r->objective;
            for (size_t i = 0; i < ng; i++)
                val[f][k][1 + i] = r->g[i];
        }
        vibopt_objective_free(o);
        vibopt_problem_free(p);
    }
    for (int k = 0; k < 2; k++)
        for (size_t i = 0; i <= ng; i++)
            near(val[0][k][i], val[1][k][i], 1e-9, 1e-12, i ? "constraint g" : "objective");
    assert_true(val[0][0][0] != val[0][1][0]); /* the move changed it */
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(link_should_match_the_rod_written_as_a_body_and_two_mounts),
        cmocka_unit_test(link_default_inertia_should_be_the_slender_rods),
        cmocka_unit_test(link_errors_should_name_the_link_and_the_key),
        cmocka_unit_test(design_should_vary_a_bushings_rates_but_not_move_it),
        cmocka_unit_test(catalogue_should_not_leave_a_links_spin_free),
        cmocka_unit_test(set_should_not_leave_a_links_spin_free),
        cmocka_unit_test(warnings_should_name_the_links_bushing),
        cmocka_unit_test(objective_should_match_for_the_link_written_out),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
