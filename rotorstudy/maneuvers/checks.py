"""How a manoeuvre entry is checked: one collector of problems, plain numbers in every message.

Every manoeuvre type builds itself from its config entry through a :class:`Checks` (the one
validator: the configuration rules and direct construction both go through it). Each problem
is one line in the configuration's message form::

    maneuvers.decel.coefficients[1]: got [-5.0, 0.0463]; allowed: a piece that starts where the
    previous one ends (-5.0000004 at breakpoint 3 s, within 1e-06 of the values' scale)

Values are shown as a user typed them: Python numbers and lists, never numpy reprs
(:func:`rotorstudy.errors.plain`).
"""
from __future__ import annotations

import math
import numbers
from collections.abc import Sequence

import numpy as np

from rotorstudy.errors import ConfigError, shown

__all__ = ["CONFIG_SECTION", "Checks", "RELATIVE_TOLERANCE", "num"]

#: config section the key paths in error messages start with
CONFIG_SECTION = "maneuvers"
#: tolerance of the continuity and breakpoint checks, relative to the scale of the values (of
#: the profile, or of the horizon for times): coefficients typed to seven digits join within a
#: few 1e-7 of their scale and pass; a real jump is refused
RELATIVE_TOLERANCE = 1e-6


def num(x):
    """A computed number in a message: up to 10 significant digits (``-5.0000004``)."""
    return format(float(x), ".10g")



class Checks:
    """The problems of one manoeuvre entry, collected (the entry builds while they are found).

    Parameters
    ----------
    name : str
        The manoeuvre's name (its key under ``maneuvers``).
    """

    def __init__(self, name):
        self.name = name
        self.problems = []

    def key(self, key):
        """The dotted key path of ``key`` in this manoeuvre."""
        return f"{CONFIG_SECTION}.{self.name}.{key}"

    def fail(self, key, value, allowed):
        """Record ``maneuvers.NAME.KEY: got VALUE; allowed: ALLOWED``; return None."""
        self.problems.append(f"{self.key(key)}: got {shown(value)}; allowed: {allowed}")
        return None

    def missing(self, key, why):
        self.problems.append(f"{self.key(key)}: missing; {why}")
        return None

    def raise_if_any(self):
        """Raise one :class:`ConfigError` listing every problem (nothing if there are none)."""
        if self.problems:
            raise ConfigError("\n".join(self.problems) if len(self.problems) > 1
                              else self.problems[0])

    # ------------------------------------------------------------------ values
    def number(self, key, value, allowed="a finite number", positive=False):
        """``value`` as a float if it is a finite real number (``positive``: > 0), else None."""
        if isinstance(value, bool) or not isinstance(value, numbers.Real) \
                or not math.isfinite(value) or (positive and not value > 0):
            if value is None:
                allowed += " (the key is required)"
            return self.fail(key, value, allowed)
        return float(value)

    def string(self, key, value, choices=None, what="a string"):
        """``value`` if it is a string (one of ``choices`` if given), else None."""
        if not isinstance(value, str) or (choices is not None and value not in choices):
            allowed = "one of " + ", ".join(choices) if choices is not None else what
            return self.fail(key, value, allowed)
        return value

    def array(self, key, value, ndim, what):
        """``value`` as a finite float array of ``ndim`` dimensions, else None."""
        if value is None:
            return self.fail(key, value, what + " (the key is required)")
        if isinstance(value, (str, bytes)) or not isinstance(value, (Sequence, np.ndarray)):
            return self.fail(key, value, what)
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            return self.fail(key, value, what)
        if arr.ndim != ndim:
            return self.fail(key, value, what)
        if not np.all(np.isfinite(arr)):
            return self.fail(key, value, what + ", finite")
        return arr

    def times(self, key, knots, t_final):
        """Strictly increasing times inside ``[0, t_final]``, within
        :data:`RELATIVE_TOLERANCE` of the horizon at its ends (then moved onto them); the times
        or None."""
        if not np.all(np.diff(knots) > 0):
            return self.fail(key, knots, "strictly increasing times [s]")
        slack = RELATIVE_TOLERANCE * max(1.0, t_final)
        if knots[0] < -slack or knots[-1] > t_final + slack:
            return self.fail(key, [float(knots[0]), float(knots[-1])],
                             f"times in [0, t_final = {num(t_final)}] s (first and last shown)")
        knots = knots.copy()
        knots[0] = max(knots[0], 0.0)
        knots[-1] = min(knots[-1], t_final)
        return knots

    def unknown_keys(self, entry, allowed, what, prefix=""):
        """A problem for every key of ``entry`` not in ``allowed`` (key paths after
        ``prefix``)."""
        for k in entry:
            if k not in allowed:
                self.problems.append(f"{self.key(prefix + str(k))}: unknown key for {what}; "
                                     f"allowed keys here: {', '.join(allowed)}")
