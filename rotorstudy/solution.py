"""The solution file of a solve: ``results/solutions/{maneuver}/{model}-NS{ns}-NI{ni}.nc``.

Output conventions (in addition to io's CF metadata):

- ``x(time, state)``: FULL states, the trim added back (as the paper reports): ``X = X_trim +
  Xdot_trim t + x``, where the trim rates are non-zero only for the kinematic states of a moving
  trim (x_E at 60 kt). The last state is the cost state ``x_CO`` [s].
- ``costate(time, state)``: lambda of every state, on the ``state`` dimension (the last is
  lambda_CO). docs/architecture.md §13 writes ``costate(time, costate)``, but xarray cannot hold a 2-D variable
  named like one of its dimensions; the costates share the states' labels, so they share the
  dimension: ``ds.costate.sel(state="phi")`` is lambda_phi. Units: cost [s] per unit of the
  state (``costate_unit``).
- ``u(time, control)``: FULL controls U_trim + u [rad].
- ``target(time, tracked)``: the manoeuvre's target of its tracked reduced states (full values).
- ``reduced`` / ``reduced_target (time, reduced_state)``: the whole reduced vector of the cost,
  achieved and target; ``hamiltonian_gradient(time, control)``: ∂H/∂u (≈ 0 at a solution).
- ``residual, step, damping, seconds, rebuilt (iteration)``: the Newton record, entry 0 before
  the first iteration (see :class:`rotorstudy.shooting.ShootingResult`).
- attribute ``threads``: numba threads of the segment kernels in this solve; its wall times
  (``seconds``, ``seconds_per_iteration``) were measured with them.
- attribute ``second_order`` (M3, M4, converged solves): ``even`` or ``odd``, the parity of
  the number of negative directions of the second variation, from the sign of the shooting
  Jacobian's determinant at the solution against the trim's
  (:meth:`rotorstudy.shooting.MultipleShooting.second_order_parity`); ``odd``: stationary, not a
  local minimum; ``even``: consistent with a minimum; ``singular``: a determinant is zero
  or a set of blocks is not finite (not determined).
- attributes ``performance_*``: the task performance of a manoeuvre with ``performance``
  bounds (:func:`performance_attrs`, written by the solve stage beside the solution; names in
  ``docs/architecture.md`` §13).
"""
from __future__ import annotations

import logging

import numpy as np
import xarray as xr

from rotorstudy.performance import assess_solution
from rotorstudy.states import CONTROL_LONG_NAMES, CONTROL_NAMES, REDUCED_NAMES, STATE_UNITS

__all__ = ["COST_NAME", "NOT_ASSESSED", "PERFORMANCE_PREFIX", "attr", "is_converged",
           "performance_attrs", "solution_dataset"]

log = logging.getLogger(__name__)

COST_NAME = "x_CO"
_REDUCED_UNITS = dict(STATE_UNITS, psi_dot="rad s-1")
_INVERSE_UNITS = {"m s-1": "s2 m-1", "rad s-1": "s2 rad-1", "rad": "s rad-1", "m": "s m-1",
                  "1": "s"}


def _var(dims, data, units, long_name, **extra):
    return xr.Variable(dims, data, {"units": units, "long_name": long_name, **extra})


def _node_residuals(prob, solver, Z):
    """max |jump into node j| at the final iterate (node 0: the initial conditions; the last
    node also the terminal conditions); NaN where the integration blew up."""
    n, N = prob.n, prob.N
    F, _ = solver.residual(Z)
    node_res = np.full(solver.ns + 1, np.nan)
    if F is not None:
        r0 = n + 1
        node_res[0] = np.max(np.abs(F[:r0]))
        node_res[1:] = np.max(np.abs(F[r0:r0 + solver.ns * N].reshape(solver.ns, N)), axis=1)
        node_res[-1] = max(node_res[-1], np.max(np.abs(F[r0 + solver.ns * N:])))
    return node_res


def _coords(prob, solver, res):
    units = [STATE_UNITS[s] for s in prob.state_names] + ["s"]
    costate_units = [_INVERSE_UNITS.get(u, f"s ({u})-1") for u in units[:-1]] + ["1"]
    return {
        "time": _var("time", res.t, "s", "time from the start of the manoeuvre (integration grid)"),
        "node": _var("node", np.arange(solver.ns + 1), "1", "shooting node index"),
        "iteration": _var("iteration", np.arange(res.residual.size), "1",
                          "Newton iteration (0: the initial guess, k: after iteration k)"),
        "state": _var("state", list(prob.state_names) + [COST_NAME], "1",
                      "state name (the cost state x_CO last)"),
        "control": _var("control", list(CONTROL_NAMES), "1", "control name"),
        "tracked": _var("tracked", list(prob.maneuver.tracked_names), "1",
                        "reduced state the manoeuvre prescribes"),
        "reduced_state": _var("reduced_state", list(REDUCED_NAMES), "1",
                              "reduced rigid-body state of the cost (Eq. 16)"),
        "state_unit": _var("state", units, "1", "unit of each state"),
        "costate_unit": _var("state", costate_units, "1",
                             "unit of each costate (cost [s] per unit of the state)"),
    }


def _trajectories(prob, res, maneuver_name, hu):
    n, t = prob.n, res.t
    X = np.column_stack([prob.full_states(t, res.y[:, :n]), res.y[:, n]])
    tidx = [REDUCED_NAMES.index(k) for k in prob.maneuver.tracked_names]
    target = prob.target(t)
    return {
        "x": _var(("time", "state"), X, "SI (see state_unit)",
                  f"full state of {prob.model} (trim added back) and the cost state x_CO"),
        "costate": _var(("time", "state"), res.costate.copy(), "see costate_unit",
                        "costate lambda of each state (necessary conditions, Eq. 6)"),
        "u": _var(("time", "control"), res.u + prob.u_trim, "rad",
                  "optimal full controls (trim added back)",
                  description="; ".join(f"{c}: {CONTROL_LONG_NAMES[c]}" for c in CONTROL_NAMES)),
        "target": _var(("time", "tracked"), target[:, tidx], "SI (see reduced_unit)",
                       f"target of the tracked states of manoeuvre {maneuver_name}"),
        "reduced": _var(("time", "reduced_state"), prob.reduced(t, res.y[:, :n]),
                        "SI (see reduced_unit)", "achieved reduced rigid-body vector of the cost"),
        "reduced_target": _var(("time", "reduced_state"), target, "SI (see reduced_unit)",
                               "target reduced rigid-body vector of the cost"),
        "reduced_unit": _var("reduced_state", [_REDUCED_UNITS[k] for k in REDUCED_NAMES], "1",
                             "unit of each reduced state"),
        "hamiltonian_gradient": _var(("time", "control"), hu, "rad-1",
                                     "dH/du = f_u^T lambda_x + lambda_CO R u (zero at optimum)"),
    }


def _problem_and_history(prob, solver, res):
    return {
        "node_time": _var("node", res.t_nodes, "s", "time of each shooting node"),
        "node_residual": _var("node", _node_residuals(prob, solver, res.Z), "SI (mixed)",
                              "max |jump into the node| at the final iterate (node 0: initial "
                              "conditions; last node also: terminal conditions)"),
        "x_trim": _var("state", np.r_[prob.x_trim, 0.0], "SI (see state_unit)",
                       "trim state the model is linearised about (x_CO: 0)"),
        "u_trim": _var("control", prob.u_trim, "rad", "trim controls"),
        "q_weight": _var("reduced_state", prob.q, "SI-2 (reduced_unit-2)",
                         "diagonal of the state weight Q (Table 1 with config overrides)"),
        "r_weight": _var("control", prob.r, "rad-2", "diagonal of the control weight R (Eq. 17)"),
        "terminal_constraint": _var("reduced_state",
                                    np.array([int(k in prob.terminal) for k in REDUCED_NAMES]),
                                    "1", "1 if xbar(tf) = xbar_target(tf) is imposed"),
        "residual": _var("iteration", res.residual, "SI (mixed)",
                         "max |F| over all jumps and boundary conditions"),
        "step": _var("iteration", res.step, "1",
                     "scaled RMS norm of the undamped Newton correction"),
        "damping": _var("iteration", res.damping, "1", "accepted damping factor alpha"),
        "seconds": _var("iteration", res.seconds, "s", "wall time of the iteration after JIT "
                        "warm-up"),
        "rebuilt": _var("iteration", res.rebuilt.astype(np.int8), "1",
                        "1 if the iteration rebuilt the Jacobian blocks"),
    }


def _attrs(prob, solver, res, maneuver_name, start_label, hu):
    man, model = prob.maneuver, prob.model
    return dict(
        title=f"rotorstudy solution: {maneuver_name} with {model} at NS{solver.ns}-NI{solver.ni}",
        maneuver=maneuver_name, maneuver_type=man.type, flight=man.start, model=model,
        ns=int(solver.ns), ni=int(solver.ni), start=start_label,
        converged=int(res.success), status=int(res.status), reason=res.reason,
        message=res.message, iterations=int(res.nit),
        cost=float(res.cost), cost_units="s",
        seconds_per_iteration=float(res.seconds_per_iteration),
        seconds_full_iteration=float(res.seconds_full_iteration),
        seconds_reuse_iteration=float(res.seconds_reuse_iteration),
        calls_per_iteration=float(res.calls_per_iteration), call_ratio=float(res.call_ratio),
        threads=int(solver.threads),
        nfev=int(res.nfev), njev=int(res.njev), jacobian=res.jacobian,
        reduced=prob.reduced_mode, tolerance=float(solver.tol),
        max_jump=float(res.max_jump), max_boundary=float(res.max_boundary),
        max_hamiltonian_gradient=float(np.nanmax(np.abs(hu))) if np.isfinite(hu).any()
        else float("nan"),
        failed_iteration=-1 if res.failed_iteration is None else int(res.failed_iteration),
        switched_at=int(res.extras.get("switched_at", -1)),
        terminal=" ".join(prob.terminal),
        t_final=float(prob.t_final), step_size=float(solver.h),
        control_limits=int(prob.clip),
    )


def solution_dataset(prob, solver, res, maneuver_name, start_label):
    """The solution file's dataset of a solve (module docstring).

    Parameters
    ----------
    prob : rotorstudy.ocp.TrackingProblem
    solver : rotorstudy.shooting.MultipleShooting
    res : rotorstudy.shooting.ShootingResult
    maneuver_name : str
    start_label : str
        ``impulsive`` or ``warm:<file name>``.
    """
    z = np.hstack([res.y, res.costate])
    hu = prob.hamiltonian_gradient(res.t, z, res.u)
    data = {**_trajectories(prob, res, maneuver_name, hu), **_problem_and_history(prob, solver, res)}
    ds = xr.Dataset(data, coords=_coords(prob, solver, res))
    ds.attrs.update(_attrs(prob, solver, res, maneuver_name, start_label, hu))
    return ds


# ------------------------------------------------------------ reading a solution file back
def attr(ds, key, default=None):
    """An attribute as a plain Python value (netCDF gives numpy scalars or 1-element arrays)."""
    value = ds.attrs.get(key, default)
    if isinstance(value, np.ndarray) and value.size == 1:
        value = value.item()
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, bytes):
        value = value.decode()
    return value


def is_converged(ds):
    """True only if the file says ``converged == 1``; a missing or unreadable flag is False."""
    value = attr(ds, "converged", 0)
    if isinstance(value, str):
        return value.strip().lower() in ("1", "true", "yes")
    try:
        return int(value) == 1
    except (TypeError, ValueError):
        return False


# ------------------------------------------------------------ task performance in the file
#: prefix of the performance attributes (:meth:`rotorstudy.performance.PerformanceResult.attrs`)
PERFORMANCE_PREFIX = "performance_"
#: ``performance_verdict`` of a solution that did not converge: its last iterate is no solution
NOT_ASSESSED = "not assessed"


def performance_attrs(ds, spec):
    """The task-performance attributes of a solution, for its file.

    Parameters
    ----------
    ds : xarray.Dataset
        A solution (:func:`solution_dataset`), with ``reduced`` and ``reduced_target``.
    spec : rotorstudy.performance.PerformanceSpec or None
        The manoeuvre's bounds (``ManeuverSpec.performance``); None: no attributes.

    Returns
    -------
    dict
        For a converged solution :meth:`~rotorstudy.performance.PerformanceResult.attrs` of
        :func:`~rotorstudy.performance.assess_solution` (``performance_verdict`` desired,
        adequate or inadequate; ``performance_{desired,adequate}_met``; the window, the share
        required, the time limits and settle times; per output its unit, bands, shares,
        final and largest errors, entry times) and ``performance_assessed = 1``. For one that
        did not converge only ``performance_verdict = "not assessed"``,
        ``performance_assessed = 0``, ``performance_outputs`` and ``performance_note`` (why):
        a verdict on an iterate that is not a solution would pass for one.
    """
    if spec is None:
        return {}
    p = PERFORMANCE_PREFIX
    if not is_converged(ds):
        return {f"{p}verdict": NOT_ASSESSED, f"{p}assessed": 0,
                f"{p}outputs": " ".join(spec.output_names),
                f"{p}note": "the solve did not converge ("
                            f"{attr(ds, 'reason') or 'reason not recorded'}): its last iterate "
                            "is not a solution, so its task performance is not assessed"}
    try:
        result = assess_solution(ds, spec)
    except ValueError as exc:      # a window outside the horizon, non-finite values
        log.warning("task performance of %s with %s not assessed: %s", attr(ds, "maneuver"),
                    attr(ds, "model"), exc)
        return {f"{p}verdict": NOT_ASSESSED, f"{p}assessed": 0,
                f"{p}outputs": " ".join(spec.output_names), f"{p}note": str(exc)}
    log.info("task performance of %s with %s: %s", attr(ds, "maneuver"), attr(ds, "model"),
             result.verdict)
    return dict(result.attrs(p), **{f"{p}assessed": 1})
