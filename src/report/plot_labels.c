/* report/plot_labels.c: plot labels placed so that none overlaps another label, a marker
 * or the frame (the layout views' COG, CoS and mount names). */
#include <math.h>
#include <string.h>
#include <plplot.h>
#include "report/report_impl.h"

void vo_labels_init(vo_labels *L, double chr, int nx, int ny)
{
    /* PLplot gives a character's height in mm; the viewport's size in mm follows from the
     * subpage (the page holds nx x ny of them) and its normalised device coordinates */
    PLFLT def, ht, sx0, sx1, sy0, sy1, vx0, vx1, vy0, vy1, w[4];
    plgvpw(&w[0], &w[1], &w[2], &w[3]);
    plschr(0, chr);
    plgchr(&def, &ht);
    plgspa(&sx0, &sx1, &sy0, &sy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    double wmm = (vx1 - vx0) * (sx1 - sx0) * nx, hmm = (vy1 - vy0) * (sy1 - sy0) * ny;
    double wx = wmm > 0 ? (w[1] - w[0]) / wmm : 0;
    double wy = hmm > 0 ? (w[3] - w[2]) / hmm : 0;
    vo_labels_setup(L, 0.62 * ht * wx, 1.3 * ht * wy, w);
}

void vo_labels_setup(vo_labels *L, double cw, double ch, const double lim[4])
{
    L->n = 0;
    L->cw = cw;   /* an average sans-serif character */
    L->ch = ch;   /* its height with some line spacing */
    for (int i = 0; i < 4; i++)
        L->lim[i] = lim[i];
}

static void add(vo_labels *L, vo_lbox b)
{
    if (L->n < VO_LABEL_BOXES)
        L->box[L->n++] = b;
}

void vo_labels_marker(vo_labels *L, double x, double y, double rx, double ry)
{
    add(L, (vo_lbox){x - rx * L->cw, x + rx * L->cw, y - ry * L->ch, y + ry * L->ch});
}

static int inside(const vo_labels *L, const vo_lbox *b)
{
    return b->x0 >= L->lim[0] && b->x1 <= L->lim[1] && b->y0 >= L->lim[2] && b->y1 <= L->lim[3];
}

double vo_labels_overlap(const vo_labels *L, const vo_lbox *b)
{
    double a = 0;
    for (size_t i = 0; i < L->n; i++) {
        const vo_lbox *o = &L->box[i];
        double w = fmin(b->x1, o->x1) - fmax(b->x0, o->x0);
        double h = fmin(b->y1, o->y1) - fmax(b->y0, o->y0);
        if (w > 0 && h > 0)
            a += w * h;
    }
    return a;
}

/* Box of a w x h label beside (x, y) at place c: r l a b (right, left, above, below),
 * e f (above, below, starting at x), g h (above, below, ending at x); ring k = 0, 1, ...
 * moves it one line height farther out. */
static vo_lbox place(char c, double x, double y, double w, double h, double gap, int k)
{
    gap += k * 0.5 * h;
    double up[2] = {y + (0.6 + k) * h, y + (1.6 + k) * h};
    double dn[2] = {y - (1.6 + k) * h, y - (0.6 + k) * h};
    switch (c) {
    case 'r': return (vo_lbox){x + gap, x + gap + w, y - h / 2, y + h / 2};
    case 'l': return (vo_lbox){x - gap - w, x - gap, y - h / 2, y + h / 2};
    case 'a': return (vo_lbox){x - w / 2, x + w / 2, up[0], up[1]};
    case 'e': return (vo_lbox){x, x + w, up[0], up[1]};
    case 'f': return (vo_lbox){x, x + w, dn[0], dn[1]};
    case 'g': return (vo_lbox){x - w, x, up[0], up[1]};
    case 'h': return (vo_lbox){x - w, x, dn[0], dn[1]};
    default: return (vo_lbox){x - w / 2, x + w / 2, dn[0], dn[1]};
    }
}

/* Box b moved (not resized) into the window, a box wider or taller than it at its low edge:
 * a label is never drawn across the frame or off the page. */
static vo_lbox clamp_box(const vo_labels *L, vo_lbox b)
{
    double dx = b.x0 < L->lim[0] ? L->lim[0] - b.x0 : b.x1 > L->lim[1] ? L->lim[1] - b.x1 : 0;
    double dy = b.y0 < L->lim[2] ? L->lim[2] - b.y0 : b.y1 > L->lim[3] ? L->lim[3] - b.y1 : 0;
    b.x0 += dx;
    b.x1 += dx;
    b.y0 += dy;
    b.y1 += dy;
    if (b.x0 < L->lim[0]) { /* wider than the window */
        b.x1 += L->lim[0] - b.x0;
        b.x0 = L->lim[0];
    }
    if (b.y0 < L->lim[2]) {
        b.y1 += L->lim[2] - b.y0;
        b.y0 = L->lim[2];
    }
    return b;
}

vo_lbox vo_labels_place(vo_labels *L, double x, double y, size_t nchars, const char *order)
{
    double w = L->cw * (double)nchars, h = L->ch, gap = 0.8 * L->cw;
    vo_lbox pick = place(order[0], x, y, w, h, gap, 0);
    double best = INFINITY;
    /* the nearest ring first: a label stays next to its point when it can */
    for (int k = 0; k < 3 && best > 0; k++)
        for (const char *o = order; *o && best > 0; o++) {
            vo_lbox b = place(*o, x, y, w, h, gap, k);
            double a = inside(L, &b) ? vo_labels_overlap(L, &b) : INFINITY;
            if (a < best) {
                best = a;
                pick = b;
            }
        }
    if (!isfinite(best)) /* no place beside the point lies inside: shift the first into it */
        pick = clamp_box(L, pick);
    add(L, pick);
    return pick;
}

void vo_labels_put(vo_labels *L, double x, double y, const char *text, const char *order)
{
    vo_lbox b = vo_labels_place(L, x, y, strlen(text), order);
    /* plptex's reference point is the middle of the text's left edge here (just 0) */
    plptex(b.x0, 0.5 * (b.y0 + b.y1), 1, 0, 0, text);
}
