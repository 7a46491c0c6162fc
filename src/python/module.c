/* python/module.c: the CPython extension module _vibopt (import vibopt): the module, its
 * Error exception, the numpy helpers and the Problem type (load, read and change by key
 * path, write, analyse; the studies are in studies.c, the results in results.c). */
#define VP_IMPORT_ARRAY
#include "module.h"
#include <ctype.h>
#include <stdio.h>
#include <string.h>

PyObject *vp_Error;
static PyObject *simple_namespace;

/* --- problem states ------------------------------------------------------------------------ */

vp_state *vp_state_new(vibopt_problem *p)
{
    vp_state *st = PyMem_RawCalloc(1, sizeof *st);
    if (!st) {
        vibopt_problem_free(p);
        return NULL;
    }
    st->p = p;
    st->refs = 1;
    return st;
}

void vp_state_clear_pool(vp_state *st)
{
    for (size_t i = 0; i < st->npool; i++)
        vibopt_analysis_free(st->pool[i]);
    st->npool = 0;
}

void vp_state_decref(vp_state *st)
{
    if (!st || --st->refs > 0)
        return;
    vp_state_clear_pool(st);
    vibopt_problem_free(st->p);
    PyMem_RawFree(st);
}

/* --- errors -------------------------------------------------------------------------------- */

static const char *status_name(vibopt_status st)
{
    switch (st) {
#define VP_X_NAME(name, code, text) case name: return #name + 7;
        VIBOPT_STATUS_LIST(VP_X_NAME)
#undef VP_X_NAME
    }
    return "UNKNOWN";
}

/* a key path ("mounts[front-left].stiffness", "design.optimizer.algorithm"), not a file name
 * nor a function ("vibopt_doe_set", "doe()") */
static int looks_like_key(const char *s, size_t n)
{
    static const char *const file_ends[] = {".problem", ".csv", ".yaml", ".json"};
    if ((!isalpha((unsigned char)s[0]) && s[0] != '_') || (n > 7 && !memcmp(s, "vibopt_", 7)))
        return 0;
    for (size_t i = 0; i < n; i++)
        if (isspace((unsigned char)s[i]) || s[i] == '/' || s[i] == '(' || s[i] == ')')
            return 0;
    for (size_t i = 0; i < sizeof file_ends / sizeof file_ends[0]; i++) {
        size_t k = strlen(file_ends[i]);
        if (n >= k && !memcmp(s + n - k, file_ends[i], k))
            return 0;
    }
    return 1;
}

/* "FILE:LINE:COLUMN: key: text": the first ":digits:digits: " ends the file name; the key is
 * the next word when a ": " follows it */
static void parse_message(const char *msg, PyObject *exc)
{
    PyObject *file = Py_None, *key = Py_None;
    long line = -1, col = -1;
    const char *rest = msg;
    for (const char *c = strchr(msg, ':'); c; c = strchr(c + 1, ':')) {
        char *e1, *e2;
        long l = strtol(c + 1, &e1, 10);
        if (e1 == c + 1 || *e1 != ':' || !isdigit((unsigned char)e1[1]))
            continue;
        long k = strtol(e1 + 1, &e2, 10);
        if (*e2 != ':')
            continue;
        file = PyUnicode_DecodeUTF8(msg, c - msg, "replace");
        line = l, col = k;
        rest = e2 + 1;
        while (*rest == ' ')
            rest++;
        break;
    }
    const char *sep = strstr(rest, ": ");
    if (sep && sep > rest && looks_like_key(rest, (size_t)(sep - rest)))
        key = PyUnicode_FromStringAndSize(rest, sep - rest);
    PyObject *ln = line >= 0 ? PyLong_FromLong(line) : Py_NewRef(Py_None);
    PyObject *cl = col >= 0 ? PyLong_FromLong(col) : Py_NewRef(Py_None);
    PyObject_SetAttrString(exc, "file", file ? file : Py_None);
    PyObject_SetAttrString(exc, "key", key ? key : Py_None);
    PyObject_SetAttrString(exc, "line", ln ? ln : Py_None);
    PyObject_SetAttrString(exc, "column", cl ? cl : Py_None);
    if (file != Py_None)
        Py_XDECREF(file);
    if (key != Py_None)
        Py_XDECREF(key);
    Py_XDECREF(ln);
    Py_XDECREF(cl);
}

/* the library's words for a C caller, in a Python user's: its function names, the call
 * that raised (a table: the first match of each row is replaced) */
static const struct { const char *c, *py; } py_words[] = {
    {"vibopt_montecarlo_run: ", "monte_carlo(): "}, {"vibopt_montecarlo_set: ", "monte_carlo(): "},
    {"vibopt_doe_set: ", "doe(): "}, {"vibopt_doe_run: ", "doe(): "},
    {"vibopt_analysis_mount_rate: ", "mount_rate(): "},
    {"vibopt_problem_mount_bodies: ", "mount_bodies(): "},
    {"vibopt_problem_get_text and vibopt_problem_set_text; libvibopt(3) lists",
     "get_text() and set_text(); vibopt-python(3) QUANTITIES lists"},
    {"with vibopt_problem_set_text)", "with set_text())"},
    {"copy it first (vibopt_problem_copy)", "copy it first (p.copy())"}};

/* msg with py_words replaced, in buf (msg itself when nothing is) */
static const char *python_words(const char *msg, char *buf, size_t len)
{
    const char *cur = msg;
    for (size_t i = 0; i < sizeof py_words / sizeof py_words[0]; i++) {
        const char *at = strstr(cur, py_words[i].c);
        if (!at)
            continue;
        char tmp[2048];
        snprintf(tmp, sizeof tmp, "%.*s%s%s", (int)(at - cur), cur, py_words[i].py,
                 at + strlen(py_words[i].c));
        snprintf(buf, len, "%s", tmp);
        cur = buf;
    }
    return cur;
}

PyObject *vp_raise(vibopt_status st, const char *msg)
{
    char words[2048];
    /* an exception left pending meanwhile (numpy's xerbla_ sets one when LAPACK is called
     * wrongly) would make the call below a SystemError: the library's error wins */
    PyErr_Clear();
    if (!msg || !msg[0])
        msg = vibopt_strerror(st);
    if (strlen(msg) < sizeof words - 64)   /* a longer one stays as it is */
        msg = python_words(msg, words, sizeof words);
    /* a file name need not be UTF-8: its bytes are shown replaced, not refused */
    PyObject *m = PyUnicode_DecodeUTF8(msg, (Py_ssize_t)strlen(msg), "replace");
    PyObject *exc = m ? PyObject_CallOneArg(vp_Error, m) : NULL;
    if (!exc)
        return Py_XDECREF(m), NULL;
    parse_message(msg, exc);
    PyObject *s = PyUnicode_FromString(status_name(st));
    PyObject_SetAttrString(exc, "status", s ? s : Py_None);
    PyObject_SetAttrString(exc, "message", m ? m : Py_None);
    Py_XDECREF(s);
    Py_XDECREF(m);
    PyErr_Clear();   /* a failed attribute set above: the exception is still whole */
    PyErr_SetObject(vp_Error, exc);
    Py_DECREF(exc);
    return NULL;
}

/* --- numpy and small helpers ---------------------------------------------------------------- */

PyObject *vp_array(const double *v, int nd, const npy_intp *dims)
{
    PyObject *a = PyArray_SimpleNew(nd, (npy_intp *)dims, NPY_DOUBLE);
    if (a && v)
        memcpy(PyArray_DATA((PyArrayObject *)a), v, (size_t)PyArray_NBYTES((PyArrayObject *)a));
    return a;
}

PyObject *vp_array1(const double *v, size_t n)
{
    npy_intp d[1] = {(npy_intp)n};
    return vp_array(v, 1, d);
}

PyObject *vp_array2(const double *v, size_t rows, size_t cols)
{
    npy_intp d[2] = {(npy_intp)rows, (npy_intp)cols};
    return vp_array(v, 2, d);
}

PyObject *vp_array_size(const size_t *v, size_t n)
{
    npy_intp d[1] = {(npy_intp)n};
    PyObject *a = PyArray_SimpleNew(1, d, NPY_INT64);
    if (a)
        for (size_t i = 0; i < n; i++)
            ((npy_int64 *)PyArray_DATA((PyArrayObject *)a))[i] = (npy_int64)v[i];
    return a;
}

PyObject *vp_namespace(PyObject *kw)
{
    if (!kw)
        return NULL;
    PyObject *empty = PyTuple_New(0);
    PyObject *ns = empty ? PyObject_Call(simple_namespace, empty, kw) : NULL;
    Py_XDECREF(empty);
    Py_DECREF(kw);
    return ns;
}

int vp_put(PyObject *d, const char *key, PyObject *value)
{
    if (!value)
        return -1;
    int rc = PyDict_SetItemString(d, key, value);
    Py_DECREF(value);
    return rc;
}

/* --- Problem ----------------------------------------------------------------------------- */

static const char *const kind_names[VIBOPT_NITEMS] = {
    "bodies", "mounts", "loads", "shocks", "harmonics", "variables"};

static int kind_of(PyObject *o, vibopt_item *what)
{
    const char *s = PyUnicode_Check(o) ? PyUnicode_AsUTF8(o) : NULL;
    for (int i = 0; s && i < VIBOPT_NITEMS; i++)
        if (!strcmp(s, kind_names[i]) || (i == VIBOPT_LOADS && !strcmp(s, "load_cases"))) {
            *what = (vibopt_item)i;
            return 0;
        }
    PyErr_Format(PyExc_ValueError, "unknown kind %R (bodies, mounts, loads, shocks, "
                 "harmonics, variables)", o);
    return -1;
}

PyObject *vp_problem_wrap(PyTypeObject *type, vibopt_problem *p)
{
    ProblemObject *o = (ProblemObject *)type->tp_alloc(type, 0);
    if (!o) {
        vibopt_problem_free(p);
        return NULL;
    }
    if (!(o->st = vp_state_new(p))) {
        Py_DECREF(o);
        return PyErr_NoMemory();
    }
    return (PyObject *)o;
}

static void problem_dealloc(ProblemObject *self)
{
    vp_state_decref(self->st);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

static int problem_init(ProblemObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"path", "text", "filename", NULL};
    PyObject *path_o = Py_None, *bytes = NULL;
    const char *path = NULL, *text = NULL, *filename = "<string>";
    Py_ssize_t len = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|O$z#s", names, &path_o, &text, &len, &filename))
        return -1;
    if (path_o != Py_None && text) {
        PyErr_SetString(PyExc_TypeError, "Problem(): a path or text=, not both");
        return -1;
    }
    if (path_o == Py_None && !text) {   /* an empty problem can do nothing: say so now */
        PyErr_SetString(PyExc_TypeError, "Problem(): a path or text= is required "
                        "(vibopt.load(path), vibopt.loads(text))");
        return -1;
    }
    /* the path as the file system's bytes (os.fsencode) */
    if (path_o != Py_None && !PyUnicode_FSConverter(path_o, &bytes))
        return -1;
    path = bytes ? PyBytes_AS_STRING(bytes) : NULL;
    vibopt_problem *p = vibopt_problem_create();
    if (!p) {
        Py_XDECREF(bytes);
        PyErr_NoMemory();
        return -1;
    }
    vibopt_status st = VIBOPT_OK;
    if (path || text) {
        Py_BEGIN_ALLOW_THREADS
        st = path ? vibopt_problem_load(p, path)
                  : vibopt_problem_load_string(p, text, (size_t)len, filename);
        Py_END_ALLOW_THREADS
    }
    Py_XDECREF(bytes);
    if (st != VIBOPT_OK) {
        vp_raise(st, vibopt_errmsg(p));
        vibopt_problem_free(p);
        return -1;
    }
    vp_state *ns = vp_state_new(p);
    if (!ns) {
        PyErr_NoMemory();
        return -1;
    }
    vp_state_decref(self->st);
    self->st = ns;
    return 0;
}

static PyObject *problem_new(PyTypeObject *type, PyObject *args, PyObject *kw)
{
    (void)args, (void)kw;
    vibopt_problem *p = vibopt_problem_create();
    return p ? vp_problem_wrap(type, p) : PyErr_NoMemory();
}

/* the problem to change: shared with Results (or a computation under way), it is copied
 * first so that they keep what they were computed from; the spare analyses go */
static vibopt_problem *writable(ProblemObject *self)
{
    vp_state *st = self->st;
    if (st->refs > 1) {
        vibopt_problem *c = vibopt_problem_copy(st->p);
        vp_state *ns = c ? vp_state_new(c) : NULL;
        if (!ns)
            return PyErr_NoMemory(), NULL;
        vp_state_decref(st);
        self->st = ns;
    } else {
        vp_state_clear_pool(st);
    }
    return self->st->p;
}

static PyObject *problem_copy(ProblemObject *self, PyObject *unused)
{
    (void)unused;
    vibopt_problem *c = vibopt_problem_copy(self->st->p);
    return c ? vp_problem_wrap(Py_TYPE(self), c) : PyErr_NoMemory();
}

static PyObject *problem_get(ProblemObject *self, PyObject *args)
{
    const char *key;
    if (!PyArg_ParseTuple(args, "s", &key))
        return NULL;
    double small[64];
    size_t n = 0;
    vibopt_status st = vp_get(self->st->p, key, small, 64, &n);
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(self->st->p));
    if (n == 1)
        return PyFloat_FromDouble(small[0]);
    if (n <= 64)
        return vp_array1(small, n);
    PyObject *a = vp_array1(NULL, n);
    if (!a)
        return NULL;
    st = vp_get(self->st->p, key, PyArray_DATA((PyArrayObject *)a), n, &n);
    if (st != VIBOPT_OK) {
        Py_DECREF(a);
        return vp_raise(st, vp_msg(self->st->p));
    }
    return a;
}

/* the numbers of a value to set: a number, a sequence or an array of integers or floats
 * (any shape, read in C order: a 3 x 3 inertia tensor row by row), as doubles. None, bools,
 * strings, complex and other objects are refused (TypeError), not read as NaN, 1 or a
 * number in a string: a quantity is set in SI numbers, units go through set_text. */
static PyArrayObject *numbers_of(const char *key, PyObject *value)
{
    PyArrayObject *in = (PyArrayObject *)PyArray_FromAny(value, NULL, 0, 0, 0, NULL);
    if (!in)
        return NULL;   /* numpy's message (a ragged list, ...) */
    int t = PyArray_TYPE(in);
    if (!PyTypeNum_ISINTEGER(t) && !PyTypeNum_ISFLOAT(t)) {
        PyErr_Format(PyExc_TypeError, "%s: expected numbers (SI), got %s (a text with "
                     "units goes through set_text)", key,
                     value == Py_None ? "None" : PyTypeNum_ISBOOL(t) ? "booleans"
                     : PyArray_DESCR(in)->typeobj->tp_name);
        Py_DECREF(in);
        return NULL;
    }
    PyArrayObject *a = (PyArrayObject *)PyArray_FROMANY((PyObject *)in, NPY_DOUBLE, 0, 0,
                                                        NPY_ARRAY_CARRAY_RO | NPY_ARRAY_FORCECAST);
    Py_DECREF(in);
    return a;
}

static PyObject *problem_set(ProblemObject *self, PyObject *args)
{
    const char *key;
    PyObject *value;
    if (!PyArg_ParseTuple(args, "sO", &key, &value))
        return NULL;
    PyArrayObject *a = numbers_of(key, value);
    if (!a)
        return NULL;
    vibopt_problem *p = writable(self);
    vibopt_status st = p ? vp_set(p, key, PyArray_DATA(a), (size_t)PyArray_SIZE(a)) : VIBOPT_OK;
    Py_DECREF(a);
    if (!p)
        return NULL;
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(p));
    Py_RETURN_NONE;
}

static PyObject *problem_set_text(ProblemObject *self, PyObject *args)
{
    const char *key, *yaml;
    if (!PyArg_ParseTuple(args, "ss", &key, &yaml))
        return NULL;
    vibopt_problem *p = writable(self);
    if (!p)
        return NULL;
    vibopt_status st = vp_set_text(p, key, yaml);
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(p));
    Py_RETURN_NONE;
}

static PyObject *text_result(char *s, const vibopt_problem *p)
{
    if (!s)
        return vp_raise(VIBOPT_EARG, vp_msg(p));
    PyObject *r = PyUnicode_FromString(s);
    vp_free(s);
    return r;
}

static PyObject *problem_get_text(ProblemObject *self, PyObject *args)
{
    const char *key;
    if (!PyArg_ParseTuple(args, "s", &key))
        return NULL;
    return text_result(vp_get_text(self->st->p, key), self->st->p);
}

static PyObject *problem_text(ProblemObject *self, PyObject *unused)
{
    (void)unused;
    return text_result(vp_text(self->st->p), self->st->p);
}

static PyObject *problem_write(ProblemObject *self, PyObject *args)
{
    PyObject *path;
    if (!PyArg_ParseTuple(args, "O&", PyUnicode_FSConverter, &path))
        return NULL;
    /* written from a copy with the GIL released: another thread may change (or read, which
     * writes the message buffer) this problem meanwhile */
    vibopt_problem *c = vibopt_problem_copy(self->st->p);
    if (!c)
        return Py_DECREF(path), PyErr_NoMemory();
    vibopt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = vp_write(c, PyBytes_AS_STRING(path));
    Py_END_ALLOW_THREADS
    Py_DECREF(path);
    PyObject *r = st != VIBOPT_OK ? vp_raise(st, vp_msg(c)) : Py_NewRef(Py_None);
    vibopt_problem_free(c);
    return r;
}

static PyObject *problem_add(ProblemObject *self, PyObject *args)
{
    PyObject *kind;
    const char *yaml;
    vibopt_item what;
    if (!PyArg_ParseTuple(args, "Os", &kind, &yaml) || kind_of(kind, &what) < 0)
        return NULL;
    vibopt_problem *p = writable(self);
    if (!p)
        return NULL;
    vibopt_status st = vp_add(p, what, yaml);
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(p));
    Py_RETURN_NONE;
}

static PyObject *problem_remove(ProblemObject *self, PyObject *args)
{
    PyObject *kind;
    const char *name;
    vibopt_item what;
    if (!PyArg_ParseTuple(args, "Os", &kind, &name) || kind_of(kind, &what) < 0)
        return NULL;
    vibopt_problem *p = writable(self);
    if (!p)
        return NULL;
    vibopt_status st = vp_remove(p, what, name);
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(p));
    Py_RETURN_NONE;
}

/* a mount by name or index into *m; -1 with KeyError / IndexError / TypeError set */
int vp_mount_index(const vibopt_problem *p, PyObject *o, size_t *m)
{
    size_t n = vibopt_problem_count(p, VIBOPT_MOUNTS);
    if (PyLong_Check(o) && !PyBool_Check(o)) {
        Py_ssize_t k = PyLong_AsSsize_t(o);
        if (k == -1 && PyErr_Occurred())
            return PyErr_Clear(), PyErr_Format(PyExc_IndexError, "mount %R of %zu", o, n), -1;
        if (k < 0 || (size_t)k >= n)
            return PyErr_Format(PyExc_IndexError, "mount %zd of %zu", k, n), -1;
        *m = (size_t)k;
        return 0;
    }
    if (!PyUnicode_Check(o))
        return PyErr_Format(PyExc_TypeError, "a mount is named by a str or an int, not %s",
                            Py_TYPE(o)->tp_name), -1;
    const char *s = PyUnicode_AsUTF8(o);
    if (!s)
        return -1;
    *m = vibopt_problem_find(p, VIBOPT_MOUNTS, s);
    if (*m == VIBOPT_NOT_FOUND)
        return PyErr_Format(PyExc_KeyError, "no mount %R", o), -1;
    return 0;
}

/* a design variable by name or index */
static int variable_index(const vibopt_problem *p, PyObject *o, size_t *i)
{
    size_t n = vibopt_problem_count(p, VIBOPT_VARIABLES);
    if (PyLong_Check(o) && !PyBool_Check(o)) {
        Py_ssize_t k = PyLong_AsSsize_t(o);
        if (k == -1 && PyErr_Occurred())
            return PyErr_Clear(), PyErr_Format(PyExc_IndexError, "design variable %R of %zu",
                                               o, n), -1;
        if (k < 0 || (size_t)k >= n)
            return PyErr_Format(PyExc_IndexError, "design variable %zd of %zu", k, n), -1;
        *i = (size_t)k;
        return 0;
    }
    const char *s = PyUnicode_Check(o) ? PyUnicode_AsUTF8(o) : NULL;
    *i = s ? vibopt_problem_find(p, VIBOPT_VARIABLES, s) : VIBOPT_NOT_FOUND;
    if (*i == VIBOPT_NOT_FOUND)
        return PyErr_Format(PyExc_KeyError, "no design variable %R", o), -1;
    return 0;
}

static PyObject *problem_variable_set(ProblemObject *self, PyObject *args)
{
    PyObject *which;
    double v;
    size_t i;
    if (!PyArg_ParseTuple(args, "Od", &which, &v) || variable_index(self->st->p, which, &i) < 0)
        return NULL;
    vibopt_problem *p = writable(self);
    if (!p)
        return NULL;
    vibopt_status st = vp_variable_set(p, i, v);
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(p));
    Py_RETURN_NONE;
}

static PyObject *problem_variable_get(ProblemObject *self, PyObject *args)
{
    PyObject *which;
    size_t i;
    if (!PyArg_ParseTuple(args, "O", &which) || variable_index(self->st->p, which, &i) < 0)
        return NULL;
    double v = vp_variable_get(self->st->p, i);
    if (v != v)
        return vp_raise(VIBOPT_EARG, vp_msg(self->st->p));
    return PyFloat_FromDouble(v);
}

/* the bodies a mount (by name or index) joins: (body, to), to None for the ground */
static PyObject *problem_mount_bodies(ProblemObject *self, PyObject *args)
{
    PyObject *which;
    size_t m;
    if (!PyArg_ParseTuple(args, "O", &which) || vp_mount_index(self->st->p, which, &m) < 0)
        return NULL;
    const vibopt_problem *p = self->st->p;
    size_t body, to;
    vibopt_status st = vibopt_problem_mount_bodies(p, m, &body, &to);
    if (st != VIBOPT_OK)
        return vp_raise(st, vp_msg(p));
    return Py_BuildValue("(sz)", vibopt_problem_item_name(p, VIBOPT_BODIES, body),
                         to == VIBOPT_NOT_FOUND ? NULL
                                                : vibopt_problem_item_name(p, VIBOPT_BODIES, to));
}

static PyObject *problem_names(ProblemObject *self, PyObject *args)
{
    PyObject *kind;
    vibopt_item what;
    if (!PyArg_ParseTuple(args, "O", &kind) || kind_of(kind, &what) < 0)
        return NULL;
    size_t n = vibopt_problem_count(self->st->p, what);
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *s = PyUnicode_FromString(vibopt_problem_item_name(self->st->p, what, i));
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

/* analyses= : None/"all", or names of the analyses */
static int analyses_bits(PyObject *o, unsigned *bits)
{
    static const struct { const char *name; unsigned bit; } table[] = {
        {"modes", VIBOPT_ANALYSIS_MODES}, {"static", VIBOPT_ANALYSIS_STATIC},
        {"shock", VIBOPT_ANALYSIS_SHOCK}, {"harmonic", VIBOPT_ANALYSIS_HARMONIC},
        {"all", VIBOPT_ANALYSIS_ALL}};
    *bits = 0;
    if (!o || o == Py_None) {
        *bits = VIBOPT_ANALYSIS_ALL;
        return 0;
    }
    PyObject *seq = PyUnicode_Check(o) ? PyTuple_Pack(1, o) : PySequence_Fast(o, "analyses=");
    if (!seq)
        return -1;
    for (Py_ssize_t i = 0; i < PySequence_Fast_GET_SIZE(seq); i++) {
        PyObject *it = PySequence_Fast_GET_ITEM(seq, i);
        const char *s = PyUnicode_Check(it) ? PyUnicode_AsUTF8(it) : NULL;
        size_t k = 0;
        while (s && k < sizeof table / sizeof table[0] && strcmp(s, table[k].name))
            k++;
        if (!s || k == sizeof table / sizeof table[0]) {
            PyErr_Format(PyExc_ValueError, "analyses=: unknown analysis %R (modes, static, "
                         "shock, harmonic, all)", it);
            Py_DECREF(seq);
            return -1;
        }
        *bits |= table[k].bit;
    }
    Py_DECREF(seq);
    if (!*bits)
        *bits = VIBOPT_ANALYSIS_ALL;
    return 0;
}

int vp_loaded(const ProblemObject *self)
{
    if (vibopt_problem_dofs(self->st->p) > 0)
        return 1;
    vp_raise(VIBOPT_EARG, "the problem is empty (nothing was read): vibopt.load(path) or "
                          "vibopt.loads(text) reads one");
    return 0;
}

static PyObject *problem_analyze(ProblemObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"analyses", NULL};
    PyObject *which = NULL;
    unsigned bits;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|O", names, &which) ||
        analyses_bits(which, &bits) < 0 || !vp_loaded(self))
        return NULL;
    vp_state *st = self->st;
    st->refs++;   /* held while computing (a change meanwhile copies), then by the Results */
    vibopt_analysis *a = st->npool ? st->pool[--st->npool] : NULL;
    vibopt_status rc = VIBOPT_OK;
    const vibopt_problem *p = st->p;
    Py_BEGIN_ALLOW_THREADS
    if (!a)
        a = vibopt_analysis_create(p);
    if (a && (rc = vibopt_analysis_select(a, bits)) == VIBOPT_OK)
        rc = vibopt_analysis_run(a, p);
    Py_END_ALLOW_THREADS
    if (!a || rc != VIBOPT_OK) {
        if (a)
            vp_raise(rc, vibopt_analysis_errmsg(a));
        else
            vp_raise(VIBOPT_ENOMEM, "out of memory or singular mass matrix");
        vibopt_analysis_free(a);
        vp_state_decref(st);
        return NULL;
    }
    vibopt_run run = {p, p, a, NULL, NULL, 1, NULL, 1, NULL, NULL, NULL};
    PyObject *r = vp_results_new(NULL, st, a, a, p, &run);
    vp_state_decref(st);   /* the Results took their own reference */
    return r;
}

static PyObject *problem_repr(ProblemObject *self)
{
    const vibopt_problem *p = self->st->p;
    return PyUnicode_FromFormat("<vibopt.Problem %s: %zu bodies, %zu mounts, %zu load cases>",
                                vibopt_problem_name(p) ? vibopt_problem_name(p) : "(empty)",
                                vibopt_problem_count(p, VIBOPT_BODIES),
                                vibopt_problem_count(p, VIBOPT_MOUNTS),
                                vibopt_problem_count(p, VIBOPT_LOADS));
}

static PyObject *problem_name(ProblemObject *self, void *unused)
{
    (void)unused;
    const char *s = vibopt_problem_name(self->st->p);
    return s ? PyUnicode_FromString(s) : Py_NewRef(Py_None);
}

static PyObject *problem_dofs(ProblemObject *self, void *unused)
{
    (void)unused;
    size_t n = vibopt_problem_dofs(self->st->p);
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t k = 0; l && k < n; k++) {
        char buf[300];
        vibopt_problem_dof_label(self->st->p, k, buf, sizeof buf);
        PyObject *s = PyUnicode_FromString(buf);
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)k, s);
    }
    return l;
}

static PyObject *problem_has_design(ProblemObject *self, void *unused)
{
    (void)unused;
    return PyBool_FromLong(vibopt_problem_has_design(self->st->p));
}

static PyObject *problem_warnings(ProblemObject *self, void *unused)
{
    (void)unused;
    size_t n = vibopt_problem_warning_count(self->st->p);
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *s = PyUnicode_FromString(vibopt_problem_warning(self->st->p, i));
        if (!s)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, s);
    }
    return l;
}

static PyMethodDef problem_methods[] = {
    {"get", (PyCFunction)problem_get, METH_VARARGS,
     "get(key) -> float or numpy array\n\nThe numbers (SI: m, rad, kg, N/m, ...) of the "
     "quantity at a key path, e.g.\n'mounts[front-left].stiffness' (three numbers) or "
     "'bodies[engine].mass' (one); vibopt-python(3) QUANTITIES lists them.\nThe array is "
     "a copy of one's own."},
    {"set", (PyCFunction)problem_set, METH_VARARGS,
     "set(key, value)\n\nSet the numbers (SI) of the quantity at a key path, checked as the "
     "file is;\nonly that item changes. Raises vibopt.Error (the problem unchanged); value "
     "is numbers\n(a list or array of any shape, read in C order), TypeError for None, "
     "bools, strings."},
    {"set_text", (PyCFunction)problem_set_text, METH_VARARGS,
     "set_text(key, yaml)\n\nSet any key (a curve, dynamic:, attachment:, a table, a whole "
     "section) to YAML\ntext as the file would write it (units allowed; a number without "
     "its unit is in the\nfile's units: section, not SI); the problem is re-read."},
    {"get_text", (PyCFunction)problem_get_text, METH_VARARGS,
     "get_text(key) -> str\n\nThe YAML text of key as the problem now stands."},
    {"text", (PyCFunction)problem_text, METH_NOARGS,
     "text() -> str\n\nThe whole problem as a file, with every change made written in."},
    {"write", (PyCFunction)problem_write, METH_VARARGS,
     "write(path)\n\nWrite the problem file (atomically: a temporary file, then renamed)."},
    {"add", (PyCFunction)problem_add, METH_VARARGS,
     "add(kind, yaml)\n\nAdd an item (a YAML mapping) to 'bodies', 'mounts' or 'loads'."},
    {"remove", (PyCFunction)problem_remove, METH_VARARGS,
     "remove(kind, name)\n\nRemove the item called name from 'bodies', 'mounts' or 'loads'."},
    {"variable_set", (PyCFunction)problem_variable_set, METH_VARARGS,
     "variable_set(name_or_index, value)\n\nSet a design variable (SI): every target of the "
     "variable moves, mirrors too."},
    {"variable_get", (PyCFunction)problem_variable_get, METH_VARARGS,
     "variable_get(name_or_index) -> float\n\nA design variable's value (SI)."},
    {"mount_bodies", (PyCFunction)problem_mount_bodies, METH_VARARGS,
     "mount_bodies(mount) -> (body, to)\n\nThe names of the bodies a mount (name or index) "
     "joins, as results.json's\ndesign.mounts[].body and .to: the body it carries and the "
     "other side's, None for\nthe ground (a link's mounts LINK.from, LINK.to carry the "
     "link's body)."},
    {"names", (PyCFunction)problem_names, METH_VARARGS,
     "names(kind) -> list of str\n\nThe names of the 'bodies', 'mounts', 'loads', 'shocks', "
     "'harmonics' or\n'variables' (design variables), in file order."},
    {"copy", (PyCFunction)problem_copy, METH_NOARGS,
     "copy() -> Problem\n\nA deep, independent copy."},
    {"analyze", (PyCFunction)(void (*)(void))problem_analyze, METH_VARARGS | METH_KEYWORDS,
     "analyze(analyses=None) -> Results\n\nAnalyse the design as it now stands: modes, "
     "static load cases, shocks and\nharmonic sweeps (analyses=None or 'all'), or only those "
     "named, e.g.\nanalyses=('modes', 'static'). The GIL is released while computing."},
    {"optimize", (PyCFunction)(void (*)(void))vp_problem_optimize, METH_VARARGS | METH_KEYWORDS,
     "optimize(jobs=1, sensitivity=False) -> Run\n\nOptimise the design section as the "
     "vibopt command does (the same numbers,\nwhatever jobs), analyse both designs and "
     "everything the file asks for.\nRun.problem is the optimum as a Problem (write it with "
     ".write(path)),\nRun.results its Results, Run.json all of results.json."},
    {"monte_carlo", (PyCFunction)(void (*)(void))vp_problem_monte_carlo,
     METH_VARARGS | METH_KEYWORDS,
     "monte_carlo(samples=None, seed=None, jobs=1) -> MonteCarlo\n\nThe tolerance Monte "
     "Carlo of the design as written (the file's tolerances:\nsection): per metric its "
     "statistics and sample values, per constraint its yield.\nsamples (2 to 100000) and "
     "seed (1 to 4294967295): None takes the robust: block's."},
    {"sensitivity", (PyCFunction)(void (*)(void))vp_problem_sensitivity,
     METH_VARARGS | METH_KEYWORDS,
     "sensitivity() -> namespace\n\nDerivatives and elasticities of the design's metrics "
     "with respect to its\nparameters (the design variables, or without design: each "
     "mount's rates and\nposition): .params, .metrics, .derivative[metric, param], "
     ".elasticity, ..."},
    {"doe", (PyCFunction)(void (*)(void))vp_problem_doe, METH_VARARGS | METH_KEYWORDS,
     "doe(*, method=None, points=None, seed=None, jobs=1) -> namespace\n\nThe design of "
     "experiments over the design variables' box, as the file's doe:\nblock says (or its "
     "defaults), or as method ('lhs', 'sobol', 'factorial'),\npoints (the sample's points, a "
     "factorial's levels) and seed say (given any,\nthe others take doe:'s defaults: lhs, 100, "
     "1): every point's variables .x,\nmetrics .values, .feasible, .objective, the .best point "
     "and the main effects."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef problem_getset[] = {
    {"name", (getter)problem_name, NULL, "The problem's name.", NULL},
    {"dofs", (getter)problem_dofs, NULL, "The DOF labels ('engine.x', ... 'engine.rz').", NULL},
    {"has_design", (getter)problem_has_design, NULL,
     "True when the file has a design: section.", NULL},
    {"warnings", (getter)problem_warnings, NULL,
     "The plausibility warnings of the load (FILE:LINE:COLUMN: key: text).", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

PyTypeObject vp_ProblemType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "vibopt._vibopt.Problem",
    .tp_basicsize = sizeof(ProblemObject),
    .tp_dealloc = (destructor)problem_dealloc,
    .tp_repr = (reprfunc)problem_repr,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "Problem(path=None, *, text=None, filename='<string>')\n\n"
              "A validated engine-mount problem (a .problem file), all in SI. Read with\n"
              "vibopt.load(path) or vibopt.loads(text); errors raise vibopt.Error.",
    .tp_methods = problem_methods,
    .tp_getset = problem_getset,
    .tp_init = (initproc)problem_init,
    .tp_new = problem_new,
};

/* --- the module --------------------------------------------------------------------------- */

static PyObject *mod_version(PyObject *m, PyObject *unused)
{
    (void)m, (void)unused;
    return PyUnicode_FromString(vibopt_version());
}

static PyMethodDef module_methods[] = {
    {"library_version", mod_version, METH_NOARGS,
     "library_version() -> str\n\nThe version of the libvibopt the module runs on."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module_def = {
    PyModuleDef_HEAD_INIT, "_vibopt",
    "The C part of the vibopt module (use import vibopt).", -1, module_methods,
    NULL, NULL, NULL, NULL};

PyMODINIT_FUNC PyInit__vibopt(void);

PyMODINIT_FUNC PyInit__vibopt(void)
{
    import_array();
    PyObject *m = PyModule_Create(&module_def);
    PyObject *types = m ? PyImport_ImportModule("types") : NULL;
    if (!types)
        return Py_XDECREF(m), NULL;
    simple_namespace = PyObject_GetAttrString(types, "SimpleNamespace");
    Py_DECREF(types);
    vp_Error = PyErr_NewExceptionWithDoc(
        "vibopt.Error",
        "An error of libvibopt: str(e) is the whole message; e.file, e.line, e.column\n"
        "and e.key locate it when the message has the FILE:LINE:COLUMN: key: form\n"
        "(else None); e.status names the library's status (EINPUT, EARG, ...).",
        NULL, NULL);
    if (!simple_namespace || !vp_Error || PyType_Ready(&vp_ProblemType) < 0 ||
        PyType_Ready(&vp_ResultsType) < 0 || PyType_Ready(&vp_RecordType) < 0 || PyType_Ready(&vp_RunType) < 0)
        return Py_DECREF(m), NULL;
    Py_INCREF(vp_Error);
    PyModule_AddObject(m, "Error", vp_Error);
    Py_INCREF(&vp_ProblemType);
    PyModule_AddObject(m, "Problem", (PyObject *)&vp_ProblemType);
    Py_INCREF(&vp_ResultsType);
    PyModule_AddObject(m, "Results", (PyObject *)&vp_ResultsType);
    Py_INCREF(&vp_RunType);
    PyModule_AddObject(m, "Run", (PyObject *)&vp_RunType);
    return m;
}
