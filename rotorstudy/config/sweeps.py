"""The sweep planner: the solves of the model-selection sweeps, their files and their starts.

A sweep (``sweeps.NAME`` in the configuration) changes one parameter of one configured manoeuvre
over a list of values (the *points*) and solves every point with every listed model on one grid.
Each (point, model) is one solve and one file, :data:`SWEEP_POINT_PATH`; the sweep's points are
gathered into :data:`SWEEP_PATH` (dimensions model and value) and tabulated per sweep
(:data:`SWEEP_TABLE`); the map and the summary over every sweep are :data:`SWEEP_FIGURES` and
:data:`SWEEP_SUMMARY_TABLE`. This module is the single source of those paths (the rules of
``workflow/rules/sweeps.smk`` and rule all import them).

Parameters (:data:`PARAMETERS`):

- ``amplitude``: the manoeuvre's ``amplitude`` (bob-up height [m], slalom lateral offset [m], turn
  heading [deg]; the scale factor of a user-defined manoeuvre [-]);
- ``duration``: the horizon ``t_final`` [s]; every phase time (``t_entry`` ... ``t_finish``)
  scales with it, so the manoeuvre keeps its shape and its amplitude and is flown faster or
  slower (built-in types only).

A point's start is written per model in ``starts`` (:class:`SweepStart`): ``impulsive``; a
model, ``M1`` ... ``M4`` (that model's solution at the same point, e.g. M3 from M1, M4 from M2, as
the study does); ``neighbour`` (the same model's solution at the previous value in the list, the
first value impulsive); or ``neighbour:MODEL`` (likewise, the first value from MODEL at that
point). The warm-start sources are the jobs' inputs, so Snakemake orders the solves.

Everything here expects a configuration that passed :func:`rotorstudy.config.validate_config`,
except :func:`sweep_point_entry`, :func:`value_tag` and :meth:`SweepStart.parse`, which the rules
use to check it.
"""
from __future__ import annotations

import copy
import re
from dataclasses import dataclass
from pathlib import Path

from rotorstudy.config.plan import LINEAR_PATH, TRIM_PATH, maneuver_flight
from rotorstudy.config.slices import solve_input_slices, solve_slice
from rotorstudy.errors import ConfigError
from rotorstudy.maneuvers import BUILTIN_TYPES, PAPER_DEFAULTS, TIME_KEYS

__all__ = [
    "PARAMETERS", "SWEEP_FIGURES", "SWEEP_PATH", "SWEEP_POINT_BENCHMARK", "SWEEP_POINT_LOG",
    "SWEEP_POINT_PATH", "SWEEP_SUMMARY_TABLE", "SWEEP_TABLE", "SweepStart", "VALUE_TAG_PATTERN",
    "parameter_unit", "sweep_base_value", "sweep_jobs", "sweep_name_pattern", "sweep_point_entry",
    "sweep_point_inputs", "sweep_point_job", "sweep_point_paths", "sweep_point_slice", "sweep_targets", "value_tag",
]

# ---------------------------------------------------------------------------------- templates
#: one solve of a sweep: model ``model`` at the point whose value is written ``value``
#: (:func:`value_tag`)
SWEEP_POINT_PATH = "results/sweeps/{sweep}/{model}-{value}.nc"
SWEEP_POINT_LOG = "logs/sweeps/{sweep}/{model}-{value}.log"
SWEEP_POINT_BENCHMARK = "benchmarks/out/sweeps/{sweep}/{model}-{value}.tsv"
#: a sweep's points gathered: dimensions (model, value)
SWEEP_PATH = "results/sweeps/{sweep}.nc"
#: a sweep's table, ``ext`` csv or md
SWEEP_TABLE = "results/tables/sweep_{sweep}.{ext}"
#: over every sweep: up to which value each model stays within tolerance
SWEEP_SUMMARY_TABLE = "results/tables/sweeps_summary.{ext}"
#: over every sweep: the map (differences to the reference and cost per solve) and the summary
SWEEP_FIGURES = {"map": "results/figures/sweep_map.png",
                 "summary": "results/figures/sweep_summary.png"}
#: how a value is written in a file name: an optional minus, digits, an optional decimal part
VALUE_TAG_PATTERN = r"-?[0-9]+(\.[0-9]+)?"

#: the parameters a sweep can change, with the unit of their values (per manoeuvre type)
PARAMETERS = {
    "amplitude": "the manoeuvre's amplitude: bob-up height [m], slalom lateral offset [m], turn "
                 "heading [deg], user types: scale factor [-]",
    "duration": "the horizon t_final [s]; every phase time scales with it (built-in types)",
}
_AMPLITUDE_UNITS = {"bobup": "m", "slalom": "m", "turn": "deg"}
_MODEL = re.compile(r"M[1-4]")


def sweep_name_pattern(cfg):
    """The ``sweep`` wildcard's regular expression: exactly the configured sweep names (one that
    never matches if there are none)."""
    return "|".join(re.escape(name) for name in cfg.get("sweeps", {})) or "(?!)"


def value_tag(value):
    """How a sweep value is written in its file names (``15.0`` -> ``15``, ``2.5`` -> ``2.5``).

    Parameters
    ----------
    value : float
        A sweep value (in the parameter's unit).

    Returns
    -------
    str
        Up to 10 significant digits, without a trailing ``.0``; it matches
        :data:`VALUE_TAG_PATTERN` unless the value needs an exponent (the rules refuse those).
    """
    value = float(value)
    if value == int(value) and abs(value) < 1e10:
        return str(int(value))
    return format(value, ".10g")


def parameter_unit(maneuver_type, parameter):
    """Unit of a sweep parameter's values for a manoeuvre type (``m``, ``deg``, ``s``, ``1``)."""
    if parameter == "duration":
        return "s"
    return _AMPLITUDE_UNITS.get(maneuver_type, "1")


# ---------------------------------------------------------------------------------- points
def sweep_point_entry(entry, parameter, value):
    """The manoeuvre entry of one sweep point: ``entry`` with ``parameter`` set to ``value``.

    Parameters
    ----------
    entry : dict
        The configured manoeuvre (``maneuvers.NAME``); not modified.
    parameter : {'amplitude', 'duration'}
        What the sweep changes (:data:`PARAMETERS`).
    value : float
        The amplitude [m, deg or -] or the horizon t_final [s].

    Returns
    -------
    dict
        A copy of ``entry``. For ``duration`` every phase time and ``t_final`` (the paper's
        Table 2 values where the entry leaves them out) times ``value / t_final``.

    Raises
    ------
    ConfigError
        For an unknown parameter, or ``duration`` on a user-defined manoeuvre.
    """
    out = copy.deepcopy(dict(entry))
    if parameter == "amplitude":
        out["amplitude"] = float(value)
        return out
    if parameter != "duration":
        raise ConfigError(f"parameter: got {parameter!r}; allowed: " + ", ".join(PARAMETERS))
    mtype = out.get("type")
    if mtype not in BUILTIN_TYPES:
        raise ConfigError(f"parameter: got 'duration' for a manoeuvre of type {mtype!r}; "
                          "allowed: amplitude (duration scales the phase times of the built-in "
                          "types " + ", ".join(BUILTIN_TYPES) + " only)")
    merged = dict(PAPER_DEFAULTS[mtype], **out)
    factor = float(value) / float(merged["t_final"])
    for key in TIME_KEYS[mtype] + ("t_final",):
        out[key] = float(merged[key]) * factor
    out["t_final"] = float(value)                     # exactly, not base * (value / base)
    return out


def sweep_base_value(cfg, sweep):
    """The configured manoeuvre's own value of the sweep's parameter (amplitude or t_final)."""
    sw = cfg["sweeps"][sweep]
    entry = cfg["maneuvers"][sw["maneuver"]]
    key = "t_final" if sw["parameter"] == "duration" else "amplitude"
    merged = dict(PAPER_DEFAULTS.get(entry["type"], {}), **entry)
    return float(merged.get(key, 1.0))


def _value(cfg, sweep, tag):
    """The sweep value written ``tag`` (ConfigError if the sweep has none)."""
    for value in cfg["sweeps"][sweep]["values"]:
        if value_tag(value) == str(tag):
            return float(value)
    raise ConfigError(f"sweeps.{sweep}.values: no value written {tag!r}; configured: "
                      + ", ".join(value_tag(v) for v in cfg["sweeps"][sweep]["values"]))


def sweep_point_slice(cfg, sweep, tag):
    """The part of the configuration one point of a sweep depends on (its solves' ``params``).

    The :func:`rotorstudy.config.solve_slice` of the point's manoeuvre (the entry with the
    sweep's parameter set, :func:`sweep_point_entry`), the sweep's iteration limit, and a
    ``sweep_point`` section (sweep, parameter, value, NS, NI) that the solution file records.

    Parameters
    ----------
    cfg : dict
        Validated configuration.
    sweep : str
        Name under ``sweeps``.
    tag : str or float
        The point's value, or its :func:`value_tag`.

    Returns
    -------
    dict
    """
    sw = cfg["sweeps"][sweep]
    value = _value(cfg, sweep, value_tag(tag) if not isinstance(tag, str) else tag)
    man = sw["maneuver"]
    point = dict(cfg, maneuvers=dict(cfg["maneuvers"]))
    point["maneuvers"][man] = sweep_point_entry(cfg["maneuvers"][man], sw["parameter"], value)
    out = solve_slice(point, man)
    if "max_iterations" in sw:
        out["solve"]["max_iterations"] = int(sw["max_iterations"])
    out["sweep_point"] = {"sweep": sweep, "maneuver": man, "parameter": sw["parameter"],
                          "value": value, "ns": int(sw["ns"]), "ni": int(sw["ni"])}
    return out


# ---------------------------------------------------------------------------------- starts
@dataclass(frozen=True)
class SweepStart:
    """The start policy of one model in a sweep (``sweeps.NAME.starts.MODEL``).

    Parameters
    ----------
    kind : {'impulsive', 'model', 'neighbour'}
        Impulsive; another model's solution at the same point; the same model's solution at the
        previous value.
    model : str, optional
        ``model``: the source model. ``neighbour``: the source of the first value (None:
        impulsive).
    """

    kind: str
    model: str | None = None

    @classmethod
    def parse(cls, text):
        """The policy written ``text``: ``impulsive``, ``M1`` ... ``M4``, ``neighbour`` or
        ``neighbour:MODEL`` (ConfigError otherwise)."""
        text = str(text)
        if text == "impulsive":
            return cls("impulsive")
        if _MODEL.fullmatch(text):
            return cls("model", text)
        if text == "neighbour":
            return cls("neighbour")
        if text.startswith("neighbour:") and _MODEL.fullmatch(text[len("neighbour:"):]):
            return cls("neighbour", text[len("neighbour:"):])
        raise ConfigError(f"start: got {text!r}; allowed: impulsive, a model (M1 ... M4: its "
                          "solution at the same point), neighbour or neighbour:MODEL (the "
                          "previous value's solution of the same model)")

    def source(self, model, tags, index):
        """``(model, tag)`` of the solve that starts point ``index`` of ``model``; None if it
        starts impulsively (``tags``: the sweep's value tags in order)."""
        if self.kind == "model":
            return (self.model, tags[index])
        if self.kind == "neighbour":
            if index > 0:
                return (model, tags[index - 1])
            return (self.model, tags[0]) if self.model else None
        return None

    def __str__(self):
        if self.kind == "model":
            return self.model
        return self.kind + (f":{self.model}" if self.kind == "neighbour" and self.model else "")


def _start_of(sw, model):
    return SweepStart.parse(sw.get("starts", {}).get(model, "impulsive"))


def sweep_jobs(cfg, sweep=None):
    """Every solve of the sweeps (or of one), in an order that puts each after its source.

    Parameters
    ----------
    cfg : dict
        Validated configuration.
    sweep : str, optional
        Only this sweep.

    Returns
    -------
    list of dict
        ``{"sweep", "model", "value", "tag", "path", "start", "source"}``: ``start`` the
        model's :class:`SweepStart` as written, ``source`` the path of the warm-start solution
        (None: impulsive). Per sweep, values in configuration order, then models in order; a
        job whose source comes later in that order (M3 from M4) is moved after it.
    """
    out = []
    names = [sweep] if sweep is not None else list(cfg.get("sweeps", {}))
    for name in names:
        sw = cfg["sweeps"][name]
        tags = [value_tag(v) for v in sw["values"]]
        jobs = {}
        for i, tag in enumerate(tags):
            for model in sw["models"]:
                start = _start_of(sw, model)
                src = start.source(model, tags, i)
                jobs[(model, tag)] = {
                    "sweep": name, "model": model, "value": float(sw["values"][i]), "tag": tag,
                    "path": SWEEP_POINT_PATH.format(sweep=name, model=model, value=tag),
                    "start": str(start),
                    "source": None if src is None else SWEEP_POINT_PATH.format(
                        sweep=name, model=src[0], value=src[1]),
                    "_src": src}
        out += _dependency_order(jobs)
    for job in out:
        job.pop("_src", None)
    return out


def _dependency_order(jobs):
    """The jobs (dict by (model, tag)) with every source before the jobs it starts."""
    done, ordered = set(), []

    def visit(key, stack):
        if key in done or key in stack or key not in jobs:
            return                                    # cycles are refused by the rules
        src = jobs[key]["_src"]
        if src is not None:
            visit(src, stack | {key})
        done.add(key)
        ordered.append(jobs[key])

    for key in jobs:
        visit(key, frozenset())
    return ordered


def sweep_point_job(cfg, sweep, model, tag):
    """The :func:`sweep_jobs` entry of one solve (ConfigError if the sweep does not plan it)."""
    for job in sweep_jobs(cfg, sweep):
        if job["model"] == model and job["tag"] == str(tag):
            return job
    raise ConfigError(f"sweeps.{sweep}: plans no solve of {model} at value {tag!r}")


def sweep_point_inputs(cfg, sweep, model, tag):
    """The files one sweep solve reads: the trim and linear model of the manoeuvre's start
    flight and, for a warm start, the source solution (``{"trim", "linear"[, "warm"]}``)."""
    flight = maneuver_flight(cfg, cfg["sweeps"][sweep]["maneuver"])
    inputs = {"trim": TRIM_PATH.format(flight=flight), "linear": LINEAR_PATH.format(flight=flight)}
    source = sweep_point_job(cfg, sweep, model, tag)["source"]
    if source is not None:
        inputs["warm"] = source
    return inputs


def sweep_point_input_slices(cfg, sweep, model, tag):
    """What the input files of one sweep solve were written with, so that the solve can check
    them (:func:`rotorstudy.sweep.read_point_inputs`): ``{"trim": trim_slice, "linear":
    linear_slice}`` of the manoeuvre's start flight and, for a warm start, ``"warm"``: the
    source solve's :func:`sweep_point_slice` and ``"source"``: its ``{"sweep", "model",
    "value"}``."""
    out = solve_input_slices(cfg, cfg["sweeps"][sweep]["maneuver"])
    del out["warm"]                                 # a sweep's warm start is a sweep solve
    job = sweep_point_job(cfg, sweep, model, tag)
    if job["source"] is not None:
        src_model, src_tag = Path(job["source"]).stem.split("-", 1)
        out["warm"] = sweep_point_slice(cfg, sweep, src_tag)
        out["source"] = {"sweep": sweep, "model": src_model,
                         "value": float(_value(cfg, sweep, src_tag))}
    return out


def sweep_point_paths(cfg, sweep):
    """The solution files of one sweep, values in configuration order, then models."""
    sw = cfg["sweeps"][sweep]
    return [SWEEP_POINT_PATH.format(sweep=sweep, model=model, value=value_tag(v))
            for v in sw["values"] for model in sw["models"]]


def sweep_targets(cfg):
    """What rule all builds for the sweeps: every sweep's file and tables, the summary table
    and the two figures (nothing without a ``sweeps`` section)."""
    names = list(cfg.get("sweeps", {}))
    if not names:
        return []
    out = [SWEEP_PATH.format(sweep=name) for name in names]
    out += [SWEEP_TABLE.format(sweep=name, ext=ext) for name in names for ext in ("csv", "md")]
    out += [SWEEP_SUMMARY_TABLE.format(ext=ext) for ext in ("csv", "md")]
    return out + list(SWEEP_FIGURES.values())
