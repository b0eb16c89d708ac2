/* The smallest kernel: slipmj.native reads its ABI number to tell whether the C kernels
   were built with this install (see setup.py). */
#define PY_SSIZE_T_CLEAN
#include <Python.h>

static PyObject *abi(PyObject *self, PyObject *unused) { return PyLong_FromLong(1); }

static PyMethodDef methods[] = {
    {"abi", abi, METH_NOARGS, "ABI version of the slipmj C kernels."},
    {NULL, NULL, 0, NULL},
};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, "_slipmj_probe", NULL, -1, methods};

PyMODINIT_FUNC PyInit__slipmj_probe(void) { return PyModule_Create(&module); }
