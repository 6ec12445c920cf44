# resolved configuration of configs/landgraf2021_a1387_timing.yaml
experiment: landgraf2021_a1387_timing
seed: 0
threads: 0
data:
  train: data/landgraf2021/Series_A/measurements_grid.csv
  test: null
  dialect: configs/data/landgraf2021.yaml
  session: null
  sessions: []
  ids: null
  repeated_poses: error
  frame: instrument
split:
  kind: repeated_random
  train_size: 1387
  train_fraction: 0.7
  test_size: 1386
  repeats: 1
  folds: 5
  shuffle: true
  test_ids: null
  every: 5
calibration:
  model: [mcpc]
  robot: ur10
  base_link: base_link
  tip_link: tool0
  tool_point: [0.0, 0.0, 93.0]
  max_nominal_error: 50.0
  min_nominal_error: 0.01
  max_pose_error: 100.0
  pose_check: error
  rank_check: error
  reach_check: warning
  outlier_threshold: 5.0
  outlier_floor_mm: 0.01
  reject_outliers: 0.0
  reject_max_share: 0.2
  terms: []
  selection: {candidates: [{kind: compliance, joints: [], orders: [1, 2], max_order: 16, payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0], range: [], fade_rad: 0.1}], prior_weights: [], folds: 5, cv: random, min_gain: 0.01}
  map: {enabled: true, joints: [], orders: [0, 2, 4, 8, 12, 16, 24, 32, 48, 64], weights: [1e-05, 0.0001, 0.001, 0.01, 0.1], geometry_weights: [1e-06, 1e-05, 0.0001, 0.001], folds: 5, cv: random, min_gain: 0.002, fit: auto, fade_rad: 0.1}
  loss: none
  solver: dense_normal_cholesky
  trust_region: dogleg
  max_iterations: 200
  function_tolerance: 1e-14
  gradient_tolerance: 1e-14
  parameter_tolerance: 1e-12
  roundoff_rejections: 2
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
  - {name: gbdt, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0, learning_rate: 0.1, max_depth: 3, n_estimators: 100}
  - {name: xgboost, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0}
  - {name: random_forest, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0}
  - {name: bayesian_ridge, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0}
  - {name: sgd, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0}
  - {name: svr, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0, C: 1.0, epsilon: 0.1}
  - {name: mlp, label: null, features: [q], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0}
tuning:
  method: none
  per_axis: false
  inner_folds: 5
  cv: random
  learners: []
  grid: {}
  space: []
  algorithm: GN_DIRECT_L
  max_evaluations: 100
  local_algorithm: null
  local_evaluations: 0
ablation:
  learner: gbdt
  tuned: false
learning_curve:
  train_sizes: []
  selection: [random]
  resample_test: false
transfer:
  target: null
  poses: [5, 10, 20]
  repeats: 20
  register: frame
  huber_mm: 1.0
outputs:
  leaky_ablation: true
  figures: false
