# resolved configuration of configs/ur10_best.yaml
experiment: ur10_best
seed: 0
threads: 0
data:
  train: data/ur10/ur10_laser_tracker.csv
  test: null
  dialect: null
  frame: base
split:
  kind: repeated_random
  train_size: 42
  train_fraction: 0.7
  test_size: 0
  repeats: 30
  folds: 5
  shuffle: true
calibration:
  model: [mcpc]
  robot: ur10
  base_link: base_link
  tip_link: tool0
  tool_point: []
  max_nominal_error: 50.0
  max_pose_error: 100.0
  pose_check: error
  rank_check: error
  outlier_threshold: 5.0
  reject_outliers: 0.0
  terms: []
  selection: {candidates: [], prior_weights: [], folds: 5, min_gain: 0.01}
  map: {enabled: false, joints: [], orders: [0, 2, 4, 8, 12, 16, 24, 32, 48, 64], weights: [1e-05, 0.0001, 0.001, 0.01, 0.1], geometry_weights: [1e-06, 1e-05, 0.0001, 0.001], folds: 5, min_gain: 0.002, fit: auto}
  loss: none
  solver: dense_qr
  trust_region: levenberg_marquardt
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
  samples: 65
  weights: true
  printed_eq7: false
  plateau_fraction: 0.5
learners:
  - {name: svr, label: svr_joint_sums, features: [q, joint_sum_trig], stacking: keep, stacking_folds: 5}
  - {name: svr, label: svr_q, features: [q], stacking: keep, stacking_folds: 5}
tuning:
  method: grid
  per_axis: false
  inner_folds: 5
  learners: []
  grid: {learner.C: [0.3, 1.0, 3.0, 10.0], learner.epsilon: [0.01, 0.03, 0.1], diffusion.samples: [0, 65], calibration.map.enabled: [false, true]}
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
outputs:
  leaky_ablation: false
  figures: true
