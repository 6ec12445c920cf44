# resolved configuration of configs/ur10_physics.yaml
experiment: ur10_physics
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
  terms: []
  selection: {candidates: [{kind: compliance, joints: [2, 3, 4, 5, 6], orders: [1, 2], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}, {kind: gravity_shape, joints: [2, 3, 4], orders: [1, 2], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}, {kind: harmonics, joints: [2, 3], orders: [1], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}, {kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2], payload: false, start: 0.0, gravity: [0.0, 0.0, -1.0]}], prior_weights: [0.0, 0.0001, 0.001, 0.01], folds: 5, min_gain: 0.01}
  loss: none
  solver: dense_qr
  trust_region: levenberg_marquardt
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
  samples: 65
  weights: true
  printed_eq7: false
  plateau_fraction: 0.5
learners:
  - {name: gbdt, features: [q]}
  - {name: svr, features: [q]}
  - {name: gpr, features: [q], hyper_prior_sd: 1.0}
  - {name: kernel_ridge, features: [q, joint_sum_trig]}
  - {name: ensemble, features: [q, joint_sum_trig], gpr.hyper_prior_sd: 1.0, members: "svr,gpr"}
tuning:
  method: grid
  per_axis: false
  inner_folds: 5
  learners: [svr]
  grid: {learner.C: [0.3, 1.0, 3.0, 10.0], learner.epsilon: [0.01, 0.03, 0.1], diffusion.samples: [0, 65]}
  space: []
  algorithm: GN_DIRECT_L
  max_evaluations: 100
  local_algorithm: null
  local_evaluations: 0
ablation:
  learner: svr
  tuned: true
  calibration: [{model: mcpc}, {model: mcpc, terms: [{kind: compliance, joints: [2, 3, 4, 5, 6]}]}, {model: mcpc, terms: [{kind: gravity_shape, joints: [2, 3, 4]}]}, {model: mcpc, terms: [{kind: harmonics, joints: [2, 3], orders: [1]}]}, {model: mcpc, selection: {candidates: [{kind: compliance, joints: [2, 3, 4, 5, 6]}, {kind: gravity_shape, joints: [2, 3, 4]}, {kind: harmonics, joints: [2, 3], orders: [1]}, {kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2]}], prior_weights: [0, 0.0001, 0.001, 0.01]}}]
  learners: [[{name: svr}], [{name: svr, features: [q, joint_sum_trig]}]]
learning_curve:
  train_sizes: []
transfer:
  target: null
  poses: [5, 10, 20]
  repeats: 20
outputs:
  leaky_ablation: false
  figures: true
