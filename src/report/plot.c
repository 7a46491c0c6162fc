/* report/plot.c: PLplot (cairo SVG) on a private stream per plot, written through a rename. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <plplot.h>
#include "core/parallel.h"
#include "report/report_impl.h"

#ifndef VO_PLOT_DEVICE
#define VO_PLOT_DEVICE "svgcairo"   /* -DVO_PLOT_DEVICE=\"pngcairo\" to look at plots */
#endif

/* White background, black text, then the report's colours (see VO_C_*). */
static const PLINT pal[VO_C_NCOLORS][3] = {
    {255, 255, 255}, {0, 0, 0},       {150, 150, 150}, {60, 110, 200},
    {220, 80, 30},   {30, 150, 70},   {255, 215, 200}, {200, 220, 250},
    {235, 235, 235}, {130, 60, 160},  {250, 170, 140}, {150, 185, 240}};

/* 1 when PLplot has the device: an unknown device would make plinit ask on stdin. */
static int have_device(const char *dev)
{
    enum { MAXDEV = 128 };
    const char *menu[MAXDEV], *names[MAXDEV];
    const char **pm = menu, **pn = names;
    int n = MAXDEV;
    plgDevs(&pm, &pn, &n);
    for (PLINT i = 0; i < n && i < MAXDEV; i++)
        if (names[i] && strcmp(names[i], dev) == 0)
            return 1;
    return 0;
}

vibopt_status vo_plot_begin(vo_plot *pl, const char *dir, const char *name, int w, int h,
                            int nx, int ny, char *err)
{
    PLINT r[VO_C_NCOLORS], g[VO_C_NCOLORS], b[VO_C_NCOLORS];
    pl->open = 0;
    /* PLplot's current stream is global: one plot at a time in the process (study variants
     * write their reports side by side); held until vo_plot_end */
    vo_serial_lock();
    if (!have_device(VO_PLOT_DEVICE)) {
        vo_serial_unlock();
        return vo_set_error(err, VIBOPT_EIO, "%s/%s: PLplot has no %s device (install the "
                            "PLplot cairo driver, plplot-driver-cairo)", dir, name,
                            VO_PLOT_DEVICE);
    }
    vibopt_status st = vo_outfile_open(&pl->out, dir, name, err);
    if (st != VIBOPT_OK) {
        vo_serial_unlock();
        return st;
    }
    /* PLplot writes the file itself: keep only the temporary's name */
    fclose(pl->out.f);
    pl->out.f = NULL;
    PLINT old, strm;
    plgstrm(&old);
    plmkstrm(&strm);
    pl->old_stream = (int)old;
    pl->stream = (int)strm;
    for (int i = 0; i < VO_C_NCOLORS; i++) {
        r[i] = pal[i][0];
        g[i] = pal[i][1];
        b[i] = pal[i][2];
    }
    plsdev(VO_PLOT_DEVICE);
    plsfnam(pl->out.tmp);
    plspage(0, 0, (PLINT)w, (PLINT)h, 0, 0);
    plscmap0(r, g, b, VO_C_NCOLORS);
    plssub((PLINT)nx, (PLINT)ny);
    plinit();
    plfontld(1);
    plschr(0, 0.8);
    plcol0(VO_C_FG);
    pl->open = 1;
    return VIBOPT_OK;
}

/* cairo names an SVG's drawing group after a counter of the whole process ("surface51"):
 * the name would tell how many plots this process drew before, so that the bytes of a plot
 * depended on what ran before it (study variants side by side, or on another MPI rank).
 * Renumbered by first appearance within the file (surface1, ...). 0 when done. */
static int svg_renumber(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return -1;
    char *buf = NULL;
    long n = -1;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0)
        buf = malloc((size_t)n + 1);
    size_t got = buf ? fread(buf, 1, (size_t)n, f) : 0;
    fclose(f);
    if (!buf || got != (size_t)n) {
        free(buf);
        return -1;
    }
    buf[n] = '\0';
    f = fopen(path, "wb");
    if (!f) {
        free(buf);
        return -1;
    }
    enum { MAXIDS = 256 };
    unsigned long ids[MAXIDS];
    size_t nids = 0;
    const char *p = buf, *hit;
    while ((hit = strstr(p, "surface")) != NULL) {
        const char *d = hit + 7, *e = d;
        while (*e >= '0' && *e <= '9')
            e++;
        fwrite(p, 1, (size_t)(d - p), f);
        if (e > d) {
            unsigned long id = strtoul(d, NULL, 10);
            size_t k = 0;
            while (k < nids && ids[k] != id)
                k++;
            if (k == nids && nids < MAXIDS)
                ids[nids++] = id;
            fprintf(f, "%zu", k + 1);
        }
        p = e;
    }
    fputs(p, f);
    free(buf);
    return fclose(f) == 0 ? 0 : -1;
}

vibopt_status vo_plot_end(vo_plot *pl, char *err)
{
    if (!pl->open)
        return VIBOPT_OK;
    plend1();
    plsstrm((PLINT)pl->old_stream);
    pl->open = 0;
    vo_serial_unlock();
    FILE *f = fopen(pl->out.tmp, "rb");
    long size = -1;
    if (f && fseek(f, 0, SEEK_END) == 0)
        size = ftell(f);
    if (f)
        fclose(f);
    if (size <= 0) {
        remove(pl->out.tmp);
        return vo_set_error(err, VIBOPT_EIO, "%s: PLplot (svgcairo) wrote nothing",
                            pl->out.path);
    }
    if (strstr(VO_PLOT_DEVICE, "svg") && svg_renumber(pl->out.tmp) != 0) {
        remove(pl->out.tmp);
        return vo_set_error(err, VIBOPT_EIO, "%s: cannot rewrite the plot: %s", pl->out.path,
                            strerror(errno));
    }
    if (rename(pl->out.tmp, pl->out.path) != 0) {
        int e = errno;
        remove(pl->out.tmp);
        return vo_set_error(err, VIBOPT_EIO, "%s: cannot rename into place: %s", pl->out.path,
                            strerror(e));
    }
    return VIBOPT_OK;
}

void vo_plot_range(const double *v, size_t n, double frac, double *lo, double *hi)
{
    double a = INFINITY, b = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i]))
            continue;
        a = v[i] < a ? v[i] : a;
        b = v[i] > b ? v[i] : b;
    }
    if (!(a <= b)) {
        a = 0;
        b = 1;
    }
    double span = b - a, mag = fmax(fabs(a), fabs(b));
    if (span <= 1e-12 * mag || span == 0) {
        /* a flat series still needs a visible span */
        span = mag > 0 ? 0.1 * mag : 1;
        a -= span / 2;
        b += span / 2;
    }
    *lo = a - frac * span;
    *hi = b + frac * span;
}

void vo_plot_frame(double xlo, double xhi, double ylo, double yhi, double right,
                   const char *xopt, const char *yopt)
{
    pladv(0);
    plvpor(0.14, 0.97 - right, 0.15, 0.88);
    plwind(xlo, xhi, ylo, yhi);
    plcol0(VO_C_FG);
    plbox(xopt, 0, 0, yopt, 0, 0);
}

void vo_plot_diamond(double x, double y, double rx, double ry, int filled)
{
    PLFLT px[5] = {x - rx, x, x + rx, x, x - rx}, py[5] = {y, y + ry, y, y - ry, y};
    if (filled)
        plfill(4, px, py);
    plline(5, px, py);
}
