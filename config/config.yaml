# The full study (the paper's grid). Every key is documented, with units, in config/README.md.
aircraft: config/aircraft/bo105.yaml

flights:
  hover:
    speed_kt: 0.0
    flight_path_deg: 0.0
    sideslip_deg: 0.0
  v60:
    speed_kt: 60.0
    flight_path_deg: 0.0
    sideslip_deg: 0.0

trim:
  n_azimuth: 8          # azimuth samples per blade passage for the harmonic-balance average
  tolerance: 1.0e-11    # scaled residual norm
  max_iterations: 50
  periodic: true        # also compute the periodic trim of M4
  periodic_steps: 48    # RK4 steps per blade passage in the periodic trim

linearize:
  n_azimuth: 72         # azimuth positions over one revolution for M, K, C (paper: NA)
  floquet_steps: 288    # RK4 steps over one revolution for the Floquet monodromy matrix
  table_flight: v60     # Table 3 is given at this flight condition (the paper's rigid-body roots suggest 60 kt)
  flights: [hover, v60]

# Manoeuvres (paper Table 2, horizons of DESIGN section 6). Amplitudes in m (bob-up height,
# slalom lateral position) or deg (turn heading), times in s. Weights: Table 1 / Eq. 17 for the
# type (the turn's exceptions included) unless overridden under `weights`.
maneuvers:
  bobup:
    type: bobup
    start: hover
    amplitude: 15.0       # (Delta h)_max [m]
    t_entry: 2.0
    t_finish: 8.0
    t_final: 10.0
  slalom:
    type: slalom
    start: v60
    amplitude: 10.0       # (Delta y)_max [m]
    t_entry: 1.0
    t_finish: 9.0
    t_final: 10.0
  turn:
    type: turn
    start: v60
    amplitude: 90.0       # (Delta psi)_max [deg]
    t_entry: 2.0
    t_steady: 5.0
    t_exit: 9.0
    t_finish: 12.0
    t_final: 14.0

# Multiple shooting (DESIGN section 7) and the solves to run: the paper's grid (Figs 4-20) and
# its convergence studies (Fig. 7: NS at NI 6; Fig. 8: NI at NS 50), all from the impulsive start.
solve:
  tolerance: 1.0e-8       # scaled maximum norm of the Newton correction
  max_iterations: 40
  jacobian: exact         # exact (variational equations) | fd (forward differences, the paper's)
  reuse: 0                # iterations that may keep the Jacobian blocks (0: full Newton)
  broyden: false
  reduced: exact          # psi_dot of the cost from the full state (exact) | linearised
  damping:
    initial: 1.0          # first damping factor (NLEQ-ERR)
    minimum: 1.0e-4       # below this the solve is declared diverged
  grids:
    - {maneuver: [bobup, slalom, turn], model: [M1, M2], ns: 1500, ni: 6, start: impulsive}
    # M4 (nonlinear, 21 states) warm-started from the M2 solution; finite-difference segment
    # blocks (exact blocks for M4 are not implemented yet): about 4 minutes per Newton iteration
    - {maneuver: bobup, model: M4, ns: 1500, ni: 6, start: "warm:M2-NS1500-NI6"}
  ns_study: {maneuver: bobup, model: M1, ns: [20, 30, 40, 50, 100, 200], ni: 6}
  ni_study: {maneuver: bobup, model: M1, ns: 50, ni: [2, 4, 6, 8]}
