/* test_report.c: the report: SHA-256 vectors, every section and plot present, numbers in
 * the tables equal to results.json, the optimisation sections when optimised. */
#include <ctype.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>
#include <libfyaml.h>
#include "vibopt.h"
#include "vibopt/optimize.h"
#include "vibopt/report.h"
#include "report/report_impl.h"
#include "output/results.h"

#define PROBLEM "problems/study-engine.problem"

/* Fontconfig and cairo keep process-wide caches that LeakSanitizer reports at exit. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void)
{
    return "leak:libfontconfig\nleak:libcairo\nleak:libpango\nleak:libglib\n"
           "leak:libgobject\nleak:libharfbuzz\nleak:libpixman\n";
}

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    size_t got = fread(b, 1, (size_t)n, f);
    fclose(f);
    b[got] = '\0';
    if (len)
        *len = got;
    return b;
}

static void tmpdir(char *buf, size_t len, const char *tag)
{
    snprintf(buf, len, "/tmp/vibopt-test-report-%s-%ld", tag, (long)getpid());
}

static void rm_rf(const char *dir)
{
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static void sha256_should_match_the_fips_vectors(void **state)
{
    (void)state;
    char hex[65];
    vo_sha256_hex("abc", 3, hex);
    assert_string_equal(hex, "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    vo_sha256_hex("", 0, hex);
    assert_string_equal(hex, "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    const char *m = "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
    vo_sha256_hex(m, strlen(m), hex);
    assert_string_equal(hex, "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    /* a million 'a' fed in uneven pieces exercises the block boundaries */
    vo_sha256 c;
    char a[997];
    memset(a, 'a', sizeof a);
    vo_sha256_init(&c);
    size_t left = 1000000;
    while (left) {
        size_t k = left < sizeof a ? left : sizeof a;
        vo_sha256_update(&c, a, k);
        left -= k;
    }
    vo_sha256_final(&c, hex);
    assert_string_equal(hex, "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    assert_int_equal(vo_sha256_file("/nonexistent/x", hex), -1);
}

/* A run of the test problem, analysed, or optimised when opt is set. */
typedef struct fixture {
    vibopt_problem *p;
    vibopt_optimizer *h;
    vibopt_analysis *a0, *a1;
    vibopt_run run;
} fixture;

static void fixture_load(fixture *f, const char *path, int optimise)
{
    memset(f, 0, sizeof *f);
    f->p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(f->p, path), VIBOPT_OK);
    const vibopt_problem *fin = f->p;
    if (optimise) {
        f->h = vibopt_optimize_create(f->p, NULL);
        vibopt_status st = vibopt_optimize_run(f->h);
        assert_true(st == VIBOPT_OK || st == VIBOPT_EINFEASIBLE);
        fin = vibopt_optimize_design(f->h);
        f->a0 = vibopt_analysis_create(f->p);
        assert_int_equal(vibopt_analysis_run(f->a0, f->p), VIBOPT_OK);
    }
    f->a1 = vibopt_analysis_create(fin);
    assert_int_equal(vibopt_analysis_run(f->a1, fin), VIBOPT_OK);
    const vibopt_optimize_result *o = f->h ? vibopt_optimize_get(f->h) : NULL;
    vibopt_run r = {f->p, fin, f->a1, f->a0, o, o ? o->feasible : 1, NULL, 1, NULL, NULL, NULL};
    f->run = r;
}

static void fixture_make(fixture *f, int optimise)
{
    fixture_load(f, PROBLEM, optimise);
}

static void fixture_free(fixture *f)
{
    vibopt_analysis_free(f->a0);
    vibopt_analysis_free(f->a1);
    vibopt_optimize_free(f->h);
    vibopt_problem_free(f->p);
}

static void write_report(fixture *f, const char *dir)
{
    char err[VO_ERRMSG_MAX] = "";
    vibopt_report_cfg cfg = {"vibopt " PROBLEM, PROBLEM, 0, err, sizeof err, 0};
    mkdir(dir, 0777);
    if (vo_results_write(&f->run, dir, err) != VIBOPT_OK)
        fail_msg("results: %s", err);
    vibopt_status st = vibopt_report_write(&f->run, dir, &cfg);
    if (st != VIBOPT_OK)
        fail_msg("report: %s", err);
}

/* Every ![caption](file) of report.md names an SVG in dir of a real size; returns how many. */
static int check_plots(const char *dir, const char *md)
{
    int n = 0;
    for (const char *s = strstr(md, "]("); s; s = strstr(s + 2, "](")) {
        const char *e = strchr(s, ')');
        char file[256], path[512];
        snprintf(file, sizeof file, "%.*s", (int)(e - s - 2), s + 2);
        if (!strstr(file, ".svg"))
            continue;
        snprintf(path, sizeof path, "%s/%s", dir, file);
        size_t len;
        char *svg = slurp(path, &len);
        if (!svg)
            fail_msg("plot %s missing", path);
        if (len < 5000 || !strstr(svg, "<svg") || !strstr(svg, "</svg>"))
            fail_msg("plot %s is not a valid SVG of real size (%zu bytes)", path, len);
        free(svg);
        n++;
    }
    return n;
}

static size_t count(const char *s, const char *what)
{
    size_t n = 0;
    for (s = strstr(s, what); s; s = strstr(s + 1, what))
        n++;
    return n;
}

static void check_sections(const char *html)
{
    static const char *const ids[] = {"problem", "bodies", "mounts", "loads", "shocks",
                                      "excitations", "bands", "design", "variables", "modes",
                                      "cos", "static", "shock", "harmonic", "objective",
                                      "terms", "constraints", "optimizer", "layout",
                                      "reproducibility"};
    char key[64];
    for (size_t i = 0; i < sizeof ids / sizeof ids[0]; i++) {
        snprintf(key, sizeof key, "id=\"%s\"", ids[i]);
        if (!strstr(html, key))
            fail_msg("report.html has no section %s", ids[i]);
    }
    assert_null(strstr(html, "<script"));
    assert_null(strstr(html, "src=\"http"));
    assert_null(strstr(html, "<?xml"));
}

/* Cell (row, col) of the data rows of the first Markdown table at or after `head` (a
 * heading, or the table's own header line). */
static int md_cell(const char *md, const char *head, size_t row, size_t col, char *out,
                   size_t len)
{
    const char *s = strstr(md, head);
    if (!s)
        return 0;
    if (*s != '|')
        s = strstr(s, "\n|") ? strstr(s, "\n|") + 1 : NULL;
    for (size_t r = 0; s && r < row + 2; r++)   /* header, separator, then the rows */
        s = strstr(s, "\n|") ? strstr(s, "\n|") + 1 : NULL;
    if (!s)
        return 0;
    s++;
    for (size_t c = 0; c < col; c++) {
        s = strchr(s, '|');
        if (!s)
            return 0;
        s++;
    }
    const char *e = strchr(s, '|');
    snprintf(out, len, "%.*s", (int)(e - s), s);
    return 1;
}

static double md_num(const char *md, const char *head, size_t row, size_t col)
{
    char cell[128];
    if (!md_cell(md, head, row, col, cell, sizeof cell))
        fail_msg("no cell %zu,%zu under %s", row, col, head);
    return strtod(cell, NULL);
}

static double json_num(struct fy_document *d, const char *path)
{
    struct fy_node *n = fy_node_by_path(fy_document_root(d), path, FY_NT, FYNWF_DONT_FOLLOW);
    if (!n)
        fail_msg("results.json has no %s", path);
    return strtod(fy_node_get_scalar0(n), NULL);
}

static void same(double table, double json, double half_ulp, const char *what)
{
    if (!(fabs(table - json) <= half_ulp * 1.0001 + 1e-12))
        fail_msg("%s: table %.6g, results.json %.6g", what, table, json);
}

/* The modes, static and centre-of-stiffness tables against results.json (SI). */
static void check_numbers(const char *dir, const char *md, const char *label)
{
    char path[512], head[128], jp[128];
    snprintf(path, sizeof path, "%s/results.json", dir);
    struct fy_document *d = fy_document_build_from_file(NULL, path);
    assert_non_null(d);
    snprintf(head, sizeof head, "### Modes (%s)", label);
    for (size_t m = 0; m < 6; m++) {
        snprintf(jp, sizeof jp, "/modes/%zu/frequency_hz", m);
        same(md_num(md, head, m, 1), json_num(d, jp), 0.0005, jp);
        snprintf(jp, sizeof jp, "/modes/%zu/decoupling", m);
        same(md_num(md, head, m, 4), 100 * json_num(d, jp), 0.05, jp);
    }
    /* static: the first mount of load case weight; the row of this design */
    size_t row = strcmp(label, "optimised") == 0 ? 1 : 0;
    for (size_t k = 0; k < 3; k++) {
        snprintf(jp, sizeof jp, "/static/0/mounts/0/deflection/%zu", k);
        same(md_num(md, "| mount | design | deflection u (mm)", row, 2 + k) / 1e3,
             json_num(d, jp), 0.0005e-3, jp);
    }
    snprintf(jp, sizeof jp, "/center_of_stiffness/0/distance_from_cog");
    same(md_num(md, "| body | design | COG x (mm)", row, 8) / 1e3, json_num(d, jp), 0.05e-3, jp);
    fy_document_destroy(d);
}

static void report_should_have_every_section_plot_and_number(void **state)
{
    (void)state;
    char dir[256], path[512];
    fixture f;
    tmpdir(dir, sizeof dir, "analysis");
    fixture_make(&f, 0);
    write_report(&f, dir);
    snprintf(path, sizeof path, "%s/report.html", dir);
    char *html = slurp(path, NULL);
    snprintf(path, sizeof path, "%s/report.md", dir);
    char *md = slurp(path, NULL);
    assert_non_null(html);
    assert_non_null(md);
    check_sections(html);
    int n = check_plots(dir, md);
    assert_true(n >= 5); /* frequency map, KED, shock, harmonic, layout */
    assert_int_equal(count(html, "<svg"), (size_t)n);
    check_numbers(dir, md, "design");
    char hex[65];
    assert_int_equal(vo_sha256_file(PROBLEM, hex), 0);
    assert_non_null(strstr(html, hex));
    assert_non_null(strstr(md, "vibopt " PROBLEM));
    assert_non_null(strstr(html, "Not optimised in this run."));
    free(html);
    free(md);
    fixture_free(&f);
    rm_rf(dir);
}

static void report_should_show_the_optimisation_when_optimised(void **state)
{
    (void)state;
    char dir[256], path[512];
    fixture f;
    tmpdir(dir, sizeof dir, "opt");
    fixture_make(&f, 1);
    write_report(&f, dir);
    snprintf(path, sizeof path, "%s/report.md", dir);
    char *md = slurp(path, NULL);
    assert_non_null(md);
    assert_true(check_plots(dir, md) >= 6);
    snprintf(path, sizeof path, "%s/plot-convergence.svg", dir);
    struct stat sb;
    assert_int_equal(stat(path, &sb), 0);
    assert_non_null(strstr(md, "| algorithm | LN\\_COBYLA"));
    assert_non_null(strstr(md, "### Modes (as given)"));
    check_numbers(dir, md, "optimised");
    /* each variable's final value and the objective as the optimiser reported them */
    const vibopt_optimize_result *o = vibopt_optimize_get(f.h);
    for (size_t i = 0; i < o->nvars; i++) {
        double scale = strstr(o->vars[i].name, "stiffness") ? 1 : 1e3;
        same(md_num(md, "### Design variables", i, 7), scale * o->vars[i].final,
             5e-4 * fabs(scale * o->vars[i].final) + 1e-9, o->vars[i].name);
    }
    char cell[128];
    assert_true(md_cell(md, "### Constraints", 0, 6, cell, sizeof cell));
    assert_true(strstr(cell, "pass") || strstr(cell, "FAIL"));
    free(md);
    fixture_free(&f);
    rm_rf(dir);
}

static void report_should_fail_cleanly_when_the_directory_cannot_be_made(void **state)
{
    (void)state;
    fixture f;
    char err[1024] = "";
    fixture_make(&f, 0);
    vibopt_report_cfg cfg = {NULL, NULL, 1, err, sizeof err, 0};
    assert_int_equal(vibopt_report_write(&f.run, "/proc/vibopt-no/such", &cfg), VIBOPT_EIO);
    assert_non_null(strstr(err, "/proc/vibopt-no"));
    assert_int_equal(vibopt_report_write(NULL, "/tmp", &cfg), VIBOPT_EARG);
    fixture_free(&f);
}


/* report.md of an analysis of the problem at path, written into a fresh directory. */
static char *analysed_md(const char *path, const char *tag, char **html)
{
    char dir[256], file[512];
    fixture f;
    tmpdir(dir, sizeof dir, tag);
    fixture_load(&f, path, 0);
    write_report(&f, dir);
    snprintf(file, sizeof file, "%s/report.md", dir);
    char *md = slurp(file, NULL);
    snprintf(file, sizeof file, "%s/report.html", dir);
    if (html)
        *html = slurp(file, NULL);
    assert_non_null(md);
    fixture_free(&f);
    rm_rf(dir);
    return md;
}

/* Text of the data row of the first table after head whose first cell is first. */
static int md_row(const char *md, const char *head, const char *first, char *out, size_t len)
{
    char key[160];
    const char *s = strstr(md, head);
    if (!s)
        return 0;
    snprintf(key, sizeof key, "\n| %s |", first);
    s = strstr(s, key);
    if (!s)
        return 0;
    const char *e = strchr(s + 1, '\n');
    snprintf(out, len, "%.*s", (int)(e ? e - s - 1 : (long)strlen(s + 1)), s + 1);
    return 1;
}

static void report_should_read_in_the_files_units(void **state)
{
    (void)state;
    char row[1024];
    /* no units: block: metres and N/m, as the file is written */
    char *md = analysed_md("../problems/prism.problem", "units-m", NULL);
    assert_non_null(strstr(md, "| body | mass (kg) | COG x (m) |"));
    assert_non_null(strstr(md, "| ku (N/m) |"));
    assert_non_null(strstr(md, "| deflection u (m) |"));
    assert_null(strstr(md, "(mm)"));
    assert_null(strstr(md, "N/mm"));
    /* the weight of 1000 kg on 4 x 30000 N/m: w = -9.80665 * 1000 / 120000 m */
    assert_true(md_row(md, "| mount | design | deflection u (m)", "m1", row, sizeof row));
    assert_non_null(strstr(row, "| -0.081722 |"));
    free(md);
    /* an mm file reads in mm and N/mm */
    md = analysed_md(PROBLEM, "units-mm", NULL);
    assert_non_null(strstr(md, "| COG x (mm) |"));
    assert_non_null(strstr(md, "| ku (N/mm) |"));
    assert_non_null(strstr(md, "Units: mm, N, N/mm, deg, Hz"));
    assert_null(strstr(md, "(m)"));
    free(md);
}

static void report_should_say_pure_translation_without_a_centre_of_rotation(void **state)
{
    (void)state;
    char row[1024];
    /* the prism's weight moves it straight down: no rotation, no centre of rotation */
    char *md = analysed_md("../problems/prism.problem", "cor", NULL);
    assert_true(md_row(md, "### Load case weight", "prism", row, sizeof row));
    assert_non_null(strstr(row, "| pure translation |"));
    free(md);
    /* a tilting body has one, in the file's units */
    md = analysed_md("../problems/engine.problem", "cor-engine", NULL);
    assert_non_null(strstr(md, "centre of rotation (mm)"));
    assert_true(md_row(md, "### Load case weight", "engine", row, sizeof row));
    assert_non_null(strstr(row, "| \\[-2902.5, 0.0, -50.0\\] |"));
    free(md);
}

/* tests/problems/constraint-lists.problem: the vertical mode (10.066 Hz) lies inside the
 * avoid band [9.5, 11] Hz, mount fl's rebound limit of 2 mm is exceeded under the weight
 * (-2.4517 mm: -123 %), and the constraints are lists with their subjects. */
static void report_should_flag_bands_travel_and_subjects(void **state)
{
    (void)state;
    char row[1024];
    char *md = analysed_md("problems/constraint-lists.problem", "honest", NULL);
    const char *band = strstr(md, "inside avoid band 9.50 - 11.00 Hz");
    assert_non_null(band);
    assert_non_null(strstr(md, "| forbidden band |"));
    /* static travel: per axis, signed, FAIL where beyond 100 % */
    assert_true(md_row(md, "### Load case weight", "fl", row, sizeof row));
    assert_non_null(strstr(row, "| -123 compression FAIL | FAIL |")); /* w: the default compression side */
    assert_true(md_row(md, "### Load case weight", "fr", row, sizeof row));
    assert_non_null(strstr(row, "| -41 compression | pass |"));
    /* the checks name their load case; bands in Hz, travel in % */
    assert_true(md_row(md, "### Constraints", "static\\_deflection | weight", row, sizeof row));
    assert_non_null(strstr(row, "| max | 5 | mm | 2.452 | pass |"));
    assert_true(md_row(md, "### Constraints", "static\\_deflection | push", row, sizeof row));
    assert_non_null(strstr(row, "| max | 1 | mm | 1.25 | FAIL |"));
    assert_true(md_row(md, "### Constraints", "bands", row, sizeof row));
    assert_non_null(strstr(row, "| Hz |"));
    assert_non_null(strstr(row, "FAIL"));
    assert_true(md_row(md, "### Constraints", "travel", row, sizeof row));
    assert_non_null(strstr(row, "| 100 | % | 122.6 | FAIL |"));
    free(md);
}

static void doc_should_never_print_a_negative_zero(void **state)
{
    (void)state;
    char hp[] = "/tmp/vibopt-test-report-nz-XXXXXX";
    int fd = mkstemp(hp);
    assert_true(fd >= 0);
    close(fd);
    vo_doc d;
    memset(&d, 0, sizeof d);
    d.html = fopen(hp, "w+");
    d.md = tmpfile();
    assert_non_null(d.html);
    vo_doc_begin(&d, "t");
    vo_doc_table(&d);
    vo_doc_cell(&d, "h");
    vo_doc_row(&d);
    vo_doc_cell(&d, "%.1f", -0.01);
    vo_doc_cell(&d, "%.3f / %.0f", -0.0001, -0.2);
    vo_doc_cell(&d, "[%.1f, %.2f, %g]", -0.04, -0.004, -0.0);
    vo_doc_cell(&d, "%.2f", -0.05);      /* a real negative number keeps its sign */
    vo_doc_cell(&d, "front-0 %g", 1e-05); /* names and exponents are left alone */
    vo_doc_row(&d);
    vo_doc_para(&d, "tilt %.4f deg", -0.00001);
    vo_doc_table_end(&d);
    vo_doc_end(&d);
    rewind(d.md);
    char md[4096] = "";
    size_t n = fread(md, 1, sizeof md - 1, d.md);
    md[n] = '\0';
    fclose(d.md);
    fclose(d.html);
    assert_non_null(strstr(md, "| 0.0 | 0.000 / 0 | \\[0.0, 0.00, 0\\] | -0.05 | front-0 1e-05 |"));
    assert_non_null(strstr(md, "tilt 0.0000 deg"));
    char *html = slurp(hp, NULL);
    assert_non_null(strstr(html, "<div class=\"scroll\"><table>"));
    assert_non_null(strstr(html, "</table></div>"));
    assert_non_null(strstr(html, ".scroll{max-width:100%;overflow-x:auto}"));
    free(html);
    unlink(hp);
}

/* No "-0", "-0.0", "-0.000" ... as a number anywhere in the text of report.md. */
static void assert_no_negative_zero(const char *md)
{
    for (const char *s = strstr(md, "-0"); s; s = strstr(s + 1, "-0")) {
        if (s > md && (isalnum((unsigned char)s[-1]) || s[-1] == '.'))
            continue;
        const char *e = s + 1;
        while (*e == '0' || *e == '.')
            e++;
        if (!isdigit((unsigned char)*e) && *e != 'e')
            fail_msg("negative zero in the report: %.40s", s > md + 20 ? s - 20 : md);
    }
}

static void report_should_have_no_negative_zero_and_scroll_its_tables(void **state)
{
    (void)state;
    char *html = NULL;
    char *md = analysed_md("../problems/engine.problem", "nz-engine", &html);
    assert_no_negative_zero(md);
    assert_int_equal(count(html, "<div class=\"scroll\"><table>"), count(html, "<table"));
    free(md);
    free(html);
    md = analysed_md(PROBLEM, "nz-study", NULL);
    assert_no_negative_zero(md);
    free(md);
}

static void report_should_explain_ked_signs_and_the_firing_order(void **state)
{
    (void)state;
    char *md = analysed_md(PROBLEM, "notes", NULL);
    assert_non_null(strstr(md, "Small negative shares come from the products of inertia"));
    assert_non_null(strstr(md, "\"firing\" is the firing-frequency order, cylinders x 2 / "
                               "strokes = 2"));
    assert_non_null(strstr(md, "| idle | 2 (firing frequency) |"));
    free(md);
}

/* Labels crowded around one point (COG and CoS nearly together, mounts close by) are placed
 * without overlapping each other or the markers, inside the window. */
static void layout_labels_should_not_overlap(void **state)
{
    (void)state;
    const double lim[4] = {-500, 700, -300, 300};
    static const double pts[][2] = {{0, 0}, {5, -3}, {-250, -20}, {-250, -20}, {210, -60},
                                    {230, -50}, {-240, 180}, {-255, 190}};
    vo_labels L;
    vo_labels_setup(&L, 20, 40, lim);
    size_t np = sizeof pts / sizeof pts[0];
    for (size_t i = 0; i < np; i++)
        vo_labels_marker(&L, pts[i][0], pts[i][1], 1.3, 0.8);
    size_t first = L.n;
    static const char *const text[] = {"COG", "CoS", "rear-left/right", "x", "front-left",
                                       "front-right", "rl", "rear-left-upper"};
    for (size_t i = 0; i < np; i++) {
        vo_lbox b = vo_labels_place(&L, pts[i][0], pts[i][1], strlen(text[i]),
                                    i == 1 ? "bfhlrage" : "aegrlbfh");
        assert_true(b.x0 >= lim[0] && b.x1 <= lim[1] && b.y0 >= lim[2] && b.y1 <= lim[3]);
    }
    for (size_t i = first; i < L.n; i++) {
        vo_labels other = L;
        other.n = 0;
        for (size_t j = 0; j < L.n; j++)
            if (j != i)
                other.box[other.n++] = L.box[j];
        if (vo_labels_overlap(&other, &L.box[i]) > 0)
            fail_msg("label %zu overlaps another label or a marker", i - first);
    }
    /* a label at the right edge goes to the left rather than out of the frame */
    vo_lbox b = vo_labels_place(&L, 690, 250, 10, "rlab");
    assert_true(b.x1 <= 690);
    /* a flat window where no place beside the point fits (every ring sticks out above or
     * below): the label is moved into the window, not drawn across the frame */
    const double flat[4] = {-500, 700, -30, 30};
    vo_labels F;
    vo_labels_setup(&F, 20, 40, flat);
    for (int k = 0; k < 2; k++) {
        vo_lbox c = vo_labels_place(&F, k ? 680.0 : -100.0, 25, 12, "rlabefgh");
        assert_true(c.x0 >= flat[0] && c.x1 <= flat[1] && c.y0 >= flat[2] && c.y1 <= flat[3]);
        assert_true(fabs((c.x1 - c.x0) - 240) < 1e-9 && fabs((c.y1 - c.y0) - 40) < 1e-9);
    }
}

/* The Campbell diagram's frequency axis takes in every order line over the whole speed
 * window (the FWD pendulum: a sweep to 6000 rpm, the 2nd order there at 200 Hz, far above
 * the modes' 1.6 x), and its labels stay apart and inside. */
static void campbell_window_should_cover_the_order_lines(void **state)
{
    (void)state;
    vibopt_problem *p = vibopt_problem_create();
    assert_int_equal(vibopt_problem_load(p, "../problems/fwd-pendulum.problem"), VIBOPT_OK);
    const double modes[6] = {6.4, 8.1, 9.7, 12.3, 14.9, 21.7}, o[2] = {1, 2};
    double xmax, ymax;
    vo_campbell_window(p, modes, 6, o, 2, &xmax, &ymax);
    assert_true(fabs(xmax - 1.05 * 6000) < 1e-9); /* free-force-2nd sweeps to 6000 rpm */
    for (int j = 0; j < 2; j++)
        assert_true(ymax >= o[j] * xmax / 60);  /* each line reaches the right edge inside */
    assert_true(ymax >= 1.6 * 21.7);
    const double lim[4] = {0, xmax, 0, ymax};
    vo_labels L;
    vo_labels_setup(&L, 0.012 * xmax, 0.035 * ymax, lim);
    vo_lbox b[8];
    vo_campbell_labels(&L, modes, 6, o, 2, xmax, ymax, b);
    for (int i = 0; i < 8; i++) {
        assert_true(b[i].x0 >= 0 && b[i].x1 <= xmax && b[i].y0 >= 0 && b[i].y1 <= ymax);
        for (int k = 0; k < i; k++) {
            double w = fmin(b[i].x1, b[k].x1) - fmax(b[i].x0, b[k].x0);
            double h = fmin(b[i].y1, b[k].y1) - fmax(b[i].y0, b[k].y0);
            if (w > 0 && h > 0)
                fail_msg("Campbell labels %d and %d overlap", k, i);
        }
    }
    vibopt_problem_free(p);
}

/* The convergence plot's "best" never rises: an infeasible start (5, 4), the first
 * feasible design (6, above: a run of its own), a catalogue re-optimisation scoring 5.8
 * after 5.5 (not a rise of the best), an infeasible design after feasible ones (not the
 * best). */
static void convergence_best_should_never_rise(void **state)
{
    (void)state;
    vibopt_opt_point h[] = {{1, 5.0, 0, 0.2}, {2, 4.0, 0, 0.1}, {3, 6.0, 1, 0},
                            {4, 5.5, 1, 0},   {5, 5.8, 1, 0},   {6, 3.0, 0, 0.3},
                            {7, 5.2, 1, 0}};
    vibopt_optimize_result o;
    memset(&o, 0, sizeof o);
    o.history = h;
    o.nhistory = sizeof h / sizeof h[0];
    double x[8], y[8];
    int f[8];
    size_t n = vo_convergence_series(&o, x, y, f);
    const double want_y[] = {5.0, 4.0, 6.0, 5.5, 5.5, 5.2};
    const int want_f[] = {0, 0, 1, 1, 1, 1};
    assert_int_equal(n, 6);
    for (size_t i = 0; i < n; i++) {
        assert_true(y[i] == want_y[i] && f[i] == want_f[i]);
        if (i > 0 && f[i] == f[i - 1])
            assert_true(y[i] <= y[i - 1]);
    }
    assert_true(x[5] == 7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sha256_should_match_the_fips_vectors),
        cmocka_unit_test(report_should_have_every_section_plot_and_number),
        cmocka_unit_test(report_should_show_the_optimisation_when_optimised),
        cmocka_unit_test(report_should_fail_cleanly_when_the_directory_cannot_be_made),
        cmocka_unit_test(report_should_read_in_the_files_units),
        cmocka_unit_test(report_should_say_pure_translation_without_a_centre_of_rotation),
        cmocka_unit_test(report_should_flag_bands_travel_and_subjects),
        cmocka_unit_test(doc_should_never_print_a_negative_zero),
        cmocka_unit_test(report_should_have_no_negative_zero_and_scroll_its_tables),
        cmocka_unit_test(report_should_explain_ked_signs_and_the_firing_order),
        cmocka_unit_test(layout_labels_should_not_overlap),
        cmocka_unit_test(campbell_window_should_cover_the_order_lines),
        cmocka_unit_test(convergence_best_should_never_rise),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
