# The reduced grid CI runs, an overlay merged over config/config.yaml (Snakemake's convention:
# `snakemake --cores 2 --configfile config/ci.yaml`; mappings merge key by key, lists replace).
# Only what differs from the study is here; every key is documented in config/README.md.
linearize: {n_azimuth: 36, floquet_steps: 144}
validation: {speeds_kt: [0, 60]}
select:
  variants: [coleman, no_body_acceleration]   # two of the study's, to run the variants table
  sweeps: [bobup_height]
# NS200-NI4 for every model (M2's flap roots near 90 rad/s need an RK4 step below about
# 0.02 s; the M1 turn needs about 150 nodes from the impulsive start); short convergence
# studies (below 40 nodes the bob-up does not converge, as in the paper's Fig. 7)
solve:
  grids:
    - {maneuver: [bobup, slalom, turn], model: [M1, M2], ns: 200, ni: 4, start: impulsive}
    - {maneuver: bobup, model: M3, ns: 200, ni: 4, start: "warm:M1-NS200-NI4"}
    - {maneuver: [bobup, slalom], model: M4, ns: 200, ni: 4, start: "warm:M2-NS200-NI4"}
    - {maneuver: slalom, model: M3, ns: 200, ni: 4, start: "warm:M4-NS200-NI4"}
    # two of the library's mission-task elements, from hover (RK4 steps of 0.02 and 0.025 s)
    - {maneuver: [hover_turn, lateral_reposition], model: [M1, M2], ns: 200, ni: 4,
       start: impulsive}
    - {maneuver: [hover_turn, lateral_reposition], model: M4, ns: 200, ni: 4,
       start: "warm:M2-NS200-NI4"}
    # the issue's deceleration at 60 kt (5 m/s over 6 s): its M4 fails from M2 and converges
    # by the retry's step control (measured: 0.25 0.5 0.75 0.8125 0.9375 1, about 2 min)
    - {maneuver: decel_v60, model: [M1, M2], ns: 200, ni: 4, start: impulsive}
    - {maneuver: decel_v60, model: M4, ns: 200, ni: 4, start: "warm:M2-NS200-NI4"}
  ns_study: {ns: [30, 40, 50, 100], ni: 4}
  ni_study: {ni: [2, 4]}
  start_study: {ns: 200, ni: 4, starts: [impulsive, "warm:M1-NS200-NI4", "warm:M2-NS200-NI4"]}
  start_ns_study: {ns: [100, 200], ni: 4, starts: [impulsive, "warm:M2-NS200-NI4"]}
  ns_solution_study: {ns: [100, 200], ni: 4, start: "warm:M4-NS200-NI4"}
# the bob-up sweep at 5 and 20 m with all four models on a coarse grid (NS100-NI4: RK4 steps
# of 0.025 s, inside the stability limit of M2's and M4's flap roots near 92 rad/s)
sweeps:
  bobup_height: {values: [5, 20], ns: 100}
