# JSON schema (Draft 2020-12) of the study configuration (config/config.yaml, config/ci.yaml).
#
# Checked by rotorstudy.config.validate_config, which turns every violation into a ConfigError
# naming the dotted key, the value and what is allowed (built from `type`, `enum`, the bounds,
# `pattern` and `description` below). `integer` means a whole number written without a decimal
# point (8, not 8.0). Checks a schema cannot express (files exist, finite numbers, no
# duplicate keys) live in rotorstudy/config.py.
#
# Adding a section: add it under `properties` (with `additionalProperties: false`), add its name
# to `required` if every config must have it, and document its keys in config/README.md.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: rotorstudy configuration
type: object
additionalProperties: false
required: [aircraft, flights, trim]

$defs:
  name:
    description: a name used in output paths (letters, digits, underscore)
    type: string
    pattern: "^[A-Za-z0-9_]+$"
  angle_deg:
    type: number
    minimum: -30
    maximum: 30

properties:
  aircraft:
    description: path of the aircraft YAML file, relative to the working directory
    type: string
    minLength: 1

  flights:
    description: trimmed flight conditions, by name; each name becomes results/trim/{name}.nc
    type: object
    minProperties: 1
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [speed_kt, flight_path_deg, sideslip_deg]
      properties:
        speed_kt:
          description: true airspeed [kt]
          type: number
          minimum: 0
          maximum: 200
        flight_path_deg:
          description: flight-path angle, positive climbing [deg]
          $ref: "#/$defs/angle_deg"
        sideslip_deg:
          description: sideslip angle, positive wind from the right [deg]
          $ref: "#/$defs/angle_deg"

  trim:
    description: trim solver settings
    type: object
    additionalProperties: false
    required: [n_azimuth, tolerance, max_iterations, periodic, periodic_steps]
    properties:
      n_azimuth:
        description: azimuth samples per blade passage for the harmonic-balance average [-]
        type: integer
        minimum: 2
      tolerance:
        description: convergence tolerance on the scaled residual norm [-]
        type: number
        exclusiveMinimum: 0
      max_iterations:
        description: Newton iteration limit [-]
        type: integer
        minimum: 1
      periodic:
        description: also compute the periodic trim of M4
        type: boolean
      periodic_steps:
        description: RK4 steps per blade passage in the periodic trim [-]
        type: integer
        minimum: 4

  linearize:
    description: linearisation at trim and stability analysis (DESIGN section 5)
    type: object
    additionalProperties: false
    required: [n_azimuth, floquet_steps, table_flight, flights]
    properties:
      n_azimuth:
        description: azimuth positions over one revolution for M(psi), K(psi), C(psi) [-]
        type: integer
        minimum: 8
        maximum: 720
      floquet_steps:
        description: RK4 steps over one revolution for the Floquet monodromy matrix [-]
        type: integer
        minimum: 16
        maximum: 4000
      table_flight:
        description: flight condition of the paper's Table 3 (a name from flights)
        $ref: "#/$defs/name"
      flights:
        description: flight conditions to linearise (names from flights)
        type: array
        minItems: 1
        items: {$ref: "#/$defs/name"}
