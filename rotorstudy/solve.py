"""Solve step of the pipeline: one planned run -> an ``xarray.Dataset``.

:func:`run` solves one :class:`rotorstudy.config.Run` of the plan: it builds the optimal-control
problem of the run's manoeuvre for its model's dynamics (:mod:`rotorstudy.ocp`), solves it by
multiple shooting (:mod:`rotorstudy.shooting`) from its start and returns the record of the
solution file (``results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc``, a sweep point's
``results/sweeps/{sweep}/{model}-{value}.nc``; :mod:`rotorstudy.solution`). A solve that does
not converge still returns its dataset, flagged ``converged = 0`` with its ``reason``.

Ways to the solution (config ``solve.continuation``, a grids entry's ``continuation``): the
manoeuvre at once from the start, or through increasing fractions of its amplitude
(``amplitude``); a nonlinear solve (M3, M4) that fails goes once more, from the same start,
through the ``retry`` fractions with the ``retry_jacobian`` blocks (exact by default: at 60 kt
on NS200's 50 ms segments the segment_hessian blocks stall where exact ones converge). The
retry acts on a failure only, so a solve that converges at once is unchanged. The file's
``path`` attribute says which way converged (``warm:M2-NS200-NI4``,
``warm:M2-NS200-NI4 + continuation 0.25 0.5 0.75 1 (exact blocks)``); a solve that fails
every way is written as not converged, with its first way's last solve (the full manoeuvre,
unless a configured continuation stopped early: ``amplitude_fraction``), what the retry
reached (``retry``) and what to try next in its ``message``.
:func:`solve_maneuver` is the same solve from specs alone (tests, benchmarks).

A sweep point's warm start may come from a solve that did not converge (its iterate may be any
garbage, or NaN where its integration blew up): it is not used, the point starts impulsively
and the file says so (``start_planned``, ``start_note``). A grid's or a study's planned start
that did not converge is used as it is (its last iterate, finite: the inputs check refuses
NaN), and ``start_note`` says so too. A source at another horizon (a
``duration`` sweep's neighbour) is stretched in time onto the new one first
(:func:`stretched_warm_start`).
"""
from __future__ import annotations

import dataclasses
import logging

import numpy as np

from rotorstudy.errors import plain
from rotorstudy.inputs import SolveInputs, check_solve_inputs
from rotorstudy.ocp import load_linear_model, nonlinear_dynamics, tracking_problem
from rotorstudy.shooting import MultipleShooting, interpolate_nodes
from rotorstudy.solution import COST_NAME, is_converged, solution_dataset
from rotorstudy.states import CONTROL_NAMES, LINEAR_MODELS, MODELS, NONLINEAR_MODELS

log = logging.getLogger(__name__)

__all__ = ["COST_NAME", "SolveInputs", "build_problem", "run", "solve_maneuver",
           "stretched_warm_start", "warm_start_nodes"]

#: the kinematic states whose trim part advances with time (x_E at 60 kt): stretched apart
_KINEMATIC = ("x_E", "y_N", "h")


def warm_start_nodes(problem, solution, t_nodes, A=None, B=None):
    """Node values for a warm start from another solution dataset (docs/architecture.md §12).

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


def stretched_warm_start(warm, problem, t_final):
    """A solution stretched in time onto the horizon ``[0, t_final]`` (a warm start at another
    duration).

    Every variable on ``time`` keeps its values at the scaled times ``t * t_final / T`` (T the
    source's horizon), except that the trim part of the kinematic states, ``Xdot_trim t``,
    follows the new time (otherwise a stretched x_E at 60 kt would start hundreds of metres off
    its trim); perturbations, costates and the cost state are kept as they are, a first guess.

    Parameters
    ----------
    warm : xarray.Dataset
        A solution file of the same model (:mod:`rotorstudy.solution`).
    problem : rotorstudy.ocp.TrackingProblem
        The new point's problem (its trim gives ``Xdot_trim``).
    t_final : float
        The new horizon [s].

    Returns
    -------
    xarray.Dataset
        A copy with the new ``time`` coordinate; ``warm`` itself if the horizons are equal.
    """
    t = warm["time"].values.astype(float)
    if abs(t[-1] - t_final) <= 1e-12 * max(1.0, t_final):
        return warm
    factor = float(t_final) / t[-1]
    out = warm.copy(deep=True)
    names = [str(s) for s in warm["state"].values]
    zero = np.zeros((t.size, problem.n))
    trim_old, trim_new = problem.full_states(t, zero), problem.full_states(t * factor, zero)
    x = out["x"].values
    for name in _KINEMATIC:
        if name in names and name in problem.state_names:
            k = list(problem.state_names).index(name)
            x[:, names.index(name)] += trim_new[:, k] - trim_old[:, k]
    out["x"].values = x
    return out.assign_coords(time=out["time"] * factor)


def build_problem(maneuver, model, linear_ds, options, aircraft=None):
    """The :class:`rotorstudy.ocp.TrackingProblem` of a manoeuvre for any model.

    M1, M2: the linear model of the linearisation file. M3, M4: the nonlinear model of
    ``aircraft`` about the trim of the linear model with the same states (M1, M2) in the same
    file, which also serves the warm starts' quasi-static states.

    Parameters
    ----------
    maneuver : rotorstudy.maneuvers.ManeuverSpec
    model : {'M1', 'M2', 'M3', 'M4'}
    linear_ds : xarray.Dataset
        Linearisation at the manoeuvre's start flight.
    options : rotorstudy.config.SolverOptions
        Its ``reduced`` and control limits apply to the problem.
    aircraft : rotorstudy.aircraft.Aircraft, optional
        Required for M3 and M4.
    """
    if model in LINEAR_MODELS:
        dynamics = load_linear_model(linear_ds, model)
    elif model in NONLINEAR_MODELS:
        if aircraft is None:
            raise ValueError(f"model {model}: the nonlinear models need the aircraft")
        dynamics = nonlinear_dynamics(aircraft, linear_ds, model)
    else:
        raise ValueError(f"model: got {model!r}; allowed: {', '.join(MODELS)}")
    u_min, u_max = options.limits()
    return tracking_problem(maneuver, dynamics, reduced=options.reduced, u_min=u_min,
                            u_max=u_max)


def _scaled_start(Z0, n, scale):
    """A warm start's node values with the perturbations scaled (continuation predictor):
    states and costates times ``scale``, the cost times its square, lambda_CO kept."""
    Z0[:, :n] *= scale
    Z0[:, n] *= scale ** 2
    Z0[:, n + 1:2 * n + 1] *= scale
    return Z0


def solve_maneuver(maneuver, model, ns, ni, linear_ds, options, aircraft=None, warm=None,
                   start_label=None, threads=None, trim_ds=None, start_scale=1.0,
                   secant=None, second_order=True):
    """Solve one manoeuvre with one model on one grid, from specs.

    Parameters
    ----------
    maneuver : rotorstudy.maneuvers.ManeuverSpec
    model : {'M1', 'M2', 'M3', 'M4'}
    ns, ni : int
        Shooting segments and RK4 steps per segment.
    linear_ds : xarray.Dataset
        Linearisation at the manoeuvre's start flight (``results/linear/{flight}.nc``).
    options : rotorstudy.config.SolverOptions
    aircraft : rotorstudy.aircraft.Aircraft, optional
        M3 and M4 only.
    warm : xarray.Dataset, optional
        A solution (a dataset of this module) to interpolate as the start; None: impulsive.
    start_label : str, optional
        The file's ``start`` attribute (default: ``impulsive``, or ``warm`` with a warm start).
    threads : int, optional
        numba threads for the segment kernels.
    trim_ds : xarray.Dataset, optional
        The trim file of the start flight; if given, its convergence flag is recorded and its
        harmonic-balance trim state is compared with the linear model's ``x_trim``.
    start_scale : float, optional
        Scale of a warm start's perturbations (:func:`_scaled_start`).
    secant : (xarray.Dataset, float), optional
        A continuation's secant predictor: an earlier solution ``older`` and the ratio ``r``;
        the start is ``Z(warm) + r (Z(warm) - Z(older))`` (``start_scale`` then unused).
    second_order : bool, optional
        M3, M4: record the parity of a converged solution's second variation
        (``second_order``; two exact Jacobians; a continuation's intermediate steps skip it).

    Returns
    -------
    xarray.Dataset
    """
    prob = build_problem(maneuver, model, linear_ds, options, aircraft)
    solver = MultipleShooting(prob, int(ns), int(ni), threads=threads,
                              **options.shooting_kwargs())
    Z0 = None if warm is None else warm_start_nodes(prob, warm, solver.t_nodes)
    if Z0 is not None and secant is not None:
        older, ratio = secant
        Z0 = Z0 + ratio * (Z0 - warm_start_nodes(prob, older, solver.t_nodes))
    elif Z0 is not None and start_scale != 1.0:
        Z0 = _scaled_start(Z0, prob.n, start_scale)
    label = start_label or ("impulsive" if warm is None else "warm")
    log.info("solve %s with %s at NS%d-NI%d (%s start, %s blocks, reduced %s)", maneuver.name,
             model, ns, ni, label, solver.jacobian, prob.reduced_mode)
    res = solver.solve(Z0)
    log.info("%s: %s; J = %.6g; %.3f s per iteration; call ratio %.1f", maneuver.name,
             res.message, res.cost, res.seconds_per_iteration, res.call_ratio)
    ds = solution_dataset(prob, solver, res, maneuver.name, label)
    if res.success and second_order and model in NONLINEAR_MODELS:
        # the necessary conditions hold; whether the extremal can be a minimum is the parity
        # of its second variation's index (MultipleShooting.second_order_parity); the linear
        # models' problems are linear-quadratic but for the heading-rate term: not checked
        parity = ds.attrs["second_order"] = solver.second_order_parity(res.Z)
        if parity == "odd":
            log.warning("%s with %s: the solution is stationary, but its second variation has "
                        "an odd number of negative directions: not a local minimum",
                        maneuver.name, model)
        elif parity == "singular":
            log.warning("%s with %s: the shooting Jacobian is singular at the solution or at "
                        "trim: the second-order parity is not determined", maneuver.name, model)
    if trim_ds is not None:
        ds.attrs["trim_converged"] = int(trim_ds.attrs.get("converged", -1))
        if "x" in trim_ds:
            xt = trim_ds["x"].sel(state=list(prob.state_names)).values
            ds.attrs["trim_mismatch"] = float(np.max(np.abs(xt - prob.x_trim)))
            if ds.attrs["trim_mismatch"] > 1e-6:
                log.warning("the linear model's x_trim differs from the trim file by %.2e",
                            ds.attrs["trim_mismatch"])
    return ds


def _checked_steps(continuation):
    steps = [1.0] if continuation is None else [float(f) for f in continuation]
    if not steps or steps[-1] != 1.0 or any(b <= a for a, b in zip(steps, steps[1:])) or \
            steps[0] <= 0.0:
        raise ValueError(f"continuation: got {plain(continuation)!r}; allowed: increasing fractions "
                         "in (0, 1] ending in 1")
    return steps


def _continuation(run, inputs, warm, label, steps, threads):
    """The run through the amplitude fractions ``steps``: the first fraction is solved from the
    start scaled to it, each further one from the last solution scaled to it (states and
    costates scale linearly, the cost quadratically: exact for a linear model), from the third
    on by the secant through the last two solutions.

    Step control (``run.solver.halvings``): a step that fails is tried again from the last
    converged fraction with half the step, at most ``halvings`` times per fraction of
    ``steps``; after a step converges the step doubles again (never past the next fraction of
    ``steps``). A fraction that failed is not aimed at again, but for the last (1): a listed
    one is passed, the steps go on to the next. Why: measured on M4 at NS200-NI4 (the
    deceleration at 60 kt), the branch of solutions passes points where the shooting Jacobian
    is singular (its smallest singular value, a flap mode at one time, falls from 1.6e-4 at
    0.797 to 8.3e-5 at 0.799; the determinant changes sign between 0.799 and 0.81): a step
    that ends near such a point stalls (Newton goes to the singular point, residual stuck), a
    step that ends past it converges. The continuation stops when the halvings of one
    fraction are used up.

    Returns
    -------
    xarray.Dataset
        The last solve's dataset (at full amplitude only if every step converged). Its
        ``continuation`` and ``continuation_iterations`` attributes list every step solved, in
        order, ``continuation_halved`` the fractions whose failure halved the step,
        ``continuation_path`` the converged ones.
    """
    halvings = int(run.solver.halvings)
    src, prev, done, ds = warm, 1.0, [], None
    older = None                        # (solution, fraction) of the step before the last
    reached, stopped = 0.0, False       # the last converged fraction (0: the start)
    targets = list(steps)               # the listed fractions still ahead
    failed = []                         # the fractions that failed
    step, failures = targets[0], 0
    while targets:
        target = targets[0]
        fraction = min(target, reached + step)
        while fraction < 1.0 and any(abs(fraction - f) <= 1e-12 for f in failed):
            # never again a fraction that failed, but the last (1: aimed at again from nearer);
            # halved steps from the same base land on the listed fractions' dyadic multiples
            step *= 0.5
            fraction = min(target, reached + step)
        log.info("continuation: amplitude fraction %g", fraction)
        # predictor: the last solution scaled to the new fraction (exact for a linear model);
        # from the third step on, the secant through the last two solutions, which also
        # carries what does not scale with the amplitude (measured: M4 deceleration at 60 kt,
        # NS200-NI4, 0.5 -> 1: scaled start residual 66, Newton stalls at 48)
        secant = None if older is None else (older[0], (fraction - prev) / (prev - older[1]))
        ds = solve_maneuver(run.maneuver.scaled(fraction), run.model, run.ns, run.ni,
                            inputs.linear, run.solver, inputs.aircraft, warm=src,
                            start_label=label, threads=threads, trim_ds=inputs.trim,
                            start_scale=fraction / prev, secant=secant,
                            second_order=fraction == 1.0)
        ok = bool(ds.attrs["converged"])
        done.append((fraction, int(ds.attrs["iterations"]), ok))
        if ok:
            if src is not warm:
                older = (src, prev)
            src, prev, reached = ds, fraction, fraction
            if fraction == target:
                targets.pop(0)
                if targets:
                    step, failures = targets[0] - reached, 0        # the listed increment
            else:
                # doubled, but not past the fraction aimed at: a halved step must be shorter
                step = min(2.0 * step, target - reached)
            continue
        failed.append(fraction)
        failures += 1
        if failures > halvings:
            stopped = True
            break
        if fraction == target and len(targets) > 1:
            # a listed fraction that failed is passed, not aimed at again (one near a singular
            # point of the branch stalls from any side: measured on the deceleration at
            # NS1500-NI6, 0.75 from 0.5 and from 0.625)
            targets.pop(0)
        step *= 0.5
        log.warning("continuation: the step to amplitude fraction %g failed (%s); halving the "
                    "step (%d of %d)", fraction, ds.attrs["reason"], failures, halvings)
    ds.attrs["continuation"] = _fractions(f for f, _, _ in done)
    ds.attrs["continuation_iterations"] = " ".join(str(i) for _, i, _ in done)
    ds.attrs["iterations_total"] = int(sum(i for _, i, _ in done))
    ds.attrs["continuation_path"] = _fractions(f for f, _, ok in done if ok)
    halved = failed[:-1] if stopped else failed   # a stopped run's last failure halved nothing
    if halved:
        ds.attrs["continuation_halved"] = _fractions(halved)
    # the manoeuvre this dataset solves, as a fraction of the configured one (1 unless the
    # continuation stopped early: then its targets are those of the smaller manoeuvre)
    ds.attrs["amplitude_fraction"] = float(done[-1][0])
    if stopped:
        ds.attrs["converged"] = 0
        how = (f" (last converged {f'{reached:g}' if reached else 'none'}, the step halved "
               f"{halvings} times)" if halvings else "")
        ds.attrs["message"] = (f"continuation stopped at amplitude fraction {done[-1][0]:g}"
                               f"{how}: " + str(ds.attrs["message"]))
    return ds


def _fractions(fractions):
    """``0.25 0.5 1`` (the attributes' and the log's way of writing fractions)."""
    return " ".join(f"{float(f):g}" for f in fractions)


def _start_name(label):
    """A start label without the file suffix: ``warm:M2-NS200-NI4`` or ``impulsive``."""
    return label[:-3] if label.endswith(".nc") else label


def _attempt(run, inputs, warm, label, steps, threads):
    """One way to the solution: the manoeuvre at once (``steps == [1.0]``) or through the
    amplitude fractions ``steps``; the dataset and its path (``warm:M2-NS200-NI4`` or
    ``warm:M2-NS200-NI4 + continuation 0.25 0.5 1``)."""
    path = _start_name(label)
    if len(steps) == 1:
        return solve_maneuver(run.maneuver, run.model, run.ns, run.ni, inputs.linear,
                              run.solver, inputs.aircraft, warm=warm, start_label=label,
                              threads=threads, trim_ds=inputs.trim), path
    ds = _continuation(run, inputs, warm, label, steps, threads)
    way = ds.attrs["continuation_path"] if ds.attrs["converged"] else _fractions(steps)
    return ds, f"{path} + continuation {way}"


def _remedy(run, tried):
    """What to try after a solve that failed every way ``tried``: one sentence."""
    finer = f"NS{2 * run.ns}-NI{run.ni}"
    more = _fractions([0.1, 0.2, 0.35, 0.5, 0.7, 0.85, 1.0])
    other = {"M4": "M3's solution of the same grid, or a converged M4 of a nearby manoeuvre",
             "M3": "M4's solution of the same grid, or M1's or M2's"}.get(
        run.model, "impulsive, or a converged solution of a nearby manoeuvre")
    return (f"not converged after {'; '.join(tried)}: try a finer grid (e.g. {finer}), more "
            f"continuation steps (the grids entry's continuation: amplitude or, M3 and M4, "
            f"retry; e.g. [{more.replace(' ', ', ')}]), or another start ({other})")


def _usable_warm(run, inputs):
    """The warm dataset to start from (or None), its label, and the attributes that describe a
    fallback or a stretched source."""
    warm = inputs.warm
    if warm is None:
        return None, "impulsive", {}
    attrs = {"start_planned": run.start.label} if run.start.fallback else {}
    if run.start.fallback and not is_converged(warm):
        note = (f"the planned start {run.start.label} did not converge "
                f"({warm.attrs.get('reason', 'reason not recorded')}): started impulsively")
        log.warning("%s", note)
        return None, "impulsive", dict(attrs, start_note=note)
    if not is_converged(warm):
        # a grid or study start (no fallback): the plan asked for this source, so its last
        # iterate is used (the inputs check has refused a non-finite one), and the file says so
        note = (f"the start {run.start.label} did not converge "
                f"({warm.attrs.get('reason', 'reason not recorded')}): its last iterate was "
                "used as the start")
        log.warning("%s", note)
        attrs = dict(attrs, start_note=note)
    t_final = run.maneuver.t_final
    if abs(float(warm["time"].values[-1]) - t_final) > 1e-9:
        problem = build_problem(run.maneuver, run.model, inputs.linear, run.solver,
                                inputs.aircraft)
        warm = stretched_warm_start(warm, problem, t_final)
    return warm, run.start.label, attrs


def run(run, inputs, threads=None, continuation=None):
    """Solve one planned run (the solve stage).

    Parameters
    ----------
    run : rotorstudy.config.Run
        The planned solve: manoeuvre, model, grid, start, solver options.
    inputs : rotorstudy.inputs.SolveInputs
        The files it reads (:func:`rotorstudy.inputs.read_solve_inputs`); checked here again,
        before any work, when built in memory (:func:`rotorstudy.inputs.check_solve_inputs`).
    threads : int, optional
        numba threads for the segment kernels.
    continuation : sequence of float, optional
        Continuation in the manoeuvre's amplitude: increasing fractions ending in 1 (e.g.
        ``[0.25, 0.5, 1.0]``); see :func:`_continuation`. Default: the run's
        ``solver.continuation`` (config ``solve.continuation.amplitude``).

    Returns
    -------
    xarray.Dataset
        The solution; a sweep point's with its sweep's attributes (``sweep``,
        ``sweep_parameter``, ``sweep_value``, ``sweep_value_unit``, ``start_policy``).

    Raises
    ------
    InputFileError
        For an input that is not what this solve needs (the linear model or trim of another
        flight, a warm start from another run, non-finite values, a trim file that does not
        match the linear model).
    ValueError
        For a continuation that is not increasing fractions ending in 1.
    """
    check_solve_inputs(run, inputs)
    steps = _checked_steps(run.solver.continuation if continuation is None else continuation)
    retry = _checked_steps(run.solver.retry) if run.solver.retry else []
    warm, label, attrs = _usable_warm(run, inputs)
    ds, path = _attempt(run, inputs, warm, label, steps, threads)
    tried = [path]
    if not ds.attrs["converged"] and retry and retry != steps:
        # the retry acts on a failure only: a solve that converges at once is never touched
        solver = run.solver.for_retry()
        log.warning("%s did not converge from %s (%s: %s); retrying through amplitude "
                    "fractions %s (%s blocks)", run.name, path, ds.attrs["reason"],
                    ds.attrs["message"], _fractions(retry), solver.jacobian)
        again = run if solver is run.solver else dataclasses.replace(run, solver=solver)
        second, second_path = _attempt(again, inputs, warm, label, retry, threads)
        if again is not run:
            second_path += f" ({again.solver.jacobian} blocks)"
        tried.append(second_path)
        if second.attrs["converged"]:
            second.attrs["first_attempt"] = (f"{path}: {ds.attrs['reason']} after "
                                             f"{int(ds.attrs['iterations'])} iterations")
            second.attrs["iterations_total"] = int(second.attrs["iterations_total"]) + int(
                ds.attrs["iterations"])
            ds, path = second, second_path
        else:
            # the file keeps the first way's solve (a stopped retry's dataset is a solve of a
            # smaller manoeuvre), flagged, with what the retry reached
            ds.attrs["retry"] = f"{second_path}: {second.attrs['message']}"
    ds.attrs["path"] = path
    if not ds.attrs["converged"]:
        remedy = _remedy(run, tried)
        ds.attrs["message"] = f"{ds.attrs['message']}; {remedy}"
        log.warning("%s: %s", run.name, remedy)
    else:
        log.info("%s converged by %s", run.name, path)
    ds.attrs.update(attrs)
    point = run.sweep
    if point is not None:
        ds.attrs.update(sweep=point.sweep, sweep_parameter=point.parameter,
                        sweep_value=float(point.value), sweep_value_unit=point.unit,
                        start_policy=run.start.policy)
        ds.attrs["title"] += f" (sweep {point.sweep}: {point.parameter} {point.value:g})"
    return ds
