type: object
description: "fem stage: static frictional contact of the two gear bodies (scikit-fem P2), mesh stiffness, transmission error and gauge strains"
additionalProperties: false
default: {}
properties:
  torques_Nm:
    type: array
    description: "torques on gear b of the loaded sweep, N m (one ltca_{torque}Nm.csv each)"
    items: {type: number, exclusiveMinimum: 0, maximum: 100000}
    minItems: 1
    default: [150, 500, 1000]
  nominal_torque_Nm:
    type: number
    description: "nominal torque, N m: calibration target torque and the scale of the force-approach law"
    exclusiveMinimum: 0
    default: 150
  positions_per_period:
    type: integer
    description: "roll positions per mesh period (mesh phases xi = i/n), -"
    minimum: 8
    maximum: 4096
    default: 64
  position_chunks:
    type: integer
    description: "independent Snakemake jobs the positions of one torque are split into, -"
    minimum: 1
    maximum: 64
    default: 1
  body:
    type: string
    description: "FE body of each gear: whole = the whole gear, all teeth from the bore to the tips (converged in body size); sector = a free-cut sector of geometry.sector_teeth teeth, the paper's method, kept for comparison (its free radial cuts let it bend as a wedge clamped at the bore and soften the mesh by a third with 5 teeth; README)"
    enum: ["whole", "sector"]
    default: "whole"
  analysis:
    type: string
    description: "2-D analysis type (thickness = face width)"
    enum: ["plane_strain", "plane_stress", "generalized_plane_strain"]
    default: "plane_strain"
  solver:
    type: string
    description: "sparse direct solver: auto = SciPy SuperLU (fastest measured here); pardiso needs the optional pypardiso wheel"
    enum: ["auto", "pardiso", "superlu"]
    default: "auto"
  material:
    type: object
    description: "gear material (both gears)"
    additionalProperties: false
    default: {}
    properties:
      E_GPa: {type: number, description: "Young's modulus, GPa", exclusiveMinimum: 0, maximum: 2000, default: 206.0}
      nu: {type: number, description: "Poisson's ratio, -", minimum: 0, exclusiveMaximum: 0.5, default: 0.3}
  mesh:
    type: object
    description: "gear-body meshes (bore radius and sector teeth are geometry keys)"
    additionalProperties: false
    default: {}
    properties:
      h_contact_mm: {type: number, description: "element size on the drive flanks and gauge fillets, mm", minimum: 0.01, maximum: 10, default: 0.125}
      h_coarse_mm: {type: number, description: "element size far from contact and gauges, mm", exclusiveMinimum: 0, maximum: 50, default: 2.0}
  contact:
    type: object
    description: "contact discretisation and friction"
    additionalProperties: false
    default: {}
    properties:
      friction_coef: {type: number, description: "Coulomb friction coefficient, -", minimum: 0, maximum: 1, default: 0.2}
      grid_ratio: {type: number, description: "contact-grid (pressure hat) spacing / h_contact, - (1 = one hat per P2 facet; finer hats oscillate)", minimum: 0.1, maximum: 4, default: 1.0}
      window_um: {type: number, description: "candidate contact points: initial gap below this, um (the solve stops if the approach exceeds 80 % of it)", exclusiveMinimum: 0, maximum: 5000, default: 800.0}
      tangent_rel_step: {type: number, description: "relative torque step of the tangent stiffness (central difference), -", exclusiveMinimum: 0, maximum: 0.2, default: 0.01}
  force_approach:
    type: object
    description: "force-approach law F(xi, delta) for the nonlinear dynamic mesh model"
    additionalProperties: false
    default: {}
    properties:
      max_factor: {type: number, description: "largest load as a multiple of the nominal torque, -", minimum: 3, maximum: 20, default: 3.0}
      n_loads: {type: integer, description: "load levels from 0 to the largest (inclusive), -", minimum: 3, maximum: 200, default: 25}
  gauges:
    type: object
    description: "strain gauges on gear a: hoop strain averaged over the grid on the loaded-side root fillet"
    additionalProperties: false
    default: {}
    properties:
      tangent_angle_deg: {type: number, description: "gauge centre: fillet point whose tangent makes this angle with the tooth centre line, deg (30 = ISO 6336-3 critical section; default 38.9 fitted to the measured 1017 microstrain at 150 N m with the whole-gear body, since the rig gauge position is not published)", minimum: 5, maximum: 85, default: 38.9}
      length_mm: {type: number, description: "gauge grid length along the root surface, mm", exclusiveMinimum: 0, maximum: 5, default: 1.0}
      count: {type: integer, description: "gauges on adjacent teeth, -", minimum: 1, maximum: 9, default: 3}
      measured_pp_microstrain: {type: number, description: "measured peak-to-peak at the nominal torque, 140 Hz (paper), microstrain", exclusiveMinimum: 0, default: 1017.0}
      published_fe_pp_microstrain: {type: number, description: "the paper's FE peak-to-peak, microstrain", exclusiveMinimum: 0, default: 1022.0}
  calibration:
    type: object
    description: "tip-relief calibration: v_max giving the target secant midrange stiffness at the nominal torque"
    additionalProperties: false
    default: {}
    properties:
      v_max_um:
        type: array
        description: "tip relief values swept, um"
        items: {type: number, minimum: 0, maximum: 500}
        minItems: 2
        default: [40, 60, 80, 100, 120, 140]
      target_k_midrange_MN_per_m: {type: ["number", "null"], description: "target secant midrange stiffness at the nominal torque, MN/m; null = no calibration (the workflow does not schedule it); the paper's 30.8 is the secant stiffness of its own 5-tooth sector model, relief gap included (README)", exclusiveMinimum: 0, default: null}
      positions_per_period: {type: integer, description: "roll positions per mesh period of the calibration runs, -", minimum: 8, maximum: 4096, default: 64}
  figures:
    type: object
    description: "figure-only settings"
    additionalProperties: false
    default: {}
    properties:
      pressure_phases: {type: array, description: "mesh phases of the contact-pressure figure, -", items: {type: number, minimum: 0, exclusiveMaximum: 1}, default: [0.0, 0.25, 0.5, 0.75]}
      dpi: {type: integer, description: "PNG resolution, dots per inch", minimum: 50, maximum: 600, default: 150}
