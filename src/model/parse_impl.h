/* model/parse_impl.h: state and helpers shared by the problem-file reader: model/load.c and
 * model/parse*.c (internal). The format they read is the README's 'The problem file'. */
#ifndef VO_PARSE_IMPL_H
#define VO_PARSE_IMPL_H

#include <stddef.h>
#include <libfyaml.h>
#include "model/problem_impl.h"
#include "model/units.h"

#define VO_PATH_MAX 256         /* longest key path in a message, bytes */
#define VO_NAME_MAX 63          /* longest name of a body, mount, load, ... */
#define VO_FILE_MAX (16u << 20) /* largest problem or table file read (16 MiB) */
#define VO_STRING_MAX 4096      /* longest scalar (key or value) of a problem file, bytes */
#define VO_DEPTH_MAX 64         /* deepest nesting, aliases followed (libfyaml's own limit) */
#define VO_NODES_MAX 1000000    /* most values of a document once its aliases are expanded */
#define VO_BODIES_MAX 1000      /* most bodies (the dense analyses grow as n^2 to n^3) */
#define VO_MOUNTS_MAX 10000     /* most mounts */
#define VO_LIST_MAX 10000       /* any other list of the file (loads, shocks, variables, ...) */
#define VO_TABLE_ROWS_MAX 1000000 /* most rows of a shock's CSV table */
#define VO_TABLE_LINE_MAX 4096  /* longest line of a CSV table, bytes */

/* Reader state: the problem being filled, where messages point, the key path. */
typedef struct vo_pctx {
    vibopt_problem *p;          /* the problem being filled */
    const char *file;           /* problem file name as shown in messages */
    const char *dir;            /* its directory for relative paths ("" = current) */
    vo_units units;             /* defaults for bare numbers (the units: block) */
    char path[VO_PATH_MAX];     /* key path of the value being read, e.g. "mounts[2].stiffness" */
    size_t plen;                /* strlen(path) */
    vo_loc loc;                 /* fallback location: the key being read */
    int has_engine;             /* the document has an engine: block (read after the loads
                                 * and harmonics, which need its crank axis) */
    size_t nbodies_written;     /* bodies of `bodies:` (the links' follow them): "the only
                                 * body" a reference may leave out is one of these */
    int in_attachment;          /* reading an attachment's dynamic: (no amplitude lists) */
} vo_pctx;

/* The message of a crank torque or an order sweep in a file without an engine: block
 * (contract part three: they need its crank axis). */
#define VO_NEEDS_ENGINE "needs an engine: block (the crank axis it acts about), e.g. " \
                        "engine: {cylinders: 4, crank_axis: x}"

/* A saved key path (vo_ppush_* returns it, vo_ppop restores it). */
typedef struct vo_pmark {
    size_t plen;                /* the path's length before the push */
    vo_loc loc;                 /* and its fallback location */
} vo_pmark;

/* Flags of the field readers. */
enum {
    VO_REQ = 1u << 0,           /* missing key is an error */
    VO_POS = 1u << 1,           /* value > 0 */
    VO_NONNEG = 1u << 2         /* value >= 0 */
};

/* Key path. */
vo_pmark vo_ppush_key(vo_pctx *c, const char *key, struct fy_node *key_node);
vo_pmark vo_ppush_index(vo_pctx *c, size_t i, struct fy_node *item);
void vo_ppop(vo_pctx *c, vo_pmark m);

/* Location of n (1-based), falling back to the current key's. */
vo_loc vo_pnode_loc(const vo_pctx *c, struct fy_node *n);

/* Set "FILE:LINE:COL: PATH: message" at n (NULL: the current key) and return VIBOPT_EINPUT. */
vibopt_status vo_perr(vo_pctx *c, struct fy_node *n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Short description of a node for "got ..." ('text', a list, a mapping); buf >= 80. */
const char *vo_pdescribe(struct fy_node *n, char *buf, size_t len);

/* YAML null: NULL, or a plain empty, "~" or "null" scalar. */
int vo_pis_null(struct fy_node *n);

/* Follow aliases; NULL stays NULL. */
struct fy_node *vo_pderef(struct fy_node *n);

/* Scalar text of n, or an error "expected WHAT, got ..." when n is not a (non-null) scalar. */
vibopt_status vo_pscalar(vo_pctx *c, struct fy_node *n, const char *what, const char **s,
                         size_t *len);

/* n must be a mapping whose keys are all in allowed (NULL-terminated). */
vibopt_status vo_pcheck_keys(vo_pctx *c, struct fy_node *n, const char *const *allowed);

/* Value of key in mapping map (aliases followed) and its key node; NULL when absent. */
struct fy_node *vo_pget(struct fy_node *map, const char *key, struct fy_node **key_node);

/* Node readers (the path already names the value). */
vibopt_status vo_pnum_node(vo_pctx *c, struct fy_node *n, vo_quantity q, unsigned flags,
                           double *out);
vibopt_status vo_pvec_node(vo_pctx *c, struct fy_node *n, vo_quantity q, unsigned flags,
                           size_t count, double *out);
vibopt_status vo_pdir_node(vo_pctx *c, struct fy_node *n, double dir[3]);
vibopt_status vo_pname_node(vo_pctx *c, struct fy_node *n, char **out);
int vo_psafe_name(const char *s, size_t len);
vibopt_status vo_pseq_node(vo_pctx *c, struct fy_node *n, size_t *count);

/* Field readers: read map[key] into *out; an absent optional key leaves *out untouched.
 * has (may be NULL) is set to 1 when the key is present, else 0. */
vibopt_status vo_pnum(vo_pctx *c, struct fy_node *map, const char *key, vo_quantity q,
                      unsigned flags, double *out, int *has);
vibopt_status vo_pvec(vo_pctx *c, struct fy_node *map, const char *key, vo_quantity q,
                      unsigned flags, size_t count, double *out, int *has);
vibopt_status vo_pint(vo_pctx *c, struct fy_node *map, const char *key, long min, long max,
                      unsigned flags, long *out, int *has);
vibopt_status vo_pbool(vo_pctx *c, struct fy_node *map, const char *key, int *out, int *has);
/* map["travel"]: [u, v, w] (symmetric) or {u: [lo, hi], v: .., w: ..} with lo < 0 < hi;
 * fills t, and sym[a] = min(-lo, hi). */
vibopt_status vo_ptravel(vo_pctx *c, struct fy_node *map, vo_travel *t, double sym[3], int *has);
/* map["curves"] of a mount or part (model/parse_curves.c): per axis u v w a table or a
 * snubber, validated against the axis' rate k[a] (README 'Force-deflection curves'); sets
 * law[a].k_ref = k[a] on every axis, fills the laws given and sets *has. */
vibopt_status vo_pcurves(vo_pctx *c, struct fy_node *map, const double k[3], vo_law law[3],
                         int *has);
vibopt_status vo_pdir(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags,
                      double dir[3], int *has);
/* vo_pname: required name map[key] (letters, digits, '.', '_', '-'; not starting with '.';
 * at most VO_NAME_MAX) into the `char *name` first member of element i of arr (struct size
 * stride), which must differ from the names of elements 0..i-1; what names the kind. */
vibopt_status vo_pname(vo_pctx *c, struct fy_node *map, const char *key, void *arr, size_t i,
                       size_t stride, const char *what);
vibopt_status vo_pstr(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags,
                      const char **s, size_t *len, int *has);

/* Index of the element named s[0..len) in an array of n structs of size stride whose first
 * member is `char *name`; VO_NONE when absent. */
size_t vo_pfind(const void *arr, size_t n, size_t stride, const char *s, size_t len);

/* Reference map[key] to an element of arr (see vo_pfind), e.g. a body by name; what names
 * the kind for messages ("body"). *out is untouched when key is absent and not required. */
vibopt_status vo_pref(vo_pctx *c, struct fy_node *map, const char *key, const char *what,
                      const void *arr, size_t n, size_t stride, unsigned flags, size_t *out,
                      int *has);

/* vo_plist: read the list map[key] into a new calloc'd array of elements of size stride
 * (stored in *arr and *n at once, so a failure part-way still frees cleanly), calling
 * fn for each item with the path set to key[i]. An absent key gives an empty list unless
 * VO_REQ, which also demands at least one element (what names it for messages). */
typedef vibopt_status (*vo_pitem_fn)(vo_pctx *c, struct fy_node *item, size_t i);
vibopt_status vo_plist(vo_pctx *c, struct fy_node *map, const char *key, unsigned flags,
                       const char *what, size_t stride, void **arr, size_t *n, vo_pitem_fn fn);

/* vo_pbands: append the list of frequency pairs [[a, b], ...] at n (a < b, Hz) to
 * *bands (2 per pair) / *nbands. */
vibopt_status vo_pbands(vo_pctx *c, struct fy_node *n, double **bands, size_t *nbands);

/* vo_parse_harmonic_sweep (model/parse_orders.c): harmonic item's range:, or order: with
 * speed:, and its crank_torque: into h; h->points must be read already (a sweep whose grid
 * cannot be formed is refused, problem_impl.h VO_HARMONIC_FREQ_MAX). */
vibopt_status vo_parse_harmonic_sweep(vo_pctx *c, struct fy_node *item, vo_harmonic *h);

/* vo_pshow: an SI value as a person reads it, in the file's default unit of q ("110 N/mm",
 * 6 significant digits) into buf; returns buf. */
const char *vo_pshow(const vo_pctx *c, vo_quantity q, double si, char *buf, size_t len);

/* Out of memory: message and VIBOPT_ENOMEM. */
vibopt_status vo_pnomem(vo_pctx *c);

/* Return the status of x when it fails. */
#define VO_TRY(x)                                                                         \
    do {                                                                                  \
        vibopt_status vo_try_st_ = (x);                                                   \
        if (vo_try_st_ != VIBOPT_OK)                                                      \
            return vo_try_st_;                                                            \
    } while (0)

/* Read a whole file (at most VO_FILE_MAX bytes) into a NUL-terminated malloc'd buffer.
 * Returns VIBOPT_OK, VIBOPT_EIO (errno text in err) or VIBOPT_EINPUT (too large). */
vibopt_status vo_pread_file(const char *path, char **buf, size_t *len, char *err, size_t errlen);

/* Limits (model/parse_limits.c), checked before the document is interpreted. vo_pcheck_text:
 * text is well-formed UTF-8 without control characters other than tab, LF and CR.
 * vo_pcheck_tree: at most VO_NODES_MAX values and VO_DEPTH_MAX levels with aliases
 * expanded, no scalar longer than VO_STRING_MAX. Both set "FILE:LINE:COL: ..." and
 * return VIBOPT_EINPUT on failure. */
vibopt_status vo_pcheck_text(vo_pctx *c, const char *text, size_t len);
vibopt_status vo_pcheck_tree(vo_pctx *c, struct fy_node *root);

/* Sections (model/parse_design.c): README 'Engine and forbidden bands', 'Catalogue' and
 * 'Design variables' to 'Optimiser'. */
void vo_parse_design_defaults(vo_design *d, vo_engine *e);
vibopt_status vo_parse_engine(vo_pctx *c, struct fy_node *n);
vibopt_status vo_parse_catalogue(vo_pctx *c, struct fy_node *design);
vibopt_status vo_parse_design(vo_pctx *c, struct fy_node *n);
/* The CSV of a `pulse: table` shock (model/parse_table.c; README 'Shock tables'). */
vibopt_status vo_parse_shock_table(vo_pctx *c, struct fy_node *file_node, vo_shock *s);

/* vo_parse_dynamic: the mount's `dynamic:` block, when present, into mt->dyn and
 * mt->dynamic (model/parse_dynamic.c; README 'Dynamic rates'). */
vibopt_status vo_parse_dynamic(vo_pctx *c, struct fy_node *item, vo_mount *mt);
/* vo_parse_dynamic_amplitude: the top-level `dynamic_amplitude: {modes: A, shock: A}` onto
 * every amplitude-dependent axis (model/parse_dynamic.c; contract 10.2); after the mounts. */
vibopt_status vo_parse_dynamic_amplitude(vo_pctx *c, struct fy_node *root);

/* model/parse_mount.c: a mount's properties (stiffness .. rotational rates, dynamic:) from item;
 * vo_parse_inertia: a body's inertia: or inertia_tensor: into J (global axes) and
 * vo_pcheck_tensor: J positive definite and a real mass distribution, errors at n;
 * vo_bushing_keys: what a link's bushing may say. */
vibopt_status vo_parse_mount_props(vo_pctx *c, struct fy_node *item, vo_mount *mt);
vibopt_status vo_parse_inertia(vo_pctx *c, struct fy_node *item, double J[9]);
vibopt_status vo_pcheck_tensor(vo_pctx *c, struct fy_node *n, const double J[9]);
extern const char *const vo_bushing_keys[];

/* model/parse_links.c: `links:` (contract 10.5), each appended to the bodies as a rigid
 * body and to the mounts as NAME.from and NAME.to. */
vibopt_status vo_parse_links(vo_pctx *c, struct fy_node *root);
/* spec_frequencies: at the top level (contract 10.7) into p->spec (model/parse_spec.c). */
vibopt_status vo_parse_spec_frequencies(vo_pctx *c, struct fy_node *root);
/* vo_parse_attach: the mount's `attachment:` block, when present, into mt->att
 * (model/parse_attach.c; contract 10.6); after the mount's rates are known. */
vibopt_status vo_parse_attach(vo_pctx *c, struct fy_node *item, vo_mount *mt);
/* vo_parse_part_attach: a catalogue part's `attachment:` into pt->att (model/parse_attach.c),
 * after the part's rates; a mount naming the part and writing none takes it. */
vibopt_status vo_parse_part_attach(vo_pctx *c, struct fy_node *item, vo_part *pt);
/* vo_parse_cons_isolation: the isolation_db constraint's min (dB, required) at n; an error
 * when no mount has an attachment. */
vibopt_status vo_parse_cons_isolation(vo_pctx *c, struct fy_node *n, vo_constraint *k);
/* sensitivity: {} at the top level (contract 12.1) into p->sensitivity
 * (model/parse_sensitivity.c). */
vibopt_status vo_parse_sensitivity(vo_pctx *c, struct fy_node *root);
/* export: at the top level (contract 12.4) into p->export_formats (model/parse_export.c). */
vibopt_status vo_parse_export(vo_pctx *c, struct fy_node *root);

/* vo_parse_robust: the top-level `tolerances:` and `robust:` (model/parse_robust.c; README
 * 'Robust design'); fills the robust defaults whether or not the blocks are present. */
vibopt_status vo_parse_robust(vo_pctx *c, struct fy_node *root);

/* vo_parse_events: the top-level `events:` list into c->p->events (model/parse_events.c;
 * README 'Drive events'); after the engine block and the loads. */
vibopt_status vo_parse_events(vo_pctx *c, struct fy_node *root);
/* vo_parse_doe: the top-level `doe:` and `measured:` (model/parse_doe.c; contract 12.2,
 * 12.3); after the design and the bodies are read. */
vibopt_status vo_parse_doe(vo_pctx *c, struct fy_node *root);

/* vo_parse_root: read every top-level key of the document (model/parse.c). */
vibopt_status vo_parse_root(vo_pctx *c, struct fy_node *root);

/* vo_parse_study: read the top-level `study:` value into c->p->study, each variant's text
 * built but not yet loaded (model/parse_study.c; model/load.c checks the variants). */
vibopt_status vo_parse_study(vo_pctx *c, struct fy_node *study);

/* vo_study_variant_text: the problem text of a variant: the file with the first `upto`
 * overrides of set applied (set NULL: none) and the study: section removed, as YAML;
 * *text is malloc'd. */
vibopt_status vo_study_variant_text(vo_pctx *c, struct fy_node *study, struct fy_node *set,
                                    size_t upto, char **text, size_t *len);

#endif
