/* model/plausible.c: warnings about the classic slips that still make a valid file (README,
 * "Plausibility warnings"): the numbers are accepted, but a person should look again. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"

/* Thresholds: far outside any car or truck powertrain, well inside the slips they catch
 * (a factor of 1000 for mm read as m or N/mm read as N/m, 60 for rpm read as Hz). */
#define MASS_MIN 1.0            /* kg: a 0.192 kg "powertrain" is t or a typo */
#define GYRATION_MAX 5.0        /* m: sqrt(I / m); kg mm^2 read as kg m^2 gives ~300 m */
#define DISTANCE_MAX 20.0       /* m: a mount or COG this far out is mm read as m */
#define RATE_MIN 1000.0         /* N/m: engine mounts are 1e4 to 1e7 N/m */
#define IDLE_MAX 50.0           /* Hz: 3000 rpm; [750, 850] read as Hz gives 850 */
#define CRUISE_MAX 250.0        /* Hz: 15000 rpm */
#define RANGE_MAX 1000.0        /* Hz: a harmonic sweep beyond this was written in rpm */
#define SPEED_MAX 400.0         /* Hz: 24000 rpm; an order sweep's [600, 1000] read as Hz */
#define CURVE_REACH_MAX 0.5     /* m: no mount deflects this far; a table in mm read as m */
#define HYDRO_R_MAX 3.0         /* a one-pole hydromount's implied high-frequency ratio above
                                 * this overstates the rate far above fc (contract 10.3) */

static vibopt_status warn(vibopt_problem *p, vo_loc at, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

static vibopt_status warn(vibopt_problem *p, vo_loc at, const char *fmt, ...)
{
    char text[VO_ERRMSG_MAX];
    int n = snprintf(text, sizeof text, "%s:%d:%d: ", p->file ? p->file : "problem",
                     at.line > 0 ? at.line : 1, at.col > 0 ? at.col : 1);
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(text + n, sizeof text - (size_t)n, fmt, ap);
    va_end(ap);
    char **w = realloc(p->warnings, (p->nwarnings + 1) * sizeof *w);
    if (!w)
        return VIBOPT_ENOMEM;
    p->warnings = w;
    if (!(w[p->nwarnings] = strdup(text)))
        return VIBOPT_ENOMEM;
    p->nwarnings++;
    return VIBOPT_OK;
}

static double norm3(const double v[3]) { return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

/* Bodies written in bodies: (the links' follow them, one each: contract 10.5). */
static size_t written_bodies(const vibopt_problem *p)
{
    size_t links = 0;
    for (size_t i = 0; i < p->nmounts; i++)
        links += p->mounts[i].link_end == 1;
    return p->nbodies - links;
}

/* The key path of body b or mount i as the file writes it: bodies[b] or links[k], mounts[i]
 * or links[k].bushings.from|to (into buf, returned). */
static const char *body_path(const vibopt_problem *p, size_t b, char *buf, size_t len)
{
    size_t nw = written_bodies(p);
    snprintf(buf, len, b < nw ? "bodies[%zu]" : "links[%zu]", b < nw ? b : b - nw);
    return buf;
}

static const char *mount_path(const vibopt_problem *p, size_t i, char *buf, size_t len)
{
    const vo_mount *m = &p->mounts[i];
    if (!m->link_end) {
        snprintf(buf, len, "mounts[%zu]", i);
        return buf;
    }
    char lk[32];
    snprintf(buf, len, "%s.bushings.%s", body_path(p, m->body, lk, sizeof lk),
             m->link_end == 1 ? "from" : "to");
    return buf;
}

static vibopt_status check_bodies(vibopt_problem *p)
{
    size_t nw = written_bodies(p);
    for (size_t b = 0; b < p->nbodies; b++) {
        const vo_body *bd = &p->bodies[b];
        double imax = fmax(bd->J[0], fmax(bd->J[4], bd->J[8]));
        char at[48];
        body_path(p, b, at, sizeof at);
        if (bd->mass < MASS_MIN && b < nw) /* a link's rod is light */
            VO_TRY(warn(p, bd->loc, "%s.mass: %g kg is very light for a powertrain "
                        "(bare masses are kg; was it tonnes?)", at, bd->mass));
        if (sqrt(imax / bd->mass) > GYRATION_MAX)
            VO_TRY(warn(p, bd->loc, "%s.inertia: a radius of gyration of %.3g m for "
                        "%g kg: bare inertias are kg*m^2 (were they kg*mm^2? write the unit)",
                        at, sqrt(imax / bd->mass), bd->mass));
        if (norm3(bd->cog) > DISTANCE_MAX)
            VO_TRY(warn(p, bd->loc, "%s.cog: %.4g m from the origin: bare lengths are "
                        "metres (for mm add units: {length: mm})", at, norm3(bd->cog)));
    }
    return VIBOPT_OK;
}

static vibopt_status check_mounts(vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++) {
        const vo_mount *m = &p->mounts[i];
        const double *g = p->bodies[m->body].cog;
        double d[3] = {m->pos[0] - g[0], m->pos[1] - g[1], m->pos[2] - g[2]};
        /* the stiffest axis: one soft or zero axis is a design choice (a torque rod) */
        double kmax = fmax(m->k[0], fmax(m->k[1], m->k[2]));
        char at[64];
        mount_path(p, i, at, sizeof at);
        if (norm3(d) > DISTANCE_MAX)
            VO_TRY(warn(p, m->loc, "%s.position: %.4g m from the COG of %s: bare "
                        "lengths are metres (for mm add units: {length: mm})", at, norm3(d),
                        p->bodies[m->body].name));
        if (kmax > 0 && kmax < RATE_MIN)
            VO_TRY(warn(p, m->loc, "%s.stiffness: rates of at most %g N/m are very "
                        "soft for an engine mount: bare rates are N/m (for N/mm add units: "
                        "{stiffness: N/mm})", at, kmax));
    }
    return VIBOPT_OK;
}

/* How far a law reaches: its largest |deflection| point or gap edge, m (0 when linear). */
static double law_reach(const vo_law *L)
{
    switch (L->kind) {
    case VO_LAW_SNUBBER:
        return fmax(-L->gap_lo, L->gap_hi);
    case VO_LAW_TABLE:
        return fmax(-L->d[0], L->d[L->npts - 1]);
    case VO_LAW_LINEAR:
        break;
    }
    return 0;
}

static vibopt_status check_curves(vibopt_problem *p)
{
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++) {
            const vo_law *L = &p->mounts[i].law[a];
            char at[64];
            if (law_reach(L) > CURVE_REACH_MAX)
                VO_TRY(warn(p, (vo_loc){L->line, L->col}, "%s.curves.%c: reaches "
                            "%.4g m of deflection: bare lengths are metres (for mm add units: "
                            "{length: mm})", mount_path(p, i, at, sizeof at), "uvw"[a],
                            law_reach(L)));
        }
    return VIBOPT_OK;
}

/* The one-pole hydromount's r = g(inf) follows from its peak loss angle alone; a large one
 * (50 deg gives 7.5) makes the mount that much stiffer at every high frequency. One warning
 * per form written (a form given for every axis is one), an amplitude list's entries
 * each; owner is the key path of the dynamic: block's holder. */
static vibopt_status warn_one_pole(vibopt_problem *p, const char *owner, const char *axis,
                                   const char *entry, const vo_dyn *d)
{
    if (d->kind != VO_DYN_HYDRO || !(d->r > HYDRO_R_MAX))
        return VIBOPT_OK;
    return warn(p, (vo_loc){d->line, d->col}, "%s.dynamic: the one-pole "
                "hydromount of %s%s (peak loss angle %.3g deg at %.4g Hz) implies a "
                "high-frequency ratio r = %.2g (above %g): far above fc = %.4g Hz its "
                "storage rate is %.2g times the static; check the loss angle or give a "
                "measured table", owner, axis, entry,
                d->phi_max * 180 / VO_PI, d->f_peak, d->r,
                HYDRO_R_MAX, d->fc, d->r);
}

/* Where the inertia track's storage ratio is negative. Its g simplifies to (1 - r x^2 +
 * 2 i zeta r x) / (1 - x^2 + 2 i zeta x) (b drops out), so with y = x^2 the sign of Re g is
 * that of r y^2 - (1 + r - 4 zeta^2 r) y + 1: negative between its two roots, which are
 * real and positive when zeta < (1 - 1/sqrt r) / 2. Re g is stationary only at y = 1 +- 2
 * zeta, so its minimum is at one of those. Returns 0 when Re g >= 0 at every frequency;
 * else the band (Hz), the least Re g and its frequency. */
static int track_negative_band(const vo_dyn *d, double band[2], double *gmin, double *fmin)
{
    double r = d->r, z2 = d->zeta * d->zeta, B = 1 + r - 4 * z2 * r, disc = B * B - 4 * r;
    if (d->kind != VO_DYN_TRACK || !(B > 0) || !(disc > 0))
        return 0;
    double hi = (B + sqrt(disc)) / (2 * r), lo = 1 / (r * hi); /* product of the roots 1/r */
    band[0] = d->ft * sqrt(lo);
    band[1] = d->ft * sqrt(hi);
    *gmin = HUGE_VAL;
    for (int s = -1; s <= 1; s += 2) {
        double y = 1 + 2 * s * d->zeta, re, im;
        if (!(y > 0))
            continue;
        vo_dyn_g(d, d->ft * sqrt(y), &re, &im);
        if (re < *gmin) {
            *gmin = re;
            *fmin = d->ft * sqrt(y);
        }
    }
    return 1;
}

/* The inertia track's form is the contract's (10.3), but with a light track damping its
 * storage rate is negative over a band: the mount pushes as it is compressed there. */
static vibopt_status warn_track(vibopt_problem *p, const char *owner, const char *axis,
                                const char *entry, const vo_dyn *d)
{
    double band[2], gmin = 0, fmin = 0;
    if (!track_negative_band(d, band, &gmin, &fmin))
        return VIBOPT_OK;
    return warn(p, (vo_loc){d->line, d->col}, "%s.dynamic: the inertia-track hydromount of "
                "%s%s (track_frequency %.4g Hz, track_damping %.3g, high_frequency_ratio "
                "%.3g) has a negative storage rate from %.4g Hz to %.4g Hz, Re g down to "
                "%.4g at %.4g Hz: its track damping is below (1 - 1/sqrt r) / 2 = %.3g; "
                "check the damping or give a measured table", owner, axis, entry, d->ft,
                d->zeta, d->r, band[0], band[1], gmin, fmin, (1 - 1 / sqrt(d->r)) / 2);
}

/* The three axes' forms d of one dynamic: block held by owner */
static vibopt_status check_hydro_forms(vibopt_problem *p, const char *owner, const vo_dyn *d)
{
    for (int a = 0; a < 3; a++) {
        int dup = 0, every = 1;
        for (int b = 0; b < 3; b++) {
            int same = d[b].kind == d[a].kind && d[b].line == d[a].line &&
                       d[b].col == d[a].col;
            dup |= b < a && same;
            every &= same;
        }
        if (dup)
            continue;
        char axis[16], entry[48] = "";
        snprintf(axis, sizeof axis, every ? "every axis" : "axis %c", "uvw"[a]);
        VO_TRY(warn_one_pole(p, owner, axis, "", &d[a]));
        VO_TRY(warn_track(p, owner, axis, "", &d[a]));
        for (size_t e = 0; d[a].kind == VO_DYN_AMPL && e < d[a].nampl; e++) {
            snprintf(entry, sizeof entry, ", amplitude entry %zu", e);
            VO_TRY(warn_one_pole(p, owner, axis, entry, &d[a].entry[e]));
            VO_TRY(warn_track(p, owner, axis, entry, &d[a].entry[e]));
        }
    }
    return VIBOPT_OK;
}

/* 1 when a mount's (or its attachment's) forms are the part forms d (a mount that names
 * the part took them; its warnings name the mount) */
static int taken_by_a_mount(const vibopt_problem *p, const vo_dyn *d)
{
    for (size_t i = 0; i < p->nmounts; i++)
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                const vo_dyn *m[2] = {&p->mounts[i].dyn[b], &p->mounts[i].att.dyn[b]};
                for (int k = 0; k < 2; k++)
                    if (d[a].kind != VO_DYN_NONE && m[k]->kind == d[a].kind &&
                        m[k]->line == d[a].line && m[k]->col == d[a].col)
                        return 1;
            }
    return 0;
}

/* Every dynamic: block a mount can run on: the mounts' own and their attachments', and the
 * catalogue parts' and their attachments' (contract 10.3: --check warns of every one-pole
 * form whose r exceeds 3, and of every inertia-track form whose storage rate goes negative) */
static vibopt_status check_hydro(vibopt_problem *p)
{
    char at[96], m[64];
    for (size_t i = 0; i < p->nmounts; i++) {
        mount_path(p, i, m, sizeof m);
        VO_TRY(check_hydro_forms(p, m, p->mounts[i].dyn));
        snprintf(at, sizeof at, "%s.attachment", m);
        if (p->mounts[i].att.present)
            VO_TRY(check_hydro_forms(p, at, p->mounts[i].att.dyn));
    }
    for (size_t q = 0; q < p->design.nparts; q++) {
        const vo_part *pt = &p->design.parts[q];
        snprintf(m, sizeof m, "design.catalogue[%zu]", q);
        if (!taken_by_a_mount(p, pt->dyn))
            VO_TRY(check_hydro_forms(p, m, pt->dyn));
        snprintf(at, sizeof at, "%s.attachment", m);
        if (pt->att.present && !taken_by_a_mount(p, pt->att.dyn))
            VO_TRY(check_hydro_forms(p, at, pt->att.dyn));
    }
    return VIBOPT_OK;
}

static vibopt_status check_speeds(vibopt_problem *p)
{
    const vo_engine *e = &p->engine;
    if (e->present && e->has_idle && e->idle[1] > IDLE_MAX)
        VO_TRY(warn(p, e->idle_loc, "engine.idle: up to %g Hz (%g rpm): bare speeds are Hz; "
                    "write the unit, e.g. [750 rpm, 850 rpm]", e->idle[1], 60 * e->idle[1]));
    if (e->present && e->has_cruise && e->cruise[1] > CRUISE_MAX)
        VO_TRY(warn(p, e->cruise_loc, "engine.cruise: up to %g Hz (%g rpm): bare speeds are "
                    "Hz; write the unit, e.g. [2000 rpm, 3000 rpm]", e->cruise[1],
                    60 * e->cruise[1]));
    for (size_t i = 0; i < p->nharmonics; i++)
        if (p->harmonics[i].is_order) {   /* an order sweep's speeds, as engine.cruise's */
            if (p->harmonics[i].speed[1] > SPEED_MAX)
                VO_TRY(warn(p, p->harmonics[i].loc, "harmonics[%zu].speed: up to %g Hz (%g "
                            "rpm): bare speeds are Hz; write the unit, e.g. [600 rpm, 1000 "
                            "rpm]", i, p->harmonics[i].speed[1], 60 * p->harmonics[i].speed[1]));
        } else if (p->harmonics[i].range[1] > RANGE_MAX)
            VO_TRY(warn(p, p->harmonics[i].loc, "harmonics[%zu].range: up to %g Hz: was it "
                        "written in rpm? write the unit (rpm)", i, p->harmonics[i].range[1]));
    return VIBOPT_OK;
}

vibopt_status vo_plausibility(vibopt_problem *p)
{
    VO_TRY(check_bodies(p));
    VO_TRY(check_mounts(p));
    VO_TRY(check_curves(p));
    VO_TRY(check_hydro(p));
    VO_TRY(check_speeds(p));
    if (p->gravity[2] > 0)
        VO_TRY(warn(p, p->gravity_loc, "gravity: points up (+z); z is up in the global frame, "
                    "so gravity is normally [0, 0, -9.80665]"));
    return VIBOPT_OK;
}

size_t vibopt_problem_warning_count(const vibopt_problem *p) { return p ? p->nwarnings : 0; }

const char *vibopt_problem_warning(const vibopt_problem *p, size_t i)
{
    return p && i < p->nwarnings ? p->warnings[i] : NULL;
}
