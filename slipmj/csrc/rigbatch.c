/* The rig batch's per-step arithmetic over B simulations x 4 contacts (slipmj/engine/
   batch_loop.py, BatchRun.run): the cache test, the linearly-implicit creep solve, the
   prediction and acceptance test, the energy sums and MuJoCo's batch arrays read and written.
   The seams stay Python callables that this loop calls: MuJoCo's step (mujoco.batch.Batch),
   the creep law (its vectorised form, once per law evaluation for all B x 4 contacts), the
   controller (the vectorised one, or none) and the rare backward-Euler redo (the plant's own).

   Every expression is BatchRun's numpy expression written for one element, the same
   operations in the same order in doubles (built with -ffp-contract=off, no fast-math), so
   each simulation stays bit-identical to its single run (tests/test_batch_native.py compares
   with SLIPMJ_NATIVE=off, tests/test_batch.py with single runs). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

/* one array argument: its buffer, and for 2-D ones the row stride in doubles */
typedef struct {
    Py_buffer view;
    double *p;
    Py_ssize_t row; /* row stride [doubles] */
    int held;
} Arr;

enum {
    /* MuJoCo's bound arrays (nsim, n): rows may be strided */
    A_QPOS, A_QVEL, A_QFRC, A_CTRL, A_SENS, A_LASTQ,
    /* constants (B, 4) */
    A_R, A_Q, A_IW, A_BW, A_HA, A_HB, A_TOL, A_TRATED, A_PRATED, A_WMAX, A_MU,
    /* constants (B,) */
    A_IR, A_BR,
    /* state (B, 4) */
    A_O, A_U, A_T, A_W, A_V, A_N, A_F, A_D, A_G, A_P, A_X, A_PP, A_E, A_H,
    /* state (B,) */
    A_O5, A_P5,
    /* (B, 3) energy accumulators */
    A_ACC,
    /* flags (B,) as doubles 0/1: cache valid, alive, newly diverged (output) */
    A_CACHE, A_ALIVE, A_BAD,
    N_ARR
};

typedef struct {
    PyObject_HEAD
    Arr a[N_ARR];
    PyObject *step;   /* MuJoCo's batch step: step() */
    PyObject *law;    /* law.vectorized(w, V, N, mu, contacts) -> (F, dF/dw) */
    PyObject *contacts;
    PyObject *sample; /* sample() -> None: writes the commands u; or None */
    PyObject *redo;   /* redo(b) -> None: sim b's backward-Euler step into G, p, p5, x, E, H */
    PyObject *law_in[5]; /* the law's arguments for the start (w, V, N, mu) and end (x, P) */
    Py_ssize_t nb, nq;
    unsigned char *hit; /* (B,): this step's cache hits */
    /* set_records(): the record samples and energy folds in the kernel (else the caller's) */
    Arr rec[6]; /* rows (B, n_rec * width), n_rows (B,), energy (B, 3), chunk_start (B,),
                   ev_mask (B,), telemetry (B, n_rec * 24) */
    int has_rec, has_tele;
    long rec_every;
    Py_ssize_t width, n_rec;
    double vmin; /* slipmj.contact.MIN_ROLLING_SPEED: the creepage's floor on |V| */
    int wd[4], kr, motors[4], sadr[4];
    double h;
    int limited;
} Loop;

static void loop_dealloc(Loop *self)
{
    for (int i = 0; i < N_ARR; i++)
        if (self->a[i].held) PyBuffer_Release(&self->a[i].view);
    for (int i = 0; i < 6; i++)
        if (self->rec[i].held) PyBuffer_Release(&self->rec[i].view);
    Py_XDECREF(self->step);
    Py_XDECREF(self->law);
    Py_XDECREF(self->contacts);
    Py_XDECREF(self->sample);
    Py_XDECREF(self->redo);
    for (int i = 0; i < 5; i++) Py_XDECREF(self->law_in[i]);
    PyMem_Free(self->hit);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* a writable float64 buffer; ndim 1 or 2 with unit stride along the last axis */
static int get_arr(PyObject *obj, Arr *out, Py_ssize_t rows, Py_ssize_t min_cols, int writable,
                   const char *name)
{
    if (PyObject_GetBuffer(obj, &out->view, writable ? PyBUF_RECORDS : PyBUF_RECORDS_RO) < 0)
        return -1;
    out->held = 1;
    Py_buffer *v = &out->view;
    if (v->itemsize != 8 || v->format == NULL || strcmp(v->format, "d") != 0) {
        PyErr_Format(PyExc_TypeError, "%s: a float64 array is needed", name);
        return -1;
    }
    if (v->ndim < 1 || v->ndim > 2 || v->shape[0] != rows ||
        (v->ndim == 2 && (v->strides[1] != 8 || v->shape[1] < min_cols || v->strides[0] % 8)) ||
        (v->ndim == 1 && (v->strides[0] != 8 || min_cols > 1))) {
        PyErr_Format(PyExc_ValueError, "%s: wrong shape or strides", name);
        return -1;
    }
    out->p = (double *)v->buf;
    out->row = v->ndim == 2 ? v->strides[0] / 8 : 1;
    return 0;
}

/* an array's first dimension (its shape[0]), or -1 with an exception set */
static Py_ssize_t first_dim(PyObject *obj)
{
    Py_buffer v;
    if (PyObject_GetBuffer(obj, &v, PyBUF_RECORDS_RO) < 0) return -1;
    Py_ssize_t n = v.ndim >= 1 ? v.shape[0] : -1;
    PyBuffer_Release(&v);
    if (n < 0) PyErr_SetString(PyExc_ValueError, "an array of at least one dimension is needed");
    return n;
}

static int get_ints(PyObject *seq, int *out, int n, const char *name)
{
    PyObject *fast = PySequence_Fast(seq, name);
    if (fast == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(fast) != n) {
        Py_DECREF(fast);
        PyErr_Format(PyExc_ValueError, "%s: %d indices expected", name, n);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        long x = PyLong_AsLong(PySequence_Fast_GET_ITEM(fast, i));
        if (x == -1 && PyErr_Occurred()) {
            Py_DECREF(fast);
            return -1;
        }
        out[i] = (int)x;
    }
    Py_DECREF(fast);
    return 0;
}

static const char *ARR_NAMES[N_ARR] = {
    "qpos", "qvel", "qfrc", "ctrl", "sens", "last_qpos",
    "r", "q", "iw", "bw", "ha", "hb", "tol", "t_rated", "p_rated", "w_max", "mu",
    "ir", "br",
    "o", "u", "t", "w", "V", "N", "F", "D", "G", "p", "x", "P", "E", "H",
    "o5", "p5",
    "acc",
    "cache_ok", "alive", "bad",
};

/* Loop(step, law, contacts, sample, redo, (wd, kr, motors, sadr), h, limited, arrays) with
   arrays a dict holding every name of ARR_NAMES (BatchRun makes them once) */
static int loop_init(Loop *self, PyObject *args, PyObject *kw)
{
    PyObject *step, *law, *contacts, *sample, *redo, *idx, *arrays;
    double h;
    int limited;
    if (!PyArg_ParseTuple(args, "OOOOOOdpO!", &step, &law, &contacts, &sample, &redo, &idx, &h,
                          &limited, &PyDict_Type, &arrays))
        return -1;
    PyObject *bw = PyDict_GetItemString(arrays, "o");
    if (bw == NULL) {
        PyErr_SetString(PyExc_KeyError, "o");
        return -1;
    }
    if (self->hit != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Loop is initialised once");
        return -1;
    }
    self->nb = first_dim(bw);
    if (self->nb < 0) return -1;
    PyObject *qpos = PyDict_GetItemString(arrays, "qpos");
    if (qpos == NULL) {
        PyErr_SetString(PyExc_KeyError, "qpos");
        return -1;
    }
    for (int i = 0; i < N_ARR; i++) {
        PyObject *o = PyDict_GetItemString(arrays, ARR_NAMES[i]);
        if (o == NULL) {
            PyErr_SetString(PyExc_KeyError, ARR_NAMES[i]);
            return -1;
        }
        /* columns at least: MuJoCo's rows any (indices are checked by BatchRun), (B, 4)
           arrays 4, (B,) arrays and flags 1, the energy sums 3 */
        Py_ssize_t cols = 4;
        if (i <= A_LASTQ || i == A_IR || i == A_BR || i == A_O5 || i == A_P5 || i >= A_CACHE)
            cols = 1;
        if (i == A_ACC) cols = 3;
        if (get_arr(o, &self->a[i], self->nb, cols, i != A_SENS, ARR_NAMES[i]) < 0) return -1;
    }
    self->nq = self->a[A_QPOS].view.ndim == 2 ? self->a[A_QPOS].view.shape[1] : 1;
    if (self->a[A_LASTQ].view.ndim != 2 || self->a[A_LASTQ].view.shape[1] != self->nq) {
        PyErr_SetString(PyExc_ValueError, "last_qpos: qpos's shape");
        return -1;
    }
    PyObject *wd, *motors, *sadr;
    if (!PyArg_ParseTuple(idx, "OiOO", &wd, &self->kr, &motors, &sadr)) return -1;
    if (get_ints(wd, self->wd, 4, "wheel dofs") < 0 || get_ints(motors, self->motors, 4, "motors") < 0 ||
        get_ints(sadr, self->sadr, 4, "sensor addresses") < 0)
        return -1;
    const char *law_names[5] = {"w", "V", "N", "x", "P"};
    for (int i = 0; i < 5; i++) {
        self->law_in[i] = PyDict_GetItemString(arrays, law_names[i]);
        Py_INCREF(self->law_in[i]);
    }
    if (PyList_Check(contacts) && PyList_GET_SIZE(contacts) != 4 * self->nb) {
        PyErr_SetString(PyExc_ValueError, "contacts: a list of B x 4 (the scalar law's)");
        return -1;
    }
    Py_INCREF(step), Py_INCREF(law), Py_INCREF(contacts), Py_INCREF(sample), Py_INCREF(redo);
    self->step = step, self->law = law, self->contacts = contacts;
    self->sample = sample, self->redo = redo;
    self->h = h;
    self->limited = limited;
    self->hit = PyMem_Calloc((size_t)self->nb + 1, 1);
    if (self->hit == NULL) {
        PyErr_NoMemory();
        return -1;
    }
    return 0;
}

/* the scalar law per contact: law(w, V, N, mu, contact) -> (F, dF/dw), for the simulations
   not skipped (skip: this step's cache hits, or NULL) */
static int call_law_scalar(Loop *self, const double *a, const double *b, double *out_f,
                           double *out_d, const unsigned char *skip)
{
    const double *N = self->a[A_N].p, *mu = self->a[A_MU].p;
    for (Py_ssize_t s = 0; s < self->nb; s++) {
        if (skip != NULL && skip[s]) continue;
        for (int i = 0; i < 4; i++) {
            const Py_ssize_t j = 4 * s + i;
            PyObject *args[5] = {PyFloat_FromDouble(a[j]), PyFloat_FromDouble(b[j]),
                                 PyFloat_FromDouble(N[j]), PyFloat_FromDouble(mu[j]),
                                 PyList_GET_ITEM(self->contacts, j)};
            PyObject *res = NULL;
            if (args[0] && args[1] && args[2] && args[3])
                res = PyObject_Vectorcall(self->law, args, 5, NULL);
            for (int k = 0; k < 4; k++) Py_XDECREF(args[k]);
            if (res == NULL) return -1;
            if (!PyTuple_Check(res) || PyTuple_GET_SIZE(res) != 2) {
                Py_DECREF(res);
                PyErr_SetString(PyExc_ValueError, "the law's result: (force, slope)");
                return -1;
            }
            out_f[j] = PyFloat_AsDouble(PyTuple_GET_ITEM(res, 0));
            out_d[j] = PyFloat_AsDouble(PyTuple_GET_ITEM(res, 1));
            Py_DECREF(res);
            if (PyErr_Occurred()) return -1;
        }
    }
    return 0;
}

/* law(a, b, N, mu, contacts) into out_f, out_d (B, 4): the vectorised form on whole arrays,
   or (contacts a list of B x 4 ContactCoefficients) the scalar law per contact */
static int call_law(Loop *self, int end, Arr *out_f, Arr *out_d, const unsigned char *skip)
{
    PyObject *a = self->law_in[end ? 3 : 0], *b = self->law_in[end ? 4 : 1];
    if (PyList_Check(self->contacts))
        return call_law_scalar(self, self->a[end ? A_X : A_W].p, self->a[end ? A_PP : A_V].p,
                               out_f->p, out_d->p, skip);
    PyObject *mu = (PyObject *)self->a[A_MU].view.obj;
    PyObject *args[5] = {a, b, self->law_in[2], mu, self->contacts};
    PyObject *res = PyObject_Vectorcall(self->law, args, 5, NULL);
    if (res == NULL) return -1;
    PyObject *fast = PySequence_Fast(res, "the law's result: (force, slope)");
    Py_DECREF(res);
    if (fast == NULL) return -1;
    if (PySequence_Fast_GET_SIZE(fast) != 2) {
        Py_DECREF(fast);
        PyErr_SetString(PyExc_ValueError, "the law's result: (force, slope)");
        return -1;
    }
    Arr *outs[2] = {out_f, out_d};
    Py_ssize_t n = self->nb * 4;
    for (int j = 0; j < 2; j++) {
        Py_buffer v;
        if (PyObject_GetBuffer(PySequence_Fast_GET_ITEM(fast, j), &v, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
            Py_DECREF(fast);
            return -1;
        }
        if (v.itemsize != 8 || strcmp(v.format, "d") != 0 || v.len != n * 8) {
            PyBuffer_Release(&v);
            Py_DECREF(fast);
            PyErr_SetString(PyExc_ValueError, "the law's result: two float64 (B, 4) arrays");
            return -1;
        }
        memcpy(outs[j]->p, v.buf, (size_t)n * 8);
        PyBuffer_Release(&v);
    }
    Py_DECREF(fast);
    return 0;
}

static int call0(PyObject *f)
{
    PyObject *r = PyObject_CallNoArgs(f);
    if (r == NULL) return -1;
    Py_DECREF(r);
    return 0;
}


/* ---- the paper's fuzzy controller over the batch (slipmj/engine/batch_control.py) ------- */

enum {
    C_TS, C_ALPHA, C_STEP, C_INVRS, C_LO, C_HI, C_VMIN, C_SIGN, /* (n,) */
    C_R, C_RR, C_XS, C_IXS, C_CONTROLLED,                      /* (n, 4) */
    C_MEMBERS,                                                  /* (n, 16): [i][j] */
    C_TORQUE, C_CREEP, C_ERR, C_RATE, C_TRATE, C_DRIVER,        /* state (n, 4) */
    C_CORNERS,                                                  /* (cells, 4) */
    N_CARR
};

static const char *CTL_NAMES[N_CARR] = {
    "ts", "alpha", "step", "inv_rs", "lo", "hi", "vmin", "sign",
    "r", "rr", "xs", "ixs", "controlled", "members",
    "torque", "creepage", "slip_error", "slip_rate", "torque_rate", "driver", "corners",
};

typedef struct {
    PyObject_HEAD
    Arr a[N_CARR];
    Py_ssize_t n, ncells;
    Py_ssize_t *sims;   /* the batch's simulation of each controller */
    PyObject *targets;  /* targets() -> None: the slip-target schedules into xs, ixs; or None */
    long ne, nr;
    double e0, e1, r0, r1, ie, ir;
    int primed, any_control;
} Ctl;

static void ctl_dealloc(Ctl *self)
{
    for (int i = 0; i < N_CARR; i++)
        if (self->a[i].held) PyBuffer_Release(&self->a[i].view);
    PyMem_Free(self->sims);
    Py_XDECREF(self->targets);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Controller(sims, targets, (ne, nr, e0, e1, r0, r1, ie, ir), any_control, primed, arrays) */
static int ctl_init(Ctl *self, PyObject *args, PyObject *kw)
{
    PyObject *sims, *targets, *arrays;
    int any_control, primed;
    if (!PyArg_ParseTuple(args, "OO(lldddddd)ppO!", &sims, &targets, &self->ne, &self->nr,
                          &self->e0, &self->e1, &self->r0, &self->r1, &self->ie, &self->ir,
                          &any_control, &primed, &PyDict_Type, &arrays))
        return -1;
    if (self->sims != NULL) {
        PyErr_SetString(PyExc_RuntimeError, "Controller is initialised once");
        return -1;
    }
    PyObject *fast = PySequence_Fast(sims, "sims");
    if (fast == NULL) return -1;
    self->n = PySequence_Fast_GET_SIZE(fast);
    self->sims = PyMem_Calloc((size_t)self->n + 1, sizeof(Py_ssize_t));
    if (self->sims == NULL) {
        Py_DECREF(fast);
        PyErr_NoMemory();
        return -1;
    }
    for (Py_ssize_t b = 0; b < self->n; b++) {
        self->sims[b] = PyNumber_AsSsize_t(PySequence_Fast_GET_ITEM(fast, b), PyExc_IndexError);
        if (self->sims[b] == -1 && PyErr_Occurred()) {
            Py_DECREF(fast);
            return -1;
        }
    }
    Py_DECREF(fast);
    if (self->ne < 2 || self->nr < 2) {
        PyErr_SetString(PyExc_ValueError, "a surface of at least 2 x 2 nodes");
        return -1;
    }
    for (int i = 0; i < N_CARR; i++) {
        PyObject *o = PyDict_GetItemString(arrays, CTL_NAMES[i]);
        if (o == NULL) {
            PyErr_SetString(PyExc_KeyError, CTL_NAMES[i]);
            return -1;
        }
        Py_ssize_t rows = self->n, cols = i <= C_SIGN ? 1 : (i == C_MEMBERS ? 16 : 4);
        if (i == C_CORNERS) {
            rows = first_dim(o);
            if (rows < 0) return -1;
            self->ncells = rows;
        }
        if (get_arr(o, &self->a[i], rows, cols, 1, CTL_NAMES[i]) < 0) return -1;
    }
    if (self->ncells < (self->ne - 1) * self->nr - 1) {
        PyErr_SetString(PyExc_ValueError, "corners: one row per surface cell");
        return -1;
    }
    Py_INCREF(targets);
    self->targets = targets;
    self->any_control = any_control;
    self->primed = primed;
    return 0;
}

/* VectorSurface.__call__ for one input pair (the same steps) */
static double surface(const Ctl *c, double error, double rate)
{
    double fe = (error - c->e0) * c->ie;
    if (error <= c->e0) fe = 0.0;
    if (error >= c->e1) fe = c->ne - 1.0;
    double fr = (rate - c->r0) * c->ir;
    if (rate <= c->r0) fr = 0.0;
    if (rate >= c->r1) fr = c->nr - 1.0;
    long i = (long)fe, j = (long)fr; /* fe, fr >= 0: truncation is numpy's astype */
    if (i > c->ne - 2) i = c->ne - 2;
    if (j > c->nr - 2) j = c->nr - 2;
    const double ae = fe - i, ar = fr - j;
    const double *z = c->a[C_CORNERS].p + 4 * (i * c->nr + j);
    const double lo = z[0] + (z[1] - z[0]) * ae;
    const double hi = z[2] + (z[3] - z[2]) * ae;
    return lo + (hi - lo) * ar;
}

/* VectorSlipController.update for every controller, speeds from the loop's o (B, 4) and
   o5 (B,), commands into the loop's u (B, 4) */
static int ctl_update(Ctl *c, const double *o, const double *o5, double *u)
{
    if (c->targets != Py_None) {
        PyObject *r = PyObject_CallNoArgs(c->targets);
        if (r == NULL) return -1;
        Py_DECREF(r);
    }
    const double *xs = c->a[C_XS].p, *ixs = c->a[C_IXS].p, *rr = c->a[C_RR].p, *r = c->a[C_R].p;
    double *creep = c->a[C_CREEP].p, *err = c->a[C_ERR].p, *rate = c->a[C_RATE].p;
    double *torque = c->a[C_TORQUE].p, *trate = c->a[C_TRATE].p, *driver = c->a[C_DRIVER].p;
    for (Py_ssize_t n = 0; n < c->n; n++) {
        const Py_ssize_t b = c->sims[n];
        const double w5 = o5[b];
        double xi[4], e[4];
        for (int i = 0; i < 4; i++) {
            const int j = 4 * n + i;
            const double rw = rr[j] * w5;
            double v = fabs(rw);
            const double vmin = c->a[C_VMIN].p[n];
            v = (v >= vmin || isnan(v)) ? v : vmin; /* np.maximum(v, vmin) */
            xi[i] = (r[j] * o[4 * b + i] - rw) / v;
            e[i] = (xi[i] - xs[j]) * ixs[j];
            if (c->primed)
                rate[j] = rate[j] + c->a[C_ALPHA].p[n] * ((e[i] - err[j]) / c->a[C_TS].p[n] - rate[j]);
            creep[j] = xi[i];
            err[j] = e[i];
        }
    }
    c->primed = 1;
    for (Py_ssize_t n = 0; n < c->n; n++) {
        const Py_ssize_t b = c->sims[n];
        if (c->any_control) {
            const double sign = c->a[C_SIGN].p[n], *mem = c->a[C_MEMBERS].p + 16 * n;
            const double *ctl = c->a[C_CONTROLLED].p + 4 * n;
            for (int i = 0; i < 4; i++) {
                /* the driver: argmin over the group's members of sign * xi (the first minimum;
                   numpy's argmin takes the first NaN) */
                int k = 0;
                double best = INFINITY;
                int first = 1;
                for (int j = 0; j < 4; j++) {
                    const double key = mem[4 * i + j] != 0.0 ? sign * creep[4 * n + j] : INFINITY;
                    if (first) {
                        best = key, k = j, first = 0;
                        if (isnan(key)) break;
                        continue;
                    }
                    if (isnan(key)) {
                        k = j;
                        break;
                    }
                    if (key < best) best = key, k = j;
                }
                const double ek = err[4 * n + k], rk = rate[4 * n + k];
                if (isnan(ek) || isnan(rk * c->a[C_INVRS].p[n])) {
                    PyErr_SetString(PyExc_FloatingPointError,
                                    "NaN speed in the batch controller (a diverged simulation)");
                    return -1;
                }
                const double du = surface(c, ek, rk * c->a[C_INVRS].p[n]);
                double x = torque[4 * n + i] + c->a[C_STEP].p[n] * du;
                const double lo = c->a[C_LO].p[n], hi = c->a[C_HI].p[n];
                x = x < lo ? lo : (x > hi ? hi : x);
                if (ctl[i] != 0.0) {
                    torque[4 * n + i] = x;
                    trate[4 * n + i] = du;
                    driver[4 * n + i] = k + 1.0;
                }
            }
        }
        for (int i = 0; i < 4; i++) u[4 * b + i] = torque[4 * n + i];
    }
    return 0;
}

/* Controller.update(o (B, 4), o5 (B,), u (B, 4)): one control sample of the controllers'
   simulations from the speeds o, o5, their commands into u's rows (the reference batch's
   sample, slipmj/reference/batch_native.py; the rig batch's loop calls ctl_update itself) */
static PyObject *ctl_py_update(Ctl *self, PyObject *args)
{
    PyObject *oo, *oo5, *ou, *ret = NULL;
    if (!PyArg_ParseTuple(args, "OOO", &oo, &oo5, &ou)) return NULL;
    const Py_ssize_t rows = first_dim(oo);
    if (rows < 0) return NULL;
    for (Py_ssize_t n = 0; n < self->n; n++)
        if (self->sims[n] >= rows) {
            PyErr_SetString(PyExc_ValueError, "Controller.update: a simulation past the arrays");
            return NULL;
        }
    Arr ao = {0}, ao5 = {0}, au = {0};
    if (get_arr(oo, &ao, rows, 4, 0, "o") < 0 || get_arr(oo5, &ao5, rows, 1, 0, "o5") < 0 ||
        get_arr(ou, &au, rows, 4, 1, "u") < 0)
        goto done;
    if (ao.row != 4 || au.row != 4) { /* ctl_update indexes 4 b + i */
        PyErr_SetString(PyExc_ValueError, "Controller.update: o and u C-contiguous (B, 4)");
        goto done;
    }
    if (ctl_update(self, ao.p, ao5.p, au.p) == 0) ret = Py_NewRef(Py_None);
done:
    if (ao.held) PyBuffer_Release(&ao.view);
    if (ao5.held) PyBuffer_Release(&ao5.view);
    if (au.held) PyBuffer_Release(&au.view);
    return ret;
}

static PyMethodDef ctl_methods[] = {
    {"update", (PyCFunction)ctl_py_update, METH_VARARGS,
     "update(o, o5, u): one control sample, commands into u (see VectorSlipController)."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject CtlType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_slipmj_rigbatch.Controller",
    .tp_basicsize = sizeof(Ctl),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The paper's fuzzy controller over a batch (slipmj.engine.batch_control).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)ctl_init,
    .tp_dealloc = (destructor)ctl_dealloc,
    .tp_methods = ctl_methods,
};

#define E4(name) (self->a[name].p)

/* after step k1 (BatchRun.run's tail of a step): the energy fold at record samples, and for
   the simulations marked in ev_mask at kend (a friction event next step: the single run's
   advance() ends there); the controller's sample; the record. Without set_records() only the
   sample, and only before kend (the caller does the rest at kend). */
static int finish(Loop *self, long k1, long kend, long n_total, long ctl_every, int ev_at_end)
{
    const int ctl = self->sample != Py_None;
    Ctl *cc = Py_IS_TYPE(self->sample, &CtlType) ? (Ctl *)self->sample : NULL;
    double *o = self->a[A_O].p, *o5 = self->a[A_O5].p, *u = self->a[A_U].p;
    if (!self->has_rec) {
        if (ctl && k1 < kend && k1 % ctl_every == 0 && k1 < n_total)
            if (cc != NULL ? ctl_update(cc, o, o5, u) : call0(self->sample)) return -1;
        return 0;
    }
    const Py_ssize_t nb = self->nb;
    const double *alive = self->a[A_ALIVE].p;
    const int boundary = k1 % self->rec_every == 0 || k1 == n_total;
    const int ev = ev_at_end && k1 == kend;
    if (boundary || ev) {
        double *energy = self->rec[2].p, *acc = self->a[A_ACC].p, *cstart = self->rec[3].p;
        const double *evm = self->rec[4].p, hh = 0.5 * self->h;
        for (Py_ssize_t b = 0; b < nb; b++) {
            if (alive[b] == 0.0 || (!boundary && evm[b] == 0.0)) continue;
            for (int i = 0; i < 3; i++) energy[3 * b + i] += hh * acc[3 * b + i], acc[3 * b + i] = 0.0;
            cstart[b] = (double)k1;
        }
    }
    if (ctl && k1 % ctl_every == 0 && k1 < n_total)
        if (cc != NULL ? ctl_update(cc, o, o5, u) : call0(self->sample)) return -1;
    if (!boundary) return 0;
    /* BatchRun._record: t, omega_wheel, omega_rail, creepage, force, load, torque */
    const Arr *sens = &self->a[A_SENS];
    const double *x = self->a[A_X].p, *P = self->a[A_PP].p, *E = self->a[A_E].p;
    const double *t = self->a[A_T].p;
    double *nrows = self->rec[1].p;
    for (Py_ssize_t b = 0; b < nb; b++) {
        if (alive[b] == 0.0) continue;
        const Py_ssize_t row = (Py_ssize_t)nrows[b];
        if (row >= self->n_rec) {
            PyErr_SetString(PyExc_IndexError, "more records than the rows hold");
            return -1;
        }
        double *out = self->rec[0].p + b * self->rec[0].row + row * self->width;
        const double *sr = sens->p + b * sens->row;
        out[0] = (double)k1 * self->h;
        for (int i = 0; i < 4; i++) {
            const int j = 4 * (int)b + i;
            const double v = fabs(P[j]);
            out[1 + i] = o[j];
            out[6 + i] = x[j] / (v > self->vmin ? v : self->vmin);
            out[10 + i] = E[j];
            out[14 + i] = sr[self->sadr[i]];
            out[18 + i] = t[j];
        }
        out[5] = o5[b];
        nrows[b] = row + 1.0;
    }
    if (self->has_tele && cc != NULL) { /* BatchRun._record_tele: the controller's state */
        const double *src[6] = {cc->a[C_CREEP].p, cc->a[C_ERR].p, cc->a[C_RATE].p,
                                cc->a[C_TORQUE].p, cc->a[C_TRATE].p, cc->a[C_DRIVER].p};
        for (Py_ssize_t n = 0; n < cc->n; n++) {
            const Py_ssize_t b = cc->sims[n];
            if (alive[b] == 0.0) continue;
            double *out = self->rec[5].p + b * self->rec[5].row + ((Py_ssize_t)nrows[b] - 1) * 24;
            for (int f = 0; f < 6; f++)
                for (int i = 0; i < 4; i++) out[4 * f + i] = src[f][4 * n + i];
        }
    }
    return 0;
}

/* set_records(rows, n_rows, energy, chunk_start, ev_mask, telemetry or None, rec_every,
   width, min_rolling_speed): from now on run() folds, samples and records itself */
static PyObject *loop_set_records(Loop *self, PyObject *args)
{
    PyObject *o[6];
    long width;
    if (self->has_rec) {
        PyErr_SetString(PyExc_RuntimeError, "set_records is called once");
        return NULL;
    }
    if (!PyArg_ParseTuple(args, "OOOOOOlld", &o[0], &o[1], &o[2], &o[3], &o[4], &o[5],
                          &self->rec_every, &width, &self->vmin))
        return NULL;
    const char *names[6] = {"rows", "n_rows", "energy", "chunk_start", "ev_mask", "telemetry"};
    const Py_ssize_t cols[6] = {1, 1, 3, 1, 1, 24};
    for (int i = 0; i < 6; i++) {
        if (i == 5 && o[i] == Py_None) continue;
        if (get_arr(o[i], &self->rec[i], self->nb, cols[i], 1, names[i]) < 0) return NULL;
    }
    if (width < 22 || self->rec_every < 1 || self->rec[0].view.ndim != 2 ||
        self->rec[0].view.shape[1] % width ||
        (o[5] != Py_None && self->rec[5].view.shape[1] != self->rec[0].view.shape[1] / width * 24)) {
        PyErr_SetString(PyExc_ValueError, "rows: (B, n_rec * width), telemetry (B, n_rec * 24)");
        return NULL;
    }
    self->width = width;
    self->n_rec = self->rec[0].view.shape[1] / width;
    self->has_tele = o[5] != Py_None;
    self->has_rec = 1;
    Py_RETURN_NONE;
}

/* finish(k1, kend, n_total, ctl_every, ev_at_end): finish() after an early return */
static PyObject *loop_finish(Loop *self, PyObject *args)
{
    long k1, kend, n_total, ctl_every;
    int ev_at_end;
    if (!PyArg_ParseTuple(args, "llllp", &k1, &kend, &n_total, &ctl_every, &ev_at_end)) return NULL;
    if (finish(self, k1, kend, n_total, ctl_every, ev_at_end) < 0) return NULL;
    Py_RETURN_NONE;
}

/* run(k, kend, n_total, ctl_every[, ev_at_end]) -> k1: steps k .. kend-1 (BatchRun.run's
   loop body without its friction events, which stay with the caller, as does a diverged
   simulation's bookkeeping: run returns early, at the step k1 after which an alive simulation
   diverged (marked in 'bad'), before finish(k1); the caller calls finish() then). */
static PyObject *loop_run(Loop *self, PyObject *args)
{
    long k, kend, n_total, ctl_every;
    int ev_at_end = 0;
    if (!PyArg_ParseTuple(args, "llll|p", &k, &kend, &n_total, &ctl_every, &ev_at_end)) return NULL;
    const Py_ssize_t nb = self->nb;
    const double h = self->h;
    const int *wd = self->wd, *mo = self->motors, *sa = self->sadr, kr = self->kr;
    Arr *qpos = &self->a[A_QPOS], *qvel = &self->a[A_QVEL], *qfrc = &self->a[A_QFRC];
    Arr *ctrl = &self->a[A_CTRL], *sens = &self->a[A_SENS], *lastq = &self->a[A_LASTQ];
    double *r = E4(A_R), *q = E4(A_Q), *iw = E4(A_IW), *bw = E4(A_BW), *ha = E4(A_HA);
    double *hb = E4(A_HB), *tol = E4(A_TOL), *trat = E4(A_TRATED), *prat = E4(A_PRATED);
    double *wmax = E4(A_WMAX), *mu = E4(A_MU), *ir = E4(A_IR), *br = E4(A_BR);
    double *o = E4(A_O), *u = E4(A_U), *t = E4(A_T), *w = E4(A_W), *V = E4(A_V), *N = E4(A_N);
    double *F = E4(A_F), *D = E4(A_D), *G = E4(A_G), *p = E4(A_P), *x = E4(A_X), *P = E4(A_PP);
    double *E = E4(A_E), *H = E4(A_H), *o5 = E4(A_O5), *p5 = E4(A_P5);
    unsigned char *hits = self->hit;
    double *acc = E4(A_ACC), *cache = E4(A_CACHE), *alive = E4(A_ALIVE), *bad = E4(A_BAD);
    for (; k < kend; k++) {
        /* loads, rolling and slip speeds; the single run's cache test */
        int all_hit = 1;
        for (Py_ssize_t b = 0; b < nb; b++) {
            const double *sr = sens->p + b * sens->row;
            double *ob = o + 4 * b;
            for (int i = 0; i < 4; i++) {
                const int j = 4 * b + i;
                N[j] = sr[sa[i]];
                V[j] = q[j] * o5[b];
                w[j] = r[j] * ob[i] - V[j];
            }
            /* the previous step's predicted slips are x, its rail speed p5 (the cache) */
            const double *xb = x + 4 * b;
            int hit = (fabs(w[4 * b] - xb[0]) + fabs(w[4 * b + 1] - xb[1]) +
                           fabs(w[4 * b + 2] - xb[2]) + fabs(w[4 * b + 3] - xb[3]) <=
                       4e-12) &&
                      cache[b] != 0.0;
            hit = hit && fabs(o5[b] - p5[b]) <= 1e-12 * (1.0 + fabs(o5[b]));
            hits[b] = (unsigned char)hit;
            if (!hit) all_hit = 0;
        }
        if (!all_hit) {
            if (call_law(self, 0, &self->a[A_F], &self->a[A_D], hits) < 0)
                return NULL;
        }
        for (Py_ssize_t b = 0; b < nb; b++) {
            double *ob = o + 4 * b, *ub = u + 4 * b, *tb = t + 4 * b;
            if (hits[b]) /* F, D: the cached end-of-step law values */
                for (int i = 0; i < 4; i++) F[4 * b + i] = E[4 * b + i], D[4 * b + i] = H[4 * b + i];
            if (self->limited) {
                /* BatchRun._limit (MotorEnvelope.limit over arrays, the same comparisons) */
                for (int i = 0; i < 4; i++) {
                    const int j = 4 * b + i;
                    const double wa = fabs(ob[i]);
                    const double tmax = wa * trat[j] > prat[j] ? prat[j] / wa : trat[j];
                    double out = ub[i] > tmax ? tmax : (ub[i] < -tmax ? -tmax : ub[i]);
                    tb[i] = wa >= wmax[j] ? 0.0 : out;
                }
            } else {
                for (int i = 0; i < 4; i++) tb[i] = ub[i];
            }
            double *cr = ctrl->p + b * ctrl->row;
            for (int i = 0; i < 4; i++) cr[mo[i]] = tb[i];
            /* BatchRun._solve: the linearly-implicit solve (Sherman-Morrison), the prediction */
            const double g5 = -br[b] * o5[b] * ir[b];
            double g[4], y[4], z[4];
            for (int i = 0; i < 4; i++) {
                const int j = 4 * b + i;
                g[i] = (tb[i] - bw[j] * ob[i]) * iw[j];
                const double c = -0.5 / ha[j];
                const double d = c > D[j] ? c : D[j]; /* np.maximum(D, c), D not NaN */
                const double lv = 1.0 + d * ha[j];
                y[i] = (F[j] + h * d * (r[j] * g[i] - q[j] * g5)) / lv;
                z[i] = d * hb[j] / lv;
            }
            const double *qb = q + 4 * b;
            const double f = (qb[0] * y[0] + qb[1] * y[1] + qb[2] * y[2] + qb[3] * y[3]) /
                             (1.0 + qb[0] * z[0] + qb[1] * z[1] + qb[2] * z[2] + qb[3] * z[3]);
            double *Gb = G + 4 * b;
            for (int i = 0; i < 4; i++) Gb[i] = y[i] - z[i] * f;
            p5[b] = o5[b] + h * g5 +
                    (qb[0] * Gb[0] + qb[1] * Gb[1] + qb[2] * Gb[2] + qb[3] * Gb[3]) * h * ir[b];
            for (int i = 0; i < 4; i++) {
                const int j = 4 * b + i;
                p[j] = ob[i] + h * (g[i] - r[j] * Gb[i] * iw[j]);
                P[j] = q[j] * p5[b];
                x[j] = r[j] * p[j] - P[j];
            }
        }
        /* the law at the predicted end of the step (the next step's F, D) */
        if (call_law(self, 1, &self->a[A_E], &self->a[A_H], NULL) < 0)
            return NULL;
        for (Py_ssize_t b = 0; b < nb; b++) {
            int over = 0;
            for (int i = 0; i < 4; i++) {
                const int j = 4 * b + i;
                if (fabs(E[j] - G[j]) > tol[j] * mu[j] * N[j]) over = 1;
            }
            if (over) { /* crossed the adhesion peak: that simulation's backward-Euler step */
                PyObject *bo = PyLong_FromSsize_t(b);
                if (bo == NULL) return NULL;
                PyObject *res = PyObject_CallOneArg(self->redo, bo);
                Py_DECREF(bo);
                if (res == NULL) return NULL;
                Py_DECREF(res);
            }
            double *fr = qfrc->p + b * qfrc->row;
            const double *Gb = G + 4 * b, *qb = q + 4 * b;
            for (int i = 0; i < 4; i++) fr[wd[i]] = -r[4 * b + i] * Gb[i];
            fr[kr] = qb[0] * Gb[0] + qb[1] * Gb[1] + qb[2] * Gb[2] + qb[3] * Gb[3];
            if (alive[b] != 0.0) {
                const double *src = qpos->p + b * qpos->row;
                double *dst = lastq->p + b * lastq->row;
                for (Py_ssize_t i = 0; i < self->nq; i++) dst[i] = src[i];
            }
        }
        if (call0(self->step) < 0) return NULL;
        int new_bad = 0;
        for (Py_ssize_t b = 0; b < nb; b++) {
            const double *pb = p + 4 * b, *ob = o + 4 * b, *tb = t + 4 * b;
            const double *Gb = G + 4 * b, *wb = w + 4 * b, *xb = x + 4 * b, *bwb = bw + 4 * b;
            const double s = pb[0] + pb[1] + pb[2] + pb[3] + p5[b];
            /* energy over the step, trapezoidal (RigPlant.advance's sums, in its order) */
            double *ab = acc + 3 * b;
            ab[0] += tb[0] * (ob[0] + pb[0]) + tb[1] * (ob[1] + pb[1]) + tb[2] * (ob[2] + pb[2]) +
                     tb[3] * (ob[3] + pb[3]);
            ab[1] += Gb[0] * (wb[0] + xb[0]) + Gb[1] * (wb[1] + xb[1]) + Gb[2] * (wb[2] + xb[2]) +
                     Gb[3] * (wb[3] + xb[3]);
            ab[2] += br[b] * p5[b] * (o5[b] + p5[b]) + bwb[0] * pb[0] * (ob[0] + pb[0]) +
                     bwb[1] * pb[1] * (ob[1] + pb[1]) + bwb[2] * pb[2] * (ob[2] + pb[2]) +
                     bwb[3] * pb[3] * (ob[3] + pb[3]);
            cache[b] = 1.0; /* the cache: the predicted state x, p5, valid from now on */
            const double *vr = qvel->p + b * qvel->row;
            double *obw = o + 4 * b;
            for (int i = 0; i < 4; i++) obw[i] = vr[wd[i]];
            o5[b] = vr[kr];
            if (!(-1e9 < s && s < 1e9) && alive[b] != 0.0) bad[b] = 1.0, new_bad = 1;
        }
        const long k1 = k + 1;
        if (new_bad) return PyLong_FromLong(k1);
        if (finish(self, k1, kend, n_total, ctl_every, ev_at_end) < 0) return NULL;
    }
    return PyLong_FromLong(k);
}

/* sample(): the Controller's update now (the caller's samples at chunk ends) */
static PyObject *loop_sample(Loop *self, PyObject *unused)
{
    if (!Py_IS_TYPE(self->sample, &CtlType)) {
        PyErr_SetString(PyExc_TypeError, "no native controller");
        return NULL;
    }
    if (ctl_update((Ctl *)self->sample, self->a[A_O].p, self->a[A_O5].p, self->a[A_U].p) < 0)
        return NULL;
    Py_RETURN_NONE;
}

static PyMethodDef loop_methods[] = {
    {"sample", (PyCFunction)loop_sample, METH_NOARGS, "The native controller's update."},
    {"set_records", (PyCFunction)loop_set_records, METH_VARARGS,
     "Record samples and energy folds in the kernel from now on."},
    {"finish", (PyCFunction)loop_finish, METH_VARARGS, "A step's tail after an early return."},
    {"run", (PyCFunction)loop_run, METH_VARARGS,
     "run(k, kend, n_total, ctl_every) -> k1: steps k..kend-1 of every simulation."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject LoopType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_slipmj_rigbatch.Loop",
    .tp_basicsize = sizeof(Loop),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The rig batch's step loop over B x 4 contacts (slipmj.engine.batch_loop).",
    .tp_new = PyType_GenericNew,
    .tp_init = (initproc)loop_init,
    .tp_dealloc = (destructor)loop_dealloc,
    .tp_methods = loop_methods,
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_slipmj_rigbatch", NULL, -1, NULL};

PyMODINIT_FUNC PyInit__slipmj_rigbatch(void)
{
    if (PyType_Ready(&LoopType) < 0 || PyType_Ready(&CtlType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL) return NULL;
    Py_INCREF(&LoopType);
    if (PyModule_AddObject(m, "Loop", (PyObject *)&LoopType) < 0) {
        Py_DECREF(&LoopType);
        Py_DECREF(m);
        return NULL;
    }
    Py_INCREF(&CtlType);
    if (PyModule_AddObject(m, "Controller", (PyObject *)&CtlType) < 0) {
        Py_DECREF(&CtlType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
