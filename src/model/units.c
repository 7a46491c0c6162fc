/* model/units.c: unit-suffixed numbers ("150 N/mm", "750 rpm", "12 deg") converted to SI. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/units.h"

#define VO_PI 3.14159265358979323846
#define LBF 4.4482216152605     /* N: 0.45359237 kg * 9.80665 m/s^2, exact by definition */
#define LB 0.45359237           /* kg */
#define INCH 0.0254             /* m */
#define UNIT_MAX 32             /* longest unit text we normalise */

typedef struct unit_def {
    vo_quantity q;
    const char *sym;            /* normalised: factors joined by '*', no blanks */
    double si;                  /* SI value of one unit */
} unit_def;

/* Every accepted unit. The first entry of each quantity is its SI unit. */
static const unit_def unit_table[] = {
    {VO_Q_LENGTH, "m", 1.0},
    {VO_Q_LENGTH, "mm", 1e-3},
    {VO_Q_LENGTH, "cm", 1e-2},
    {VO_Q_LENGTH, "in", INCH},
    {VO_Q_MASS, "kg", 1.0},
    {VO_Q_MASS, "g", 1e-3},
    {VO_Q_MASS, "lb", LB},
    {VO_Q_FORCE, "N", 1.0},
    {VO_Q_FORCE, "kN", 1e3},
    {VO_Q_FORCE, "lbf", LBF},
    {VO_Q_MOMENT, "N*m", 1.0},
    {VO_Q_MOMENT, "Nm", 1.0},       /* "Nm", "N.m": as written on drawings */
    {VO_Q_MOMENT, "N*mm", 1e-3},
    {VO_Q_MOMENT, "Nmm", 1e-3},
    {VO_Q_MOMENT, "kN*m", 1e3},
    {VO_Q_MOMENT, "kNm", 1e3},
    {VO_Q_MOMENT, "lbf*in", LBF * INCH},
    {VO_Q_STIFFNESS, "N/m", 1.0},
    {VO_Q_STIFFNESS, "N/mm", 1e3},
    {VO_Q_STIFFNESS, "kN/m", 1e3},
    {VO_Q_STIFFNESS, "kN/mm", 1e6},
    {VO_Q_STIFFNESS, "lbf/in", LBF / INCH},
    {VO_Q_ROT_STIFFNESS, "N*m/rad", 1.0},
    {VO_Q_ROT_STIFFNESS, "Nm/rad", 1.0},
    {VO_Q_ROT_STIFFNESS, "N*m/deg", 180.0 / VO_PI},
    {VO_Q_ROT_STIFFNESS, "N*mm/rad", 1e-3},
    {VO_Q_ROT_STIFFNESS, "kN*m/rad", 1e3},
    {VO_Q_DAMPING, "N*s/m", 1.0},
    {VO_Q_DAMPING, "N*s/mm", 1e3},
    {VO_Q_DAMPING, "kN*s/m", 1e3},
    {VO_Q_DAMPING, "lbf*s/in", LBF / INCH},
    {VO_Q_INERTIA, "kg*m^2", 1.0},
    {VO_Q_INERTIA, "kg*cm^2", 1e-4},
    {VO_Q_INERTIA, "kg*mm^2", 1e-6},
    {VO_Q_INERTIA, "lb*in^2", LB * INCH * INCH},
    {VO_Q_ACCELERATION, "m/s^2", 1.0},
    {VO_Q_ACCELERATION, "mm/s^2", 1e-3},
    {VO_Q_ACCELERATION, "g", 9.80665},
    {VO_Q_TIME, "s", 1.0},
    {VO_Q_TIME, "ms", 1e-3},
    {VO_Q_FREQUENCY, "Hz", 1.0},
    {VO_Q_FREQUENCY, "rpm", 1.0 / 60.0},
    {VO_Q_FREQUENCY, "RPM", 1.0 / 60.0},
    {VO_Q_FREQUENCY, "CPM", 1.0 / 60.0},
    {VO_Q_FREQUENCY, "cpm", 1.0 / 60.0},
    {VO_Q_FREQUENCY, "rad/s", 1.0 / (2.0 * VO_PI)},
    {VO_Q_ANGLE, "rad", 1.0},
    {VO_Q_ANGLE, "deg", VO_PI / 180.0},
    {VO_Q_PERCENT, "%", 0.01},
    {VO_Q_UNBALANCE, "kg*m", 1.0},
    {VO_Q_UNBALANCE, "kg*mm", 1e-3},
    {VO_Q_UNBALANCE, "g*cm", 1e-5},
    {VO_Q_UNBALANCE, "g*mm", 1e-6},
    {VO_Q_ROT_DAMPING, "N*m*s/rad", 1.0},
    {VO_Q_ROT_DAMPING, "Nm*s/rad", 1.0},
    {VO_Q_ROT_DAMPING, "N*mm*s/rad", 1e-3},
    {VO_Q_ROT_DAMPING, "N*m*s/deg", 180.0 / VO_PI},
};
#define N_UNITS (sizeof unit_table / sizeof unit_table[0])

typedef struct quantity_def {
    const char *name;           /* for messages */
    const char *a_name;         /* with its article */
    const char *key;            /* in the units: block, NULL when not settable */
    const char *accepted;       /* for messages */
} quantity_def;

static const quantity_def quantity_table[VO_NQUANTITIES] = {
    [VO_Q_NONE] = {"plain number", "a plain number", NULL, "(none)"},
    [VO_Q_LENGTH] = {"length", "a length", "length", "m mm cm in"},
    [VO_Q_MASS] = {"mass", "a mass", "mass", "kg g lb"},
    [VO_Q_FORCE] = {"force", "a force", "force", "N kN lbf"},
    [VO_Q_MOMENT] = {"moment", "a moment", "moment", "N*m N*mm kN*m lbf*in"},
    [VO_Q_STIFFNESS] = {"stiffness", "a stiffness", "stiffness", "N/m N/mm kN/m kN/mm lbf/in"},
    [VO_Q_ROT_STIFFNESS] = {"rotational stiffness", "a rotational stiffness",
                            "rotational_stiffness",
                            "N*m/rad N*m/deg N*mm/rad kN*m/rad"},
    [VO_Q_DAMPING] = {"damping", "a damping", "damping", "N*s/m N*s/mm kN*s/m lbf*s/in"},
    [VO_Q_INERTIA] = {"inertia", "an inertia", "inertia", "kg*m^2 kg*cm^2 kg*mm^2 lb*in^2"},
    [VO_Q_ACCELERATION] = {"acceleration", "an acceleration", "acceleration", "m/s^2 mm/s^2 g"},
    [VO_Q_TIME] = {"time", "a time", "time", "s ms"},
    [VO_Q_FREQUENCY] = {"frequency", "a frequency", "frequency", "Hz rpm CPM rad/s"},
    [VO_Q_ANGLE] = {"angle", "an angle", "angle", "deg rad"},
    [VO_Q_PERCENT] = {"percentage", "a percentage", NULL, "% (or a plain fraction)"},
    [VO_Q_UNBALANCE] = {"unbalance", "an unbalance", "unbalance", "kg*m kg*mm g*cm g*mm"},
    [VO_Q_ROT_DAMPING] = {"rotational damping", "a rotational damping", "rotational_damping",
                          "N*m*s/rad N*mm*s/rad N*m*s/deg"},
};

/* Plausibility limits in SI: the largest magnitude a value of each quantity may have, and
 * the smallest a non-zero one may have. Far beyond any powertrain or test rig (a 1 km mount,
 * a 10000 t body, 1e13 N/m), so only a slip (1e300 mm, 5e-324 kg) reaches them, and within
 * them every matrix the solvers build stays finite: LAPACK never sees an overflow. */
static const struct {
    double min, max;
    const char *si;
} limit_table[VO_NQUANTITIES] = {
    [VO_Q_NONE] = {1e-30, 1e12, ""},
    [VO_Q_LENGTH] = {1e-12, 1e3, "m"},
    [VO_Q_MASS] = {1e-6, 1e7, "kg"},
    [VO_Q_FORCE] = {1e-30, 1e10, "N"},
    [VO_Q_MOMENT] = {1e-30, 1e10, "N*m"},
    [VO_Q_STIFFNESS] = {1e-30, 1e13, "N/m"},
    [VO_Q_ROT_STIFFNESS] = {1e-30, 1e13, "N*m/rad"},
    [VO_Q_DAMPING] = {1e-30, 1e10, "N*s/m"},
    [VO_Q_INERTIA] = {1e-12, 1e9, "kg*m^2"},
    [VO_Q_ACCELERATION] = {1e-30, 1e7, "m/s^2"},
    [VO_Q_TIME] = {1e-12, 1e7, "s"},
    [VO_Q_FREQUENCY] = {1e-9, 1e7, "Hz"},
    [VO_Q_ANGLE] = {1e-30, 1e4, "rad"},
    [VO_Q_PERCENT] = {1e-30, 1e6, ""},
    [VO_Q_UNBALANCE] = {1e-30, 1e4, "kg*m"},
    [VO_Q_ROT_DAMPING] = {1e-30, 1e10, "N*m*s/rad"},
};

/* Dimensionless keys with a ceiling of their own: a dynamic-to-static ratio (elastomers and
 * hydromounts: 1 to 3) and a loss factor (0.05 to 1.5). */
static const struct {
    const char *key;
    double max;
} key_limits[] = {
    {"ratio", 100}, {"high_frequency_ratio", 100}, {"loss_factor", 10},
};

int vo_units_plausible(vo_quantity q, const char *key, double v, char *why, size_t len)
{
    /* a quantity without its row would read min = max = 0 and a NULL unit: never silently */
    if (!limit_table[q].si) {
        snprintf(why, len, "internal: quantity %d has no plausibility limits", (int)q);
        return 0;
    }
    double lo = limit_table[q].min, hi = limit_table[q].max, a = fabs(v);
    const char *si = limit_table[q].si, *sp = si[0] ? " " : "";
    const char *hint = si[0] ? "; is the unit right?" : "";
    for (size_t i = 0; key && q == VO_Q_NONE && i < sizeof key_limits / sizeof key_limits[0]; i++)
        if (strcmp(key, key_limits[i].key) == 0)
            hi = key_limits[i].max;
    if (a > hi)
        snprintf(why, len, "%g%s%s is implausibly large (the limit is %g%s%s%s)", v, sp, si,
                 hi, sp, si, hint);
    else if (v != 0 && a < lo)
        snprintf(why, len, "%g%s%s is implausibly small (a non-zero %s is at least %g%s%s%s)",
                 v, sp, si, vo_quantity_name(q), lo, sp, si, hint);
    else
        return 1;
    return 0;
}

void vo_units_init(vo_units *u)
{
    for (int q = 0; q < VO_NQUANTITIES; q++) {
        u->scale[q] = 1.0;
        u->name[q] = "";
    }
    for (size_t i = 0; i < N_UNITS; i++) {
        vo_quantity q = unit_table[i].q;
        if (!u->name[q][0]) {
            u->scale[q] = unit_table[i].si;
            u->name[q] = unit_table[i].sym;
        }
    }
    /* angles are written in degrees unless told otherwise; percentages as fractions */
    u->scale[VO_Q_ANGLE] = VO_PI / 180.0;
    u->name[VO_Q_ANGLE] = "deg";
    u->scale[VO_Q_PERCENT] = 1.0;
    u->name[VO_Q_PERCENT] = "";
}

const char *vo_quantity_name(vo_quantity q)
{
    return (unsigned)q < VO_NQUANTITIES ? quantity_table[q].name : "?";
}

const char *vo_quantity_a(vo_quantity q)
{
    return (unsigned)q < VO_NQUANTITIES ? quantity_table[q].a_name : "?";
}

const char *vo_quantity_units(vo_quantity q)
{
    return (unsigned)q < VO_NQUANTITIES ? quantity_table[q].accepted : "?";
}

vo_quantity vo_quantity_from_key(const char *key)
{
    for (int q = 0; q < VO_NQUANTITIES; q++)
        if (quantity_table[q].key && strcmp(quantity_table[q].key, key) == 0)
            return (vo_quantity)q;
    return VO_NQUANTITIES;
}

static int is_blank(char ch) { return ch == ' ' || ch == '\t'; }

/* Normalise a unit: drop blanks around '*' '/' '^', turn other blank runs, '.' and "·" into '*',
 * and "²" into "^2" ("N s/mm" -> "N*s/mm"). Returns 0 when it does not fit out. */
static int unit_normalise(const char *s, size_t len, char out[UNIT_MAX])
{
    size_t n = 0;
    int pending_blank = 0;
    for (size_t i = 0; i < len; i++) {
        const unsigned char ch = (unsigned char)s[i];
        const char *rep = NULL;
        char one[2] = {(char)ch, 0};
        if (is_blank((char)ch)) {
            pending_blank = 1;
            continue;
        }
        if (ch == '.') {
            rep = "*"; /* "N.m" */
        } else if (ch == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] == 0xB7) {
            rep = "*", i++;
        } else if (ch == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] == 0xB2) {
            rep = "^2", i++;
        } else {
            rep = one;
        }
        if (pending_blank && n > 0 && out[n - 1] != '*' && out[n - 1] != '/' &&
            out[n - 1] != '^' && rep[0] != '*' && rep[0] != '/' && rep[0] != '^') {
            if (n + 1 >= UNIT_MAX)
                return 0;
            out[n++] = '*';
        }
        pending_blank = 0;
        for (const char *r = rep; *r; r++) {
            if (n + 1 >= UNIT_MAX)
                return 0;
            out[n++] = *r;
        }
    }
    out[n] = '\0';
    return 1;
}

/* The table entry for a normalised symbol of quantity q (any quantity when q is NQUANTITIES). */
static const unit_def *unit_find(vo_quantity q, const char *sym)
{
    for (size_t i = 0; i < N_UNITS; i++)
        if ((q == VO_NQUANTITIES || unit_table[i].q == q) && strcmp(unit_table[i].sym, sym) == 0)
            return &unit_table[i];
    return NULL;
}

int vo_units_lookup(vo_quantity q, const char *unit, size_t len, double *scale)
{
    char norm[UNIT_MAX];
    const unit_def *d;
    if (!unit_normalise(unit, len, norm) || !(d = unit_find(q, norm)))
        return 0;
    *scale = d->si;
    return 1;
}

vibopt_status vo_units_set_default(vo_units *u, vo_quantity q, const char *unit, size_t len,
                                   char err[VO_UNITS_ERR_MAX])
{
    char norm[UNIT_MAX];
    const unit_def *d = NULL;
    if (unit_normalise(unit, len, norm))
        d = unit_find(q, norm);
    if (!d) {
        snprintf(err, VO_UNITS_ERR_MAX, "expected %s unit (%s), got '%.*s'",
                 vo_quantity_a(q), vo_quantity_units(q), (int)(len > 40 ? 40 : len), unit);
        return VIBOPT_EINPUT;
    }
    u->scale[q] = d->si;
    u->name[q] = d->sym;
    return VIBOPT_OK;
}

/* Length of the decimal number at the start of s: [+-]digits[.digits][(e|E)[+-]digits]. */
static size_t number_span(const char *s, size_t len)
{
    size_t i = 0, digits = 0;
    if (i < len && (s[i] == '+' || s[i] == '-'))
        i++;
    while (i < len && s[i] >= '0' && s[i] <= '9')
        i++, digits++;
    if (i < len && s[i] == '.') {
        i++;
        while (i < len && s[i] >= '0' && s[i] <= '9')
            i++, digits++;
    }
    if (!digits)
        return 0;
    if (i < len && (s[i] == 'e' || s[i] == 'E')) {
        size_t j = i + 1, ed = 0;
        if (j < len && (s[j] == '+' || s[j] == '-'))
            j++;
        while (j < len && s[j] >= '0' && s[j] <= '9')
            j++, ed++;
        if (ed)
            i = j;
    }
    return i;
}

/* strtod of s[0..n), which number_span accepted. 0 on overflow. */
static int number_value(const char *s, size_t n, double *out)
{
    char buf[128];
    if (n >= sizeof buf)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    errno = 0;
    double v = strtod(buf, NULL);
    if (!isfinite(v) || (errno == ERANGE && fabs(v) > 1.0))
        return 0;
    *out = v;
    return 1;
}

static void trim(const char **s, size_t *len)
{
    while (*len && is_blank(**s))
        (*s)++, (*len)--;
    while (*len && is_blank((*s)[*len - 1]))
        (*len)--;
}

int vo_units_number(const char *text, size_t len, double *out)
{
    trim(&text, &len);
    size_t n = number_span(text, len);
    return n && n == len && number_value(text, n, out);
}

/* Does text name a non-finite value (nan, inf, .inf, -.Inf, infinity...)? */
static int is_nonfinite_word(const char *s, size_t len)
{
    static const char *const words[] = {"nan", ".nan", "inf", ".inf", "infinity", "+inf",
                                        "-inf", "+.inf", "-.inf", "+infinity", "-infinity"};
    char low[16];
    if (len >= sizeof low)
        return 0;
    for (size_t i = 0; i < len; i++)
        low[i] = (char)((s[i] >= 'A' && s[i] <= 'Z') ? s[i] - 'A' + 'a' : s[i]);
    low[len] = '\0';
    for (size_t i = 0; i < sizeof words / sizeof words[0]; i++)
        if (strcmp(low, words[i]) == 0)
            return 1;
    return 0;
}

/* Error for a unit that is not one of q's: say which quantity it belongs to when known. */
static vibopt_status wrong_unit(vo_quantity q, const char *text, size_t len, const char *unit,
                                size_t ulen, char err[VO_UNITS_ERR_MAX])
{
    char norm[UNIT_MAX];
    const unit_def *other = NULL;
    int tl = (int)(len > 60 ? 60 : len);
    if (unit_normalise(unit, ulen, norm))
        other = unit_find(VO_NQUANTITIES, norm);
    if (q == VO_Q_NONE)
        snprintf(err, VO_UNITS_ERR_MAX,
                 "expected a plain number without unit (or a percent), got '%.*s'", tl, text);
    else if (other)
        snprintf(err, VO_UNITS_ERR_MAX, "expected %s (%s), got '%.*s' which is %s",
                 vo_quantity_a(q), vo_quantity_units(q), tl, text, vo_quantity_a(other->q));
    else
        snprintf(err, VO_UNITS_ERR_MAX, "unknown unit '%.*s' for %s (accepted: %s)",
                 (int)(ulen > 40 ? 40 : ulen), unit, vo_quantity_a(q), vo_quantity_units(q));
    return VIBOPT_EINPUT;
}

vibopt_status vo_units_parse(const vo_units *u, vo_quantity q, const char *text, size_t len,
                             double *out, char err[VO_UNITS_ERR_MAX])
{
    vo_units def;
    const char *s = text;
    double v, scale;
    if (!u) {
        vo_units_init(&def);
        u = &def;
    }
    trim(&s, &len);
    int tl = (int)(len > 60 ? 60 : len);
    size_t n = number_span(s, len);
    if (!n) {
        if (is_nonfinite_word(s, len))
            snprintf(err, VO_UNITS_ERR_MAX, "expected a finite number, got '%.*s'", tl, s);
        else if (q == VO_Q_NONE || q == VO_Q_PERCENT)
            snprintf(err, VO_UNITS_ERR_MAX, "expected a number, got '%.*s'", tl, s);
        else
            snprintf(err, VO_UNITS_ERR_MAX, "expected a number (%s: %s), got '%.*s'",
                     vo_quantity_name(q), vo_quantity_units(q), tl, s);
        return VIBOPT_EINPUT;
    }
    if (!number_value(s, n, &v)) {
        snprintf(err, VO_UNITS_ERR_MAX, "number out of range, got '%.*s'", tl, s);
        return VIBOPT_EINPUT;
    }
    const char *unit = s + n;
    size_t ulen = len - n;
    trim(&unit, &ulen);
    if (!ulen) {
        scale = u->scale[q];
    } else if (q == VO_Q_NONE && ulen == 1 && unit[0] == '%') {
        scale = 0.01; /* any dimensionless number may be a percent: "12%" is 0.12 */
    } else if (q == VO_Q_NONE || !vo_units_lookup(q, unit, ulen, &scale)) {
        return wrong_unit(q, s, len, unit, ulen, err);
    }
    v *= scale;
    if (!isfinite(v)) {
        snprintf(err, VO_UNITS_ERR_MAX, "number out of range, got '%.*s'", tl, s);
        return VIBOPT_EINPUT;
    }
    *out = v;
    return VIBOPT_OK;
}
