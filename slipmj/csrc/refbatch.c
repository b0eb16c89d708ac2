/* The reference batch's step loop (slipmj/reference/batch.py: ReferenceBatch.run, and
   batch_step.py: ros2_step) in C doubles over all B runs: per step the motor envelope, the
   ROS2 step, the acceptance test, the energy sums and the divergence test, element by
   element with the operations of the scalar plant (ReferencePlant._ros2 / _step) in their
   order, so each run keeps its single run's bits (tests/test_batch_reference.py,
   tests/test_native_ref*.py).

   The seams stay Python: the creep law through its vectorised form, called twice per step
   over the (B, 4) arrays as ros2_step calls it; the controller every control sample (a
   Python callable that updates the command array); the rare half steps (a run whose step
   crossed the adhesion peak) by that run's own plant, through the batch's _halve. All state
   lives in the batch's numpy arrays (read and written through the buffer protocol, no numpy
   headers), so the Python code around the loop (events, records, divergence) sees it as
   before. The loop returns to Python at each record boundary / event step and at a new
   divergence. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>
#include <string.h>

/* the arrays, in the order batch.py passes them */
enum {
    A_R, A_Q, A_J, A_G, A_GHR, A_LOADS, A_MU, /* (B, 4) constants (mu changed by events) */
    A_JEQ, A_C, A_HJ,                         /* (B,) */
    A_TRATED, A_PRATED, A_WMAX,               /* (B, 4) the envelope */
    A_U, A_TQ, A_O, A_O5,                     /* commands, delivered torque, speeds */
    A_F, A_D, A_W, A_V,                       /* the law's state at the step's start */
    A_NEW, A_NEW5, A_F1, A_D1, A_W1, A_V1,    /* the step's end (the redo writes here) */
    A_EM, A_EC, A_EB, A_ENERGY,               /* this step's energy terms; totals (B, 3) */
    A_ALIVE,                                  /* (B,) uint8 */
    A_SW, A_SV,                               /* scratch (B, 4): the law's arguments */
    A_COUNT
};

typedef struct {
    Py_buffer buf[A_COUNT];
    int held[A_COUNT];
    double *p[A_COUNT];
} Arrays;

static void release(Arrays *a) {
    for (int i = 0; i < A_COUNT; i++)
        if (a->held[i]) PyBuffer_Release(&a->buf[i]);
}

static int take(Arrays *a, PyObject *seq, Py_ssize_t nb) {
    memset(a->held, 0, sizeof(a->held));
    if (!PyTuple_Check(seq) || PyTuple_GET_SIZE(seq) != A_COUNT) {
        PyErr_Format(PyExc_TypeError, "refbatch: %d arrays expected", A_COUNT);
        return -1;
    }
    for (int i = 0; i < A_COUNT; i++) {
        PyObject *x = PyTuple_GET_ITEM(seq, i);
        int writable = i >= A_MU;
        if (PyObject_GetBuffer(x, &a->buf[i],
                               PyBUF_C_CONTIGUOUS | PyBUF_FORMAT | (writable ? PyBUF_WRITABLE : 0)) < 0)
            return -1;
        a->held[i] = 1;
        Py_buffer *b = &a->buf[i];
        Py_ssize_t want = (i == A_JEQ || i == A_C || i == A_HJ || i == A_O5 || i == A_NEW5 ||
                           i == A_EM || i == A_EC || i == A_EB || i == A_ALIVE)
                              ? nb
                              : (i == A_ENERGY ? 3 * nb : 4 * nb);
        int isbool = i == A_ALIVE;
        const char *fmt = b->format ? b->format : "B";
        int fmt_ok = isbool ? (b->itemsize == 1 && (fmt[0] == '?' || fmt[0] == 'B'))
                            : (b->itemsize == 8 && (fmt[0] == 'd' || (fmt[0] == '<' && fmt[1] == 'd') ||
                                                    (fmt[0] == '=' && fmt[1] == 'd')));
        if (!fmt_ok || b->len != want * b->itemsize) {
            PyErr_Format(PyExc_ValueError, "refbatch: array %d has the wrong type or size", i);
            return -1;
        }
        a->p[i] = (double *)b->buf;
    }
    return 0;
}

/* the doubles of a (B, 4) float64 array returned by the law, copied into out */
static int copy_result(PyObject *x, double *out, Py_ssize_t n, PyObject *contiguous) {
    Py_buffer b;
    PyObject *y = NULL;
    if (PyObject_GetBuffer(x, &b, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
        /* a strided or non-float result: np.ascontiguousarray(x, float) first */
        PyErr_Clear();
        y = PyObject_CallOneArg(contiguous, x);
        if (y == NULL) return -1;
        if (PyObject_GetBuffer(y, &b, PyBUF_C_CONTIGUOUS | PyBUF_FORMAT) < 0) {
            Py_DECREF(y);
            return -1;
        }
    }
    int rc = 0;
    if (b.itemsize != 8 || b.format == NULL || strchr(b.format, 'd') == NULL ||
        b.len != n * 8) {
        PyErr_SetString(PyExc_ValueError, "refbatch: the vectorised law must return (B, 4) floats");
        rc = -1;
    } else {
        memcpy(out, b.buf, n * 8);
    }
    PyBuffer_Release(&b);
    Py_XDECREF(y);
    return rc;
}

/* law.vectorized(W, V, loads, mu, contacts): F (and D when D is not NULL) */
static int call_law(PyObject *law, PyObject *const *largs, double *F, double *D, Py_ssize_t n,
                    PyObject *contiguous) {
    PyObject *res = PyObject_Vectorcall(law, largs, 5, NULL);
    if (res == NULL) return -1;
    int rc = -1;
    PyObject *fast = PySequence_Fast(res, "the vectorised law returns (F, dF/dw)");
    Py_DECREF(res);
    if (fast == NULL) return -1;
    if (D == NULL) {
        if (PySequence_Fast_GET_SIZE(fast) < 1)
            PyErr_SetString(PyExc_IndexError, "tuple index out of range");
        else
            rc = copy_result(PySequence_Fast_GET_ITEM(fast, 0), F, n, contiguous);
    } else if (PySequence_Fast_GET_SIZE(fast) != 2) {
        PyErr_SetString(PyExc_ValueError, "the vectorised law returns (F, dF/dw)");
    } else {
        rc = copy_result(PySequence_Fast_GET_ITEM(fast, 0), F, n, contiguous);
        if (rc == 0) rc = copy_result(PySequence_Fast_GET_ITEM(fast, 1), D, n, contiguous);
    }
    Py_DECREF(fast);
    return rc;
}

/* steps(arrays, scalars, callables, n0, n_stop) -> (n1, diverged)
   scalars: (nb, h, tol, min_rolling_speed, limited, ctl_every, n_total)
   callables: (law.vectorized, law_args (W, V, loads, mu, contacts), control or None,
               halve(b), np.ascontiguousarray)
   Steps n = n0, n0 + 1, ... and returns after the step that reaches n_stop, or after the
   first step at whose end a live run is not finite (n1 = that step + 1, diverged True);
   in between, the controller is called at every control sample (not at the returned step:
   the caller's loop does that one after its own bookkeeping, as before). */
static PyObject *steps(PyObject *self, PyObject *const *args, Py_ssize_t nargs) {
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "steps takes 5 arguments");
        return NULL;
    }
    Py_ssize_t nb;
    double h, tol, min_v;
    int limited;
    long long ctl_every, n_total;
    if (!PyArg_ParseTuple(args[1], "nddd" "pLL", &nb, &h, &tol, &min_v, &limited, &ctl_every,
                          &n_total))
        return NULL;
    PyObject *law, *largs_t, *control, *halve, *contiguous;
    if (!PyArg_ParseTuple(args[2], "OOOOO", &law, &largs_t, &control, &halve, &contiguous))
        return NULL;
    if (!PyTuple_Check(largs_t) || PyTuple_GET_SIZE(largs_t) != 5) {
        PyErr_SetString(PyExc_TypeError, "law_args: a 5-tuple");
        return NULL;
    }
    PyObject *const *largs = &PyTuple_GET_ITEM(largs_t, 0);
    long long n0 = PyLong_AsLongLong(args[3]);
    if (n0 == -1 && PyErr_Occurred()) return NULL;
    long long n_stop = PyLong_AsLongLong(args[4]);
    if (n_stop == -1 && PyErr_Occurred()) return NULL;

    Arrays A;
    if (take(&A, args[0], nb) < 0) {
        release(&A);
        return NULL;
    }
    double **P = A.p;
    const double *r = P[A_R], *q = P[A_Q], *j = P[A_J], *g = P[A_G], *ghr = P[A_GHR];
    const double *loads = P[A_LOADS], *mu = P[A_MU], *jeq = P[A_JEQ], *cd = P[A_C];
    const double *hjv = P[A_HJ], *trated = P[A_TRATED], *prated = P[A_PRATED];
    const double *wmax = P[A_WMAX];
    double *u = P[A_U], *tq = P[A_TQ], *o = P[A_O], *o5 = P[A_O5];
    double *f = P[A_F], *d = P[A_D], *w = P[A_W], *v = P[A_V];
    double *nw = P[A_NEW], *nw5 = P[A_NEW5], *F1 = P[A_F1], *D1 = P[A_D1], *W1 = P[A_W1];
    double *V1 = P[A_V1], *em = P[A_EM], *ec = P[A_EC], *eb = P[A_EB], *energy = P[A_ENERGY];
    unsigned char *alive = (unsigned char *)A.buf[A_ALIVE].buf;
    double *SW = P[A_SW], *SV = P[A_SV];
    const Py_ssize_t n4 = 4 * nb;
    /* per-step scratch */
    double *scratch = PyMem_Malloc(sizeof(double) * (size_t)n4 * 9 + sizeof(double) * nb * 3 + 1);
    unsigned char *lin = PyMem_Malloc((size_t)nb + 1);
    if (scratch == NULL || lin == NULL) {
        PyMem_Free(scratch);
        PyMem_Free(lin);
        release(&A);
        return PyErr_NoMemory();
    }
    double *E = scratch, *DD = E + n4, *CC = DD + n4, *UU = CC + n4, *K1 = UU + n4;
    double *FS = K1 + n4, *SC = FS + n4, *X = SC + n4, *AA = X + n4;
    double *DEN = AA + n4, *K5 = DEN + nb, *S5 = K5 + nb;
    const double hh = 0.5 * h;
    PyObject *result = NULL;
    long long n = n0;
    int diverged = 0;

    for (;;) {
        /* the motor envelope (MotorEnvelope.limit, as ReferenceBatch._limit writes it) */
        for (Py_ssize_t i = 0; i < n4; i++) {
            if (limited) {
                double wa = fabs(o[i]);
                double tmax = wa * trated[i] > prated[i] ? prated[i] / wa : trated[i];
                double out = u[i] > tmax ? tmax : (u[i] < -tmax ? -tmax : u[i]);
                tq[i] = wa >= wmax[i] ? 0.0 : out;
            } else {
                tq[i] = u[i];
            }
        }
        /* ros2_step: stage 1 */
        for (Py_ssize_t b = 0; b < nb; b++) {
            const Py_ssize_t k = 4 * b;
            double p[4], qp, corner, ucc, ua, a5;
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                E[m] = fabs(v[m]) > min_v ? -w[m] / v[m] : 0.0;
                X[m] = d[m] * g[m] > -0.5 ? d[m] : -0.5 / g[m];
                DD[m] = 1.0 + g[m] * X[m];
                p[i] = q[m] * X[m] * (E[m] - 1.0);
                CC[m] = ghr[m] * p[i] / j[m];
            }
            qp = cd[b];
            for (int i = 0; i < 4; i++) qp = qp - q[k + i] * p[i];
            corner = 1.0 + hjv[b] * qp;
            ucc = corner;
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                double bb = -hjv[b] * q[m] * r[m] * X[m];
                UU[m] = bb / DD[m];
                ucc = ucc - UU[m] * CC[m];
            }
            DEN[b] = ucc;
            for (int i = 0; i < 4; i++) AA[k + i] = (tq[k + i] - r[k + i] * f[k + i]) / j[k + i];
            a5 = (q[k] * f[k] + q[k + 1] * f[k + 1] + q[k + 2] * f[k + 2] + q[k + 3] * f[k + 3] -
                  cd[b] * o5[b]) /
                 jeq[b];
            ua = a5;
            for (int i = 0; i < 4; i++) ua = ua - UU[k + i] * AA[k + i];
            K5[b] = ua / DEN[b];
            for (int i = 0; i < 4; i++) K1[k + i] = (AA[k + i] - CC[k + i] * K5[b]) / DD[k + i];
            /* stage 2 at y + h k1 */
            S5[b] = o5[b] + h * K5[b];
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                double s = o[m] + h * K1[m];
                SV[m] = q[m] * S5[b];
                SW[m] = r[m] * s - SV[m];
            }
        }
        if (call_law(law, largs, FS, NULL, n4, contiguous) < 0) goto done;
        for (Py_ssize_t b = 0; b < nb; b++) {
            const Py_ssize_t k = 4 * b;
            int ok = 1;
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                SC[m] = tol * mu[m] * loads[m];
                ok &= fabs(FS[m] - f[m] - d[m] * (SW[m] - w[m] + E[m] * (SV[m] - v[m]))) <= SC[m];
            }
            lin[b] = (unsigned char)ok;
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                AA[m] = (tq[m] - r[m] * FS[m]) / j[m] - 2.0 * K1[m];
            }
            double a5 = (q[k] * FS[k] + q[k + 1] * FS[k + 1] + q[k + 2] * FS[k + 2] +
                         q[k + 3] * FS[k + 3] - cd[b] * S5[b]) /
                            jeq[b] -
                        2.0 * K5[b];
            double ua = a5;
            for (int i = 0; i < 4; i++) ua = ua - UU[k + i] * AA[k + i];
            double l5 = ua / DEN[b];
            nw5[b] = o5[b] + hh * (3.0 * K5[b] + l5);
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                nw[m] = o[m] + hh * (3.0 * K1[m] + (AA[m] - CC[m] * l5) / DD[m]);
                SV[m] = q[m] * nw5[b];
                SW[m] = r[m] * nw[m] - SV[m];
            }
        }
        /* the law at the end (the next step's start) */
        if (call_law(law, largs, F1, D1, n4, contiguous) < 0) goto done;
        memcpy(W1, SW, sizeof(double) * n4);
        memcpy(V1, SV, sizeof(double) * n4);
        int all_lin = 1;
        for (Py_ssize_t b = 0; b < nb; b++) {
            const Py_ssize_t k = 4 * b;
            int ok = lin[b];
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                ok &= fabs(F1[m] - f[m] - d[m] * (W1[m] - w[m] + E[m] * (V1[m] - v[m]))) <= SC[m];
            }
            lin[b] = (unsigned char)ok;
            all_lin &= ok;
            /* energy over the step, trapezoidal (ReferencePlant._step's sums, in its order) */
            double tw[4], fw[4];
            for (int i = 0; i < 4; i++) {
                const Py_ssize_t m = k + i;
                tw[i] = tq[m] * (o[m] + nw[m]);
                fw[i] = f[m] * w[m] + F1[m] * W1[m];
            }
            em[b] = hh * (tw[0] + tw[1] + tw[2] + tw[3]);
            ec[b] = hh * (fw[0] + fw[1] + fw[2] + fw[3]);
            eb[b] = hh * cd[b] * (o5[b] * o5[b] + nw5[b] * nw5[b]);
        }
        if (!all_lin) { /* crossed the peak: that run's plant takes two half steps */
            for (Py_ssize_t b = 0; b < nb; b++) {
                if (lin[b] || !alive[b]) continue;
                PyObject *ib = PyLong_FromSsize_t(b);
                if (ib == NULL) goto done;
                PyObject *got = PyObject_CallOneArg(halve, ib);
                Py_DECREF(ib);
                if (got == NULL) goto done;
                Py_DECREF(got);
            }
        }
        int fresh_bad = 0;
        for (Py_ssize_t b = 0; b < nb; b++) {
            energy[3 * b] += em[b];
            energy[3 * b + 1] += ec[b];
            energy[3 * b + 2] += eb[b];
            const Py_ssize_t k = 4 * b;
            o5[b] = nw5[b];
            for (int i = 0; i < 4; i++) {
                o[k + i] = nw[k + i];
                f[k + i] = F1[k + i];
                d[k + i] = D1[k + i];
                w[k + i] = W1[k + i];
                v[k + i] = V1[k + i];
            }
            int bad = !(isfinite(o5[b]) && isfinite(o[k] + o[k + 1] + o[k + 2] + o[k + 3]));
            if (bad && alive[b]) fresh_bad = 1;
        }
        n += 1;
        if (fresh_bad) {
            diverged = 1;
            break;
        }
        if (n >= n_stop) break;
        if (control != Py_None && n % ctl_every == 0 && n < n_total) {
            PyObject *got = PyObject_CallNoArgs(control);
            if (got == NULL) goto done;
            Py_DECREF(got);
        }
    }
    result = Py_BuildValue("(LO)", n, diverged ? Py_True : Py_False);
done:
    PyMem_Free(scratch);
    PyMem_Free(lin);
    release(&A);
    return result;
}

static PyMethodDef methods[] = {
    {"steps", (PyCFunction)(void (*)(void))steps, METH_FASTCALL,
     "ReferenceBatch.run's steps between two stops (see slipmj/reference/batch.py)."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_slipmj_refbatch", NULL, -1, methods};

PyMODINIT_FUNC PyInit__slipmj_refbatch(void) { return PyModule_Create(&module); }
