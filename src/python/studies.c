/* python/studies.c: the Python module's studies of a Problem: optimize() (the run pipeline
 * of the vibopt command, without a results directory, as a Run object), the tolerance Monte
 * Carlo, the sensitivity table and the design of experiments. */
#include "module.h"
#include <stdio.h>
#include <string.h>

/* --- Run: a whole run of the pipeline --------------------------------------------------------- */

typedef struct RunObject {
    PyObject_HEAD
    vp_state *st;               /* the problem the pipeline borrows */
    vibopt_pipeline *pl;
    vibopt_status status;
    PyObject *problem, *results, *initial, *json;
} RunObject;

/* The Run holds its Results, whose owner is the Run: the collector breaks the cycle here
 * (the pipeline goes with the Run, in run_dealloc, once nothing reads it). */
static int run_traverse(RunObject *r, visitproc visit, void *arg)
{
    Py_VISIT(r->problem);
    Py_VISIT(r->results);
    Py_VISIT(r->initial);
    Py_VISIT(r->json);
    return 0;
}

static int run_clear(RunObject *r)
{
    Py_CLEAR(r->problem);
    Py_CLEAR(r->results);
    Py_CLEAR(r->initial);
    Py_CLEAR(r->json);
    return 0;
}

static void run_dealloc(RunObject *r)
{
    PyObject_GC_UnTrack(r);
    run_clear(r);
    vibopt_pipeline_free(r->pl);
    vp_state_decref(r->st);
    PyObject_GC_Del(r);
}

static const vibopt_run *run_of(const RunObject *r) { return vibopt_pipeline_get(r->pl); }

static PyObject *run_json(RunObject *r, void *unused)
{
    (void)unused;
    return vp_json_cached(&r->json, run_of(r));
}

static PyObject *run_feasible(RunObject *r, void *unused)
{
    (void)unused;
    return PyBool_FromLong(run_of(r)->feasible);
}

static PyObject *opt_stage(const vibopt_opt_stage *s)
{
    PyObject *d = PyDict_New();
    if (!d || vp_put(d, "objective", PyFloat_FromDouble(s->objective)) < 0 ||
        vp_put(d, "terms", vp_array1(s->terms, VIBOPT_NTERMS)) < 0 ||
        vp_put(d, "feasible", PyBool_FromLong(s->feasible)) < 0 ||
        vp_put(d, "max_violation", PyFloat_FromDouble(s->max_violation)) < 0)
        return Py_XDECREF(d), NULL;
    return vp_namespace(d);
}

static PyObject *run_optimization(RunObject *r, void *unused)
{
    (void)unused;
    const vibopt_optimize_result *o = run_of(r)->opt;
    if (!o)
        Py_RETURN_NONE;
    PyObject *d = PyDict_New(), *vars = PyDict_New();
    for (size_t i = 0; d && vars && i < o->nvars; i++) {
        const vibopt_opt_variable *v = &o->vars[i];
        PyObject *e = PyDict_New();
        if (!e || vp_put(e, "initial", PyFloat_FromDouble(v->initial)) < 0 ||
            vp_put(e, "final", PyFloat_FromDouble(v->final)) < 0 ||
            vp_put(e, "min", PyFloat_FromDouble(v->min)) < 0 ||
            vp_put(e, "max", PyFloat_FromDouble(v->max)) < 0 ||
            vp_put(e, "continuous", PyFloat_FromDouble(v->continuous)) < 0 ||
            vp_put(e, "at_bound", PyBool_FromLong(v->at_bound)) < 0 ||
            vp_put(e, "fixed", PyBool_FromLong(v->fixed)) < 0) {
            Py_XDECREF(e);   /* not yet handed on */
            Py_CLEAR(d);
        } else if (vp_put(vars, v->name, vp_namespace(e)) < 0) {
            Py_CLEAR(d);     /* vp_namespace took e */
        }
    }
    PyObject *ev = vp_array1(NULL, o->nhistory), *ob = vp_array1(NULL, o->nhistory);
    for (size_t i = 0; ev && ob && i < o->nhistory; i++) {
        ((double *)PyArray_DATA((PyArrayObject *)ev))[i] = (double)o->history[i].evaluation;
        ((double *)PyArray_DATA((PyArrayObject *)ob))[i] = o->history[i].objective;
    }
    if (!d || !vars || vp_put(d, "variables", vars) < 0 ||
        vp_put(d, "algorithm", PyUnicode_FromString(o->algorithm)) < 0 ||
        vp_put(d, "evaluations", PyLong_FromSize_t(o->evaluations)) < 0 ||
        vp_put(d, "stop_reason", PyUnicode_FromString(o->stop_reason ? o->stop_reason : "")) < 0 ||
        vp_put(d, "feasible", PyBool_FromLong(o->feasible)) < 0 ||
        vp_put(d, "seed", PyLong_FromUnsignedLong(o->seed)) < 0 ||
        vp_put(d, "starts", PyLong_FromSize_t(o->starts)) < 0 ||
        vp_put(d, "runs", PyLong_FromSize_t(o->runs)) < 0 ||
        vp_put(d, "initial", opt_stage(&o->initial)) < 0 ||
        vp_put(d, "final", opt_stage(&o->final)) < 0 ||
        vp_put(d, "continuous", opt_stage(&o->continuous)) < 0 ||
        vp_put(d, "history_evaluations", ev) < 0 || vp_put(d, "history_objective", ob) < 0) {
        if (!d)
            Py_XDECREF(vars);
        Py_XDECREF(d);
        return NULL;
    }
    return vp_namespace(d);
}

static PyObject *run_get(RunObject *r, void *which)
{
    PyObject *o = which == (void *)0 ? r->problem : which == (void *)1 ? r->results : r->initial;
    return Py_NewRef(o ? o : Py_None);
}

static PyObject *run_repr(RunObject *r)
{
    return PyUnicode_FromFormat("<vibopt.Run of %s: %s>", vibopt_problem_name(r->st->p),
                                run_of(r)->feasible ? "feasible" : "infeasible");
}

static PyGetSetDef run_getset[] = {
    {"problem", (getter)run_get, NULL,
     "The final design (the optimum) as a Problem: .write(path) writes it as a file.",
     (void *)0},
    {"results", (getter)run_get, NULL, "Results of the final design.", (void *)1},
    {"initial", (getter)run_get, NULL,
     "Results of the design as given (None when nothing was optimised).", (void *)2},
    {"feasible", (getter)run_feasible, NULL, "True when the final design meets every constraint.",
     NULL},
    {"optimization", (getter)run_optimization, NULL,
     "The optimiser's result: .variables (name -> .initial, .final, .min, .max, ...),\n"
     ".algorithm, .evaluations, .initial/.final/.continuous (.objective, .terms, ...),\n"
     ".history_evaluations, .history_objective; None without optimisation.", NULL},
    {"json", (getter)run_json, NULL,
     "results.json of the run as Python values (numbers as numpy), the same numbers\n"
     "as the vibopt command's results.json.", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

PyTypeObject vp_RunType = {
    PyVarObject_HEAD_INIT(NULL, 0)
    .tp_name = "vibopt._vibopt.Run",
    .tp_basicsize = sizeof(RunObject),
    .tp_dealloc = (destructor)run_dealloc,
    .tp_repr = (reprfunc)run_repr,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_HAVE_GC,
    .tp_traverse = (traverseproc)run_traverse,
    .tp_clear = (inquiry)run_clear,
    .tp_doc = "A whole run of a problem (Problem.optimize()): the optimum as a Problem, the\n"
              "Results of both designs and results.json.",
    .tp_getset = run_getset,
};

/* the pipeline's run in memory (a cfg without dir: nothing written); an infeasible optimum
 * is a result here (Run.feasible says so), not an error */
static vibopt_status pipeline_run(vibopt_pipeline *pl)
{
    vibopt_status st = vibopt_pipeline_run(pl);
    if (st == VIBOPT_EINFEASIBLE && vibopt_pipeline_get(pl))
        return VIBOPT_OK;
    return st;
}

PyObject *vp_problem_optimize(ProblemObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"jobs", "sensitivity", NULL};
    int jobs = 1, sens = 0;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|$ip", names, &jobs, &sens))
        return NULL;
    if (jobs < 1)
        return PyErr_Format(PyExc_ValueError, "jobs=%d: at least 1", jobs);
    if (!vibopt_problem_has_design(self->st->p))
        return vp_raise(VIBOPT_EARG, "optimize(): the problem has no design: section");
    RunObject *r = PyObject_GC_New(RunObject, &vp_RunType);
    if (!r)
        return NULL;
    r->st = self->st;
    r->st->refs++;
    r->pl = NULL;
    r->problem = r->results = r->initial = r->json = NULL;
    PyObject_GC_Track(r);
    vibopt_pipeline_cfg cfg = {0};
    cfg.no_plots = 1;
    cfg.jobs = jobs;
    cfg.sensitivity = sens;
    r->pl = vibopt_pipeline_create(r->st->p, &cfg);
    if (!r->pl)
        return Py_DECREF(r), PyErr_NoMemory();
    vibopt_status st;
    Py_BEGIN_ALLOW_THREADS
    st = pipeline_run(r->pl);
    Py_END_ALLOW_THREADS
    const vibopt_run *run = run_of(r);
    if (st != VIBOPT_OK && !run) {
        vp_raise(st, vibopt_pipeline_errmsg(r->pl));
        Py_DECREF(r);
        return NULL;
    }
    r->status = st;
    vibopt_problem *c = vibopt_problem_copy(run->final_design);
    if (!c || !(r->problem = vp_problem_wrap(Py_TYPE(self), c)) ||
        !(r->results = vp_results_new((PyObject *)r, NULL, NULL, run->final, run->final_design,
                                      run)))
        return Py_DECREF(r), c ? NULL : PyErr_NoMemory();
    if (run->initial) {
        vibopt_run ini = {run->problem, run->problem, run->initial, NULL, NULL, 1, NULL, 1,
                          NULL, NULL, NULL};
        if (!(r->initial = vp_results_new((PyObject *)r, NULL, NULL, run->initial, run->problem,
                                          &ini)))
            return Py_DECREF(r), NULL;
    }
    return (PyObject *)r;
}

/* --- arguments ----------------------------------------------------------------------------- */

/* an optional whole number (an int, a numpy integer; not a bool, not a float) from lo to
 * hi: None leaves *v (0: the file's, the library's convention, which an explicit 0 must not
 * silently mean); out of range, the range is said in Python terms; no silent wrap */
static int whole_arg(const char *what, PyObject *o, unsigned long long lo,
                     unsigned long long hi, unsigned long long *v)
{
    if (o == Py_None)
        return 0;
    PyObject *i = PyBool_Check(o) ? NULL : PyNumber_Index(o);
    if (!i) {
        PyErr_Clear();
        return PyErr_Format(PyExc_TypeError, "%s=: expected an int or None, got %.100s", what,
                            Py_TYPE(o)->tp_name), -1;
    }
    int overflow;
    long long k = PyLong_AsLongLongAndOverflow(i, &overflow);
    Py_DECREF(i);
    if (k == -1 && PyErr_Occurred())
        return -1;
    if (overflow || k < 0 || (unsigned long long)k < lo || (unsigned long long)k > hi) {
        PyObject *r = PyObject_Repr(o);   /* a range error, as the library's: vibopt.Error */
        char msg[200];
        snprintf(msg, sizeof msg, "%s=%s: expected %llu to %llu (None: the file's)", what,
                 r ? PyUnicode_AsUTF8(r) : "?", lo, hi);
        Py_XDECREF(r);
        vp_raise(VIBOPT_EARG, msg);
        return -1;
    }
    *v = (unsigned long long)k;
    return 0;
}

static int count_arg(const char *what, PyObject *o, size_t lo, size_t hi, size_t *v)
{
    unsigned long long k = *v;
    if (whole_arg(what, o, lo, hi, &k) < 0)
        return -1;
    *v = (size_t)k;
    return 0;
}

static int seed_arg(const char *what, PyObject *o, unsigned long lo, unsigned long *v)
{
    unsigned long long k = *v;
    if (whole_arg(what, o, lo, 4294967295ULL, &k) < 0)
        return -1;
    *v = (unsigned long)k;
    return 0;
}

/* --- Monte Carlo -------------------------------------------------------------------------- */

static PyObject *robustness(const vibopt_robustness *rb)
{
    PyObject *d = PyDict_New(), *metrics = PyDict_New(), *yields = PyDict_New();
    for (size_t i = 0; d && metrics && i < rb->nmetrics; i++) {
        const vibopt_robust_metric *m = &rb->metrics[i];
        PyObject *e = PyDict_New();
        if (!e || vp_put(e, "mean", PyFloat_FromDouble(m->mean)) < 0 ||
            vp_put(e, "sd", PyFloat_FromDouble(m->sd)) < 0 ||
            vp_put(e, "min", PyFloat_FromDouble(m->min)) < 0 ||
            vp_put(e, "max", PyFloat_FromDouble(m->max)) < 0 ||
            vp_put(e, "p01", PyFloat_FromDouble(m->p01)) < 0 ||
            vp_put(e, "p99", PyFloat_FromDouble(m->p99)) < 0 ||
            vp_put(e, "limit", m->has_limit ? PyFloat_FromDouble(m->limit) : Py_NewRef(Py_None)) < 0 ||
            vp_put(e, "bound", m->bound ? PyUnicode_FromString(m->bound) : Py_NewRef(Py_None)) < 0 ||
            vp_put(e, "values", vp_array1(m->values, rb->samples)) < 0) {
            Py_XDECREF(e);   /* not yet handed on */
            Py_CLEAR(d);
        } else if (vp_put(metrics, m->name, vp_namespace(e)) < 0) {
            Py_CLEAR(d);     /* vp_namespace took e */
        }
    }
    for (size_t i = 0; d && yields && i < rb->nyields; i++)
        if (vp_put(yields, rb->yields[i].name, PyFloat_FromDouble(rb->yields[i].yield)) < 0)
            Py_CLEAR(d);
    if (!d || !metrics || !yields || vp_put(d, "metrics", Py_NewRef(metrics)) < 0 ||
        vp_put(d, "yields", Py_NewRef(yields)) < 0 ||
        vp_put(d, "samples", PyLong_FromSize_t(rb->samples)) < 0 ||
        vp_put(d, "seed", PyLong_FromUnsignedLong(rb->seed)) < 0 ||
        vp_put(d, "distribution", PyUnicode_FromString(rb->distribution)) < 0 ||
        vp_put(d, "sequence", PyUnicode_FromString(rb->sequence)) < 0 ||
        vp_put(d, "parameters", PyLong_FromSize_t(rb->parameters)) < 0) {
        Py_XDECREF(d), Py_XDECREF(metrics), Py_XDECREF(yields);
        return NULL;
    }
    Py_DECREF(metrics);
    Py_DECREF(yields);
    return vp_namespace(d);
}

PyObject *vp_problem_monte_carlo(ProblemObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"samples", "seed", "jobs", NULL};
    PyObject *samples_o = Py_None, *seed_o = Py_None;
    size_t samples = 0;     /* 0: the robust: block's (the library's convention) */
    unsigned long seed = 0;
    int jobs = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|OOi", names, &samples_o, &seed_o, &jobs) ||
        count_arg("monte_carlo(): samples", samples_o, 2, 100000, &samples) < 0 ||
        seed_arg("monte_carlo(): seed", seed_o, 1, &seed) < 0)
        return NULL;
    if (jobs < 1)
        return PyErr_Format(PyExc_ValueError, "monte_carlo(): jobs=%d: at least 1", jobs);
    vp_state *st = self->st;
    st->refs++;
    vibopt_status rc = VIBOPT_OK;
    char msg[1024] = "";
    vp_mc *mc;
    Py_BEGIN_ALLOW_THREADS
    mc = vp_mc_run(st->p, samples, seed, jobs, &rc, msg, sizeof msg);
    Py_END_ALLOW_THREADS
    PyObject *r = mc ? robustness(vp_mc_get(mc)) : vp_raise(rc, msg);
    vp_mc_free(mc);
    vp_state_decref(st);
    return r;
}

/* --- sensitivity ---------------------------------------------------------------------------- */

static PyObject *str_list(char *const *s, size_t n)
{
    PyObject *l = PyList_New((Py_ssize_t)n);
    for (size_t i = 0; l && i < n; i++) {
        PyObject *u = PyUnicode_FromString(s[i]);
        if (!u)
            return Py_DECREF(l), NULL;
        PyList_SET_ITEM(l, (Py_ssize_t)i, u);
    }
    return l;
}

static PyObject *sensitivity_table(const vibopt_sensitivity_result *t)
{
    PyObject *d = PyDict_New();
    PyObject *an = vp_array2(NULL, t->nmetrics, t->nparams);
    for (size_t i = 0; an && i < t->nmetrics * t->nparams; i++)
        ((double *)PyArray_DATA((PyArrayObject *)an))[i] = t->analytic[i];
    PyObject *anb = an ? PyArray_Cast((PyArrayObject *)an, NPY_BOOL) : NULL;
    Py_XDECREF(an);
    if (!d || vp_put(d, "params", str_list(t->params, t->nparams)) < 0 ||
        vp_put(d, "param_labels", str_list(t->param_labels, t->nparams)) < 0 ||
        vp_put(d, "param_value", vp_array1(t->param_value, t->nparams)) < 0 ||
        vp_put(d, "metrics", str_list(t->metrics, t->nmetrics)) < 0 ||
        vp_put(d, "metric_value", vp_array1(t->metric_value, t->nmetrics)) < 0 ||
        vp_put(d, "derivative", vp_array2(t->derivative, t->nmetrics, t->nparams)) < 0 ||
        vp_put(d, "elasticity", vp_array2(t->elasticity, t->nmetrics, t->nparams)) < 0 ||
        vp_put(d, "analytic", anb) < 0)
        return Py_XDECREF(d), NULL;
    return vp_namespace(d);
}

PyObject *vp_problem_sensitivity(ProblemObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {NULL};
    if (!PyArg_ParseTupleAndKeywords(args, kw, "", names) || !vp_loaded(self))
        return NULL;
    vp_state *st = self->st;
    st->refs++;
    vibopt_status rc = VIBOPT_ENOMEM;
    vibopt_sensitivity *s;
    Py_BEGIN_ALLOW_THREADS
    s = vibopt_sensitivity_create(st->p, NULL);
    if (s)
        rc = vibopt_sensitivity_run(s);
    Py_END_ALLOW_THREADS
    PyObject *r = rc == VIBOPT_OK ? sensitivity_table(vibopt_sensitivity_get(s))
                                  : vp_raise(rc, s ? vibopt_sensitivity_errmsg(s) : "out of memory");
    vibopt_sensitivity_free(s);
    vp_state_decref(st);
    return r;
}

/* --- design of experiments ------------------------------------------------------------------- */

static PyObject *doe_table(const vibopt_doe_result *t)
{
    size_t nv = t->nvars, nm = t->nmetrics, np = t->npoints, nb = t->nbins;
    PyObject *d = PyDict_New();
    PyObject *vn = PyList_New((Py_ssize_t)nv), *mn = PyList_New((Py_ssize_t)nm);
    for (size_t i = 0; vn && i < nv; i++)
        PyList_SET_ITEM(vn, (Py_ssize_t)i, PyUnicode_FromString(t->var_names[i]));
    for (size_t i = 0; mn && i < nm; i++)
        PyList_SET_ITEM(mn, (Py_ssize_t)i, PyUnicode_FromString(t->metrics[i].name));
    PyObject *feas = vp_array1(NULL, np), *cnt = vp_array2(NULL, nv, nb);
    for (size_t i = 0; feas && i < np; i++)
        ((double *)PyArray_DATA((PyArrayObject *)feas))[i] = t->feasible[i];
    for (size_t i = 0; cnt && i < nv * nb; i++)
        ((double *)PyArray_DATA((PyArrayObject *)cnt))[i] = (double)t->bin_count[i];
    PyObject *fb = feas ? PyArray_Cast((PyArrayObject *)feas, NPY_BOOL) : NULL;
    PyObject *cb = cnt ? PyArray_Cast((PyArrayObject *)cnt, NPY_INT64) : NULL;
    Py_XDECREF(feas);
    Py_XDECREF(cnt);
    npy_intp de[3] = {(npy_intp)nv, (npy_intp)nm, (npy_intp)nb};
    if (!d || vp_put(d, "method", PyUnicode_FromString(t->method)) < 0 ||
        vp_put(d, "seed", PyLong_FromUnsignedLong(t->seed)) < 0 ||
        vp_put(d, "levels", PyLong_FromSize_t(t->levels)) < 0 ||
        vp_put(d, "variables", vn) < 0 || vp_put(d, "metrics", mn) < 0 ||
        vp_put(d, "lo", vp_array1(t->lo, nv)) < 0 || vp_put(d, "hi", vp_array1(t->hi, nv)) < 0 ||
        vp_put(d, "x", vp_array2(t->x, np, nv)) < 0 ||
        vp_put(d, "values", vp_array2(t->values, np, nm)) < 0 ||
        vp_put(d, "feasible", fb) < 0 ||
        vp_put(d, "objective", t->has_objective ? vp_array1(t->objective, np)
                                                : Py_NewRef(Py_None)) < 0 ||
        vp_put(d, "best", t->best == (size_t)-1 ? Py_NewRef(Py_None)
                                                : PyLong_FromSize_t(t->best)) < 0 ||
        vp_put(d, "nfeasible", PyLong_FromSize_t(t->nfeasible)) < 0 ||
        vp_put(d, "bin_x", vp_array2(t->bin_x, nv, nb)) < 0 ||
        vp_put(d, "bin_count", cb) < 0 ||
        vp_put(d, "effect", vp_array(t->effect, 3, de)) < 0)
        return Py_XDECREF(d), NULL;
    return vp_namespace(d);
}

PyObject *vp_problem_doe(ProblemObject *self, PyObject *args, PyObject *kw)
{
    static char *names[] = {"method", "points", "seed", "jobs", NULL};
    const char *method = NULL;
    PyObject *points_o = Py_None, *seed_o = Py_None;
    size_t points = 0;
    unsigned long seed = 0;
    int jobs = 1;
    if (!PyArg_ParseTupleAndKeywords(args, kw, "|$zOOi", names, &method, &points_o, &seed_o,
                                     &jobs) ||
        count_arg("doe(): points", points_o, 1, 1000000, &points) < 0 ||
        seed_arg("doe(): seed", seed_o, 0, &seed) < 0)
        return NULL;
    if (jobs < 1)
        return PyErr_Format(PyExc_ValueError, "doe(): jobs=%d: at least 1", jobs);
    vp_state *st = self->st;
    st->refs++;
    vibopt_status rc = VIBOPT_ENOMEM;
    vibopt_doe *d;
    int set = method || points_o != Py_None || seed_o != Py_None;
    Py_BEGIN_ALLOW_THREADS
    d = vibopt_doe_create(st->p);
    rc = !d ? VIBOPT_EARG : VIBOPT_OK;
    if (d && set)   /* given any, what is not given takes doe:'s defaults */
        rc = vibopt_doe_set(d, method ? method : "lhs", points_o != Py_None ? points : 100,
                            seed_o != Py_None ? seed : 1);
    if (rc == VIBOPT_OK)
        rc = vibopt_doe_run(d, jobs);
    Py_END_ALLOW_THREADS
    PyObject *r = rc == VIBOPT_OK ? doe_table(vibopt_doe_get(d))
                  : vp_raise(rc, d ? vibopt_doe_errmsg(d)
                                   : "doe(): the problem has no design variables");
    vibopt_doe_free(d);
    vp_state_decref(st);
    return r;
}
