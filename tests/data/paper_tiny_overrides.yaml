# The reproduction (configs/paper.yaml) reduced for CI, given after it: a short survey
# around the strongest peak, short steady and Poincare runs, two calibration points and
# fewer study values (the coarse FE of tiny_overrides.yaml stays: paper.yaml leaves it).
# Each study keeps the values its rows compare: the damping change (0.015 to 0.03, the
# resonances read at 0.015 instead of 0.01), a TE scale and a torque beside the baseline,
# one Poincare map at the peak besides the one started at 1000 x the equilibrium (both
# at damping 0.005).
fem:
  calibration: {v_max_um: [80, 100]}
dynamics:
  survey: {mesh_frequency_start_Hz: 2300, mesh_frequency_end_Hz: 3000, ramp_duration_s: 0.3}
  steady: {transient_s: 0.05, record_s: 0.02}
  periodic: {resolution_Hz: 50}
analysis:
  poincare: {transient_s: 0.05, record_s: 0.02, mesh_damping_ratios: [0.005]}
  sensitivity:
    ramp_duration_s: 0.3
    mesh_damping_ratio: [0.015, 0.03]
    te_amplitude_scale: [1.0, 3.0]
    torque_Nm: [50.0, 150.0]
report:
  reproduction:
    damping_band_max_Hz: 3000.0
    resonance_mesh_damping_ratio: 0.015
