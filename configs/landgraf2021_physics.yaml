# Physically grounded error terms on the Landgraf 2021 Series D poses (632 poses, T-Mac in the
# tracker frame): 300 training / 300 test poses, 10 draws, the same split as
# landgraf2021_series_d_curve's last point. Terms chosen per training part by 5-fold inner CV
# (tables/selection.md); learners on top; ablation: XGBoost on geometry alone, on each term
# (no prior) and on the selected terms, paired against geometry alone.
experiment: landgraf2021_physics
seed: 0
data:
  train: data/landgraf2021/Series_D/measurements_iso_cubes.csv
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split: {kind: repeated_random, train_size: 300, test_size: 300, repeats: 10}
calibration:
  model: mcpc
  robot: ur10
  tool_point: [0, 0, 131]
  trust_region: dogleg
  solver: dense_normal_cholesky
  selection: &selection
    candidates:
      - {kind: compliance, joints: [2, 3, 4, 5, 6]}
      - {kind: gravity_shape, joints: [2, 3, 4]}
      - {kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2]}
    prior_weights: [0, 0.0001]
diffusion: {mu: [0.99], samples: -1}
learners:
  - {name: xgboost}
  - {name: gpr, hyper_prior_sd: 1.0}
ablation:
  learner: xgboost
  calibration:
    - {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky}
    - {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, terms: [{kind: compliance, joints: [2, 3, 4, 5, 6]}]}
    - {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, terms: [{kind: gravity_shape, joints: [2, 3, 4]}]}
    - {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, terms: [{kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2]}]}
    - {model: mcpc, robot: ur10, tool_point: [0, 0, 131], trust_region: dogleg, solver: dense_normal_cholesky, selection: *selection}
outputs: {figures: false}
