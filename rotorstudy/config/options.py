"""The solver's options for one solve: :class:`SolverOptions`, resolved once from ``solve``.

The ``solve`` section holds one set of keys for the linear models (M1, M2: ``jacobian``,
``reuse``, ``broyden``) and one for the nonlinear ones (M3, M4: ``nonlinear_jacobian``, per
model or for both, ``nonlinear_reuse``, ``nonlinear_broyden``, ``nonlinear_fallback``), and the amplitude
continuation (``continuation.amplitude``, ``continuation.retry``; a grids entry's own keys over
them); every default is in the schema. :meth:`SolverOptions.for_model` picks the set of one model, so
nothing below the plan reads a configuration mapping.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from rotorstudy.states import CONTROL_NAMES, NONLINEAR_MODELS

__all__ = ["SolverOptions"]


@dataclass(frozen=True)
class SolverOptions:
    """How one solve is solved: the Newton iteration and the problem's solver-side settings.

    Parameters
    ----------
    jacobian : str
        Segment blocks: ``exact`` or ``fd`` (M1, M2); ``gauss_newton``, ``exact``,
        ``segment_hessian`` or ``fd`` (M3, M4).
    tol : float
        Convergence tolerance on the scaled maximum norm of the Newton correction [-].
    max_iterations : int
        Newton iteration limit [-].
    reuse : int
        Iterations that may keep the blocks of the last rebuild [-].
    broyden : bool
        Broyden rank-one updates of kept blocks.
    fallback : str or None
        M3, M4 with Gauss-Newton blocks: the blocks to continue with when it stalls (None:
        never switch; the linear models have none).
    damping_initial, damping_min : float
        First and smallest damping factor of the damped Newton iteration [-].
    reduced : {'exact', 'linear'}
        psi_dot of the cost from the full state, or linearised about trim (linear models only).
    control_limits : tuple of (str, float, float)
        Full-control limits ``(control, min, max)`` [rad] (linear models only); empty: none.
    continuation : tuple of float
        Amplitude fractions the solve goes through, increasing and ending in 1
        (:func:`rotorstudy.solve.run`); ``(1.0,)``: the manoeuvre solved at once.
    retry : tuple of float
        Amplitude fractions of the retry after a failed solve, from the same start; empty: no
        retry. Nonlinear models only: the linear models' problems are linear-quadratic but for
        the heading-rate term of the cost, so a scaled problem is no easier (``()`` for them).
    retry_jacobian : str or None
        The segment blocks of the retry's solves (None: the same as the first attempt's).
    halvings : int
        Step control of a continuation: how often a failed step is halved per configured
        fraction (0: a continuation stops at its first failed step).
    """

    jacobian: str
    tol: float
    max_iterations: int
    reuse: int
    broyden: bool
    fallback: str | None
    damping_initial: float
    damping_min: float
    reduced: str = "exact"
    control_limits: tuple = ()
    continuation: tuple = (1.0,)
    retry: tuple = ()
    retry_jacobian: str | None = None
    halvings: int = 0

    @classmethod
    def for_model(cls, solve, model, max_iterations=None, continuation=None):
        """The options of ``model`` from a ``solve`` section with its defaults filled.

        Parameters
        ----------
        solve : Mapping
            The validated ``solve`` section (schema defaults set).
        model : {'M1', 'M2', 'M3', 'M4'}
        max_iterations : int, optional
            A study's own iteration limit (default the section's).
        continuation : Mapping, optional
            A grids entry's own ``continuation`` keys, over the section's.
        """
        nonlinear = model in NONLINEAR_MODELS
        if nonlinear:
            jac = solve["nonlinear_jacobian"]
            jacobian = jac.get(model, "gauss_newton") if isinstance(jac, dict) else jac
            reuse, broyden = solve["nonlinear_reuse"], solve["nonlinear_broyden"]
            fallback = None if solve["nonlinear_fallback"] == "none" else solve[
                "nonlinear_fallback"]
        else:
            jacobian, reuse, broyden, fallback = (solve["jacobian"], solve["reuse"],
                                                  solve["broyden"], None)
        limits = solve.get("control_limits_deg") or {}
        cont = dict(solve.get("continuation") or {}, **(continuation or {}))
        return cls(
            jacobian=jacobian, tol=float(solve["tolerance"]),
            max_iterations=int(solve["max_iterations"] if max_iterations is None
                               else max_iterations),
            reuse=int(reuse), broyden=bool(broyden), fallback=fallback,
            damping_initial=float(solve["damping"]["initial"]),
            damping_min=float(solve["damping"]["minimum"]),
            reduced="exact" if nonlinear else solve["reduced"],
            control_limits=tuple((name, math.radians(lo), math.radians(hi))
                                 for name, (lo, hi) in limits.items()),
            continuation=tuple(float(f) for f in cont.get("amplitude", (1.0,))),
            retry=tuple(float(f) for f in cont.get("retry", ())) if nonlinear else (),
            retry_jacobian=(None if not nonlinear or cont.get("retry_jacobian", "same") == "same"
                            else cont["retry_jacobian"]),
            halvings=int(cont.get("halvings", 0)),
        )

    def with_max_iterations(self, value):
        """The same options with another iteration limit."""
        return replace(self, max_iterations=int(value))

    def for_retry(self):
        """The options of the retry's solves: its blocks (``retry_jacobian``) if set."""
        if self.retry_jacobian is None or self.retry_jacobian == self.jacobian:
            return self
        return replace(self, jacobian=self.retry_jacobian)

    def shooting_kwargs(self):
        """Keyword arguments of :class:`rotorstudy.shooting.MultipleShooting`."""
        return dict(jacobian=self.jacobian, tol=self.tol, max_iterations=self.max_iterations,
                    reuse=self.reuse, broyden=self.broyden, fallback=self.fallback,
                    damping_initial=self.damping_initial, damping_min=self.damping_min)

    def limits(self):
        """``(u_min, u_max)`` full-control limits [rad] as lists in ``CONTROL_NAMES`` order
        (infinite for a control without one), or ``(None, None)`` without limits."""
        if not self.control_limits:
            return None, None
        u_min = [-math.inf] * len(CONTROL_NAMES)
        u_max = [math.inf] * len(CONTROL_NAMES)
        for name, lo, hi in self.control_limits:
            i = CONTROL_NAMES.index(name)
            u_min[i], u_max[i] = lo, hi
        return u_min, u_max
