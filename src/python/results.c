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
    PyObject *json;           /* built on first use (the records are built on each use:
                               * they hold the Results, which must not hold them) */
} ResultsObject;

PyObject *vp_results_new(PyObject *owner, vp_state *st, vibopt_analysis *own,
                         const vibopt_analysis *a, const vibopt_problem *p,
                         const vibopt_run *run)
{
    /* a Run's Results hold the Run, which holds them: a cycle the collector must see */
    ResultsObject *r = PyObject_GC_New(ResultsObject, &vp_ResultsType);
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
    r->json = NULL;
    PyObject_GC_Track(r);
    return (PyObject *)r;
}

static int results_traverse(ResultsObject *r, visitproc visit, void *arg)
{
    Py_VISIT(r->owner);
    Py_VISIT(r->json);
    return 0;
}

static void results_dealloc(ResultsObject *r)
{
    PyObject_GC_UnTrack(r);
    if (r->own) {
        if (r->st && r->st->refs > 1 && r->st->npool < VP_POOL)
            r->st->pool[r->st->npool++] = r->own;   /* the problem lives on: keep it */
        else
            vibopt_analysis_free(r->own);
    }
    vp_state_decref(r->st);
    Py_XDECREF(r->owner);
    Py_XDECREF(r->json);
    PyObject_GC_Del(r);
}

static int valid(const ResultsObject *r, unsigned bit, const char *what)
{
    if (vibopt_analysis_valid(r->a) & bit)
        return 1;
    PyErr_Format(PyExc_AttributeError, "%s: not computed by this analysis (analyze(analyses=...) "
                 "left it out)", what);
    return 0;
}

/* --- modes, static load cases, shocks, harmonic sweeps: records by name ----------------------- */

static PyObject *results_modes(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!valid(r, VIBOPT_ANALYSIS_MODES, "modes"))
        return NULL;
    return vp_record_new((PyObject *)r, r->p, VP_REC_MODES, vibopt_analysis_modes(r->a));
}

/* name -> record of each item of the list `what`, item i's struct from get(w, i) */
typedef const void *(*item_get)(const void *w, size_t i);

static PyObject *records(ResultsObject *r, vibopt_item what, vp_record_kind kind,
                         const void *w, item_get get)
{
    PyObject *d = PyDict_New();
    for (size_t i = 0; d && i < vibopt_problem_count(r->p, what); i++) {
        PyObject *c = vp_record_new((PyObject *)r, r->p, kind, get(w, i));
        if (!c || PyDict_SetItemString(d, vibopt_problem_item_name(r->p, what, i), c) < 0)
            Py_CLEAR(d);
        Py_XDECREF(c);
    }
    return d;
}

static const void *static_item(const void *w, size_t i) { return vibopt_static_get(w, i); }
static const void *shock_item(const void *w, size_t i) { return vibopt_shock_get(w, i); }
static const void *harmonic_item(const void *w, size_t i) { return vibopt_harmonic_get(w, i); }

static PyObject *results_static(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!valid(r, VIBOPT_ANALYSIS_STATIC, "static"))
        return NULL;
    return records(r, VIBOPT_LOADS, VP_REC_STATIC, vibopt_analysis_static(r->a),
                   static_item);
}

static PyObject *results_shock(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!valid(r, VIBOPT_ANALYSIS_SHOCK, "shock"))
        return NULL;
    return records(r, VIBOPT_SHOCKS, VP_REC_SHOCK, vibopt_analysis_shock(r->a),
                   shock_item);
}

static PyObject *results_harmonic(ResultsObject *r, void *unused)
{
    (void)unused;
    if (!valid(r, VIBOPT_ANALYSIS_HARMONIC, "harmonic"))
        return NULL;
    return records(r, VIBOPT_HARMONICS, VP_REC_HARMONIC,
                   vibopt_analysis_harmonic(r->a), harmonic_item);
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
        vp_put(d, "roll_mode", t->roll_mode ? PyLong_FromSize_t(t->roll_mode)
                                            : Py_NewRef(Py_None)) < 0 ||  /* 0: none */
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

/* the arrays of a cached results.json read-only: changed in place, the next read would
 * show the change as the command's number */
static void freeze(PyObject *o)
{
    if (PyArray_Check(o)) {
        PyArray_CLEARFLAGS((PyArrayObject *)o, NPY_ARRAY_WRITEABLE);
    } else if (PyDict_Check(o)) {
        PyObject *k, *v;
        Py_ssize_t pos = 0;
        while (PyDict_Next(o, &pos, &k, &v))
            freeze(v);
    } else if (PyList_Check(o)) {
        for (Py_ssize_t i = 0; i < PyList_GET_SIZE(o); i++)
            freeze(PyList_GET_ITEM(o, i));
    }
}

PyObject *vp_json_cached(PyObject **slot, const vibopt_run *run)
{
    if (!*slot) {
        PyObject *j = vp_json_of_run(run);   /* releases the GIL: another thread may fill it */
        if (!j)
            return NULL;
        freeze(j);
        if (*slot)
            Py_DECREF(j);
        else
            *slot = j;
    }
    return Py_NewRef(*slot);
}

static PyObject *results_json(ResultsObject *r, void *unused)
{
    (void)unused;
    if (r->json)
        return Py_NewRef(r->json);
    if (!r->has_run || vibopt_analysis_valid(r->a) != VIBOPT_ANALYSIS_ALL)
        return PyErr_Format(PyExc_AttributeError, "json: needs a full analysis "
                            "(analyze() without analyses=)");
    return vp_json_cached(&r->json, &r->run);
}

/* mount_rate(mount, frequency_hz): the storage rate and loss angle of each axis u v w at a
 * frequency, as mounts.csv gives them at the spec_frequencies (vibopt_analysis_mount_rate) */
static PyObject *results_mount_rate(ResultsObject *r, PyObject *args)
{
    PyObject *which;
    double f;
    size_t m;
    if (!PyArg_ParseTuple(args, "Od", &which, &f) || vp_mount_index(r->p, which, &m) < 0)
        return NULL;
    if (!valid(r, VIBOPT_ANALYSIS_SHOCK, "mount_rate (the operating point's tangents of the "
                                          "shock analysis)"))
        return NULL;
    double k[3], phi[3];
    for (int a = 0; a < 3; a++) {
        vibopt_status st = vibopt_analysis_mount_rate(r->a, m, a, f, &k[a], &phi[a]);
        if (st != VIBOPT_OK)
            return vp_raise(st, vibopt_analysis_errmsg(r->a));
    }
    PyObject *d = PyDict_New();
    if (!d || vp_put(d, "storage", vp_array1(k, 3)) < 0 ||
        vp_put(d, "loss_angle", vp_array1(phi, 3)) < 0)
        return Py_XDECREF(d), NULL;
    return vp_namespace(d);
}

static PyMethodDef results_methods[] = {
    {"mount_rate", (PyCFunction)results_mount_rate, METH_VARARGS,
     "mount_rate(mount, frequency_hz) -> .storage (3, N/m), .loss_angle (3, rad)\n\n"
     "A mount's (name or index) axes u v w at a frequency as mounts.csv gives them at\n"
     "the spec_frequencies: k* = k_t g(f) about the mount's own tangent rate at the\n"
     "operating point (k_t (1 + i eta) without a dynamic form), its real part and\n"
     "angle (NaN where k* = 0)."},
    {NULL, NULL, 0, NULL}};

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
     "The modes, ascending: .frequency_hz (n, Hz), .omega2 (rad^2/s^2), .decoupling,\n.dominant (DOF "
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
     "The torque roll axis (.direction, .roll_mode (1-based; None when no mode rotates),\n"
     ".torque_decoupling, ...),\n"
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
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_GC,
    .tp_traverse = (traverseproc)results_traverse,
    .tp_doc = "The results of one analysis (Problem.analyze(), Run.results): numpy arrays,\n"
              "SI units, read from the library's own structures. They stay valid and\n"
              "unchanged whatever is done to the Problem afterwards; the arrays are\n"
              "read-only (.copy() gives one's own).",
    .tp_getset = results_getset,
    .tp_methods = results_methods,
};
