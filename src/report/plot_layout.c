/* report/plot_layout.c: top and side views of the bodies with mounts, centres of stiffness and
 * (with an engine block) the torque roll axis and the roll mode's axis. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <plplot.h>
#include "solve/analysis_impl.h"
#include "report/report_impl.h"

/* Half sizes (m) of the uniform box with the body's mass and principal moments
 * (diagonal of J), a readable outline of the body. */
static void body_box(const vo_body *b, double half[3])
{
    const double *J = b->J;
    double I[3] = {J[0], J[4], J[8]};
    for (int i = 0; i < 3; i++) {
        double s = I[(i + 1) % 3] + I[(i + 2) % 3] - I[i];
        /* I_x = m (b^2 + c^2) / 12 for full sides: side_x^2 = 6 (Iy + Iz - Ix) / m */
        double side2 = b->mass > 0 ? 6 * s / b->mass : 0;
        half[i] = side2 > 0 ? 0.5 * sqrt(side2) : 0;
    }
}

typedef struct view {
    int ax, ay;                  /* global axes shown horizontally and vertically */
    const char *title, *xl, *yl;
} view;

/* A length (m) in the file's length unit: the views are drawn in it. */
static double len(const vo_rep *r, double si)
{
    return vo_show_value(r->p[0], VO_Q_LENGTH, si);
}

static void add(const vo_rep *r, double *v, size_t *n, size_t max, double x)
{
    if (*n < max && isfinite(x))
        v[(*n)++] = len(r, x);
}

/* Axis ranges (file units) holding every mount, COG, COS and body outline of every design. */
static void view_range(const vo_rep *r, const view *w, double lim[4])
{
    enum { MAX = 512 };
    double xs[MAX], ys[MAX];
    size_t nx = 0, ny = 0;
    for (size_t d = 0; d < r->ndesigns; d++) {
        const vibopt_problem *p = r->p[d];
        for (size_t i = 0; i < p->nmounts; i++) {
            add(r, xs, &nx, MAX, p->mounts[i].pos[w->ax]);
            add(r, ys, &ny, MAX, p->mounts[i].pos[w->ay]);
        }
        for (size_t b = 0; b < p->nbodies; b++) {
            double h[3];
            body_box(&p->bodies[b], h);
            const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(r->a[d], b);
            add(r, xs, &nx, MAX, p->bodies[b].cog[w->ax] - h[w->ax]);
            add(r, xs, &nx, MAX, p->bodies[b].cog[w->ax] + h[w->ax]);
            add(r, ys, &ny, MAX, p->bodies[b].cog[w->ay] - h[w->ay]);
            add(r, ys, &ny, MAX, p->bodies[b].cog[w->ay] + h[w->ay]);
            add(r, xs, &nx, MAX, c->position[w->ax]);
            add(r, ys, &ny, MAX, c->position[w->ay]);
        }
    }
    vo_plot_range(xs, nx, 0.12, &lim[0], &lim[1]);
    lim[1] += 0.15 * (lim[1] - lim[0]);          /* room for the mount labels */
    vo_plot_range(ys, ny, 0.12, &lim[2], &lim[3]);
}

static void draw_bodies(const vo_rep *r, const view *w)
{
    const vibopt_problem *p = r->p[0];
    for (size_t b = 0; b < p->nbodies; b++) {
        double h[3];
        body_box(&p->bodies[b], h);
        double cx = len(r, p->bodies[b].cog[w->ax]), cy = len(r, p->bodies[b].cog[w->ay]);
        double hx = len(r, h[w->ax]), hy = len(r, h[w->ay]);
        PLFLT x[5] = {cx - hx, cx + hx, cx + hx, cx - hx, cx - hx};
        PLFLT y[5] = {cy - hy, cy - hy, cy + hy, cy + hy, cy - hy};
        plcol0(VO_C_LIGHT);
        plfill(4, x, y);
        plcol0(VO_C_GREY);
        plline(5, x, y);
        plcol0(VO_C_FG);
        plssym(0, 2.0);
        plpoin(1, &cx, &cy, 2);
    }
}

/* 1 when an earlier mount projects onto (nearly) the same point of this view: mirror pairs
 * coincide in the side view, and their labels would be printed over each other. */
static int hidden_behind(const vibopt_problem *p, size_t i, const view *w)
{
    for (size_t j = 0; j < i; j++)
        if (fabs(p->mounts[j].pos[w->ax] - p->mounts[i].pos[w->ax]) < 0.02 &&
            fabs(p->mounts[j].pos[w->ay] - p->mounts[i].pos[w->ay]) < 0.02)
            return 1;
    return 0;
}

static void draw_design(const vo_rep *r, size_t d, const view *w)
{
    const vibopt_problem *p = r->p[d];
    int col = (r->ndesigns == 2 && d == 0) ? VO_C_BEFORE : VO_C_AFTER;
    int last = d + 1 == r->ndesigns;
    plcol0(col);
    for (size_t i = 0; i < p->nmounts; i++) {
        PLFLT x = len(r, p->mounts[i].pos[w->ax]), y = len(r, p->mounts[i].pos[w->ay]);
        plssym(0, 1.6);
        plpoin(1, &x, &y, last ? 17 : 4);
        if (last && r->ndesigns == 2) {
            /* where the mount moved from */
            PLFLT lx[2] = {len(r, r->p[0]->mounts[i].pos[w->ax]), x};
            PLFLT ly[2] = {len(r, r->p[0]->mounts[i].pos[w->ay]), y};
            pllsty(3);
            plline(2, lx, ly);
            pllsty(1);
        }
    }
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(r->a[d], b);
        if (!c->ok)
            continue;
        PLFLT x = len(r, c->position[w->ax]), y = len(r, c->position[w->ay]);
        PLFLT x0, x1, y0, y1;
        plgvpw(&x0, &x1, &y0, &y1);
        vo_plot_diamond(x, y, 0.018 * (x1 - x0), 0.018 * (y1 - y0), last);
    }
}

/* The part of the line p + s u (view coordinates, the file's length unit) inside the plot window, shrunk by 4 %
 * so that its label stays inside: 0 when it misses the window. */
static int clip_line(const double p[2], const double u[2], double s[2])
{
    PLFLT lo[2], hi[2];
    plgvpw(&lo[0], &hi[0], &lo[1], &hi[1]);
    s[0] = -HUGE_VAL;
    s[1] = HUGE_VAL;
    for (int i = 0; i < 2; i++) {
        double m = 0.04 * (hi[i] - lo[i]), a = lo[i] + m, b = hi[i] - m;
        if (fabs(u[i]) < 1e-12) {
            if (p[i] < a || p[i] > b)
                return 0;
            continue;
        }
        double t0 = (a - p[i]) / u[i], t1 = (b - p[i]) / u[i];
        s[0] = fmax(s[0], fmin(t0, t1));
        s[1] = fmin(s[1], fmax(t0, t1));
    }
    return s[0] < s[1];
}

/* An axis through the global point pt along the unit vector dir, labelled at one end; seen
 * nearly end-on (under 15 deg to the view direction) it is a ringed point. */
static void draw_axis(const vo_rep *r, const double pt[3], const double dir[3], const view *w,
                      int style, int at_start, const char *label)
{
    double p[2] = {len(r, pt[w->ax]), len(r, pt[w->ay])}, u[2] = {dir[w->ax], dir[w->ay]}, s[2];
    double len = sqrt(u[0] * u[0] + u[1] * u[1]);
    if (len < sin(15 * VO_PI / 180)) {
        PLFLT x = p[0], y = p[1];
        plssym(0, 2.4);
        plpoin(1, &x, &y, 4);
        plptex(x, y, 0, 0, -0.3, label);
        return;
    }
    u[0] /= len;
    u[1] /= len;
    if (!clip_line(p, u, s))
        return;
    PLFLT x[2] = {p[0] + s[0] * u[0], p[0] + s[1] * u[0]};
    PLFLT y[2] = {p[1] + s[0] * u[1], p[1] + s[1] * u[1]};
    pllsty(style);
    plline(2, x, y);
    pllsty(1);
    if (at_start)
        plptex(x[0], y[0], u[0], u[1], 0.0, label);
    else
        plptex(x[1], y[1], u[0], u[1], 1.0, label);
}

/* The TRA (fixed by the inertia: drawn once) and each design's roll mode axis. */
static void draw_tra(const vo_rep *r, const view *w)
{
    for (size_t d = 0; d < r->ndesigns; d++)
        if (!vibopt_analysis_tra(r->a[d]))
            return;
    size_t last = r->ndesigns - 1;
    const vibopt_tra *t = vibopt_analysis_tra(r->a[last]);
    plschr(0, 0.6);
    plwidth(1.5);
    plcol0(VO_C_PURPLE);
    draw_axis(r, r->p[last]->bodies[t->body].cog, t->direction, w, 1, 0, "TRA");
    plwidth(1.0);
    for (size_t d = 0; d < r->ndesigns; d++) {
        const vibopt_tra *m = vibopt_analysis_tra(r->a[d]);
        plcol0((r->ndesigns == 2 && d == 0) ? VO_C_BEFORE : VO_C_AFTER);
        draw_axis(r, m->axis_point, m->mode_axis, w, 2, 1, d == last ? "roll mode axis" : "");
    }
}

/* Length of the prefix of a and b up to and including their last common '-' or '_'. */
static size_t name_stem(const char *a, const char *b)
{
    size_t n = 0;
    for (size_t i = 0; a[i] && a[i] == b[i]; i++)
        if (a[i] == '-' || a[i] == '_')
            n = i + 1;
    return n;
}

/* The names of the mounts of p at mount i's point in this view ("front-left/right" for a
 * mirror pair seen from the side); 0 when an earlier mount carries the label. */
static int mount_names(const vibopt_problem *p, size_t i, const view *w, char *out, size_t len)
{
    const char *first = p->mounts[i].name;
    if (hidden_behind(p, i, w))
        return 0;
    snprintf(out, len, "%s", first);
    for (size_t j = i + 1; j < p->nmounts; j++)
        if (fabs(p->mounts[j].pos[w->ax] - p->mounts[i].pos[w->ax]) < 0.02 &&
            fabs(p->mounts[j].pos[w->ay] - p->mounts[i].pos[w->ay]) < 0.02) {
            size_t used = strlen(out), stem = name_stem(first, p->mounts[j].name);
            snprintf(out + used, len - used, "%s%s", stem ? "/" : ", ",
                     p->mounts[j].name + stem);
        }
    return 1;
}

/* "COG", or "COG engine" when there are several bodies. */
static void body_label(const vibopt_problem *p, size_t b, const char *what, char *out,
                       size_t len)
{
    if (p->nbodies > 1)
        snprintf(out, len, "%s %s", what, p->bodies[b].name);
    else
        snprintf(out, len, "%s", what);
}

/* Every label of the view, after the markers are drawn: COG above its cross, CoS below its
 * diamond, each mount's name beside it, none over another or over a marker. */
static void draw_labels(const vo_rep *r, const view *w, int nx, int ny)
{
    vo_labels L;
    const vibopt_problem *p = r->p[r->ndesigns - 1];
    const vibopt_analysis *a = r->a[r->ndesigns - 1];
    char names[256];
    vo_labels_init(&L, 0.65, nx, ny); /* one character size for every label */
    for (size_t d = 0; d < r->ndesigns; d++)
        for (size_t i = 0; i < r->p[d]->nmounts; i++)
            vo_labels_marker(&L, len(r, r->p[d]->mounts[i].pos[w->ax]),
                             len(r, r->p[d]->mounts[i].pos[w->ay]), 1.3, 0.8);
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(a, b);
        vo_labels_marker(&L, len(r, p->bodies[b].cog[w->ax]), len(r, p->bodies[b].cog[w->ay]),
                         1.7, 1.0);
        if (c->ok)
            vo_labels_marker(&L, len(r, c->position[w->ax]), len(r, c->position[w->ay]), 1.0,
                             0.5);
    }
    plcol0(VO_C_FG);
    for (size_t b = 0; b < p->nbodies; b++) {
        body_label(p, b, "COG", names, sizeof names);
        vo_labels_put(&L, len(r, p->bodies[b].cog[w->ax]), len(r, p->bodies[b].cog[w->ay]),
                      names, "aegrlbfh");
    }
    plcol0(VO_C_AFTER);
    for (size_t b = 0; b < p->nbodies; b++) {
        const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(a, b);
        body_label(p, b, "CoS", names, sizeof names);
        if (c->ok)
            vo_labels_put(&L, len(r, c->position[w->ax]), len(r, c->position[w->ay]), names,
                          "bfhlrage");
    }
    for (size_t i = 0; i < p->nmounts; i++)
        if (mount_names(p, i, w, names, sizeof names))
            vo_labels_put(&L, len(r, p->mounts[i].pos[w->ax]), len(r, p->mounts[i].pos[w->ay]),
                          names, "rlaebfgh");
    plschr(0, 0.8);
}

static void legend_line(const vo_rep *r)
{
    char buf[256];
    if (r->ndesigns == 2)
        snprintf(buf, sizeof buf, "hollow blue: %s, filled orange: %s, dotted: move", r->label[0],
                 r->label[1]);
    else
        snprintf(buf, sizeof buf, "dots: mounts");
    plcol0(VO_C_FG);
    plschr(0, 0.7);
    plmtex("b", 5.0, 0.5, 0.5, buf);
    plmtex("b", 6.3, 0.5, 0.5, "diamond: centre of stiffness (CoS); box: body of equal inertia");
    plschr(0, 0.8);
}

vibopt_status vo_plot_layout(const vo_rep *r, size_t idx, const char *file)
{
    (void)idx;
    static const view views[2] = {
        {0, 1, "Top view (looking down -z)", "x (@L)", "y (@L)"},
        {0, 2, "Side view (looking along +y)", "x (@L)", "z (@L)"}};
    char xl[32], yl[32];
    vo_plot pl;
    vibopt_status st = vo_plot_begin(&pl, r->dir, file, 1000, 480, 2, 1, r->err);
    if (st != VIBOPT_OK)
        return st;
    for (int v = 0; v < 2; v++) {
        double lim[4];
        view_range(r, &views[v], lim);
        plcol0(VO_C_FG);
        plsxax(6, 0); /* plain tick labels (-250, 0, 250), no "x10^3" */
        plsyax(6, 0);
        plenv(lim[0], lim[1], lim[2], lim[3], 1, 0);
        vo_rep_unitstr(xl, sizeof xl, r->p[0], views[v].xl);
        vo_rep_unitstr(yl, sizeof yl, r->p[0], views[v].yl);
        pllab(xl, yl, views[v].title);
        draw_bodies(r, &views[v]);
        for (size_t d = 0; d < r->ndesigns; d++)
            draw_design(r, d, &views[v]);
        draw_tra(r, &views[v]);
        draw_labels(r, &views[v], 2, 1);
        if (v == 1)
            legend_line(r);
    }
    return vo_plot_end(&pl, r->err);
}
