# Reproduction of the publication with its own inputs (README, "Reproducing the
# publication"; docs/published-model.md). Run it over the defaults of config.yaml:
#   snakemake --cores 2 --configfile configs/paper.yaml
# Everything goes to results/paper/ (the default's results/ files are not touched); the
# reproduction table is results/paper/reproduction.md. Keys not set here keep the
# defaults of config.yaml.
workflow:
  results_dir: results/paper
geometry:
  deviations: {source: none}         # the paper's gears are ideal (no tooth deviations, no band)
  sector_teeth: 5                    # the paper's "angular sector large enough to cover one meshing cycle"
  gear_a:
    relief: {shape: parabolic, v_max_um: 91.5, start_roll_angle_deg: null}  # 30.9 MN/m midrange; fem.calibration's v_max for 30.8 is 93.8 (reproduction.md shows both)
  gear_b:
    relief: {shape: parabolic, v_max_um: 91.5, start_roll_angle_deg: null}
fem:
  body: sector                       # free radial cuts, fixed at the hub: the paper's FE model
  torques_Nm: [150]                  # the published tables are at 150 N m only
  contact: {friction_coef: 0.2}
  calibration: {v_max_um: [80, 86, 88, 90, 91, 92, 93, 94, 96, 100], target_k_midrange_MN_per_m: 30.8}  # the published midrange at 150 N m
dynamics:
  mesh_model: paper                  # the published law: secant k with e = loaded TE
  cases: [paper]
  paper_preload: pair                # the published loading: M on each test gear
  mesh_damping_ratio: null           # the rig file's: 0.05 on the meshes, 0.001 elsewhere
  survey: {mesh_frequency_start_Hz: 1400, mesh_frequency_end_Hz: 9800, ramp_duration_s: 15, rtol: 1.0e-6}
  steady: {mesh_frequencies_Hz: [6533], rtol: 1.0e-3, transient_s: 1.0, record_s: 0.2}  # the paper's steady-state tolerance
  quasi_static_Hz: 140               # the low-speed run the paper's K_V is referred to
  modal:
    k_mesh_cases_N_per_m: [30800000.0]   # plus the FE table's min / midrange / max
analysis:
  poincare:                          # at the strongest survey peak
    mesh_model: paper
    include_peak: true
    mesh_frequencies_Hz: []
    mesh_damping_ratios: [0.001, 0.005, 0.015]
    initial_dte_um: [0.0]            # start at the equilibrium (1 x; 1000 x: report.reproduction)
  sensitivity:
    enabled: true
    mesh_model: paper
    cases: [paper]
    ramp_duration_s: 15.0            # the survey protocol
    mesh_damping_ratio: [0.005, 0.01, 0.015, 0.03, 0.05, 0.1]
    te_amplitude_scale: [1.0, 1.5, 2.0, 2.5, 3.0]
    torque_Nm: [25.0, 50.0, 75.0, 100.0, 125.0, 150.0]
report:
  reproduction:
    enabled: true                    # write results/paper/reproduction.md and its figures
    default_results_dir: results     # the default model's column (read when it has run)
    poincare_initial_multiple: 1000.0   # a Poincare map started at 1000 x the equilibrium displacement
    poincare_mesh_damping_ratio: 0.005
