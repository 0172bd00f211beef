# Gear test-rig workflow configuration. Every key, its unit, its range and its
# default are in pipeline/schema/<section>.yaml; omitted keys take the default.
workflow:
  results_dir: results               # every output and log; configs/paper.yaml: results/paper
geometry:
  module_mm: 2.54                    # 10 diametral pitch; with z = 56, 25 deg -> r_b = 64.46 mm
  pressure_angle_deg: 25.0
  face_width_mm: 3.0
  center_distance_mm: null           # null = zero-backlash centre distance of the shifts
  backlash_mm: 0.075                 # normal backlash along the line of action
  sector_teeth: 5                    # only with fem.body: sector
  bore_radius_mm: 45.0
  gear_a:                            # element 11 (drives; fixed at its bore in the FE)
    teeth: 56
    profile_shift_coef: 0.0
    addendum_coef: 1.0
    dedendum_coef: 1.25
    cutter_tip_radius_coef: 0.3
    relief: {shape: parabolic, v_max_um: 30.0, start_roll_angle_deg: null}  # null = pitch point; 30 = least loaded TE at 150 N m (docs/choices.md)
  gear_b:                            # element 12
    teeth: 56
    profile_shift_coef: 0.0
    addendum_coef: 1.0
    dedendum_coef: 1.25
    cutter_tip_radius_coef: 0.3
    relief: {shape: parabolic, v_max_um: 30.0, start_roll_angle_deg: null}
  figure: {relief_magnification: 20.0}
  deviations:                        # tooth deviations of both gears (docs/model.md 2.1)
    source: iso1328                  # none (ideal gears) | iso1328 (draws within the class) | table (measured)
    accuracy_grade: 5                # ISO 1328-1:2013 flank tolerance class (aerospace test gears: 4-5)
    realizations: 20                 # one turn table and one steady run each
    seed: 1
    table: {gear_a_csv: null, gear_b_csv: null}   # measured tables, with source: table
fem:
  torques_Nm: [150, 500, 1000]       # one ltca_{torque}Nm.csv each
  nominal_torque_Nm: 150             # calibration target torque; force-approach up to 3x this
  body: whole                        # whole gear; sector = the paper's free-cut sector (docs/choices.md)
  positions_per_period: 64
  position_chunks: 1                 # > 1 splits each torque's positions into independent jobs
  analysis: plane_strain             # or plane_stress, generalized_plane_strain (thickness = face width)
  mesh: {h_contact_mm: 0.125, h_coarse_mm: 2.0}
  contact: {friction_coef: 0.2}
  gauges: {tangent_angle_deg: 38.9, length_mm: 1.0, count: 3}   # loaded-side fillet; position fitted to 1017 ue (docs/choices.md)
  calibration: {v_max_um: [40, 60, 80, 100, 120, 140], target_k_midrange_MN_per_m: null}  # null = off; 30.8 = paper's sector model (docs/choices.md)
dynamics:
  rig_file: data/rig_table4.yaml     # lumped 17-DOF rig (paper's table 4)
  torque_Nm: 150                     # torque locked into the loop by the servo
  preload: twist                     # servo: twist (closed loop, the paper's modes) | torque (docs/model.md)
  mesh_model: linear                 # law of the steady runs without a case name
  cases: [linear, nonlinear, paper]  # per law: survey, steady runs (+ harmonic balance: linear, paper)
  paper_preload: pair                # the published loading: M on each test gear (docs/published-model.md)
  mesh_tables: {ltca: null, force_approach: null}   # null = the FE stage's tables
  mesh_damping_ratio: null           # null = the rig file's 0.05
  survey: {mesh_frequency_start_Hz: 1400, mesh_frequency_end_Hz: 9800, ramp_duration_s: 15, rtol: 1.0e-6}
  steady: {mesh_frequencies_Hz: [6533], rtol: 1.0e-6, transient_s: 0.2, record_s: 0.2}  # 1e-3 (paper): TE p-p off by ~0.7 um; K_V settled after 0.1 s
  periodic: {resolution_Hz: 5.0, n_harmonics: 50}    # steady-state K_V curve by harmonic balance (linear and paper laws)
  band: {survey_realizations: 2, record_turns: 2, transient_s: 0.25, neighbour_grades: true, neighbour_realizations: 5, lower_percentile: 5.0, upper_percentile: 95.0, max_orders: 120, gauge_teeth: [0, 1, 2]}   # K_V band over deviation realizations (geometry.deviations)
  modal:
    k_mesh_cases_N_per_m: [30800000.0]   # plus FE min/midrange/max per torque
    use_fe_tables: true
analysis:
  iso6336: {accuracy_grade: 5, running_in_um: 0.0, grade_differs_from_deviations: false}   # ISO 6336-1 Method B K_V overlay; its grade (ISO 1328-1:1995) is geometry.deviations.accuracy_grade's (2013) unless it differs on purpose
  frf: {resolution_Hz: 10.0, f_min_Hz: 1400.0, f_max_Hz: 9800.0, max_model_order: 30}
  poincare:                          # each (frequency, damping, initial TE) map is its own job
    include_peak: true               # + the strongest peak of kv_linear.csv, found automatically
    mesh_frequencies_Hz: [6533.0]
    mesh_damping_ratios: [0.01, 0.05]
    initial_dte_um: [0.0, 20.0]
    transient_s: 1.0                 # discarded before each map's record
  sensitivity:                       # each value is its own survey job
    ramp_duration_s: 5.0             # shorter than the 15 s survey (paper: > 10 s changes little)
    cases: [linear, paper]           # mesh models whose sensitivity surveys run
    mesh_damping_ratio: [0.005, 0.01, 0.015, 0.03, 0.05]
    te_amplitude_scale: [1.0, 1.5, 2.0, 2.5, 3.0]
    torque_Nm: [50.0, 100.0, 150.0]
  gauges:                            # user gauge records (CSV: time_s + one column per gauge, 100 kHz)
    measured_speed_csv: null         # null = compare with the published 1017 microstrain / K_V 1.36
    measured_reference_csv: null     # the 140 Hz quasi-static reference record (set both or neither)
    min_full_turns: 3                # records with fewer full gear turns are refused
    turn_marks: signal               # once-per-turn marks from the passages (follows speed drift)
  unknowns:                          # inputs not published: a range each (docs/unknowns.md; snakemake unknowns)
    - {key: geometry.gear_a.relief.v_max_um, distribution: uniform, low: 10.0, high: 50.0, source: "typical tip relief for a 2.54 mm module (10-40 um) widened to 50; default 30 = least loaded TE"}
    - {key: geometry.gear_b.relief.v_max_um, distribution: uniform, low: 10.0, high: 50.0, source: "as gear a: the two reliefs need not be equal"}
    - {key: dynamics.mesh_damping_ratio, distribution: uniform, low: 0.03, high: 0.1, nominal: 0.05, source: "0.05-0.1 in the literature the paper cites, widened down to 0.03; null in the config = the rig file's 0.05"}
    - {key: geometry.backlash_mm, distribution: uniform, low: 0.05, high: 0.1, source: "usual 0.05-0.10 mm for this size"}
    - {key: geometry.bore_radius_mm, distribution: uniform, low: 35.0, high: 55.0, source: "not published; rim of 1.2 to 2.8 modules under the root for the 45 mm default"}
    - {key: fem.gauges.tangent_angle_deg, distribution: uniform, low: 36.0, high: 42.0, source: "gauge position not published; 38.9 deg fits 1017 microstrain, +-3 deg is about +-0.3 mm along the fillet"}
    - {key: geometry.deviations.accuracy_grade, distribution: uniform, low: 4, high: 6, source: "ISO 1328-1 class of the test gears not published; aerospace test gears are made to 4-5, 6 the next coarser"}
  uncertainty:                       # 4 x 8 Morris + 32 training + 8 held-out runs, 26 FE bodies (docs/unknowns.md)
    morris_trajectories: 4
    train_points: 32
    train_points_per_body: 4           # 8 FE bodies (bore and gauge angle) for the 32
    holdout_points: 8
    deviation_realizations: 3          # manufactured pairs per point (kv_mesh_dev_{f}Hz: their mean)
    base: {fem.positions_per_period: 16, fem.mesh.h_contact_mm: 0.25, dynamics.periodic.resolution_Hz: 20.0, dynamics.periodic.n_harmonics: 40, dynamics.steady.transient_s: 0.5}   # the study runs' settings (error: docs/unknowns.md)
  measurements:                      # identification: a fit to these (docs/unknowns.md)
    - {output: gauge_pp_microstrain, value: 1017.0, sd: 30.0, source: "static gauge peak-to-peak at 140 Hz, 150 N m (paper); sd: ~3 % reading and gauge-factor uncertainty"}
    - {output: kv_gauge_6533Hz, value: 1.36, sd: 0.05, source: "K_V from the gauges at 6533 Hz (paper); sd: spread between passages"}
report:
  published_file: data/published_results.yaml
  reproduction:                      # the publication reproduced (configs/paper.yaml switches it on)
    enabled: false
    default_results_dir: results     # the default model's column, when that workflow has run
    default_case: linear
    poincare_initial_multiple: 1000.0  # a Poincare map started at 1000 x the equilibrium
    poincare_mesh_damping_ratio: 0.005
    resonance_mesh_damping_ratio: 0.01
    damping_band_max_Hz: 3733.0      # the damping study's main peaks: survey start to this
    damping_change_from_to: [0.015, 0.03]
sweeps:                              # design of experiments: one job per point (docs/sweeps.md)
  max_points: 1000                   # larger sweeps are refused before planning (~30 ms a point)
  designs: []                        # [] = no sweep; example (relief x torque, coarse FE):
  # - name: relief_x_torque
  #   grid:                          # full factorial over dotted config keys ('*' = both gears)
  #     geometry.gear_*.relief.v_max_um: [70, 90, 110]
  #     fem.torques_Nm: [[150], [300]]
  #   base: {fem.positions_per_period: 16, fem.mesh.h_contact_mm: 0.25}
  #   dynamics: false                # true: + steady runs, K_V_{f}Hz columns
