# resolved configuration of configs/landgraf2021_physics.yaml
experiment: landgraf2021_physics
seed: 0
threads: 0
data:
  train: data/landgraf2021/Series_D/measurements_iso_cubes.csv
  test: null
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split:
  kind: repeated_random
  train_size: 300
  train_fraction: 0.7
  test_size: 300
  repeats: 10
  folds: 5
  shuffle: true
calibration:
  model: [mcpc]
  robot: ur10
  base_link: base_link
  tip_link: tool0
  tool_point: [0.0, 0.0, 131.0]
  max_nominal_error: 50.0
  terms: []
  selection: {candidates: [{kind: compliance, joints: [2, 3, 4, 5, 6], orders: [1, 2], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}, {kind: gravity_shape, joints: [2, 3, 4], orders: [1, 2], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}, {kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}], prior_weights: [0.0, 0.0001], folds: 5, min_gain: 0.01}
  loss: none
  solver: dense_normal_cholesky
  trust_region: dogleg
  max_iterations: 200
  function_tolerance: 1e-14
  gradient_tolerance: 1e-14
  parameter_tolerance: 1e-12
  solver_threads: 1
  covariance: true
  zero_column_tolerance: 1e-10
  rank_tolerance: 0.0001
  fix: []
  prior: {weight: 0.0}
  orientation: false
  orientation_weight: 100.0
  weighting: none
residuals:
  source: calibration
diffusion:
  enabled: true
  membership: normal
  skew: mtd
  mu: [0.99]
  samples: -1
  weights: true
  printed_eq7: false
  plateau_fraction: 0.5
learners:
  - {name: xgboost, features: [q]}
  - {name: gpr, features: [q], hyper_prior_sd: 1.0}
tuning:
  method: none
  per_axis: false
  inner_folds: 5
  learners: []
  grid: {}
  space: []
  algorithm: GN_DIRECT_L
  max_evaluations: 100
  local_algorithm: null
  local_evaluations: 0
ablation:
  learner: xgboost
  tuned: false
  calibration: [{model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky}, {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, terms: [{kind: compliance, joints: [2, 3, 4, 5, 6]}]}, {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, terms: [{kind: gravity_shape, joints: [2, 3, 4]}]}, {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, terms: [{kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2]}]}, {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, selection: {candidates: [{kind: compliance, joints: [2, 3, 4, 5, 6]}, {kind: gravity_shape, joints: [2, 3, 4]}, {kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2]}], prior_weights: [0, 0.0001]}}]
learning_curve:
  train_sizes: []
transfer:
  target: null
  poses: [5, 10, 20]
  repeats: 20
outputs:
  leaky_ablation: false
  figures: false
