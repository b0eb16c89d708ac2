/* The reference plant's fixed-step loop (slipmj/reference/plant.py: ReferencePlant.advance,
   _step, _ros2) in C doubles: the same operations in the same order as the Python loop, so
   the same bits (setup.py compiles without fused multiply-add or reassociation;
   tests/test_native_ref.py compares the two bit for bit).

   The seams stay Python: the creep law, the controller (sampler) and the motor envelope are
   the plant's own Python callables, called from here in the Python loop's order with the
   same arguments. The plant's state is read from its attributes when advance() starts and
   written back when it ends (also when a callable raised, as the Python loop leaves it), so
   the Python plant, its snapshot() and the reference batch's redo see what they always saw.
   The recursive half steps are the same recursion here. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#include "floats.h"

static PyObject *str_call; /* module constants: the interned "__call__" and attribute names */
enum { NM_omega, NM_omega5, NM__fs, NM_theta, NM_motor_work, NM_creep_dissipation, NM_bearing_dissipation, NM_substeps, NM_steps, NM_time, NM_torque, NM_command, NM_dt, NM_tolerance, NM_envelope, NM_enabled, NM_limit, NM__constants, NM__h_constants, NM_COUNT };
static const char *const name_text[NM_COUNT] = {"omega", "omega5", "_fs", "theta", "motor_work", "creep_dissipation", "bearing_dissipation", "substeps", "steps", "time", "torque", "command", "dt", "tolerance", "envelope", "enabled", "limit", "_constants", "_h_constants"};
static PyObject *names[NM_COUNT];
#define NAME(x) names[NM_##x]

#define MAX_DEPTH 64 /* a bound on the constants table; the plant's MAX_HALVINGS is 12 */

typedef struct {
    /* per-(sub)step-size constants, ReferencePlant._constants(h), one set per depth */
    int have[MAX_DEPTH + 1];
    double g[MAX_DEPTH + 1][4], gr[MAX_DEPTH + 1][4], nb[MAX_DEPTH + 1][4], hj[MAX_DEPTH + 1];
    double r[4], q[4], j[4], jeq, c; /* from _constants(dt)'s first tuple */
    double cm;                       /* model.c, as _step reads it for the bearing sum */
    double N[4], mu[4], tol, min_v;
    int max_halvings;
    PyObject *plant;             /* borrowed */
    PyObject *law_fn, *law_self; /* law_self NULL: call law_fn(w, V, N, mu, contact) */
    PyObject *Nobj[4], *muobj[4], *contact[4]; /* borrowed from the model's sequences */
    PyObject *zero;                            /* borrowed: int 0, for law(...)[0] */
    /* the state */
    double o[4], o5, f[4], d[4], w[4], v[4], th[5];
    double motor, creep, bear;
    long long substeps;
} Ref;

/* Python's float division: x / 0.0 raises ZeroDivisionError */
#define DIV(out, a, b)                                                                    \
    do {                                                                                  \
        double b_ = (b);                                                                  \
        if (b_ == 0.0) {                                                                  \
            PyErr_SetString(PyExc_ZeroDivisionError, "float division by zero");           \
            return -1;                                                                    \
        }                                                                                 \
        (out) = (a) / b_;                                                                 \
    } while (0)

static int as_double(PyObject *x, double *out) {
    if (PyFloat_CheckExact(x)) {
        *out = PyFloat_AS_DOUBLE(x);
        return 0;
    }
    double v = PyFloat_AsDouble(x);
    if (v == -1.0 && PyErr_Occurred()) return -1;
    *out = v;
    return 0;
}

/* float(x), as the Python loop converts the sampler's commands */
static int to_float(PyObject *x, double *out) {
    if (PyFloat_CheckExact(x)) {
        *out = PyFloat_AS_DOUBLE(x);
        return 0;
    }
    PyObject *f = PyNumber_Float(x);
    if (f == NULL) return -1;
    *out = PyFloat_AS_DOUBLE(f);
    Py_DECREF(f);
    return 0;
}

static int attr_double(PyObject *o, PyObject *name, double *out) {
    PyObject *x = PyObject_GetAttr(o, name);
    if (x == NULL) return -1;
    int rc = as_double(x, out);
    Py_DECREF(x);
    return rc;
}

/* the n doubles of a sequence of exactly n numbers */
static int seq_doubles(PyObject *seq, double *out, Py_ssize_t n, const char *what) {
    PyObject *fast = PySequence_Fast(seq, what);
    if (fast == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(fast) != n) {
        PyErr_Format(PyExc_ValueError, "%s: expected %zd values", what, n);
        Py_DECREF(fast);
        return -1;
    }
    PyObject **items = PySequence_Fast_ITEMS(fast);
    for (Py_ssize_t i = 0; i < n; i++) {
        if (as_double(items[i], &out[i]) < 0) {
            Py_DECREF(fast);
            return -1;
        }
    }
    Py_DECREF(fast);
    return 0;
}

/* the law at (w, V) of contact i: its result object (new reference) */
static PyObject *call_law(Ref *s, int i, double w, double v) {
    PyObject *args[7];
    PyObject *pw = PyFloat_FromDouble(w);
    if (pw == NULL) return NULL;
    PyObject *pv = PyFloat_FromDouble(v);
    if (pv == NULL) {
        Py_DECREF(pw);
        return NULL;
    }
    PyObject *res;
    /* args[0] is scratch (PY_VECTORCALL_ARGUMENTS_OFFSET lets a bound call use it) */
    args[1] = s->law_self;
    args[2] = pw;
    args[3] = pv;
    args[4] = s->Nobj[i];
    args[5] = s->muobj[i];
    args[6] = s->contact[i];
    if (s->law_self != NULL)
        res = PyObject_Vectorcall(s->law_fn, args + 1, 6, NULL);
    else
        res = PyObject_Vectorcall(s->law_fn, args + 2, 5 | PY_VECTORCALL_ARGUMENTS_OFFSET, NULL);
    Py_DECREF(pw);
    Py_DECREF(pv);
    return res;
}

/* law(...)[0] */
static int law_force(Ref *s, int i, double w, double v, double *F) {
    PyObject *res = call_law(s, i, w, v);
    if (res == NULL) return -1;
    PyObject *x;
    if (PyTuple_CheckExact(res) && PyTuple_GET_SIZE(res) > 0) {
        x = PyTuple_GET_ITEM(res, 0);
        Py_INCREF(x);
    } else {
        x = PyObject_GetItem(res, s->zero);
    }
    Py_DECREF(res);
    if (x == NULL) return -1;
    int rc = as_double(x, F);
    Py_DECREF(x);
    return rc;
}

/* F, D = law(...) */
static int law_both(Ref *s, int i, double w, double v, double *F, double *D) {
    PyObject *res = call_law(s, i, w, v);
    if (res == NULL) return -1;
    PyObject *fast = PyTuple_CheckExact(res) ? res : PySequence_Fast(res, "cannot unpack");
    if (fast != res) Py_DECREF(res);
    if (fast == NULL) return -1;
    int rc = -1;
    Py_ssize_t n = PySequence_Fast_GET_SIZE(fast);
    if (n != 2) {
        if (n < 2)
            PyErr_Format(PyExc_ValueError, "not enough values to unpack (expected 2, got %zd)",
                         n);
        else
            PyErr_SetString(PyExc_ValueError, "too many values to unpack (expected 2)");
    } else {
        PyObject **it = PySequence_Fast_ITEMS(fast);
        if (as_double(it[0], F) == 0 && as_double(it[1], D) == 0) rc = 0;
    }
    Py_DECREF(fast);
    return rc;
}

static int constants(Ref *s, int depth, double h) {
    /* ReferencePlant._constants(h): the plant's own cache, called once per depth per
       advance() (the same bits as its Python step uses) */
    PyObject *hf = PyFloat_FromDouble(h);
    if (hf == NULL) return -1;
    PyObject *hc = NULL, *table = PyObject_GetAttr(s->plant, NAME(_h_constants));
    if (table != NULL && PyDict_CheckExact(table)) {
        hc = PyDict_GetItemWithError(table, hf); /* borrowed */
        Py_XINCREF(hc);
    }
    Py_XDECREF(table);
    if (hc == NULL && !PyErr_Occurred())
        hc = PyObject_CallMethodOneArg(s->plant, NAME(_constants), hf);
    Py_DECREF(hf);
    if (hc == NULL) return -1;
    int rc = -1;
    PyObject *consts, *g, *gr, *nb, *hj;
    if (!PyArg_ParseTuple(hc, "OOOOO", &consts, &g, &gr, &nb, &hj)) goto done;
    double cv[14];
    if (seq_doubles(consts, cv, 14, "_constants") < 0) goto done;
    if (seq_doubles(g, s->g[depth], 4, "_constants") < 0) goto done;
    if (seq_doubles(gr, s->gr[depth], 4, "_constants") < 0) goto done;
    if (seq_doubles(nb, s->nb[depth], 4, "_constants") < 0) goto done;
    if (as_double(hj, &s->hj[depth]) < 0) goto done;
    if (depth == 0) {
        for (int i = 0; i < 4; i++) {
            s->r[i] = cv[i];
            s->q[i] = cv[4 + i];
            s->j[i] = cv[8 + i];
        }
        s->jeq = cv[12];
        s->c = cv[13];
    }
    s->have[depth] = 1;
    rc = 0;
done:
    Py_DECREF(hc);
    return rc;
}

/* _ros2: one ROS2 step of h from the state; the end state in n/n5/F/D/W/V, *lin */
static int ros2(Ref *s, const double *t, double h, int depth, double *n, double *n5p,
                double *FF, double *DD, double *WW, double *VV, int *lin) {
    if (!s->have[depth] && constants(s, depth, h) < 0) return -1;
    const double *g = s->g[depth], *gr = s->gr[depth], *nb = s->nb[depth];
    const double hj = s->hj[depth];
    const double *r = s->r, *q = s->q, *j = s->j, jeq = s->jeq, c = s->c;
    const double *f = s->f, *d = s->d, *w = s->w, *v = s->v, *o = s->o, o5 = s->o5;
    double e[4], x[4], dd[4], p[4], cc[4], b[4], u[4];
    for (int i = 0; i < 4; i++) {
        if (fabs(v[i]) > s->min_v)
            DIV(e[i], -w[i], v[i]);
        else
            e[i] = 0.0;
    }
    for (int i = 0; i < 4; i++) {
        if (d[i] * g[i] > -0.5)
            x[i] = d[i];
        else
            DIV(x[i], -0.5, g[i]);
        dd[i] = 1.0 + g[i] * x[i];
    }
    for (int i = 0; i < 4; i++) p[i] = q[i] * x[i] * (e[i] - 1.0);
    for (int i = 0; i < 4; i++) DIV(cc[i], gr[i] * p[i], j[i]);
    for (int i = 0; i < 4; i++) b[i] = nb[i] * x[i];
    double corner = 1.0 + hj * (c - q[0] * p[0] - q[1] * p[1] - q[2] * p[2] - q[3] * p[3]);
    for (int i = 0; i < 4; i++) DIV(u[i], b[i], dd[i]);
    double den = corner - u[0] * cc[0] - u[1] * cc[1] - u[2] * cc[2] - u[3] * cc[3];
    /* stage 1 */
    double a[4], a5, k[4], k5;
    for (int i = 0; i < 4; i++) DIV(a[i], t[i] - r[i] * f[i], j[i]);
    DIV(a5, q[0] * f[0] + q[1] * f[1] + q[2] * f[2] + q[3] * f[3] - c * o5, jeq);
    DIV(k5, a5 - u[0] * a[0] - u[1] * a[1] - u[2] * a[2] - u[3] * a[3], den);
    for (int i = 0; i < 4; i++) DIV(k[i], a[i] - cc[i] * k5, dd[i]);
    /* stage 2 at y + h k1 */
    double s5 = o5 + h * k5, V[4], W[4], F[4], l[4];
    for (int i = 0; i < 4; i++) {
        double si = o[i] + h * k[i];
        V[i] = q[i] * s5;
        W[i] = r[i] * si - V[i];
    }
    for (int i = 0; i < 4; i++)
        if (law_force(s, i, W[i], V[i], &F[i]) < 0) return -1;
    for (int i = 0; i < 4; i++) l[i] = s->tol * s->mu[i] * s->N[i];
    int ok = 1;
    for (int i = 0; i < 4 && ok; i++)
        ok = fabs(F[i] - f[i] - d[i] * (W[i] - w[i] + e[i] * (V[i] - v[i]))) <= l[i];
    for (int i = 0; i < 4; i++) {
        double ai;
        DIV(ai, t[i] - r[i] * F[i], j[i]);
        a[i] = ai - 2.0 * k[i];
    }
    DIV(a5, q[0] * F[0] + q[1] * F[1] + q[2] * F[2] + q[3] * F[3] - c * s5, jeq);
    a5 = a5 - 2.0 * k5;
    double l5;
    DIV(l5, a5 - u[0] * a[0] - u[1] * a[1] - u[2] * a[2] - u[3] * a[3], den);
    double hh = 0.5 * h;
    double nn5 = o5 + hh * (3.0 * k5 + l5);
    for (int i = 0; i < 4; i++) {
        double y;
        DIV(y, a[i] - cc[i] * l5, dd[i]);
        n[i] = o[i] + hh * (3.0 * k[i] + y);
    }
    /* the law at the end (the next step's start) */
    for (int i = 0; i < 4; i++) {
        VV[i] = q[i] * nn5;
        WW[i] = r[i] * n[i] - VV[i];
    }
    for (int i = 0; i < 4; i++)
        if (law_both(s, i, WW[i], VV[i], &FF[i], &DD[i]) < 0) return -1;
    for (int i = 0; i < 4 && ok; i++)
        ok = fabs(FF[i] - f[i] - d[i] * (WW[i] - w[i] + e[i] * (VV[i] - v[i]))) <= l[i];
    *n5p = nn5;
    *lin = ok;
    return 0;
}

/* _step: a (sub)step of h, halved recursively while the law is not linear enough */
static int step(Ref *s, const double *t, double h, int depth) {
    double n[4], n5, F[4], D[4], W[4], V[4];
    int lin;
    if (depth > MAX_DEPTH) {
        PyErr_SetString(PyExc_RuntimeError, "ref kernel: MAX_HALVINGS above its table");
        return -1;
    }
    if (ros2(s, t, h, depth, n, &n5, F, D, W, V, &lin) < 0) return -1;
    if (!lin && depth < s->max_halvings) {
        s->substeps += 2;
        if (step(s, t, 0.5 * h, depth + 1) < 0) return -1;
        return step(s, t, 0.5 * h, depth + 1);
    }
    const double *o = s->o, o5 = s->o5;
    double half = 0.5 * h;
    /* the trapezoidal sums, in the order sum() over the four contacts adds them */
    s->motor += half * (t[0] * (o[0] + n[0]) + t[1] * (o[1] + n[1]) + t[2] * (o[2] + n[2]) +
                        t[3] * (o[3] + n[3]));
    s->creep += half * ((s->f[0] * s->w[0] + F[0] * W[0]) + (s->f[1] * s->w[1] + F[1] * W[1]) +
                        (s->f[2] * s->w[2] + F[2] * W[2]) + (s->f[3] * s->w[3] + F[3] * W[3]));
    s->bear += half * s->cm * (o5 * o5 + n5 * n5);
    for (int i = 0; i < 4; i++) s->th[i] += half * (o[i] + n[i]);
    s->th[4] += half * (o5 + n5);
    for (int i = 0; i < 4; i++) {
        s->o[i] = n[i];
        s->f[i] = F[i];
        s->d[i] = D[i];
        s->w[i] = W[i];
        s->v[i] = V[i];
    }
    s->o5 = n5;
    return 0;
}

static int set_float(PyObject *o, PyObject *name, double x) {
    PyObject *f = PyFloat_FromDouble(x);
    if (f == NULL) return -1;
    int rc = PyObject_SetAttr(o, name, f);
    Py_DECREF(f);
    return rc;
}

static int set_obj(PyObject *o, PyObject *name, PyObject *x) {
    if (x == NULL) return -1;
    int rc = PyObject_SetAttr(o, name, x);
    Py_DECREF(x);
    return rc;
}

/* the state back into the plant, as the Python loop leaves it after its last (sub)step */
static int write_state(Ref *s, PyObject *theta) {
    PyObject *pl = s->plant;
    if (set_obj(pl, NAME(omega), float_list(s->o, 4)) < 0) return -1;
    if (set_float(pl, NAME(omega5), s->o5) < 0) return -1;
    PyObject *fs = PyList_New(4);
    if (fs == NULL) return -1;
    for (int i = 0; i < 4; i++) {
        double row[4] = {s->f[i], s->d[i], s->w[i], s->v[i]};
        PyObject *t = float_tuple(row, 4);
        if (t == NULL) {
            Py_DECREF(fs);
            return -1;
        }
        PyList_SET_ITEM(fs, i, t);
    }
    if (set_obj(pl, NAME(_fs), fs) < 0) return -1;
    for (Py_ssize_t i = 0; i < 5; i++) { /* in place: the plant keeps its theta list */
        PyObject *f = PyFloat_FromDouble(s->th[i]);
        if (f == NULL || PySequence_SetItem(theta, i, f) < 0) {
            Py_XDECREF(f);
            return -1;
        }
        Py_DECREF(f);
    }
    if (set_float(pl, NAME(motor_work), s->motor) < 0) return -1;
    if (set_float(pl, NAME(creep_dissipation), s->creep) < 0) return -1;
    if (set_float(pl, NAME(bearing_dissipation), s->bear) < 0) return -1;
    return set_obj(pl, NAME(substeps), PyLong_FromLongLong(s->substeps));
}

/* the state from the plant */
static int read_state(Ref *s, PyObject *pl, PyObject **theta) {
    PyObject *x;
    *theta = NULL;
    if ((x = PyObject_GetAttr(pl, NAME(omega))) == NULL) return -1;
    int rc = seq_doubles(x, s->o, 4, "omega");
    Py_DECREF(x);
    if (rc < 0 || attr_double(pl, NAME(omega5), &s->o5) < 0) return -1;
    if ((x = PyObject_GetAttr(pl, NAME(_fs))) == NULL) return -1;
    PyObject *fast = PySequence_Fast(x, "_fs");
    Py_DECREF(x);
    if (fast == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(fast) != 4) {
        PyErr_SetString(PyExc_ValueError, "_fs: expected 4 contacts");
        Py_DECREF(fast);
        return -1;
    }
    for (int i = 0; i < 4; i++) {
        double row[4];
        if (seq_doubles(PySequence_Fast_GET_ITEM(fast, i), row, 4, "_fs") < 0) {
            Py_DECREF(fast);
            return -1;
        }
        s->f[i] = row[0];
        s->d[i] = row[1];
        s->w[i] = row[2];
        s->v[i] = row[3];
    }
    Py_DECREF(fast);
    if ((*theta = PyObject_GetAttr(pl, NAME(theta))) == NULL) return -1;
    if (seq_doubles(*theta, s->th, 5, "theta") < 0) return -1;
    if (attr_double(pl, NAME(motor_work), &s->motor) < 0) return -1;
    if (attr_double(pl, NAME(creep_dissipation), &s->creep) < 0) return -1;
    if (attr_double(pl, NAME(bearing_dissipation), &s->bear) < 0) return -1;
    if ((x = PyObject_GetAttr(pl, NAME(substeps))) == NULL) return -1;
    s->substeps = PyLong_AsLongLong(x);
    Py_DECREF(x);
    if (s->substeps == -1 && PyErr_Occurred()) return -1;
    return 0;
}

/* law and sampler called as type(obj).__call__(obj, ...) when that is a plain Python
   function: what calling the instance does (special methods are looked up on the type),
   without the bound method in between */
static void split_callable(PyObject *obj, PyObject **fn, PyObject **self) {
    PyObject *call = _PyType_Lookup(Py_TYPE(obj), str_call);
    if (!PyFunction_Check(obj) && call != NULL && PyFunction_Check(call)) {
        *fn = call;
        *self = obj;
    } else {
        *fn = obj;
        *self = NULL;
    }
}

/* advance(plant, torque, n_steps, sampler, sample_every, sample_state_type, model_objects)
   -> True when the run diverged (the plant's state, torque, steps and time then set as the
   Python loop sets them before it raises SimulationDiverged), else False.
   model_objects: (law, loads, frictions, contacts) of the model, read by the caller. */
static PyObject *advance(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 7) {
        PyErr_SetString(PyExc_TypeError, "advance takes 7 arguments");
        return NULL;
    }
    PyObject *pl = args[0], *torque = args[1], *sampler = args[3], *state_type = args[5];
    PyObject *mobj = args[6];
    long long n_steps = PyLong_AsLongLong(args[2]);
    if (n_steps == -1 && PyErr_Occurred()) return NULL;
    PyObject *every_int = PyNumber_Long(args[4]); /* int(sample_every), as the Python loop */
    if (every_int == NULL) return NULL;
    long long every = PyLong_AsLongLong(every_int);
    Py_DECREF(every_int);
    if (every == -1 && PyErr_Occurred()) return NULL;
    if (every < 1) every = 1;
    if (sampler == Py_None) sampler = NULL;

    Ref st;
    Ref *s = &st;
    memset(s->have, 0, sizeof(s->have));
    s->plant = pl;
    PyObject *theta = NULL, *env = NULL, *limit = NULL, *res = NULL;
    PyObject *loads = NULL, *mus = NULL, *cons = NULL, *zero = NULL;
    PyObject *samp_fn = NULL, *samp_self = NULL;
    int failed = 1, diverged = 0;
    double cmd[4], tq[4], h;

    {
        /* c1, c2, c3, c4 = (float(x) for x in torque) */
        PyObject *fast = PySequence_Fast(torque, "torque: 4 commands");
        if (fast == NULL) return NULL;
        int bad = PySequence_Fast_GET_SIZE(fast) != 4;
        if (bad) PyErr_SetString(PyExc_ValueError, "torque: 4 commands expected");
        for (int i = 0; i < 4 && !bad; i++)
            bad = to_float(PySequence_Fast_GET_ITEM(fast, i), &cmd[i]) < 0;
        Py_DECREF(fast);
        if (bad) return NULL;
    }
    if (!PyTuple_Check(mobj) || PyTuple_GET_SIZE(mobj) != 6) {
        PyErr_SetString(PyExc_TypeError, "model_objects: a 6-tuple");
        return NULL;
    }
    PyObject *law = PyTuple_GET_ITEM(mobj, 0);
    loads = PySequence_Fast(PyTuple_GET_ITEM(mobj, 1), "normal_load");
    mus = PySequence_Fast(PyTuple_GET_ITEM(mobj, 2), "friction");
    cons = PySequence_Fast(PyTuple_GET_ITEM(mobj, 3), "contacts");
    if (loads == NULL || mus == NULL || cons == NULL) goto out;
    if (PySequence_Fast_GET_SIZE(loads) != 4 || PySequence_Fast_GET_SIZE(mus) != 4 ||
        PySequence_Fast_GET_SIZE(cons) != 4) {
        PyErr_SetString(PyExc_ValueError, "the model: 4 loads, frictions and contacts");
        goto out;
    }
    for (int i = 0; i < 4; i++) {
        s->Nobj[i] = PySequence_Fast_GET_ITEM(loads, i);
        s->muobj[i] = PySequence_Fast_GET_ITEM(mus, i);
        s->contact[i] = PySequence_Fast_GET_ITEM(cons, i);
        if (as_double(s->Nobj[i], &s->N[i]) < 0 || as_double(s->muobj[i], &s->mu[i]) < 0)
            goto out;
    }
    if (as_double(PyTuple_GET_ITEM(mobj, 4), &s->cm) < 0) goto out;
    {
        PyObject *consts = PyTuple_GET_ITEM(mobj, 5); /* (MIN_ROLLING_SPEED, MAX_HALVINGS) */
        double mv[2];
        if (seq_doubles(consts, mv, 2, "constants") < 0) goto out;
        s->min_v = mv[0];
        s->max_halvings = (int)mv[1];
    }
    split_callable(law, &s->law_fn, &s->law_self);
    zero = PyLong_FromLong(0);
    if (zero == NULL) goto out;
    s->zero = zero;
    if (attr_double(pl, NAME(dt), &h) < 0 || attr_double(pl, NAME(tolerance), &s->tol) < 0) goto out;
    env = PyObject_GetAttr(pl, NAME(envelope));
    if (env == NULL) goto out;
    int limited;
    {
        PyObject *en = PyObject_GetAttr(env, NAME(enabled));
        if (en == NULL) goto out;
        limited = PyObject_IsTrue(en);
        Py_DECREF(en);
        if (limited < 0) goto out;
    }
    if (limited && (limit = PyObject_GetAttr(env, NAME(limit))) == NULL) goto out;
    if (sampler != NULL) split_callable(sampler, &samp_fn, &samp_self);
    if (read_state(s, pl, &theta) < 0) goto out;
    long long steps;
    {
        PyObject *x = PyObject_GetAttr(pl, NAME(steps));
        if (x == NULL) goto out;
        steps = PyLong_AsLongLong(x);
        Py_DECREF(x);
        if (steps == -1 && PyErr_Occurred()) goto out;
    }
    long long next_sample = sampler == NULL ? n_steps : every - steps % every;
    double c[4] = {cmd[0], cmd[1], cmd[2], cmd[3]};
    for (int i = 0; i < 4; i++) tq[i] = c[i];

    for (long long n = 0; n < n_steps; n++) {
        if (n == next_sample) { /* a controller sample: true speeds, last delivered torques */
            next_sample += every;
            PyObject *om = float_tuple(s->o, 4);
            PyObject *o5 = PyFloat_FromDouble(s->o5);
            PyObject *tt = float_tuple(tq, 4);
            PyObject *inner = NULL, *state = NULL, *targ = NULL;
            if (om && o5 && tt && (inner = PyTuple_Pack(3, om, o5, tt)) &&
                (targ = PyTuple_Pack(1, inner)))
                /* SampleState(...) without its Python-level __new__: tuple.__new__ */
                state = PyTuple_Type.tp_new((PyTypeObject *)state_type, targ, NULL);
            Py_XDECREF(om);
            Py_XDECREF(o5);
            Py_XDECREF(tt);
            Py_XDECREF(inner);
            Py_XDECREF(targ);
            if (state == NULL) goto write;
            PyObject *tnow = PyFloat_FromDouble((double)steps * h);
            if (tnow == NULL) {
                Py_DECREF(state);
                goto write;
            }
            PyObject *cargs[4] = {NULL, samp_self, tnow, state};
            PyObject *got;
            if (samp_self != NULL)
                got = PyObject_Vectorcall(samp_fn, cargs + 1, 3, NULL);
            else
                got = PyObject_Vectorcall(samp_fn, cargs + 2, 2 | PY_VECTORCALL_ARGUMENTS_OFFSET,
                                          NULL);
            Py_DECREF(tnow);
            Py_DECREF(state);
            if (got == NULL) goto write;
            PyObject *fast = PySequence_Fast(got, "cannot unpack non-iterable object");
            Py_DECREF(got);
            if (fast == NULL) goto write;
            if (PySequence_Fast_GET_SIZE(fast) != 4) {
                Py_ssize_t m = PySequence_Fast_GET_SIZE(fast);
                if (m < 4)
                    PyErr_Format(PyExc_ValueError,
                                 "not enough values to unpack (expected 4, got %zd)", m);
                else
                    PyErr_SetString(PyExc_ValueError, "too many values to unpack (expected 4)");
                Py_DECREF(fast);
                goto write;
            }
            PyObject **it = PySequence_Fast_ITEMS(fast);
            int bad = 0;
            for (int i = 0; i < 4 && !bad; i++) bad = to_float(it[i], &c[i]) < 0;
            Py_DECREF(fast);
            if (bad) goto write;
        }
        if (limited) {
            for (int i = 0; i < 4; i++) {
                PyObject *pc = PyFloat_FromDouble(c[i]);
                PyObject *po = pc ? PyFloat_FromDouble(s->o[i]) : NULL;
                PyObject *largs[3] = {NULL, pc, po};
                PyObject *got =
                    po ? PyObject_Vectorcall(limit, largs + 1, 2 | PY_VECTORCALL_ARGUMENTS_OFFSET,
                                             NULL)
                       : NULL;
                Py_XDECREF(pc);
                Py_XDECREF(po);
                if (got == NULL) goto write;
                int rc = as_double(got, &tq[i]);
                Py_DECREF(got);
                if (rc < 0) goto write;
            }
        } else {
            for (int i = 0; i < 4; i++) tq[i] = c[i];
        }
        if (step(s, tq, h, 0) < 0) goto write;
        steps += 1;
        if (!(isfinite(s->o5) && isfinite(s->o[0] + s->o[1] + s->o[2] + s->o[3]))) {
            diverged = 1;
            break;
        }
    }
    failed = 0;
write:
    /* as the Python loop leaves the plant: the state always; steps, time and torque at the
       end or at divergence; the commands at the end */
    {
        PyObject *et = NULL, *ev = NULL, *tb = NULL;
        if (failed) PyErr_Fetch(&et, &ev, &tb); /* a callable raised: write, then re-raise */
        int rc = write_state(s, theta);
        if (failed) {
            if (rc < 0) {
                Py_XDECREF(et);
                Py_XDECREF(ev);
                Py_XDECREF(tb);
            } else {
                PyErr_Restore(et, ev, tb);
            }
            goto out;
        }
        if (rc < 0) goto out;
    }
    if (set_obj(pl, NAME(steps), PyLong_FromLongLong(steps)) < 0) goto out;
    if (set_float(pl, NAME(time), (double)steps * h) < 0) goto out;
    if (diverged || n_steps > 0)
        if (set_obj(pl, NAME(torque), float_list(tq, 4)) < 0) goto out;
    if (!diverged && set_obj(pl, NAME(command), float_tuple(c, 4)) < 0) goto out;
    res = diverged ? Py_True : Py_False;
    Py_INCREF(res);
out:
    Py_XDECREF(theta);
    Py_XDECREF(env);
    Py_XDECREF(limit);
    Py_XDECREF(loads);
    Py_XDECREF(mus);
    Py_XDECREF(cons);
    Py_XDECREF(zero);
    return res;
}

static PyMethodDef methods[] = {
    {"advance", (PyCFunction)(void (*)(void))advance, METH_FASTCALL,
     "ReferencePlant.advance's step loop (see slipmj/reference/plant.py)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_slipmj_ref", NULL, -1, methods};

PyMODINIT_FUNC PyInit__slipmj_ref(void) {
    str_call = PyUnicode_InternFromString("__call__");
    if (str_call == NULL) return NULL;
    for (int i = 0; i < NM_COUNT; i++)
        if ((names[i] = PyUnicode_InternFromString(name_text[i])) == NULL) return NULL;
    return PyModule_Create(&module);
}
