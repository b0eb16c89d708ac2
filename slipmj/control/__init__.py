"""Slip control of the rig: the seam on measured signals, the shipped controllers.

- :mod:`slipmj.control.signals`: what a controller may see (encoders, rig data, actuator).
- :mod:`slipmj.control.sampler`: sensors + controller + actuator as the run's sampled
  callable (:func:`~slipmj.control.sampler.make_sampler`), controllers by name.
- :mod:`slipmj.control.traction`: the user-controller protocol, ``pi``.
- :mod:`slipmj.control.seeking`: ``peak-seeking`` (perturb-and-observe on the torque).
- :mod:`slipmj.control.adaptive`: ``fuzzy``, the default (no oracle).
- :mod:`slipmj.control.observer`: creep-force observer, slope, per-axle protection.
- :mod:`slipmj.control.rules`: the rule base as data (variables, triangular sets, rule table).
- :mod:`slipmj.control.fuzzy`: the rule base as a scikit-fuzzy system (the slow reference).
- :mod:`slipmj.control.surface`: the compiled grid, its cache file, the surface plot.
- :mod:`slipmj.control.mechanisms`: the paper's controller (``paper-fuzzy``) and its per
  vehicle / bogie / axle mechanisms (:func:`make_controller`).
- :mod:`slipmj.control.unrolled`: that controller's sample written out as straight-line code
  per mechanism (the same operations; its per-sample cost, issue 14).

Nothing here knows about MuJoCo or the reference model: speeds in, torque commands out.
"""

from slipmj.control.mechanisms import (
    GROUPS,
    MODES,
    SELECTIONS,
    TELEMETRY_NAMES,
    Controller,
    SlipController,
    make_controller,
    steps_per_sample,
)
from slipmj.control.rules import DEFAULT_RULE_BASE, RuleBase, definition_hash
from slipmj.control.surface import CompiledSurface, compile_surface, load_surface, plot_surface

__all__ = [
    "DEFAULT_RULE_BASE",
    "GROUPS",
    "MODES",
    "SELECTIONS",
    "TELEMETRY_NAMES",
    "CompiledSurface",
    "Controller",
    "RuleBase",
    "SlipController",
    "compile_surface",
    "definition_hash",
    "load_surface",
    "make_controller",
    "plot_surface",
    "steps_per_sample",
]
