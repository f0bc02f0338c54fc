# JSON schema (Draft 2020-12) of the study configuration (config/config.yaml, config/ci.yaml).
#
# Checked by rotorstudy.config.validate_config, which turns every violation into a ConfigError
# naming the dotted key, the value and what is allowed (built from `type`, `enum`, the bounds,
# `pattern` and `description` below; rotorstudy/config/schema.py). `integer` means a whole number
# written without a decimal point (8, not 8.0). Checks a schema cannot express (files exist,
# finite numbers, the keys of each manoeuvre type, time order, warm starts planned and without
# cycles, control limits only with linear models, ...) are the rules of
# rotorstudy/config/rules.py; the aircraft file named by `aircraft` is checked with its own schema
# (aircraft.schema.yaml here) in the same pass; duplicate keys are refused when the file is read.
#
# This schema is the one place of the defaults: a key with `default:` takes it when the
# configuration leaves it out (rotorstudy/config/defaults.py sets them, once, before the rules run
# and before any stage reads the configuration).
#
# Adding a section: add it under `properties` (with `additionalProperties: false`), add its name
# to `required` if every config must have it, give its keys their defaults, and document its
# keys in config/README.md.
$schema: "https://json-schema.org/draft/2020-12/schema"
title: rotorstudy configuration
type: object
additionalProperties: false
required: [aircraft, flights]

$defs:
  # amplitude fractions of a continuation (rotorstudy/solve.py): the manoeuvre solved at each
  # fraction of its amplitude in turn, each from the last solution scaled to the next; the
  # order (increasing, ending in 1) is checked by the rule solver_continuation
  fractions:
    description: >-
      amplitude fractions, increasing, in (0, 1], ending in 1 (e.g. [0.25, 0.5, 1.0]) [-]
    type: array
    maxItems: 50
    items: {type: number, exclusiveMinimum: 0, maximum: 1}
  continuation:
    description: >-
      amplitude continuation: amplitude, the fractions a solve goes through ([1.0]: none, the
      manoeuvre solved at once); retry, the fractions a nonlinear solve (M3, M4) goes through
      when it fails from its start (Newton diverged, too many iterations, integration blew up,
      singular Jacobian), from the same start ([]: no retry); retry_jacobian, the blocks of
      the retry's solves (same: the first attempt's); halvings, how often a failed step is
      halved
    type: object
    additionalProperties: false
    properties:
      amplitude: {$ref: "#/$defs/fractions", minItems: 1}
      retry: {$ref: "#/$defs/fractions"}
      retry_jacobian: {enum: [exact, segment_hessian, gauss_newton, fd, same]}
      halvings: {type: integer, minimum: 0, maximum: 10}
  # Names become parts of file names. What a file name allows (255 bytes), less the longest
  # text around a name in one of its files (its temporary name included), leaves 214
  # characters for a flight, 201 for a manoeuvre, 214 for a sweep (rotorstudy/filenames.py works
  # them out; tests/test_bounds.py holds every maxLength of a name at or below its limit); 64 is
  # below all three and keeps names readable in messages and tables.
  name:
    description: a name used in output paths (letters, digits, underscore)
    type: string
    pattern: "^[A-Za-z0-9_]+$"
    maxLength: 64
  root:
    description: a directory relative to the working directory
    type: string
    pattern: "^[A-Za-z0-9_][A-Za-z0-9_./-]*$"
    maxLength: 128
  angle_deg:
    type: number
    minimum: -30
    maximum: 30
  reduced_name:
    description: a reduced rigid-body state of the cost (u v w p q psi_dot phi theta psi x_E y_N h)
    enum: [u, v, w, p, q, psi_dot, phi, theta, psi, x_E, y_N, h]
  control_name:
    description: a control (delta_0 delta_1c delta_1s delta_tr)
    enum: [delta_0, delta_1c, delta_1s, delta_tr]
  model:
    description: rotorcraft model (M1, M2 linear; M3, M4 nonlinear, not solvable yet)
    enum: [M1, M2, M3, M4]
  ns:
    description: number of shooting segments NS [-]
    type: integer
    minimum: 1
    maximum: 20000
  ni:
    description: RK4 steps per shooting segment NI [-]
    type: integer
    minimum: 1
    maximum: 1000
  time:
    description: a time of the manoeuvre [s]
    type: number
    minimum: 0
    maximum: 600
  profile_value:
    description: a value of a user-defined target profile [config unit]
    type: number
    minimum: -1.0e+6
    maximum: 1.0e+6

properties:
  aircraft:
    description: path of the aircraft YAML file, relative to the working directory
    type: string
    minLength: 1
    maxLength: 1024

  maneuver_files:
    description: >-
      manoeuvre library files (config/maneuvers/*.yaml, each with the one key maneuvers), read
      and merged into maneuvers before the configuration's own entries, which merge over them
      key by key (rotorstudy/config/library.py)
    type: array
    minItems: 1
    maxItems: 100
    items: {type: string, minLength: 1, maxLength: 1024}

  paths:
    description: >-
      where the run's files go: results, logs and benchmark records (a second aircraft gets
      its own roots, so that its results never overwrite another's)
    type: object
    additionalProperties: false
    default: {}
    properties:
      results:
        description: root of the results (trim, linear, solutions, tables, figures)
        $ref: "#/$defs/root"
        default: results
      logs:
        description: root of the jobs' logs
        $ref: "#/$defs/root"
        default: logs
      benchmarks:
        description: root of Snakemake's benchmark records of the jobs
        $ref: "#/$defs/root"
        default: benchmarks/out

  select:
    description: >-
      run only these entries of the sections an overlay cannot shrink by merging (each a list
      of names; a section left out runs whole)
    type: object
    additionalProperties: false
    properties:
      variants:
        description: names under validation.variants to run
        type: array
        maxItems: 16
        uniqueItems: true
        items: {type: string}
      sweeps:
        description: names under sweeps to run
        type: array
        maxItems: 100
        uniqueItems: true
        items: {type: string}

  flights:
    description: trimmed flight conditions, by name; each name becomes results/trim/{name}.nc
    type: object
    minProperties: 1
    maxProperties: 50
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
    default: {}
    additionalProperties: false
    properties:
      n_azimuth:
        description: azimuth samples per blade passage for the harmonic-balance average [-]
        type: integer
        minimum: 2
        maximum: 360
        default: 8
      tolerance:
        description: convergence tolerance on the scaled residual norm [-]
        type: number
        minimum: 1.0e-15
        maximum: 1.0e-3
        default: 1.0e-11
      max_iterations:
        description: Newton iteration limit [-]
        type: integer
        minimum: 1
        maximum: 1000
        default: 50
      periodic:
        description: also compute the periodic trim of M4
        type: boolean
        default: true
      periodic_steps:
        description: RK4 steps per blade passage in the periodic trim [-]
        type: integer
        minimum: 4
        maximum: 2000
        default: 48

  linearize:
    description: linearisation at trim and stability analysis (docs/architecture.md §10)
    type: object
    additionalProperties: false
    required: [table_flight, flights]
    properties:
      paper_roots:
        description: >-
          set the paper's printed Table 3 roots (the paper's Bo-105) beside ours at table_flight;
          false for another aircraft, whose roots the paper does not give
        type: boolean
        default: true
      n_azimuth:
        description: azimuth positions over one revolution for M(psi), K(psi), C(psi) [-]
        type: integer
        minimum: 8
        maximum: 720
        default: 72
      floquet_steps:
        description: RK4 steps over one revolution for the Floquet monodromy matrix [-]
        type: integer
        minimum: 16
        maximum: 4000
        default: 288
      table_flight:
        description: flight condition of the paper's Table 3 (a name from flights)
        $ref: "#/$defs/name"
      flights:
        description: flight conditions to linearise (names from flights)
        type: array
        minItems: 1
        maxItems: 50
        uniqueItems: true
        items: {$ref: "#/$defs/name"}

  validation:
    description: >-
      the model against a published linear model and a trim reference (flight test or a
      published model's trims; config/reference);
      one trim and linearisation per speed, then tables and figures
    type: object
    additionalProperties: false
    required: [speeds_kt, reference, trim_reference, n_azimuth, derivative_speeds_kt]
    properties:
      speeds_kt:
        description: airspeeds to trim and linearise [kt]
        type: array
        minItems: 1
        maxItems: 40
        uniqueItems: true
        items: {type: number, minimum: 0, maximum: 200}
      reference:
        description: published linear model (YAML, Padfield's layout), relative to the working directory
        type: string
        minLength: 1
        maxLength: 1024
      trim_reference:
        description: >-
          trims against airspeed (YAML, relative to the working directory): a flight test
          (kind flight_test) or a published model's trims (kind helisim_prediction), any
          non-empty subset of the trim quantities (rotorstudy/config/references.py)
        type: string
        minLength: 1
        maxLength: 1024
      n_azimuth:
        description: azimuth positions over one revolution for M, K, C [-]
        type: integer
        minimum: 8
        maximum: 720
      tolerances:
        description: >-
          the verdict of every validation table and figure on a root of ours against the
          published root paired with it: flight-simulator qualification tolerances, 14 CFR
          Part 60 App. C Table C2A style (rotorstudy/linear/qualification.py); each key
          optional, these defaults otherwise
        type: object
        additionalProperties: false
        default: {}
        properties:
          relative:
            description: >-
              relative tolerance of an oscillation's damped frequency and real part and of a real
              root's real part, at hover, at strict_speeds_kt and outside relaxed_band_kt [-]
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.10
          damping_ratio:
            description: >-
              absolute tolerance of an oscillation's damping ratio, the alternative to relative
              on its real part, at the same speeds [-]
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.02
          real_floor:
            description: >-
              absolute tolerance of a real root's real part, the alternative to relative, at
              every speed [1/s]
            type: number
            exclusiveMinimum: 0
            maximum: 10
            default: 0.005
          near_real:
            description: a root with |Im| <= near_real |root| is judged as a real root [-]
            type: number
            minimum: 0
            exclusiveMaximum: 1
            default: 0.05
          relaxed_band_kt:
            description: >-
              [low, high]: speeds in this band, but not in strict_speeds_kt, take relaxed_relative
              and relaxed_damping_ratio [kt]
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, minimum: 0, maximum: 200}
            default: [20, 140]
          strict_speeds_kt:
            description: speeds inside relaxed_band_kt that keep relative and damping_ratio [kt]
            type: array
            maxItems: 40
            uniqueItems: true
            items: {type: number, minimum: 0, maximum: 200}
            default: [0, 60]
          relaxed_relative:
            description: relative inside relaxed_band_kt [-]
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.15
          relaxed_damping_ratio:
            description: damping_ratio inside relaxed_band_kt [-]
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.03
      derivative_speeds_kt:
        description: speeds of the derivative table (each one of speeds_kt) [kt]
        type: array
        minItems: 1
        maxItems: 40
        items: {type: number, minimum: 0, maximum: 200}
      variants:
        description: >-
          modelling variants whose M1 roots the variants table sets beside the published ones:
          a name, then overrides of the aircraft file ({section: {key: value}}, each checked as
          the aircraft file is)
        type: object
        maxProperties: 16
        propertyNames: {pattern: "^[a-z][a-z0-9_]{0,31}$"}
        additionalProperties:
          type: object
          maxProperties: 8
          propertyNames: {pattern: "^[a-z][a-z_]{0,31}$"}
          additionalProperties: {type: object, minProperties: 1}

  maneuvers:
    description: >-
      manoeuvres by name (docs/architecture.md §11): the keys of its type (rotorstudy.maneuvers.TYPE_KEYS;
      the time order and the start condition are checked by rotorstudy/config/rules.py), plus the
      solver-only keys weights and terminal
    type: object
    minProperties: 1
    maxProperties: 100
    propertyNames: {$ref: "#/$defs/name"}
    additionalProperties:
      type: object
      additionalProperties: false
      required: [type]
      properties:
        type:
          description: >-
            manoeuvre type (the paper's bobup, slalom, turn; users' polynomial and table, one
            prescribed state, and outputs, several)
          enum: [bobup, slalom, turn, polynomial, table, outputs]
        start:
          description: trim condition the manoeuvre starts from (a name from flights)
          $ref: "#/$defs/name"
        t_final:
          description: end of the optimal-control horizon [s]
          type: number
          exclusiveMinimum: 0
          maximum: 600
        amplitude:
          description: "(Delta x)_max of Table 2 [m or deg]; user types: scale factor [-]"
          type: number
          minimum: -1000
          maximum: 1000
        t_entry:
          description: manoeuvre entry [s]
          $ref: "#/$defs/time"
        t_steady:
          description: start of the steady phase of a turn [s]
          $ref: "#/$defs/time"
        t_exit:
          description: start of the exit phase of a turn [s]
          $ref: "#/$defs/time"
        t_finish:
          description: manoeuvre finish [s]
          $ref: "#/$defs/time"
        tracked:
          description: user types, the reduced state whose change is prescribed
          $ref: "#/$defs/reduced_name"
        breakpoints:
          description: polynomial, strictly increasing breakpoints [s]
          type: array
          minItems: 2
          maxItems: 1001
          items: {$ref: "#/$defs/time"}
        coefficients:
          description: polynomial, one list of ascending-power coefficients per piece
          type: array
          minItems: 1
          maxItems: 1000
          items:
            type: array
            minItems: 1
            maxItems: 10
            items: {$ref: "#/$defs/profile_value"}
        table:
          description: table, [time s, value] pairs
          type: array
          minItems: 2
          maxItems: 10000
          items:
            type: array
            minItems: 2
            maxItems: 2
            prefixItems: [{$ref: "#/$defs/time"}, {$ref: "#/$defs/profile_value"}]
        interpolation:
          description: table interpolation
          enum: [clamped, pchip]
        angle_unit:
          description: unit of an angular tracked state's values in config
          enum: [deg, rad]
        outputs:
          description: >-
            outputs, the reduced states prescribed, each by one of ramp, table or breakpoints +
            coefficients, with its angle_unit and weight (rotorstudy/maneuvers/types.py)
          type: object
          minProperties: 1
          maxProperties: 12
          propertyNames: {$ref: "#/$defs/reduced_name"}
          additionalProperties:
            type: object
            additionalProperties: false
            properties:
              ramp:
                description: Eq. 12's smooth step of the state by change between t_start and t_end
                type: object
                additionalProperties: false
                required: [t_start, t_end, change]
                properties:
                  t_start: {$ref: "#/$defs/time"}
                  t_end: {$ref: "#/$defs/time"}
                  change: {$ref: "#/$defs/profile_value"}
              table:
                description: "[time s, change] pairs"
                type: array
                minItems: 2
                maxItems: 10000
                items:
                  type: array
                  minItems: 2
                  maxItems: 2
                  prefixItems: [{$ref: "#/$defs/time"}, {$ref: "#/$defs/profile_value"}]
              interpolation:
                description: table interpolation
                enum: [clamped, pchip]
              breakpoints:
                description: strictly increasing breakpoints [s]
                type: array
                minItems: 2
                maxItems: 1001
                items: {$ref: "#/$defs/time"}
              coefficients:
                description: one list of ascending-power coefficients per piece
                type: array
                minItems: 1
                maxItems: 1000
                items:
                  type: array
                  minItems: 1
                  maxItems: 10
                  items: {$ref: "#/$defs/profile_value"}
              angle_unit:
                description: unit of an angular state's values (deg, rad)
                enum: [deg, rad]
              weight:
                description: the state's Q weight [1/(SI unit)^2]
                type: number
                minimum: 0
                maximum: 1.0e+9
        performance:
          description: >-
            task-performance bounds: desired and adequate bands, final values and time limits
            (rotorstudy/performance.py)
          type: object
        weights:
          description: overrides of the diagonal weights of Table 1 (q) and Eq. 17 (r)
          type: object
          additionalProperties: false
          properties:
            q:
              description: state weights by reduced-state name [1/(SI unit)^2]
              type: object
              propertyNames: {$ref: "#/$defs/reduced_name"}
              additionalProperties:
                description: a state weight [1/(SI unit)^2]
                type: number
                minimum: 0
                maximum: 1.0e+9
            r:
              description: control weights by control name [rad^-2]
              type: object
              propertyNames: {$ref: "#/$defs/control_name"}
              additionalProperties:
                description: a control weight [rad^-2]
                type: number
                exclusiveMinimum: 0
                maximum: 1.0e+9
        terminal:
          description: >-
            reduced states constrained to their target at t_final (default: those with a
            non-zero weight q)
          type: array
          uniqueItems: true
          items: {$ref: "#/$defs/reduced_name"}

  sweeps:
    description: >-
      model-selection sweeps by name (their keys: sweeps.schema.yaml here, applied by the rules
      of rotorstudy/config/sweep_rules.py)
    type: object

  solve:
    description: the multiple-shooting solver and the grid of solves (docs/architecture.md §12)
    type: object
    additionalProperties: false
    properties:
      tolerance:
        description: convergence tolerance on the scaled maximum norm of the Newton correction [-]
        type: number
        minimum: 1.0e-14
        maximum: 0.01
        default: 1.0e-8
      max_iterations:
        description: Newton iteration limit [-]
        type: integer
        minimum: 1
        maximum: 1000
        default: 40
      jacobian:
        description: >-
          segment Jacobian blocks of M1 and M2, exact (variational equations) or fd (forward
          differences)
        enum: [exact, fd]
        default: exact
      nonlinear_jacobian:
        description: >-
          segment Jacobian blocks of M3 and M4, gauss_newton (variational equations without the
          costate-weighted second derivatives of the model; linear convergence), exact (with
          them, by differences of exact first derivatives at every RK4 stage; quadratic
          convergence, several times dearer per iteration), segment_hessian (with the second
          derivatives of each segment's first stage, weighted by each stage's costates; as
          few iterations as exact at about a Gauss-Newton iteration's cost) or fd (forward
          differences, the paper's way); one for both models or a mapping per model, e.g.
          {M3: segment_hessian, M4: gauss_newton} (a model left out of the mapping:
          gauss_newton)
        default: {M3: segment_hessian, M4: segment_hessian}
        oneOf:
          - enum: [gauss_newton, exact, segment_hessian, fd]
          - type: object
            additionalProperties: false
            properties:
              M3: {enum: [gauss_newton, exact, segment_hessian, fd]}
              M4: {enum: [gauss_newton, exact, segment_hessian, fd]}
      nonlinear_reuse:
        description: >-
          as reuse, for M3 and M4; Gauss-Newton blocks converge as fast when kept a few
          iterations, and an iteration that keeps them costs about half [-]
        type: integer
        minimum: 0
        maximum: 1000
        default: 4
      nonlinear_fallback:
        description: >-
          M3, M4 with gauss_newton blocks: the blocks to continue with (Newton proper) when
          Gauss-Newton stalls or converges slowly near the solution (damping on fresh blocks
          below 0.01, or the residual down less than 2x in two iterations, once it is below
          1e-3 of the initial one), or where it would be declared diverged; none to never
          switch
        enum: [exact, segment_hessian, fd, none]
        default: exact
      nonlinear_broyden:
        description: as broyden, for M3 and M4 (needs nonlinear_reuse >= 1)
        type: boolean
        default: true
      reuse:
        description: >-
          M1, M2: iterations that may keep the blocks of the last rebuild (0 = full Newton) [-]
        type: integer
        minimum: 0
        maximum: 1000
        default: 10
      broyden:
        description: M1, M2, update kept blocks by Broyden rank-one updates (needs reuse >= 1)
        type: boolean
        default: false
      reduced:
        description: psi_dot of the cost from the full state (exact) or linearised about trim (linear)
        enum: [exact, linear]
        default: exact
      damping:
        description: damped Newton (NLEQ-ERR) settings
        type: object
        additionalProperties: false
        default: {}
        properties:
          initial:
            description: first damping factor alpha_0 [-]
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 1.0
          minimum:
            description: smallest damping factor before the solve is declared diverged [-]
            type: number
            minimum: 1.0e-12
            maximum: 1
            default: 1.0e-4
      continuation:
        description: >-
          amplitude continuation of every solve (a grids entry's own continuation keys replace
          these for its runs); the solution file's path attribute says which way converged
        type: object
        additionalProperties: false
        default: {}
        properties:
          amplitude:
            $ref: "#/$defs/fractions"
            description: >-
              the amplitude fractions every solve goes through, increasing, in (0, 1], ending
              in 1; [1.0]: none, the manoeuvre solved at once [-]
            minItems: 1
            default: [1.0]
          retry:
            $ref: "#/$defs/fractions"
            description: >-
              the amplitude fractions a nonlinear solve (M3, M4) goes through, from its start,
              when it fails without (diverged, too many iterations, integration blew up,
              singular Jacobian); increasing, in (0, 1], ending in 1; []: no retry. The
              convergence studies never retry (they measure where a start converges) [-]
            default: [0.25, 0.5, 0.75, 1.0]
          retry_jacobian:
            description: >-
              the segment blocks of the retry's solves (M3, M4): exact (the default; at 60 kt
              on 50 ms segments the segment_hessian blocks stall where exact ones converge),
              or same (the first attempt's)
            enum: [exact, segment_hessian, gauss_newton, fd, same]
            default: exact
          halvings:
            description: >-
              step control of a continuation (amplitude and retry): a step that fails is
              tried again from the last converged fraction with half the step, at most this
              many times per configured fraction, and the step doubles again after each step
              that converges; a fraction that failed is not aimed at again, but 1 (a listed
              one is passed); 0: no step control, the continuation stops at its first failed
              step. Measured: M4's deceleration at 60 kt and lateral reposition at NS200-NI4
              fail the step 0.75 -> 1 and converge with halved steps [-]
            type: integer
            minimum: 0
            maximum: 10
            default: 4
      control_limits_deg:
        description: optional full-control limits [min, max] by control name [deg] (clipped control law)
        type: object
        propertyNames: {$ref: "#/$defs/control_name"}
        additionalProperties:
          description: "[min, max] of the full control [deg]"
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number, minimum: -90, maximum: 90}
      grids:
        description: >-
          solves to run; each entry names one or more manoeuvres and models, expanded as their
          product, on one grid
        type: array
        maxItems: 200
        default: []
        items:
          type: object
          additionalProperties: false
          required: [maneuver, model, ns, ni]
          properties:
            maneuver:
              description: a manoeuvre name from maneuvers, or a list of them
              type: [string, array]
              pattern: "^[A-Za-z0-9_]+$"
              maxLength: 64
              minItems: 1
              maxItems: 100
              items: {$ref: "#/$defs/name"}
            model:
              description: a model (M1, M2; M3, M4 later), or a list of them
              type: [string, array]
              pattern: "^M[1-4]$"
              minItems: 1
              maxItems: 4
              items: {$ref: "#/$defs/model"}
            ns: {$ref: "#/$defs/ns"}
            ni: {$ref: "#/$defs/ni"}
            start:
              description: >-
                initial guess: impulsive (every node at trim) or warm:MODEL-NSx-NIy (the solution of
                the same manoeuvre on that model and grid, which must also be configured)
              type: string
              pattern: "^(impulsive|warm:M[1-4]-NS[0-9]+-NI[0-9]+)$"
            continuation:
              description: >-
                this entry's amplitude continuation, key by key over solve.continuation (e.g.
                {amplitude: [0.25, 0.5, 1.0]}, or {retry: []} for no retry)
              $ref: "#/$defs/continuation"
      ns_study:
        description: convergence study in the number of shooting segments (paper Fig. 7)
        type: object
        additionalProperties: false
        required: [maneuver, model, ns, ni]
        properties:
          maneuver: {$ref: "#/$defs/name", description: manoeuvre (a name from maneuvers)}
          model: {$ref: "#/$defs/model"}
          ns:
            description: numbers of shooting segments [-]
            type: array
            minItems: 1
            maxItems: 50
            items: {$ref: "#/$defs/ns"}
          ni: {$ref: "#/$defs/ni"}
      ns_solution_study:
        description: >-
          the effect of the number of shooting segments on the solution (paper Fig. 21: M3
          slalom); runs like grids entries
        type: object
        additionalProperties: false
        required: [maneuver, model, ns, ni]
        properties:
          maneuver: {$ref: "#/$defs/name", description: manoeuvre (a name from maneuvers)}
          model: {$ref: "#/$defs/model"}
          ns:
            description: numbers of shooting segments [-]
            type: array
            minItems: 1
            maxItems: 50
            items: {$ref: "#/$defs/ns"}
          ni: {$ref: "#/$defs/ni"}
          start:
            description: initial guess, as in grids (impulsive or warm:MODEL-NSx-NIy)
            type: string
            pattern: "^(impulsive|warm:M[1-4]-NS[0-9]+-NI[0-9]+)$"
      start_study:
        description: >-
          one solve from several initial guesses (paper Fig. 9: M3 bob-up from the impulsive
          start, from M1 and from M2); a start that a grids run already has reuses its file
        type: object
        additionalProperties: false
        required: [maneuver, model, ns, ni, starts]
        properties:
          maneuver: {$ref: "#/$defs/name", description: manoeuvre (a name from maneuvers)}
          model: {$ref: "#/$defs/model"}
          ns: {$ref: "#/$defs/ns"}
          ni: {$ref: "#/$defs/ni"}
          starts:
            description: initial guesses (impulsive or warm:MODEL-NSx-NIy, a configured run)
            type: array
            minItems: 1
            maxItems: 10
            uniqueItems: true
            items:
              type: string
              pattern: "^(impulsive|warm:M[1-4]-NS[0-9]+-NI[0-9]+)$"
          max_iterations:
            description: Newton iteration limit for these solves (default solve.max_iterations) [-]
            type: integer
            minimum: 1
            maximum: 1000
      start_ns_study:
        description: >-
          the smallest NS at which a solve converges from each start (the paper's M4 needed
          NS1500 from the impulsive start): the solve at every NS from every start, tabulated in
          results/tables/start_ns_study.{csv,md}; a start that a grids run already has reuses its
          file
        type: object
        additionalProperties: false
        required: [maneuver, model, ns, ni, starts]
        properties:
          maneuver: {$ref: "#/$defs/name", description: manoeuvre (a name from maneuvers)}
          model: {$ref: "#/$defs/model"}
          ns:
            description: numbers of shooting segments to try [-]
            type: array
            minItems: 1
            maxItems: 50
            uniqueItems: true
            items: {$ref: "#/$defs/ns"}
          ni: {$ref: "#/$defs/ni"}
          starts:
            description: initial guesses (impulsive or warm:MODEL-NSx-NIy, a configured run)
            type: array
            minItems: 1
            maxItems: 10
            uniqueItems: true
            items:
              type: string
              pattern: "^(impulsive|warm:M[1-4]-NS[0-9]+-NI[0-9]+)$"
          max_iterations:
            description: Newton iteration limit for these solves (default solve.max_iterations) [-]
            type: integer
            minimum: 1
            maximum: 1000
      ni_study:
        description: convergence study in the number of RK4 steps per segment (paper Fig. 8)
        type: object
        additionalProperties: false
        required: [maneuver, model, ns, ni]
        properties:
          maneuver: {$ref: "#/$defs/name", description: manoeuvre (a name from maneuvers)}
          model: {$ref: "#/$defs/model"}
          ns: {$ref: "#/$defs/ns"}
          ni:
            description: numbers of RK4 steps per segment [-]
            type: array
            minItems: 1
            maxItems: 50
            items: {$ref: "#/$defs/ni"}
