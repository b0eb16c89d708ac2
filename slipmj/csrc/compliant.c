/* The compliant rig's step loop (rigid large shaft), slipmj.engine.compliant_loop.run_steps,
   in C doubles.

   The same operations in the same order as that Python loop (read its docstring and
   slipmj.engine.compliant's): every expression below is the Python one with its
   parenthesisation, compiled without fused multiply-add or reassociation (setup.py);
   tests/test_native_rig_compliant.py checks it bit for bit against SLIPMJ_NATIVE=off.
   Called back in Python: the creep law, the controller (sampler), the motor envelope's limit,
   the induction motor's steady torque, the bearing friction, the per-step preload hook, the
   backward-Euler redo (plant._backward_euler) and the divergence report (plant._diverged).
   The elastic shaft's loop (compliant_shaft.py) stays Python.

   A Compliant holds MuJoCo's pointers and the model's index layout only; every constant the
   Python loop reads from the plant (radii, inertias, the eliminated couplings' coefficients,
   which modes() changes with the step) is read from it at each call, and the state stays in
   the plant's attributes, as run_steps leaves them. */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#include <math.h>

#include "rig_common.h"

typedef struct {
    PyObject_HEAD
    mj_step_fn step1, step2;
    const void *model;
    void *data;
    double *qpos, *qvel, *qfrc, *ctrl, *sens;
    /* wheel dofs, rotor dofs, wheel qpos, rotor qpos, motors, normal-force sensors; rail dof */
    Py_ssize_t wd[4], ud[4], wq[4], uq[4], a[4], s[4], kr;
    PyObject *state_type; /* slipmj.plant.SampleState */
    PyObject *envelope_type; /* slipmj.motor.MotorEnvelope: its limit() is known */
    PyObject *keep;       /* what the pointers point into */
} Compliant;

static PyObject *s_law, *s_dt, *s_r, *s_big_r, *s_friction, *s_contacts, *s_tolerance, *s_m_w,
    *s_m_rot, *s_b_w, *s_b_rot, *s_damping_c, *s_coef_a, *s_coef_b, *s_coef_k, *s_coef_ae,
    *s_m_rail, *s_b_rail, *s_induction, *s_envelope, *s_motor_state, *s_cache,
    *s_shaft_friction, *s_pre_step, *s_steps, *s_enabled, *s_limit, *s_time_constant,
    *s_steady_torque, *s_motor_work, *s_creep_dissipation, *s_bearing_dissipation,
    *s_coupling_dissipation, *s_command, *s_torque, *s_creep_force, *s_coupling_torque,
    *s_law_state, *s_backward_euler, *s_diverged;

static void Compliant_dealloc(Compliant *self)
{
    Py_XDECREF(self->state_type);
    Py_XDECREF(self->envelope_type);
    Py_XDECREF(self->keep);
    Py_TYPE(self)->tp_free((PyObject *)self);
}

/* Compliant(step1, step2, model, data, qpos, qvel, qfrc_applied, ctrl, sensordata,
             ((wheel dofs), (rotor dofs), (wheel qpos), (rotor qpos), (motors), (sensors),
              rail dof), (nq, nv, nu, nsensordata), SampleState, MotorEnvelope, keep) */
static PyObject *Compliant_new(PyTypeObject *type, PyObject *args, PyObject *kwds)
{
    void *p1, *p2, *pm, *pd, *pq, *pv, *pf, *pc, *ps;
    Py_ssize_t wd[4], ud[4], wq[4], uq[4], a[4], s[4], kr, nq, nv, nu, ns;
    PyObject *state_type, *envelope_type, *keep;
    if (kwds != NULL && PyDict_GET_SIZE(kwds) > 0) {
        PyErr_SetString(PyExc_TypeError, "Compliant() takes positional arguments only");
        return NULL;
    }
    if (!PyArg_ParseTuple(
            args,
            "O&O&O&O&O&O&O&O&O&((nnnn)(nnnn)(nnnn)(nnnn)(nnnn)(nnnn)n)(nnnn)OOO:Compliant",
            to_pointer, &p1, to_pointer, &p2, to_pointer, &pm, to_pointer, &pd, to_pointer,
            &pq, to_pointer, &pv, to_pointer, &pf, to_pointer, &pc, to_pointer, &ps, &wd[0],
            &wd[1], &wd[2], &wd[3], &ud[0], &ud[1], &ud[2], &ud[3], &wq[0], &wq[1], &wq[2],
            &wq[3], &uq[0], &uq[1], &uq[2], &uq[3], &a[0], &a[1], &a[2], &a[3], &s[0], &s[1],
            &s[2], &s[3], &kr, &nq, &nv, &nu, &ns, &state_type, &envelope_type, &keep))
        return NULL;
    if (check_index(kr, nv, "dof") < 0)
        return NULL;
    for (int i = 0; i < 4; i++)
        if (check_index(wd[i], nv, "dof") < 0 || check_index(ud[i], nv, "dof") < 0 ||
            check_index(wq[i], nq, "qpos") < 0 || check_index(uq[i], nq, "qpos") < 0 ||
            check_index(a[i], nu, "actuator") < 0 || check_index(s[i], ns, "sensor") < 0)
            return NULL;
    if (!PyType_Check(state_type) ||
        !PyType_IsSubtype((PyTypeObject *)state_type, &PyTuple_Type)) {
        PyErr_SetString(PyExc_TypeError, "SampleState must be a tuple subclass");
        return NULL;
    }
    Compliant *self = (Compliant *)type->tp_alloc(type, 0);
    if (self == NULL)
        return NULL;
    self->step1 = (mj_step_fn)p1;
    self->step2 = (mj_step_fn)p2;
    self->model = pm;
    self->data = pd;
    self->qpos = (double *)pq;
    self->qvel = (double *)pv;
    self->qfrc = (double *)pf;
    self->ctrl = (double *)pc;
    self->sens = (double *)ps;
    for (int i = 0; i < 4; i++) {
        self->wd[i] = wd[i];
        self->ud[i] = ud[i];
        self->wq[i] = wq[i];
        self->uq[i] = uq[i];
        self->a[i] = a[i];
        self->s[i] = s[i];
    }
    self->kr = kr;
    Py_INCREF(state_type);
    self->state_type = state_type;
    Py_INCREF(envelope_type);
    self->envelope_type = envelope_type;
    Py_INCREF(keep);
    self->keep = keep;
    return (PyObject *)self;
}

/* Four doubles from the plant's attribute ``name`` (a sequence of 4 numbers). */
static int attr4(PyObject *plant, PyObject *name, double *out)
{
    PyObject *v = PyObject_GetAttr(plant, name);
    if (v == NULL)
        return -1;
    int rc = unpack_doubles(v, 4, out);
    Py_DECREF(v);
    return rc;
}

static int attr_double(PyObject *plant, PyObject *name, double *out)
{
    PyObject *v = PyObject_GetAttr(plant, name);
    if (v == NULL)
        return -1;
    int err = 0;
    *out = as_double(v, &err);
    Py_DECREF(v);
    return err ? -1 : 0;
}

/* A Python callable's float result of one float argument (fric(o5), steady_torque(u)). */
static int call1(PyObject *fn, double x, double *out)
{
    PyObject *buf[2];
    buf[1] = PyFloat_FromDouble(x);
    if (buf[1] == NULL)
        return -1;
    PyObject *res = PyObject_Vectorcall(fn, buf + 1, 1 | PY_VECTORCALL_ARGUMENTS_OFFSET, NULL);
    Py_DECREF(buf[1]);
    if (res == NULL)
        return -1;
    int err = 0;
    *out = as_double(res, &err);
    Py_DECREF(res);
    return err ? -1 : 0;
}

/* The redo through plant._backward_euler([o1..o4], o5, [ge..], [ae..], g5, [G..], [n..]) ->
   (G, p5, pw, xs, ((E, H) x 4)). */
static int redo(PyObject *plant, const double *o, double o5, const double *ge, const double *ae,
                double g5, double *G, const double *nd, double *p5, double *pw, double *xs,
                double *E, double *H)
{
    PyObject *ol = float_list(o, 4), *o5f = PyFloat_FromDouble(o5), *gel = float_list(ge, 4),
             *ael = float_list(ae, 4), *g5f = PyFloat_FromDouble(g5), *Gl = float_list(G, 4),
             *nl = float_list(nd, 4), *res = NULL, *parts[5] = {NULL}, *eh[4] = {NULL};
    int rc = -1;
    if (!ol || !o5f || !gel || !ael || !g5f || !Gl || !nl)
        goto done;
    res = PyObject_CallMethodObjArgs(plant, s_backward_euler, ol, o5f, gel, ael, g5f, Gl, nl,
                                     NULL);
    if (res == NULL || unpack(res, 5, parts) < 0)
        goto done;
    int err = 0;
    *p5 = as_double(parts[1], &err);
    if (err || unpack_doubles(parts[0], 4, G) < 0 || unpack_doubles(parts[2], 4, pw) < 0 ||
        unpack_doubles(parts[3], 4, xs) < 0 || unpack(parts[4], 4, eh) < 0)
        goto done;
    for (int i = 0; i < 4; i++) {
        double fd[2];
        if (unpack_doubles(eh[i], 2, fd) < 0)
            goto done;
        E[i] = fd[0];
        H[i] = fd[1];
    }
    rc = 0;
done:
    for (int i = 0; i < 5; i++)
        Py_XDECREF(parts[i]);
    for (int i = 0; i < 4; i++)
        Py_XDECREF(eh[i]);
    Py_XDECREF(res);
    Py_XDECREF(ol);
    Py_XDECREF(o5f);
    Py_XDECREF(gel);
    Py_XDECREF(ael);
    Py_XDECREF(g5f);
    Py_XDECREF(Gl);
    Py_XDECREF(nl);
    return rc;
}

/* Compliant.run_steps(plant, cmd, n_steps, sampler, every): compliant_loop.run_steps. */
static PyObject *Compliant_run_steps(Compliant *self, PyObject *const *args, Py_ssize_t nargs)
{
    if (nargs != 5) {
        PyErr_SetString(PyExc_TypeError, "run_steps(plant, cmd, n_steps, sampler, every)");
        return NULL;
    }
    PyObject *plant = args[0], *sampler = args[3] == Py_None ? NULL : args[3];
    Py_ssize_t n_steps = PyNumber_AsSsize_t(args[2], PyExc_OverflowError);
    if (n_steps == -1 && PyErr_Occurred())
        return NULL;
    PyObject *law = NULL, *fric_l = NULL, *cont = NULL, *mot = NULL, *env = NULL;
    PyObject *limit = NULL, *steady = NULL, *fric = NULL, *pre = NULL, *tmp = NULL;
    PyObject *mu[4] = {NULL}, *c[4] = {NULL}, *t[4] = {NULL}, *cm[4] = {NULL};
    PyObject *nobj[4] = {NULL}, *result = NULL;
    int err = 0;
    const Py_ssize_t *wd = self->wd, *ud = self->ud, *wq = self->wq, *uq = self->uq;
    const Py_ssize_t *a = self->a, *s = self->s, kr = self->kr;
    double *qpos = self->qpos, *qvel = self->qvel, *qfrc = self->qfrc, *sens = self->sens;
    double h, tol, r[4], q[4], mw[4], mr[4], bw[4], bu[4], cc[4], A[4], B[4], K[4], ae[4];
    double m_rail, br, mud[4], e[4], td[4], k_lag = 0.0;

    if ((law = PyObject_GetAttr(plant, s_law)) == NULL || attr_double(plant, s_dt, &h) < 0 ||
        attr4(plant, s_r, r) < 0 || attr4(plant, s_big_r, q) < 0)
        goto fail;
    if ((fric_l = PyObject_GetAttr(plant, s_friction)) == NULL || unpack(fric_l, 4, mu) < 0)
        goto fail;
    if ((cont = PyObject_GetAttr(plant, s_contacts)) == NULL || unpack(cont, 4, c) < 0)
        goto fail;
    if (attr_double(plant, s_tolerance, &tol) < 0)
        goto fail;
    for (int i = 0; i < 4; i++) {
        mud[i] = as_double(mu[i], &err);
        e[i] = tol * mud[i];
    }
    if (err || attr4(plant, s_m_w, mw) < 0 || attr4(plant, s_m_rot, mr) < 0 ||
        attr4(plant, s_b_w, bw) < 0 || attr4(plant, s_b_rot, bu) < 0 ||
        attr4(plant, s_damping_c, cc) < 0 || attr4(plant, s_coef_a, A) < 0 ||
        attr4(plant, s_coef_b, B) < 0 || attr4(plant, s_coef_k, K) < 0 ||
        attr4(plant, s_coef_ae, ae) < 0 || attr_double(plant, s_m_rail, &m_rail) < 0 ||
        attr_double(plant, s_b_rail, &br) < 0)
        goto fail;
    /* the loop's constant divisors: where Python's float division would raise */
    if (m_rail == 0.0)
        goto zero_division;
    for (int i = 0; i < 4; i++)
        if (mr[i] == 0.0 || mw[i] == 0.0 || r[i] == 0.0)
            goto zero_division;
    const double ir = 1.0 / m_rail;
    double hb[4];
    for (int i = 0; i < 4; i++)
        hb[i] = h * q[i] * ir;
    if ((mot = PyObject_GetAttr(plant, s_induction)) == NULL ||
        (env = PyObject_GetAttr(plant, s_envelope)) == NULL)
        goto fail;
    const int induction = mot != Py_None;
    /* MotorEnvelope.limit of a disabled envelope returns the command itself (an ideal
       torque source): the Python loop's call is then skipped, the same object held */
    int pass_through = 0;
    if (!induction && (PyObject *)Py_TYPE(env) == self->envelope_type) {
        if ((tmp = PyObject_GetAttr(env, s_enabled)) == NULL)
            goto fail;
        pass_through = PyObject_Not(tmp);
        Py_CLEAR(tmp);
        if (pass_through < 0)
            goto fail;
    }
    if (!induction && !pass_through && (limit = PyObject_GetAttr(env, s_limit)) == NULL)
        goto fail;
    if (induction) {
        double tc;
        if (attr_double(mot, s_time_constant, &tc) < 0 ||
            (steady = PyObject_GetAttr(mot, s_steady_torque)) == NULL)
            goto fail;
        if (tc == 0.0)
            goto zero_division;
        k_lag = h / tc;
    }
    if ((tmp = PyObject_GetAttr(plant, s_motor_state)) == NULL || unpack(tmp, 4, t) < 0)
        goto fail;
    Py_CLEAR(tmp);
    for (int i = 0; i < 4; i++)
        td[i] = as_double(t[i], &err);
    if (err || unpack(args[1], 4, cm) < 0)
        goto fail;
    /* the previous step's predicted end state and the law there (x, p5; E, H) */
    double x[4] = {0.0}, p5 = 0.0, E[4] = {0.0}, H[4] = {0.0};
    if ((tmp = PyObject_GetAttr(plant, s_cache)) == NULL)
        goto fail;
    int cached = tmp != Py_None;
    if (cached && !PyArg_ParseTuple(tmp, "ddddd(dddddddd);_cache", &x[0], &x[1], &x[2], &x[3],
                                    &p5, &E[0], &H[0], &E[1], &H[1], &E[2], &H[2], &E[3],
                                    &H[3]))
        goto fail;
    Py_CLEAR(tmp);
    if ((fric = PyObject_GetAttr(plant, s_shaft_friction)) == NULL ||
        (pre = PyObject_GetAttr(plant, s_pre_step)) == NULL)
        goto fail;
    long long every, k0;
    {
        PyObject *ev = PyNumber_Long(args[4]);
        if (ev == NULL)
            goto fail;
        every = PyLong_AsLongLong(ev);
        Py_DECREF(ev);
        if (every == -1 && PyErr_Occurred())
            goto fail;
        every = 1 > every ? 1 : every; /* max(1, int(every)) */
    }
    if ((tmp = PyObject_GetAttr(plant, s_steps)) == NULL)
        goto fail;
    k0 = PyLong_AsLongLong(tmp);
    Py_CLEAR(tmp);
    if (k0 == -1 && PyErr_Occurred())
        goto fail;
    long long next_sample = sampler == NULL ? n_steps : every - (((k0 % every) + every) % every);

    double e_motor = 0.0, e_creep = 0.0, e_bear = 0.0, e_damp = 0.0;
    double G[4] = {0.0}, S[4] = {0.0}, p[4] = {0.0};
    for (Py_ssize_t n = 0; n < n_steps; n++) {
        double o[5], u[4], nd[4], phi[4], w[4], F[4], D[4];
        if (pre != Py_None) {
            if ((tmp = PyObject_CallNoArgs(pre)) == NULL)
                goto fail;
            Py_CLEAR(tmp);
        }
        self->step1(self->model, self->data);
        o[4] = qvel[kr];
        for (int i = 0; i < 4; i++) {
            o[i] = qvel[wd[i]];
            u[i] = qvel[ud[i]];
            nd[i] = sens[s[i]];
            phi[i] = qpos[uq[i]] - qpos[wq[i]]; /* the twist, as run_steps' x[uq] - x[wq] */
        }
        if (n == next_sample) { /* a controller sample: encoder speeds, last delivered torques */
            next_sample += every;
            if (call_sampler(sampler, self->state_type, o, t, (double)(k0 + n) * h, cm) < 0)
                goto fail;
        }
        for (int i = 0; i < 4; i++)
            w[i] = r[i] * o[i] - q[i] * o[4];
        for (int i = 0; i < 4; i++) {
            replace(&nobj[i], PyFloat_FromDouble(nd[i]));
            if (nobj[i] == NULL)
                goto fail;
        }
        if (cached && fabs(w[0] - x[0]) + fabs(w[1] - x[1]) + fabs(w[2] - x[2]) +
                                  fabs(w[3] - x[3]) <=
                              4e-12 &&
            fabs(o[4] - p5) <= 1e-12 * (1.0 + fabs(o[4]))) {
            for (int i = 0; i < 4; i++) {
                F[i] = E[i];
                D[i] = H[i];
            }
        } else {
            for (int i = 0; i < 4; i++) {
                PyObject *V = PyFloat_FromDouble(q[i] * o[4]);
                if (V == NULL)
                    goto fail;
                int bad = call_law(law, w[i], V, nobj[i], mu[i], c[i], &F[i], &D[i]);
                Py_DECREF(V);
                if (bad < 0)
                    goto fail;
            }
        }
        if (pass_through) {
            for (int i = 0; i < 4; i++) {
                Py_INCREF(cm[i]);
                replace(&t[i], cm[i]);
            }
            for (int i = 0; i < 4; i++)
                td[i] = as_double(t[i], &err);
            if (err)
                goto fail;
        } else if (!induction) {
            for (int i = 0; i < 4; i++) {
                PyObject *la[3] = {NULL, cm[i], PyFloat_FromDouble(u[i])};
                if (la[2] == NULL)
                    goto fail;
                PyObject *ti =
                    PyObject_Vectorcall(limit, la + 1, 2 | PY_VECTORCALL_ARGUMENTS_OFFSET, NULL);
                Py_DECREF(la[2]);
                if (ti == NULL)
                    goto fail;
                replace(&t[i], ti);
            }
            for (int i = 0; i < 4; i++)
                td[i] = as_double(t[i], &err);
            if (err)
                goto fail;
        }
        double tb = 0.0; /* bearing friction torque, explicit */
        if (fric != Py_None && call1(fric, o[4], &tb) < 0)
            goto fail;
        double g5 = (tb - br * o[4]) * ir, gr[4], gw[4], sg[4], ge[4], d[4], l[4], y[4], z[4];
        for (int i = 0; i < 4; i++)
            gr[i] = (td[i] - bu[i] * u[i]) / mr[i];
        for (int i = 0; i < 4; i++)
            gw[i] = -bw[i] * o[i] / mw[i];
        for (int i = 0; i < 4; i++)
            sg[i] = A[i] * phi[i] + B[i] * (u[i] - o[i] + h * (gr[i] - gw[i]));
        for (int i = 0; i < 4; i++)
            ge[i] = gw[i] + sg[i] / mw[i];
        for (int i = 0; i < 4; i++)
            d[i] = D[i];
        if (d[0] < 0.0 || d[1] < 0.0 || d[2] < 0.0 || d[3] < 0.0) /* falling branch */
            for (int i = 0; i < 4; i++) {
                double lo = -0.5 / ae[i];
                d[i] = lo > d[i] ? lo : d[i]; /* max(d, -0.5 / ae) */
            }
        for (int i = 0; i < 4; i++)
            if ((l[i] = 1.0 + d[i] * ae[i]) == 0.0)
                goto zero_division;
        for (int i = 0; i < 4; i++)
            y[i] = (F[i] + h * d[i] * (r[i] * ge[i] - q[i] * g5)) / l[i];
        for (int i = 0; i < 4; i++)
            z[i] = d[i] * hb[i] / l[i];
        double den = 1.0 + q[0] * z[0] + q[1] * z[1] + q[2] * z[2] + q[3] * z[3];
        if (den == 0.0)
            goto zero_division;
        double f = (q[0] * y[0] + q[1] * y[1] + q[2] * y[2] + q[3] * y[3]) / den;
        for (int i = 0; i < 4; i++)
            G[i] = y[i] - z[i] * f;
        p5 = o[4] + h * g5 + (q[0] * G[0] + q[1] * G[1] + q[2] * G[2] + q[3] * G[3]) * h * ir;
        for (int i = 0; i < 4; i++)
            p[i] = o[i] + h * ge[i] - ae[i] * G[i] / r[i];
        for (int i = 0; i < 4; i++)
            x[i] = r[i] * p[i] - q[i] * p5;
        for (int i = 0; i < 4; i++) {
            PyObject *V = PyFloat_FromDouble(q[i] * p5);
            if (V == NULL)
                goto fail;
            int bad = call_law(law, x[i], V, nobj[i], mu[i], c[i], &E[i], &H[i]);
            Py_DECREF(V);
            if (bad < 0)
                goto fail;
        }
        if (fabs(E[0] - G[0]) > e[0] * nd[0] || fabs(E[1] - G[1]) > e[1] * nd[1] ||
            fabs(E[2] - G[2]) > e[2] * nd[2] || fabs(E[3] - G[3]) > e[3] * nd[3]) {
            if (redo(plant, o, o[4], ge, ae, g5, G, nd, &p5, p, x, E, H) < 0)
                goto fail;
        }
        double pu[4];
        for (int i = 0; i < 4; i++)
            S[i] = sg[i] + K[i] * G[i];
        for (int i = 0; i < 4; i++)
            pu[i] = u[i] + h * (gr[i] - S[i] / mr[i]);
        if (write_ctrl(self->ctrl, a, t, td) < 0)
            goto fail;
        for (int i = 0; i < 4; i++)
            qfrc[ud[i]] = -S[i];
        for (int i = 0; i < 4; i++)
            qfrc[wd[i]] = S[i] - r[i] * G[i];
        qfrc[kr] = q[0] * G[0] + q[1] * G[1] + q[2] * G[2] + q[3] * G[3] + tb;
        self->step2(self->model, self->data);
        e_motor += td[0] * (u[0] + pu[0]) + td[1] * (u[1] + pu[1]) + td[2] * (u[2] + pu[2]) +
                   td[3] * (u[3] + pu[3]);
        e_creep += G[0] * (w[0] + x[0]) + G[1] * (w[1] + x[1]) + G[2] * (w[2] + x[2]) +
                   G[3] * (w[3] + x[3]);
        e_bear += br * p5 * (o[4] + p5) - tb * (o[4] + p5);
        for (int i = 0; i < 4; i++)
            e_bear += bw[i] * p[i] * (o[i] + p[i]) + bu[i] * pu[i] * (u[i] + pu[i]);
        for (int i = 0; i < 4; i++)
            e_damp += cc[i] * (pu[i] - p[i]) * (u[i] - o[i] + pu[i] - p[i]);
        if (induction) {
            for (int i = 0; i < 4; i++) {
                double ts;
                if (call1(steady, u[i], &ts) < 0)
                    goto fail;
                td[i] += k_lag * (ts - td[i]);
                replace(&t[i], PyFloat_FromDouble(td[i]));
                if (t[i] == NULL)
                    goto fail;
            }
        }
        cached = 1;
        double sum = p[0] + p[1] + p[2] + p[3] + p5 + pu[0] + pu[1] + pu[2] + pu[3];
        if (!(-1e9 < sum && sum < 1e9)) {
            if ((tmp = PyObject_CallMethodNoArgs(plant, s_diverged)) == NULL)
                goto fail;
            Py_CLEAR(tmp);
        }
    }
    if (add_to_attr(plant, s_motor_work, PyFloat_FromDouble(0.5 * h * e_motor)) < 0 ||
        add_to_attr(plant, s_creep_dissipation, PyFloat_FromDouble(0.5 * h * e_creep)) < 0 ||
        add_to_attr(plant, s_bearing_dissipation,
                    PyFloat_FromDouble(0.5 * h * (e_bear + e_damp))) < 0 ||
        add_to_attr(plant, s_coupling_dissipation, PyFloat_FromDouble(0.5 * h * e_damp)) < 0 ||
        set_attr_steal(plant, s_command, object_seq(cm, 4, 0)) < 0)
        goto fail;
    if (n_steps > 0) {
        double EH[8] = {E[0], H[0], E[1], H[1], E[2], H[2], E[3], H[3]}, P[4];
        for (int i = 0; i < 4; i++)
            P[i] = q[i] * p5;
        PyObject *eh = float_tuple(EH, 8);
        PyObject *cache = eh ? Py_BuildValue("(dddddN)", x[0], x[1], x[2], x[3], p5, eh) : NULL;
        if (set_attr_steal(plant, s_cache, cache) < 0 ||
            set_attr_steal(plant, s_motor_state, object_seq(t, 4, 1)) < 0 ||
            set_attr_steal(plant, s_torque, object_seq(t, 4, 1)) < 0 ||
            set_attr_steal(plant, s_creep_force, float_list(G, 4)) < 0 ||
            set_attr_steal(plant, s_coupling_torque, float_list(S, 4)) < 0)
            goto fail;
        PyObject *fl = float_list(E, 4), *xl = float_list(x, 4), *pl = float_list(P, 4);
        PyObject *ls = (fl && xl && pl) ? PyTuple_Pack(3, fl, xl, pl) : NULL;
        Py_XDECREF(fl);
        Py_XDECREF(xl);
        Py_XDECREF(pl);
        if (set_attr_steal(plant, s_law_state, ls) < 0)
            goto fail;
    }
    Py_INCREF(Py_None);
    result = Py_None;
    goto done;
zero_division:
    PyErr_SetString(PyExc_ZeroDivisionError, "float division by zero");
fail:
done:
    Py_XDECREF(tmp);
    Py_XDECREF(law);
    Py_XDECREF(fric_l);
    Py_XDECREF(cont);
    Py_XDECREF(mot);
    Py_XDECREF(env);
    Py_XDECREF(limit);
    Py_XDECREF(steady);
    Py_XDECREF(fric);
    Py_XDECREF(pre);
    for (int i = 0; i < 4; i++) {
        Py_XDECREF(mu[i]);
        Py_XDECREF(c[i]);
        Py_XDECREF(t[i]);
        Py_XDECREF(cm[i]);
        Py_XDECREF(nobj[i]);
    }
    return result;
}

static PyMethodDef Compliant_methods[] = {
    {"run_steps", (PyCFunction)(void (*)(void))Compliant_run_steps, METH_FASTCALL,
     "run_steps(plant, cmd, n_steps, sampler, every): slipmj.engine.compliant_loop.run_steps."},
    {NULL, NULL, 0, NULL},
};

static PyTypeObject CompliantType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "_slipmj_compliant.Compliant",
    .tp_basicsize = sizeof(Compliant),
    .tp_dealloc = (destructor)Compliant_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "The compliant rig's step loop for one plant (slipmj.engine.native_rig).",
    .tp_methods = Compliant_methods,
    .tp_new = Compliant_new,
};

static PyObject *abi(PyObject *self, PyObject *unused) { return PyLong_FromLong(1); }

static PyMethodDef methods[] = {
    {"abi", abi, METH_NOARGS, "ABI version of this kernel's Compliant arguments."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_slipmj_compliant", NULL, -1,
                                    methods};

#define INTERN(var, text)                                                                    \
    if ((var = PyUnicode_InternFromString(text)) == NULL)                                    \
        return NULL;

PyMODINIT_FUNC PyInit__slipmj_compliant(void)
{
    INTERN(s_law, "law");
    INTERN(s_dt, "dt");
    INTERN(s_r, "r");
    INTERN(s_big_r, "big_r");
    INTERN(s_friction, "friction");
    INTERN(s_contacts, "contacts");
    INTERN(s_tolerance, "tolerance");
    INTERN(s_m_w, "m_w");
    INTERN(s_m_rot, "m_rot");
    INTERN(s_b_w, "b_w");
    INTERN(s_b_rot, "b_rot");
    INTERN(s_damping_c, "damping_c");
    INTERN(s_coef_a, "coef_a");
    INTERN(s_coef_b, "coef_b");
    INTERN(s_coef_k, "coef_k");
    INTERN(s_coef_ae, "coef_ae");
    INTERN(s_m_rail, "m_rail");
    INTERN(s_b_rail, "b_rail");
    INTERN(s_induction, "induction");
    INTERN(s_envelope, "envelope");
    INTERN(s_motor_state, "motor_state");
    INTERN(s_cache, "_cache");
    INTERN(s_shaft_friction, "shaft_friction");
    INTERN(s_pre_step, "pre_step");
    INTERN(s_steps, "steps");
    INTERN(s_enabled, "enabled");
    INTERN(s_limit, "limit");
    INTERN(s_time_constant, "time_constant");
    INTERN(s_steady_torque, "steady_torque");
    INTERN(s_motor_work, "motor_work");
    INTERN(s_creep_dissipation, "creep_dissipation");
    INTERN(s_bearing_dissipation, "bearing_dissipation");
    INTERN(s_coupling_dissipation, "coupling_dissipation");
    INTERN(s_command, "command");
    INTERN(s_torque, "torque");
    INTERN(s_creep_force, "creep_force");
    INTERN(s_coupling_torque, "coupling_torque");
    INTERN(s_law_state, "_law_state");
    INTERN(s_backward_euler, "_backward_euler");
    INTERN(s_diverged, "_diverged");
    if (PyType_Ready(&CompliantType) < 0)
        return NULL;
    PyObject *m = PyModule_Create(&module);
    if (m == NULL)
        return NULL;
    Py_INCREF(&CompliantType);
    if (PyModule_AddObject(m, "Compliant", (PyObject *)&CompliantType) < 0) {
        Py_DECREF(&CompliantType);
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
