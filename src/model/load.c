/* model/load.c: reading a problem file: YAML syntax, the document, and the study's variants. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "model/parse_impl.h"
#include "core/blas.h"

/* Load text as a variant's problem; 0 when valid, else the message (without the emitted
 * text's FILE:LINE:COLUMN) in msg. */
static int variant_invalid(vo_pctx *c, const char *text, size_t len, char *msg, size_t mlen)
{
    vibopt_problem *q = vibopt_problem_create();
    if (!q) {
        snprintf(msg, mlen, "out of memory");
        return 1;
    }
    int bad = vibopt_problem_load_string(q, text, len, c->file) != VIBOPT_OK;
    if (bad) {
        const char *e = vibopt_errmsg(q), *s = e;
        size_t fl = strlen(c->file);
        if (!strncmp(e, c->file, fl) && e[fl] == ':') {
            s = e + fl + 1;
            for (int colons = 0; *s && colons < 2; s++)
                colons += *s == ':';
            while (*s == ' ')
                s++;
        }
        snprintf(msg, mlen, "%s", s);
    }
    vibopt_problem_free(q);
    return bad;
}

/* Check variant v (overrides set, NULL for none); an invalid one is blamed on the first
 * override that makes the problem invalid, at its FILE:LINE:COLUMN. */
static vibopt_status check_variant(vo_pctx *c, struct fy_node *study, struct fy_node *set,
                                   const vo_variant *v)
{
    char msg[VO_ERRMSG_MAX];
    int n = set ? fy_node_mapping_item_count(set) : 0;
    if (!variant_invalid(c, v->text, v->len, msg, sizeof msg))
        return VIBOPT_OK;
    for (int upto = 1; upto <= n; upto++) {
        char *t = NULL;
        size_t len;
        VO_TRY(vo_study_variant_text(c, study, set, (size_t)upto, &t, &len));
        int bad = variant_invalid(c, t, len, msg, sizeof msg);
        free(t);
        if (bad) {
            struct fy_node_pair *pr = fy_node_mapping_get_by_index(set, upto - 1);
            struct fy_node *k = fy_node_pair_key(pr);
            vo_ppush_key(c, fy_node_get_scalar0(k) ? fy_node_get_scalar0(k) : "?", k);
            return vo_perr(c, k, "this override makes variant '%s' invalid: %s", v->name, msg);
        }
    }
    return vo_perr(c, set, "variant '%s' is invalid: %s", v->name, msg);
}

/* Load every variant the study reader built (the baseline first when there is one), so a
 * study whose variant would fail is refused at --check, not halfway through the run. */
static vibopt_status check_variants(vo_pctx *c, struct fy_node *root)
{
    const vo_study_def *d = c->p->study;
    struct fy_node *k, *study = vo_pderef(vo_pget(root, "study", &k)), *list, *item;
    if (!d || !study)
        return VIBOPT_OK;
    vo_pmark top = vo_ppush_key(c, "study", k);
    size_t first = 0;
    list = vo_pderef(vo_pget(study, "variants", &k));
    if (d->has_baseline) {
        VO_TRY(check_variant(c, study, NULL, &d->variants[0]));
        first = 1;
    }
    if (list) {
        vo_pmark m = vo_ppush_key(c, "variants", k);
        void *it = NULL;
        for (size_t i = 0; (item = fy_node_sequence_iterate(list, &it)) != NULL; i++) {
            vo_pmark mi = vo_ppush_index(c, i, item);
            struct fy_node *sk, *set = vo_pderef(vo_pget(vo_pderef(item), "set", &sk));
            vo_pmark ms = sk ? vo_ppush_key(c, "set", sk) : (vo_pmark){c->plen, c->loc};
            VO_TRY(check_variant(c, study, sk ? set : NULL, &d->variants[first + i]));
            vo_ppop(c, ms);
            vo_ppop(c, mi);
        }
        vo_ppop(c, m);
    }
    vo_ppop(c, top);
    return VIBOPT_OK;
}

/* Diagnostics of libfyaml are collected, never printed; the last printed text is kept. */
typedef struct diag_sink {
    char last[256];
} diag_sink;

static void diag_output(struct fy_diag *diag, void *user, const char *buf, size_t len)
{
    diag_sink *sink = user;
    (void)diag;
    while (len && (buf[len - 1] == '\n' || buf[len - 1] == ' '))
        len--;
    snprintf(sink->last, sizeof sink->last, "%.*s", (int)len, buf);
}

static vibopt_status syntax_error(vibopt_problem *p, struct fy_diag *diag, const diag_sink *sink,
                                  const char *file)
{
    void *it = NULL;
    struct fy_diag_error *e;
    while ((e = fy_diag_errors_iterate(diag, &it)) != NULL)
        if (e->type == FYET_ERROR && e->msg && strstr(e->msg, "Max depth"))
            return VO_ERR(p, VIBOPT_EINPUT,
                          "%s:%d:%d: values nested deeper than %d levels (the limit)", file,
                          e->line > 0 ? e->line : 1, e->column > 0 ? e->column : 1,
                          VO_DEPTH_MAX);
        else if (e->type == FYET_ERROR)
            return VO_ERR(p, VIBOPT_EINPUT, "%s:%d:%d: YAML syntax error: %s", file,
                          e->line > 0 ? e->line : 1, e->column > 0 ? e->column : 1,
                          e->msg ? e->msg : "?");
    if (sink->last[0] && !strstr(sink->last, "fy_parse_load_document"))
        return VO_ERR(p, VIBOPT_EINPUT, "%s:1:1: YAML syntax error: %s", file, sink->last);
    return VO_ERR(p, VIBOPT_EINPUT,
                  "%s:1:1: empty problem file: expected a mapping starting with 'vibopt: 1'",
                  file);
}

/* The directory part of file ("" when none), malloc'd. */
static char *dir_of(const char *file)
{
    const char *slash = strrchr(file, '/');
    size_t len = slash ? (size_t)(slash - file) : 0;
    char *d = malloc(len + 2);
    if (!d)
        return NULL;
    if (slash && len == 0)
        len = 1; /* "/x.problem": the root */
    memcpy(d, file, len);
    d[len] = '\0';
    return d;
}

static vibopt_status parse_document(vibopt_problem *p, vo_pctx *c, const char *text, size_t len)
{
    struct fy_diag_cfg dc;
    diag_sink sink = {""};
    /* a UTF-8 byte order mark (Windows editors save one) is no part of the text, nor a
     * column of line 1 */
    if (len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0)
        text += 3, len -= 3;
    /* libfyaml 0.7 can loop forever on malformed UTF-8 (e.g. after a '%'): check first */
    VO_TRY(vo_pcheck_text(c, text, len));
    fy_diag_cfg_default(&dc);
    dc.fp = NULL;
    dc.output_fn = diag_output;
    dc.user = &sink;
    dc.colorize = false;
    struct fy_diag *diag = fy_diag_create(&dc);
    if (!diag)
        return vo_pnomem(c);
    fy_diag_set_collect_errors(diag, true);
    struct fy_parse_cfg pc;
    memset(&pc, 0, sizeof pc);
    pc.flags = (enum fy_parse_cfg_flags)(FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2);
    pc.diag = diag;
    struct fy_parser *fyp = fy_parser_create(&pc);
    struct fy_document *doc = NULL, *more = NULL;
    vibopt_status st;
    if (!fyp || fy_parser_set_string(fyp, text, len) != 0) {
        st = vo_pnomem(c);
    } else if (!(doc = fy_parse_load_document(fyp)) || !fy_document_root(doc)) {
        st = syntax_error(p, diag, &sink, c->file);
    } else if ((st = vo_pcheck_tree(c, fy_document_root(doc))) == VIBOPT_OK &&
               (st = vo_parse_root(c, fy_document_root(doc))) == VIBOPT_OK &&
               (st = check_variants(c, fy_document_root(doc))) == VIBOPT_OK &&
               (st = vo_plausibility(p)) == VIBOPT_OK &&
               (more = fy_parse_load_document(fyp)) != NULL) {
        /* a second document would be silently ignored: typos must not be */
        c->plen = 0;
        c->path[0] = '\0';
        st = vo_perr(c, fy_document_root(more),
                     "a second YAML document ('---'): a problem file holds exactly one");
    } else if (st == VIBOPT_OK && fy_diag_got_error(diag)) {
        st = syntax_error(p, diag, &sink, c->file);
    }
    if (more)
        fy_parse_document_destroy(fyp, more);
    if (doc)
        fy_parse_document_destroy(fyp, doc);
    fy_parser_destroy(fyp);
    fy_diag_destroy(diag);
    return st;
}

/* The text the problem was read from and its values as read (model/problem_text.c writes
 * the changes since into it). */
static vibopt_status keep_text(vibopt_problem *p, const char *text, size_t len)
{
    p->text = malloc(len + 1);
    p->snap = vo_snapshot_take(p);
    if (!p->text || !p->snap)
        return VO_ERR(p, VIBOPT_ENOMEM, "%s: out of memory", p->file);
    memcpy(p->text, text, len);
    p->text[len] = '\0';
    return VIBOPT_OK;
}

vibopt_status vibopt_problem_load_string(vibopt_problem *p, const char *text, size_t len,
                                         const char *filename)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    vo_pctx c;
    if (!p)
        return VIBOPT_EARG;
    if (!filename)
        filename = "problem";
    if (!text)
        return VO_ERR(p, VIBOPT_EARG, "%s: no text", filename);
    if (p->file || p->nbodies || p->nmounts || p->name)
        return VO_ERR(p, VIBOPT_EARG, "%s: the problem to load into is not empty", filename);
    if (len > VO_FILE_MAX)
        return VO_ERR(p, VIBOPT_EINPUT, "%s:1:1: file too large (%zu bytes; the limit is 16 MiB)",
                      filename, len);
    p->errmsg[0] = '\0';
    memset(&c, 0, sizeof c);
    c.p = p;
    p->file = malloc(strlen(filename) + 1);
    char *dir = dir_of(filename);
    if (!p->file || !dir) {
        free(dir);
        return VO_ERR(p, VIBOPT_ENOMEM, "%s: out of memory", filename);
    }
    strcpy(p->file, filename);
    c.file = p->file;
    c.dir = dir;
    vo_units_init(&c.units);
    vibopt_status st = parse_document(p, &c, text, len);
    p->units = c.units;
    free(dir);
    if (st == VIBOPT_OK)
        st = keep_text(p, text, len);
    return st;
}

vibopt_status vibopt_problem_load(vibopt_problem *p, const char *path)
{
    VO_BLAS_GUARD(); /* OpenBLAS on one thread inside, the caller's count after */
    char *buf, err[160];
    size_t len;
    if (!p)
        return VIBOPT_EARG;
    if (!path)
        return VO_ERR(p, VIBOPT_EARG, "no file name");
    vibopt_status st = vo_pread_file(path, &buf, &len, err, sizeof err);
    if (st == VIBOPT_EINPUT) /* too large: the file has lines, so the message names one */
        return VO_ERR(p, st, "%s:1:1: %s", path, err);
    if (st != VIBOPT_OK)
        return VO_ERR(p, st, "%s: %s", path, err);
    st = vibopt_problem_load_string(p, buf, len, path);
    free(buf);
    return st;
}
