/* report/report_doc.c: one document written twice, as self-contained HTML and as Markdown. */
#include <ctype.h>
#include <stdarg.h>
#include <string.h>
#include "report/report_impl.h"

static const char doc_css[] =
    "body{font-family:system-ui,-apple-system,'Segoe UI',Helvetica,Arial,sans-serif;"
    "max-width:70em;margin:1em auto;padding:0 1em;color:#222;line-height:1.4}"
    "h1{border-bottom:2px solid #335;padding-bottom:.2em}h2{margin-top:1.6em;color:#335;"
    "border-bottom:1px solid #ccd}h3{color:#446}"
    "table{border-collapse:collapse;margin:.5em 0 1em;font-size:.9em}"
    ".scroll{max-width:100%;overflow-x:auto}"
    "th,td{border:1px solid #ccd;padding:.2em .5em;text-align:right;white-space:nowrap}"
    "th{background:#eef}td:first-child,th:first-child{text-align:left}"
    "tr:nth-child(even) td{background:#f8f8fc}"
    "td.pass{color:#075;font-weight:bold}td.fail{color:#b00;font-weight:bold}"
    ".plot{margin:1em 0}.plot svg{max-width:100%;height:auto}"
    ".caption{font-size:.85em;color:#555}code{font-size:.9em}"
    "nav a{margin-right:1em}";

/* Remove the sign of every printed negative zero ("-0", "-0.00", "[-0.0, 1]"): a value that
 * rounds to zero reads as 0 in the report, whatever its sign before rounding. */
static void no_negative_zero(char *s)
{
    for (char *m = strchr(s, '-'); m; m = strchr(m + 1, '-')) {
        if (m > s && (isalnum((unsigned char)m[-1]) || m[-1] == '.'))
            continue; /* an exponent (1e-05), a name (front-left), a range (2-3) */
        char *e = m + 1;
        if (*e != '0')
            continue;
        while (*e == '0' || *e == '.')
            e++;
        if (isdigit((unsigned char)*e) || *e == 'e' || e == m + 1)
            continue;
        memmove(m, m + 1, strlen(m));
        m = m > s ? m - 1 : s;
    }
}

static void html_text(FILE *f, const char *s)
{
    for (; *s; s++) {
        switch (*s) {
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '&': fputs("&amp;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f);
        }
    }
}

/* Markdown-special characters are backslash-escaped (CommonMark escapes any ASCII
 * punctuation), so text from the user (a problem path, --out, the command line) shows as
 * written, as html_text does for report.html: no emphasis, link, code span, table cell,
 * raw HTML (<...>) or entity (&...;). */
static void md_text(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (strchr("\\*_`[]<>|&", *s))
            fprintf(f, "\\%c", *s);
        else if (*s == '\n' || *s == '\r')
            fputc(' ', f);
        else
            fputc(*s, f);
    }
}

void vo_doc_begin(vo_doc *d, const char *title)
{
    d->nplots = 0;
    d->in_table = 0;
    d->ncells = 0;
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
          d->html);
    html_text(d->html, title);
    fprintf(d->html, "</title>\n<style>%s</style>\n</head>\n<body>\n<h1>", doc_css);
    html_text(d->html, title);
    fputs("</h1>\n", d->html);
    fputs("# ", d->md);
    md_text(d->md, title);
    fputs("\n\n", d->md);
}

void vo_doc_end(vo_doc *d)
{
    if (d->in_table)
        vo_doc_table_end(d);
    fputs("</body>\n</html>\n", d->html);
}

void vo_doc_heading(vo_doc *d, int level, const char *id, const char *text)
{
    if (d->in_table)
        vo_doc_table_end(d);
    fprintf(d->html, "<h%d id=\"%s\">", level + 1, id);
    html_text(d->html, text);
    fprintf(d->html, "</h%d>\n", level + 1);
    fprintf(d->md, "%.*s ", level + 1, "####");
    md_text(d->md, text);
    fputs("\n\n", d->md);
}

void vo_doc_para(vo_doc *d, const char *fmt, ...)
{
    char buf[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    no_negative_zero(buf);
    fputs("<p>", d->html);
    html_text(d->html, buf);
    fputs("</p>\n", d->html);
    md_text(d->md, buf);
    fputs("\n\n", d->md);
}

void vo_doc_link(vo_doc *d, const char *url, const char *text)
{
    fputs("<p><a href=\"", d->html);
    html_text(d->html, url);
    fputs("\">", d->html);
    html_text(d->html, text);
    fputs("</a></p>\n", d->html);
    fputs("[", d->md);
    md_text(d->md, text);
    fprintf(d->md, "](%s)\n\n", url);
}

void vo_doc_table(vo_doc *d)
{
    if (d->in_table)
        vo_doc_table_end(d);
    d->in_table = 1;
    d->ncells = 0;
    fputs("<div class=\"scroll\"><table>\n", d->html);
}

void vo_doc_cell(vo_doc *d, const char *fmt, ...)
{
    if (d->ncells >= VO_DOC_CELLS)
        return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(d->cells[d->ncells], VO_DOC_CELL, fmt, ap);
    va_end(ap);
    no_negative_zero(d->cells[d->ncells++]);
}

static const char *cell_class(const char *s)
{
    if (!strcmp(s, "pass") || !strcmp(s, "yes"))
        return " class=\"pass\"";
    if (strstr(s, "FAIL") || !strcmp(s, "no"))
        return " class=\"fail\"";
    return "";
}

void vo_doc_row(vo_doc *d)
{
    int head = d->in_table == 1;
    const char *tag = head ? "th" : "td";
    fputs("<tr>", d->html);
    fputc('|', d->md);
    for (size_t i = 0; i < d->ncells; i++) {
        fprintf(d->html, "<%s%s>", tag, head ? "" : cell_class(d->cells[i]));
        html_text(d->html, d->cells[i]);
        fprintf(d->html, "</%s>", tag);
        fputc(' ', d->md);
        md_text(d->md, d->cells[i]);
        fputs(" |", d->md);
    }
    fputs("</tr>\n", d->html);
    fputc('\n', d->md);
    if (head) {
        fputc('|', d->md);
        for (size_t i = 0; i < d->ncells; i++)
            fputs(i ? "---:|" : "---|", d->md);
        fputc('\n', d->md);
    }
    d->in_table = 2;
    d->ncells = 0;
}

void vo_doc_table_head(vo_doc *d, const char *const *h)
{
    vo_doc_table(d);
    for (; *h; h++)
        vo_doc_cell(d, "%s", *h);
    vo_doc_row(d);
}

void vo_doc_table_end(vo_doc *d)
{
    if (d->ncells)
        vo_doc_row(d);
    fputs("</table></div>\n", d->html);
    fputc('\n', d->md);
    d->in_table = 0;
}

/* Copy an SVG into the HTML without its XML prolog, prefixing every id and reference to
 * one so that the glyph and clip ids of several cairo plots do not collide. */
static void inline_svg(FILE *out, FILE *in, int n)
{
    static const char *const pats[] = {"id=\"", "href=\"#", "url(#"};
    char pre[32];
    snprintf(pre, sizeof pre, "p%d-", n);
    int c, started = 0;
    size_t match[3] = {0, 0, 0};
    while ((c = fgetc(in)) != EOF) {
        if (!started) {
            /* skip everything before "<svg" (the <?xml ...?> prolog) */
            static const char key[] = "<svg";
            match[0] = (c == key[match[0]]) ? match[0] + 1 : (c == '<');
            if (match[0] == 4) {
                fputs("<svg", out);
                started = 1;
                match[0] = 0;
            }
            continue;
        }
        fputc(c, out);
        for (int k = 0; k < 3; k++) {
            match[k] = (c == pats[k][match[k]]) ? match[k] + 1 : (c == pats[k][0]);
            if (!pats[k][match[k]]) {
                fputs(pre, out);
                match[k] = 0;
            }
        }
    }
}

void vo_doc_plot(vo_doc *d, const char *file, const char *caption)
{
    char path[VO_PATH_MAX];
    snprintf(path, sizeof path, "%s/%s", d->dir, file);
    FILE *in = fopen(path, "r");
    if (d->in_table)
        vo_doc_table_end(d);
    fputs("<div class=\"plot\">\n", d->html);
    if (in) {
        inline_svg(d->html, in, ++d->nplots);
        fclose(in);
    }
    fputs("\n<div class=\"caption\">", d->html);
    html_text(d->html, caption);
    fputs("</div>\n</div>\n", d->html);
    fputs("![", d->md);
    md_text(d->md, caption);
    fprintf(d->md, "](%s)\n\n", file);
}

/* A plot drawn by fn with its caption, or a line saying why it could not be drawn (the
 * first failure is kept in r->err and r->plot_status). */
void vo_rep_plot(vo_rep *r, vo_doc *d, vo_plot_fn fn, size_t idx, const char *file,
                 const char *caption)
{
    char err[VO_ERRMSG_MAX] = "";
    if (!r->plots)
        return;
    vo_rep sub = *r;
    sub.err = err;
    vibopt_status st = fn(&sub, idx, file);
    if (st == VIBOPT_OK) {
        vo_doc_plot(d, file, caption);
        return;
    }
    vo_doc_para(d, "(plot %s could not be drawn: %s)", file, err);
    if (r->plot_status == VIBOPT_OK) {
        r->plot_status = st;
        snprintf(r->err, VO_ERRMSG_MAX, "%s", err);
    }
}

vibopt_status vo_doc_open(vo_doc *d, vo_doc_files *f, const char *dir, const char *base,
                          char *err)
{
    char name[256];
    snprintf(name, sizeof name, "%s.html", base);
    vibopt_status st = vo_outfile_open(&f->html, dir, name, err);
    if (st != VIBOPT_OK)
        return st;
    snprintf(name, sizeof name, "%s.md", base);
    if ((st = vo_outfile_open(&f->md, dir, name, err)) != VIBOPT_OK) {
        vo_outfile_abort(&f->html);
        return st;
    }
    memset(d, 0, sizeof *d);
    d->html = f->html.f;
    d->md = f->md.f;
    d->dir = dir;
    return VIBOPT_OK;
}

vibopt_status vo_doc_commit(vo_doc_files *f, char *err)
{
    vibopt_status st = vo_outfile_commit(&f->html, err);
    if (st != VIBOPT_OK) {
        vo_outfile_abort(&f->md);
        return st;
    }
    return vo_outfile_commit(&f->md, err);
}
