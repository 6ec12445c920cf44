# resolved configuration of configs/ur10_campaign_svr.yaml
experiment: ur10_campaign_svr
seed: 0
threads: 0
data:
  train: data/ur10/ur10_laser_tracker.csv
  test: null
  dialect: null
  session: null
  sessions: []
  ids: null
  repeated_poses: error
  frame: base
split:
  kind: repeated_random
  train_size: 15
  train_fraction: 0.7
  test_size: 15
  repeats: 20
  folds: 5
  shuffle: true
  test_ids: null
  every: 5
calibration:
  model: [mcpc]
  robot: ur10
  base_link: base_link
  tip_link: tool0
  tool_point: []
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
  selection: {candidates: [], prior_weights: [], folds: 5, cv: random, min_gain: 0.01}
  map: {enabled: false, joints: [], orders: [0, 2, 4, 8, 12, 16, 24, 32, 48, 64], weights: [1e-05, 0.0001, 0.001, 0.01, 0.1], geometry_weights: [1e-06, 1e-05, 0.0001, 0.001], folds: 5, cv: random, min_gain: 0.002, fit: auto, fade_rad: 0.1}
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
  samples: -1
  weights: true
  printed_eq7: false
  plateau_fraction: 0.5
learners:
  - {name: svr, label: null, features: [q, joint_sum_trig], stacking: keep, stacking_folds: 5, stacking_cv: random, fade_rad: 0.0}
tuning:
  method: grid
  per_axis: false
  inner_folds: 5
  cv: random
  learners: [svr]
  grid: {learner.C: [0.3, 1.0, 3.0, 10.0], learner.epsilon: [0.01, 0.03, 0.1], diffusion.enabled: [false, true]}
  space: []
  algorithm: GN_DIRECT_L
  max_evaluations: 100
  local_algorithm: null
  local_evaluations: 0
ablation:
  learner: gbdt
  tuned: false
learning_curve:
  train_sizes: [15, 20, 25, 30, 35, 45]
  selection: [random, d, maximin, pipeline]
  resample_test: true
  campaign: true
  noise_mm: 0.05
  residual_std_mm: 0.1
  length_scale: 0.3
transfer:
  target: null
  poses: [5, 10, 20]
  repeats: 20
  register: frame
  huber_mm: 1.0
outputs:
  leaky_ablation: false
  figures: true
