# resolved configuration of configs/landgraf2021_series_a_curve.yaml
experiment: landgraf2021_series_a_curve
seed: 0
threads: 0
data:
  train: data/landgraf2021/Series_A/measurements_grid.csv
  test: null
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split:
  kind: repeated_random
  train_size: 0
  train_fraction: 0.7
  test_size: 2000
  repeats: 5
  folds: 5
  shuffle: true
calibration:
  model: [mcpc]
  robot: ur10
  base_link: base_link
  tip_link: tool0
  tool_point: [0.0, 0.0, 93.0]
  max_nominal_error: 50.0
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
  - {name: gbdt, features: [q]}
  - {name: xgboost, features: [q]}
  - {name: random_forest, features: [q]}
  - {name: bayesian_ridge, features: [q]}
  - {name: sgd, features: [q]}
  - {name: svr, features: [q]}
  - {name: mlp, features: [q]}
  - {name: gpr, features: [q]}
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
  learner: gbdt
learning_curve:
  train_sizes: [30, 60, 100, 200, 500, 1000, 5000]
transfer:
  target: null
  poses: [5, 10, 20]
  repeats: 20
outputs:
  leaky_ablation: false
  figures: true
