/* Helpers shared by the rigs' step-loop kernels (rig.c, compliant.c): Python's unpacking,
   attribute updates and the controller's SampleState, as the Python loops do them. */
#ifndef SLIPMJ_RIG_COMMON_H
#define SLIPMJ_RIG_COMMON_H
#define PY_SSIZE_T_CLEAN
#include <Python.h>

#include "floats.h"

typedef void (*mj_step_fn)(const void *model, void *data);

static inline int to_pointer(PyObject *obj, void **out)
{
    *out = PyLong_AsVoidPtr(obj);
    if (*out == NULL) {
        if (!PyErr_Occurred())
            PyErr_SetString(PyExc_ValueError, "a null address");
        return 0;
    }
    return 1;
}

static inline int check_index(Py_ssize_t i, Py_ssize_t size, const char *what)
{
    if (i < 0 || i >= size) {
        PyErr_Format(PyExc_IndexError, "%s index %zd outside [0, %zd)", what, i, size);
        return -1;
    }
    return 0;
}

/* Exactly n items of an iterable as new references in out (Python's `a, b = x`). */
static inline int unpack(PyObject *obj, Py_ssize_t n, PyObject **out)
{
    if (PyTuple_CheckExact(obj) || PyList_CheckExact(obj)) {
        Py_ssize_t len = PySequence_Fast_GET_SIZE(obj);
        if (len != n) {
            if (len > n)
                PyErr_Format(PyExc_ValueError, "too many values to unpack (expected %zd)", n);
            else
                PyErr_Format(PyExc_ValueError,
                             "not enough values to unpack (expected %zd, got %zd)", n, len);
            return -1;
        }
        PyObject **items = PySequence_Fast_ITEMS(obj);
        for (Py_ssize_t i = 0; i < n; i++) {
            Py_INCREF(items[i]);
            out[i] = items[i];
        }
        return 0;
    }
    PyObject *it = PyObject_GetIter(obj);
    if (it == NULL) {
        if (PyErr_ExceptionMatches(PyExc_TypeError)) {
            PyErr_Clear();
            PyErr_Format(PyExc_TypeError, "cannot unpack non-iterable %.200s object",
                         Py_TYPE(obj)->tp_name);
        }
        return -1;
    }
    Py_ssize_t got = 0;
    for (; got < n; got++) {
        PyObject *item = PyIter_Next(it);
        if (item == NULL) {
            if (!PyErr_Occurred())
                PyErr_Format(PyExc_ValueError,
                             "not enough values to unpack (expected %zd, got %zd)", n, got);
            goto fail;
        }
        out[got] = item;
    }
    PyObject *extra = PyIter_Next(it);
    if (extra != NULL) {
        Py_DECREF(extra);
        PyErr_Format(PyExc_ValueError, "too many values to unpack (expected %zd)", n);
        goto fail;
    }
    if (PyErr_Occurred())
        goto fail;
    Py_DECREF(it);
    return 0;
fail:
    for (Py_ssize_t i = 0; i < got; i++)
        Py_DECREF(out[i]);
    Py_DECREF(it);
    return -1;
}

/* n doubles from an iterable of exactly n numbers. */
static inline int unpack_doubles(PyObject *obj, Py_ssize_t n, double *out)
{
    PyObject *items[8];
    if (n > 8 || unpack(obj, n, items) < 0)
        return -1;
    int rc = 0;
    for (Py_ssize_t i = 0; i < n; i++) {
        if (rc == 0) {
            out[i] = PyFloat_AsDouble(items[i]);
            if (out[i] == -1.0 && PyErr_Occurred())
                rc = -1;
        }
        Py_DECREF(items[i]);
    }
    return rc;
}

/* A tuple (or list) of the objects in x, new references taken. */
static inline PyObject *object_seq(PyObject **x, Py_ssize_t n, int list)
{
    PyObject *t = list ? PyList_New(n) : PyTuple_New(n);
    if (t == NULL)
        return NULL;
    for (Py_ssize_t i = 0; i < n; i++) {
        Py_INCREF(x[i]);
        if (list)
            PyList_SET_ITEM(t, i, x[i]);
        else
            PyTuple_SET_ITEM(t, i, x[i]);
    }
    return t;
}

/* self.<name> += value (Python's in-place add, whatever the attribute holds). */
static inline int add_to_attr(PyObject *obj, PyObject *name, PyObject *value)
{
    if (value == NULL)
        return -1;
    PyObject *old = PyObject_GetAttr(obj, name);
    if (old == NULL) {
        Py_DECREF(value);
        return -1;
    }
    PyObject *sum = PyNumber_InPlaceAdd(old, value);
    Py_DECREF(old);
    Py_DECREF(value);
    if (sum == NULL)
        return -1;
    int rc = PyObject_SetAttr(obj, name, sum);
    Py_DECREF(sum);
    return rc;
}

static inline int set_attr_steal(PyObject *obj, PyObject *name, PyObject *value)
{
    if (value == NULL)
        return -1;
    int rc = PyObject_SetAttr(obj, name, value);
    Py_DECREF(value);
    return rc;
}

static inline double as_double(PyObject *x, int *err)
{
    double v = PyFloat_AsDouble(x);
    if (v == -1.0 && PyErr_Occurred())
        *err = 1;
    return v;
}

/* ctrl[a_i] = t_i in order, their doubles into td, as the Python loop's memoryview
   assignment: a value that is not a number stops it there (the earlier ones written). */
static inline int write_ctrl(double *ctrl, const Py_ssize_t *a, PyObject **t, double *td)
{
    for (int i = 0; i < 4; i++) {
        td[i] = PyFloat_AsDouble(t[i]);
        if (td[i] == -1.0 && PyErr_Occurred())
            return -1;
        ctrl[a[i]] = td[i];
    }
    return 0;
}

/* Replace *slot by value (a new reference). */
static inline void replace(PyObject **slot, PyObject *value)
{
    PyObject *old = *slot;
    *slot = value;
    Py_XDECREF(old);
}

/* The state a controller sample is given: SampleState((o1..o4), o5, (t1..t4)), made as
   tuple.__new__(SampleState, ...) is in the Python loop (no Python-level __new__). */
static inline PyObject *sample_state(PyObject *type, const double *o, PyObject **t)
{
    PyObject *wheels = float_tuple(o, 4);
    if (wheels == NULL)
        return NULL;
    PyObject *rail = PyFloat_FromDouble(o[4]);
    PyObject *torques = object_seq(t, 4, 0);
    PyObject *st = ((PyTypeObject *)type)->tp_alloc((PyTypeObject *)type, 3);
    if (rail == NULL || torques == NULL || st == NULL) {
        Py_DECREF(wheels);
        Py_XDECREF(rail);
        Py_XDECREF(torques);
        Py_XDECREF(st);
        return NULL;
    }
    PyTuple_SET_ITEM(st, 0, wheels);
    PyTuple_SET_ITEM(st, 1, rail);
    PyTuple_SET_ITEM(st, 2, torques);
    return st;
}

/* One controller sample, as the Python loops take it: ``sampler(time, SampleState(o, t))``,
   its four commands unpacked into cmd (the objects as returned, replacing the old ones).
   0, or -1 with the exception set. */
static inline int call_sampler(PyObject *sampler, PyObject *state_type, const double *o,
                               PyObject **t, double time, PyObject **cmd)
{
    PyObject *st = sample_state(state_type, o, t);
    if (st == NULL)
        return -1;
    PyObject *sa[3] = {NULL, PyFloat_FromDouble(time), st};
    if (sa[1] == NULL) {
        Py_DECREF(st);
        return -1;
    }
    PyObject *ret = PyObject_Vectorcall(sampler, sa + 1, 2 | PY_VECTORCALL_ARGUMENTS_OFFSET, NULL);
    Py_DECREF(sa[1]);
    Py_DECREF(st);
    if (ret == NULL)
        return -1;
    PyObject *nu[4];
    int bad = unpack(ret, 4, nu);
    Py_DECREF(ret);
    if (bad < 0)
        return -1;
    for (int i = 0; i < 4; i++)
        replace(&cmd[i], nu[i]);
    return 0;
}

/* (F, dF/dw) = law(w, V, N, mu, c), V and N given as Python floats. */
static inline int call_law(PyObject *law, double w, PyObject *V, PyObject *N, PyObject *mu,
                    PyObject *c, double *F, double *D)
{
    PyObject *buf[6];
    buf[1] = PyFloat_FromDouble(w);
    if (buf[1] == NULL)
        return -1;
    buf[2] = V;
    buf[3] = N;
    buf[4] = mu;
    buf[5] = c;
    PyObject *res = PyObject_Vectorcall(law, buf + 1, 5 | PY_VECTORCALL_ARGUMENTS_OFFSET, NULL);
    Py_DECREF(buf[1]);
    if (res == NULL)
        return -1;
    double fd[2];
    int rc = unpack_doubles(res, 2, fd);
    Py_DECREF(res);
    *F = fd[0];
    *D = fd[1];
    return rc;
}

#endif
