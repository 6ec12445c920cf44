# Where the time of a large learner comparison goes (issue 33): Landgraf Series A, one seeded
# 1,387/1,386 split, MCPC with compliance chosen by inner CV and the joint error map (as in
# landgraf2021_best), ID-DE on the training part (every 2 m g candidate: 2,774 virtual rows),
# the paper's seven learners without ID-DE, with it and leaky (3 variants). metrics.json
# `timings` gives wall and CPU time per stage, per model and per learner variant.
#   idcal run configs/landgraf2021_a1387_timing.yaml
experiment: landgraf2021_a1387_timing
seed: 0
data:
  train: data/landgraf2021/Series_A/measurements_grid.csv
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split: {kind: repeated_random, train_size: 1387, test_size: 1386, repeats: 1}
calibration:
  model: [mcpc]
  robot: ur10
  tool_point: [0, 0, 93]
  trust_region: dogleg
  solver: dense_normal_cholesky
  selection: {candidates: [{kind: compliance}]}
  map: {enabled: true}
diffusion: {enabled: true, membership: normal, skew: mtd, mu: [0.99], samples: -1, weights: true}
learners:
  - {name: gbdt, n_estimators: 100, learning_rate: 0.1, max_depth: 3}
  - {name: xgboost}
  - {name: random_forest}
  - {name: bayesian_ridge}
  - {name: sgd}
  - {name: svr, C: 1.0, epsilon: 0.1}
  - {name: mlp}
outputs: {leaky_ablation: true, figures: false}
