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
