"""Three-state Pitt–Peters dynamic inflow (Pitt & Peters 1981; Peters & HaQuang 1988).

M lambda_dot / Omega + L^-1 lambda = [C_T, C_s, C_c], with L = Ltilde V^-1, in the order
(lambda_0, lambda_1s, lambda_1c) of the reference. Here C_s and C_c are the rotor's lift moment
coefficients sum_k int dT (r/R) sin(psi_k) / (rho pi R^2 (Omega R)^2 R), likewise with cos: lift
on the advancing side (psi = 90 deg) drives lambda_1s, lift over the tail (psi = 0) drives
lambda_1c.

Sign of the lambda_0 -- C_c coupling. Peters & HaQuang write the model with the standard roll and
pitch moments C_L (right side down) and C_M (nose up) as forcing, with negative harmonic entries
of M and L. Converted to the forcing used here (C_s = -C_L, C_c = -C_M) and positive harmonic
entries, Ltilde = [[1/2, 0, -15 pi X/64], [0, 2(1+X^2), 0], [15 pi X/64, 0, 2(1-X^2)]]: the
statics give Glauert's longitudinal gradient (lambda_1c = 15 pi X/64 C_T / V_T, inflow larger
over the tail) and lift over the tail lowers the mean inflow. The symmetric matrix printed in
reference/bo105.md with positive diagonal is indefinite for wake skew chi > 77.7 deg
(1 - X^2 < (15 pi X/64)^2 / (1/2)) and gave an unstable inflow root of +360 rad/s at 60 kt;
with the signs above Ltilde's eigenvalues have positive real parts at every skew.

Assumption: the harmonics are taken in hub axes, with the wake-skew angle from the
in-plane hub speed; exact without sideslip, approximate with it.
"""
import numpy as np

from .jit import njit

M0 = 8.0 / (3.0 * np.pi)
M1 = 16.0 / (45.0 * np.pi)


@njit
def atan2c(y, x):
    """atan2 that also runs on complex numbers (complex-step derivatives).

    Branches on the real parts; arctan of the ratio is analytic, so the complex step carries the
    exact derivative. Returns 0 at the origin.
    """
    xr = x.real
    yr = y.real
    if xr > 0.0:
        return np.arctan(y / x)
    if xr < 0.0:
        return np.arctan(y / x) + (np.pi if yr >= 0.0 else -np.pi)
    if yr > 0.0:
        return 0.5 * np.pi - np.arctan(x / y)
    if yr < 0.0:
        return -0.5 * np.pi - np.arctan(x / y)
    return 0.0 * y


@njit
def mass_flow(lam0, mu, mu_z):
    """Total inflow, V_T, V and wake-skew parameter X = tan(chi/2).

    mu : float  In-plane advance ratio [-]. mu_z : float  Hub velocity along the shaft, down,
    over Omega R [-]. Returns lam_t (total inflow through the disc, positive down), V_T, V, X.
    """
    lam_t = lam0 - mu_z
    vt = np.sqrt(mu * mu + lam_t * lam_t + 1e-12)
    vm = (mu * mu + lam_t * (lam_t + lam0)) / vt
    chi = atan2c(mu, lam_t)
    X = np.tan(0.5 * chi)
    return lam_t, vt, vm, X


@njit
def inflow_rates(lam0, lam1c, lam1s, CT, Cs, Cc, mu, mu_z, omega, out, k):
    """Pitt–Peters state derivatives, written to out[k:k+3] in the order lambda_0, lambda_1c, lambda_1s."""
    lam_t, vt, vm, X = mass_flow(lam0, mu, mu_z)
    # Ltilde in (0, 1s, 1c) order and our forcing signs: [[1/2, 0, -c], [0, 2(1+X^2), 0],
    # [c, 0, 2(1-X^2)]], c = 15 pi X / 64 (see the module docstring for the sign of L_0c)
    a = 0.5
    c = 15.0 * np.pi * X / 64.0
    d = 2.0 * (1.0 - X * X)
    b = 2.0 * (1.0 + X * X)
    det = a * d + c * c
    # Ltilde^-1 lambda
    y0 = (d * lam0 + c * lam1c) / det
    yc = (-c * lam0 + a * lam1c) / det
    ys = lam1s / b
    # L^-1 lambda = V Ltilde^-1 lambda
    out[k + 0] = omega * (CT - vt * y0) / M0
    out[k + 1] = omega * (Cc - vm * yc) / M1
    out[k + 2] = omega * (Cs - vm * ys) / M1
