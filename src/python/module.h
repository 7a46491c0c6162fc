/* python/module.h: what the files of the Python extension module _vibopt share: the
 * problem state (a loaded problem, its reference count and spare analyses), the Problem and
 * Results objects, the error raiser and the numpy helpers. */
#ifndef VP_MODULE_H
#define VP_MODULE_H

#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define PY_ARRAY_UNIQUE_SYMBOL vp_numpy_api
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#ifndef VP_IMPORT_ARRAY
#define NO_IMPORT_ARRAY
#endif
#include <numpy/arrayobject.h>

#include <vibopt.h>

/* A loaded problem shared by a Problem object and the Results computed from it: the
 * Results keep the problem they were computed from alive (and unchanged: a change to a
 * Problem whose state is shared first copies it). Touched under the GIL only. */
#define VP_POOL 4
typedef struct vp_state {
    vibopt_problem *p;
    Py_ssize_t refs;
    size_t npool;                      /* spare analyses of p, reused by analyze() */
    vibopt_analysis *pool[VP_POOL];
} vp_state;

vp_state *vp_state_new(vibopt_problem *p);   /* takes p; NULL (and p freed) on no memory */
void vp_state_decref(vp_state *st);
void vp_state_clear_pool(vp_state *st);

typedef struct ProblemObject {
    PyObject_HEAD
    vp_state *st;
} ProblemObject;

extern PyTypeObject vp_ProblemType;
extern PyTypeObject vp_ResultsType;
extern PyTypeObject vp_RunType;
extern PyObject *vp_Error;

/* 1 when the problem was read (it has DOFs); else 0 with vibopt.Error raised */
int vp_loaded(const ProblemObject *self);

/* A new Problem object of type `type` owning p (NULL on error, p freed). */
PyObject *vp_problem_wrap(PyTypeObject *type, vibopt_problem *p);

/* raise vibopt.Error for status st with message msg ("FILE:LINE:COLUMN: key: text" parsed
 * into the exception's attributes); returns NULL */
PyObject *vp_raise(vibopt_status st, const char *msg);
/* a mount by name (str) or index (int) into *m; -1 with a Python exception set */
int vp_mount_index(const vibopt_problem *p, PyObject *o, size_t *m);

/* numpy arrays copied from C data (NULL with an exception set on failure) */
PyObject *vp_array(const double *v, int nd, const npy_intp *dims);
PyObject *vp_array1(const double *v, size_t n);
PyObject *vp_array2(const double *v, size_t rows, size_t cols);
PyObject *vp_array_size(const size_t *v, size_t n);
/* a types.SimpleNamespace of the keyword dict kw (the reference to kw is stolen) */
PyObject *vp_namespace(PyObject *kw);
/* d[key] = value, the reference to value stolen; -1 (and value released) on error */
int vp_put(PyObject *d, const char *key, PyObject *value);

/* Results: the results of one analysis. a and p are read; owner (may be NULL) keeps them
 * alive; st (may be NULL, a reference taken) and own (an analysis of st->p handed over, may
 * be NULL) go back to the state's pool when the Results go. run, when not NULL, is what
 * .json prints (copied). */
PyObject *vp_results_new(PyObject *owner, vp_state *st, vibopt_analysis *own,
                         const vibopt_analysis *a, const vibopt_problem *p,
                         const vibopt_run *run);

/* Records (record.c): a view of one C result struct, its attributes built when read; keep
 * (a reference taken) keeps base alive */
typedef enum vp_record_kind {
    VP_REC_MODES, VP_REC_STATIC, VP_REC_SHOCK, VP_REC_HARMONIC, VP_REC_HARMONIC_MOUNTS
} vp_record_kind;
extern PyTypeObject vp_RecordType;
PyObject *vp_record_new(PyObject *keep, const vibopt_problem *p, vp_record_kind kind,
                        const void *base);

/* the studies (studies.c): Problem methods */
PyObject *vp_problem_optimize(ProblemObject *self, PyObject *args, PyObject *kw);
PyObject *vp_problem_monte_carlo(ProblemObject *self, PyObject *args, PyObject *kw);
PyObject *vp_problem_sensitivity(ProblemObject *self, PyObject *args, PyObject *kw);
PyObject *vp_problem_doe(ProblemObject *self, PyObject *args, PyObject *kw);

/* the JSON text of results.json as Python values, numbers as numpy (results.c) */
PyObject *vp_json_of_run(const vibopt_run *run);
/* *slot, built by vp_json_of_run on first use (its arrays read-only); a new reference */
PyObject *vp_json_cached(PyObject **slot, const vibopt_run *run);

/* --- the by-name problem API (capi_new.c) ------------------------------------------------
 * The calls the module makes to read and change a problem by key path, to write it and to
 * run the tolerance Monte Carlo; each returns VIBOPT_OK or a status with vp_msg() set. */
const char *vp_msg(const vibopt_problem *p);
vibopt_status vp_get(const vibopt_problem *p, const char *key, double *v, size_t cap,
                     size_t *count);
vibopt_status vp_set(vibopt_problem *p, const char *key, const double *v, size_t n);
vibopt_status vp_set_text(vibopt_problem *p, const char *key, const char *yaml);
char *vp_get_text(const vibopt_problem *p, const char *key);       /* free with vp_free */
vibopt_status vp_add(vibopt_problem *p, vibopt_item what, const char *yaml);
vibopt_status vp_remove(vibopt_problem *p, vibopt_item what, const char *name);
char *vp_text(const vibopt_problem *p);                             /* free with vp_free */
vibopt_status vp_write(const vibopt_problem *p, const char *path);
vibopt_status vp_variable_set(vibopt_problem *p, size_t i, double value);
double vp_variable_get(const vibopt_problem *p, size_t i);
void vp_free(void *ptr);
/* the tolerance Monte Carlo of p as written: samples and seed 0 mean the file's; the
 * statistics in *out (free with vibopt_robustness_free via vp_mc_free) */
typedef struct vp_mc vp_mc;
vp_mc *vp_mc_run(const vibopt_problem *p, size_t samples, unsigned long seed, int jobs,
                 vibopt_status *st, char *msg, size_t len);
const vibopt_robustness *vp_mc_get(const vp_mc *mc);
void vp_mc_free(vp_mc *mc);

#endif
