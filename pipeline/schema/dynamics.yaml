type: object
description: "dynamics stage settings"
additionalProperties: false
default: {}
properties:
  # --- rig model and modal analysis (dynamics/rig.py, modal.py, campbell.py)
  rig_file:
    type: string
    description: "path of the lumped rig YAML (table-4 units: inertia kg m^2, base radius mm, torsional stiffness MN m/rad, mesh stiffness MN/m), relative to the repo root"
    default: "data/rig_table4.yaml"
  # --- time integration: surveys and steady runs (dynamics/runs.py, integrator.py)
  mesh_model:
    type: string
    description: "test-mesh law of the steady runs without a case in their name: linear (k_tangent(xi) and e(xi) = lste - F0/k_tangent at torque_Nm, the consistent reformulation), nonlinear (FE force-approach law F(xi, approach) over loads) or paper (the published law: k_secant(xi) with e(xi) = lste(xi), the FE deflection in the spring and in the excitation) (-)"
    enum: [linear, nonlinear, paper]
    default: linear
  preload:
    type: string
    description: "servo law locking the torque into the loop at the 4-5 slave shaft (-): torque = force-controlled, a constant torque pair replaces that shaft's elasticity, so the static test-mesh force is M / r_b exactly at every phase (docs/model.md, section 4.3); twist = position-controlled, a fixed imposed twist of that shaft (the static mesh force then follows the TE through the loop compliance, ~2.5 % with the FE tables). Default twist: it keeps the closed loop whose modes match the published ones, while torque frees the 5..11 branch (an extra ~100 Hz mode) and makes the test mesh alone accelerate it during a ramp"
    enum: [torque, twist, pair]
    default: twist
  paper_preload:
    type: string
    description: "preload of the paper mesh model's runs (-): pair (default) = the published loading, the torque M on each test gear with the loop closed (the mesh and the loop share M as parallel springs: with the paper law and the FE tables ~79 % of M passes through the test mesh with the default tables, the rest around the loop; the motor reacts nothing statically; docs/published-model.md); torque or twist as for dynamics.preload"
    enum: [torque, twist, pair]
    default: pair
  torque_Nm:
    type: number
    description: "torque locked into the loop by the servo, on the test gears (N m); test-mesh static force M / r_b"
    exclusiveMinimum: 0
    maximum: 500
    default: 150
  mesh_damping_ratio:
    type: [number, "null"]
    description: "test-mesh damping ratio, c = 2 zeta sqrt(k_mean m_eq), damper acting only in contact (-); null = the rig file's (0.05)"
    minimum: 0
    maximum: 1
    default: null
  te_amplitude_scale:
    type: number
    description: "factor on the fluctuation of the mesh excitation e(xi) about its mean, shape kept (-)"
    minimum: 0
    maximum: 20
    default: 1.0
  backlash_mm:
    type: [number, "null"]
    description: "total free play along the line of action (mm), half of it each side of the centred position; null = results/geometry/pair.json backlash_mm"
    minimum: 0
    maximum: 2
    default: null
  max_speed_rpm:
    type: number
    description: "highest shaft speed the rig allows (rpm); runs whose schedule exceeds it are refused"
    exclusiveMinimum: 0
    default: 18000
  cases:
    type: array
    description: "mesh models run as cases (-): one survey each, steady runs at steady.mesh_frequencies_Hz and quasi_static_Hz each, and the harmonic-balance curve for linear and paper; the paper case uses paper_preload"
    items: {type: string, enum: [linear, nonlinear, paper]}
    minItems: 1
    uniqueItems: true
    default: [linear, nonlinear, paper]
  quasi_static_Hz:
    type: number
    description: "mesh frequency of each case's quasi-static check run (Hz); the rig's reference measurement is at 140 Hz"
    exclusiveMinimum: 0
    maximum: 10000
    default: 140.0
  mesh_tables:
    type: object
    description: "mesh tables from outside the FE stage (another LTCA tool, a digitized curve) for the dynamics; null = the FE stage's results/fem tables (docs/mesh-tables.md)"
    additionalProperties: false
    default: {}
    properties:
      ltca:
        type: [string, "null"]
        description: "CSV replacing results/fem/ltca_{torque_Nm}Nm.csv for the linear and paper laws, taken as at torque_Nm (columns mesh_phase in [0, 1) over one mesh period, lste_um, k_secant_N_per_m and/or k_tangent_N_per_m; e0_um optional), relative to the repo root; null = the FE table"
        default: null
      force_approach:
        type: [string, "null"]
        description: "CSV replacing results/fem/force_approach.csv (columns mesh_phase, mesh_force_N, approach_um; loads from 0 N) for the nonlinear law and the preload sensitivity; null with ltca set = none (the nonlinear case is then refused)"
        default: null
  survey:
    type: object
    description: "speed-ramp vibration survey (mesh frequency linear in time)"
    additionalProperties: false
    default: {}
    properties:
      mesh_frequency_start_Hz:
        type: number
        description: "mesh frequency at the start of the ramp (Hz)"
        exclusiveMinimum: 0
        default: 1400
      mesh_frequency_end_Hz:
        type: number
        description: "mesh frequency at the end of the ramp (Hz)"
        exclusiveMinimum: 0
        default: 9800
      ramp_duration_s:
        type: number
        description: "duration of the ramp (s); the paper finds > 10 s changes little"
        exclusiveMinimum: 0
        maximum: 600
        default: 15
      settle_s:
        type: number
        description: "run-in at constant start frequency before the ramp, not recorded (s); 0 = start the ramp from rest in the mean static state with the ramp's inertia load (the ramp then starts without a load step)"
        minimum: 0
        maximum: 10
        default: 0.0
      rtol:
        type: number
        description: "relative tolerance of the adaptive integrator (-)"
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-6
      sample_rate_Hz:
        type: number
        description: "output sample rate of the time histories (Hz), as the rig's acquisition"
        minimum: 1000
        maximum: 10000000
        default: 100000
      kv_window_mesh_periods:
        type: integer
        description: "K_V window length (mesh periods of the rigid schedule)"
        minimum: 1
        maximum: 10000
        default: 10
  steady:
    type: object
    description: "constant-speed (endurance) runs, one Snakemake job per mesh frequency"
    additionalProperties: false
    default: {}
    properties:
      mesh_frequencies_Hz:
        type: array
        description: "mesh frequencies of the steady runs (Hz)"
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        default: [6533]
      rtol:
        type: number
        description: "relative tolerance of the adaptive integrator (-)"
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-3
      transient_s:
        type: number
        description: "simulated time discarded before recording (s); at 6533 and 140 Hz, ideal and grade-5 gears, K_V of the record moves by less than 2e-5 and its TE peak-to-peak by less than 0.001 um from 0.2 s to 4 s (twist servo and the paper's pair loading; with preload: torque the freed branch rings for seconds, docs/performance.md)"
        minimum: 0
        maximum: 100
        default: 0.2
      record_s:
        type: number
        description: "recorded time after the transient (s)"
        exclusiveMinimum: 0
        maximum: 100
        default: 0.2
      sample_rate_Hz:
        type: number
        description: "output sample rate of the recorded time history (Hz)"
        minimum: 1000
        maximum: 10000000
        default: 100000
  band:
    type: object
    description: "K_V of manufactured gears as a band over deviation realizations (the turn mesh tables of results/fem/turn/, written when geometry.deviations is not none): one steady run per realization and steady speed, the survey over fewer realizations"
    additionalProperties: false
    default: {}
    properties:
      survey_realizations:
        type: integer
        description: "realizations (the first ones) whose survey is run for the survey's K_V band; 0 = none (-)"
        minimum: 0
        maximum: 100
        default: 2
      record_turns:
        type: integer
        description: "least number of whole turns (hunting periods) a steady run over the turn records; record_s is lengthened to it where shorter (-)"
        minimum: 1
        maximum: 100
        default: 2
      transient_s:
        type: number
        description: "simulated time discarded before recording in a steady run over the turn (both its speeds; steady.transient_s is the ideal gears' own): at rtol 1e-6, 0.25 s, 1 s and 2 s give each grade-5 realization's K_V at 6533 Hz within 0.0001 (docs/performance.md) (s)"
        minimum: 0
        maximum: 100
        default: 0.25
      neighbour_grades:
        type: boolean
        description: "also run the endurance speed for the accuracy grades one finer and one coarser than the configured one (summary.md compares them; ISO 1328 source only) (-)"
        default: true
      neighbour_realizations:
        type: integer
        description: "realizations (the first ones) of each neighbouring grade; each costs a turn table of the FE stage (minutes of contact solves) and two steady runs (-)"
        minimum: 1
        maximum: 1000
        default: 5
      lower_percentile:
        type: number
        description: "lower edge of the K_V band, percentile of the realizations (%)"
        minimum: 0
        maximum: 50
        default: 5.0
      upper_percentile:
        type: number
        description: "upper edge of the K_V band, percentile of the realizations (%)"
        minimum: 50
        maximum: 100
        default: 95.0
      max_orders:
        type: integer
        description: "highest shaft order of the mesh force's order spectrum (orders/turn; the mesh frequency is order z) (-)"
        minimum: 1
        maximum: 10000
        default: 120
      gauge_teeth:
        type: array
        description: "teeth of gear a (0-based, in the order they enter the mesh, the turn tables' numbering) that carry a root strain gauge, as the FE stage's gauge columns 0, 1, 2; each gives its own gauge K_V (-)"
        items: {type: integer, minimum: 0}
        minItems: 1
        default: [0, 1, 2]
  periodic:
    type: object
    description: "steady-state K_V curve of the linear and paper models (those in cases) by harmonic balance (no time integration; permanent contact only) over the survey's mesh-frequency range"
    additionalProperties: false
    default: {}
    properties:
      resolution_Hz:
        type: number
        description: "mesh-frequency step of the curve (Hz)"
        minimum: 0.1
        maximum: 1000
        default: 5.0
      n_harmonics:
        type: integer
        description: "mesh harmonics kept in the periodic response (-); 50 moves K_V by < 3e-8 against 100 or 200 on the default FE table"
        minimum: 8
        maximum: 1000
        default: 50
  modal:
    type: object
    description: "undamped free-free modal analysis of the rig and its Campbell diagram"
    additionalProperties: false
    default: {}
    properties:
      k_mesh_cases_N_per_m:
        type: array
        description: "test-mesh stiffness cases (N/m) always analysed; the FE min/midrange/max per torque are added when use_fe_tables is true"
        items: {type: number, exclusiveMinimum: 0}
        minItems: 1
        default: [30800000.0]
      use_fe_tables:
        type: boolean
        description: "also analyse the min, midrange and max secant mesh stiffness of every results/fem/ltca_{torque}Nm.csv (-)"
        default: true
      fe_torques_Nm:
        type: [array, "null"]
        description: "torques (N m) whose FE tables results/fem/ltca_{torque}Nm.csv feed the modal cases when use_fe_tables is true; null = every torque of fem.torques_Nm"
        items: {type: number, exclusiveMinimum: 0}
        default: null
      sensitivity_threshold:
        type: number
        description: "a mode is flagged mesh-sensitive when d ln f / d ln k_mesh (= half its test-mesh strain-energy fraction) exceeds this (-)"
        minimum: 0
        maximum: 0.5
        default: 0.001
      campbell_orders:
        type: array
        description: "mesh-frequency orders drawn on the Campbell diagram (multiples of the mesh frequency, -)"
        items: {type: integer, minimum: 1, maximum: 10}
        minItems: 1
        default: [1, 2, 3]
      teeth:
        type: integer
        description: "teeth of gear 11 used to convert mesh frequency to its shaft speed when results/geometry/pair.json is not available (-)"
        minimum: 5
        maximum: 500
        default: 56
