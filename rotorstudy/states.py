"""One place for every state, control and cost-vector name, with its index, unit and long name.

Kernels use the integer offsets defined here; NetCDF coordinates and plot labels use the names,
units and long names. Order follows DESIGN §2 (the paper's Eq. 27 and Eq. 28).
"""

# (name, unit, long name)
_STATES = [
    ("u", "m s-1", "body-axis forward velocity"),
    ("v", "m s-1", "body-axis lateral velocity (right)"),
    ("w", "m s-1", "body-axis vertical velocity (down)"),
    ("p", "rad s-1", "roll rate"),
    ("q", "rad s-1", "pitch rate"),
    ("r", "rad s-1", "yaw rate"),
    ("phi", "rad", "roll angle"),
    ("theta", "rad", "pitch angle"),
    ("psi", "rad", "heading angle"),
    ("x_E", "m", "earth position along the initial heading"),
    ("y_N", "m", "earth position to the right of the initial heading"),
    ("h", "m", "altitude (up)"),
    ("lambda_0", "1", "uniform inflow ratio (positive down through the disc)"),
    ("lambda_1c", "1", "longitudinal (cosine) inflow ratio"),
    ("lambda_1s", "1", "lateral (sine) inflow ratio"),
    ("beta_0_dot", "rad s-1", "coning rate"),
    ("beta_1c_dot", "rad s-1", "longitudinal flap rate"),
    ("beta_1s_dot", "rad s-1", "lateral flap rate"),
    ("beta_0", "rad", "coning angle"),
    ("beta_1c", "rad", "longitudinal flap (positive: disc tilted forward)"),
    ("beta_1s", "rad", "lateral flap (positive: disc tilted left)"),
]

_CONTROLS = [
    ("delta_0", "rad", "main-rotor collective pitch (theta_0, at the blade root)"),
    ("delta_1c", "rad", "lateral cyclic pitch (theta_1c; positive tilts the disc left)"),
    ("delta_1s", "rad", "longitudinal cyclic pitch (theta_1s; positive tilts the disc aft)"),
    ("delta_tr", "rad", "tail-rotor collective pitch (theta_0T)"),
]

STATE_NAMES = tuple(s[0] for s in _STATES)
STATE_UNITS = {s[0]: s[1] for s in _STATES}
STATE_LONG_NAMES = {s[0]: s[2] for s in _STATES}
CONTROL_NAMES = tuple(c[0] for c in _CONTROLS)
CONTROL_UNITS = {c[0]: c[1] for c in _CONTROLS}
CONTROL_LONG_NAMES = {c[0]: c[2] for c in _CONTROLS}

N_STATES_M4 = 21
N_RIGID = 12
N_CONTROLS = 4

# integer offsets used by kernels
IU, IV, IW, IP, IQ, IR, IPHI, ITHETA, IPSI, IXE, IYN, IH = range(12)
IL0, IL1C, IL1S = 12, 13, 14
IB0D, IB1CD, IB1SD, IB0, IB1C, IB1S = 15, 16, 17, 18, 19, 20
ID0, ID1C, ID1S, IDTR = range(4)

# reduced rigid-body vector of the cost (Eq. 16): psi_dot replaces r
REDUCED_NAMES = ("u", "v", "w", "p", "q", "psi_dot", "phi", "theta", "psi", "x_E", "y_N", "h")

MODEL_STATES = {
    "M1": STATE_NAMES[:N_RIGID],
    "M2": STATE_NAMES,
    "M3": STATE_NAMES[:N_RIGID],
    "M4": STATE_NAMES,
}
MODELS = tuple(MODEL_STATES)


def state_names(model):
    """State names of ``model`` (one of M1–M4), in kernel order."""
    try:
        return MODEL_STATES[model]
    except KeyError:
        raise ValueError(f"unknown model {model!r}; allowed: {', '.join(MODELS)}") from None
