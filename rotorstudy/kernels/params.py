"""Named offsets into the flat float64 parameter array shared by every kernel.

The array is built once from the aircraft YAML by :func:`rotorstudy.aircraft.build_parameters`.
All values SI, angles in rad. The Gauss–Legendre nodes and weights of the spanwise integration
sit at the end of the array (``P_GAUSS`` onward): ``n_gauss`` nodes in (0, 1) on the normalised
span from the hinge to the tip, then ``n_gauss`` weights summing to 1.
"""

NAMES = (
    # airframe
    "mass", "Ixx", "Iyy", "Izz", "Ixz", "g", "rho",
    # main rotor
    "R", "Omega", "n_blades", "chord", "a0", "delta0", "delta2", "twist",
    "I_beta", "K_beta", "hinge_offset", "root_cutout",
    "x_hub", "y_hub", "z_hub", "shaft_tilt", "rotor_time_factor",
    # tail rotor
    "R_tr", "Omega_tr", "solidity_tr", "a0_tr", "delta0_tr", "delta2_tr",
    "x_tr", "z_tr", "blockage_tr",
    # fuselage (Padfield polynomials, cubic in alpha_f or beta_f, at v_ref)
    "fus_v_ref", "fus_angle_limit", "fus_wash_factor",
    "fus_X0", "fus_X1", "fus_X2", "fus_X3",
    "fus_Z0", "fus_Z1", "fus_Z2", "fus_Z3",
    "fus_M0", "fus_M1", "fus_M2", "fus_M3",
    "fus_Y0", "fus_Y1", "fus_Y2", "fus_Y3",
    "fus_N0", "fus_N1", "fus_N2", "fus_N3",
    # horizontal tailplane
    "tp_area", "tp_x", "tp_z", "tp_a", "tp_cl_max", "tp_incidence",
    # vertical fin
    "fn_area", "fn_x", "fn_z", "fn_a", "fn_cl_max", "fn_incidence",
    # modelling switches (1.0 on, 0.0 off; rotor_force holds a ROTOR_FORCE code; aircraft YAML
    # section `modelling`)
    "inflow_moment_feedback", "inflow_skew_coupling", "inflow_skew_k", "rotor_sees_yaw_rate",
    "qs_rotor_body_acceleration", "rotor_force", "section_up2",
    "empennage_surface_normal",
    # numerics
    "n_gauss",
)

INDEX = {name: i for i, name in enumerate(NAMES)}
P_GAUSS = len(NAMES)

# module-level integer offsets (compile-time constants for numba)
P_MASS = INDEX["mass"]
P_IXX = INDEX["Ixx"]
P_IYY = INDEX["Iyy"]
P_IZZ = INDEX["Izz"]
P_IXZ = INDEX["Ixz"]
P_G = INDEX["g"]
P_RHO = INDEX["rho"]
P_R = INDEX["R"]
P_OMEGA = INDEX["Omega"]
P_NB = INDEX["n_blades"]
P_CHORD = INDEX["chord"]
P_A0 = INDEX["a0"]
P_DELTA0 = INDEX["delta0"]
P_DELTA2 = INDEX["delta2"]
P_TWIST = INDEX["twist"]
P_IBETA = INDEX["I_beta"]
P_KBETA = INDEX["K_beta"]
P_EHINGE = INDEX["hinge_offset"]
P_ROOT = INDEX["root_cutout"]
P_XHUB = INDEX["x_hub"]
P_YHUB = INDEX["y_hub"]
P_ZHUB = INDEX["z_hub"]
P_SHAFT = INDEX["shaft_tilt"]
P_KROTOR = INDEX["rotor_time_factor"]
P_RTR = INDEX["R_tr"]
P_OMTR = INDEX["Omega_tr"]
P_STR = INDEX["solidity_tr"]
P_ATR = INDEX["a0_tr"]
P_D0TR = INDEX["delta0_tr"]
P_D2TR = INDEX["delta2_tr"]
P_XTR = INDEX["x_tr"]
P_ZTR = INDEX["z_tr"]
P_BLOCK = INDEX["blockage_tr"]
P_FVREF = INDEX["fus_v_ref"]
P_FALIM = INDEX["fus_angle_limit"]
P_FWASH = INDEX["fus_wash_factor"]
P_FX = INDEX["fus_X0"]
P_FZ = INDEX["fus_Z0"]
P_FM = INDEX["fus_M0"]
P_FY = INDEX["fus_Y0"]
P_FN = INDEX["fus_N0"]
P_TP = INDEX["tp_area"]
P_FIN = INDEX["fn_area"]
P_INFLOW_FB = INDEX["inflow_moment_feedback"]
P_INFLOW_SKEW = INDEX["inflow_skew_coupling"]
P_INFLOW_K = INDEX["inflow_skew_k"]
P_ROTOR_R = INDEX["rotor_sees_yaw_rate"]
P_QS_ACC = INDEX["qs_rotor_body_acceleration"]
P_ROTOR_FORCE = INDEX["rotor_force"]
P_SECTION_UP2 = INDEX["section_up2"]
P_EMP_NORMAL = INDEX["empennage_surface_normal"]
P_NG = INDEX["n_gauss"]

# modelling.rotor_force, as its code in P[P_ROTOR_FORCE] (kernels/rotor.py): the hub force as
# integrated over the blade elements; the thrust along the tip-path-plane normal; that thrust and
# the blades' profile drag in the disc plane
RF_BLADE_ELEMENT, RF_TPP_NORMAL, RF_TPP_PROFILE_DRAG = 0.0, 1.0, 2.0
ROTOR_FORCE = {"blade_element": RF_BLADE_ELEMENT, "tpp_normal": RF_TPP_NORMAL,
               "tpp_normal_profile_drag": RF_TPP_PROFILE_DRAG}


def size(n_gauss):
    """Length of a parameter array with ``n_gauss`` spanwise points."""
    return P_GAUSS + 2 * n_gauss
