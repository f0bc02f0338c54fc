"""The cross-field rules: what the schemas cannot express, as one list of rule functions.

Each rule takes a :class:`Context` (a configuration and/or an aircraft file that passed its
schema) and returns its problems, one line each in the form of :func:`~.schema.problem`
(``dotted.key: got VALUE; allowed: WHAT (note)``). :data:`RULES` lists them all; a rule's
``target`` says which document it checks (``config`` or ``aircraft``). Every rule runs on its
own (none assumes another passed), so one validation reports every problem at once.
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from rotorstudy.config.plan import (
    RUN_NAME, RUN_STUDIES, START_STUDIES, Start, as_list, expand_run, start_study_runs,
)
from rotorstudy.config.reader import read_yaml
from rotorstudy.config.schema import format_value, problem, schema_problems
from rotorstudy.config.sweep_rules import (
    sweep_definitions, sweep_points, sweep_schema, sweep_starts,
)
from rotorstudy.errors import ConfigError
from rotorstudy.maneuvers import entry_problems, maneuver_from_config

__all__ = ["RULES", "SOLVER_MANEUVER_KEYS", "Context", "Rule", "aircraft_problems", "run_rules"]

#: keys of a manoeuvre entry that the solver reads (not rotorstudy.maneuvers)
SOLVER_MANEUVER_KEYS = ("weights", "terminal")
#: the models whose solver has no control limits (rotorstudy.solve refuses them too)
_NO_LIMIT_MODELS = ("M3", "M4")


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
    """One cross-field rule: ``check(context) -> list of problem lines``."""

    target: str
    check: Callable[[Context], list]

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


def _run_entries(cfg):
    """``(key path, entry)`` of every grids entry and run study."""
    sc = cfg.get("solve", {})
    where = [(f"solve.grids[{i}]", run) for i, run in enumerate(sc.get("grids", []))]
    return where + [(f"solve.{key}", sc[key]) for key in RUN_STUDIES if key in sc]


def _planned_starts(cfg):
    """``{(maneuver, model, ns, ni): (start as written, key path)}``, the first of each."""
    starts = {}
    for path, run in _run_entries(cfg):
        for key in expand_run(run):
            starts.setdefault(key[:4], (key[4], path))
    return starts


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


def _plain(entry):
    return {k: v for k, v in entry.items() if k not in SOLVER_MANEUVER_KEYS}


def maneuver_entries(ctx):
    """Each manoeuvre has its type's keys (:data:`rotorstudy.maneuvers.TYPE_KEYS`), the required
    ones, and starts from a configured flight condition."""
    flights = list(ctx.cfg["flights"])
    return [line for name, entry in ctx.cfg.get("maneuvers", {}).items()
            for line in entry_problems(name, entry, flights, extra_keys=SOLVER_MANEUVER_KEYS)]


def maneuver_definitions(ctx):
    """Each manoeuvre builds: phase times in order (``0 <= t_entry < ... <= t_final``), finite
    values, and the profile of a user-defined one (breakpoints or table times increasing inside
    the horizon, one coefficient list per piece, continuous pieces, an angle unit only for an
    angular state)."""
    flights = list(ctx.cfg["flights"])
    problems = []
    for name, entry in ctx.cfg.get("maneuvers", {}).items():
        if entry_problems(name, entry, flights, extra_keys=SOLVER_MANEUVER_KEYS):
            continue                                  # reported by maneuver_entries
        try:
            maneuver_from_config(name, _plain(entry), known_starts=flights)
        except ConfigError as exc:
            problems.append(str(exc))
    return problems


def solver_settings(ctx):
    """Broyden updates need kept blocks; the smallest damping is at most the first."""
    sc, problems = ctx.cfg.get("solve"), []
    if sc is None:
        return problems
    if sc.get("broyden") and sc.get("reuse", 0) < 1:
        problems.append("solve.broyden: got True; allowed: only with solve.reuse >= 1 "
                        "(Broyden updates the blocks kept between rebuilds)")
    if sc.get("nonlinear_broyden", sc.get("broyden")) and sc.get(
            "nonlinear_reuse", sc.get("reuse", 0)) < 1:
        problems.append("solve.nonlinear_broyden: got True; allowed: only with "
                        "solve.nonlinear_reuse >= 1 (Broyden updates the blocks kept between "
                        "rebuilds)")
    damping = sc.get("damping", {})
    if damping.get("minimum", 0) > damping.get("initial", 1):
        problems.append(problem("solve.damping.minimum", damping["minimum"],
                                f"at most solve.damping.initial ({damping['initial']!r})"))
    return problems


def run_maneuvers(ctx):
    """Every run and study names configured manoeuvres."""
    maneuvers, sc = ctx.cfg.get("maneuvers", {}), ctx.cfg.get("solve", {})
    allowed = "one of " + (", ".join(maneuvers) or "(no maneuvers configured)")
    problems = [problem(f"solve.{key}.maneuver", sc[key]["maneuver"], allowed)
                for key in START_STUDIES if key in sc and sc[key]["maneuver"] not in maneuvers]
    for path, run in _run_entries(ctx.cfg):
        problems += [problem(f"{path}.maneuver", name, allowed)
                     for name in as_list(run["maneuver"]) if name not in maneuvers]
    return problems


def one_start_per_run(ctx):
    """One (manoeuvre, model, NS, NI) has one start: it is one solution file."""
    problems, starts = [], {}
    for path, run in _run_entries(ctx.cfg):
        for key in expand_run(run):
            old = starts.setdefault(key[:4], (key[4], path))
            if old[0] != key[4]:
                name = RUN_NAME.format(model=key[1], ns=key[2], ni=key[3])
                problems.append(f"{path}: {key[0]} {name} has start {key[4]!r} here but "
                                f"{old[0]!r} in {old[1]}; one start per solution file")
    return problems


def _warm_problem(path, start, own, planned):
    """The problem of one warm start (``start`` as written) of a run in ``own``, or None."""
    source = Start.parse(start, own[0][0]) if start.startswith("warm:") else None
    if source is None:
        return None
    if source.source_key in own:
        return problem(path, start, "a start from another run (a solve cannot start from "
                                    "itself)")
    if source.source_key not in planned:
        return problem(path, start, f"a configured run of manoeuvre {source.maneuver!r} (add "
                                    f"{source.model} NS{source.ns} NI{source.ni} to solve.grids)")
    return None


def warm_starts_planned(ctx):
    """A warm start names another configured run of the same manoeuvre."""
    maneuvers, sc = ctx.cfg.get("maneuvers", {}), ctx.cfg.get("solve", {})
    planned = _planned_starts(ctx.cfg)
    problems = []
    for key, (start, path) in planned.items():
        if key[0] in maneuvers:
            problems.append(_warm_problem(f"{path}.start", start, [key], planned))
    for study in START_STUDIES:
        st = sc.get(study)
        if not st or st["maneuver"] not in maneuvers:
            continue
        own = [(st["maneuver"], st["model"], int(ns), int(st["ni"])) for ns in as_list(st["ns"])]
        problems += [_warm_problem(f"solve.{study}.starts[{i}]", start, own, planned)
                     for i, start in enumerate(st["starts"])]
    return [p for p in problems if p is not None]


def warm_start_cycles(ctx):
    """Warm starts form no cycle (A from B, B from A): Snakemake could not order the solves."""
    planned = _planned_starts(ctx.cfg)
    source = {}
    for key, (start, _) in planned.items():
        if start.startswith("warm:"):
            src = Start.parse(start, key[0]).source_key
            if src in planned and src != key:
                source[key] = src
    problems, reported = [], set()
    for first in source:
        chain = [first]
        while chain[-1] in source and source[chain[-1]] not in chain:
            chain.append(source[chain[-1]])
        if chain[-1] not in source:
            continue                                  # ends at a run without a warm start
        cycle = chain[chain.index(source[chain[-1]]):]
        if frozenset(cycle) in reported:
            continue
        reported.add(frozenset(cycle))
        names = [f"{RUN_NAME.format(model=k[1], ns=k[2], ni=k[3])} ({planned[k][1]})"
                 for k in cycle + cycle[:1]]
        start, path = planned[cycle[0]]
        problems.append(problem(f"{path}.start", start,
                                "a start that does not lead back to this run (warm starts of "
                                f"manoeuvre {cycle[0][0]!r} form a cycle: "
                                + " from ".join(names) + ")"))
    return problems


def study_iteration_limits(ctx):
    """A file shared by both start studies has one iteration limit."""
    problems, limits = [], {}
    for study in START_STUDIES:
        for run in start_study_runs(ctx.cfg, study):
            if not run["own"]:
                continue
            old = limits.setdefault(run["path"], (run["max_iterations"], study))
            if old[0] != run["max_iterations"]:
                problems.append(f"solve.{study}.max_iterations: got {run['max_iterations']!r} "
                                f"for {run['path']}, but solve.{old[1]} has {old[0]!r} for it; "
                                "allowed: the same limit in both")
    return problems


def control_limits_linear_only(ctx):
    """``solve.control_limits_deg`` only while every run uses a linear model (M1, M2): the
    nonlinear models' control law has no limits (:func:`rotorstudy.solve.nonlinear_problem`
    refuses them too, but only inside the job)."""
    sc = ctx.cfg.get("solve", {})
    limits = sc.get("control_limits_deg")
    if not limits:
        return []
    users = [f"{path} ({model})" for path, run in _run_entries(ctx.cfg)
             for model in dict.fromkeys(as_list(run["model"])) if model in _NO_LIMIT_MODELS]
    users += [f"solve.{study} ({sc[study]['model']})" for study in START_STUDIES
              if study in sc and sc[study]["model"] in _NO_LIMIT_MODELS]
    if not users:
        return []
    return [problem("solve.control_limits_deg", limits,
                    "no limits while a run uses " + " or ".join(_NO_LIMIT_MODELS) + " (here: "
                    + ", ".join(users) + ")",
                    "control limits are implemented for the linear models only")]


def input_files(ctx):
    """The files the configuration names exist (aircraft, validation reference data)."""
    problems = []
    path = _resolve(ctx.base_dir, ctx.cfg["aircraft"])
    if not _is_file(path):
        problems.append(f"aircraft: got {format_value(ctx.cfg['aircraft'])}; allowed: the path "
                        f"of an existing aircraft YAML file (looked for {str(path)!r})")
    for key in ("reference", "flight_test"):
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
    (``workflow/schemas/aircraft.schema.yaml``) and the aircraft rules."""
    path = _resolve(ctx.base_dir, ctx.cfg["aircraft"])
    if not _is_file(path):
        return []                                     # reported by input_files
    source = f"aircraft[{ctx.cfg['aircraft']}]"
    try:
        data = read_yaml(path, "aircraft file", label=source)
    except ConfigError as exc:
        return [str(exc)]
    return aircraft_problems(data, source)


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
    Rule("config", linearize_flights),
    Rule("config", derivative_speeds),
    Rule("config", maneuver_entries),
    Rule("config", maneuver_definitions),
    Rule("config", solver_settings),
    Rule("config", run_maneuvers),
    Rule("config", one_start_per_run),
    Rule("config", warm_starts_planned),
    Rule("config", warm_start_cycles),
    Rule("config", study_iteration_limits),
    Rule("config", control_limits_linear_only),
    # the model-selection sweeps (rotorstudy/config/sweep_rules.py)
    Rule("config", sweep_schema),
    Rule("config", sweep_definitions),
    Rule("config", sweep_points),
    Rule("config", sweep_starts),
    Rule("config", input_files),
    Rule("config", aircraft_file),
    Rule("aircraft", hinge_offset),
    Rule("aircraft", inertia),
)


def run_rules(ctx, target):
    """The problems of every rule of ``target`` (``config`` or ``aircraft``) on ``ctx``."""
    return [line for rule in RULES if rule.target == target for line in rule.check(ctx)]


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
