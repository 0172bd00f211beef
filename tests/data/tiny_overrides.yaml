# Overrides of config.yaml that make the whole workflow run in a couple of minutes:
# coarse FE mesh, few roll positions and loads, short surveys and steady runs.
geometry:
  deviations: {realizations: 2}
fem:
  torques_Nm: [150]
  positions_per_period: 16
  mesh: {h_contact_mm: 0.25, h_coarse_mm: 3.0}
  force_approach: {n_loads: 5}
  calibration: {v_max_um: [60, 100], positions_per_period: 8}
dynamics:
  survey: {mesh_frequency_start_Hz: 5000, mesh_frequency_end_Hz: 7000, ramp_duration_s: 0.2}
  steady: {transient_s: 0.05, record_s: 0.02}
  periodic: {resolution_Hz: 50}
  band: {survey_realizations: 1, neighbour_grades: false, transient_s: 0.05}
analysis:
  poincare: {mesh_damping_ratios: [0.05], initial_dte_um: [0.0]}
  sensitivity:
    ramp_duration_s: 0.1
    mesh_damping_ratio: [0.03, 0.05]
    te_amplitude_scale: [1.0, 2.0]
    torque_Nm: [150.0]
