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
- expansion
- branches
$defs:
  source:
    enum:
    - paper
    - zhai
    - std
    - derived
    - calib
    description: provenance tag of the value (../shared/parameters.md)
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
properties:
  run:
    type: string
    pattern: ^[A-Za-z0-9_-]+$
    description: 'run name: results go to results/<run>/'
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
        default: 1.0e-03
        description: relative step (1) of the central second difference D^2 f[x1, x1] of the smooth forcing (order 3, Eq. 19c)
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
            default: [1.0e-02, 1.0e-03, 1.0e-04]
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
        description: residual tolerance (1/s; the residual is du/dt over a_scale); keep >= 20x its rounding floor (about 5e-10)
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
        description: consecutive folds of a branch closer than this (km/h) are rounding noise on a vertical segment (degenerate)
      diagnostics_order:
        type: integer
        minimum: 1
        maximum: 3
        default: 3
        description: order up to which the sizes of the successive orders are measured at each branch point
