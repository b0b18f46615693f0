# pliant calibration (docs/formats.md): planned Eq. 1 cost -> measured volume loss
format: pliant.calibration
version: 1
scenario:
  name: calib_tiny
  variant: ""
  sha256: 85457b5921342119eca62119502373f3bf7dab7a88d271d238750a2a8f0f8ee8
unit: m^3
method: totals_least_squares
scale: 2.3761149066907084e-06
material_scales: {}
validator_settings:
  angular_speed: "0.0"
  damping: "0.01"
  density: "0.0"
  divergence_distance: "1.0"
  divergence_speed: "20.0"
  friction: "0.5"
  gravity: "0.0"
  implicit: "false"
  margin: "0.25"
  max_sim_time: "3600.0"
  max_tets: "200000"
  poisson_ratio: "0.3"
  settle_speed: "0.001"
  settle_time: "0.5"
  speed: "0.05"
  substeps: "4"
  time_step: "0.001"
  world: "fem"
  young_modulus: "50000.0"
holdout_fraction: 0.5
samples: {total: 6, train: 3, heldout: 3, excluded: 0}
split:
  train: [t1, t3, t5]
  heldout: [t2, t4, t6]
fits:
  ratio_mean: {bogus: 1, available: true, scale: 2.6252775250892465e-06, r2: 0.78013606033180405, train: 3, pairs: 20, heldout: 3, heldout_zero_measured: 0, heldout_mean_rel_error: 0.34047175763091436, heldout_max_rel_error: 0.78022192142924918}
  totals_least_squares: {available: true, scale: 2.3761149066907084e-06, r2: 0.86008120070393657, train: 3, pairs: 0, heldout: 3, heldout_zero_measured: 0, heldout_mean_rel_error: 0.27652155078594087, heldout_max_rel_error: 0.61126273481574656}
  per_material: {available: true, material_scales: {foam: 2.376114906690708e-06}, r2: 0.86008120070393657, train: 3, heldout: 3, heldout_zero_measured: 0, heldout_mean_rel_error: 0.27652155078594082, heldout_max_rel_error: 0.61126273481574622}
excluded:
  []
