"""Main rotor: rigid blades on a centre spring (or offset hinge), blade-element loads per blade.

Conventions (DESIGN §2): the rotor turns counter-clockwise seen from above; blade azimuth
psi_k = Omega t + 2 pi k / N, zero over the tail. Hub axes are body axes tilted forward by the
shaft tilt. Blade k's flap is beta_k = beta_0 + beta_1c cos psi_k + beta_1s sin psi_k (the
reactionless mode of a four-bladed rotor is not modelled: tip-path-plane dynamics, as the paper's
Eq. 27). Pitch: theta = delta_0 + twist r/R + delta_1c cos psi + delta_1s sin psi (Padfield's
convention: delta_1s > 0 tilts the disc aft, delta_1c > 0 tilts it left).

Section loads are the paper's quasi-linear Eq. 25 with drag delta_0 + delta_2 C_T^2, integrated
from the hinge (or root cut-out) to the tip by Gauss–Legendre. No ordering scheme: the blade
kinematics (hub motion, body rates, flap angle and rate) enter with their exact trigonometric form.

Assumptions named here:
- uniform blade mass from the hinge to the tip, so that S_beta = 1.5 I_beta / (R - e) and blade
  mass 3 I_beta / (R - e)^2;
- blade weight and inertial forces are part of the airframe mass: the hub receives the blades'
  aerodynamic forces, the moments of those forces except the flap-hinge component, the spring
  moment and, for an offset hinge, the moment about the hub centre of the blade's inertial and
  gravity force at the hinge (centrifugal tension included; body and multiblade flap
  accelerations left out of that moment);
- the C_T in the drag law is the momentum value 2 lambda_0 V_T of the inflow state (equal to the
  rotor's thrust coefficient whenever the inflow is in equilibrium);
- rotor speed is constant (governed).
"""
import numpy as np

from .jit import njit
from .params import (
    P_A0, P_CHORD, P_DELTA0, P_DELTA2, P_EHINGE, P_GAUSS, P_IBETA, P_KBETA, P_NB, P_NG,
    P_OMEGA, P_R, P_RHO, P_ROOT, P_SHAFT, P_TWIST, P_XHUB, P_YHUB, P_ZHUB,
)
from .inflow import mass_flow

# layout of the rotor output array
RO_F = 0        # hub force, body axes [N] (3)
RO_M = 3        # hub moment about the CG, body axes [N m] (3)
RO_FLAP = 6     # multiblade flap generalised forces at zero MBC and body accelerations (3) [N m]
RO_CPL = 9      # coupling of MBC flap rows to body accelerations, 3 x 6 row-major (18)
RO_CT = 27      # thrust coefficient along the shaft [-]
RO_CS = 28      # lift moment coefficient, sine [-]
RO_CC = 29      # lift moment coefficient, cosine [-]
RO_POWER = 30   # main-rotor power [W]
RO_MU = 31      # in-plane advance ratio [-]
RO_MUZ = 32     # hub velocity down the shaft over tip speed [-]
RO_CHI = 33     # wake skew angle [rad]
RO_SIZE = 34


@njit
def cross(a, b):
    out = np.empty(3)
    out[0] = a[1] * b[2] - a[2] * b[1]
    out[1] = a[2] * b[0] - a[0] * b[2]
    out[2] = a[0] * b[1] - a[1] * b[0]
    return out


@njit
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit
def hub_rotation(P):
    """T_HB: hub-axis components = T_HB @ body-axis components (shaft tilted forward)."""
    its = P[P_SHAFT]
    T = np.zeros((3, 3))
    T[0, 0] = np.cos(its)
    T[0, 2] = np.sin(its)
    T[1, 1] = 1.0
    T[2, 0] = -np.sin(its)
    T[2, 2] = np.cos(its)
    return T


@njit
def blade_mass_moments(P):
    """(m_b, S_beta, I_beta) about the hinge for uniform spanwise mass [kg, kg m, kg m^2]."""
    L = P[P_R] - P[P_EHINGE]
    ib = P[P_IBETA]
    mp = 3.0 * ib / L ** 3
    return mp * L, 0.5 * mp * L * L, ib


@njit
def main_rotor(x, u, t, P, gb, out):
    """Main-rotor loads and flap generalised forces at state x, controls u, time t.

    Parameters
    ----------
    x : ndarray (21,)  M4 state (DESIGN §2 order), SI.
    u : ndarray (4,)  Controls [rad].
    t : float  Time [s]; sets the blade azimuths.
    P : ndarray  Parameter array.
    gb : ndarray (3,)  Gravity in body axes [m/s^2].
    out : ndarray (RO_SIZE,)  Written in place (layout RO_*).
    """
    for i in range(RO_SIZE):
        out[i] = 0.0
    rho = P[P_RHO]
    R = P[P_R]
    om = P[P_OMEGA]
    nb = int(P[P_NB])
    chord = P[P_CHORD]
    a0 = P[P_A0]
    e = P[P_EHINGE]
    kb = P[P_KBETA]
    twist = P[P_TWIST]
    ng = int(P[P_NG])
    mb, sb_, ib = blade_mass_moments(P)
    vtip = om * R
    area = np.pi * R * R
    norm_f = rho * area * vtip * vtip

    T = hub_rotation(P)
    vb = x[0:3]
    wb = x[3:6]
    rh = np.empty(3)
    rh[0], rh[1], rh[2] = P[P_XHUB], P[P_YHUB], P[P_ZHUB]
    vhub_b = vb + cross(wb, rh)
    vh = T @ vhub_b
    wh = T @ wb
    ahub0 = T @ (cross(wb, vb) + cross(wb, cross(wb, rh)))
    gh = T @ gb

    lam0, lam1c, lam1s = x[12], x[13], x[14]
    b0d, b1cd, b1sd = x[15], x[16], x[17]
    b0, b1c, b1s = x[18], x[19], x[20]
    mu = np.sqrt(vh[0] * vh[0] + vh[1] * vh[1]) / vtip
    mu_z = vh[2] / vtip
    lam_t, vt, vm, X = mass_flow(lam0, mu, mu_z)
    ct_est = 2.0 * lam0 * vt
    delta = P[P_DELTA0] + P[P_DELTA2] * ct_est * ct_est
    dela = delta / a0
    half = 0.5 * a0 * rho * chord

    r0 = e if e > P[P_ROOT] * R else P[P_ROOT] * R
    span = R - r0

    fh = np.zeros(3)
    mh = np.zeros(3)
    flap = np.zeros(3)
    cpl = np.zeros((3, 6))
    ct = 0.0
    cs = 0.0
    cc = 0.0
    ez = np.zeros(3)
    ez[2] = 1.0
    for k in range(nb):
        psi = om * t + 2.0 * np.pi * k / nb
        c, s = np.cos(psi), np.sin(psi)
        beta = b0 + b1c * c + b1s * s
        bdot = b0d + b1cd * c + b1sd * s + om * (-b1c * s + b1s * c)
        bdd_kin = -2.0 * om * b1cd * s + 2.0 * om * b1sd * c - om * om * (b1c * c + b1s * s)
        theta_k = u[0] + u[1] * c + u[2] * s
        cb, sbt = np.cos(beta), np.sin(beta)
        er = np.array([-c, s, 0.0])
        et = np.array([s, c, 0.0])
        es = np.array([-c * cb, s * cb, -sbt])
        en = np.array([c * sbt, -s * sbt, -cb])
        fa = np.zeros(3)
        ma = np.zeros(3)
        mflap_aero = 0.0
        for i in range(ng):
            r = r0 + span * P[P_GAUSS + i]
            wgt = span * P[P_GAUSS + ng + i]
            rho_h = r - e
            rp = e * er + rho_h * es
            vrel = (e * om + rho_h * om * cb) * et + rho_h * bdot * en
            vp = vh + cross(wh, rp) + vrel
            rbar = r / R
            vi = vtip * (lam0 + lam1c * rbar * c + lam1s * rbar * s)
            ut = dot(vp, et)
            up = vi * cb + dot(vp, en)
            th = theta_k + twist * rbar
            u2 = ut * ut + up * up
            dfz = half * (th * u2 - (1.0 + dela) * ut * up)
            dfx = half * (th * ut * up - up * up + dela * u2)
            df = (dfz * wgt) * en - (dfx * wgt) * et
            fa += df
            ma += cross(rp, df)
            mflap_aero += rho_h * dfz * wgt
            dt = -df[2]
            ct += dt
            cs += dt * rbar * s
            cc += dt * rbar * c
        # flap equation of blade k: I_beta beta_k'' + C_k . acc = F_k
        sv1 = (e * sb_) * er + ib * es
        vv1 = (e * om * sb_ + ib * om * cb) * et + (ib * bdot) * en
        inert = (sb_ * dot(en, ahub0) + dot(en, cross(wh, cross(wh, sv1)))
                 + 2.0 * dot(en, cross(wh, vv1))
                 + e * om * om * sb_ * sbt + ib * om * om * sbt * cb + ib * bdd_kin)
        fk = mflap_aero - kb * beta - inert + sb_ * dot(en, gh)
        nbv = T.T @ en
        ck_ang = sb_ * cross(rh, nbv) + T.T @ cross(sv1, en)
        w0 = 1.0 / nb
        w1 = 2.0 * c / nb
        w2 = 2.0 * s / nb
        flap[0] += w0 * fk
        flap[1] += w1 * fk
        flap[2] += w2 * fk
        for j in range(3):
            cpl[0, j] += w0 * sb_ * nbv[j]
            cpl[1, j] += w1 * sb_ * nbv[j]
            cpl[2, j] += w2 * sb_ * nbv[j]
            cpl[0, 3 + j] += w0 * ck_ang[j]
            cpl[1, 3 + j] += w1 * ck_ang[j]
            cpl[2, 3 + j] += w2 * ck_ang[j]
        # hub loads of blade k (hub axes, about the hub centre)
        ak = -et  # flap-hinge axis (positive flap up)
        mhinge = ma - cross(e * er, fa)
        mk = ma - dot(ak, mhinge) * ak - (kb * beta) * et
        if e > 0.0:
            sv0 = (e * mb) * er + sb_ * es
            vv0 = (e * om * mb + sb_ * om * cb) * et + (sb_ * bdot) * en
            # full inertial and gravity force of the blade at its hinge (body accelerations and
            # MBC flap accelerations left out), including the centrifugal tension along the span
            arel = (-e * om * om * mb) * er + sb_ * (bdd_kin * en - bdot * bdot * es
                                                     - 2.0 * om * bdot * sbt * et
                                                     - om * om * cb * er)
            fin = mb * (gh - ahub0) - cross(wh, cross(wh, sv0)) - 2.0 * cross(wh, vv0) - arel
            mk += cross(e * er, fin)
        fh += fa
        mh += mk
    fb = T.T @ fh
    mbv = T.T @ mh + cross(rh, fb)
    for j in range(3):
        out[RO_F + j] = fb[j]
        out[RO_M + j] = mbv[j]
        out[RO_FLAP + j] = flap[j]
        for i in range(6):
            out[RO_CPL + 6 * j + i] = cpl[j, i]
    out[RO_CT] = ct / norm_f
    out[RO_CS] = cs / (norm_f * R)
    out[RO_CC] = cc / (norm_f * R)
    out[RO_POWER] = om * mh[2]
    out[RO_MU] = mu
    out[RO_MUZ] = mu_z
    out[RO_CHI] = np.arctan2(mu, lam_t)
