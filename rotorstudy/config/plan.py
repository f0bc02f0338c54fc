"""The run planner: which solves a configuration asks for, their files and their starts.

This module is the single source of the paths of the solution files and of the names in them
(the rules in ``workflow/rules/*.smk``, the Snakefile's ``rule all`` and the reports import
the templates and functions below; nothing else spells them). A solve is one (manoeuvre,
model, NS, NI); its file is :data:`SOLUTION_PATH`. The start studies' solves from a start that
no ``grids`` run has get :data:`START_STUDY_PATH`, named by the start's :attr:`Start.tag`.

The start of a solve is written in the configuration as ``impulsive`` or
``warm:MODEL-NSx-NIy`` (the solution of the same manoeuvre on that model and grid). It is
parsed once, here, into a :class:`Start`, which knows the file it needs and its labels.

Everything here expects a configuration that passed :func:`rotorstudy.config.validate_config`.
"""
from __future__ import annotations

import re
from dataclasses import dataclass

from rotorstudy.errors import ConfigError
from rotorstudy.maneuvers import PAPER_DEFAULTS

__all__ = [
    "LINEAR_PATH", "RUN_NAME", "RUN_STUDIES", "SOLUTION_PATH", "SOLVE_BENCHMARK",
    "SOLVE_LOG", "START_STUDIES", "START_STUDY_BENCHMARK", "START_STUDY_LOG",
    "START_STUDY_PATH", "START_TAG_PATTERN", "TRIM_PATH", "Start", "as_list", "expand_run",
    "maneuver_flight", "planned_start", "solution_paths", "solution_run", "solve_inputs",
    "solve_runs",
    "solve_start", "solve_wildcards", "start_runs", "start_study_runs", "start_tag",
    "warm_sources",
]

# ---------------------------------------------------------------------------------- templates
#: one solve's name; also the tag of a warm start from it
RUN_NAME = "{model}-NS{ns}-NI{ni}"
#: trim and linearisation of a flight condition
TRIM_PATH = "results/trim/{flight}.nc"
LINEAR_PATH = "results/linear/{flight}.nc"
#: the solution of one (manoeuvre, model, NS, NI)
SOLUTION_PATH = "results/solutions/{maneuver}/" + RUN_NAME + ".nc"
#: solutions of a start study whose start no grids run has
START_STUDY_PATH = "results/solutions/{maneuver}/starts/" + RUN_NAME + "-{start}.nc"
SOLVE_LOG = "logs/solve/{maneuver}/" + RUN_NAME + ".log"
SOLVE_BENCHMARK = "benchmarks/out/solve/{maneuver}/" + RUN_NAME + ".tsv"
START_STUDY_LOG = "logs/solve/{maneuver}/starts/" + RUN_NAME + "-{start}.log"
START_STUDY_BENCHMARK = "benchmarks/out/solve/{maneuver}/starts/" + RUN_NAME + "-{start}.tsv"
#: regular expression of a start's tag (the ``{start}`` wildcard of :data:`START_STUDY_PATH`)
START_TAG_PATTERN = r"impulsive|M[1-4]-NS[0-9]+-NI[0-9]+"

#: studies under ``solve`` that are lists of runs like grids entries
RUN_STUDIES = ("ns_study", "ni_study", "ns_solution_study")
#: studies of solves from several starts: ``start_study`` (Fig. 9, one NS) and
#: ``start_ns_study`` (the smallest NS that converges from each start, a list of NS)
START_STUDIES = ("start_study", "start_ns_study")

_TAG = re.compile(r"(M[1-4])-NS([0-9]+)-NI([0-9]+)")


# ---------------------------------------------------------------------------------- Start
@dataclass(frozen=True)
class Start:
    """The initial guess of one solve of ``maneuver``.

    Parameters
    ----------
    maneuver : str
        The manoeuvre solved (a warm start is a solution of the same manoeuvre).
    model : str, optional
        Warm start: the model of the source solution (``M1`` ... ``M4``). None: impulsive
        (every node at trim; costates 0, lambda_CO = 1).
    ns, ni : int, optional
        Warm start: the source solution's shooting segments and RK4 steps per segment [-].
    """

    maneuver: str
    model: str | None = None
    ns: int | None = None
    ni: int | None = None

    @classmethod
    def parse(cls, text, maneuver):
        """The start written ``text`` in the configuration (``impulsive``, ``warm:M1-NS1500-NI6``).

        Raises
        ------
        ConfigError
            For any other text.
        """
        if isinstance(text, str) and text.startswith("warm:"):
            match = _TAG.fullmatch(text[len("warm:"):])
            if match:
                return cls(maneuver, match[1], int(match[2]), int(match[3]))
        elif text == "impulsive":
            return cls(maneuver)
        raise ConfigError(f"start: got {text!r}; allowed: impulsive or warm:MODEL-NSx-NIy "
                          "(e.g. warm:M1-NS1500-NI6)")

    @classmethod
    def from_tag(cls, tag, maneuver):
        """The start whose :attr:`tag` is ``tag`` (``impulsive`` or ``M1-NS1500-NI6``)."""
        return cls.parse(tag if tag == "impulsive" else "warm:" + str(tag), maneuver)

    @property
    def is_warm(self):
        """True for a start from another solution (bool)."""
        return self.model is not None

    @property
    def spec(self):
        """The configuration's form: ``impulsive`` or ``warm:M1-NS1500-NI6`` (str)."""
        return "warm:" + self.tag if self.is_warm else "impulsive"

    @property
    def tag(self):
        """File-name tag: ``impulsive`` or the source run, ``M1-NS1500-NI6`` (str)."""
        if not self.is_warm:
            return "impulsive"
        return RUN_NAME.format(model=self.model, ns=self.ns, ni=self.ni)

    @property
    def source_key(self):
        """``(maneuver, model, ns, ni)`` of the source solution; None if impulsive."""
        return (self.maneuver, self.model, self.ns, self.ni) if self.is_warm else None

    @property
    def source_path(self):
        """The solution file a warm start reads (:data:`SOLUTION_PATH`); None if impulsive."""
        if not self.is_warm:
            return None
        return SOLUTION_PATH.format(maneuver=self.maneuver, model=self.model, ns=self.ns,
                                    ni=self.ni)

    @property
    def label(self):
        """The ``start`` attribute of the solution file: ``impulsive`` or ``warm:<file name>``
        (e.g. ``warm:M1-NS1500-NI6.nc``), as DESIGN section 8 writes it."""
        return f"warm:{self.tag}.nc" if self.is_warm else "impulsive"

    def __str__(self):
        return self.spec


def start_tag(start):
    """File-name tag of a start written as in the configuration (``impulsive`` or
    ``warm:M1-NS1500-NI6`` -> ``M1-NS1500-NI6``)."""
    return start[len("warm:"):] if start.startswith("warm:") else start


# ---------------------------------------------------------------------------------- runs
def as_list(value):
    """``value`` if it is a list, else ``[value]`` (grids entries take one value or a list)."""
    return list(value) if isinstance(value, list) else [value]


def expand_run(run):
    """``(maneuver, model, ns, ni, start)`` tuples of one grids entry or study, ``start`` as
    written (default ``impulsive``)."""
    out = []
    for man in as_list(run["maneuver"]):
        for model in as_list(run["model"]):
            for ns in as_list(run["ns"]):
                for ni in as_list(run["ni"]):
                    out.append((man, model, int(ns), int(ni), run.get("start", "impulsive")))
    return out


def solve_runs(cfg, models=None):
    """Every solve the configuration asks for: the grids and the run studies.

    Parameters
    ----------
    cfg : dict
        Validated configuration.
    models : collection of str, optional
        Keep only these models.

    Returns
    -------
    list of dict
        ``{"maneuver", "model", "ns", "ni", "start"}`` in configuration order, each
        (maneuver, model, ns, ni) once; ``start`` as written in the configuration.
    """
    sc = cfg.get("solve", {})
    entries = list(sc.get("grids", [])) + [sc[k] for k in RUN_STUDIES if k in sc]
    seen, out = set(), []
    for entry in entries:
        for man, model, ns, ni, start in expand_run(entry):
            if (man, model, ns, ni) in seen or (models is not None and model not in models):
                continue
            seen.add((man, model, ns, ni))
            out.append({"maneuver": man, "model": model, "ns": ns, "ni": ni, "start": start})
    return out


def start_study_runs(cfg, study="start_study"):
    """The solves of ``solve.start_study`` (Fig. 9) or ``solve.start_ns_study``, each with the
    file that holds it.

    A start that the grids (or studies) already run for the same (manoeuvre, model, NS, NI)
    reuses that solution file; the others get their own file (:data:`START_STUDY_PATH`).

    Returns
    -------
    list of dict
        ``{"maneuver", "model", "ns", "ni", "start", "path", "own", "max_iterations"}``, by NS
        then in the order of ``starts``; ``own`` is True for the files the study itself makes;
        ``max_iterations`` the study's limit (None: ``solve.max_iterations``).
    """
    st = cfg.get("solve", {}).get(study)
    if not st:
        return []
    man, model, ni = st["maneuver"], st["model"], int(st["ni"])
    limit = st.get("max_iterations")
    existing = {(r["maneuver"], r["model"], r["ns"], r["ni"]): r["start"] for r in solve_runs(cfg)}
    out = []
    for ns in (int(v) for v in as_list(st["ns"])):
        for start in st["starts"]:
            own = existing.get((man, model, ns, ni)) != start
            template = START_STUDY_PATH if own else SOLUTION_PATH
            path = template.format(maneuver=man, model=model, ns=ns, ni=ni,
                                   start=Start.parse(start, man).tag)
            out.append({"maneuver": man, "model": model, "ns": ns, "ni": ni, "start": start,
                        "path": path, "own": own,
                        "max_iterations": None if limit is None else int(limit)})
    return out


def start_runs(cfg):
    """The own solves of every start study, each once (see :func:`start_study_runs`)."""
    out, seen = [], set()
    for study in START_STUDIES:
        for run in start_study_runs(cfg, study):
            if run["own"] and run["path"] not in seen:
                seen.add(run["path"])
                out.append(run)
    return out


def warm_sources(cfg):
    """The solution files some planned solve starts from (grids, run studies, start studies).

    Returns
    -------
    set of str
        Paths of the form :data:`SOLUTION_PATH` (what the ``warm`` input of those solves is).
    """
    wanted = [(r["maneuver"], r["model"], r["ns"], r["ni"], None) for r in solve_runs(cfg)]
    wanted += [(r["maneuver"], r["model"], r["ns"], r["ni"],
                Start.parse(r["start"], r["maneuver"]).tag) for r in start_runs(cfg)]
    return {inputs["warm"] for inputs in (solve_inputs(cfg, *run) for run in wanted)
            if "warm" in inputs}


def solution_paths(cfg, source, maneuver=None):
    """Solution files of one part of ``solve``: ``source`` is ``"grids"`` (then only the runs of
    ``maneuver``), ``"ns_study"``, ``"ni_study"``, ``"ns_solution_study"``, ``"start_study"`` or
    ``"start_ns_study"``; in configuration order, each once."""
    sc = cfg.get("solve", {})
    if source in START_STUDIES:
        return [r["path"] for r in start_study_runs(cfg, source)]
    entries = list(sc.get("grids", [])) if source == "grids" else (
        [sc[source]] if source in sc else [])
    out = []
    for entry in entries:
        for man, model, ns, ni, _ in expand_run(entry):
            if maneuver is not None and man != maneuver:
                continue
            path = SOLUTION_PATH.format(maneuver=man, model=model, ns=ns, ni=ni)
            if path not in out:
                out.append(path)
    return out


def solve_wildcards(cfg, models=None):
    """Wildcard lists for ``expand(SOLUTION_PATH, zip, **solve_wildcards(config))``.

    Parameters
    ----------
    cfg : dict
        Validated configuration.
    models : collection of str, optional
        Keep only these models (default: every model).

    Returns
    -------
    dict
        ``{"maneuver": [...], "model": [...], "ns": [...], "ni": [...]}`` (equal lengths).
    """
    runs = solve_runs(cfg, models)
    return {key: [r[key] for r in runs] for key in ("maneuver", "model", "ns", "ni")}


def solve_start(cfg, maneuver, model, ns, ni):
    """Start of one solve as written in the configuration: ``impulsive`` unless a grids entry
    or run study says otherwise."""
    for run in solve_runs(cfg):
        if (run["maneuver"], run["model"], run["ns"], run["ni"]) == (maneuver, model, int(ns),
                                                                       int(ni)):
            return run["start"]
    return "impulsive"


def planned_start(cfg, maneuver, model, ns, ni, tag=None):
    """The :class:`Start` of one planned solve.

    Parameters
    ----------
    cfg : dict
        Validated configuration.
    maneuver, model : str
        The solve's manoeuvre and model.
    ns, ni : int or str
        Its grid (wildcard strings are accepted).
    tag : str, optional
        A start study's solve: its start's :attr:`Start.tag` (the ``{start}`` wildcard of
        :data:`START_STUDY_PATH`). Default: the solve of ``grids`` or a run study.

    Returns
    -------
    Start
    """
    if tag is not None:
        return Start.from_tag(tag, maneuver)
    return Start.parse(solve_start(cfg, maneuver, model, ns, ni), maneuver)


def maneuver_config(cfg, maneuver):
    """The configuration entry of a manoeuvre (ConfigError naming the configured ones if none)."""
    try:
        return cfg["maneuvers"][maneuver]
    except KeyError:
        raise ConfigError(f"maneuvers.{maneuver}: no such manoeuvre; configured: "
                          + ", ".join(cfg.get("maneuvers", {}))) from None


def maneuver_flight(cfg, maneuver):
    """The trim condition a configured manoeuvre starts from (its ``start``, or the paper's)."""
    entry = maneuver_config(cfg, maneuver)
    start = entry.get("start", PAPER_DEFAULTS.get(entry.get("type"), {}).get("start"))
    if start is None:
        raise ConfigError(f"maneuvers.{maneuver}.start: is required for type {entry['type']!r}")
    return start


def _path_pattern(template):
    """A regular expression of the paths ``template`` makes, one named group per wildcard."""
    pattern = re.escape(template)
    for name, rx in (("maneuver", "[A-Za-z0-9_]+"), ("model", "M[1-4]"), ("ns", "[0-9]+"),
                     ("ni", "[0-9]+"), ("start", START_TAG_PATTERN)):
        pattern = pattern.replace(re.escape("{" + name + "}"), f"(?P<{name}>{rx})", 1)
    return re.compile(r"(?:.*/)?" + pattern)


_SOLUTION_PATTERNS = (_path_pattern(SOLUTION_PATH), _path_pattern(START_STUDY_PATH))


def solution_run(path):
    """``(maneuver, model, ns, ni, start tag or None)`` that a solution file's path names
    (:data:`SOLUTION_PATH`, or :data:`START_STUDY_PATH` with its start's tag), or None for
    another path (relative paths and paths under another directory both match)."""
    for pattern in _SOLUTION_PATTERNS:
        match = pattern.fullmatch(str(path))
        if match:
            return (match["maneuver"], match["model"], int(match["ns"]), int(match["ni"]),
                    match.groupdict().get("start"))
    return None


def solve_inputs(cfg, maneuver, model, ns, ni, tag=None):
    """The files one solve reads: the trim and linear model of the manoeuvre's start flight and,
    for a warm start, the source solution (arguments as :func:`planned_start`).

    Returns
    -------
    dict
        ``{"trim": path, "linear": path}`` plus ``"warm": path`` for a warm start.
    """
    flight = maneuver_flight(cfg, maneuver)
    inputs = {"trim": TRIM_PATH.format(flight=flight), "linear": LINEAR_PATH.format(flight=flight)}
    start = planned_start(cfg, maneuver, model, ns, ni, tag)
    if start.is_warm:
        inputs["warm"] = start.source_path
    return inputs
