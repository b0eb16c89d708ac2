/* The rigid rig's step loop, slipmj.engine.plant.RigPlant.advance, in C doubles.

   The same operations in the same order as the Python loop (read its docstring and its
   module's): every expression below is the Python one with its parenthesisation, compiled
   without fused multiply-add or reassociation (setup.py), so the doubles are identical;
   tests/test_native_rig.py checks that bit for bit against SLIPMJ_NATIVE=off. What stays
   Python is called back: the creep law, the controller (sampler) and the motor envelope's
   limit (PyObject_Vectorcall), step 4's backward-Euler redo (plant._backward_euler) and
   the divergence report (plant._diverged). MuJoCo is called through mj_step1 / mj_step2
   function pointers of the libmujoco the mujoco package loaded (no headers, no linking);
   the MjModel / MjData addresses and the MjData arrays' buffers are given once per plant
   (slipmj.engine.native_rig), which keeps the Python objects alive through `keep`.

   A Rig holds constants only; the plant's state (cache, energy totals, step count, commands)
   stays in the plant's attributes, read at the start of advance() and written at its end,
   so the kernel and the Python loop can take turns on one plant. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#include "rig_common.h"

typedef struct {
    PyObject_HEAD
    mj_step_fn step1, step2;
    const void *model;
    void *data;
    double *qvel, *qfrc, *ctrl, *sens;
    const char *warn;       /* MjData's warning[i].number: int at warn + i * warn_stride */
    Py_ssize_t warn_stride, nwarn;
    Py_ssize_t k[5], a[4], s[4]; /* dofs (4 wheels, rail), motors, normal-force sensors */
    double r[4], q[4], iw[4], b[4], ir, br, ha[4], hb[4]; /* structure.step_constants */
    PyObject *state_type;   /* slipmj.plant.SampleState */
    PyObject *keep;         /* what the pointers point into */
} Rig;

/* interned attribute names (module constants) */
static PyObject *s_law, *s_envelope, *s_enabled, *s_limit, *s_dt, *s_friction, *s_tolerance,
    *s_contacts, *s_cache, *s_steps, *s_time, *s_motor_work, *s_creep_dissipation,
    *s_bearing_dissipation, *s_command, *s_torque, *s_creep_force, *s_law_state,
    *s_backward_euler, *s_diverged;

static void Rig_dealloc(Rig *self)
{
    Py_XDECREF(self->state_type);
    Py_XDECREF(self->keep);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Rig(step1, step2, model, data, qvel, qfrc_applied, ctrl, sensordata, warning_number,
       warning_stride, n_warning, step_constants, (nv, nu, nsensordata), SampleState, keep) */
static PyObject *Rig_new(PyTypeObject *type, PyObject *args, PyObject *kwds)
{
    void *p1, *p2, *pm, *pd, *pv, *pf, *pc, *ps, *pw;
    Py_ssize_t stride, nwarn, nv, nu, ns;
    Py_ssize_t k[5], a[4], s[4];
    double r[4], q[4], iw[4], b[4], ir, br, ha[4], hb[4];
    PyObject *state_type, *keep;
    if (kwds != NULL && PyDict_GET_SIZE(kwds) > 0) {
        PyErr_SetString(PyExc_TypeError, "Rig() takes positional arguments only");
        return NULL;
    }
    if (!PyArg_ParseTuple(
            args,
            "O&O&O&O&O&O&O&O&O&nn"
            "((nnnnn)(nnnn)(nnnn)(dddd)(dddd)(dddd)(dddd)(dd)(dddd)(dddd))(nnn)OO:Rig",
            to_pointer, &p1, to_pointer, &p2, to_pointer, &pm, to_pointer, &pd, to_pointer,
            &pv, to_pointer, &pf, to_pointer, &pc, to_pointer, &ps, to_pointer, &pw, &stride,
            &nwarn, &k[0], &k[1], &k[2], &k[3], &k[4], &a[0], &a[1], &a[2], &a[3], &s[0],
            &s[1], &s[2], &s[3], &r[0], &r[1], &r[2], &r[3], &q[0], &q[1], &q[2], &q[3],
            &iw[0], &iw[1], &iw[2], &iw[3], &b[0], &b[1], &b[2], &b[3], &ir, &br, &ha[0],
            &ha[1], &ha[2], &ha[3], &hb[0], &hb[1], &hb[2], &hb[3], &nv, &nu, &ns,
            &state_type, &keep))
        return NULL;
    for (int i = 0; i < 5; i++)
        if (check_index(k[i], nv, "dof") < 0)
            return NULL;
    for (int i = 0; i < 4; i++)
        if (check_index(a[i], nu, "actuator") < 0 || check_index(s[i], ns, "sensor") < 0)
            return NULL;
    if (!PyType_Check(state_type) ||
        !PyType_IsSubtype((PyTypeObject *)state_type, &PyTuple_Type)) {
        PyErr_SetString(PyExc_TypeError, "SampleState must be a tuple subclass");
        return NULL;
    }
    if (nwarn < 0 || stride < (Py_ssize_t)sizeof(int)) {
        PyErr_SetString(PyExc_ValueError, "bad warning layout");
        return NULL;
    }
    Rig *self = (Rig *)type->tp_alloc(type, 0);
    if (self == NULL)
        return NULL;
    self->step1 = (mj_step_fn)p1;
    self->step2 = (mj_step_fn)p2;
    self->model = pm;
    self->data = pd;
    self->qvel = (double *)pv;
    self->qfrc = (double *)pf;
    self->ctrl = (double *)pc;
    self->sens = (double *)ps;
    self->warn = (const char *)pw;
    self->warn_stride = stride;
    self->nwarn = nwarn;
    for (int i = 0; i < 4; i++) {
        self->k[i] = k[i];
        self->a[i] = a[i];
        self->s[i] = s[i];
        self->r[i] = r[i];
        self->q[i] = q[i];
        self->iw[i] = iw[i];
        self->b[i] = b[i];
        self->ha[i] = ha[i];
        self->hb[i] = hb[i];
    }
    self->k[4] = k[4];
    self->ir = ir;
    self->br = br;
    Py_INCREF(state_type);
    self->state_type = state_type;
    Py_INCREF(keep);
    self->keep = keep;
    return (PyObject *)self;
}

/* Step 4's redo through the plant's Python (slipmj.engine.redo.backward_euler): fills
   G (4), p (5), x (4), E (4), H (4). */
static int redo(PyObject *plant, const double *o, const double *G, PyObject **t,
                const double *nd, double *Gout, double *p, double *x, double *E, double *H)
{
    PyObject *ot = float_tuple(o, 5), *gt = float_tuple(G, 4), *tt = object_seq(t, 4, 0),
             *nt = float_tuple(nd, 4), *res = NULL, *parts[5] = {NULL};
    int rc = -1;
    if (ot == NULL || gt == NULL || tt == NULL || nt == NULL)
        goto done;
    res = PyObject_CallMethodObjArgs(plant, s_backward_euler, ot, gt, tt, nt, NULL);
    if (res == NULL || unpack(res, 5, parts) < 0)
        goto done;
    if (unpack_doubles(parts[0], 4, Gout) < 0 || unpack_doubles(parts[1], 5, p) < 0 ||
        unpack_doubles(parts[2], 4, x) < 0 || unpack_doubles(parts[3], 4, E) < 0 ||
        unpack_doubles(parts[4], 4, H) < 0)
        goto done;
    rc = 0;
done:
    for (int i = 0; i < 5; i++)
        Py_XDECREF(parts[i]);
    Py_XDECREF(res);
    Py_XDECREF(ot);
    Py_XDECREF(gt);
    Py_XDECREF(tt);
    Py_XDECREF(nt);
    return rc;
}

/* Rig.advance(plant, torque, n_steps, sampler, sample_every) -> True when MuJoCo raised a
   warning during the call (the plant then reports it, as its Python loop does). */
static PyObject *Rig_advance(Rig *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "advance(plant, torque, n_steps, sampler, every)");
        return NULL;
    }
    PyObject *plant = args[0], *torque = args[1], *sampler = args[3];
    Py_ssize_t n_steps = PyNumber_AsSsize_t(args[2], PyExc_OverflowError);
    if (n_steps == -1 && PyErr_Occurred())
        return NULL;
    if (sampler == Py_None)
        sampler = NULL;

    PyObject *law = NULL, *env = NULL, *limit = NULL, *fric = NULL, *cont = NULL;
    PyObject *mu[4] = {NULL}, *c[4] = {NULL}, *u[4] = {NULL}, *t[4] = {NULL};
    PyObject *nobj[4] = {NULL}, *Vobj[4] = {NULL}, *tmp = NULL, *n_obj = NULL;
    PyObject *result = NULL;
    int err = 0, limited;
    const double *r = self->r, *q = self->q, *iw = self->iw, *b = self->b;
    const double *ha = self->ha, *hb = self->hb, ir = self->ir, br = self->br;
    const Py_ssize_t *k = self->k, *a = self->a, *s = self->s;
    double *qvel = self->qvel, *qfrc = self->qfrc, *ctrl = self->ctrl, *sens = self->sens;

    law = PyObject_GetAttr(plant, s_law);
    env = law ? PyObject_GetAttr(plant, s_envelope) : NULL;
    if (env == NULL)
        goto fail;
    tmp = PyObject_GetAttr(plant, s_dt);
    if (tmp == NULL)
        goto fail;
    const double h = as_double(tmp, &err);
    Py_CLEAR(tmp);
    if (err)
        goto fail;
    fric = PyObject_GetAttr(plant, s_friction);
    if (fric == NULL || unpack(fric, 4, mu) < 0)
        goto fail;
    tmp = PyObject_GetAttr(plant, s_tolerance);
    if (tmp == NULL)
        goto fail;
    const double tol = as_double(tmp, &err);
    Py_CLEAR(tmp);
    double mud[4], e[4];
    for (int i = 0; i < 4; i++) {
        mud[i] = as_double(mu[i], &err);
        e[i] = tol * mud[i];
    }
    if (err)
        goto fail;
    cont = PyObject_GetAttr(plant, s_contacts);
    if (cont == NULL || unpack(cont, 4, c) < 0)
        goto fail;
    {
        PyObject *items[4];
        if (unpack(torque, 4, items) < 0)
            goto fail;
        for (int i = 0; i < 4; i++) {
            if (!err) {
                u[i] = PyNumber_Float(items[i]);
                if (u[i] == NULL)
                    err = 1;
            }
            Py_DECREF(items[i]);
        }
        if (err)
            goto fail;
    }
    tmp = PyObject_GetAttr(env, s_enabled);
    if (tmp == NULL)
        goto fail;
    limited = PyObject_IsTrue(tmp);
    Py_CLEAR(tmp);
    if (limited < 0)
        goto fail;
    double td[4];
    for (int i = 0; i < 4; i++) {
        Py_INCREF(u[i]);
        t[i] = u[i];
        td[i] = PyFloat_AS_DOUBLE(u[i]);
    }
    if (!limited)
        for (int i = 0; i < 4; i++)
            ctrl[a[i]] = td[i];
    else if ((limit = PyObject_GetAttr(env, s_limit)) == NULL)
        goto fail;
    /* offset (in this call) of the next step that samples the controller */
    long long every;
    {
        PyObject *ev = PyNumber_Long(args[4]);
        if (ev == NULL)
            goto fail;
        every = PyLong_AsLongLong(ev);
        Py_DECREF(ev);
        if (every == -1 && PyErr_Occurred())
            goto fail;
        every = 1 > every ? 1 : every; /* max(1, int(sample_every)) */
    }
    tmp = PyObject_GetAttr(plant, s_steps);
    if (tmp == NULL)
        goto fail;
    const long long k0 = PyLong_AsLongLong(tmp);
    Py_CLEAR(tmp);
    if (k0 == -1 && PyErr_Occurred())
        goto fail;
    long long next_sample = sampler == NULL ? n_steps : every - (((k0 % every) + every) % every);
    /* the previous step's predicted end state and the law there (x, p5; E, H) */
    double x[4] = {0.0}, p5 = 0.0, E[4] = {0.0}, H[4] = {0.0};
    tmp = PyObject_GetAttr(plant, s_cache);
    if (tmp == NULL)
        goto fail;
    int cached = tmp != Py_None;
    if (cached && !PyArg_ParseTuple(tmp, "ddddd(dddddddd);_cache", &x[0], &x[1], &x[2], &x[3],
                                    &p5, &E[0], &H[0], &E[1], &H[1], &E[2], &H[2], &E[3],
                                    &H[3]))
        goto fail;
    Py_CLEAR(tmp);

    double e_motor = 0.0, e_creep = 0.0, e_bear = 0.0;
    double G[4] = {0.0}, P[4] = {0.0}, p[4] = {0.0};
    for (Py_ssize_t n = 0; n < n_steps; n++) {
        double o[5], nd[4], V[4], w[4], F[4], D[4];
        self->step1(self->model, self->data);
        for (int i = 0; i < 5; i++)
            o[i] = qvel[k[i]];
        if (n == next_sample) { /* a controller sample: true speeds, last delivered torques */
            next_sample += every;
            if (call_sampler(sampler, self->state_type, o, t, (double)(k0 + n) * h, u) < 0)
                goto fail;
            if (!limited) {
                for (int i = 0; i < 4; i++) {
                    Py_INCREF(u[i]);
                    replace(&t[i], u[i]);
                }
                if (write_ctrl(ctrl, a, t, td) < 0)
                    goto fail;
            }
        }
        for (int i = 0; i < 4; i++) {
            nd[i] = sens[s[i]];
            V[i] = q[i] * o[4];
        }
        for (int i = 0; i < 4; i++)
            w[i] = r[i] * o[i] - V[i];
        for (int i = 0; i < 4; i++) {
            replace(&nobj[i], PyFloat_FromDouble(nd[i]));
            if (nobj[i] == NULL)
                goto fail;
        }
        if (cached && (fabs(w[0] - x[0]) + fabs(w[1] - x[1]) + fabs(w[2] - x[2]) +
                               fabs(w[3] - x[3]) <=
                           4e-12 &&
                       fabs(o[4] - p5) <= 1e-12 * (1.0 + fabs(o[4])))) {
            for (int i = 0; i < 4; i++) {
                F[i] = E[i];
                D[i] = H[i];
            }
        } else {
            for (int i = 0; i < 4; i++) {
                replace(&Vobj[i], PyFloat_FromDouble(V[i]));
                if (Vobj[i] == NULL || call_law(law, w[i], Vobj[i], nobj[i], mu[i], c[i], &F[i],
                                                &D[i]) < 0)
                    goto fail;
            }
        }
        if (limited) {
            for (int i = 0; i < 4; i++) {
                PyObject *la[3] = {NULL, u[i], PyFloat_FromDouble(o[i])};
                if (la[2] == NULL)
                    goto fail;
                PyObject *ti =
                    PyObject_Vectorcall(limit, la + 1, 2 | PY_VECTORCALL_ARGUMENTS_OFFSET, NULL);
                Py_DECREF(la[2]);
                if (ti == NULL)
                    goto fail;
                replace(&t[i], ti);
            }
            if (write_ctrl(ctrl, a, t, td) < 0)
                goto fail;
        }
        /* accelerations without creep (motor, damping), and the free slip accelerations */
        double g[4], g5, d[4], l[4], y[4], z[4];
        for (int i = 0; i < 4; i++)
            g[i] = (td[i] - b[i] * o[i]) * iw[i];
        g5 = -br * o[4] * ir;
        /* (I + h D A) F1 = F + h D c with A = diag(alpha) + beta R R^T: Sherman-Morrison */
        for (int i = 0; i < 4; i++)
            d[i] = D[i];
        if (d[0] < 0.0 || d[1] < 0.0 || d[2] < 0.0 || d[3] < 0.0) /* falling branch */
            for (int i = 0; i < 4; i++) {
                double lo = -0.5 / ha[i];
                d[i] = lo > d[i] ? lo : d[i]; /* max(d, -0.5 / ha) */
            }
        for (int i = 0; i < 4; i++)
            if ((l[i] = 1.0 + d[i] * ha[i]) == 0.0)
                goto zero_division; /* where Python's float division raises */
        for (int i = 0; i < 4; i++)
            y[i] = (F[i] + h * d[i] * (r[i] * g[i] - q[i] * g5)) / l[i];
        for (int i = 0; i < 4; i++)
            z[i] = d[i] * hb[i] / l[i];
        double den = 1.0 + q[0] * z[0] + q[1] * z[1] + q[2] * z[2] + q[3] * z[3];
        if (den == 0.0)
            goto zero_division;
        double f = (q[0] * y[0] + q[1] * y[1] + q[2] * y[2] + q[3] * y[3]) / den;
        for (int i = 0; i < 4; i++)
            G[i] = y[i] - z[i] * f;
        /* the predicted end-of-step state, and the law there (the next step's F, D) */
        p5 = o[4] + h * g5 + (q[0] * G[0] + q[1] * G[1] + q[2] * G[2] + q[3] * G[3]) * h * ir;
        for (int i = 0; i < 4; i++)
            p[i] = o[i] + h * (g[i] - r[i] * G[i] * iw[i]);
        for (int i = 0; i < 4; i++)
            P[i] = q[i] * p5;
        for (int i = 0; i < 4; i++)
            x[i] = r[i] * p[i] - P[i];
        for (int i = 0; i < 4; i++) {
            replace(&Vobj[i], PyFloat_FromDouble(P[i]));
            if (Vobj[i] == NULL ||
                call_law(law, x[i], Vobj[i], nobj[i], mu[i], c[i], &E[i], &H[i]) < 0)
                goto fail;
        }
        if (fabs(E[0] - G[0]) > e[0] * nd[0] || fabs(E[1] - G[1]) > e[1] * nd[1] ||
            fabs(E[2] - G[2]) > e[2] * nd[2] || fabs(E[3] - G[3]) > e[3] * nd[3]) {
            double pp[5];
            if (redo(plant, o, G, t, nd, G, pp, x, E, H) < 0)
                goto fail;
            for (int i = 0; i < 4; i++)
                p[i] = pp[i];
            p5 = pp[4];
            for (int i = 0; i < 4; i++)
                P[i] = q[i] * p5;
        }
        for (int i = 0; i < 4; i++)
            qfrc[k[i]] = -r[i] * G[i];
        qfrc[k[4]] = q[0] * G[0] + q[1] * G[1] + q[2] * G[2] + q[3] * G[3];
        self->step2(self->model, self->data);
        /* energy over the step, trapezoidal in the velocities (exact for this update) */
        e_motor += td[0] * (o[0] + p[0]) + td[1] * (o[1] + p[1]) + td[2] * (o[2] + p[2]) +
                   td[3] * (o[3] + p[3]);
        e_creep += G[0] * (w[0] + x[0]) + G[1] * (w[1] + x[1]) + G[2] * (w[2] + x[2]) +
                   G[3] * (w[3] + x[3]);
        e_bear += br * p5 * (o[4] + p5) + b[0] * p[0] * (o[0] + p[0]) +
                  b[1] * p[1] * (o[1] + p[1]) + b[2] * p[2] * (o[2] + p[2]) +
                  b[3] * p[3] * (o[3] + p[3]);
        cached = 1;
        double sum = p[0] + p[1] + p[2] + p[3] + p5;
        if (!(-1e9 < sum && sum < 1e9)) {
            if (n_obj == NULL && (n_obj = PyLong_FromSsize_t(n_steps)) == NULL)
                goto fail;
            tmp = PyObject_CallMethodObjArgs(plant, s_diverged, n_obj, NULL);
            if (tmp == NULL)
                goto fail;
            Py_CLEAR(tmp);
        }
    }
    if (add_to_attr(plant, s_motor_work, PyFloat_FromDouble(0.5 * h * e_motor)) < 0 ||
        add_to_attr(plant, s_creep_dissipation, PyFloat_FromDouble(0.5 * h * e_creep)) < 0 ||
        add_to_attr(plant, s_bearing_dissipation, PyFloat_FromDouble(0.5 * h * e_bear)) < 0 ||
        add_to_attr(plant, s_steps, PyLong_FromSsize_t(n_steps)) < 0)
        goto fail;
    tmp = PyObject_GetAttr(plant, s_steps);
    if (tmp == NULL)
        goto fail;
    {
        PyObject *hf = PyFloat_FromDouble(h);
        PyObject *time = hf ? PyNumber_Multiply(tmp, hf) : NULL;
        Py_XDECREF(hf);
        Py_CLEAR(tmp);
        if (set_attr_steal(plant, s_time, time) < 0)
            goto fail;
    }
    if (set_attr_steal(plant, s_command, object_seq(u, 4, 0)) < 0)
        goto fail;
    int warned = 0;
    if (n_steps > 0) {
        double EH[8] = {E[0], H[0], E[1], H[1], E[2], H[2], E[3], H[3]};
        PyObject *eh = float_tuple(EH, 8);
        PyObject *cache = eh ? Py_BuildValue("(dddddN)", x[0], x[1], x[2], x[3], p5, eh) : NULL;
        if (set_attr_steal(plant, s_cache, cache) < 0 ||
            set_attr_steal(plant, s_torque, object_seq(t, 4, 1)) < 0 ||
            set_attr_steal(plant, s_creep_force, float_list(G, 4)) < 0)
            goto fail;
        PyObject *fl = float_list(E, 4), *xl = float_list(x, 4), *pl = float_list(P, 4);
        PyObject *ls = (fl && xl && pl) ? PyTuple_Pack(3, fl, xl, pl) : NULL;
        Py_XDECREF(fl);
        Py_XDECREF(xl);
        Py_XDECREF(pl);
        if (set_attr_steal(plant, s_law_state, ls) < 0)
            goto fail;
        for (Py_ssize_t i = 0; i < self->nwarn; i++)
            if (*(const int *)(self->warn + i * self->warn_stride) > 0)
                warned = 1;
    }
    result = PyBool_FromLong(warned);
    goto done;
zero_division:
    PyErr_SetString(PyExc_ZeroDivisionError, "float division by zero");
fail:
done:
    Py_XDECREF(tmp);
    Py_XDECREF(n_obj);
    Py_XDECREF(law);
    Py_XDECREF(env);
    Py_XDECREF(limit);
    Py_XDECREF(fric);
    Py_XDECREF(cont);
    for (int i = 0; i < 4; i++) {
        Py_XDECREF(mu[i]);
        Py_XDECREF(c[i]);
        Py_XDECREF(u[i]);
        Py_XDECREF(t[i]);
        Py_XDECREF(nobj[i]);
        Py_XDECREF(Vobj[i]);
    }
    return result;
}

static PyMethodDef Rig_methods[] = {
    {"advance", (PyCFunction)(void (*)(void))Rig_advance, METH_FASTCALL,
     "advance(plant, torque, n_steps, sampler, sample_every) -> bool: RigPlant.advance's "
     "loop; True when MuJoCo raised a warning."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject RigType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_slipmj_rig.Rig",
    .tp_basicsize = sizeof(Rig),
    .tp_dealloc = (destructor)Rig_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The rigid rig's step loop for one RigPlant (slipmj.engine.native_rig).",
    .tp_methods = Rig_methods,
    .tp_new = Rig_new,
};

static PyObject *abi(PyObject *self, PyObject *unused) { return PyLong_FromLong(1); }

static PyMethodDef methods[] = {
    {"abi", abi, METH_NOARGS, "ABI version of this kernel's Rig arguments."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_slipmj_rig", NULL, -1, methods};

#define INTERN(var, text)                                                                    \
    if ((var = PyUnicode_InternFromString(text)) == NULL)                                    \
        return NULL;

PyMODINIT_FUNC PyInit__slipmj_rig(void)
{
    INTERN(s_law, "law");
    INTERN(s_envelope, "envelope");
    INTERN(s_enabled, "enabled");
    INTERN(s_limit, "limit");
    INTERN(s_dt, "dt");
    INTERN(s_friction, "friction");
    INTERN(s_tolerance, "tolerance");
    INTERN(s_contacts, "contacts");
    INTERN(s_cache, "_cache");
    INTERN(s_steps, "steps");
    INTERN(s_time, "time");
    INTERN(s_motor_work, "motor_work");
    INTERN(s_creep_dissipation, "creep_dissipation");
    INTERN(s_bearing_dissipation, "bearing_dissipation");
    INTERN(s_command, "command");
    INTERN(s_torque, "torque");
    INTERN(s_creep_force, "creep_force");
    INTERN(s_law_state, "_law_state");
    INTERN(s_backward_euler, "_backward_euler");
    INTERN(s_diverged, "_diverged");
    if (PyType_Ready(&RigType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    Py_INCREF(&RigType);
    if (PyModule_AddObject(m, "Rig", (PyObject *)&RigType) < 0) {
        Py_DECREF(&RigType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
