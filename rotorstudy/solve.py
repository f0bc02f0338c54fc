"""Solve step of the pipeline: one manoeuvre, one model, one grid -> an ``xarray.Dataset``.

:func:`run` builds the optimal-control problem of a configured manoeuvre for one model's
dynamics (:mod:`rotorstudy.ocp`), solves it by multiple shooting (:mod:`rotorstudy.shooting`) and returns
the record of DESIGN §8 (``results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc``). A solve that
does not converge still returns its dataset, flagged ``converged = 0`` with its ``reason``.

The solution file it writes is described in :mod:`rotorstudy.solution`.
"""
from __future__ import annotations

import copy
import logging

import numpy as np

from rotorstudy.aircraft import load_aircraft
from rotorstudy.config import Start
from rotorstudy.inputs import check_solve_inputs
from rotorstudy.maneuvers import PAPER_DEFAULTS
from rotorstudy.ocp import load_linear_model, nonlinear_dynamics, problem_from_config
from rotorstudy.shooting import MultipleShooting, interpolate_nodes
from rotorstudy.solution import COST_NAME, solution_dataset
from rotorstudy.states import CONTROL_NAMES, LINEAR_MODELS, MODELS, NONLINEAR_MODELS

log = logging.getLogger(__name__)

__all__ = ["run", "build_problem", "solver_options", "warm_start_nodes", "COST_NAME"]



def _fallback(value):
    return None if value == "none" else value


def solver_options(config):
    """Keyword arguments of :class:`rotorstudy.shooting.MultipleShooting` from ``solve``.

    Parameters
    ----------
    config : Mapping
        Configuration with a ``solve`` section (keys documented in config/README.md).

    Returns
    -------
    dict
    """
    sc = config.get("solve", {})
    damping = sc.get("damping", {})
    return {
        "tol": float(sc.get("tolerance", 1e-8)),
        "max_iterations": int(sc.get("max_iterations", 30)),
        "jacobian": sc.get("jacobian", "exact"),
        "nonlinear_jacobian": (dict(sc["nonlinear_jacobian"])
                               if isinstance(sc.get("nonlinear_jacobian"), dict)
                               else sc.get("nonlinear_jacobian", "gauss_newton")),
        "nonlinear_reuse": int(sc.get("nonlinear_reuse", sc.get("reuse", 0))),
        "nonlinear_broyden": bool(sc.get("nonlinear_broyden", sc.get("broyden", False))),
        "nonlinear_fallback": _fallback(sc.get("nonlinear_fallback", "exact")),
        "reuse": int(sc.get("reuse", 0)),
        "broyden": bool(sc.get("broyden", False)),
        "damping_initial": float(damping.get("initial", 1.0)),
        "damping_min": float(damping.get("minimum", 1e-4)),
    }


def shooting_options(config, model):
    """Keyword arguments of :class:`rotorstudy.shooting.MultipleShooting` for ``model`` (the
    ``nonlinear_*`` keys apply to M3 and M4, the others to M1 and M2).

    Parameters
    ----------
    config : Mapping
        Configuration with a ``solve`` section.
    model : str
        M1, M2, M3 or M4.

    Returns
    -------
    dict
    """
    options = solver_options(config)
    nonlinear = {k: options.pop("nonlinear_" + k)
                 for k in ("jacobian", "reuse", "broyden", "fallback")}
    if model in NONLINEAR_MODELS:
        # the nonlinear models' blocks: Gauss-Newton variational equations (default), exact ones
        # (with the model's second derivatives at every stage), segment_hessian (those of each
        # segment's first stage) or forward differences; one for both models or one per model
        jac = nonlinear["jacobian"]
        if isinstance(jac, dict):
            nonlinear["jacobian"] = jac.get(model, "gauss_newton")
        options.update(nonlinear)
    return options


def warm_start_nodes(problem, solution, t_nodes, A=None, B=None):
    """Node values for a warm start from another solution dataset (DESIGN §7).

    States and costates are matched by name and converted to perturbations about the new
    problem's (moving) trim; states the source lacks (the rotor states when M2 starts from M1)
    take their quasi-static values, ``x_f = -A_ff^-1 (A_fs x_s + B_f u)``, and their costates
    ``lambda_f = -A_ff^-T A_sf^T lambda_s`` (rotor states carry no weight in Q). Then everything
    is interpolated linearly onto the new nodes.

    Parameters
    ----------
    problem : rotorstudy.ocp.TrackingProblem
        The problem to start.
    solution : xarray.Dataset
        A dataset written by :func:`run` (full states, costates, controls on its time grid).
    t_nodes : array_like
        New shooting nodes [s].
    A, B : array_like, optional
        A linear model with the new problem's states (default: its dynamics'
        ``warm_start_model``).

    Returns
    -------
    numpy.ndarray, shape (len(t_nodes), N)
    """
    A0, B0 = problem.dynamics.warm_start_model
    A = A0 if A is None else np.asarray(A)
    B = B0 if B is None else np.asarray(B)
    n = problem.n
    t = solution["time"].values.astype(float)
    src_states = [str(s) for s in solution["state"].values]
    src_costates = src_states                       # costates share the state dimension
    X = solution["x"].values
    L = solution["costate"].values
    full = np.full((t.size, n), np.nan)
    lam = np.full((t.size, n), np.nan)
    for i, name in enumerate(problem.state_names):
        if name in src_states:
            full[:, i] = X[:, src_states.index(name)]
        if name in src_costates:
            lam[:, i] = L[:, src_costates.index(name)]
    have = ~np.isnan(full[0])
    x = np.zeros_like(full)
    x[:, have] = (full - problem.full_states(t, np.zeros((t.size, n))))[:, have]
    u = solution["u"].sel(control=list(CONTROL_NAMES)).values - problem.u_trim
    missing = np.flatnonzero(~have)
    if missing.size:
        s_idx, f_idx = np.flatnonzero(have), missing
        Aff = A[np.ix_(f_idx, f_idx)]
        x[:, f_idx] = -np.linalg.solve(Aff, A[np.ix_(f_idx, s_idx)] @ x[:, s_idx].T
                                       + B[f_idx] @ u.T).T
    lam_have = ~np.isnan(lam[0])
    lam_missing = np.flatnonzero(~lam_have)
    if lam_missing.size:
        s_idx, f_idx = np.flatnonzero(lam_have), lam_missing
        Aff = A[np.ix_(f_idx, f_idx)]
        lam[:, f_idx] = -np.linalg.solve(Aff.T, A[np.ix_(s_idx, f_idx)].T @ lam[:, s_idx].T).T
    z = np.column_stack([x, X[:, src_states.index(COST_NAME)], lam,
                         L[:, src_costates.index(COST_NAME)]])
    return interpolate_nodes(t_nodes, t, z)


def start_of(solution):
    """The :class:`rotorstudy.config.Start` that a solution dataset written by :func:`run` is."""
    a = solution.attrs
    return Start(str(a["maneuver"]), str(a["model"]), int(a["ns"]), int(a["ni"]))


def run(config, maneuver_name, model, ns, ni, linear_ds, start=None, warm=None, threads=None,
        trim_ds=None, continuation=None, start_scale=1.0):
    """Solve one manoeuvre with one linear model on one grid (the solve stage, DESIGN §8).

    Parameters
    ----------
    config : Mapping
        Configuration (or its :func:`rotorstudy.config.solve_slice`) with the sections
        ``flights``, ``maneuvers`` and ``solve``.
    maneuver_name : str
        Key under ``maneuvers``.
    model : {'M1', 'M2', 'M3', 'M4'}
        The model; M3 and M4 start best warm, from a lower model's solution.
    ns, ni : int
        Shooting segments and RK4 steps per segment.
    linear_ds : xarray.Dataset
        Linearisation at the manoeuvre's start flight (``results/linear/{flight}.nc``).
    start : rotorstudy.config.Start, optional
        The start, parsed from the configuration at the edge (:meth:`Start.parse`): impulsive
        (the default without ``warm``; paper §V) or warm from another solution.
    warm : xarray.Dataset, optional
        The solution a warm start interpolates (a dataset written by this function); without
        ``start`` its own attributes name the start (:func:`start_of`).
    threads : int, optional
        numba threads for the segment kernels.
    trim_ds : xarray.Dataset, optional
        The trim file of the start flight; if given, its convergence flag is recorded and its
        harmonic-balance trim state is compared with the linear model's ``x_trim``.
    continuation : sequence of float, optional
        Continuation in the manoeuvre's amplitude: increasing fractions ending in 1 (e.g.
        ``[0.25, 0.5, 1.0]``). The first fraction is solved from the start scaled to it, each
        further one from the last solution scaled to it: states and costates scale linearly,
        the cost quadratically (exact for a linear model).
        Stops at the first fraction that does not converge, and reports that step.
    start_scale : float, optional
        Scale of a warm start's perturbations (continuation predictor): states and costates
        times ``start_scale``, the cost times its square, lambda_CO kept.

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    ValueError
        For an unknown manoeuvre, model or start method.
    InputFileError
        For an input that is not what this solve needs
        (:func:`rotorstudy.inputs.check_solve_inputs`: the linear model or trim of another
        flight, a warm start from another run, non-finite values, a trim file that does not
        match the linear model).
    """
    start = _checked_start(start, warm, maneuver_name)
    # every input checked before any work: flight, model, run, finite values (issue 14)
    check_solve_inputs(config, maneuver_name, model, linear_ds, trim_ds, warm, start)
    steps = [1.0] if continuation is None else [float(f) for f in continuation]
    if not steps or steps[-1] != 1.0 or any(b <= a for a, b in zip(steps, steps[1:])) or \
            steps[0] <= 0.0:
        raise ValueError(f"continuation: got {continuation!r}; allowed: increasing fractions "
                         "in (0, 1] ending in 1")
    if len(steps) > 1:
        return _run_continuation(config, maneuver_name, model, ns, ni, linear_ds, start, warm,
                                 threads, trim_ds, steps)
    options = shooting_options(config, model)
    prob = build_problem(config, maneuver_name, model, linear_ds)
    names = prob.state_names
    x_trim = prob.x_trim
    solver = MultipleShooting(prob, int(ns), int(ni), threads=threads, **options)
    Z0 = None if warm is None else warm_start_nodes(prob, warm, solver.t_nodes)
    start_label = start.label
    if Z0 is not None and start_scale != 1.0:
        n = prob.n
        Z0[:, :n] *= start_scale
        Z0[:, n] *= start_scale ** 2
        Z0[:, n + 1:2 * n + 1] *= start_scale
    log.info("solve %s with %s at NS%d-NI%d (%s start, %s blocks, reduced %s)", maneuver_name,
             model, ns, ni, start_label, solver.jacobian, prob.reduced_mode)
    res = solver.solve(Z0)
    log.info("%s: %s; J = %.6g; %.3f s per iteration; call ratio %.1f", maneuver_name,
             res.message, res.cost, res.seconds_per_iteration, res.call_ratio)
    ds = solution_dataset(prob, solver, res, maneuver_name, start_label)
    if trim_ds is not None:
        ds.attrs["trim_converged"] = int(trim_ds.attrs.get("converged", -1))
        if "x" in trim_ds:
            xt = trim_ds["x"].sel(state=list(names)).values
            ds.attrs["trim_mismatch"] = float(np.max(np.abs(xt - x_trim)))
            if ds.attrs["trim_mismatch"] > 1e-6:
                log.warning("the linear model's x_trim differs from the trim file by %.2e",
                            ds.attrs["trim_mismatch"])
    return ds


def _checked_start(start, warm, maneuver_name):
    """The start of a solve: ``start`` (a :class:`Start`), or the warm dataset's own."""
    if start is None:
        return start_of(warm) if warm is not None else Start(maneuver_name)
    if not isinstance(start, Start):
        raise ValueError(f"start: got {start!r}; allowed: a rotorstudy.config.Start "
                         "(Start.parse('impulsive' or 'warm:M1-NS1500-NI6', maneuver))")
    if start.is_warm != (warm is not None):
        raise ValueError(f"start {start.spec}: the warm-start solution "
                         + ("is missing" if warm is None else "was given to an impulsive start"))
    return start


def _scaled_config(config, maneuver_name, fraction):
    cfg = copy.deepcopy(dict(config))
    entry = cfg["maneuvers"][maneuver_name]
    base = entry.get("amplitude", PAPER_DEFAULTS.get(entry.get("type"), {}).get("amplitude", 1.0))
    entry["amplitude"] = float(base) * fraction
    return cfg


def _run_continuation(config, maneuver_name, model, ns, ni, linear_ds, start, warm, threads,
                      trim_ds, steps):
    """:func:`run` through the amplitude fractions ``steps`` (see its ``continuation``)."""
    src, label = warm, start.label
    prev_fraction, done, ds = 1.0, [], None
    for fraction in steps:
        cfg = _scaled_config(config, maneuver_name, fraction)
        log.info("continuation: amplitude fraction %g", fraction)
        ds = run(cfg, maneuver_name, model, ns, ni, linear_ds, warm=src, threads=threads,
                 trim_ds=trim_ds, start_scale=fraction / prev_fraction)
        done.append((fraction, int(ds.attrs["iterations"]), int(ds.attrs["converged"])))
        if not ds.attrs["converged"]:
            break
        src, prev_fraction = ds, fraction
    ds.attrs["start"] = label
    ds.attrs["continuation"] = " ".join(f"{f:g}" for f, _, _ in done)
    ds.attrs["continuation_iterations"] = " ".join(str(i) for _, i, _ in done)
    ds.attrs["iterations_total"] = int(sum(i for _, i, _ in done))
    if done[-1][0] != 1.0 or not done[-1][2]:
        ds.attrs["converged"] = 0
        ds.attrs["message"] = (f"continuation stopped at amplitude fraction {done[-1][0]:g}: "
                               + str(ds.attrs["message"]))
    return ds


def build_problem(config, maneuver_name, model, linear_ds):
    """The :class:`rotorstudy.ocp.TrackingProblem` of a configured manoeuvre for any model.

    M1, M2: the linear model of the linearisation file. M3, M4: the nonlinear model about the
    trim of the linear model with the same states (M1, M2) in the same file, which also serves
    the warm starts' quasi-static states.
    """
    if model in LINEAR_MODELS:
        dynamics = load_linear_model(linear_ds, model)
    elif model in NONLINEAR_MODELS:
        dynamics = nonlinear_dynamics(load_aircraft(config["aircraft"]), linear_ds, model)
    else:
        raise ValueError(f"model: got {model!r}; allowed: {', '.join(MODELS)}")
    return problem_from_config(config, maneuver_name, dynamics)
