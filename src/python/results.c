/* python/results.c: the Results type of the Python module (the modes, static load cases,
 * shocks, harmonic sweeps, torque roll axis and centres of stiffness of one analysis as
 * numpy arrays read from the C structs) and results.json as Python values. */
#include "module.h"
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct ResultsObject {
    PyObject_HEAD
    PyObject *owner;          /* keeps a and p alive (a Run), or NULL */
    vp_state *st;             /* the problem state (a reference), or NULL */
    vibopt_analysis *own;     /* an analysis of st->p handed over, back to the pool at the end */
    const vibopt_analysis *a;
    const vibopt_problem *p;
    int has_run;
    vibopt_run run;
    PyObject *modes, *statics, *shocks, *harmonics, *json;   /* built on first use */
} ResultsObject;

PyObject *vp_results_new(PyObject *owner, vp_state *st, vibopt_analysis *own,
                         const vibopt_analysis *a, const vibopt_problem *p,
                         const vibopt_run *run)
{
    ResultsObject *r = PyObject_New(ResultsObject, &vp_ResultsType);
    if (!r) {
        vibopt_analysis_free(own);
        return NULL;
    }
    r->owner = Py_XNewRef(owner);
    r->st = st;
    if (st)
        st->refs++;
    r->own = own;
    r->a = a;
    r->p = p;
    r->has_run = run != NULL;
    if (run)
        r->run = *run;
    r->modes = r->statics = r->shocks = r->harmonics = r->json = NULL;
    return (PyObject *)r;
}

static void results_dealloc(ResultsObject *r)
{
    if (r->own) {
        if (r->st && r->st->refs > 1 && r->st->npool < VP_POOL)
            r->st->pool[r->st->npool++] = r->own;   /* the problem lives on: keep it */
        else
            vibopt_analysis_free(r->own);
    }
    vp_state_decref(r->st);
    Py_XDECREF(r->owner);
    Py_XDECREF(r->modes);
    Py_XDECREF(r->statics);
    Py_XDECREF(r->shocks);
    Py_XDECREF(r->harmonics);
    Py_XDECREF(r->json);
    PyObject_Free(r);
}

static int valid(const ResultsObject *r, unsigned bit, const char *what)
{
    if (vibopt_analysis_valid(r->a) & bit)
        return 1;
    PyErr_Format(PyExc_AttributeError, "%s: not computed by this analysis (analyze(analyses=...) "
                 "left it out)", what);
    return 0;
}

static PyObject *labels(const vibopt_problem *p, size_t n)
{
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t k = 0; l && k < n; k++) {
        char buf[300];
        vibopt_problem_dof_label(p, k, buf, sizeof buf);
        PyObject *s = PyUnicode_FromString(buf);
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)k, s);
    }
    return l;
}

/* --- modes --------------------------------------------------------------------------------- */

static PyObject *make_modes(const ResultsObject *r)
{
    const vibopt_modes *m = vibopt_analysis_modes(r->a);
    size_t n = m->n;
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    PyObject *dom = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; dom && i < n; i++) {
        char buf[300];
        vibopt_problem_dof_label(r->p, m->dominant[i], buf, sizeof buf);
        PyObject *s = PyUnicode_FromString(buf);
        if (!s)
            Py_CLEAR(dom);
        else
            PyList_SET_ITEM(dom, (Py_ssize_t)i, s);
    }
    if (vp_put(d, "frequency_hz", vp_array1(m->freq_hz, n)) < 0 ||
        vp_put(d, "omega2", vp_array1(m->omega2, n)) < 0 ||
        vp_put(d, "ked", vp_array2(m->ked, n, n)) < 0 ||
        vp_put(d, "shape", vp_array2(m->shape, n, n)) < 0 ||
        vp_put(d, "phi", vp_array2(m->phi, n, n)) < 0 ||
        vp_put(d, "decoupling", vp_array1(m->decoupling, n)) < 0 ||
        vp_put(d, "dominant", dom) < 0 ||
        vp_put(d, "dominant_index", vp_array_size(m->dominant, n)) < 0 ||
        vp_put(d, "cluster", vp_array_size(m->cluster, n)) < 0 ||
        vp_put(d, "dofs", labels(r->p, n)) < 0 ||
        vp_put(d, "dynamic", PyBool_FromLong(m->dynamic)) < 0 ||
        vp_put(d, "static_rate_hz", m->dynamic ? vp_array1(m->static_rate_hz, n)
                                               : Py_NewRef(Py_None)) < 0)
        return Py_DECREF(d), NULL;
    return vp_namespace(d);
}

static PyObject *results_modes(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!r->modes && valid(r, VIBOPT_ANALYSIS_MODES, "modes"))
        r->modes = make_modes(r);
    return Py_XNewRef(r->modes);
}

/* --- per-item tables: fields of a C struct array as (items x width) arrays ------------------ */

typedef struct field {
    const char *name;
    size_t offset;
    size_t width;   /* doubles per item at offset */
} field;

/* d[f.name] = (n x width) array of the doubles at f.offset in n structs of size `size` */
static int put_fields(PyObject *d, const void *base, size_t n, size_t size, const field *f,
                      size_t nf)
{
    for (size_t k = 0; k < nf; k++) {
        npy_intp dims[2] = {(npy_intp)n, (npy_intp)f[k].width};
        PyObject *a = vp_array(NULL, f[k].width == 1 ? 1 : 2, dims);
        if (!a)
            return -1;
        double *out = PyArray_DATA((PyArrayObject *)a);
        for (size_t i = 0; i < n; i++)
            memcpy(out + i * f[k].width, (const char *)base + i * size + f[k].offset,
                   f[k].width * sizeof(double));
        if (vp_put(d, f[k].name, a) < 0)
            return -1;
    }
    return 0;
}

static PyObject *names_of(const vibopt_problem *p, vibopt_item what)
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

#define F(type, member, w) {#member, offsetof(type, member), w}

/* --- static -------------------------------------------------------------------------------- */

static const field static_body_fields[] = {
    F(vibopt_static_body, translation, 3), F(vibopt_static_body, rotation, 3),
    F(vibopt_static_body, tilt, 1)};
static const field static_mount_fields[] = {
    F(vibopt_static_mount, deflection, 3), F(vibopt_static_mount, force, 3),
    F(vibopt_static_mount, tangent_stiffness, 3), F(vibopt_static_mount, travel_used, 3),
    F(vibopt_static_mount, moment, 3)};

static PyObject *static_case(const ResultsObject *r, const vibopt_static_case *c)
{
    size_t nb = vibopt_problem_count(r->p, VIBOPT_BODIES);
    size_t nm = vibopt_problem_count(r->p, VIBOPT_MOUNTS);
    size_t n = vibopt_problem_dofs(r->p);
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    PyObject *cor = vp_array2(NULL, nb, 3);
    for (size_t b = 0; cor && b < nb; b++)
        for (int k = 0; k < 3; k++)
            ((double *)PyArray_DATA((PyArrayObject *)cor))[3 * b + (size_t)k] =
                c->bodies[b].has_center_of_rotation ? c->bodies[b].center_of_rotation[k] : NAN;
    if (vp_put(d, "q", vp_array1(c->q, n)) < 0 || vp_put(d, "f", vp_array1(c->f, n)) < 0 ||
        put_fields(d, c->bodies, nb, sizeof *c->bodies, static_body_fields, 3) < 0 ||
        vp_put(d, "center_of_rotation", cor) < 0 ||
        put_fields(d, c->mounts, nm, sizeof *c->mounts, static_mount_fields, 5) < 0 ||
        vp_put(d, "iterations", PyLong_FromSize_t(c->iterations)) < 0 ||
        vp_put(d, "bodies", names_of(r->p, VIBOPT_BODIES)) < 0 ||
        vp_put(d, "mounts", names_of(r->p, VIBOPT_MOUNTS)) < 0)
        return Py_DECREF(d), NULL;
    return vp_namespace(d);
}

static PyObject *results_static(ResultsObject *r, void *unused)
{
    (void)unused;
    if (r->statics || !valid(r, VIBOPT_ANALYSIS_STATIC, "static"))
        return Py_XNewRef(r->statics);
    const vibopt_static *w = vibopt_analysis_static(r->a);
    PyObject *d = PyDict_New();
    for (size_t i = 0; d && i < vibopt_problem_count(r->p, VIBOPT_LOADS); i++) {
        PyObject *c = static_case(r, vibopt_static_get(w, i));
        if (!c || PyDict_SetItemString(d, vibopt_problem_item_name(r->p, VIBOPT_LOADS, i), c) < 0)
            Py_CLEAR(d);
        Py_XDECREF(c);
    }
    r->statics = d;
    return Py_XNewRef(d);
}

/* --- shocks -------------------------------------------------------------------------------- */

static const field shock_mount_fields[] = {
    F(vibopt_shock_mount_peak, peak_deflection, 3), F(vibopt_shock_mount_peak, time_of_peak, 3),
    F(vibopt_shock_mount_peak, max_deflection, 3), F(vibopt_shock_mount_peak, time_of_max, 3),
    F(vibopt_shock_mount_peak, min_deflection, 3), F(vibopt_shock_mount_peak, time_of_min, 3),
    F(vibopt_shock_mount_peak, utilisation, 3), F(vibopt_shock_mount_peak, peak_travel_used, 3),
    F(vibopt_shock_mount_peak, peak_force, 3), F(vibopt_shock_mount_peak, total_max, 3),
    F(vibopt_shock_mount_peak, total_min, 3)};
static const field shock_body_fields[] = {
    F(vibopt_shock_body_peak, peak_translation, 3),
    F(vibopt_shock_body_peak, time_of_translation, 3),
    F(vibopt_shock_body_peak, peak_rotation, 3), F(vibopt_shock_body_peak, time_of_rotation, 3)};

static PyObject *shock_case(const ResultsObject *r, const vibopt_shock_result *s)
{
    PyObject *d = PyDict_New();
    if (!d)
        return NULL;
    if (vp_put(d, "t_end", PyFloat_FromDouble(s->t_end)) < 0 ||
        vp_put(d, "dt_output", PyFloat_FromDouble(s->dt_output)) < 0 ||
        vp_put(d, "step", PyFloat_FromDouble(s->step)) < 0 ||
        vp_put(d, "integrated", PyBool_FromLong(s->integrated)) < 0 ||
        vp_put(d, "steps", PyLong_FromSize_t(s->steps)) < 0 ||
        vp_put(d, "max_utilisation", PyFloat_FromDouble(s->max_utilisation)) < 0 ||
        vp_put(d, "max_travel_used", PyFloat_FromDouble(s->max_travel_used)) < 0 ||
        put_fields(d, s->mounts, s->nmounts, sizeof *s->mounts, shock_mount_fields, 11) < 0 ||
        put_fields(d, s->bodies, s->nbodies, sizeof *s->bodies, shock_body_fields, 4) < 0 ||
        vp_put(d, "bodies", names_of(r->p, VIBOPT_BODIES)) < 0 ||
        vp_put(d, "mounts", names_of(r->p, VIBOPT_MOUNTS)) < 0)
        return Py_DECREF(d), NULL;
    return vp_namespace(d);
}

static PyObject *results_shock(ResultsObject *r, void *unused)
{
    (void)unused;
    if (r->shocks || !valid(r, VIBOPT_ANALYSIS_SHOCK, "shock"))
        return Py_XNewRef(r->shocks);
    const vibopt_shock *w = vibopt_analysis_shock(r->a);
    PyObject *d = PyDict_New();
    for (size_t i = 0; d && i < vibopt_problem_count(r->p, VIBOPT_SHOCKS); i++) {
        PyObject *c = shock_case(r, vibopt_shock_get(w, i));
        if (!c || PyDict_SetItemString(d, vibopt_problem_item_name(r->p, VIBOPT_SHOCKS, i), c) < 0)
            Py_CLEAR(d);
        Py_XDECREF(c);
    }
    r->shocks = d;
    return Py_XNewRef(d);
}

/* --- harmonic sweeps ------------------------------------------------------------------------ */

static const field harm_mount_fields[] = {
    F(vibopt_harmonic_mount_peak, peak_deflection, 3),
    F(vibopt_harmonic_mount_peak, frequency_of_peak, 3),
    F(vibopt_harmonic_mount_peak, peak_force, 3),
    F(vibopt_harmonic_mount_peak, frequency_of_force, 3),
    F(vibopt_harmonic_mount_peak, peak_transmissibility, 1),
    F(vibopt_harmonic_mount_peak, frequency_of_transmissibility, 1)};
static const field harm_dof_fields[] = {
    {"peak_frequency_hz", offsetof(vibopt_harmonic_dof_peak, frequency_hz), 1},
    {"peak_amplitude", offsetof(vibopt_harmonic_dof_peak, amplitude), 1}};

static PyObject *harmonic_case(const ResultsObject *r, const vibopt_harmonic_result *h)
{
    size_t np = h->npoints, n = h->n, nm = h->nmounts;
    npy_intp d3[3] = {(npy_intp)np, (npy_intp)nm, 3};
    PyObject *d = PyDict_New(), *mp = PyDict_New();
    if (!d || !mp)
        return Py_XDECREF(d), Py_XDECREF(mp), NULL;
    if (vp_put(d, "frequency_hz", vp_array1(h->freq_hz, np)) < 0 ||
        vp_put(d, "applied", vp_array1(h->applied, np)) < 0 ||
        vp_put(d, "amplitude", vp_array2(h->amplitude, np, n)) < 0 ||
        vp_put(d, "phase", vp_array2(h->phase, np, n)) < 0 ||
        vp_put(d, "deflection", vp_array(h->deflection, 3, d3)) < 0 ||
        vp_put(d, "force", vp_array(h->force, 3, d3)) < 0 ||
        vp_put(d, "transmissibility", vp_array2(h->transmissibility, np, nm)) < 0 ||
        vp_put(d, "total_transmissibility", vp_array1(h->total_transmissibility, np)) < 0 ||
        vp_put(d, "natural_hz", vp_array1(h->natural_hz, h->nnatural)) < 0 ||
        put_fields(d, h->peaks, n, sizeof *h->peaks, harm_dof_fields, 2) < 0 ||
        vp_put(d, "peak_transmissibility", PyFloat_FromDouble(h->peak_transmissibility)) < 0 ||
        vp_put(d, "frequency_of_peak_transmissibility",
               PyFloat_FromDouble(h->frequency_of_peak_transmissibility)) < 0 ||
        vp_put(d, "order", h->is_order ? PyFloat_FromDouble(h->order) : Py_NewRef(Py_None)) < 0 ||
        vp_put(d, "speed", h->speed ? vp_array1(h->speed, np) : Py_NewRef(Py_None)) < 0 ||
        vp_put(d, "isolation_db", h->isolation_db ? vp_array(h->isolation_db, 3, d3)
                                                  : Py_NewRef(Py_None)) < 0 ||
        put_fields(mp, h->mounts, nm, sizeof *h->mounts, harm_mount_fields, 6) < 0 ||
        vp_put(d, "mount_peaks", vp_namespace(Py_NewRef(mp))) < 0 ||
        vp_put(d, "dofs", labels(r->p, n)) < 0 ||
        vp_put(d, "mounts", names_of(r->p, VIBOPT_MOUNTS)) < 0)
        return Py_DECREF(d), Py_DECREF(mp), NULL;
    Py_DECREF(mp);
    return vp_namespace(d);
}

static PyObject *results_harmonic(ResultsObject *r, void *unused)
{
    (void)unused;
    if (r->harmonics || !valid(r, VIBOPT_ANALYSIS_HARMONIC, "harmonic"))
        return Py_XNewRef(r->harmonics);
    const vibopt_harmonic *w = vibopt_analysis_harmonic(r->a);
    PyObject *d = PyDict_New();
    for (size_t i = 0; d && i < vibopt_problem_count(r->p, VIBOPT_HARMONICS); i++) {
        PyObject *c = harmonic_case(r, vibopt_harmonic_get(w, i));
        if (!c ||
            PyDict_SetItemString(d, vibopt_problem_item_name(r->p, VIBOPT_HARMONICS, i), c) < 0)
            Py_CLEAR(d);
        Py_XDECREF(c);
    }
    r->harmonics = d;
    return Py_XNewRef(d);
}

/* --- torque roll axis, centres of stiffness, warnings --------------------------------------- */

static PyObject *results_tra(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!valid(r, VIBOPT_ANALYSIS_MODES, "tra"))
        return NULL;
    const vibopt_tra *t = vibopt_analysis_tra(r->a);
    if (!t)
        Py_RETURN_NONE;
    PyObject *d = PyDict_New();
    if (!d || vp_put(d, "body", PyUnicode_FromString(vibopt_problem_item_name(r->p, VIBOPT_BODIES,
                                                                             t->body))) < 0 ||
        vp_put(d, "crank_axis", vp_array1(t->crank_axis, 3)) < 0 ||
        vp_put(d, "direction", vp_array1(t->direction, 3)) < 0 ||
        vp_put(d, "angle_to_crank", PyFloat_FromDouble(t->angle_to_crank)) < 0 ||
        vp_put(d, "roll_mode", PyLong_FromSize_t(t->roll_mode + 1)) < 0 ||
        vp_put(d, "roll_mode_frequency_hz", PyFloat_FromDouble(t->roll_mode_frequency_hz)) < 0 ||
        vp_put(d, "torque_decoupling", PyFloat_FromDouble(t->torque_decoupling)) < 0 ||
        vp_put(d, "mode_axis", vp_array1(t->mode_axis, 3)) < 0 ||
        vp_put(d, "roll_mode_angle", PyFloat_FromDouble(t->roll_mode_angle)) < 0 ||
        vp_put(d, "axis_offset", PyFloat_FromDouble(t->axis_offset)) < 0 ||
        vp_put(d, "axis_point", vp_array1(t->axis_point, 3)) < 0)
        return Py_XDECREF(d), NULL;
    return vp_namespace(d);
}

static PyObject *results_centres(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!vibopt_analysis_valid(r->a))
        return PyErr_Format(PyExc_AttributeError, "center_of_stiffness: no analysis");
    PyObject *d = PyDict_New();
    for (size_t b = 0; d && b < vibopt_problem_count(r->p, VIBOPT_BODIES); b++) {
        const vibopt_stiffness_centre *c = vibopt_analysis_stiffness_centre(r->a, b);
        double nan3[3] = {NAN, NAN, NAN};
        PyObject *e = PyDict_New();
        if (!e || vp_put(e, "position", vp_array1(c->ok ? c->position : nan3, 3)) < 0 ||
            vp_put(e, "distance", PyFloat_FromDouble(c->ok ? c->distance : NAN)) < 0 ||
            vp_put(e, "ok", PyBool_FromLong(c->ok)) < 0 ||
            vp_put(d, vibopt_problem_item_name(r->p, VIBOPT_BODIES, b), vp_namespace(e)) < 0) {
            Py_XDECREF(e);
            Py_CLEAR(d);
        }
    }
    return d;
}

static PyObject *results_warnings(ResultsObject *r, void *unused)
{
    (void)unused;
    size_t n = vibopt_analysis_warning_count(r->a);
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *s = PyUnicode_FromString(vibopt_analysis_warning(r->a, i));
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

static PyObject *results_analyses(ResultsObject *r, void *unused)
{
    (void)unused;
    static const char *const names[] = {"modes", "static", "shock", "harmonic"};
    unsigned v = vibopt_analysis_valid(r->a);
    PyObject *l = PyList_New(0);
    for (unsigned i = 0; l && i < 4; i++)
        if (v & (1u << i)) {
            PyObject *s = PyUnicode_FromString(names[i]);
            if (!s || PyList_Append(l, s) < 0)
                Py_CLEAR(l);
            Py_XDECREF(s);
        }
    return l;
}

/* --- results.json ---------------------------------------------------------------------------- */

/* numbers as numpy scalars, lists of numbers (null: NaN) as float arrays, lists of equal
 * arrays stacked; the rest as it is */
static PyObject *numpyfy(PyObject *o)
{
    if (PyBool_Check(o) || o == Py_None || PyUnicode_Check(o))
        return Py_NewRef(o);
    if (PyFloat_Check(o))
        return PyArray_Scalar(&((PyFloatObject *)o)->ob_fval, PyArray_DescrFromType(NPY_DOUBLE),
                              NULL);
    if (PyLong_Check(o)) {
        long long v = PyLong_AsLongLong(o);
        if (v == -1 && PyErr_Occurred())
            return NULL;
        npy_int64 x = (npy_int64)v;
        return PyArray_Scalar(&x, PyArray_DescrFromType(NPY_INT64), NULL);
    }
    if (PyDict_Check(o)) {
        PyObject *d = PyDict_New(), *k, *v;
        Py_ssize_t pos = 0;
        while (d && PyDict_Next(o, &pos, &k, &v)) {
            PyObject *c = numpyfy(v);
            if (!c || PyDict_SetItem(d, k, c) < 0)
                Py_CLEAR(d);
            Py_XDECREF(c);
        }
        return d;
    }
    if (!PyList_Check(o))
        return Py_NewRef(o);
    Py_ssize_t n = PyList_GET_SIZE(o), numbers = 0, nones = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *it = PyList_GET_ITEM(o, i);
        numbers += (PyFloat_Check(it) || PyLong_Check(it)) && !PyBool_Check(it);
        nones += it == Py_None;
    }
    if (n && numbers && numbers + nones == n) {
        PyObject *a = vp_array1(NULL, (size_t)n);
        for (Py_ssize_t i = 0; a && i < n; i++) {
            PyObject *it = PyList_GET_ITEM(o, i);
            ((double *)PyArray_DATA((PyArrayObject *)a))[i] =
                it == Py_None ? NAN : PyFloat_AsDouble(it);
        }
        return a;
    }
    PyObject *l = PyList_New(n);
    int stack = n > 0;
    for (Py_ssize_t i = 0; l && i < n; i++) {
        PyObject *c = numpyfy(PyList_GET_ITEM(o, i));
        if (!c)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, i, c);
        PyArrayObject *f = (PyArrayObject *)PyList_GET_ITEM(l, 0);
        stack = stack && PyArray_Check(c) && PyArray_TYPE((PyArrayObject *)c) == NPY_DOUBLE &&
                PyArray_NDIM((PyArrayObject *)c) == PyArray_NDIM(f) &&
                PyArray_CompareLists(PyArray_DIMS((PyArrayObject *)c), PyArray_DIMS(f),
                                     PyArray_NDIM(f));
    }
    if (!l || !stack)
        return l;
    PyObject *a = PyArray_FROMANY(l, NPY_DOUBLE, 0, 0, NPY_ARRAY_CARRAY);
    Py_DECREF(l);
    return a;
}

PyObject *vp_json_of_run(const vibopt_run *run)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return PyErr_NoMemory();
    Py_BEGIN_ALLOW_THREADS
    vibopt_results_fprint(run, f);
    Py_END_ALLOW_THREADS
    if (fclose(f) != 0 || !buf) {
        free(buf);
        return PyErr_NoMemory();
    }
    PyObject *json = PyImport_ImportModule("json");
    PyObject *v = json ? PyObject_CallMethod(json, "loads", "s#", buf, (Py_ssize_t)len) : NULL;
    free(buf);
    Py_XDECREF(json);
    if (!v)
        return NULL;
    PyObject *r = numpyfy(v);
    Py_DECREF(v);
    return r;
}

static PyObject *results_json(ResultsObject *r, void *unused)
{
    (void)unused;
    if (r->json)
        return Py_NewRef(r->json);
    if (!r->has_run || vibopt_analysis_valid(r->a) != VIBOPT_ANALYSIS_ALL)
        return PyErr_Format(PyExc_AttributeError, "json: needs a full analysis "
                            "(analyze() without analyses=)");
    r->json = vp_json_of_run(&r->run);
    return Py_XNewRef(r->json);
}

static PyObject *results_repr(ResultsObject *r)
{
    const vibopt_modes *m = vibopt_analysis_modes(r->a);
    if (!(vibopt_analysis_valid(r->a) & VIBOPT_ANALYSIS_MODES) || !m->n)
        return PyUnicode_FromFormat("<vibopt.Results of %s>", vibopt_problem_name(r->p));
    char buf[64];
    snprintf(buf, sizeof buf, "%.4g to %.4g Hz", m->freq_hz[0], m->freq_hz[m->n - 1]);
    return PyUnicode_FromFormat("<vibopt.Results of %s: %zu modes, %s>",
                                vibopt_problem_name(r->p), m->n, buf);
}

static PyGetSetDef results_getset[] = {
    {"modes", (getter)results_modes, NULL,
     "The modes, ascending: .frequency_hz (n), .omega2, .decoupling, .dominant (DOF\n"
     "labels), .ked[r, k] (kinetic energy fraction of DOF k in mode r), .shape[r, k]\n"
     "(largest component +1), .phi[r, k] (mass-normalised), .dofs, .cluster, ...", NULL},
    {"static", (getter)results_static, NULL,
     "Dict load case name -> .q, .f (per DOF), .translation/.rotation/.tilt/\n"
     ".center_of_rotation (per body), .deflection/.force/.tangent_stiffness/\n"
     ".travel_used/.moment (per mount, local u v w), .iterations. SI.", NULL},
    {"shock", (getter)results_shock, NULL,
     "Dict shock name -> peaks per mount (.peak_deflection, .time_of_peak,\n"
     ".max_deflection, .min_deflection, .utilisation, .peak_force, ...; mounts x 3)\n"
     "and per body (.peak_translation, .peak_rotation, ...), .t_end, ...", NULL},
    {"harmonic", (getter)results_harmonic, NULL,
     "Dict sweep name -> .frequency_hz (the axis), .amplitude[point, dof], .phase,\n"
     ".deflection/.force[point, mount, axis], .transmissibility[point, mount],\n"
     ".total_transmissibility, .natural_hz, .peak_transmissibility, .mount_peaks, ...", NULL},
    {"tra", (getter)results_tra, NULL,
     "The torque roll axis (.direction, .roll_mode (1-based), .torque_decoupling, ...),\n"
     "None without an engine: block.", NULL},
    {"center_of_stiffness", (getter)results_centres, NULL,
     "Dict body name -> .position, .distance (from the COG), .ok.", NULL},
    {"warnings", (getter)results_warnings, NULL, "Warnings of the analysis.", NULL},
    {"analyses", (getter)results_analyses, NULL, "The analyses computed.", NULL},
    {"json", (getter)results_json, NULL,
     "results.json as Python values: dicts, lists, numbers as numpy (lists of numbers\n"
     "as arrays, null as NaN), exactly the numbers the vibopt command writes.", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

PyTypeObject vp_ResultsType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "vibopt._vibopt.Results",
    .tp_basicsize = sizeof(ResultsObject),
    .tp_dealloc = (destructor)results_dealloc,
    .tp_repr = (reprfunc)results_repr,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The results of one analysis (Problem.analyze(), Run.results): numpy arrays,\n"
              "SI units, read from the library's own structures. They stay valid and\n"
              "unchanged whatever is done to the Problem afterwards.",
    .tp_getset = results_getset,
};
