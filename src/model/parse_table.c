/* model/parse_table.c: the CSV acceleration table of a `pulse: table` shock.
 *
 * Format: the first line that is neither blank nor a '#' comment is the header, two
 * comma-separated cells "NAME [UNIT]", e.g. "t [ms], a [g]": the first unit is a time unit
 * (s ms), the second an acceleration unit (m/s^2 mm/s^2 g); a cell without "[UNIT]" uses the
 * problem's default unit (SI unless the units: block says otherwise). Every further non-blank,
 * non-comment line is one row "time, acceleration" of two plain numbers. Times are >= 0 and
 * strictly increasing; at least 2 rows. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include "model/parse_impl.h"

typedef struct csv_state {
    vo_pctx *c;
    struct fy_node *node;       /* the file: value, where messages point */
    vo_shock *s;
    double scale[2];            /* SI per unit of the time and acceleration columns */
    char unit[2][24];           /* units as written, for messages */
    int have_header;
    size_t cap;
    char prev[40];              /* previous time as written */
    size_t lineno;              /* line being read */
} csv_state;

static int blank(char ch) { return ch == ' ' || ch == '\t'; }

/* Split line[0..len) at commas into at most max cells (trimmed); returns the cell count. */
static size_t split(const char *line, size_t len, const char **cell, size_t *clen, size_t *col,
                    size_t max)
{
    size_t n = 0, start = 0;
    for (size_t i = 0; i <= len; i++) {
        if (i < len && line[i] != ',')
            continue;
        size_t a = start, b = i;
        while (a < b && blank(line[a]))
            a++;
        while (b > a && blank(line[b - 1]))
            b--;
        if (n < max) {
            cell[n] = line + a;
            clen[n] = b - a;
            col[n] = a + 1;
        }
        n++;
        start = i + 1;
    }
    return n;
}

static vibopt_status csv_err(csv_state *st, size_t line, size_t col, const char *fmt,
                             const char *a, const char *b)
{
    char msg[256];
    snprintf(msg, sizeof msg, fmt, a, b);
    if (col)
        return vo_perr(st->c, st->node, "%s:%zu:%zu: %s", st->s->file, line, col, msg);
    return vo_perr(st->c, st->node, "%s:%zu: %s", st->s->file, line, msg);
}

static vibopt_status header_cell(csv_state *st, int k, const char *cell, size_t len,
                                 size_t line, size_t col)
{
    static const vo_quantity q[2] = {VO_Q_TIME, VO_Q_ACCELERATION};
    const char *open = memchr(cell, '[', len);
    const char *close = open ? memchr(open, ']', len - (size_t)(open - cell)) : NULL;
    char txt[64];
    double v;
    snprintf(txt, sizeof txt, "%.*s", (int)(len > 40 ? 40 : len), cell);
    if (vo_units_number(cell, len, &v))
        return csv_err(st, line, col,
                       "expected a header line like 't [ms], a [g]' before the rows, got '%s'%s",
                       txt, "");
    if (!open) {
        st->scale[k] = st->c->units.scale[q[k]];
        snprintf(st->unit[k], sizeof st->unit[k], "%s", st->c->units.name[q[k]]);
        return VIBOPT_OK;
    }
    size_t ulen = close ? (size_t)(close - open - 1) : 0;
    if (!close || !vo_units_lookup(q[k], open + 1, ulen, &st->scale[k])) {
        char want[80];
        snprintf(want, sizeof want, "%s unit (%s)", vo_quantity_a(q[k]), vo_quantity_units(q[k]));
        return csv_err(st, line, col + (size_t)(open - cell), "expected %s in [..], got '%s'",
                       want, txt);
    }
    snprintf(st->unit[k], sizeof st->unit[k], "%.*s", (int)(ulen > 20 ? 20 : ulen), open + 1);
    return VIBOPT_OK;
}

static vibopt_status add_row(csv_state *st, double t, double a)
{
    vo_shock *s = st->s;
    if (s->ntable == VO_TABLE_ROWS_MAX) {
        char lim[24];
        snprintf(lim, sizeof lim, "%d", VO_TABLE_ROWS_MAX);
        return csv_err(st, st->lineno, 0, "more than %s rows (the limit of a table)%s", lim, "");
    }
    if (s->ntable == st->cap) {
        size_t cap = st->cap ? 2 * st->cap : 64;
        double *nt = realloc(s->table_t, cap * sizeof *nt);
        if (nt)
            s->table_t = nt;
        double *na = nt ? realloc(s->table_a, cap * sizeof *na) : NULL;
        if (!na)
            return vo_pnomem(st->c);
        s->table_a = na;
        st->cap = cap;
    }
    s->table_t[s->ntable] = t;
    s->table_a[s->ntable] = a;
    s->ntable++;
    return VIBOPT_OK;
}

static vibopt_status data_row(csv_state *st, const char *const *cell, const size_t *clen,
                              const size_t *col, size_t line)
{
    double v[2];
    char txt[2][40];
    for (int k = 0; k < 2; k++) {
        snprintf(txt[k], sizeof txt[k], "%.*s", (int)(clen[k] > 30 ? 30 : clen[k]), cell[k]);
        if (!vo_units_number(cell[k], clen[k], &v[k]))
            return csv_err(st, line, col[k], "expected a finite %s number, got '%s'",
                           k ? "acceleration" : "time", txt[k]);
        v[k] *= st->scale[k];
    }
    vo_shock *s = st->s;
    if (v[0] < 0)
        return csv_err(st, line, col[0], "time %s %s is negative", txt[0], st->unit[0]);
    if (s->ntable && !(v[0] > s->table_t[s->ntable - 1])) {
        char now[96], before[96];
        snprintf(now, sizeof now, "%s %s", txt[0], st->unit[0]);
        snprintf(before, sizeof before, "%s %s", st->prev, st->unit[0]);
        return csv_err(st, line, col[0], "time %s is not greater than the previous %s", now,
                       before);
    }
    snprintf(st->prev, sizeof st->prev, "%s", txt[0]);
    return add_row(st, v[0], v[1]);
}

static vibopt_status csv_line(csv_state *st, const char *line, size_t len, size_t lineno)
{
    const char *cell[2];
    size_t clen[2], col[2];
    while (len && (line[len - 1] == '\r' || blank(line[len - 1])))
        len--;
    size_t skip = 0;
    while (skip < len && blank(line[skip]))
        skip++;
    if (skip == len || line[skip] == '#')
        return VIBOPT_OK;
    size_t n = split(line, len, cell, clen, col, 2);
    if (n != 2) {
        char cnt[24];
        snprintf(cnt, sizeof cnt, "%zu", n);
        return csv_err(st, lineno, 0, "expected 2 comma-separated cells (%s), got %s",
                       st->have_header ? "time, acceleration" : "t [UNIT], a [UNIT]", cnt);
    }
    if (st->have_header)
        return data_row(st, cell, clen, col, lineno);
    for (int k = 0; k < 2; k++)
        VO_TRY(header_cell(st, k, cell[k], clen[k], lineno, col[k]));
    st->have_header = 1;
    return VIBOPT_OK;
}

static vibopt_status csv_parse(csv_state *st, const char *buf, size_t len)
{
    size_t lineno = 1, pos = 0;
    if (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
        pos = 3; /* UTF-8 byte order mark of spreadsheet exports */
    while (pos < len) {
        const char *nl = memchr(buf + pos, '\n', len - pos);
        size_t end = nl ? (size_t)(nl - buf) : len;
        if (end - pos > VO_TABLE_LINE_MAX) {
            char got[24], lim[24];
            snprintf(got, sizeof got, "%zu", end - pos);
            snprintf(lim, sizeof lim, "%d", VO_TABLE_LINE_MAX);
            return csv_err(st, lineno, VO_TABLE_LINE_MAX + 1,
                           "a line of %s bytes, longer than the %s allowed", got, lim);
        }
        st->lineno = lineno;
        VO_TRY(csv_line(st, buf + pos, end - pos, lineno));
        pos = end + 1;
        lineno++;
    }
    vo_shock *s = st->s;
    if (!st->have_header)
        return csv_err(st, 1, 0, "the table is empty; expected a header 't [ms], a [g]' and at "
                                 "least 2 rows%s%s", "", "");
    if (s->ntable < 2) {
        char cnt[24];
        snprintf(cnt, sizeof cnt, "%zu", s->ntable);
        return csv_err(st, lineno > 1 ? lineno - 1 : 1, 0, "expected at least 2 rows, got %s%s",
                       cnt, "");
    }
    return VIBOPT_OK;
}

/* The path of name relative to the problem file's directory. */
static char *resolve(const char *dir, const char *name, size_t len)
{
    int rel = dir[0] && !(len && name[0] == '/');
    size_t dl = rel ? strlen(dir) : 0;
    char *out = malloc(dl + 1 + len + 1);
    if (!out)
        return NULL;
    if (rel) {
        memcpy(out, dir, dl);
        if (out[dl - 1] != '/')
            out[dl++] = '/';
    }
    memcpy(out + dl, name, len);
    out[dl + len] = '\0';
    return out;
}

vibopt_status vo_parse_shock_table(vo_pctx *c, struct fy_node *file_node, vo_shock *s)
{
    const char *name;
    size_t len, blen;
    char *buf, err[160];
    VO_TRY(vo_pscalar(c, file_node, "a CSV file name", &name, &len));
    file_node = vo_pderef(file_node);
    if (memchr(name, '\0', len))
        return vo_perr(c, file_node, "the file name contains a NUL byte");
    s->file = resolve(c->dir, name, len);
    if (!s->file)
        return vo_pnomem(c);
    /* a FIFO or a device would block or stream forever in an unattended study */
    struct stat fst;
    if (stat(s->file, &fst) == 0 && !S_ISREG(fst.st_mode))
        return vo_perr(c, file_node, "%s: not a regular file", s->file);
    vibopt_status st = vo_pread_file(s->file, &buf, &blen, err, sizeof err);
    if (st != VIBOPT_OK) {
        vo_perr(c, file_node, "%s: %s", s->file, err);
        return st == VIBOPT_EIO ? VIBOPT_EINPUT : st;
    }
    csv_state cs;
    memset(&cs, 0, sizeof cs);
    cs.c = c;
    cs.node = file_node;
    cs.s = s;
    st = csv_parse(&cs, buf, blen);
    free(buf);
    if (st != VIBOPT_OK)
        return st;
    double peak = 0;
    for (size_t i = 0; i < s->ntable; i++)
        peak = fmax(peak, fabs(s->table_a[i]));
    if (!(peak > 0))
        return vo_perr(c, file_node, "%s: every acceleration is zero", s->file);
    s->peak = peak;
    s->duration = s->table_t[s->ntable - 1];
    return VIBOPT_OK;
}
