/* python/record.c: the Record type of the Python module: a read-only view of one C result
 * struct (the modes, a static load case, a shock, a harmonic sweep) whose attributes are
 * numpy arrays built from the struct when first read, from a table of the struct's fields. */
#include "module.h"
#include <stddef.h>
#include <string.h>

typedef struct RecordObject RecordObject;
typedef PyObject *(*build_fn)(const RecordObject *rec, size_t offset, size_t width);

/* one attribute: its name, how it is built and from where in the struct */
typedef struct attr {
    const char *name;
    build_fn build;
    size_t offset, width;
} attr;

/* a kind of record: its name (for repr) and attributes */
typedef struct record_kind {
    const char *name;
    const attr *attrs;
    size_t nattrs;
} record_kind;

struct RecordObject {
    PyObject_HEAD
    PyObject *keep;              /* keeps the struct alive (the Results) */
    const vibopt_problem *p;
    const record_kind *kind;
    const void *base;            /* the C struct */
    PyObject *cache;             /* name -> value built, or NULL */
};

#define AT(rec, T, off) (*(const T *)(const void *)((const char *)(rec)->base + (off)))

static size_t dofs(const RecordObject *rec) { return vibopt_problem_dofs(rec->p); }
static size_t count(const RecordObject *rec, vibopt_item w)
{
    return vibopt_problem_count(rec->p, w);
}

static PyObject *names(const vibopt_problem *p, vibopt_item what)
{
    size_t n = vibopt_problem_count(p, what);
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *s = PyUnicode_FromString(vibopt_problem_item_name(p, what, i));
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

static PyObject *dof_labels(const vibopt_problem *p, const size_t *k, size_t n)
{
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        char buf[300];
        vibopt_problem_dof_label(p, k ? k[i] : i, buf, sizeof buf);
        PyObject *s = PyUnicode_FromString(buf);
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

/* (n x width) of the doubles at `offset` in n structs of `size` from `items` */
static PyObject *item_field(const void *items, size_t n, size_t size, size_t offset, size_t width)
{
    npy_intp dims[2] = {(npy_intp)n, (npy_intp)width};
    PyObject *a = vp_array(NULL, width == 1 ? 1 : 2, dims);
    if (!a)
        return NULL;
    double *out = PyArray_DATA((PyArrayObject *)a);
    for (size_t i = 0; i < n; i++)
        memcpy(out + i * width, (const char *)items + i * size + offset, width * sizeof(double));
    return a;
}

static PyObject *scalar(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return PyFloat_FromDouble(AT(rec, double, off));
}

static PyObject *size_value(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return PyLong_FromSize_t(AT(rec, size_t, off));
}

static PyObject *flag(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return PyBool_FromLong(AT(rec, int, off));
}

static PyObject *body_names(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return names(rec->p, VIBOPT_BODIES);
}

static PyObject *mount_names(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return names(rec->p, VIBOPT_MOUNTS);
}

static PyObject *all_dofs(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return dof_labels(rec->p, NULL, dofs(rec));
}

/* --- modes ------------------------------------------------------------------------------- */

static size_t nmodes(const RecordObject *rec) { return ((const vibopt_modes *)rec->base)->n; }

static PyObject *modes_vec(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return vp_array1(AT(rec, double *, off), nmodes(rec));
}

static PyObject *modes_mat(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return vp_array2(AT(rec, double *, off), nmodes(rec), nmodes(rec));
}

static PyObject *modes_sizes(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return vp_array_size(AT(rec, size_t *, off), nmodes(rec));
}

static PyObject *modes_dominant(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return dof_labels(rec->p, ((const vibopt_modes *)rec->base)->dominant, nmodes(rec));
}

static PyObject *modes_static_rate(const RecordObject *rec, size_t off, size_t w)
{
    const vibopt_modes *m = rec->base;
    return m->dynamic ? modes_vec(rec, off, w) : Py_NewRef(Py_None);
}

#define M(member, fn) {#member, fn, offsetof(vibopt_modes, member), 0}
static const attr modes_attrs[] = {
    {"frequency_hz", modes_vec, offsetof(vibopt_modes, freq_hz), 0},
    M(omega2, modes_vec), M(decoupling, modes_vec), M(ked, modes_mat), M(shape, modes_mat),
    M(phi, modes_mat), {"dominant", modes_dominant, 0, 0},
    {"dominant_index", modes_sizes, offsetof(vibopt_modes, dominant), 0},
    M(cluster, modes_sizes), {"dofs", all_dofs, 0, 0}, M(dynamic, flag),
    M(static_rate_hz, modes_static_rate)};

/* --- a static load case ------------------------------------------------------------------- */

static PyObject *case_dofs(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    return vp_array1(AT(rec, double *, off), dofs(rec));
}

static PyObject *static_body(const RecordObject *rec, size_t off, size_t w)
{
    const vibopt_static_case *c = rec->base;
    return item_field(c->bodies, count(rec, VIBOPT_BODIES), sizeof *c->bodies, off, w);
}

static PyObject *static_mount(const RecordObject *rec, size_t off, size_t w)
{
    const vibopt_static_case *c = rec->base;
    return item_field(c->mounts, count(rec, VIBOPT_MOUNTS), sizeof *c->mounts, off, w);
}

static PyObject *static_cor(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    const vibopt_static_case *c = rec->base;
    size_t nb = count(rec, VIBOPT_BODIES);
    PyObject *a = vp_array2(NULL, nb, 3);
    for (size_t b = 0; a && b < nb; b++)
        for (size_t k = 0; k < 3; k++)
            ((double *)PyArray_DATA((PyArrayObject *)a))[3 * b + k] =
                c->bodies[b].has_center_of_rotation ? c->bodies[b].center_of_rotation[k] : NAN;
    return a;
}

#define SB(member, w) {#member, static_body, offsetof(vibopt_static_body, member), w}
#define SM(member, w) {#member, static_mount, offsetof(vibopt_static_mount, member), w}
static const attr static_attrs[] = {
    {"q", case_dofs, offsetof(vibopt_static_case, q), 0},
    {"f", case_dofs, offsetof(vibopt_static_case, f), 0},
    SB(translation, 3), SB(rotation, 3), SB(tilt, 1), {"center_of_rotation", static_cor, 0, 0},
    SM(deflection, 3), SM(force, 3), SM(tangent_stiffness, 3), SM(travel_used, 3),
    SM(moment, 3), {"iterations", size_value, offsetof(vibopt_static_case, iterations), 0},
    {"bodies", body_names, 0, 0}, {"mounts", mount_names, 0, 0}};

/* --- a shock --------------------------------------------------------------------------------- */

static PyObject *shock_mount(const RecordObject *rec, size_t off, size_t w)
{
    const vibopt_shock_result *s = rec->base;
    return item_field(s->mounts, s->nmounts, sizeof *s->mounts, off, w);
}

static PyObject *shock_body(const RecordObject *rec, size_t off, size_t w)
{
    const vibopt_shock_result *s = rec->base;
    return item_field(s->bodies, s->nbodies, sizeof *s->bodies, off, w);
}

#define SS(member, fn) {#member, fn, offsetof(vibopt_shock_result, member), 0}
#define SK(member) {#member, shock_mount, offsetof(vibopt_shock_mount_peak, member), 3}
#define SKB(member) {#member, shock_body, offsetof(vibopt_shock_body_peak, member), 3}
static const attr shock_attrs[] = {
    SS(t_end, scalar), SS(dt_output, scalar), SS(step, scalar), SS(integrated, flag),
    SS(steps, size_value), SS(max_utilisation, scalar), SS(max_travel_used, scalar),
    SK(peak_deflection), SK(time_of_peak), SK(max_deflection), SK(time_of_max),
    SK(min_deflection), SK(time_of_min), SK(utilisation), SK(peak_travel_used), SK(peak_force),
    SK(total_max), SK(total_min), SKB(peak_translation), SKB(time_of_translation),
    SKB(peak_rotation), SKB(time_of_rotation), {"bodies", body_names, 0, 0},
    {"mounts", mount_names, 0, 0}};

/* --- a harmonic sweep ------------------------------------------------------------------------ */

#define H(rec) ((const vibopt_harmonic_result *)(rec)->base)

static PyObject *harm_points(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    const double *v = AT(rec, double *, off);
    return v ? vp_array1(v, H(rec)->npoints) : Py_NewRef(Py_None);
}

/* npoints x width (width 0: x n DOFs, 1: x nmounts) */
static PyObject *harm_matrix(const RecordObject *rec, size_t off, size_t w)
{
    return vp_array2(AT(rec, double *, off), H(rec)->npoints, w ? H(rec)->nmounts : H(rec)->n);
}

/* npoints x nmounts x 3; None where the struct has none */
static PyObject *harm_axes(const RecordObject *rec, size_t off, size_t w)
{
    (void)w;
    const double *v = AT(rec, double *, off);
    npy_intp d[3] = {(npy_intp)H(rec)->npoints, (npy_intp)H(rec)->nmounts, 3};
    return v ? vp_array(v, 3, d) : Py_NewRef(Py_None);
}

static PyObject *harm_natural(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return vp_array1(H(rec)->natural_hz, H(rec)->nnatural);
}

static PyObject *harm_dof_peak(const RecordObject *rec, size_t off, size_t w)
{
    return item_field(H(rec)->peaks, H(rec)->n, sizeof *H(rec)->peaks, off, w);
}

static PyObject *harm_order(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return H(rec)->is_order ? PyFloat_FromDouble(H(rec)->order) : Py_NewRef(Py_None);
}

static PyObject *harm_mount_peak(const RecordObject *rec, size_t off, size_t w)
{
    return item_field(H(rec)->mounts, H(rec)->nmounts, sizeof *H(rec)->mounts, off, w);
}

static PyObject *harm_mount_peaks(const RecordObject *rec, size_t off, size_t w);

#define HS(member, fn, w) {#member, fn, offsetof(vibopt_harmonic_result, member), w}
static const attr harmonic_attrs[] = {
    {"frequency_hz", harm_points, offsetof(vibopt_harmonic_result, freq_hz), 0},
    HS(applied, harm_points, 0), HS(total_transmissibility, harm_points, 0),
    HS(speed, harm_points, 0), HS(amplitude, harm_matrix, 0), HS(phase, harm_matrix, 0),
    HS(transmissibility, harm_matrix, 1), HS(deflection, harm_axes, 0), HS(force, harm_axes, 0),
    HS(isolation_db, harm_axes, 0), HS(own_deflection, harm_axes, 0),
    {"natural_hz", harm_natural, 0, 0},
    {"peak_frequency_hz", harm_dof_peak, offsetof(vibopt_harmonic_dof_peak, frequency_hz), 1},
    {"peak_amplitude", harm_dof_peak, offsetof(vibopt_harmonic_dof_peak, amplitude), 1},
    HS(peak_transmissibility, scalar, 0), HS(frequency_of_peak_transmissibility, scalar, 0),
    {"order", harm_order, 0, 0}, {"mount_peaks", harm_mount_peaks, 0, 0},
    {"dofs", all_dofs, 0, 0}, {"mounts", mount_names, 0, 0}};

#define HM(member, w) {#member, harm_mount_peak, offsetof(vibopt_harmonic_mount_peak, member), w}
static const attr harmonic_mount_attrs[] = {
    HM(peak_deflection, 3), HM(frequency_of_peak, 3), HM(peak_force, 3),
    HM(frequency_of_force, 3), HM(peak_transmissibility, 1),
    HM(frequency_of_transmissibility, 1), {"mounts", mount_names, 0, 0}};

#define KIND(name, attrs) {name, attrs, sizeof attrs / sizeof attrs[0]}
static const record_kind kinds[] = {
    [VP_REC_MODES] = KIND("modes", modes_attrs),
    [VP_REC_STATIC] = KIND("static load case", static_attrs),
    [VP_REC_SHOCK] = KIND("shock", shock_attrs),
    [VP_REC_HARMONIC] = KIND("harmonic sweep", harmonic_attrs),
    [VP_REC_HARMONIC_MOUNTS] = KIND("mount peaks", harmonic_mount_attrs)};

/* --- the type ------------------------------------------------------------------------------- */

PyObject *vp_record_new(PyObject *keep, const vibopt_problem *p, vp_record_kind kind,
                        const void *base)
{
    RecordObject *r = PyObject_New(RecordObject, &vp_RecordType);
    if (!r)
        return NULL;
    r->keep = Py_NewRef(keep);
    r->p = p;
    r->kind = &kinds[kind];
    r->base = base;
    r->cache = NULL;
    return (PyObject *)r;
}

static PyObject *harm_mount_peaks(const RecordObject *rec, size_t off, size_t w)
{
    (void)off, (void)w;
    return vp_record_new(rec->keep, rec->p, VP_REC_HARMONIC_MOUNTS, rec->base);
}

static void record_dealloc(RecordObject *r)
{
    Py_XDECREF(r->keep);
    Py_XDECREF(r->cache);
    PyObject_Free(r);
}

static PyObject *record_getattro(RecordObject *r, PyObject *name)
{
    if (r->cache) {
        PyObject *v = PyDict_GetItemWithError(r->cache, name);
        if (v || PyErr_Occurred())
            return Py_XNewRef(v);
    }
    const char *s = PyUnicode_AsUTF8(name);
    if (!s)
        return NULL;
    for (size_t i = 0; i < r->kind->nattrs; i++) {
        const attr *a = &r->kind->attrs[i];
        if (strcmp(s, a->name))
            continue;
        PyObject *v = a->build(r, a->offset, a->width);
        if (v && PyArray_Check(v))   /* cached: a change in place would show on next reads */
            PyArray_CLEARFLAGS((PyArrayObject *)v, NPY_ARRAY_WRITEABLE);
        if (!v || (!r->cache && !(r->cache = PyDict_New())) ||
            PyDict_SetItem(r->cache, name, v) < 0)
            return Py_XDECREF(v), NULL;
        return v;
    }
    return PyObject_GenericGetAttr((PyObject *)r, name);
}

static PyObject *record_dir(RecordObject *r, PyObject *unused)
{
    (void)unused;
    PyObject *l = PyList_New((Py_ssize_t)r->kind->nattrs);
    for (size_t i = 0; l && i < r->kind->nattrs; i++) {
        PyObject *s = PyUnicode_FromString(r->kind->attrs[i].name);
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

static PyObject *record_as_dict(RecordObject *r, PyObject *unused)
{
    (void)unused;
    PyObject *d = PyDict_New();
    for (size_t i = 0; d && i < r->kind->nattrs; i++) {
        PyObject *k = PyUnicode_FromString(r->kind->attrs[i].name);
        PyObject *v = k ? record_getattro(r, k) : NULL;
        if (!v || PyDict_SetItem(d, k, v) < 0)
            Py_CLEAR(d);
        Py_XDECREF(k);
        Py_XDECREF(v);
    }
    return d;
}

static PyObject *record_repr(RecordObject *r)
{
    return PyUnicode_FromFormat("<vibopt %s of %s: %s, ...>", r->kind->name,
                                vibopt_problem_name(r->p), r->kind->attrs[0].name);
}

static PyMethodDef record_methods[] = {
    {"__dir__", (PyCFunction)record_dir, METH_NOARGS, "The attributes."},
    {"as_dict", (PyCFunction)record_as_dict, METH_NOARGS,
     "as_dict() -> dict\n\nEvery attribute by name."},
    {NULL, NULL, 0, NULL}};

PyTypeObject vp_RecordType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "vibopt._vibopt.Record",
    .tp_basicsize = sizeof(RecordObject),
    .tp_dealloc = (destructor)record_dealloc,
    .tp_repr = (reprfunc)record_repr,
    .tp_getattro = (getattrofunc)record_getattro,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "One result of an analysis (the modes, a static load case, a shock, a harmonic\n"
              "sweep): its attributes (dir() lists them) are numpy arrays read from the\n"
              "library's structures when first used, SI units.",
    .tp_methods = record_methods,
};
