"""Quasi-static tail rotor, Padfield fuselage polynomials and empennage (tailplane, fin)."""
import numpy as np

from .inflow import atan2c
from .jit import njit
from .params import (
    P_ATR, P_BLOCK, P_D0TR, P_D2TR, P_EMP_NORMAL, P_FALIM, P_FIN, P_FM, P_FN, P_FVREF, P_FWASH, P_FX, P_FY, P_FZ, P_OMEGA, P_OMTR, P_R, P_RHO, P_RTR, P_SHAFT, P_STR, P_TP, P_XTR, P_ZTR,
)


@njit
def smooth_clamp(a, lim):
    """C-infinity saturation: ~a for |a| < 0.8 lim (error < 0.2 %), tends to +-lim beyond."""
    s2 = (a / lim) * (a / lim)
    s4 = s2 * s2
    s8 = s4 * s4
    # s^16 by products (a complex power of a negative real would pick up a rounding imaginary part)
    return a / (1.0 + s8 * s8) ** (1.0 / 16.0)


@njit
def tail_rotor(x, u, P, out):
    """Tail-rotor thrust by uniform momentum inflow solved at every call (states eliminated).

    Thrust acts along +y (to the right, yawing the nose left), at x_tr (aft, negative) and z_tr
    (above, negative). Fin blockage scales the thrust. Returns (thrust [N], power [W]);
    adds force and moment contributions to out[0:3], out[3:6].
    """
    rho = P[P_RHO]
    R, om = P[P_RTR], P[P_OMTR]
    s, a = P[P_STR], P[P_ATR]
    xt, zt = P[P_XTR], P[P_ZTR]
    uu, vv, ww, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    # velocity at the tail-rotor hub: v + w x r_tr, r_tr = (xt, 0, zt)
    vx = uu + q * zt
    vy = vv + r * xt - p * zt
    vz = ww - q * xt
    vtip = om * R
    mu = np.sqrt(vx * vx + vz * vz) / vtip
    mu_z = -vy / vtip  # velocity opposite the thrust direction, over tip speed
    theta = u[3]
    lam = 0.05 + 0.0 * theta
    ct = 0.0 * theta
    for _ in range(30):
        ct = 0.5 * a * s * (theta * (1.0 / 3.0 + 0.5 * mu * mu) + 0.5 * (mu_z - lam))
        vt = np.sqrt(mu * mu + (lam - mu_z) * (lam - mu_z) + 1e-12)
        g = lam - ct / (2.0 * vt)
        dct = -0.25 * a * s
        dvt = (lam - mu_z) / vt
        dg = 1.0 - (dct * vt - ct * dvt) / (2.0 * vt * vt)
        step = g / dg
        lam -= step
        if abs(step) < 1e-14:
            break
    ct = 0.5 * a * s * (theta * (1.0 / 3.0 + 0.5 * mu * mu) + 0.5 * (mu_z - lam))
    area = np.pi * R * R
    thrust = P[P_BLOCK] * rho * area * vtip * vtip * ct
    delta = P[P_D0TR] + P[P_D2TR] * ct * ct
    cq = ct * (lam - mu_z) + s * delta / 8.0 * (1.0 + 3.0 * mu * mu)
    power = rho * area * vtip ** 3 * cq
    out[1] += thrust
    # moment r x F with F = (0, T, 0): (-zt T, 0, xt T)
    out[3] += -zt * thrust
    out[5] += xt * thrust
    return thrust, power


@njit
def _cubic(P, k, a):
    return P[k] + a * (P[k + 1] + a * (P[k + 2] + a * P[k + 3]))


@njit
def fuselage_downwash(lam0, chi, P):
    """Main-rotor downwash at the fuselage along the shaft [m/s]: the wash factor times the
    mean induced velocity lambda_0 Omega R, times cos^2 of the wake skew chi [rad] (the wake
    passes behind the fuselage as it skews)."""
    return P[P_FWASH] * lam0 * (P[P_OMEGA] * P[P_R]) * np.cos(chi) * np.cos(chi)


@njit
def fuselage(x, wash_down, P, out):
    """Padfield fuselage polynomials with a smooth saturation of the angles past the limit.

    wash_down : float  Main-rotor downwash velocity at the fuselage, along the shaft [m/s].
    Forces scale with (V_f / v_ref)^2, V_f the fuselage velocity relative to the air.
    """
    its = P[P_SHAFT]
    uf = x[0] + wash_down * np.sin(its)
    vf = x[1]
    wf = x[2] - wash_down * np.cos(its)
    v2 = uf * uf + vf * vf + wf * wf
    scale = v2 / (P[P_FVREF] * P[P_FVREF])
    lim = P[P_FALIM]
    alpha = smooth_clamp(atan2c(wf, uf), lim)
    beta = smooth_clamp(atan2c(vf, np.sqrt(uf * uf + wf * wf + 1e-12)), lim)
    out[0] += scale * _cubic(P, P_FX, alpha)
    out[1] += scale * _cubic(P, P_FY, beta)
    out[2] += scale * _cubic(P, P_FZ, alpha)
    out[4] += scale * _cubic(P, P_FM, alpha)
    out[5] += scale * _cubic(P, P_FN, beta)


@njit
def _surface(P, k, vx, vn, rho):
    """Lift of a lifting surface: returns (force along x, force along the normal axis).

    vx : velocity along body x; vn : velocity along the surface-normal axis (z for the tailplane,
    y for the fin). The force (rho / 2) V^2 S C_L, V^2 = vx^2 + vn^2, is perpendicular to the
    local velocity in that plane (modelling.empennage_force: lift, the default) or along the
    surface's normal, with no x component (surface_normal: Padfield's tailplane and fin forces,
    as the HEROES toolbox's stabiliser model says). C_L saturates smoothly at cl_max
    (C_L = cl_max tanh(a alpha / cl_max)). Profile drag is neglected.
    """
    area, a, clmax, inc = P[k], P[k + 3], P[k + 4], P[k + 5]
    vv = np.sqrt(vx * vx + vn * vn + 1e-12)  # regularised at 1e-6 m/s (complex steps in hover)
    alpha = atan2c(vn, vx) + inc
    cl = clmax * np.tanh(a * alpha / clmax)
    half = 0.5 * rho * area * cl * vv
    if P[P_EMP_NORMAL] != 0.0:
        return 0.0 * half, -half * vv
    return half * vn, -half * vx


@njit
def empennage(x, P, out):
    """Horizontal tailplane and vertical fin, at their positions (x aft negative, z above negative)."""
    rho = P[P_RHO]
    uu, vv, ww, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    # tailplane at (xt, 0, zt)
    xt, zt = P[P_TP + 1], P[P_TP + 2]
    vx = uu + q * zt
    vz = ww - q * xt
    fx, fz = _surface(P, P_TP, vx, vz, rho)
    out[0] += fx
    out[2] += fz
    # moment r x F, r = (xt, 0, zt), F = (fx, 0, fz): (0, zt fx - xt fz, 0)
    out[4] += zt * fx - xt * fz
    # fin at (xf, 0, zf)
    xf, zf = P[P_FIN + 1], P[P_FIN + 2]
    vx = uu + q * zf
    vy = vv + r * xf - p * zf
    fx, fy = _surface(P, P_FIN, vx, vy, rho)
    out[0] += fx
    out[1] += fy
    # r x F, F = (fx, fy, 0): (-zf fy, zf fx, xf fy)
    out[3] += -zf * fy
    out[4] += zf * fx
    out[5] += xf * fy
