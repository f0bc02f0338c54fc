"""The segment kernels of one kind of dynamics, as the solver calls them.

One class for both kinds (the kernels choose the stage from the problem array): it holds the
block modes the dynamics offers and runs the one parallel segment kernel for each task.
"""
from __future__ import annotations

import numpy as np

from rotorstudy.kernels import layout, segments

_E2 = np.empty((0, 0))
_E3 = np.empty((0, 0, 0))
#: block method -> Jacobian mode of a stage
_MODES = {"gauss_newton": segments.GAUSS_NEWTON, "exact": segments.EXACT,
          "segment_hessian": segments.SEGMENT_HESSIAN}


class SegmentKernels:
    """Segment kernels of one kind of dynamics.

    Parameters
    ----------
    modes : tuple of str
        Block modes of the variational equations the stage offers (``"exact"``,
        ``"gauss_newton"``), the first the default; forward differences (``"fd"``) always.
    """

    def __init__(self, modes):
        self.modes = tuple(modes)

    def _run(self, task, Z, P, tgt, steps=_E2, base=_E2, ends=_E2, G=_E3, traj=_E2, ctrl=_E2,
             mode=0):
        segments.segments(task, Z, P, tgt, steps, base, ends, G, traj, ctrl, mode)

    def ends(self, Z, P, tgt, ends):
        """End states of every segment into ``ends`` (NS, N); NaN rows where one blew up."""
        self._run(segments.ENDS, Z, P, tgt, ends=ends)

    def variational(self, Z, P, tgt, ends, G, method):
        """End states and blocks G_j (NS, N, N) from the variational equations."""
        self._run(segments.VARIATIONAL, Z, P, tgt, ends=ends, G=G, mode=_MODES[method])

    def fd(self, Z, P, tgt, steps, base, G):
        """Blocks by forward differences of the segment integrations (the paper's way)."""
        self._run(segments.FD, Z, P, tgt, steps=steps, base=base, G=G)

    def trajectories(self, Z, P, tgt, traj, ctrl):
        """z and dU at every integration point but the last, into traj (NS NI, N), ctrl."""
        self._run(segments.TRAJECTORY, Z, P, tgt, traj=traj, ctrl=ctrl)

    def warm_up(self, P, tgt, Z):
        """Compile (or load from numba's cache) every task on a one-segment, one-step copy of
        the problem, so that iteration times exclude compilation."""
        P1 = layout.set_grid(P.copy(), 1, 1, P[layout.P_H])
        N = Z.shape[1]
        Z = np.ascontiguousarray(Z[:2])
        tgt = np.ascontiguousarray(tgt[:3])
        ends = np.empty((1, N))
        G = np.empty((1, N, N))
        self.ends(Z, P1, tgt, ends)
        for method in self.modes:
            self.variational(Z, P1, tgt, ends, G, method)
        self.fd(Z, P1, tgt, np.full((2, N), 1e-6), ends, G)
        self.trajectories(Z, P1, tgt, np.empty((1, N)), np.empty((1, 4)))
