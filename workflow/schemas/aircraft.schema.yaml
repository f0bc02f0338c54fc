# JSON schema (Draft 2020-12) of an aircraft file (config/aircraft/*.yaml).
#
# Checked by rotorstudy.config.validate_config (with the configuration that names the file, before
# any job) and rotorstudy.config.validate_aircraft (when a stage loads the file), the same way as
# the configuration's schema: every violation is a ConfigError line naming the file, the dotted
# key, the value and what is allowed (built from `type`, `enum`, the bounds and `description`).
# What a schema cannot express (hinge offset against the flap model, positive-definite inertia)
# is in rotorstudy/config/rules.py. Every key is required; unknown keys are errors. Units: SI,
# angles in rad. Keys documented in config/README.md ("Aircraft file").
$schema: "https://json-schema.org/draft/2020-12/schema"
title: rotorstudy aircraft file
type: object
additionalProperties: false
required: [name, airframe, atmosphere, main_rotor, tail_rotor, fuselage, tailplane, fin, modelling]

# Every number has physical bounds, generous enough for any helicopter (the heaviest, the Mi-26,
# has 56 t and a 16 m rotor) and tight enough to catch a unit slip (degrees for radians, mm for
# m); they are listed in config/README.md ("Aircraft file").
$defs:
  ratio: {type: number, minimum: 0, exclusiveMaximum: 1}
  lift_slope: {type: number, exclusiveMinimum: 0, maximum: 10}
  angle: {type: number, minimum: -0.5, maximum: 0.5}
  length: {type: number, minimum: -50, maximum: 50}
  inertia: {type: number, exclusiveMinimum: 0, maximum: 1.0e+7}
  drag0: {type: number, minimum: 0, maximum: 0.1}
  drag2: {type: number, minimum: 0, maximum: 100}
  cubic:
    type: array
    minItems: 4
    maxItems: 4
    items: {type: number, minimum: -1.0e+7, maximum: 1.0e+7}
  surface:
    type: object
    additionalProperties: false
    required: [area, x_aft, height, lift_slope, cl_max, incidence]
    properties:
      area: {type: number, minimum: 0, maximum: 50, description: "surface area [m^2]"}
      x_aft: {$ref: "#/$defs/length", description: "centre of pressure aft of the CG [m]"}
      height: {$ref: "#/$defs/length", description: "centre of pressure above the CG [m]"}
      lift_slope: {type: number, minimum: 0, maximum: 10, description: "lift-curve slope [rad^-1]"}
      cl_max: {type: number, exclusiveMinimum: 0, maximum: 5, description: "lift-coefficient limit [-]"}
      incidence: {$ref: "#/$defs/angle", description: "incidence relative to the body x axis [rad]"}

properties:
  name:
    description: display name of the aircraft and its data set
    type: string
    maxLength: 200

  airframe:
    type: object
    additionalProperties: false
    required: [mass, Ixx, Iyy, Izz, Ixz, g]
    properties:
      mass: {type: number, exclusiveMinimum: 0, maximum: 100000, description: "aircraft mass [kg]"}
      Ixx: {$ref: "#/$defs/inertia", description: "roll moment of inertia [kg m^2]"}
      Iyy: {$ref: "#/$defs/inertia", description: "pitch moment of inertia [kg m^2]"}
      Izz: {$ref: "#/$defs/inertia", description: "yaw moment of inertia [kg m^2]"}
      Ixz:
        type: number
        minimum: -1.0e+7
        maximum: 1.0e+7
        description: "product of inertia, Ixz^2 < Ixx Izz [kg m^2]"
      g: {type: number, exclusiveMinimum: 0, maximum: 30, description: "gravitational acceleration [m s^-2]"}

  atmosphere:
    type: object
    additionalProperties: false
    required: [rho]
    properties:
      rho: {type: number, exclusiveMinimum: 0, maximum: 2, description: "air density [kg m^-3]"}

  main_rotor:
    type: object
    additionalProperties: false
    required: [radius, omega, n_blades, chord, lift_slope, delta0, delta2, twist, I_beta, hinge,
               K_beta, hinge_offset_ratio, root_cutout_ratio, hub_height, cg_ahead_of_hub,
               shaft_tilt, n_gauss, rotor_time_factor]
    properties:
      radius: {type: number, exclusiveMinimum: 0, maximum: 20, description: "rotor radius R [m]"}
      omega: {type: number, exclusiveMinimum: 0, maximum: 200, description: "rotor speed [rad s^-1]"}
      n_blades: {type: integer, minimum: 3, maximum: 12, description: "number of blades [-]"}
      chord: {type: number, exclusiveMinimum: 0, maximum: 3, description: "blade chord [m]"}
      lift_slope: {$ref: "#/$defs/lift_slope", description: "section lift-curve slope [rad^-1]"}
      delta0: {$ref: "#/$defs/drag0", description: "profile drag delta0 [-]"}
      delta2: {$ref: "#/$defs/drag2", description: "profile drag delta2 (of C_T^2) [-]"}
      twist: {$ref: "#/$defs/angle", description: "linear twist [rad]"}
      I_beta:
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
        description: "blade flap inertia about the hinge [kg m^2]"
      hinge:
        description: flap model
        enum: [centre_spring, offset_hinge]
      K_beta: {type: number, minimum: 0, maximum: 1.0e+8, description: "hub spring stiffness [N m rad^-1]"}
      hinge_offset_ratio:
        $ref: "#/$defs/ratio"
        description: "hinge offset e/R: 0 with centre_spring, > 0 with offset_hinge [-]"
      root_cutout_ratio:
        $ref: "#/$defs/ratio"
        description: "start of the aerodynamic span, fraction of R from the hinge [-]"
      hub_height: {type: number, minimum: -10, maximum: 10, description: "hub above the CG [m]"}
      cg_ahead_of_hub:
        type: number
        minimum: -10
        maximum: 10
        description: "CG ahead of the rotor reference point [m]"
      shaft_tilt: {$ref: "#/$defs/angle", description: "shaft tilted forward [rad]"}
      n_gauss: {type: integer, minimum: 3, maximum: 40, description: "Gauss-Legendre points along the span [-]; 3 integrate the blade-element loads exactly (polynomials of degree <= 4 in r), 2 do not"}
      rotor_time_factor:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        description: "factor on the rotor states' derivatives (1: the physical model) [-]"

  tail_rotor:
    type: object
    additionalProperties: false
    required: [radius, gear_ratio, solidity, lift_slope, delta0, delta2, x_aft, height, fin_blockage]
    properties:
      radius: {type: number, exclusiveMinimum: 0, maximum: 5, description: "tail-rotor radius [m]"}
      gear_ratio: {type: number, exclusiveMinimum: 0, maximum: 20, description: "Omega_tr / Omega [-]"}
      solidity: {type: number, exclusiveMinimum: 0, exclusiveMaximum: 1, description: "tail-rotor solidity [-]"}
      lift_slope: {$ref: "#/$defs/lift_slope", description: "section lift-curve slope [rad^-1]"}
      delta0: {$ref: "#/$defs/drag0", description: "profile drag delta0 [-]"}
      delta2: {$ref: "#/$defs/drag2", description: "profile drag delta2 [-]"}
      x_aft: {$ref: "#/$defs/length", description: "hub aft of the CG [m]"}
      height: {$ref: "#/$defs/length", description: "hub above the CG [m]"}
      fin_blockage:
        description: scale the thrust by the fin-blockage factor 1 - 3 S_fin / (4 pi R_tr^2)
        type: boolean

  fuselage:
    type: object
    additionalProperties: false
    required: [v_ref, angle_limit, wash_factor, moment_length_unit, X, Z, M, Y, N]
    properties:
      v_ref: {type: number, exclusiveMinimum: 0, maximum: 200, description: "speed of the polynomials below [m s^-1]"}
      angle_limit:
        type: number
        exclusiveMinimum: 0
        maximum: 1.5708
        description: "polynomials valid below this angle [rad]"
      wash_factor:
        type: number
        minimum: 0
        maximum: 2
        description: "fraction of the rotor downwash the fuselage sees [-]"
      moment_length_unit:
        description: unit of length of the moment coefficients M and N
        enum: [m, ft]
      X: {$ref: "#/$defs/cubic", description: "force polynomial in alpha_f, c0..c3 [N]"}
      Z: {$ref: "#/$defs/cubic", description: "force polynomial in alpha_f, c0..c3 [N]"}
      M: {$ref: "#/$defs/cubic", description: "pitching-moment polynomial in alpha_f, c0..c3 [N m or N ft]"}
      Y: {$ref: "#/$defs/cubic", description: "side-force polynomial in beta_f, c0..c3 [N]"}
      N: {$ref: "#/$defs/cubic", description: "yawing-moment polynomial in beta_f, c0..c3 [N m or N ft]"}

  tailplane: {$ref: "#/$defs/surface"}
  fin: {$ref: "#/$defs/surface"}

  modelling:
    description: modelling choices (config/aircraft/README.md)
    type: object
    additionalProperties: false
    required: [inflow_harmonics, skew_gradient, rotor_sees_yaw_rate,
               quasi_static_rotor_body_acceleration, rotor_force, section_speed,
               empennage_force]
    properties:
      inflow_harmonics:
        description: harmonic inflow model
        enum: [pitt_peters, glauert, uniform]
      skew_gradient:
        description: the wake-skew coefficient of the inflow model, Pitt-Peters' (15 pi / 32) tan(chi/2) or Coleman's tan(chi/2)
        enum: [pitt_peters, coleman]
      rotor_sees_yaw_rate:
        description: the main-rotor blades see the body yaw rate
        type: boolean
      rotor_force:
        description: the main-rotor hub force as integrated over the blade elements, or the thrust along the tip-path-plane normal, alone or with the blades' profile drag in the disc plane
        enum: [blade_element, tpp_normal, tpp_normal_profile_drag]
      section_speed:
        description: the blade section's speed squared in the lift and drag, U_T^2 + U_P^2 (the paper's Eq. 25) or U_T^2 (the small-angle form of rotor theory)
        enum: [total, tangential]
      empennage_force:
        description: the tailplane's and fin's force perpendicular to the local flow (lift), or along the surface normal with no x component (Padfield's form)
        enum: [lift, surface_normal]
      quasi_static_rotor_body_acceleration:
        description: the quasi-static rotor of M1 and M3 includes the blades' response to body accelerations
        type: boolean
