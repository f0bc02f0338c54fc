"""The cross-field rules: what the schemas cannot express, as one list of rule functions.

Each rule takes a :class:`Context` (a configuration and/or an aircraft file that passed its
schema) and returns its problems, one line each in the form of :func:`~.schema.problem`
(``dotted.key: got VALUE; allowed: WHAT (note)``). :data:`RULES` lists them all; a rule's
``target`` says which document it checks (``config`` or ``aircraft``). Every rule runs on its
own (none assumes another passed), so one validation reports every problem at once. The rules
of the solves (runs, starts, grids, control limits) live in :mod:`.solve_rules`.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from rotorstudy.config.bounds import BOUND_RULES, HORIZON_MAX, HORIZON_MIN, horizon_of
from rotorstudy.config.reader import read_yaml
from rotorstudy.config.references import reference_file_problems
from rotorstudy.config.schema import format_value, problem, schema_problems
from rotorstudy.config.solve_rules import (
    continuation_fractions, control_limit_order, control_limits_linear_only, grid_sizes, one_start_per_run,
    run_maneuvers, solves_need_linearize, study_iteration_limits, warm_start_cycles,
    warm_starts_planned,
)
from rotorstudy.config.sweep_rules import (
    sweep_definitions, sweep_points, sweep_schema, sweep_starts,
)
from rotorstudy.config.defaults import SELECTABLE
from rotorstudy.errors import ConfigError
from rotorstudy.maneuvers import maneuver_problems

__all__ = ["RULES", "Context", "Rule", "aircraft_problems", "run_rules", "with_overrides"]


@dataclass
class Context:
    """What the rules check.

    Parameters
    ----------
    cfg : dict, optional
        A configuration that passed its schema.
    base_dir : pathlib.Path, optional
        Directory relative paths of the configuration are resolved against.
    aircraft : dict, optional
        An aircraft file's content that passed its schema.
    aircraft_source : str, optional
        What the aircraft's key paths start with, e.g. ``aircraft[config/aircraft/bo105.yaml]``.
    """

    cfg: dict | None = None
    base_dir: Path = Path(".")
    aircraft: dict | None = None
    aircraft_source: str = "aircraft"


@dataclass(frozen=True)
class Rule:
    """One cross-field rule: ``check(context) -> list of problem lines``.

    ``alone``: when the rule finds a problem, it is reported alone and no later rule runs (a
    plan too large to check quickly, :func:`rotorstudy.config.bounds.plan_size`).
    """

    target: str
    check: Callable[[Context], list]
    alone: bool = False

    @property
    def name(self):
        """The rule's function name (str)."""
        return self.check.__name__


def _resolve(base_dir, value):
    path = Path(value)
    return path if path.is_absolute() else Path(base_dir) / path


def _is_file(path):
    try:
        return path.is_file()
    except (OSError, ValueError):  # e.g. a NUL byte or an over-long name
        return False


# ------------------------------------------------------------------------------ config rules
def linearize_flights(ctx):
    """``linearize.flights`` are configured flights; ``table_flight`` is one of them."""
    problems, flights = [], list(ctx.cfg["flights"])
    lin = ctx.cfg.get("linearize", {})
    for i, name in enumerate(lin.get("flights", [])):
        if name not in flights:
            problems.append(problem(f"linearize.flights[{i}]", name,
                                    "one of " + ", ".join(flights)))
    name = lin.get("table_flight")
    if name is not None and name not in lin.get("flights", []):
        problems.append(problem("linearize.table_flight", name, "one of linearize.flights ("
                                + ", ".join(lin.get("flights", [])) + ")"))
    return problems


def derivative_speeds(ctx):
    """``validation.derivative_speeds_kt`` are among ``validation.speeds_kt``."""
    val = ctx.cfg.get("validation", {})
    speeds = val.get("speeds_kt", [])
    return [problem(f"validation.derivative_speeds_kt[{i}]", v, "one of validation.speeds_kt ("
                    + ", ".join(f"{s:g}" for s in speeds) + ")")
            for i, v in enumerate(val.get("derivative_speeds_kt", [])) if v not in speeds]


def validation_tolerances(ctx):
    """``validation.tolerances.relaxed_band_kt`` is [low, high] with low <= high."""
    band = ctx.cfg.get("validation", {}).get("tolerances", {}).get("relaxed_band_kt")
    if band is None or band[0] <= band[1]:
        return []
    return [problem("validation.tolerances.relaxed_band_kt", band,
                    "[low, high] with low <= high", "the band of the relaxed tolerances [kt]")]


def maneuver_entries(ctx):
    """Each manoeuvre builds (:func:`rotorstudy.maneuvers.maneuver_problems`, the one
    validator): its type's keys and the required ones, a configured start flight, phase times in
    order (``0 <= t_entry < ... <= t_final``), finite values, the profiles of a user-defined
    one (breakpoints or table times increasing inside the horizon, one coefficient list per
    piece, continuous pieces, an angle unit only for an angular state), weights by name."""
    flights = list(ctx.cfg["flights"])
    problems = []
    for name, entry in ctx.cfg.get("maneuvers", {}).items():
        horizon = horizon_of(entry)
        if horizon is not None and not HORIZON_MIN <= horizon <= HORIZON_MAX:
            continue                                  # reported by bounds.horizons
        problems += maneuver_problems(name, entry, flights)
    return problems


def paths_inside(ctx):
    """``paths`` roots stay inside the working directory: relative, without ``..``."""
    return [problem(f"paths.{key}", value, "a directory inside the working directory (no "
                    "'..' component)")
            for key, value in (ctx.cfg.get("paths") or {}).items()
            if ".." in value.replace("\\", "/").split("/")]


#: the sections whose names become file names side by side (results/trim/NAME.nc,
#: results/solutions/NAME/, results/sweeps/NAME.nc)
NAMED_SECTIONS = ("flights", "maneuvers", "sweeps")


def names_distinct_ignoring_case(ctx):
    """Names of one section differ in more than letter case: ``hover`` and ``Hover`` are one
    file on a case-insensitive file system (macOS's and Windows' defaults), where the second
    job would overwrite the first one's file."""
    problems = []
    for section in NAMED_SECTIONS:
        seen = {}
        for name in ctx.cfg.get(section) or {}:
            first = seen.setdefault(name.casefold(), name)
            if first != name:
                problems.append(problem(f"{section}.{name}", name, f"a name that differs from "
                                        f"{first!r} in more than letter case (both would be "
                                        "one file on a case-insensitive file system)"))
    return problems


def selection_names(ctx):
    """``select`` names entries that exist in the sections it subsets."""
    problems = []
    for key, names in (ctx.cfg.get("select") or {}).items():
        section = ctx.cfg
        for part in SELECTABLE[key]:
            section = section.get(part) or {} if isinstance(section, dict) else {}
        known = list(section)
        problems += [problem(f"select.{key}[{i}]", name, "one of " + (", ".join(known) or
                             "(none configured under " + ".".join(SELECTABLE[key]) + ")"))
                     for i, name in enumerate(names) if name not in known]
    return problems


def _broyden_problems(sc):
    """Broyden updates need kept blocks: ``broyden`` with ``reuse >= 1`` (M1, M2) and
    ``nonlinear_broyden`` with ``nonlinear_reuse >= 1`` (M3, M4). The section's defaults are set
    before the rules run (``nonlinear_broyden`` true, ``nonlinear_reuse`` 4): a message about a
    key the user did not write says it carries its default."""
    why = "Broyden updates the blocks kept between rebuilds; with none kept it can do nothing"
    problems = []
    for prefix, models in (("", "M1, M2"), ("nonlinear_", "M3, M4")):
        broyden, reuse = sc.get(prefix + "broyden"), sc.get(prefix + "reuse", 0)
        if broyden and reuse < 1:
            problems.append(problem(f"solve.{prefix}broyden", True,
                                    f"only with solve.{prefix}reuse >= 1 (got {reuse}), or "
                                    f"solve.{prefix}broyden: false", f"{models}: {why}"))
    return problems


def solver_settings(ctx):
    """Broyden updates need kept blocks (:func:`_broyden_problems`); the smallest damping is at
    most the first."""
    sc = ctx.cfg.get("solve")
    if sc is None:
        return []
    problems = _broyden_problems(sc)
    damping = sc.get("damping", {})
    if damping.get("minimum", 0) > damping.get("initial", 1):
        problems.append(problem("solve.damping.minimum", damping["minimum"],
                                f"at most solve.damping.initial ({damping['initial']!r})"))
    return problems


def input_files(ctx):
    """The files the configuration names exist (aircraft, validation reference data)."""
    problems = []
    path = _resolve(ctx.base_dir, ctx.cfg["aircraft"])
    if not _is_file(path):
        problems.append(f"aircraft: got {format_value(ctx.cfg['aircraft'])}; allowed: the path "
                        f"of an existing aircraft YAML file (looked for {str(path)!r})")
    for key in ("reference", "trim_reference"):
        if key not in ctx.cfg.get("validation", {}):
            continue
        value = ctx.cfg["validation"][key]
        ref = _resolve(ctx.base_dir, value)
        if not _is_file(ref):
            problems.append(f"validation.{key}: got {format_value(value)}; allowed: the path "
                            f"of an existing YAML file (looked for {str(ref)!r})")
    return problems


def aircraft_file(ctx):
    """The aircraft file is valid: read without duplicate keys, its schema
    (``workflow/schemas/aircraft.schema.yaml``) and the aircraft rules; and so is each of
    ``validation.variants`` applied to it (checked only on a valid file)."""
    path = _resolve(ctx.base_dir, ctx.cfg["aircraft"])
    if not _is_file(path):
        return []                                     # reported by input_files
    source = f"aircraft[{ctx.cfg['aircraft']}]"
    try:
        data = read_yaml(path, "aircraft file", label=source)
    except ConfigError as exc:
        return [str(exc)]
    problems = aircraft_problems(data, source)
    if problems:
        return problems                               # the variants build on a valid file
    return _variant_problems(ctx.cfg.get("validation", {}).get("variants") or {}, data)


def with_overrides(data, overrides):
    """A copy of an aircraft file's content with ``{section: {key: value}}`` overrides applied
    (sections copied, ``data`` untouched)."""
    out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in data.items()}
    for sec, block in (overrides or {}).items():
        out.setdefault(sec, {}).update(block)
    return out


def _variant_problems(variants, data):
    """Each of ``validation.variants`` applied to the (valid) aircraft file ``data`` passes the
    aircraft schema and rules, keys named from the variant (validation.variants.NAME...)."""
    problems = []
    sections = [k for k, v in data.items() if isinstance(v, dict)]
    for name, overrides in variants.items():
        if name == "configured":
            problems.append(problem("validation.variants.configured", overrides, "another "
                                    "name: 'configured' is the variants table's column of the "
                                    "aircraft file as it stands"))
            continue
        unknown = [sec for sec in overrides if sec not in sections]
        problems += [problem(f"validation.variants.{name}.{sec}", overrides[sec],
                             "a section of the aircraft file (" + ", ".join(sections) + ")")
                     for sec in unknown]
        known = {sec: block for sec, block in overrides.items() if sec not in unknown}
        problems += aircraft_problems(with_overrides(data, known), f"validation.variants.{name}")
    return problems


def reference_files(ctx):
    """The validation stage's reference files are readable and in their layout
    (:mod:`rotorstudy.config.references`), and the published model has every speed of
    ``validation.speeds_kt`` (a speed it lacks has nothing to be validated against)."""
    problems = []
    val = ctx.cfg.get("validation", {})
    for key in ("reference", "trim_reference"):
        value = val.get(key)
        path = None if value is None else _resolve(ctx.base_dir, value)
        if path is None or not _is_file(path):         # reported by input_files
            continue
        data, found = reference_file_problems(path, key, f"validation.{key}[{value}]")
        problems += found
        if key == "reference" and data is not None and not found:
            published = [float(v) for v in data["speeds_kt"]]
            problems += [problem(f"validation.speeds_kt[{i}]", speed, "one of the reference's "
                                 f"speeds_kt ({', '.join(f'{v:g}' for v in published)}, "
                                 f"validation.reference[{value}])")
                         for i, speed in enumerate(val.get("speeds_kt", []))
                         if not any(abs(float(speed) - v) < 1e-9 for v in published)]
    return problems


# ---------------------------------------------------------------------------- aircraft rules
def hinge_offset(ctx):
    """The hinge offset matches the flap model: 0 on a centre spring, > 0 on an offset hinge."""
    mr, src = ctx.aircraft["main_rotor"], ctx.aircraft_source
    ratio = mr["hinge_offset_ratio"]
    if mr["hinge"] == "centre_spring" and ratio != 0.0:
        return [f"{src}.main_rotor.hinge_offset_ratio: got {ratio!r} with hinge: centre_spring; "
                "allowed: 0 (or set hinge: offset_hinge)"]
    if mr["hinge"] == "offset_hinge" and ratio <= 0.0:
        return [f"{src}.main_rotor.hinge_offset_ratio: got {ratio!r} with hinge: offset_hinge; "
                "allowed: a number in (0, 1)"]
    return []


def inertia(ctx):
    """The inertia tensor is positive definite: Ixz^2 < Ixx Izz."""
    af = ctx.aircraft["airframe"]
    if af["Ixx"] * af["Izz"] - af["Ixz"] ** 2 <= 0:
        return [problem(f"{ctx.aircraft_source}.airframe.Ixz", af["Ixz"],
                        "Ixz^2 < Ixx Izz", "positive-definite inertia [kg m^2]")]
    return []


#: every cross-field rule, in the order their problems are listed
RULES = (
    *(Rule("config", check, alone) for check, alone in BOUND_RULES),  # config/bounds.py, first
    Rule("config", linearize_flights),
    Rule("config", derivative_speeds),
    Rule("config", validation_tolerances),
    Rule("config", maneuver_entries),
    Rule("config", names_distinct_ignoring_case),
    Rule("config", selection_names),
    Rule("config", paths_inside),
    Rule("config", solver_settings),
    Rule("config", run_maneuvers),
    Rule("config", one_start_per_run),
    Rule("config", warm_starts_planned),
    Rule("config", warm_start_cycles),
    Rule("config", study_iteration_limits),
    Rule("config", control_limits_linear_only),
    Rule("config", control_limit_order),
    Rule("config", continuation_fractions),
    Rule("config", grid_sizes),
    Rule("config", solves_need_linearize),
    # the model-selection sweeps (rotorstudy/config/sweep_rules.py)
    Rule("config", sweep_schema),
    Rule("config", sweep_definitions),
    Rule("config", sweep_points),
    Rule("config", sweep_starts),
    Rule("config", input_files),
    Rule("config", aircraft_file),
    Rule("config", reference_files),
    Rule("aircraft", hinge_offset),
    Rule("aircraft", inertia),
)


def run_rules(ctx, target):
    """The problems of every rule of ``target`` (``config`` or ``aircraft``) on ``ctx``; those
    of an ``alone`` rule that finds any, without running the rules after it."""
    problems = []
    for rule in RULES:
        if rule.target != target:
            continue
        found = rule.check(ctx)
        if found and rule.alone:
            return problems + found
        problems += found
    return problems


def aircraft_problems(data, source="aircraft"):
    """Every problem of an aircraft file's content: its schema, then the aircraft rules.

    Parameters
    ----------
    data : object
        The parsed aircraft YAML.
    source : str, optional
        What the key paths start with, e.g. ``aircraft[config/aircraft/bo105.yaml]``.

    Returns
    -------
    list of str
    """
    problems = schema_problems(data, "aircraft", prefix=source)
    if problems:
        return problems
    return run_rules(Context(aircraft=data, aircraft_source=source), "aircraft")
