/* Python float sequences from C doubles: shared by the kernels (rig_common.h, ref.c). */
#ifndef SLIPMJ_FLOATS_H
#define SLIPMJ_FLOATS_H
#define PY_SSIZE_T_CLEAN
#include <Python.h>

/* A new list (``list`` nonzero) or tuple of n Python floats; NULL with the exception set. */
static inline PyObject *float_seq(const double *x, Py_ssize_t n, int list)
{
    PyObject *t = list ? PyList_New(n) : PyTuple_New(n);
    if (t == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        PyObject *v = PyFloat_FromDouble(x[i]);
        if (v == NULL) {
            Py_DECREF(t);
            return NULL;
        }
        if (list)
            PyList_SET_ITEM(t, i, v);
        else
            PyTuple_SET_ITEM(t, i, v);
    }
    return t;
}

static inline PyObject *float_tuple(const double *x, Py_ssize_t n) { return float_seq(x, n, 0); }

static inline PyObject *float_list(const double *x, Py_ssize_t n) { return float_seq(x, n, 1); }

#endif
