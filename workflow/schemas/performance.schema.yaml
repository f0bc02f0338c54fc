# JSON schema (Draft 2020-12) of a manoeuvre's optional `performance` entry
# (maneuvers.NAME.performance): ADS-33-style desired / adequate task-performance standards.
#
# Standalone fragment: the configuration's schema can `$ref` it from the manoeuvre entry
# (maneuvers -> additionalProperties -> properties -> performance) or merge it there. A schema
# cannot see the manoeuvre around it, so rotorstudy.performance.performance_problems checks the
# rest, with messages in the same form: adequate >= desired, the window inside [0, t_final], the
# time limits inside the window, a time limit only with a final band, and the outputs' units
# (angular outputs in deg or deg/s unless the manoeuvre gives them angle_unit: rad).
# Units of every bound: the output's config unit (m, m/s, deg, deg/s; rad if angle_unit: rad).
$schema: "https://json-schema.org/draft/2020-12/schema"
title: rotorstudy manoeuvre performance
description: >-
  task-performance standards of a manoeuvre (desired and adequate levels; the verdict is
  desired when every desired criterion holds, else adequate when every adequate one holds)
type: object
additionalProperties: false
required: [outputs]

$defs:
  bound:
    description: half-width of a band around the target, per level [output's config unit]
    type: object
    additionalProperties: false
    required: [desired, adequate]
    properties:
      desired:
        description: desired band half-width (at most adequate) [output's config unit]
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
      adequate:
        description: adequate band half-width (at least desired) [output's config unit]
        type: number
        exclusiveMinimum: 0
        maximum: 1.0e+6
  time:
    description: a time on the manoeuvre's clock (0 at the trim start) [s]
    type: number
    minimum: 0
    maximum: 600

properties:
  window:
    description: task time over which band shares are measured, [start, end] [s] (default [0, t_final])
    type: array
    minItems: 2
    maxItems: 2
    items: {$ref: "#/$defs/time"}
  share:
    description: share of the window inside a band needed for its level (default 0.9) [-]
    type: number
    exclusiveMinimum: 0
    maximum: 1
  time_limit:
    description: >-
      time by which every output with a final band is inside it around its final target (the
      target at the window's end) and stays inside, per level (inside the window; adequate not
      earlier than desired) [s]
    type: object
    additionalProperties: false
    required: [desired, adequate]
    properties:
      desired: {$ref: "#/$defs/time"}
      adequate: {$ref: "#/$defs/time"}
  outputs:
    description: the reduced states with standards, prescribed or held (then the target is trim)
    type: object
    minProperties: 1
    propertyNames:
      description: a reduced rigid-body state of the cost (u v w p q psi_dot phi theta psi x_E y_N h)
      enum: [u, v, w, p, q, psi_dot, phi, theta, psi, x_E, y_N, h]
    additionalProperties:
      description: an output's bands (at least one of band, final)
      type: object
      additionalProperties: false
      minProperties: 1
      properties:
        band:
          description: >-
            the output must stay inside target +- bound for at least `share` of the window
            [output's config unit]
          $ref: "#/$defs/bound"
        final:
          description: the output must be inside target +- bound at the end of the window [output's config unit]
          $ref: "#/$defs/bound"
