# JSON Schema (draft 2020-12, in YAML) of config/config.yaml and its overlays.
# Ranges are physical plausibility bounds; units are in the descriptions. Unknown keys are errors.
$schema: https://json-schema.org/draft/2020-12/schema
title: railhunt configuration
description: Kim & Seok (2010) reproduction. SI units unless a key ends in _kmh (km/h) or _hz (Hz). Unknown keys are errors.
type: object
additionalProperties: false
required:
- run
- parameters
- cases
- analysis
- linear
- calibration
- simulate
- ramp
- study
- orbits
- expansion
- branches
- validate
- crosscheck
- identify
$defs:
  model_switches:
    type: object
    additionalProperties: false
    description: compile-time switches of the model (railhunt.model.options, docs/model.md "Model variants")
    properties:
      roll_shift:
        type: boolean
        description: contact-point shift under wheelset roll in the normal penetration (A.34 as printed omits it)
      preload_stiffness:
        type: boolean
        description: geometric stiffness of the static spring loads (the printed model omits it)
      lateral_arms:
        enum: [consistent, printed]
        description: primary lateral spring and damper at one point on both bodies, or the arms printed in (A.6)
  budget:
    type: number
    exclusiveMinimum: 0
    maximum: 86400
    default: 3600
    description: 'wall-clock budget of one job of the stage (s): on reaching it the stage stops and writes
      status budget_exhausted with what it found so far'
  free_groups:
    type: object
    maxProperties: 40
    additionalProperties:
      type: object
      additionalProperties: false
      required: [range]
      properties:
        keys:
          type: array
          minItems: 1
          items: {type: string, pattern: '^[A-Za-z_][A-Za-z0-9_]*$'}
          description: config parameters set to the group's value (default the group name)
        range:
          type: array
          minItems: 2
          maxItems: 2
          items: {type: number}
          description: physical range of the group (SI units of its parameters)
        scale:
          enum: [linear, log]
          default: linear
          description: map of the unit interval onto the range
  study_axis:
    type: object
    additionalProperties: false
    required: [key, values]
    properties:
      key: {type: string, pattern: '^[A-Za-z_][A-Za-z0-9_]*$', description: parameter key (from `parameters` or the case; a letter or _ then letters, digits and _)}
      values:
        type: array
        minItems: 1
        maxItems: 100
        items: {type: number}
        description: values of the parameter (SI units of that parameter)
  source:
    enum:
    - paper
    - zhai
    - std
    - derived
    - calib
    - ident
    description: provenance tag of the value (docs/parameters.md)
  speed_grid:
    type: object
    additionalProperties: false
    required:
    - start
    - stop
    - step
    properties:
      start:
        type: number
        exclusiveMinimum: 0
        maximum: 2000
        description: first speed (km/h)
      stop:
        type: number
        exclusiveMinimum: 0
        maximum: 2000
        description: last speed (km/h)
      step:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        description: speed step (km/h)
  entry:
    type: object
    additionalProperties: false
    required:
    - value
    - source
    properties:
      value:
        type: number
      unit:
        type: string
        description: unit of the value (documentation; values are SI)
      source:
        $ref: '#/$defs/source'
      note:
        type: string
  derivable:
    type: object
    additionalProperties: false
    required:
    - value
    - source
    properties:
      value:
        anyOf:
        - type: number
        - const: derived
      unit:
        type: string
      source:
        $ref: '#/$defs/source'
      note:
        type: string
  sim_run:
    type: object
    additionalProperties: false
    required:
    - speed_kmh
    description: a named simulation run (railhunt.simulate.runs)
    properties:
      speed_kmh:
        description: run speed (km/h), or "hopf" for the linear critical speed of the case and creep law
        anyOf:
        - type: number
          exclusiveMinimum: 0
          maximum: 2000
        - const: hopf
      offset_kmh:
        type: number
        minimum: -1000
        maximum: 1000
        default: 0.0
        description: added to speed_kmh (km/h)
      initial:
        type: object
        required:
        - kind
        description: 'initial state: perturb (equilibrium plus offsets by state name, SI: m, rad, m/s, rad/s),
          cycle (on the large cycle, reached from v_cr + simulate.start_above_kmh), file (a 62-vector in an .npz)'
        properties:
          kind:
            enum:
            - perturb
            - cycle
            - file
          path:
            type: string
            description: kind file - .npz path relative to the working directory
          key:
            type: string
            description: kind file - array name in the .npz
          perturb_m:
            type: number
            exclusiveMinimum: 0
            maximum: 0.05
            description: kind cycle - lateral offset of y_w11 at the start speed (m)
        additionalProperties:
          type: number
          minimum: -1
          maximum: 1
          description: kind perturb - offset of a state (by its name in railhunt.dofs) from equilibrium (m, rad, m/s or rad/s)
properties:
  complete:
    type: boolean
    description: 'true: this file is a whole config (config/config.yaml and its copies), checked on its own
      and replacing the files before it; absent or false: an overlay merged over them (README, Configuration)'
  budget_s:
    type: object
    additionalProperties: false
    default: {}
    description: 'wall-clock budgets of the long stages (s), one job each; the defaults (1 h) are ten times the
      longest job of a default run, so only a run that would go on for much longer stops (with its outcome stated)'
    properties:
      expansion: {$ref: '#/$defs/budget'}
      branches: {$ref: '#/$defs/budget'}
      ramp: {$ref: '#/$defs/budget'}
      orbits: {$ref: '#/$defs/budget'}
      validate: {$ref: '#/$defs/budget'}
  run:
    type: string
    pattern: ^[A-Za-z0-9_-]+$
    description: 'run name: letters, digits, _ and - (results go to results/<run>/)'
  parameters:
    type: object
    additionalProperties: false
    required:
    - C_px
    - C_py
    - I_cx
    - I_cy
    - I_cz
    - I_tx
    - I_ty
    - I_tz
    - I_wx
    - I_wy
    - I_wz
    - K_px
    - K_py
    - K_pz
    - K_ry
    - K_rz
    - K_sx
    - K_sy
    - K_sz
    - L_c
    - L_t1
    - L_t2
    - L_w
    - N_0
    - R_y
    - a
    - b_c1
    - b_c2
    - b_c3
    - b_c4
    - b_t1
    - b_t2
    - b_t3
    - b_t4
    - conicity
    - delta
    - delta_0
    - flange_width
    - f_11
    - f_12
    - f_22
    - f_33
    - g
    - h
    - h_0
    - h_G
    - k_creep
    - m_c
    - m_t
    - m_w
    - mu
    - phi_se
    - r_0
    properties:
      m_c:
        description: carbody mass (kg)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000.0
      m_t:
        description: bogie-frame mass (kg)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 100000.0
      m_w:
        description: wheelset mass (kg)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 10000.0
      I_cx:
        description: carbody roll inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 100000000.0
      I_cy:
        description: carbody pitch inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000000.0
      I_cz:
        description: carbody yaw inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000000.0
      I_tx:
        description: bogie roll inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000.0
      I_ty:
        description: bogie pitch inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000.0
      I_tz:
        description: bogie yaw inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000.0
      I_wx:
        description: wheelset roll inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 100000.0
      I_wy:
        description: wheelset spin inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 100000.0
      I_wz:
        description: wheelset yaw inertia (kg m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 100000.0
      K_px:
        description: primary longitudinal stiffness per axle box (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 10000000000.0
      K_py:
        description: primary lateral stiffness per axle box (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 10000000000.0
      K_pz:
        description: primary vertical stiffness per axle box (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 10000000000.0
      K_sx:
        description: secondary longitudinal stiffness per side (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 10000000000.0
      K_sy:
        description: secondary lateral stiffness per side (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 10000000000.0
      K_sz:
        description: secondary vertical stiffness per side (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 10000000000.0
      C_px:
        description: primary longitudinal damping per axle box (N s/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 100000000.0
      C_py:
        description: primary lateral damping per axle box (N s/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 100000000.0
      a:
        description: half distance between the contact points (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0.3
            maximum: 1.5
      r_0:
        description: nominal rolling radius (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0.1
            maximum: 1.5
      L_c:
        description: half distance between bogie centres (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 30
      L_t1:
        description: half wheelbase, arm of the primary lateral spring (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 5
      L_t2:
        description: arm of the primary lateral damper (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 5
      L_w:
        description: offset of the primary lateral spring from the axle (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: -2
            maximum: 2
      b_t1:
        description: half span of the primary longitudinal springs (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_t2:
        description: half span of the primary longitudinal dampers (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_t3:
        description: half span of the primary vertical springs (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_t4:
        description: half span of the primary vertical dampers (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_c1:
        description: half span of the secondary longitudinal springs (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_c2:
        description: half span of the secondary longitudinal dampers (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_c3:
        description: half span of the secondary vertical springs (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      b_c4:
        description: half span of the secondary vertical dampers (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 3
      h:
        description: carbody mass centre above the wheelset centres (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 5
      h_0:
        description: secondary suspension above the bogie mass centre (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: -2
            maximum: 3
      h_G:
        description: bogie mass centre above the wheelset centres (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: -1
            maximum: 2
      conicity:
        description: wheel conicity lambda (1)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            exclusiveMaximum: 1
      delta_0:
        description: contact angle; 'derived' = arctan(conicity) (rad)
        $ref: '#/$defs/derivable'
        properties:
          value:
            minimum: 0
            maximum: 1.5
      N_0:
        description: static wheel load; 'derived' = (m_c + 2 m_t + 4 m_w) g / 8 (N)
        $ref: '#/$defs/derivable'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 10000000.0
      k_creep:
        description: creep factor on the four Kalker coefficients (the calibrated value) (1)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 10
      f_11:
        description: lateral creep coefficient before k_creep (N)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000000.0
      f_12:
        description: lateral/spin creep coefficient before k_creep (N m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 100000000.0
      f_22:
        description: spin creep coefficient before k_creep (N m^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 10000000.0
      f_33:
        description: longitudinal creep coefficient before k_creep (N)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000000.0
      mu:
        description: friction coefficient of the heuristic saturation (1)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 2
      K_ry:
        description: lateral rail (flange) stiffness (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 10000000000.0
      delta:
        description: flange clearance (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 0.1
      flange_width:
        description: half-width of the smoothing of the flange dead band (m); 0 is the exact dead band (A.15)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 0
            maximum: 0.01
      K_rz:
        description: vertical wheel-rail stiffness (N/m)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 1000000000000.0
      g:
        description: gravitational acceleration (m/s^2)
        $ref: '#/$defs/entry'
        properties:
          value:
            exclusiveMinimum: 0
            maximum: 100
      R_y:
        description: curve radius; .inf for tangent track (m)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: 50
      phi_se:
        description: cant angle (rad)
        $ref: '#/$defs/entry'
        properties:
          value:
            minimum: -0.3
            maximum: 0.3
    description: vehicle, contact and track parameters shared by all cases
  cases:
    type: object
    minProperties: 1
    description: damping cases (the paper's Case I and Case II)
    propertyNames:
      pattern: ^[A-Za-z0-9]+$
      description: 'case names: letters and digits'
    additionalProperties:
      type: object
      additionalProperties: false
      required:
      - C_pz
      - C_sx
      - C_sy
      - C_sz
      properties:
        C_pz:
          description: primary vertical damping per axle box (N s/m)
          $ref: '#/$defs/entry'
          properties:
            value:
              minimum: 0
              maximum: 100000000.0
        C_sx:
          description: secondary longitudinal damping per side (N s/m)
          $ref: '#/$defs/entry'
          properties:
            value:
              minimum: 0
              maximum: 100000000.0
        C_sy:
          description: secondary lateral damping per side (N s/m)
          $ref: '#/$defs/entry'
          properties:
            value:
              minimum: 0
              maximum: 100000000.0
        C_sz:
          description: secondary vertical damping per side (N s/m)
          $ref: '#/$defs/entry'
          properties:
            value:
              minimum: 0
              maximum: 100000000.0
        description:
          type: string
  model:
    $ref: '#/$defs/model_switches'
    default: {roll_shift: false, preload_stiffness: false, lateral_arms: consistent}
  variants:
    type: object
    additionalProperties: false
    required: [runs, high_conicity]
    description: model variants table (target `variants`, not part of `all`)
    properties:
      report:
        type: boolean
        default: false
        description: the run's report includes the variants table (then `all` runs the variants target)
      runs:
        type: object
        minProperties: 1
        propertyNames: {pattern: '^[A-Za-z][A-Za-z0-9_]*$', not: {const: baseline}}
        description: 'variant name: model switches on top of `model`, and parameter overrides (SI)'
        additionalProperties:
          type: object
          additionalProperties: false
          properties:
            label: {type: string, description: row label of the variant in the table}
            model:
              $ref: '#/$defs/model_switches'
              description: switches of this variant on top of `model`
            parameters:
              type: object
              additionalProperties: {type: number}
              description: parameter (or case) values replaced in this variant (SI)
      high_conicity:
        type: object
        additionalProperties: false
        required: [runs, conicity, speeds_kmh]
        description: largest real part of the eigenvalues at high conicity, baseline and the listed variants
        properties:
          runs:
            type: array
            items: {type: string}
            description: variants checked besides the baseline
          conicity:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 1}
            description: conicities of the check
          speeds_kmh:
            $ref: '#/$defs/speed_grid'
            description: speed grid of the check (km/h)
          min_frequency_hz:
            type: number
            minimum: 0
            default: 50.0
            description: the check takes the eigenvalues of this frequency and above (the contact modes, Hz)
  analysis:
    type: object
    additionalProperties: false
    required:
    - cases
    - creep_laws
    properties:
      cases:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          type: string
        description: cases the pipeline runs
      creep_laws:
        type: array
        minItems: 1
        uniqueItems: true
        items:
          enum:
          - linear
          - heuristic
        description: creep laws the pipeline runs
  linear:
    type: object
    additionalProperties: false
    required:
    - rootlocus_kmh
    properties:
      rootlocus_kmh:
        $ref: '#/$defs/speed_grid'
        description: root-locus speed grid (km/h)
      tol_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.01
        description: tolerance of the hunting speed (km/h)
      equilibrium_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.001
        default: 1.0e-12
        description: Newton tolerance of the equilibrium, max|F|/g (1)
      equilibrium_max_iter:
        type: integer
        minimum: 1
        maximum: 1000
        default: 20
        description: Newton iterations for the equilibrium
  calibration:
    type: object
    additionalProperties: false
    required:
    - case
    - creep
    - target_kmh
    - k_bracket
    properties:
      case:
        type: string
        description: case calibrated
      creep:
        enum:
        - linear
        - heuristic
        description: creep law calibrated
      target_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 2000
        description: target linear critical speed (km/h)
      k_bracket:
        type: array
        minItems: 2
        maxItems: 2
        items:
          type: number
          exclusiveMinimum: 0
          maximum: 10
        description: search interval of k_creep (1)
      tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 1.0e-06
        description: tolerance on k_creep (1)
  simulate:
    type: object
    additionalProperties: false
    required:
    - runs
    description: direct integration of the full nonlinear model (railhunt.simulate)
    properties:
      dt_s:
        type: number
        minimum: 1.0e-05
        maximum: 0.002
        default: 0.001
        description: RK4 step (s); the wheel-rail contact modes (~1300 rad/s) make RK4 unstable above ~2.1e-3 s
      save_every:
        type: integer
        minimum: 1
        maximum: 1000
        default: 2
        description: record stride (RK4 steps)
      y_limit_delta:
        type: number
        minimum: 1
        maximum: 100
        default: 3.0
        description: a run stops with an error when any |y_w| exceeds this many flange clearances delta (1); the steady-state branches end where an order-0 wheelset amplitude reaches it
      start_above_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 500
        default: 50.0
        description: initial kind cycle - converge at v_cr plus this before stepping down (km/h)
      step_down_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 500
        default: 10.0
        description: initial kind cycle - largest speed step on the way down (km/h)
      rrd_every:
        type: integer
        minimum: 1
        maximum: 1000
        default: 2
        description: decimation of the .rrd time series (recorded samples)
      cycle:
        type: object
        additionalProperties: false
        default: {}
        description: limit-cycle convergence
        properties:
          tol_amp_rel:
            type: number
            exclusiveMinimum: 0
            maximum: 0.1
            default: 0.0001
            description: largest relative amplitude change between successive cycles (1)
          tol_period_rel:
            type: number
            exclusiveMinimum: 0
            maximum: 0.1
            default: 0.0001
            description: largest relative period change between successive cycles (1)
          n_confirm:
            type: integer
            minimum: 1
            maximum: 100
            default: 3
            description: cycles in a row that must meet the tolerances
          eq_amp_m:
            type: number
            exclusiveMinimum: 0
            maximum: 0.001
            default: 1.0e-06
            description: settled to equilibrium when every wheelset stays this close to it over window_s (m)
          t_max_s:
            type: number
            exclusiveMinimum: 0
            maximum: 10000
            default: 300.0
            description: time budget of one constant-speed run (s)
          chunk_s:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 10.0
            description: interval between convergence checks (s)
          hyst_frac:
            type: number
            minimum: 0
            maximum: 0.9
            default: 0.1
            description: crossing hysteresis as a fraction of the local amplitude (1)
          window_s:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            default: 2.0
            description: window of the local amplitude and of the settling test (s)
          n_out_cycles:
            type: integer
            minimum: 1
            maximum: 1000
            default: 16
            description: converged cycles recorded in full after convergence (and the FFT window)
      figure04:
        type: object
        additionalProperties: false
        required:
        - run
        - case
        description: Fig. 4 phase portraits - the named run and case shown for both creep laws
        properties:
          run:
            type: string
          case:
            type: string
      runs:
        type: object
        minProperties: 1
        description: named simulation runs, each for every case and creep law
        propertyNames:
          pattern: ^[A-Za-z0-9_]+$
          description: 'run names: letters, digits and _'
        additionalProperties:
          $ref: '#/$defs/sim_run'
  ramp:
    type: object
    additionalProperties: false
    description: nonlinear critical speed by a speed ramp down from the large cycle, and by bisection
    properties:
      start_above_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 500
        default: 50.0
        description: the ramp starts on the converged cycle at v_cr plus this (km/h)
      rate_kmh_per_s:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.05
        description: deceleration of the ramp (km/h per s); the ramp is repeated at half this rate
      collapse_amp_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.05
        default: 0.001
        description: collapsed when a cycle's max |y_w11 - y_eq| falls below this (m)
      v_floor_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 2000
        default: 100.0
        description: no collapse above this speed is an error (km/h)
      bisect_tol_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.25
        description: width of the final bisection bracket (km/h)
      bisect_margin_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 200
        default: 10.0
        description: upper bisection bracket above the slow ramp's collapse speed (km/h)
      hold_s:
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 120.0
        description: longest constant-speed hold of one bisection test (s)
      perturb_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.05
        default: 0.01
        description: lateral offset of y_w11 at the ramp start (m)
      bisect_max_jump_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 200
        default: 10.0
        description: a bisection test speed is reached from the lowest surviving speed in steps of at most this (km/h)
  study:
    type: object
    additionalProperties: false
    required: [case, creep, x, y]
    description: parameter study (target `study`) of the critical speeds over a grid of two parameters
    properties:
      case: {type: string, description: case whose parameters are varied}
      creep: {enum: [linear, heuristic], description: creep law of the study}
      model:
        $ref: '#/$defs/model_switches'
        description: model switches of the study on top of `model` (e.g. roll_shift for conicity maps)
      nonlinear:
        type: boolean
        default: true
        description: also compute the nonlinear critical speed (speed ramp and bisection, settings of `ramp`)
      x: {$ref: '#/$defs/study_axis', description: first axis (a parameter or case key and its values, SI)}
      y: {$ref: '#/$defs/study_axis', description: second axis (a parameter or case key and its values, SI)}
  orbits:
    type: object
    additionalProperties: false
    description: periodic-orbit continuation of the full model (railhunt.orbits)
    required:
    - dt_max_s
    - speed_window_kmh
    - hopf_amplitude_m
    - amplitude_min_m
    - amplitude_max_m
    - scales
    - continuation
    - simulation
    properties:
      dt_max_s:
        type: number
        minimum: 1.0e-05
        maximum: 0.002
        description: largest RK4 step on a cycle; explicit RK4 is unstable above ~2e-3 s for the wheel-rail contact modes (s)
      contact_substeps:
        type: integer
        minimum: 1
        maximum: 64
        default: 1
        description: RK4 sub-steps per step while a wheelset is on its flange (1)
      speed_window_kmh:
        type: array
        minItems: 2
        maxItems: 2
        items:
          type: number
          minimum: -1000
          maximum: 1000
        description: continuation window [lower, upper] relative to the linear critical speed (km/h)
      hopf_amplitude_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.009
        description: y_w11 amplitude of the first cycle from the Hopf point, inside the flange clearance (m)
      amplitude_min_m:
        type: number
        minimum: 0
        maximum: 0.009
        description: a branch ends when its y_w11 amplitude falls below this (m)
      amplitude_max_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        description: a branch ends when its y_w11 amplitude exceeds this (m)
      neutral_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-06
        description: a Floquet multiplier with ||mu| - 1| below this counts as on the unit circle (1)
      scales:
        type: object
        additionalProperties: false
        required:
        - position_m
        - speed_kmh
        - period_s
        description: units of the scaled unknowns of the continuation
        properties:
          position_m:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: unit of positions and angles; rates use it times the hunting frequency (m, rad)
          speed_kmh:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            description: unit of the speed (km/h)
          period_s:
            type: number
            exclusiveMinimum: 0
            maximum: 10
            description: unit of the period (s)
      continuation:
        type: object
        additionalProperties: false
        required:
        - ds
        - ds_min
        - ds_max
        - max_points
        - max_turn
        - tol
        - max_iter
        description: pseudo-arclength step control and Newton settings (arclengths in scaled units)
        properties:
          ds:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            description: first arclength step (scaled, 1)
          ds_min:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            description: smallest arclength step (scaled, 1)
          ds_max:
            type: number
            exclusiveMinimum: 0
            maximum: 100
            description: largest arclength step (scaled, 1)
          max_points:
            type: integer
            minimum: 2
            maximum: 5000
            description: largest number of regular points per branch (1)
          max_turn:
            type: number
            exclusiveMinimum: 0
            maximum: 3.2
            description: largest turn of the tangent per step before the step is halved (rad)
          tol:
            type: number
            exclusiveMinimum: 0
            maximum: 0.001
            description: Newton tolerance on the scaled periodicity residual, max|x(T) - x0| / scale (1)
          max_iter:
            type: integer
            minimum: 1
            maximum: 200
            description: Newton iterations per corrector (1)
          stall_iter:
            type: integer
            minimum: 0
            maximum: 200
            description: 'a corrector stops after this many iterations without halving its residual (stalled, e.g.
              at grazing contact); absent or 0: it iterates to max_iter (docs/orbits.md, "Cost at grazing contact")'
      simulation:
        type: object
        additionalProperties: false
        required:
        - offset_kmh
        - start_amplitude_m
        - t_max_s
        - tol_rel
        description: the cycle found by simulation that starts the second branch
        properties:
          offset_kmh:
            type: number
            minimum: -500
            maximum: 500
            description: speed of the simulation relative to the linear critical speed (km/h)
          start_amplitude_m:
            type: number
            exclusiveMinimum: 0
            maximum: 0.05
            description: y_w11 amplitude of the initial perturbation along the critical mode (m)
          t_max_s:
            type: number
            exclusiveMinimum: 0
            maximum: 10000
            description: longest simulated time before giving up (s)
          tol_rel:
            type: number
            exclusiveMinimum: 0
            maximum: 0.1
            description: relative change of successive maxima and periods that counts as settled (1)
      multiplier_check_periods:
        type: integer
        minimum: 1
        maximum: 1000
        default: 10
        description: periods of direct simulation that check the leading Floquet multiplier (1)
      dt_check:
        type: boolean
        default: true
        description: relocate the lowest fold with half the RK4 step (discretisation check)
  expansion:
    type: object
    additionalProperties: false
    description: method of multiple scales (Kim & Seok 2010, Secs. 3-4); docs/multiscale.md
    required:
    - modes_kmh
    properties:
      modes_kmh:
        $ref: '#/$defs/speed_grid'
        description: speed grid (km/h) on which the principal pairs are tracked from the Hopf modes; must cover branches.v_range_kmh with a margin
      track_step_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 20
        default: 2.0
        description: largest speed step (km/h) of the eigenvector tracking by MAC
      fd_step:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 1.0e-02
        description: relative step (1) of the fourth-order central second difference D^2 f[x1, x1] of the smooth forcing (order 3, Eq. 19c)
      jvp_step:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-04
        description: relative step (1) of the central-difference Jacobian-vector products of the smooth forcing (Eqs. 19b-19c)
      flange_width_m:
        type: number
        minimum: 0
        maximum: 0.002
        default: 1.0e-04
        description: Gaussian smoothing width (m) of the flange dead band in the derivative terms of orders 2-3; 0 is the exact distributional treatment (singular at grazing)
      fine_grid:
        type: integer
        minimum: 64
        maximum: 65536
        default: 2048
        description: largest phase grid (points) for the smoothed flange terms
      convergence:
        type: object
        additionalProperties: false
        default: {}
        description: numerical convergence study of the expansion at the hunting speed
        properties:
          n_phase:
            type: array
            minItems: 2
            items: {type: integer, minimum: 8, maximum: 4096}
            default: [32, 64, 128, 256]
            description: phase-grid sizes (points); the largest is the reference
          widths_m:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 0.002}
            default: [4.0e-04, 2.0e-04, 1.0e-04, 5.0e-05]
            description: flange smoothing widths (m); the smallest is the reference
          jvp_steps:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 0.01}
            default: [1.0e-03, 1.0e-04, 1.0e-05]
            description: Jacobian-vector product steps (1); the smallest is the reference
          fd_steps:
            type: array
            minItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 0.1}
            default: [3.0e-02, 1.0e-02, 3.0e-03]
            description: second-difference steps (1); the smallest is the reference
          depths:
            type: array
            minItems: 1
            items: {type: number, minimum: 1.0, maximum: 3.0}
            default: [1.02, 1.2]
            description: flange-argument amplitude of the test states over the flange clearance (1)
      fig3:
        type: object
        additionalProperties: false
        default: {}
        description: time series of the approximations at the hunting speed (Fig. 3)
        properties:
          a1_m:
            type: number
            exclusiveMinimum: 0
            maximum: 0.05
            default: 0.005
            description: initial modal amplitude a1 (m), a2 = 0
          t_end_s:
            type: number
            exclusiveMinimum: 0
            maximum: 600
            default: 40.0
            description: duration (s)
          dt_s:
            type: number
            exclusiveMinimum: 0
            maximum: 0.1
            default: 0.025
            description: output sampling step (s)
          dt_slow_s:
            type: number
            exclusiveMinimum: 0
            maximum: 1.0
            default: 0.1
            description: output step (s) of the modulation equations (integrated by LSODA) at which the harmonics of the reconstruction are sampled
          n_phase:
            type: integer
            minimum: 8
            maximum: 1024
            default: 64
            description: phase-grid points
  branches:
    type: object
    additionalProperties: false
    description: steady states of the modulation equations (Eqs. 39a-39c) followed in speed; docs/multiscale.md
    required:
    - orders
    properties:
      orders:
        type: array
        minItems: 1
        uniqueItems: true
        items: {type: integer, minimum: 1, maximum: 3}
        description: approximations computed (1, 2, 3); each writes branches_order<k>.csv and bifurcation_order<k>.json
      v_range_kmh:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, exclusiveMinimum: 0, maximum: 2000}
        default: [250.0, 750.0]
        description: speed range (km/h) of the continuation
      n_phase:
        type: integer
        minimum: 8
        maximum: 1024
        default: 64
        description: phase-grid points of the expansion in the continuation
      a_min_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.005
        default: 1.0e-04
        description: smallest amplitude (m) of the valid domain a_pivot > a_min (theta-hat is undefined at zero amplitude)
      a_scale_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 1.0e-03
        description: amplitude scale (m) of the continuation's arclength and of the residual
      lam_scale_kmh:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 100.0
        description: speed scale (km/h) of the continuation's arclength
      hopf_seed_m:
        type: number
        exclusiveMinimum: 0
        maximum: 0.005
        default: 5.0e-04
        description: first amplitude (m) of the seeds at the Hopf points of the equilibrium
      seed_speeds_kmh:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 2000}
        default: [300.0, 450.0, 600.0, 700.0]
        description: speeds (km/h) of the grid of starting guesses
      seed_a1_m:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 0.1}
        default: [0.004, 0.012]
        description: a1 values (m) of the grid of starting guesses
      seed_a2_m:
        type: array
        items: {type: number, exclusiveMinimum: 0, maximum: 0.1}
        default: [0.002, 0.008]
        description: a2 values (m) of the grid of starting guesses
      seed_n_theta:
        type: integer
        minimum: 1
        maximum: 64
        default: 4
        description: number of theta-hat values (rad, equally spaced over 2 pi) of the grid of starting guesses
      seed_max_step_m:
        type: number
        minimum: 0
        maximum: 0.1
        default: 0
        description: longest Newton step (m, largest change of an amplitude coordinate) when a seed is corrected, 0 for full steps; short steps follow the Newton flow, whose basins do not depend on rounding, and stop when stalled
      seed_max_iter:
        type: integer
        minimum: 1
        maximum: 1000
        default: 30
        description: Newton iterations when a seed is corrected
      chord_corrector:
        type: boolean
        default: false
        description: correct each continuation point with the Jacobian of the point its predictor starts from, refreshed only where an iteration contracts poorly (fewer Jacobians per point; the branch is sampled differently, its points agree within the corrector's tolerances), instead of Newton with a new Jacobian at every iterate
      ds:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.05
        description: initial arclength step (scaled units)
      ds_min:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0e-05
        description: smallest arclength step (scaled units)
      ds_max:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 1.0
        description: largest arclength step (scaled units)
      max_steps:
        type: integer
        minimum: 1
        maximum: 100000
        default: 600
        description: largest number of continuation steps per direction
      tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.001
        default: 1.0e-07
        description: residual tolerance of every order (1/s; the residual is du/dt over a_scale); keep above its noise floor (about 5e-10 off the flange, 1e-8 in flange contact)
      xtol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-06
        description: tolerance on the last Newton step (scaled units)
      dedup_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0e-03
        description: scaled distance (1) under which a seed's solution lies on a known branch
      switch_ratio:
        type: number
        minimum: 1
        maximum: 1000
        default: 3.0
        description: a branch leaving its chart at a_pivot = a_min continues in the other chart if the other amplitude exceeds switch_ratio x a_min (1)
      max_switches:
        type: integer
        minimum: 0
        maximum: 100
        default: 4
        description: chart switches per branch
      fold_tol_kmh:
        type: number
        minimum: 0
        maximum: 10
        default: 0.01
        description: folds at which the speed turns by less than this (prominence, km/h) are minor (v_nl and B, not C or D); the count of coexisting cycles below v_cr starts this far below it
      diagnostics_order:
        type: integer
        minimum: 1
        maximum: 3
        default: 3
        description: order up to which the sizes of the successive orders are measured at each branch point
  validate:
    type: object
    additionalProperties: false
    required: [table1]
    description: the asymptotic branches against direct integration of the full model
    properties:
      order: {type: integer, minimum: 1, maximum: 3, default: 2, description: approximation whose steady states are checked (1)}
      check_s: {type: number, exclusiveMinimum: 0, maximum: 3600, default: 30.0, description: simulated time of each stability check (s)}
      stay_tol_rel: {type: number, exclusiveMinimum: 0, maximum: 1, default: 0.15, description: largest relative change of the wheelset amplitudes that counts as staying (1)}
      sample_step_kmh: {type: number, minimum: 0.1, maximum: 1000, default: 25.0, description: spacing of the checked speeds on every branch (km/h)}
      newton_tol: {type: number, exclusiveMinimum: 0, maximum: 1.0e-2, default: 1.0e-7, description: Newton tolerance of the refined steady states (1/s)}
      examples: {type: integer, minimum: 0, maximum: 10, default: 3, description: stable and unstable states shown in Figs. 5 and 6 (1)}
      table1:
        type: object
        additionalProperties: false
        required: [case, creep, speeds_kmh, paper_range_kmh]
        description: the paper's Table 1
        properties:
          case: {type: string, description: case of the table}
          creep: {enum: [linear, heuristic], description: creep law of the table}
          speeds_kmh:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 2000}
            description: the paper's speeds (km/h)
          paper_range_kmh:
            type: array
            minItems: 2
            maxItems: 2
            items: {type: number, exclusiveMinimum: 0, maximum: 2000}
            description: the paper's nonlinear and linear critical speeds that bracket them; our speeds at the same relative place are added (km/h)
  crosscheck:
    type: object
    additionalProperties: false
    description: AUTO-07p against railhunt on the same smoothed model (target crosscheck, docs/crosscheck.md)
    required: [combinations, widths_m, compare_width_m]
    properties:
      combinations:
        type: array
        minItems: 1
        items:
          type: array
          minItems: 2
          maxItems: 2
          prefixItems: [{type: string}, {enum: [linear, heuristic]}]
        description: '[case, creep law] pairs to cross-check'
      widths_m:
        type: array
        minItems: 1
        maxItems: 12
        items: {type: number, exclusiveMinimum: 0, maximum: 0.005}
        description: flange smoothing widths (m); three or more give the limit of the fold as the width vanishes
      compare_width_m: {type: number, exclusiveMinimum: 0, maximum: 0.005, description: the width of the figure and of the reported cost (m; one of widths_m)}
      hopf_window_kmh:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: -1000, maximum: 1000}
        default: [-50.0, 50.0]
        description: speed range of AUTO's equilibrium continuation relative to v_cr (km/h)
      speed_window_kmh:
        type: array
        minItems: 2
        maxItems: 2
        items: {type: number, minimum: -1000, maximum: 1000}
        default: [-200.0, 10.0]
        description: speed range of both tools' cycle branches relative to v_cr; they end at its upper bound (km/h)
      amplitude_max_m: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 0.025, description: a branch also ends above this y_w11 amplitude (m)}
      max_restarts: {type: integer, minimum: 0, maximum: 20, default: 3, description: AUTO restarts from railhunt's cycles where it stops without convergence (1)}
      restart_ahead_points: {type: integer, minimum: 1, maximum: 50, default: 2, description: a restart takes railhunt's cycle this many points past AUTO's last one (1)}
      auto:
        type: object
        additionalProperties: false
        default: {}
        description: AUTO-07p constants of the cycle continuation (the manual, chapter 10)
        properties:
          ntst: {type: integer, minimum: 2, maximum: 2000, default: 100, description: mesh intervals NTST (1)}
          ncol: {type: integer, minimum: 2, maximum: 7, default: 4, description: collocation points per interval NCOL (1)}
          iad: {type: integer, minimum: 0, maximum: 100, default: 3, description: mesh adaption every IAD steps (1)}
          epsl: {type: number, exclusiveMinimum: 0, maximum: 1.0e-2, default: 1.0e-7, description: relative Newton tolerance of the parameters EPSL (1)}
          epsu: {type: number, exclusiveMinimum: 0, maximum: 1.0e-2, default: 1.0e-7, description: relative Newton tolerance of the states EPSU (1)}
          epss: {type: number, exclusiveMinimum: 0, maximum: 1.0e-1, default: 1.0e-5, description: relative tolerance of special points EPSS (1)}
          ds: {type: number, exclusiveMinimum: 0, maximum: 100, default: 0.05, description: first pseudo-arclength step DS (AUTO's norm)}
          dsmin: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-5, description: smallest step DSMIN}
          dsmax: {type: number, exclusiveMinimum: 0, maximum: 1000, default: 5.0, description: largest step DSMAX}
          nmx: {type: integer, minimum: 1, maximum: 100000, default: 600, description: largest number of steps NMX (1)}
          itnw: {type: integer, minimum: 2, maximum: 50, default: 7, description: Newton iterations per step ITNW (1)}
          nwtn: {type: integer, minimum: 1, maximum: 50, default: 3, description: full Newton iterations before the chord method NWTN (1)}
      tolerances:
        type: object
        additionalProperties: false
        default: {}
        description: what counts as agreement
        properties:
          hopf_kmh: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.01, description: Hopf speed, AUTO against the linear stage (km/h)}
          hopf_hz: {type: number, exclusiveMinimum: 0, maximum: 1, default: 1.0e-4, description: Hopf frequency, AUTO against the linear stage (Hz)}
          fold_kmh: {type: number, exclusiveMinimum: 0, maximum: 10, default: 0.05, description: folds of cycles of the two tools at equal width (km/h)}
          period_rel: {type: number, exclusiveMinimum: 0, maximum: 0.1, default: 1.0e-4, description: periods of the two tools at equal speed and width (relative)}
      strict: {type: boolean, default: false, description: the summary fails when a check is outside its tolerance (CI)}
      report: {type: boolean, default: false, description: 'the run''s report and article include the cross-check section (the report then needs the crosscheck target''s results, so AUTO-07p)'}
  identify:
    type: object
    additionalProperties: false
    required: [targets, predictions, free, n_starts, chunks, seed, tol_kmh, max_nfev, homotopy_steps, window_kmh,
               distinct_rms, runs, report, sensitivity]
    description: identification of the paper's vehicle from its two linear-creep critical speeds (docs/parameters.md)
    properties:
      targets:
        type: array
        minItems: 1
        maxItems: 4
        uniqueItems: true
        items: {type: string, pattern: '^v_cr/[A-Za-z0-9]+/(linear|heuristic)$'}
        description: published linear critical speeds fitted (keys of railhunt.published)
      predictions:
        type: array
        maxItems: 4
        uniqueItems: true
        items: {type: string, pattern: '^v_cr/[A-Za-z0-9]+/(linear|heuristic)$'}
        description: published linear critical speeds predicted for every solution
      free:
        $ref: '#/$defs/free_groups'
        minProperties: 1
        description: free parameter groups of the fit, each one number in its range
      n_starts: {type: integer, minimum: 1, maximum: 10000, description: start points of the multi-start fit}
      chunks: {type: integer, minimum: 1, maximum: 64, description: jobs the starts are split into}
      seed: {type: integer, minimum: 0, description: seed of the scrambled Sobol' start points}
      tol_kmh: {type: number, exclusiveMinimum: 0, maximum: 10, description: largest miss of a target by a solution (km/h)}
      max_nfev: {type: integer, minimum: 1, maximum: 10000, description: residual evaluations per start and homotopy step}
      homotopy_steps: {type: integer, minimum: 1, maximum: 50, description: steps in which the goal moves from a start's own speeds to the targets}
      window_kmh:
        $ref: '#/$defs/speed_grid'
        description: speed window and coarse scan step of the critical-speed search (km/h)
      distinct_rms: {type: number, exclusiveMinimum: 0, maximum: 1, description: solutions closer than this (RMS unit distance) are one}
      runs:
        type: array
        maxItems: 20
        uniqueItems: true
        items: {type: string, pattern: '^[A-Za-z0-9_-]+$'}
        description: frozen vehicles config/identified/<name>.yaml (whole, as fitted) run through the whole pipeline
      report:
        type: boolean
        description: the run's report (and `all`) include the identification, its runs' predictions and the v_nl sensitivity
      sensitivity:
        type: object
        additionalProperties: false
        required: [step_of_range, extra, ramp_rate_kmh_per_s]
        properties:
          step_of_range: {type: number, exclusiveMinimum: 0, maximum: 0.5, description: step of each group as a fraction of its range}
          extra:
            $ref: '#/$defs/free_groups'
            description: groups only the nonlinear critical speed sees (flange, friction)
          only:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: string}
            description: the groups studied (default every group of free and extra)
          combinations:
            type: array
            minItems: 1
            uniqueItems: true
            items:
              type: array
              minItems: 2
              maxItems: 2
              prefixItems: [{type: string}, {enum: [linear, heuristic]}]
            description: '[case, creep law] pairs of the sensitivity (default every analysed pair)' 
          ramp_rate_kmh_per_s:
            type: number
            exclusiveMinimum: 0
            maximum: 20
            description: speed-ramp rate of the sensitivity runs (km/h per s), replacing ramp.rate_kmh_per_s
        description: one-at-a-time sensitivity of v_cr and v_nl to every unprinted parameter
