type: object
description: "analysis stage settings (report/): K_V, FRF and stabilization, Poincare maps, waterfall, sensitivity, gauges, ISO 6336 overlay"
additionalProperties: false
default: {}
properties:
  kv_window_periods:
    type: integer
    description: "mesh periods per window when K_V is evaluated on a steady-state run (-)"
    default: 20
    minimum: 1
    maximum: 10000
  steady_skip_fraction:
    type: number
    description: "fraction of a steady-state record discarded as transient before K_V (-)"
    default: 0.0
    minimum: 0.0
    maximum: 0.9
  contact_loss_merge_Hz:
    type: number
    description: "contact-loss intervals closer than this in mesh frequency are drawn as one band (Hz)"
    default: 20.0
    minimum: 0.0
  iso6336:
    type: object
    description: "inputs of the ISO 6336-1 Method B K_V overlay (standards/iso6336.py)"
    additionalProperties: false
    default: {}
    properties:
      accuracy_grade:
        type: integer
        description: "ISO 1328-1:1995 accuracy grade of the test gears, whose single pitch and profile form deviations Method B takes (-); with geometry.deviations.source iso1328 it must equal geometry.deviations.accuracy_grade (the 2013 edition's class of the same gears) unless grade_differs_from_deviations is true (docs/model.md, 2.1)"
        default: 5
        minimum: 1
        maximum: 12
      grade_differs_from_deviations:
        type: boolean
        description: "true: accuracy_grade may differ from geometry.deviations.accuracy_grade on purpose (e.g. the ISO overlay of another grade beside the same drawn deviations); false: a config whose two grades differ is refused before any job (-)"
        default: false
      running_in_um:
        type: number
        description: "running-in allowance y_p = y_f subtracted from the pitch and profile deviations (um); 0 = not run in"
        default: 0.0
        minimum: 0.0
  frf:
    type: object
    description: "FRF of the dynamic TE against the TE excitation (H1, Welch) and LSCF pole identification"
    additionalProperties: false
    default: {}
    properties:
      resolution_Hz:
        type: number
        description: "frequency resolution of the Welch segments (Hz); nperseg = fs / resolution"
        default: 10.0
        exclusiveMinimum: 0.0
      f_min_Hz:
        type: number
        description: "lower end of the identification band (Hz); below the survey start the excitation has no energy"
        default: 1400.0
        minimum: 0.0
      f_max_Hz:
        type: number
        description: "upper end of the identification band and of the FRF figure (Hz)"
        default: 9800.0
        exclusiveMinimum: 0.0
      max_model_order:
        type: integer
        description: "highest LSCF polynomial order / 2 (poles are identified for orders 2, 4, ..., 2 x this)"
        default: 30
        minimum: 2
        maximum: 200
      stability_frequency_tol:
        type: number
        description: "relative frequency change to the previous order below which a pole is frequency-stable (-)"
        default: 0.01
        exclusiveMinimum: 0.0
        maximum: 0.5
      stability_damping_tol:
        type: number
        description: "relative damping change to the previous order below which a pole is stable (-)"
        default: 0.05
        exclusiveMinimum: 0.0
        maximum: 1.0
      backend:
        type: string
        description: "LSCF implementation: sdypy (sdypy-EMA), own (report.frf.lscf_poles) or auto (sdypy-EMA when installed)"
        enum: [auto, sdypy, own]
        default: auto
      min_stable_fraction:
        type: number
        description: "a stable-pole cluster is reported as a mode when stable in at least this fraction of the orders (-)"
        default: 0.3
        minimum: 0.0
        maximum: 1.0
  poincare:
    type: object
    description: "Poincare maps of steady-state runs: (TE, TE rate) once per mesh period after the transient"
    additionalProperties: false
    default: {}
    properties:
      mesh_model:
        type: string
        description: "mesh model of the Poincare steady-state runs (paper: with dynamics.paper_preload)"
        enum: [linear, nonlinear, paper]
        default: linear
      rtol:
        type: number
        description: "relative tolerance of the Poincare steady runs (-); tighter than the 1e-3 of dynamics.steady, which is enough for K_V but blurs a Poincare section with integration noise (about 0.5 um of TE at 1e-3, 0.01 um at 1e-6)"
        default: 1.0e-6
        exclusiveMinimum: 0.0
        maximum: 0.1
      transient_s:
        type: [number, "null"]
        description: "transient discarded before the Poincare record (s); null = dynamics.steady.transient_s (a map near a lightly damped resonance needs longer than the steady runs' K_V)"
        default: 1.0
        exclusiveMinimum: 0.0
      record_s:
        type: [number, "null"]
        description: "recorded duration of the Poincare runs (s); null = dynamics.steady.record_s"
        default: null
        exclusiveMinimum: 0.0
      samples_per_period:
        type: integer
        description: "output samples per mesh period of the Poincare runs (the sample rate is this x the mesh frequency, so the once-per-period samples fall on the grid) (-)"
        default: 32
        minimum: 4
        maximum: 1000
      include_peak:
        type: boolean
        description: "also map the mesh frequency of the strongest peak of the survey of mesh_model (kv_{mesh_model}.csv, found automatically)"
        default: true
      mesh_frequencies_Hz:
        type: array
        description: "further mesh frequencies to map (Hz)"
        items: {type: number, exclusiveMinimum: 0.0}
        default: [6533.0]
      mesh_damping_ratios:
        type: array
        description: "test-mesh damping ratios of the maps (-)"
        items: {type: number, minimum: 0.0, maximum: 1.0}
        minItems: 1
        default: [0.01, 0.05]
      initial_dte_um:
        type: array
        description: "initial displacements of the maps: dynamic TE offset at t = 0 from the static solution (um)"
        items: {type: number}
        minItems: 1
        default: [0.0, 20.0]
      peak_search_min_Hz:
        type: number
        description: "the automatic peak is searched above this mesh frequency (Hz)"
        default: 0.0
        minimum: 0.0
      peak_search_max_Hz:
        type: number
        description: "the automatic peak is searched below this mesh frequency (Hz)"
        default: 1.0e+9
        exclusiveMinimum: 0.0
      skip_fraction:
        type: number
        description: "fraction of each steady record discarded before sampling (on top of the integrator's own transient skip) (-)"
        default: 0.0
        minimum: 0.0
        maximum: 0.9
      distinct_tol:
        type: number
        description: "points closer than this fraction of the cloud's spread count as one (-)"
        default: 0.001
        exclusiveMinimum: 0.0
  waterfall:
    type: object
    description: "waterfall (STFT) of the test gears' angular acceleration over the survey"
    additionalProperties: false
    default: {}
    properties:
      window_s:
        type: number
        description: "STFT window length (s); 50 % overlap"
        default: 0.01
        exclusiveMinimum: 0.0
      max_frequency_Hz:
        type: number
        description: "upper frequency of the waterfall (Hz)"
        default: 22000.0
        exclusiveMinimum: 0.0
      orders:
        type: array
        description: "mesh orders drawn on the waterfall (-)"
        items: {type: integer, minimum: 1}
        default: [1, 2]
  sensitivity:
    type: object
    description: "survey sensitivity studies; each value is its own Snakemake job (python -m dynamics survey with one dynamics key overridden)"
    additionalProperties: false
    default: {}
    properties:
      enabled:
        type: boolean
        description: "run the sensitivity studies in the default workflow"
        default: true
      mesh_model:
        type: string
        description: "mesh model of the sensitivity figures (its surveys always run)"
        enum: [linear, nonlinear, paper]
        default: linear
      cases:
        type: array
        description: "mesh models whose sensitivity surveys run (one 5 s ramp per value and case) for the case comparison of the summary (-)"
        items: {type: string, enum: [linear, nonlinear, paper]}
        uniqueItems: true
        default: [linear, paper]
      ramp_duration_s:
        type: number
        description: "survey ramp duration of the sensitivity runs (s); shorter than the 15 s of the main survey to keep the workflow within budget (the paper: ramps > 10 s change results negligibly, so 5 s slightly smears the peaks; set 15 for the paper's protocol)"
        default: 5.0
        exclusiveMinimum: 0.0
      mesh_damping_ratio:
        type: array
        description: "test-mesh damping ratios (-)"
        items: {type: number, minimum: 0.0, maximum: 1.0}
        default: [0.005, 0.01, 0.015, 0.03, 0.05]
      te_amplitude_scale:
        type: array
        description: "scale of the TE excitation amplitude, shape kept (-)"
        items: {type: number, exclusiveMinimum: 0.0}
        default: [1.0, 1.5, 2.0, 2.5, 3.0]
      torque_Nm:
        type: array
        description: "preload (loop) torques (N m)"
        items: {type: number, exclusiveMinimum: 0.0}
        default: [50.0, 100.0, 150.0]
  gauges:
    type: object
    description: "predicted versus measured root strain-gauge signals"
    additionalProperties: false
    default: {}
    properties:
      torque_Nm:
        type: number
        description: "torque of the FE gauge table compared (N m)"
        default: 150.0
        exclusiveMinimum: 0.0
      gauge_column:
        type: [string, "null"]
        description: "FE gauge column to compare (null: the first gauge_* column)"
        default: null
      steady_skip_fraction:
        type: number
        description: "fraction of the steady record discarded before the dynamic gauge signal is built (-)"
        default: 0.0
        minimum: 0.0
        maximum: 0.9
      published_pp_microstrain:
        type: number
        description: "measured gauge peak-to-peak at 150 N m, 140 Hz, used when no user file is given (microstrain)"
        default: 1017.0
        exclusiveMinimum: 0.0
      published_kv:
        type: number
        description: "measured K_V at 6533 Hz, used when no user file is given (-)"
        default: 1.36
        exclusiveMinimum: 0.0
      measured_speed_csv:
        type: [string, "null"]
        description: "user gauge record at speed: CSV with time_s and one column per gauge (microstrain), 100 kHz; null = use the published values"
        default: null
      measured_reference_csv:
        type: [string, "null"]
        description: "user gauge record at the quasi-static reference (140 Hz mesh frequency), same format; set both records or neither"
        default: null
      measured_mesh_frequency_Hz:
        type: number
        description: "mesh frequency of the at-speed user record (Hz); a '# mesh_frequency_Hz: X' line at the top of the file takes precedence"
        default: 6533.3
        exclusiveMinimum: 0.0
      reference_mesh_frequency_Hz:
        type: number
        description: "mesh frequency of the reference user record (Hz); a '# mesh_frequency_Hz: X' line at the top of the file takes precedence"
        default: 140.0
        exclusiveMinimum: 0.0
      measured_sample_rate_Hz:
        type: number
        description: "expected sample rate of user records (Hz); other rates are refused"
        default: 100000.0
        exclusiveMinimum: 0.0
      min_full_turns:
        type: integer
        description: "fewest full gear turns a user record must hold; a shorter record is refused, naming the file and its count (-)"
        default: 3
        minimum: 2
        maximum: 100000
      turn_marks:
        type: string
        description: "how user records are cut into gear turns: 'signal' (once-per-turn marks from each gauge's own passages, follows a drifting speed) or 'constant_speed' (turns of n_teeth / mesh frequency)"
        default: signal
        enum: [signal, constant_speed]
      points_per_mesh_period:
        type: integer
        description: "angle bins per mesh period of the common angle grid the passages are averaged on (-)"
        default: 128
        minimum: 8
        maximum: 2048
      smoothing_bins:
        type: number
        description: "standard deviation of the Gaussian kernel over the angle bins that smooths the average (bins); sets the angular resolution against the noise left"
        default: 0.5
        minimum: 0.0
        maximum: 64.0
      bootstrap_samples:
        type: integer
        description: "bootstrap replicates over turns for the confidence intervals (-)"
        default: 1000
        minimum: 100
        maximum: 100000
      bootstrap_seed:
        type: integer
        description: "seed of the bootstrap resampling (same seed, same intervals) (-)"
        default: 0
        minimum: 0
      confidence_level:
        type: number
        description: "confidence level of the intervals on the measured peak-to-peak and K_V (-)"
        default: 0.95
        exclusiveMinimum: 0.5
        exclusiveMaximum: 1.0
  unknowns:
    type: array
    description: "inputs the paper does not publish, each a numeric config key with a distribution in the key's units and the source of its range (the unknowns study: snakemake unknowns, docs/unknowns.md), -"
    minItems: 1
    maxItems: 12
    default:
      - {key: geometry.gear_a.relief.v_max_um, distribution: uniform, low: 10.0, high: 50.0, source: "typical tip relief for a 2.54 mm module (10-40 um) widened to 50; default 30 = least loaded TE"}
      - {key: geometry.gear_b.relief.v_max_um, distribution: uniform, low: 10.0, high: 50.0, source: "as gear a: the two reliefs need not be equal"}
      - {key: dynamics.mesh_damping_ratio, distribution: uniform, low: 0.03, high: 0.1, nominal: 0.05, source: "0.05-0.1 in the literature the paper cites, widened down to 0.03; null in the config = the rig file's 0.05"}
      - {key: geometry.backlash_mm, distribution: uniform, low: 0.05, high: 0.1, source: "usual 0.05-0.10 mm for this size"}
      - {key: geometry.bore_radius_mm, distribution: uniform, low: 35.0, high: 55.0, source: "not published; rim of 1.2 to 2.8 modules under the root for the 45 mm default"}
      - {key: fem.gauges.tangent_angle_deg, distribution: uniform, low: 36.0, high: 42.0, source: "gauge position not published; 38.9 deg fits 1017 microstrain, +-3 deg is about +-0.3 mm along the fillet"}
      - {key: geometry.deviations.accuracy_grade, distribution: uniform, low: 4, high: 6, source: "ISO 1328-1 class of the test gears not published; aerospace test gears are made to 4-5, 6 the next coarser"}
    items:
      type: object
      description: "one unknown: a dotted config key and its distribution"
      additionalProperties: false
      required: [key, distribution, source]
      properties:
        key: {type: string, description: "dotted config key of a number (geometry, fem or dynamics section), -", pattern: "^(geometry|fem|dynamics)(\\.[A-Za-z0-9_]+)+$"}
        distribution: {type: string, enum: [uniform, normal], description: "uniform (low, high) or normal (mean, sd; sampled over +-3.09 sd), -"}
        low: {type: number, description: "lower bound of a uniform unknown, in the key's unit"}
        high: {type: number, description: "upper bound of a uniform unknown, in the key's unit"}
        mean: {type: number, description: "mean of a normal unknown, in the key's unit"}
        sd: {type: number, description: "standard deviation of a normal unknown, in the key's unit", exclusiveMinimum: 0}
        source: {type: string, description: "one line: where the range comes from, -", minLength: 1}
        nominal: {type: number, description: "the value the workflow runs with, in the key's unit, where the key itself is null (mesh damping: the rig file's); default: the key's config value"}
  uncertainty:
    type: object
    description: "size of the unknowns study: Morris screening and surrogate training on model runs, Sobol indices and identification on the surrogate"
    additionalProperties: false
    default: {}
    properties:
      seed: {type: integer, description: "seed of the sample designs, the Sobol sample and the sampler, -", minimum: 0, default: 1}
      morris_trajectories: {type: integer, description: "Morris trajectories (each is number of unknowns + 1 model runs), -", minimum: 2, maximum: 100, default: 4}
      morris_levels: {type: integer, description: "levels of the Morris grid (even), -", minimum: 2, maximum: 20, default: 4}
      train_points: {type: integer, description: "model runs (a scrambled Halton sequence) added to the Morris runs to train the surrogate, -", minimum: 0, maximum: 1000, default: 32}
      train_points_per_body: {type: integer, description: "training runs that share one FE body (the values of the unknowns that change the mesh or the condensation: bore, gauge angle, FE settings), drawn as a Latin hypercube of their own; 1 = every training run its own body, -", minimum: 1, maximum: 100, default: 4}
      holdout_points: {type: integer, description: "model runs (a second Halton sequence) that validate the surrogate (never trained on), -", minimum: 2, maximum: 1000, default: 8}
      base:
        type: object
        description: "dotted-key overrides of every study point before the unknowns (FE and dynamics settings of the study runs); the FE runs at dynamics.torque_Nm only"
        propertyNames: {pattern: "^(geometry|fem|dynamics)(\\.[A-Za-z0-9_]+)+$"}
        default: {fem.positions_per_period: 16, fem.mesh.h_contact_mm: 0.25, dynamics.periodic.resolution_Hz: 20.0, dynamics.periodic.n_harmonics: 40, dynamics.steady.transient_s: 0.5}
      deviation_realizations: {type: integer, description: "realizations of the tooth deviations (geometry.deviations, 1 .. n, the same random numbers at every point and grade) each study point runs on the manufactured pair: its kv_mesh_dev_{f}Hz outputs are their mean; 0 = the ideal pair only, -", minimum: 0, maximum: 50, default: 3}
      max_relative_rmse: {type: number, description: "the surrogate passes its held-out validation for an output when its RMSE there is at most this fraction of the held-out runs' spread (standard deviation); Sobol indices and identification are reported only for outputs that pass, -", exclusiveMinimum: 0, maximum: 1, default: 0.3}
      modes: {type: array, description: "mode numbers (1-based) whose natural frequency at the FE midrange stiffness is an output (the mesh-sensitive ones), -", items: {type: integer, minimum: 1, maximum: 17}, default: [5, 8, 9, 13]}
      sobol_samples: {type: integer, description: "base sample N of the Sobol indices on the surrogate (N (2k + 2) evaluations), -", minimum: 64, maximum: 65536, default: 1024}
      influential_fraction: {type: number, description: "an unknown enters the Sobol analysis when its Morris mu* reaches this fraction of the largest for some output; the others stay at their config values, -", minimum: 0, maximum: 1, default: 0.05}
      interval_level: {type: number, description: "level of the intervals on the identified unknowns and of the prediction bands, -", exclusiveMinimum: 0.5, exclusiveMaximum: 1, default: 0.9}
      walkers: {type: integer, description: "emcee walkers of the identification, -", minimum: 8, maximum: 1000, default: 32}
      steps: {type: integer, description: "emcee steps per walker (the first third is discarded as burn-in), -", minimum: 100, maximum: 100000, default: 3000}
  measurements:
    type: array
    description: "measured scalars the unknowns are identified from (one per output), each with its standard uncertainty, -; [] = sensitivity only"
    maxItems: 50
    default:
      - {output: gauge_pp_microstrain, value: 1017.0, sd: 30.0, source: "static gauge peak-to-peak at 140 Hz, 150 N m (paper); sd: ~3 % reading and gauge-factor uncertainty"}
      - {output: kv_gauge_6533Hz, value: 1.36, sd: 0.05, source: "K_V from the gauges at 6533 Hz (paper); sd: spread between passages"}
    items:
      type: object
      description: "one measured scalar"
      additionalProperties: false
      required: [output, value, sd, source]
      properties:
        output: {type: string, description: "study output it measures: gauge_pp_microstrain, kv_mesh_{f}Hz, kv_gauge_{f}Hz (f a dynamics.steady frequency), peak_kv, peak_frequency_Hz, mode_{n}_Hz, -", pattern: "^[A-Za-z0-9_.]+$"}
        value: {type: number, description: "measured value, in the output's unit"}
        sd: {type: number, description: "standard uncertainty of the measurement, in the output's unit", exclusiveMinimum: 0}
        source: {type: string, description: "one line: where the number and its uncertainty come from, -", minLength: 1}
