"""Task performance of a solved manoeuvre: desired / adequate bands, final values, a time limit.

A manoeuvre's optional ``performance`` entry (config section ``maneuvers.NAME.performance``,
schema ``workflow/schemas/performance.schema.yaml``) sets ADS-33-style standards on reduced
states (:data:`rotorstudy.states.REDUCED_NAMES`), prescribed or held::

    performance:
      window: [0.0, 14.0]    # task time [s] (default [0, t_final])
      share: 0.9             # share of the window inside a band needed for its level (default 0.9)
      time_limit: {desired: 10.0, adequate: 12.0}   # [s], on the horizon's clock
      outputs:
        psi: {band: {desired: 3.0, adequate: 6.0}, final: {desired: 3.0, adequate: 6.0}}
        h: {band: {desired: 1.0, adequate: 1.5}}

:func:`performance_from_config` turns it into a :class:`PerformanceSpec` (or reports every
problem in one :class:`~rotorstudy.errors.ConfigError`); :func:`assess` measures a trajectory
against it and returns a :class:`PerformanceResult`.

The criteria, per output and level (``desired``, ``adequate``):

``band``
    the share of the window during which ``|value − target|`` is inside the band must be at
    least ``share``;
``final``
    ``|value − target|`` at the end of the window must be inside the band;
``time_limit``
    (one per manoeuvre) by this time every output with a ``final`` band must be inside that
    band around its **final** target (the target at the window's end: the point to hover over,
    the speed to hold) and stay inside it to the end of the window. Around the final target,
    not the moving one: a trajectory that tracks a moving target exactly is still far from the
    end point until it gets there, as ADS-33's "achieve a stabilized hover within N s" reads.

The verdict is ``desired`` when every desired criterion holds, else ``adequate`` when every
adequate one holds, else ``inadequate``: ADS-33E-PRF's desired / adequate performance standards
read objectively from a trajectory, as Perfect, Jump and White assess task performance against
desired and adequate task boundaries (P. Perfect, M. Jump, M. D. White, "Methods to Assess the
Handling Qualities Requirements for Personal Aerial Vehicles", J. Guidance, Control, and
Dynamics 38(11), 2015, doi:10.2514/1.G000862; "Towards Handling Qualities Requirements for
Future Personal Aerial Vehicles", AHS 69th Forum, 2013). *Assumption*: that a band is met when
the output is inside it for at least a share of the task time, 0.9 by default (the issue's
value). Only the papers' abstracts could be read here, not their exact rule, so the share is a
config key.

Conventions and assumptions (state them when quoting results):

- Bounds are in the output's config unit: m for positions, m s-1 for velocities, deg or
  deg s-1 for the angular states (``p q psi_dot phi theta psi``) unless the manoeuvre gives the
  output ``angle_unit: rad``; :func:`assess` takes values in SI / rad and converts the bounds
  once.
- The band is symmetric about the target: ``target − bound <= value <= target + bound``, edges
  inside.
- The trajectory is taken as linear between samples: shares and entry times are computed
  exactly for that piecewise-linear signal (crossing times by linear interpolation), so they do
  not depend on how densely a straight piece is sampled. Between RK4 grid points the true
  trajectory is smooth, not linear: the chord differs from it by at most h^2/8 times its second
  derivative, 0.1 mm for 10 ms steps and 10 m s-2, far inside bands of tens of centimetres.
- Heading errors are not wrapped: the solution's ``psi`` is an integrated state, continuous
  like its target.
- The time limit and the window are times on the manoeuvre's clock (0 at the trim start),
  not durations from the start of the motion.
"""
from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from rotorstudy.errors import ConfigError, shown
from rotorstudy.states import REDUCED_NAMES, STATE_UNITS

__all__ = [
    "ANGULAR_OUTPUTS", "CRITERIA", "LEVELS", "RESULT_COLUMNS", "SHARE_DEFAULT", "VERDICTS",
    "Check", "Levels", "OutputBounds", "OutputResult", "PerformanceResult", "PerformanceSpec",
    "assess", "assess_solution", "performance_from_config", "performance_problems",
]

#: the two performance levels, strictest first
LEVELS = ("desired", "adequate")
#: the verdicts of :func:`assess`, best first
VERDICTS = ("desired", "adequate", "inadequate")
#: the criteria a :class:`Check` can be
CRITERIA = ("band", "final", "time_limit")
#: the default share of the window inside a band needed for its level
SHARE_DEFAULT = 0.9
#: keys of a ``performance`` entry, of one output's entry and of one bound
_KEYS = ("window", "share", "time_limit", "outputs")
_OUTPUT_KEYS = ("band", "final")
#: SI unit of each reduced state (psi_dot takes r's place in the reduced vector)
_SI_UNITS = {name: STATE_UNITS.get(name, "rad s-1") for name in REDUCED_NAMES}
#: reduced states in rad or rad s-1 (given in deg or deg s-1 in config by default)
ANGULAR_OUTPUTS = tuple(n for n in REDUCED_NAMES if _SI_UNITS[n].startswith("rad"))
#: columns of :meth:`PerformanceResult.rows`
RESULT_COLUMNS = ("output", "criterion", "level", "bound", "unit", "measured", "required",
                  "met")
#: rounding allowance of the share comparison (a share is a sum of segment lengths)
_SHARE_ROUNDING = 1e-12


def _num(value):
    """A plain float for messages: 14 -> 14.0, np.float64(2.5) -> 2.5."""
    return float(value)


# ------------------------------------------------------------------------------- the spec
@dataclass(frozen=True)
class Levels:
    """A value per performance level.

    desired, adequate : float
        For bounds: the half-width of the band around the target [config unit] or a time [s];
        for results: what was measured at that level.
    """

    desired: float
    adequate: float

    def get(self, level):
        """The value at ``level`` (one of :data:`LEVELS`)."""
        if level not in LEVELS:
            raise ValueError(f"unknown level {level!r}; allowed: {', '.join(LEVELS)}")
        return getattr(self, level)


@dataclass(frozen=True)
class OutputBounds:
    """The standards on one reduced state.

    name : str
        A reduced state (one of :data:`rotorstudy.states.REDUCED_NAMES`).
    unit : str
        Its config unit (``m``, ``m s-1``, ``deg``, ``deg s-1``, ``rad``, ``rad s-1``): the unit of
        ``band`` and ``final`` and of the errors a result reports.
    scale : float
        SI (or rad) per config unit: 1, or pi/180 for an angular state in deg.
    band : Levels or None
        Half-widths of the bands the output must stay in for ``share`` of the window [unit].
    final : Levels or None
        Half-widths of the bands it must be in at the end of the window [unit].
    """

    name: str
    unit: str
    scale: float
    band: Levels | None = None
    final: Levels | None = None


@dataclass(frozen=True)
class PerformanceSpec:
    """The task-performance standards of one manoeuvre (build it with
    :func:`performance_from_config`).

    maneuver : str
        The manoeuvre's name (its key under ``maneuvers``).
    window : tuple of float
        ``(start, end)`` of the task time over which shares are measured [s],
        ``0 <= start < end <= t_final``.
    share : float
        Share of the window inside a band needed for that band's level, in (0, 1].
    time_limit : Levels or None
        Time by which every output with a ``final`` band is inside it for good [s], per level,
        inside the window.
    outputs : tuple of OutputBounds
        The outputs with standards, in the order of :data:`rotorstudy.states.REDUCED_NAMES`.
    """

    maneuver: str
    window: tuple
    share: float
    time_limit: Levels | None
    outputs: tuple

    @property
    def output_names(self):
        """Names of the outputs with standards (tuple of str)."""
        return tuple(o.name for o in self.outputs)

    def with_time_scale(self, factor):
        """The same standards for the manoeuvre flown ``factor`` times as long (a ``duration``
        sweep point): the window and the time limits scaled, the bands kept. *Assumption*: a
        faster task keeps its tolerances and its time limits shrink with it."""
        factor = float(factor)
        limit = None if self.time_limit is None else Levels(
            self.time_limit.desired * factor, self.time_limit.adequate * factor)
        return dataclasses.replace(self, window=tuple(w * factor for w in self.window),
                                   time_limit=limit)


class _Problems:
    """Collects the problems of one ``performance`` entry, in the configuration's form."""

    def __init__(self, name):
        self.root = f"maneuvers.{name}"
        self.lines = []

    def key(self, *parts):
        return ".".join((self.root,) + parts)

    def add(self, path, value, allowed, note=None):
        self.lines.append(f"{path}: got {shown(value)}; allowed: {allowed}"
                          + (f" ({note})" if note else ""))

    def missing(self, path, allowed):
        self.lines.append(f"{path}: missing; required, {allowed}")


def _is_number(value):
    return (isinstance(value, numbers.Real) and not isinstance(value, bool)
            and math.isfinite(value))


def _output_unit(name, maneuver, probs):
    """``(unit, scale)`` of an output: its ``angle_unit`` in the manoeuvre (under ``outputs``,
    or the top-level one of a one-output user type), deg by default for angular states."""
    if name not in ANGULAR_OUTPUTS:
        return _SI_UNITS[name], 1.0
    where, unit = None, None
    entry = maneuver.get("outputs")
    if isinstance(entry, Mapping) and isinstance(entry.get(name), Mapping) \
            and "angle_unit" in entry[name]:
        where, unit = probs.key("outputs", name, "angle_unit"), entry[name]["angle_unit"]
    elif maneuver.get("tracked") == name and "angle_unit" in maneuver:
        where, unit = probs.key("angle_unit"), maneuver["angle_unit"]
    if unit is None:
        unit = "deg"
    if unit not in ("deg", "rad"):
        probs.add(where, unit, "one of deg, rad")
        unit = "deg"
    rate = _SI_UNITS[name].endswith("s-1")
    label = unit + (" s-1" if rate else "")
    return label, (math.pi / 180.0 if unit == "deg" else 1.0)


def _levels(value, path, unit, probs, minimum=None, inside=None):
    """A checked :class:`Levels` from ``{desired: .., adequate: ..}``, or None (problems added).

    ``minimum``: bounds must be > 0 (None); ``inside``: times must lie in this interval.
    """
    if not isinstance(value, Mapping):
        probs.add(path, value, "a mapping with the keys desired, adequate")
        return None
    ok = True
    for key in value:
        if key not in LEVELS:
            probs.lines.append(f"{path}.{key}: unknown key; allowed keys here: "
                               + ", ".join(LEVELS))
            ok = False
    for level in LEVELS:
        what = (f"a time in the window [{inside[0]}, {inside[1]}] [{unit}]" if inside
                else f"a number > 0 [{unit}]")
        if level not in value:
            probs.missing(f"{path}.{level}", what)
            ok = False
            continue
        v = value[level]
        if not _is_number(v) or (inside is None and v <= 0.0) \
                or (inside is not None and not inside[0] <= v <= inside[1]):
            probs.add(f"{path}.{level}", v, what)
            ok = False
    if not ok:
        return None
    desired, adequate = _num(value["desired"]), _num(value["adequate"])
    if adequate < desired:
        note = ("the adequate time limit is not earlier than the desired one" if inside
                else "the adequate band is at least as wide as the desired one")
        probs.add(f"{path}.adequate", adequate, f"a number >= desired = {desired} [{unit}]",
                  note)
        return None
    return Levels(desired, adequate)


def _window(perf, t_final, probs):
    path = probs.key("performance", "window")
    if "window" not in perf:
        return (0.0, float(t_final))
    w = perf["window"]
    allowed = f"[start, end] with 0 <= start < end <= t_final = {float(t_final)} [s]"
    if isinstance(w, (str, bytes)) or not isinstance(w, Sequence) or len(w) != 2 \
            or not all(_is_number(v) for v in w) or not 0.0 <= w[0] < w[1] <= t_final:
        probs.add(path, w, allowed)
        return None
    return (_num(w[0]), _num(w[1]))


def _share(perf, probs):
    if "share" not in perf:
        return SHARE_DEFAULT
    s = perf["share"]
    if not _is_number(s) or not 0.0 < s <= 1.0:
        probs.add(probs.key("performance", "share"), s, "a number > 0 and <= 1",
                  "the share of the window inside a band needed for its level")
        return None
    return _num(s)


def _outputs(perf, maneuver, probs):
    path = probs.key("performance", "outputs")
    entry = perf.get("outputs")
    if "outputs" not in perf:
        probs.missing(path, "a mapping of reduced states to their band and / or final bounds")
        return None
    if not isinstance(entry, Mapping) or not entry:
        probs.add(path, entry, "a mapping of reduced states (at least one) to their band and / "
                               "or final bounds")
        return None
    found = {}
    for name, spec in entry.items():
        where = f"{path}.{name}"
        if name not in REDUCED_NAMES:
            probs.lines.append(f"{where}: unknown output; allowed: one of "
                               + ", ".join(REDUCED_NAMES))
            continue
        if not isinstance(spec, Mapping) or not any(k in spec for k in _OUTPUT_KEYS):
            probs.add(where, spec, "a mapping with band and / or final, each {desired: .., "
                                   "adequate: ..}")
            continue
        unknown = [k for k in spec if k not in _OUTPUT_KEYS]
        for key in unknown:
            probs.lines.append(f"{where}.{key}: unknown key; allowed keys here: "
                               + ", ".join(_OUTPUT_KEYS))
        unit, scale = _output_unit(name, maneuver, probs)
        bounds = {k: _levels(spec[k], f"{where}.{k}", unit, probs)
                  for k in _OUTPUT_KEYS if k in spec}
        if unknown or any(b is None for b in bounds.values()):
            continue
        found[name] = OutputBounds(name, unit, scale, bounds.get("band"), bounds.get("final"))
    return tuple(found[n] for n in REDUCED_NAMES if n in found)


def _t_final(name, maneuver, t_final, probs):
    if t_final is None:
        t_final = maneuver.get("t_final")
    if not _is_number(t_final) or t_final <= 0.0:
        probs.add(probs.key("t_final"), t_final, "a number > 0 [s]",
                  "the horizon the performance window lies in")
        return None
    return _num(t_final)


def _build(name, maneuver, t_final):
    """``(spec or None, problems)`` of the manoeuvre entry ``maneuver``."""
    probs = _Problems(name)
    if not isinstance(maneuver, Mapping):
        probs.add(probs.root, maneuver, "a mapping of keys")
        return None, probs.lines
    if "performance" not in maneuver:
        return None, []
    perf = maneuver["performance"]
    if not isinstance(perf, Mapping):
        probs.add(probs.key("performance"), perf, "a mapping with the keys "
                  + ", ".join(_KEYS))
        return None, probs.lines
    for key in perf:
        if key not in _KEYS:
            probs.lines.append(f"{probs.key('performance', str(key))}: unknown key; allowed "
                               "keys here: " + ", ".join(_KEYS))
    t_final = _t_final(name, maneuver, t_final, probs)
    window = _window(perf, t_final, probs) if t_final is not None else None
    share = _share(perf, probs)
    outputs = _outputs(perf, maneuver, probs)
    time_limit = None
    if "time_limit" in perf and t_final is not None:
        path = probs.key("performance", "time_limit")
        # against the window, or the horizon if the window itself is wrong (reported above)
        time_limit = _levels(perf["time_limit"], path, "s", probs,
                             inside=window or (0.0, t_final))
        raw = perf.get("outputs")
        if isinstance(raw, Mapping) and not any(isinstance(o, Mapping) and "final" in o
                                                for o in raw.values()):
            probs.add(path, perf["time_limit"], "a time limit only with a final band on at "
                      "least one output", "it is the time by which every final band is reached "
                      "for good")
    if probs.lines:
        return None, probs.lines
    return PerformanceSpec(name, window, share, time_limit, outputs), []


def performance_problems(name, maneuver, t_final=None):
    """Every problem of a manoeuvre's ``performance`` entry, one line each.

    Parameters
    ----------
    name : str
        The manoeuvre's name (key under ``maneuvers``).
    maneuver : Mapping
        Its whole config entry (``performance`` is read from it; ``t_final`` and the outputs'
        ``angle_unit`` too).
    t_final : float, optional
        The horizon [s], if the entry does not carry it (a built-in type's default).

    Returns
    -------
    list of str
        Lines of the form ``maneuvers.NAME.performance.KEY: got VALUE; allowed: WHAT``, plain
        numbers throughout; empty if the entry is valid or has no ``performance``.
    """
    return _build(name, maneuver, t_final)[1]


def performance_from_config(name, maneuver, t_final=None):
    """Build the :class:`PerformanceSpec` of a manoeuvre's config entry.

    Parameters
    ----------
    name : str
        The manoeuvre's name (key under ``maneuvers``), for the messages.
    maneuver : Mapping
        Its whole config entry: ``performance`` (see the module docstring), ``t_final`` [s]
        (unless given as the argument) and, for angular outputs, ``outputs.NAME.angle_unit``
        (or the top-level ``angle_unit`` of a ``polynomial`` / ``table`` manoeuvre's
        ``tracked`` state); angular outputs are in deg (deg s-1) otherwise.
    t_final : float, optional
        The horizon [s] if the entry does not carry it.

    Returns
    -------
    PerformanceSpec or None
        None if the entry has no ``performance``.

    Raises
    ------
    rotorstudy.errors.ConfigError
        Listing every problem, one line each (see :func:`performance_problems`), e.g.
        ``maneuvers.hover_turn.performance.outputs.h.band.desired: got -1.0; allowed: a number
        > 0 [m]``: a bound not > 0, adequate narrower than desired, a window outside
        ``[0, t_final]``, a share outside (0, 1], a time limit outside the window or earlier for
        adequate than desired, or without any final band, an unknown output or key.
    """
    spec, problems = _build(name, maneuver, t_final)
    if problems:
        raise ConfigError("\n".join(problems))
    return spec


# ------------------------------------------------------------------------------- the metric
@dataclass(frozen=True)
class Check:
    """One criterion at one level (a row of :meth:`PerformanceResult.rows`).

    output : str
        The reduced state, or ``"all"`` for the time limit.
    criterion : str
        ``band`` (measured: share of the window inside), ``final`` (measured: ``|error|`` at the
        window's end) or ``time_limit`` (measured: the time every final band is reached for
        good; NaN if one never is).
    level : str
        ``desired`` or ``adequate``.
    bound : float
        The band's half-width [unit] (band, final) or the time limit [s].
    unit : str
        Unit of ``bound`` (and of ``measured`` for final and time_limit).
    measured : float
        See ``criterion``.
    required : float
        ``band``: the share needed; ``final``: the bound; ``time_limit``: the limit.
    met : bool
    """

    output: str
    criterion: str
    level: str
    bound: float
    unit: str
    measured: float
    required: float
    met: bool


@dataclass(frozen=True)
class OutputResult:
    """What one output achieved.

    name, unit : str
        The reduced state and its config unit.
    share : Levels or None
        Share of the window inside the desired / adequate band (None without a band).
    final_error : float
        ``value − target`` at the end of the window [unit].
    max_error : float
        Largest ``|value − target|`` in the window [unit].
    entry_time : Levels or None
        Time from which the output stays inside its desired / adequate final band around the
        final target (the target at the window's end) to the end of the window [s]; NaN if it
        is outside at the end (None without a final band).
    """

    name: str
    unit: str
    share: Levels | None
    final_error: float
    max_error: float
    entry_time: Levels | None


@dataclass(frozen=True)
class PerformanceResult:
    """The task performance of one trajectory against a :class:`PerformanceSpec`.

    spec : PerformanceSpec
    outputs : tuple of OutputResult
        In the order of ``spec.outputs``.
    settle_time : Levels or None
        Latest :attr:`OutputResult.entry_time` over the outputs with a final band [s] (NaN if one
        never enters); None if no output has one.
    checks : tuple of Check
        Every criterion at both levels.
    verdict : str
        ``desired``, ``adequate`` or ``inadequate``.
    """

    spec: PerformanceSpec
    outputs: tuple
    settle_time: Levels | None
    checks: tuple
    verdict: str

    def met(self, level):
        """True if every criterion at ``level`` holds."""
        if level not in LEVELS:
            raise ValueError(f"unknown level {level!r}; allowed: {', '.join(LEVELS)}")
        return all(c.met for c in self.checks if c.level == level)

    def rows(self):
        """One dict per criterion and level, keys :data:`RESULT_COLUMNS` (a table's rows)."""
        return [{k: getattr(c, k) for k in RESULT_COLUMNS} for c in self.checks]

    def attrs(self, prefix="performance_"):
        """Flat values for NetCDF attributes: str or float only (NaN: never; met: 1.0 / 0.0).

        Keys: ``{prefix}verdict``, ``{prefix}window_start``/``_end`` [s], ``{prefix}share``
        (required), ``{prefix}time_limit_{level}``, ``{prefix}settle_time_{level}`` [s],
        ``{prefix}outputs`` (space-separated names) and per output ``{prefix}{name}_unit``,
        ``_band_{level}``, ``_share_{level}``, ``_final_{level}``, ``_final_error``,
        ``_max_error``, ``_entry_time_{level}``, in the output's unit; ``{prefix}{level}_met``
        (1.0 if every criterion at that level holds).
        """
        spec, p = self.spec, prefix
        out = {f"{p}verdict": self.verdict, f"{p}window_start": float(spec.window[0]),
               f"{p}window_end": float(spec.window[1]), f"{p}share": float(spec.share),
               f"{p}outputs": " ".join(spec.output_names)}
        for level in LEVELS:
            out[f"{p}{level}_met"] = float(self.met(level))
            if spec.time_limit is not None:
                out[f"{p}time_limit_{level}"] = spec.time_limit.get(level)
            if self.settle_time is not None:
                out[f"{p}settle_time_{level}"] = self.settle_time.get(level)
        for bounds, res in zip(spec.outputs, self.outputs):
            q = f"{p}{res.name}_"
            out[q + "unit"] = res.unit
            out[q + "final_error"] = res.final_error
            out[q + "max_error"] = res.max_error
            for level in LEVELS:
                for key, levels in (("band", bounds.band), ("share", res.share),
                                    ("final", bounds.final), ("entry_time", res.entry_time)):
                    if levels is not None:
                        out[f"{q}{key}_{level}"] = float(levels.get(level))
        return out


def _in_window(time, err, window):
    """``(t, e)``: the samples inside the window with its ends added by linear interpolation."""
    w0, w1 = window
    inner = (time > w0) & (time < w1)
    t = np.concatenate(([w0], time[inner], [w1]))
    e = np.concatenate(([np.interp(w0, time, err)], err[inner], [np.interp(w1, time, err)]))
    return t, e


def _inside_time(t, e, bound):
    """Exact time during which the piecewise-linear ``e`` is in ``[-bound, bound]``.

    On each segment the set {s in [0, 1]: |e0 + s (e1 − e0)| <= bound} is an interval (the
    preimage of an interval under a linear map); its length comes from the two crossing points.
    """
    e0, e1, dt = e[:-1], e[1:], np.diff(t)
    de = e1 - e0
    flat = de == 0.0
    safe = np.where(flat, 1.0, de)
    s_a, s_b = (-bound - e0) / safe, (bound - e0) / safe
    lo = np.clip(np.minimum(s_a, s_b), 0.0, 1.0)
    hi = np.clip(np.maximum(s_a, s_b), 0.0, 1.0)
    frac = np.where(flat, (np.abs(e0) <= bound).astype(float), np.maximum(hi - lo, 0.0))
    return float(np.sum(frac * dt))


def _entry_time(t, e, bound):
    """First time from which the piecewise-linear ``e`` stays in ``[-bound, bound]`` to the end
    of ``t`` (NaN if it is outside at the end)."""
    outside = np.abs(e) > bound
    if outside[-1]:
        return math.nan
    idx = np.flatnonzero(outside)
    if idx.size == 0:
        return float(t[0])
    k = int(idx[-1])        # |e[k]| > bound >= |e[k+1]|: one crossing on [t_k, t_k+1]
    s = (math.copysign(bound, e[k]) - e[k]) / (e[k + 1] - e[k])
    return float(t[k] + s * (t[k + 1] - t[k]))


def _as_series(time, series, name, what):
    if name not in series:
        raise ValueError(f"{what} has no entry {name!r} (an output of the performance spec)")
    arr = np.asarray(series[name], dtype=float)
    if arr.ndim == 0:
        arr = np.full(time.shape, float(arr))
    if arr.shape != time.shape or not np.all(np.isfinite(arr)):
        raise ValueError(f"{what}[{name!r}] must be finite values on time, shape "
                         f"({time.size},); got shape {arr.shape}")
    return arr


def _as_time(time, window):
    t = np.asarray(time, dtype=float)
    if t.ndim != 1 or t.size < 2 or not np.all(np.isfinite(t)) or not np.all(np.diff(t) > 0):
        raise ValueError("time must be a 1-D array of at least two finite, strictly increasing "
                         "times [s]")
    slack = 1e-9 * max(1.0, abs(t[0]), abs(t[-1]))
    if window[0] < t[0] - slack or window[1] > t[-1] + slack:
        raise ValueError(f"the performance window [{_num(window[0])}, {_num(window[1])}] s is "
                         f"not inside the trajectory's time [{_num(t[0])}, {_num(t[-1])}] s")
    return t, (max(window[0], t[0]), min(window[1], t[-1]))


def _output_result(bounds, t, e, e_final):
    """The :class:`OutputResult` of one output from its error ``e`` [SI] on ``t`` and its
    distance ``e_final`` to the final target (the final band's entry)."""
    duration = float(t[-1] - t[0])
    s = bounds.scale
    share = entry = None
    if bounds.band is not None:
        share = Levels(*(_inside_time(t, e, bounds.band.get(lv) * s) / duration
                         for lv in LEVELS))
    if bounds.final is not None:
        entry = Levels(*(_entry_time(t, e_final, bounds.final.get(lv) * s) for lv in LEVELS))
    return OutputResult(bounds.name, bounds.unit, share, float(e[-1] / s),
                        float(np.max(np.abs(e)) / s), entry)


def _checks(spec, results, settle):
    checks = []
    for bounds, res in zip(spec.outputs, results):
        for level in LEVELS:
            if bounds.band is not None:
                share = res.share.get(level)
                checks.append(Check(res.name, "band", level, bounds.band.get(level), res.unit,
                                    float(share), spec.share,
                                    bool(share >= spec.share - _SHARE_ROUNDING)))
            if bounds.final is not None:
                bound = bounds.final.get(level)
                checks.append(Check(res.name, "final", level, bound, res.unit,
                                    abs(res.final_error), bound,
                                    bool(abs(res.final_error) <= bound)))
    if spec.time_limit is not None:
        for level in LEVELS:
            limit, when = spec.time_limit.get(level), settle.get(level)
            checks.append(Check("all", "time_limit", level, limit, "s", float(when), limit,
                                bool(when <= limit)))      # NaN (never) compares False
    return tuple(checks)


def assess(time, values, targets, spec):
    """Measure a trajectory against task-performance standards.

    Parameters
    ----------
    time : array_like, shape (n,)
        Strictly increasing times [s] covering ``spec.window``.
    values, targets : Mapping of str to array_like, shape (n,)
        Achieved and target values of (at least) every output of ``spec`` on ``time``, in SI /
        rad (a held output's target is its trim value; a scalar is broadcast).
    spec : PerformanceSpec

    Returns
    -------
    PerformanceResult
        Per output and level the share of the window inside the band (exact for the trajectory
        linear between samples), the final error, the time the output enters its final band
        for good; the time limit's check and the verdict.

    Raises
    ------
    ValueError
        If ``time`` is not increasing or does not cover the window, or an output is missing or
        not on ``time``.
    """
    t_all, window = _as_time(time, spec.window)
    results = []
    for bounds in spec.outputs:
        value = _as_series(t_all, values, bounds.name, "values")
        target = _as_series(t_all, targets, bounds.name, "targets")
        t, v = _in_window(t_all, value, window)
        _, g = _in_window(t_all, target, window)
        results.append(_output_result(bounds, t, v - g, v - g[-1]))
    with_final = [r.entry_time for r in results if r.entry_time is not None]
    settle = None
    if with_final:
        # NaN (never enters) wins over any time: max() with NaN first would not propagate it
        settle = Levels(*(math.nan if any(math.isnan(x.get(lv)) for x in with_final)
                          else max(x.get(lv) for x in with_final) for lv in LEVELS))
    checks = _checks(spec, results, settle)
    met = {lv: all(c.met for c in checks if c.level == lv) for lv in LEVELS}
    verdict = "desired" if met["desired"] else "adequate" if met["adequate"] else "inadequate"
    return PerformanceResult(spec, tuple(results), settle, checks, verdict)


def assess_solution(solution, spec):
    """:func:`assess` on a solution file's reduced vector.

    Parameters
    ----------
    solution : xarray.Dataset
        A solution (``results/solutions/...nc``, :mod:`rotorstudy.solution`) with ``time``,
        ``reduced`` and ``reduced_target`` on ``(time, reduced_state)``, in SI / rad.
    spec : PerformanceSpec

    Returns
    -------
    PerformanceResult
    """
    names = [str(n) for n in solution["reduced_state"].values]
    achieved = np.asarray(solution["reduced"].transpose("time", "reduced_state").values)
    target = np.asarray(solution["reduced_target"].transpose("time", "reduced_state").values)
    values = {n: achieved[:, i] for i, n in enumerate(names)}
    targets = {n: target[:, i] for i, n in enumerate(names)}
    return assess(solution["time"].values, values, targets, spec)
