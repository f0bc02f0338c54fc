"""The manoeuvre as the solver sees it: :class:`ManeuverSpec`, built once from its config entry.

The paper (§II.B, Eqs. 10–11) defines each manoeuvre as the trim state plus a prescribed change
of states of the reduced rigid-body vector of the cost (Eq. 16,
:data:`rotorstudy.states.REDUCED_NAMES`)::

    x_target(t) = x_trim + ẋ_trim t + Δx(t)

where ``Δx`` is zero for every state the manoeuvre does not prescribe (its type's outputs,
:mod:`rotorstudy.maneuvers.types`). Conventions and assumptions:

- all states not in :attr:`ManeuverSpec.tracked_names` keep their (moving) trim value. The turn
  keeps x_E, y_N at trim (Table 1: q_yN = 0 for the turn, q_xE = 0 always), so its target
  positions are placeholders, not a flight path; likewise the bank of the turn, the lateral
  velocity of the slalom and the vertical velocity of the bob-up stay at trim and the
  Q-weighted cost trades them off, as in the paper;
- a trim with non-zero kinematic rates (x_E at 60 kt) advances the trim part of the target
  linearly when ``trim_rates`` is given (default zero: harmless for x_E, whose q is 0, but it
  matters if a user weights x_E);
- the weights: Table 1 (with its turn exceptions) and Eq. 17 (:mod:`.paper`), then the entry's
  ``weights: {q: {...}, r: {...}}``, then each output's ``weight``.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from rotorstudy.errors import plain
from rotorstudy.maneuvers.checks import Checks
from rotorstudy.maneuvers.paper import default_weights
from rotorstudy.maneuvers.types import BUILTIN_TYPES, MANEUVER_TYPES, TYPES
from rotorstudy.states import CONTROL_NAMES, REDUCED_NAMES

__all__ = ["COMMON_KEYS", "ManeuverSpec", "maneuver_from_config", "maneuver_problems"]

#: keys of every manoeuvre entry, whatever its type
COMMON_KEYS = ("type", "start", "t_final", "weights", "terminal", "performance")
_N_REDUCED = len(REDUCED_NAMES)
_INDEX = {name: i for i, name in enumerate(REDUCED_NAMES)}


@dataclass(frozen=True)
class ManeuverSpec:
    """A manoeuvre: its target trajectory over ``[0, t_final]``, weights and terminal set.

    Build it with :func:`maneuver_from_config`.

    Parameters
    ----------
    name : str
        Its key under ``maneuvers``.
    start : str
        The trim condition it starts from (a key of ``flights``).
    t_final : float
        End of the optimal-control horizon [s]; the horizon starts at 0, in trim.
    shape : object
        The instance of its type (:data:`rotorstudy.maneuvers.types.TYPES`): the prescribed
        outputs and the type's own parameters.
    q : tuple of float, shape (12,)
        Diagonal of Q for ``REDUCED_NAMES`` [1/(SI unit)²].
    r : tuple of float, shape (4,)
        Diagonal of R for ``CONTROL_NAMES`` [rad-2].
    terminal : tuple of str or None
        Reduced states constrained to their target at t_final (None: those with q > 0).
    performance : object or None
        Task-performance bounds (:mod:`rotorstudy.performance`), if configured.
    """

    name: str
    start: str
    t_final: float
    shape: object
    q: tuple
    r: tuple
    terminal: tuple | None = None
    performance: object = None

    # ------------------------------------------------------------------ what it prescribes
    @property
    def type(self):
        """The manoeuvre type's name (str)."""
        return self.shape.name

    @property
    def tracked_names(self):
        """Reduced states whose target differs from trim, in ``REDUCED_NAMES`` order (tuple)."""
        names = {state for state, _ in self.shape.outputs()}
        return tuple(n for n in REDUCED_NAMES if n in names)

    @property
    def primary(self):
        """The state the manoeuvre prescribes first (the paper's types: h, y_N, psi_dot)."""
        return self.shape.outputs()[0][0]

    @property
    def prescribed(self):
        """The reduced states given in config (without the heading or heading rate that
        follows from one of them), in the order of the entry (tuple)."""
        if hasattr(self.shape, "prescribed"):
            return tuple(o.state for o in self.shape.prescribed)
        return (self.primary,)

    @property
    def amplitude(self):
        """The type's amplitude: Table 2's ``(Δx)_max`` [m or deg], a user type's scale [-]."""
        return self.shape.amplitude

    @property
    def t_steady(self):
        """Start of a turn's steady phase [s] (None for the other types)."""
        return getattr(self.shape, "t_steady", None)

    @property
    def t_exit(self):
        """Start of a turn's exit phase [s] (None for the other types)."""
        return getattr(self.shape, "t_exit", None)

    @property
    def peak_rate(self):
        """A turn's steady heading rate [rad s-1], the corrected Eq. 15 (None otherwise)."""
        return getattr(self.shape, "peak_rate", None)

    @property
    def t_entry(self):
        """Manoeuvre entry [s]: the paper's types' own, a user type's first profile time."""
        own = getattr(self.shape, "t_entry", None)
        return own if own is not None else min(p.span[0] for _, p in self.shape.outputs())

    @property
    def t_finish(self):
        """Manoeuvre finish [s]: the paper's types' own, a user type's last profile time."""
        own = getattr(self.shape, "t_finish", None)
        return own if own is not None else max(p.span[1] for _, p in self.shape.outputs())

    # ------------------------------------------------------------------ variants of it
    def with_amplitude(self, value):
        """The same manoeuvre with amplitude ``value`` (a sweep point)."""
        return replace(self, shape=self.shape.with_amplitude(value))

    def scaled(self, fraction):
        """The manoeuvre with its amplitude times ``fraction`` (a continuation step)."""
        return self.with_amplitude(float(self.amplitude) * fraction)

    def with_duration(self, t_final):
        """The manoeuvre over the horizon ``t_final`` [s], every phase time scaled with it (the
        paper's types only), and so its performance window and time limits."""
        if self.type not in BUILTIN_TYPES:
            raise ValueError(f"duration: the phase times of type {self.type!r} do not scale; "
                             "allowed: the types " + ", ".join(BUILTIN_TYPES))
        factor = float(t_final) / float(self.t_final)
        perf = None if self.performance is None else self.performance.with_time_scale(factor)
        return replace(self, shape=self.shape.with_duration(factor), t_final=float(t_final),
                       performance=perf)

    # ------------------------------------------------------------------ the target
    def _columns(self, t, order):
        return [(state, profile(t, order)) for state, profile in self.shape.outputs()]

    def target(self, t, trim_reduced, trim_rates=None):
        """Target reduced rigid-body state along the horizon.

        Parameters
        ----------
        t : float or array_like, shape (n,)
            Times from the start of the horizon [s].
        trim_reduced : Mapping or array_like, shape (12,)
            Trim values of the reduced state, as a dict with exactly the keys
            ``REDUCED_NAMES`` or an array in that order [SI, rad].
        trim_rates : Mapping or array_like, shape (12,), optional
            Time derivatives of the trim reduced state [SI s-1]; the trim part of the target
            becomes ``trim + trim_rates·t``. Default zero.

        Returns
        -------
        numpy.ndarray, shape (n, 12)
            Target of ``REDUCED_NAMES`` at each time [SI, rad].
        """
        t = _as_times(t)
        base = _as_reduced(trim_reduced, "trim_reduced")
        rates = np.zeros(_N_REDUCED) if trim_rates is None else _as_reduced(trim_rates,
                                                                            "trim_rates")
        out = base[None, :] + t[:, None] * rates[None, :]
        for name, delta in self._columns(t, 0):
            out[:, _INDEX[name]] += delta
        return out

    def target_rates(self, t, order=1, trim_rates=None):
        """Time derivative of the target reduced state (``order`` 1: rates [SI s-1], 2:
        accelerations [SI s-2]; ``trim_rates`` added for order 1). At a phase boundary where a
        higher derivative jumps, the value of the phase starting there is returned."""
        if order not in (1, 2):
            raise ValueError(f"order must be 1 or 2, got {order!r}")
        t = _as_times(t)
        out = np.zeros((t.size, _N_REDUCED))
        if order == 1 and trim_rates is not None:
            out += _as_reduced(trim_rates, "trim_rates")[None, :]
        for name, delta in self._columns(t, order):
            out[:, _INDEX[name]] += delta
        return out


def _as_times(t):
    arr = np.atleast_1d(np.asarray(t, dtype=float))
    if arr.ndim != 1:
        raise ValueError(f"t must be a scalar or a 1-D array of times [s], got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError("t must be finite")
    return arr


def _as_reduced(x, argname):
    if isinstance(x, Mapping):
        missing = [n for n in REDUCED_NAMES if n not in x]
        extra = [k for k in x if k not in _INDEX]
        if missing or extra:
            raise ValueError(f"{argname} must have exactly the keys {', '.join(REDUCED_NAMES)}; "
                             f"missing: {missing}, unknown: {extra}")
        arr = np.array([float(x[n]) for n in REDUCED_NAMES])
    else:
        arr = np.asarray(x, dtype=float)
        if arr.shape != (_N_REDUCED,):
            raise ValueError(f"{argname} must have shape ({_N_REDUCED},) in the order "
                             f"{', '.join(REDUCED_NAMES)}, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{argname} must be finite")
    return arr


# ------------------------------------------------------------------------ from config
def _weights(checks, mtype, entry, shape):
    """Q and R diagonals: the paper's for the type, the entry's ``weights``, the outputs'."""
    q, r = default_weights(mtype)
    given = entry.get("weights") or {}
    if not isinstance(given, Mapping):
        checks.fail("weights", given, "a mapping {q: {state: weight}, r: {control: weight}}")
        given = {}
    for key, names, arr in (("q", REDUCED_NAMES, q), ("r", CONTROL_NAMES, r)):
        for name, value in (given.get(key) or {}).items():
            if name not in names:
                checks.fail(f"weights.{key}.{name}", value, "a weight of one of "
                            + ", ".join(names))
                continue
            arr[names.index(name)] = float(value)
    for state, weight in getattr(shape, "weights", {}).items():
        if state in (given.get("q") or {}):
            checks.fail(f"outputs.{state}.weight", weight, "one weight per state (weights.q."
                        f"{state} sets it too)")
        q[REDUCED_NAMES.index(state)] = weight
    return tuple(float(v) for v in q), tuple(float(v) for v in r)


def _build(name, entry, known_starts):
    """``(ManeuverSpec or None, problems)`` of one config entry."""
    checks = Checks(name)
    if not isinstance(entry, Mapping):
        return None, [f"{checks.key('')[:-1]}: got {plain(entry)!r}; allowed: a mapping of "
                      "keys"]
    types = ", ".join(MANEUVER_TYPES)
    if "type" not in entry:
        return None, [f"{checks.key('type')}: missing; required, one of {types}"]
    mtype = entry["type"]
    if mtype not in TYPES:
        return None, [f"{checks.key('type')}: got {plain(mtype)!r}; allowed: one of {types}"]
    kind = TYPES[mtype]
    checks.unknown_keys(entry, COMMON_KEYS + kind.keys, f"manoeuvre type {mtype!r}")
    merged = dict(kind.defaults, **entry)
    for key in ("start", "t_final"):
        if key not in merged:
            checks.missing(key, f"required for manoeuvre type {mtype!r}")
    if checks.problems:
        return None, checks.problems
    start = checks.string("start", merged["start"], what="the name of a trim condition (under "
                                                          "flights)")
    if start is not None and known_starts is not None and start not in known_starts:
        start = checks.fail("start", start, "one of " + ", ".join(sorted(known_starts))
                            + " (a trim condition under flights)")
    t_final = checks.number("t_final", merged["t_final"], "a number > 0 [s]", positive=True)
    shape = kind.build(checks, merged, t_final)
    if shape is None or start is None or checks.problems:
        return None, checks.problems or [f"{checks.key('type')}: could not be built"]
    q, r = _weights(checks, mtype, entry, shape)
    terminal = entry.get("terminal")
    spec = ManeuverSpec(name, start, t_final, shape, q, r,
                        None if terminal is None else tuple(terminal),
                        _performance(checks, entry, t_final))
    return (None if checks.problems else spec), checks.problems


def _performance(checks, entry, t_final):
    """The task-performance bounds of the entry (None without a ``performance`` key)."""
    if "performance" not in entry:
        return None
    from rotorstudy.performance import performance_from_config
    from rotorstudy.errors import ConfigError

    try:
        # the whole entry: the bounds of an angular output take its angle_unit from it
        return performance_from_config(checks.name, entry, t_final)
    except ConfigError as exc:
        checks.problems += str(exc).splitlines()
        return None


def maneuver_problems(name, entry, known_starts=None):
    """Every problem of a manoeuvre's config entry (empty: it builds), one line each in the
    configuration's message form ``maneuvers.NAME.KEY: got VALUE; allowed: WHAT``."""
    return _build(name, entry, known_starts)[1]


def maneuver_from_config(name, entry, known_starts=None):
    """Build a :class:`ManeuverSpec` from its config entry.

    Parameters
    ----------
    name : str
        Manoeuvre name (key under ``maneuvers``); used in error messages.
    entry : Mapping
        The manoeuvre's config: ``type`` (one of :data:`MANEUVER_TYPES`), ``start``,
        ``t_final`` and the type's keys (:mod:`rotorstudy.maneuvers.types`; the paper's types
        take Table 2's values for keys left out), optional ``weights``, ``terminal``,
        ``performance``.
    known_starts : collection of str, optional
        Trim names defined in the config; if given, ``start`` must be one of them.

    Returns
    -------
    ManeuverSpec

    Raises
    ------
    rotorstudy.errors.ConfigError
        Listing every problem, each naming the key ``maneuvers.<name>.<key>``, the value and
        what is allowed.
    """
    spec, problems = _build(name, entry, known_starts)
    if problems:
        checks = Checks(name)
        checks.problems = problems
        checks.raise_if_any()
    return spec
