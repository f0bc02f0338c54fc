"""Fixed-step classical RK4 for the nonlinear models (constant controls over the interval)."""
import numpy as np

from .jit import njit
from .models import m4_rhs


@njit
def rk4_m4(x0, u, t0, dt, n, P):
    """Integrate M4 over n RK4 steps of dt from (t0, x0) with constant controls u.

    Returns (x_end, x_mean) where x_mean is the time average over the interval by the trapezoid
    rule on the step points. A non-finite state stops the integration early (x_end non-finite).
    """
    x = x0.copy()
    xm = 0.5 * x0.copy()
    t = t0
    for _ in range(n):
        k1 = m4_rhs(x, u, t, P)
        k2 = m4_rhs(x + 0.5 * dt * k1, u, t + 0.5 * dt, P)
        k3 = m4_rhs(x + 0.5 * dt * k2, u, t + 0.5 * dt, P)
        k4 = m4_rhs(x + dt * k3, u, t + dt, P)
        x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        t += dt
        xm += x
        if not np.all(np.isfinite(x)):
            break
    xm -= 0.5 * x
    return x, xm / n
