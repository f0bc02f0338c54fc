"""Configuration slices: the part of the configuration each stage depends on, and its hash.

A slice is passed to its rule as ``params`` (so Snakemake reruns exactly the jobs whose inputs
changed) and its :func:`config_hash` goes into the stage's output file (so a reader can refuse
a stale file). Each slice has the shape of a configuration (the same top-level keys).
"""
import copy
import hashlib
import json

from rotorstudy.config.plan import (RUN_STUDIES, START_STUDIES, maneuver_flight, start_runs,
                                   start_tag)
from rotorstudy.errors import ConfigError

__all__ = ["config_hash", "linear_slice", "solve_input_slices", "solve_slice", "start_study_slice",
           "trim_slice"]


def trim_slice(cfg, flight):
    """The part of the configuration the trim stage of ``flight`` depends on.

    Used as the trim rule's ``params`` and as the configuration whose hash goes into
    ``results/trim/{flight}.nc``. It has the shape of a full configuration, with one flight.

    Parameters
    ----------
    cfg : dict
        Validated configuration.
    flight : str
        Name of a flight condition in ``cfg["flights"]``.

    Returns
    -------
    dict
        ``{"aircraft": ..., "flights": {flight: ...}, "trim": ...}``, a deep copy.

    Raises
    ------
    ConfigError
        If ``flight`` is not a configured flight condition.
    """
    try:
        conditions = cfg["flights"][flight]
    except KeyError:
        raise ConfigError(
            f"flights.{flight}: no such flight condition; configured: "
            + ", ".join(cfg.get("flights", {}))
        ) from None
    return copy.deepcopy(
        {"aircraft": cfg["aircraft"], "flights": {flight: conditions}, "trim": cfg["trim"]}
    )


def linear_slice(cfg, flight):
    """The part of the configuration the linearisation of ``flight`` depends on: the trim slice
    plus the ``linearize`` settings (without the list of flights and the table choice)."""
    out = trim_slice(cfg, flight)
    lin = cfg["linearize"]
    out["linearize"] = {"n_azimuth": lin["n_azimuth"], "floquet_steps": lin["floquet_steps"]}
    return out


def solve_slice(cfg, maneuver):
    """The part of the configuration one solve of ``maneuver`` depends on.

    Used as the solve rule's ``params`` and hashed into the solution file: the manoeuvre's
    entry, its start flight, and the solver settings without the lists of runs (so adding a run
    does not rerun the others). The linear model arrives as an input file.
    """
    flight = maneuver_flight(cfg, maneuver)
    settings = {k: v for k, v in cfg["solve"].items()
                if k not in ("grids",) + START_STUDIES + RUN_STUDIES}
    return copy.deepcopy({"aircraft": cfg["aircraft"], "flights": {flight: cfg["flights"][flight]},
                          "maneuvers": {maneuver: cfg["maneuvers"][maneuver]},
                          "solve": settings})


def solve_input_slices(cfg, maneuver):
    """The slices the input files of a solve of ``maneuver`` were written with, so that the
    solve can check their config hashes (:func:`rotorstudy.inputs.read_solve_inputs`).

    Returns
    -------
    dict
        ``{"trim": trim_slice, "linear": linear_slice}`` of the manoeuvre's start flight, and
        ``"warm"``: the :func:`solve_slice` of the manoeuvre (that of every solution file a warm
        start can read; a start study's own slice differs in its iteration limit).
    """
    flight = maneuver_flight(cfg, maneuver)
    return {"trim": trim_slice(cfg, flight), "linear": linear_slice(cfg, flight),
            "warm": solve_slice(cfg, maneuver)}


def start_study_slice(cfg, maneuver, model=None, ns=None, ni=None, start=None):
    """:func:`solve_slice` for a solve of a start study, with that study's iteration limit
    (the study that lists the run: model, NS, NI and the start's file tag; without them, that of
    ``start_study``)."""
    out = solve_slice(cfg, maneuver)
    limit = cfg["solve"].get("start_study", {}).get("max_iterations")
    if model is not None:
        for run in start_runs(cfg):
            if (run["maneuver"], run["model"], run["ns"], run["ni"], start_tag(run["start"])) \
                    == (maneuver, model, int(ns), int(ni), start):
                limit = run["max_iterations"]
                break
    if limit is not None:
        out["solve"]["max_iterations"] = int(limit)
    return out


def config_hash(cfg):
    """Short fingerprint of a configuration, for provenance.

    Parameters
    ----------
    cfg : dict
        Configuration (any JSON-serialisable mapping).

    Returns
    -------
    str
        First 16 hex digits of the SHA-256 of the canonical JSON form (sorted keys, no
        whitespace). Key order does not matter; ``60`` and ``60.0`` hash differently.
    """
    text = json.dumps(cfg, sort_keys=True, separators=(",", ":"), ensure_ascii=True,
                      allow_nan=False)
    return hashlib.sha256(text.encode("ascii")).hexdigest()[:16]
