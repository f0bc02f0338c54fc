"""The run plan: every solve a configuration asks for, as one list of typed :class:`Run` values.

:func:`plan` turns a resolved configuration (:func:`rotorstudy.config.resolve_config`) into a
:class:`Plan`, once, at the edge: the solves of ``solve.grids`` and of the studies
(``ns_study``, ``ni_study``, ``ns_solution_study``; ``start_study``, ``start_ns_study``) and
the points of the model-selection sweeps. Each :class:`Run` is a frozen value with its
manoeuvre (:class:`~rotorstudy.maneuvers.ManeuverSpec`), model, grid, :class:`Start`, solver
options (:class:`~rotorstudy.config.options.SolverOptions`), input files and output file; what
it depends on is its :attr:`Run.provenance`, whose hash goes into its file. The one solve rule
(``workflow/rules/solve.smk``) is keyed by the run's :attr:`Run.key`; nothing else spells a
solution file's path (:class:`Paths`).

Run keys, under the results root:

- ``solutions/{maneuver}/{model}-NS{ns}-NI{ni}``: a solve of ``grids`` or a run study;
- ``solutions/{maneuver}/starts/{model}-NS{ns}-NI{ni}-{start}``: a start study's solve from a
  start no ``grids`` run of that grid has (``start``: ``impulsive`` or the source's name);
- ``sweeps/{sweep}/{model}-{value}``: one point of a sweep with one model.

Starts are written in config as ``impulsive`` or ``warm:MODEL-NSx-NIy`` (the solution of the
same manoeuvre on that model and grid) in ``solve``, and per model in a sweep as
``impulsive``, ``MODEL`` (that model at the same point), ``neighbour`` (the same model at the
previous value, the first impulsive) or ``neighbour:MODEL`` (the first from MODEL). Both are
parsed here, once, into a :class:`Start`.

Everything here expects a configuration that passed the validation (its rules guarantee the
starts name planned runs without cycles, one start per file, names of bounded length).
"""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from pathlib import PurePosixPath

from rotorstudy.config.options import SolverOptions
from rotorstudy.config.slices import config_hash, file_digest, linear_slice, trim_slice
from rotorstudy.errors import ConfigError, plain
from rotorstudy.maneuvers import maneuver_from_config

__all__ = ["FileRef", "Paths", "Plan", "RUN_KEY", "RUN_STUDIES", "Run", "START_RUN_KEY",
           "START_STUDIES", "SWEEP_RUN_KEY", "Start",
           "SweepPoint", "SweepSpec", "as_list", "expand_run", "plan", "value_tag"]

#: studies under ``solve`` that are lists of runs like grids entries
RUN_STUDIES = ("ns_study", "ni_study", "ns_solution_study")
#: studies of one solve from several starts: ``start_study`` (Fig. 9, one NS) and
#: ``start_ns_study`` (the smallest NS that converges from each start, a list of NS)
START_STUDIES = ("start_study", "start_ns_study")
#: the models' scheduling weight after the warm-start sources: the longest solves first
LONGEST_FIRST = {"M3": 2, "M4": 1}
#: a solve's name and a warm start's tag
RUN_NAME = "{model}-NS{ns}-NI{ni}"
#: the run keys (module docstring): a solve of grids or a run study, a start study's own, a
#: sweep point's
RUN_KEY = "solutions/{maneuver}/" + RUN_NAME
START_RUN_KEY = "solutions/{maneuver}/starts/" + RUN_NAME + "-{start}"
SWEEP_RUN_KEY = "sweeps/{sweep}/{model}-{value}"
#: the studies' continuation: they measure where a start and a grid converge (Figs 7-9, 21,
#: the start-NS table), so a failure stays the start's and is never retried
NO_RETRY = {"retry": []}
_RUN_TAG = re.compile(r"(M[1-4])-NS([0-9]+)-NI([0-9]+)")
_MODEL = re.compile(r"M[1-4]")


# ---------------------------------------------------------------------------------- paths
@dataclass(frozen=True)
class Paths:
    """Where a configuration's files go: ``paths.results``, ``paths.logs``,
    ``paths.benchmarks`` (config; a second aircraft gets its own roots so that its results
    never overwrite another's). Each method gives one file; with a wildcard such as
    ``"{flight}"`` as the argument it gives a rule's pattern."""

    results: str = "results"
    logs: str = "logs"
    benchmarks: str = "benchmarks/out"

    def trim(self, flight):
        return f"{self.results}/trim/{flight}.nc"

    def linear(self, flight):
        return f"{self.results}/linear/{flight}.nc"

    def run(self, key):
        """The solution file of the run ``key`` (:attr:`Run.key`)."""
        return f"{self.results}/{key}.nc"

    def log(self, what):
        return f"{self.logs}/{what}.log"

    def benchmark(self, what):
        return f"{self.benchmarks}/{what}.tsv"

    def table(self, name, ext):
        return f"{self.results}/tables/{name}.{ext}"

    def figure(self, name):
        return f"{self.results}/figures/{name}.png"

    def validation_point(self, kt):
        return f"{self.results}/validation/V{kt}.nc"

    def sweep(self, name):
        """A sweep's points gathered: dimensions (model, value)."""
        return f"{self.results}/sweeps/{name}.nc"

    def config_used(self):
        return f"{self.results}/config_used.yaml"


def value_tag(value):
    """How a sweep value is written in its file names (``15.0`` -> ``15``, ``2.5`` -> ``2.5``):
    up to 10 significant digits, without a trailing ``.0``."""
    value = float(value)
    if value == int(value) and abs(value) < 1e10:
        return str(int(value))
    return format(value, ".10g")


# ---------------------------------------------------------------------------------- starts
@dataclass(frozen=True)
class Start:
    """The initial guess of one solve: impulsive, or warm from another planned solve.

    Parameters
    ----------
    policy : str
        The start as the configuration writes it (``impulsive``, ``warm:M1-NS1500-NI6``; in a
        sweep ``M2``, ``neighbour``, ``neighbour:M2``).
    source : str, optional
        The solution file a warm start interpolates (None: impulsive: every node at trim,
        costates 0, lambda_CO = 1).
    source_hash : str, optional
        That file's config hash (its run's provenance): anything else is refused.
    source_identity : tuple of (str, object)
        Attributes the source file must record (its manoeuvre, model, grid; a sweep point's
        sweep and value).
    fallback : bool
        A source that did not converge is not used: the solve starts impulsively and its file
        says so (the sweeps; a solve of ``grids`` refuses a non-finite source instead).
    """

    policy: str = "impulsive"
    source: str | None = None
    source_hash: str | None = None
    source_identity: tuple = ()
    fallback: bool = False

    PREFIX = "warm:"

    @classmethod
    def parse_run(cls, text):
        """``None`` for ``impulsive``, ``(model, ns, ni)`` for ``warm:MODEL-NSx-NIy``.

        Raises
        ------
        ConfigError
            For any other text.
        """
        if text == "impulsive":
            return None
        if isinstance(text, str) and text.startswith(cls.PREFIX):
            match = _RUN_TAG.fullmatch(text[len(cls.PREFIX):])
            if match:
                return match[1], int(match[2]), int(match[3])
        raise ConfigError(f"start: got {plain(text)!r}; allowed: impulsive or "
                          "warm:MODEL-NSx-NIy (e.g. warm:M1-NS1500-NI6)")

    @classmethod
    def tag_of(cls, text):
        """File-name tag of a start as written in ``solve``: ``impulsive`` or the source's
        name (``warm:M1-NS1500-NI6`` -> ``M1-NS1500-NI6``)."""
        source = cls.parse_run(text)
        return "impulsive" if source is None else RUN_NAME.format(
            model=source[0], ns=source[1], ni=source[2])

    @staticmethod
    def parse_sweep(text):
        """``(kind, model)`` of a sweep's start policy: ``('impulsive', None)``,
        ``('model', 'M2')``, ``('neighbour', None or 'M2')`` (ConfigError otherwise)."""
        text = str(text)
        if text == "impulsive":
            return "impulsive", None
        if _MODEL.fullmatch(text):
            return "model", text
        if text == "neighbour":
            return "neighbour", None
        if text.startswith("neighbour:") and _MODEL.fullmatch(text[len("neighbour:"):]):
            return "neighbour", text[len("neighbour:"):]
        raise ConfigError(f"start: got {text!r}; allowed: impulsive, a model (M1 ... M4: its "
                          "solution at the same point), neighbour or neighbour:MODEL (the "
                          "previous value's solution of the same model)")

    @classmethod
    def sweep_source(cls, text, model, tags, index):
        """``(model, tag)`` of the sweep solve that starts point ``index`` of ``model`` under
        the policy ``text`` (None: impulsive); ``tags``: the sweep's value tags in order."""
        kind, source = cls.parse_sweep(text)
        if kind == "model":
            return source, tags[index]
        if kind == "neighbour":
            if index > 0:
                return model, tags[index - 1]
            return (source, tags[0]) if source else None
        return None

    @property
    def is_warm(self):
        return self.source is not None

    @property
    def label(self):
        """The solution file's ``start`` attribute: ``impulsive`` or ``warm:<file name>``
        (``warm:M1-NS1500-NI6.nc``)."""
        return f"{self.PREFIX}{PurePosixPath(self.source).name}" if self.is_warm else "impulsive"

    @classmethod
    def describe(cls, label):
        """A ``start`` attribute in words: ``impulsive start``, ``warm start from M1-NS1500-NI6``
        (reports)."""
        if label is None:
            return "start not recorded"
        label = str(label)
        if label.startswith(cls.PREFIX):
            source = label[len(cls.PREFIX):].strip()
            return f"warm start from {PurePosixPath(source).stem if source else '?'}"
        if label == "impulsive":
            return "impulsive start"
        return f"{label} start"

    def __str__(self):
        return self.policy


# ---------------------------------------------------------------------------------- runs
@dataclass(frozen=True)
class FileRef:
    """An input file and the hash it must carry (a configuration slice's, or a content
    digest for a file of the configuration)."""

    path: str
    config_hash: str


@dataclass(frozen=True)
class SweepPoint:
    """The sweep a run is a point of: its name, parameter, value (in the parameter's unit)."""

    sweep: str
    parameter: str
    value: float
    unit: str
    tag: str


@dataclass(frozen=True)
class Run:
    """One solve: a manoeuvre, a model, a grid, a start, solver options, its files.

    Parameters
    ----------
    key : str
        Its name under the results root (module docstring); the solve rule's wildcard.
    maneuver : rotorstudy.maneuvers.ManeuverSpec
        The manoeuvre solved (a sweep point's with the swept parameter set).
    model : {'M1', 'M2', 'M3', 'M4'}
    ns, ni : int
        Shooting segments and RK4 steps per segment [-].
    start : Start
    solver : rotorstudy.config.options.SolverOptions
    output : str
        The solution file it writes.
    trim, linear : FileRef
        The trim and linear-model files of its start flight.
    aircraft : FileRef
        The aircraft file (M3, M4 read it) and its content digest.
    flight_conditions : tuple of (str, object)
        The start flight's conditions (speed_kt, flight_path_deg, sideslip_deg).
    study : str
        What planned it first: ``grids``, a study's name, or ``sweep``.
    sweep : SweepPoint, optional
    """

    key: str
    maneuver: object
    model: str
    ns: int
    ni: int
    start: Start
    solver: SolverOptions
    output: str
    trim: FileRef
    linear: FileRef
    aircraft: FileRef
    flight_conditions: tuple = ()
    study: str = "grids"
    sweep: SweepPoint | None = None

    @property
    def flight(self):
        """The trim condition it starts from (str)."""
        return self.maneuver.start

    @property
    def name(self):
        """``M1-NS1500-NI6``."""
        return RUN_NAME.format(model=self.model, ns=self.ns, ni=self.ni)

    @property
    def identity(self):
        """The attributes of its solution file that say which solve it is."""
        out = {"maneuver": self.maneuver.name, "model": self.model, "ns": self.ns,
               "ni": self.ni}
        if self.sweep is not None:
            out.update(sweep=self.sweep.sweep, sweep_value=self.sweep.value)
        return out

    @property
    def provenance(self):
        """Everything its solution depends on, as a plain mapping: the configuration's part
        and the hashes and digests of its input files (hashed into the file)."""
        out = {
            "aircraft": {"path": self.aircraft.path, "sha256": self.aircraft.config_hash},
            "flight": {self.flight: dict(self.flight_conditions)},
            "maneuver": {"name": self.maneuver.name, "type": self.maneuver.type,
                         **plain(dataclasses.asdict(self.maneuver))},
            "run": {"model": self.model, "ns": self.ns, "ni": self.ni},
            "solver": plain(dataclasses.asdict(self.solver)),
            "start": {"policy": self.start.policy, "source": self.start.source,
                      "source_hash": self.start.source_hash, "fallback": self.start.fallback},
            "inputs": {"trim": self.trim.config_hash, "linear": self.linear.config_hash},
        }
        if self.sweep is not None:
            out["sweep_point"] = dataclasses.asdict(self.sweep)
        return out

    @property
    def config_hash(self):
        """The hash its solution file records (:func:`rotorstudy.config.config_hash` of the
        provenance)."""
        return config_hash(self.provenance)

    @property
    def inputs(self):
        """The files it reads, for the rule: ``{"trim", "linear"[, "warm"]}``."""
        out = {"trim": self.trim.path, "linear": self.linear.path}
        if self.start.is_warm:
            out["warm"] = self.start.source
        return out

    @property
    def mem_mb(self):
        """Memory to request [MB]: M2 at NS1500 keeps blocks 1500 x 44 x 44 doubles (23 MB)
        and sparse LU factors (~60 MB)."""
        return 1000 + self.ns // 2

    @property
    def runtime(self):
        """Wall time to request [min]."""
        return 30 if self.sweep is not None else 60

    @property
    def description(self):
        """One line for the log: what is solved."""
        if self.sweep is not None:
            return (f"Sweep {self.sweep.sweep}: {self.model} at {self.sweep.tag} "
                    f"({self.name}, {self.start.label} start)")
        return f"Solve {self.maneuver.name} with {self.model} at NS{self.ns}-NI{self.ni} " \
               f"({self.start.label} start)"


# ---------------------------------------------------------------------------------- sweeps
@dataclass(frozen=True)
class SweepSpec:
    """One model-selection sweep: a manoeuvre, the parameter changed, its values, the models."""

    name: str
    maneuver: str
    parameter: str
    values: tuple
    models: tuple
    tags: tuple


#: the parameters a sweep can change, with what their values are
PARAMETERS = {
    "amplitude": "the manoeuvre's amplitude: bob-up height [m], slalom lateral offset [m], turn "
                 "heading [deg], user types: scale factor [-]",
    "duration": "the horizon t_final [s]; every phase time scales with it (built-in types)",
}
_AMPLITUDE_UNITS = {"bobup": "m", "slalom": "m", "turn": "deg"}


def parameter_unit(maneuver_type, parameter):
    """Unit of a sweep parameter's values for a manoeuvre type (``m``, ``deg``, ``s``, ``1``)."""
    if parameter == "duration":
        return "s"
    return _AMPLITUDE_UNITS.get(maneuver_type, "1")


def sweep_point_spec(spec, parameter, value):
    """The manoeuvre of one sweep point: ``spec`` with its amplitude or horizon set."""
    if parameter == "amplitude":
        return spec.with_amplitude(float(value))
    if parameter == "duration":
        return spec.with_duration(float(value))
    raise ConfigError(f"parameter: got {parameter!r}; allowed: " + ", ".join(PARAMETERS))


# ---------------------------------------------------------------------------------- the plan
def as_list(value):
    """``value`` if it is a list, else ``[value]`` (grids entries take one value or a list)."""
    return list(value) if isinstance(value, list) else [value]


def expand_run(entry):
    """``(maneuver, model, ns, ni, start)`` of one grids entry or run study, ``start`` as
    written (default ``impulsive``)."""
    return [(man, model, int(ns), int(ni), entry.get("start", "impulsive"))
            for man in as_list(entry["maneuver"]) for model in as_list(entry["model"])
            for ns in as_list(entry["ns"]) for ni in as_list(entry["ni"])]


@dataclass(frozen=True)
class _Draft:
    """A run before its start's source is resolved."""

    key: str
    spec: object
    model: str
    ns: int
    ni: int
    policy: str
    source: str | None          # the source run's key
    max_iterations: int | None
    fallback: bool
    study: str
    sweep: SweepPoint | None = None
    continuation: dict | None = None      # a grids entry's own continuation keys


class Plan:
    """Every planned solve of a configuration, and what the rules and reports ask of them.

    Build it with :func:`plan`. ``plan[key]`` is the :class:`Run` of a key; iterating gives
    the runs in configuration order.
    """

    def __init__(self, paths, runs, entries, sweeps, maneuvers):
        self.paths = paths
        self.maneuvers = maneuvers            # name -> ManeuverSpec, in configuration order
        self.runs = runs                      # key -> Run, in configuration order
        self._entries = entries               # "grids", a study's name, "sweep:NAME" -> keys
        self.sweeps = sweeps                  # name -> SweepSpec
        self._by_output = {run.output: run for run in runs.values()}
        self._sources = {run.start.source for run in runs.values() if run.start.is_warm}

    def __getitem__(self, key):
        try:
            return self.runs[key]
        except KeyError:
            raise ConfigError(f"no planned solve {key!r}") from None

    def __iter__(self):
        return iter(self.runs.values())

    def __len__(self):
        return len(self.runs)

    def at(self, path):
        """The run whose solution file is ``path`` (None if no planned run writes it)."""
        return self._by_output.get(str(path))

    def key_pattern(self):
        """The solve rule's ``run`` wildcard: exactly the planned keys (a pattern that never
        matches if there are none)."""
        return "|".join(re.escape(key) for key in self.runs) or "(?!)"

    def priority(self, key):
        """Scheduling priority (higher first): the solves others start from, then the longest
        models (M3, then M4)."""
        run = self[key]
        return 3 if run.output in self._sources else LONGEST_FIRST.get(run.model, 0)

    def solutions(self, entry, maneuver=None):
        """The solution files planned by one part of the configuration, in its order:
        ``grids`` (then only those of ``maneuver``), a study of ``solve``, or ``sweep:NAME``."""
        runs = [self.runs[k] for k in self._entries.get(entry, [])]
        return [r.output for r in runs if maneuver is None or r.maneuver.name == maneuver]

    def sweep_points(self, name):
        """The solution files of one sweep: values in configuration order, then models."""
        return self.solutions(f"sweep:{name}")

    def outputs(self):
        """Every planned solution file."""
        return [run.output for run in self]


def plan(cfg):
    """The :class:`Plan` of a resolved configuration.

    Parameters
    ----------
    cfg : dict
        A configuration from :func:`rotorstudy.config.resolve_config` (validated, defaults
        set, selections applied).

    Returns
    -------
    Plan
    """
    return _Planner(cfg).build()


class _Planner:
    """Builds a :class:`Plan`: drafts every run, then resolves the starts in source order."""

    def __init__(self, cfg):
        self.cfg = cfg
        self.paths = Paths(**cfg.get("paths", {}))
        self.solve = cfg.get("solve", {})
        self.specs, self.files, self.drafts, self.entries = {}, {}, {}, {}
        self.aircraft = None

    # ---------------------------------------------------------------- shared pieces
    def spec(self, name):
        if name not in self.specs:
            self.specs[name] = maneuver_from_config(name, self.cfg["maneuvers"][name],
                                                    known_starts=self.cfg["flights"])
        return self.specs[name]

    def flight_files(self, flight):
        if flight not in self.files:
            self.files[flight] = (
                FileRef(self.paths.trim(flight), config_hash(trim_slice(self.cfg, flight))),
                FileRef(self.paths.linear(flight), config_hash(linear_slice(self.cfg, flight))))
        return self.files[flight]

    def add(self, entry, draft):
        """Record ``draft`` under ``entry`` (the first draft of a key defines it)."""
        self.drafts.setdefault(draft.key, draft)
        keys = self.entries.setdefault(entry, [])
        if draft.key not in keys:
            keys.append(draft.key)

    @staticmethod
    def run_key(maneuver, model, ns, ni):
        return RUN_KEY.format(maneuver=maneuver, model=model, ns=ns, ni=ni)

    # ---------------------------------------------------------------- the parts of solve
    def grid_runs(self):
        sc = self.solve
        parts = [("grids", e) for e in sc.get("grids", [])]
        parts += [(k, sc[k]) for k in RUN_STUDIES if k in sc]
        for entry, run in parts:
            for man, model, ns, ni, start in expand_run(run):
                source = Start.parse_run(start)
                key = self.run_key(man, model, ns, ni)
                src = None if source is None else self.run_key(man, *source)
                cont = run.get("continuation") if entry == "grids" else NO_RETRY
                self.add(entry, _Draft(key, self.spec(man), model, ns, ni, start, src, None,
                                       False, entry, continuation=cont))

    def start_study_runs(self):
        existing = {k: d.policy for k, d in self.drafts.items()}
        for study in START_STUDIES:
            st = self.solve.get(study)
            if not st:
                continue
            man, model, ni = st["maneuver"], st["model"], int(st["ni"])
            for ns in (int(v) for v in as_list(st["ns"])):
                for start in st["starts"]:
                    key = self.run_key(man, model, ns, ni)
                    source = Start.parse_run(start)
                    src = None if source is None else self.run_key(man, *source)
                    if existing.get(key) != start:
                        key = START_RUN_KEY.format(maneuver=man, model=model, ns=ns, ni=ni,
                                                   start=Start.tag_of(start))
                    self.add(study, _Draft(key, self.spec(man), model, ns, ni, start, src,
                                           st.get("max_iterations"), False, study,
                                           continuation=NO_RETRY))

    def sweep_runs(self):
        for name, sw in self.cfg.get("sweeps", {}).items():
            base = self.spec(sw["maneuver"])
            tags = [value_tag(v) for v in sw["values"]]
            unit = parameter_unit(base.type, sw["parameter"])
            for i, (value, tag) in enumerate(zip(sw["values"], tags)):
                point = SweepPoint(name, sw["parameter"], float(value), unit, tag)
                spec = sweep_point_spec(base, sw["parameter"], value)
                for model in sw["models"]:
                    policy = sw.get("starts", {}).get(model, "impulsive")
                    src = Start.sweep_source(policy, model, tags, i)
                    self.add(f"sweep:{name}", _Draft(
                        SWEEP_RUN_KEY.format(sweep=name, model=model, value=tag), spec, model,
                        int(sw["ns"]), int(sw["ni"]), str(policy),
                        None if src is None else SWEEP_RUN_KEY.format(sweep=name, model=src[0],
                                                                      value=src[1]),
                        sw.get("max_iterations"), True, "sweep", point))

    # ---------------------------------------------------------------- runs
    def resolve(self, key, runs, visiting=()):
        """The :class:`Run` of ``key``, its start's source resolved (and built) first."""
        if key in runs:
            return runs[key]
        if key in visiting:
            raise ConfigError(f"warm starts form a cycle through {key}")
        d = self.drafts[key]
        start = Start(d.policy, fallback=d.fallback)
        if d.source is not None:
            src = self.resolve(d.source, runs, visiting + (key,))
            start = Start(d.policy, src.output, src.config_hash,
                          tuple(src.identity.items()), d.fallback)
        trim, linear = self.flight_files(d.spec.start)
        run = Run(key, d.spec, d.model, d.ns, d.ni, start,
                  SolverOptions.for_model(self.solve, d.model, d.max_iterations,
                                          d.continuation),
                  self.paths.run(key), trim, linear, self.aircraft,
                  tuple(self.cfg["flights"][d.spec.start].items()), d.study, d.sweep)
        runs[key] = run
        return run

    def build(self):
        if self.solve:
            self.aircraft = FileRef(self.cfg["aircraft"], file_digest(self.cfg["aircraft"]))
            self.grid_runs()
            self.start_study_runs()
            self.sweep_runs()
        runs = {}
        for key in self.drafts:
            self.resolve(key, runs)
        ordered = {key: runs[key] for key in self.drafts}
        sweeps = {name: SweepSpec(name, sw["maneuver"], sw["parameter"],
                                  tuple(float(v) for v in sw["values"]), tuple(sw["models"]),
                                  tuple(value_tag(v) for v in sw["values"]))
                  for name, sw in self.cfg.get("sweeps", {}).items()}
        maneuvers = {name: self.spec(name) for name in self.cfg.get("maneuvers", {})}
        return Plan(self.paths, ordered, self.entries, sweeps, maneuvers)
