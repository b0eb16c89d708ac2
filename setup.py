"""Build the optional C kernels (slipmj/csrc/*.c): one top-level extension module each,
``_slipmj_<stem>``, found by slipmj.native. Everything else is in pyproject.toml.

Top-level, not inside the slipmj package, so that a test run from the source tree (which
imports slipmj from the tree) still finds the kernels installed in site-packages. Optional:
without a C compiler the install succeeds and slipmj runs its pure-Python loops (the same
numbers, slower); ``slipmj.native.status()`` says which is in use.
"""

from glob import glob
from pathlib import Path

from setuptools import Extension, setup

# IEEE arithmetic in source order: no fused multiply-add, no reassociation, so a kernel gives
# the same doubles as the Python loop it replaces (tests/test_native*.py compare bit for bit).
STRICT_FP = ["-O2", "-ffp-contract=off", "-fno-fast-math", "-fno-strict-aliasing"]

setup(
    ext_modules=[
        Extension(
            f"_slipmj_{Path(src).stem}",
            [src],
            depends=sorted(glob("slipmj/csrc/*.h")),  # a header edit rebuilds its kernels
            extra_compile_args=STRICT_FP,
            optional=True,
        )
        for src in sorted(glob("slipmj/csrc/*.c"))
    ]
)
