"""Rigid-body 6-DOF equations with gravity, Ixz and full kinematics (body axes x fwd, y right, z down).

Euler angles phi, theta, psi in 3-2-1 order. Earth axes: x_E along the initial heading, y_N to its
right, h altitude positive up.
"""
import numpy as np

from .jit import njit
from .params import P_G, P_IXX, P_IXZ, P_IYY, P_IZZ, P_MASS


@njit
def gravity_body(phi, theta, g, like):
    """Gravity acceleration in body axes [m/s^2], an array of the dtype of ``like``."""
    out = np.zeros(3, dtype=like.dtype)
    gx, gy, gz = gravity_components(phi, theta, g)
    out[0], out[1], out[2] = gx, gy, gz
    return out


@njit
def gravity_components(phi, theta, g):
    """Gravity acceleration in body axes as a tuple (gx, gy, gz) [m/s^2]."""
    return (-g * np.sin(theta), g * np.sin(phi) * np.cos(theta),
            g * np.cos(phi) * np.cos(theta))


@njit
def rigid_body_accelerations(x, force, moment, P, out):
    """Body accelerations [udot vdot wdot pdot qdot rdot] from total external loads.

    Parameters
    ----------
    x : ndarray  State, first 12 entries used (u v w p q r phi theta psi x_E y_N h).
    force : ndarray (3,)  Aerodynamic and rotor forces in body axes, gravity excluded [N].
    moment : ndarray (3,)  Moments about the centre of gravity in body axes [N m].
    out : ndarray (6,)  Written in place: the load part (:func:`load_accelerations`, affine
        in the loads) plus gravity and the velocity-product terms.
    """
    Ixx, Iyy, Izz, Ixz = P[P_IXX], P[P_IYY], P[P_IZZ], P[P_IXZ]
    u, v, w, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    gx, gy, gz = gravity_components(x[6], x[7], P[P_G])
    # I w_dot = M - w x (I w), I = [[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]]
    hx = Ixx * p - Ixz * r
    hy = Iyy * q
    hz = Izz * r - Ixz * p
    load_accelerations(force[0], force[1], force[2], moment[0] - (q * hz - r * hy),
                       moment[1] - (r * hx - p * hz), moment[2] - (p * hy - q * hx), P, out)
    out[0] += r * v - q * w + gx
    out[1] += p * w - r * u + gy
    out[2] += q * u - p * v + gz


@njit
def load_accelerations(fx, fy, fz, mx, my, mz, P, out):
    """The accelerations that the loads (fx, fy, fz) [N] and (mx, my, mz) [N m] about the CG
    alone give the rigid body: force / m and I^-1 moment, written to out[0:6]."""
    m = P[P_MASS]
    Ixx, Iyy, Izz, Ixz = P[P_IXX], P[P_IYY], P[P_IZZ], P[P_IXZ]
    det = Ixx * Izz - Ixz * Ixz
    out[0] = fx / m
    out[1] = fy / m
    out[2] = fz / m
    out[3] = (Izz * mx + Ixz * mz) / det
    out[4] = my / Iyy
    out[5] = (Ixz * mx + Ixx * mz) / det


@njit
def kinematics(x, out):
    """Euler-angle rates and earth-frame position rates, written to out[6:12]."""
    u, v, w, p, q, r = x[0], x[1], x[2], x[3], x[4], x[5]
    phi, theta, psi = x[6], x[7], x[8]
    sf, cf = np.sin(phi), np.cos(phi)
    ct = np.cos(theta)
    out[6] = p + (q * sf + r * cf) * np.tan(theta)
    out[7] = q * cf - r * sf
    out[8] = (q * sf + r * cf) / ct
    cf, ct, st = np.cos(phi), np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    out[9] = ct * cp * u + (sf * st * cp - cf * sp) * v + (cf * st * cp + sf * sp) * w
    out[10] = ct * sp * u + (sf * st * sp + cf * cp) * v + (cf * st * sp - sf * cp) * w
    out[11] = -(-st * u + sf * ct * v + cf * ct * w)
