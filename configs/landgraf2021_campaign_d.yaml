# Measurement campaigns on Landgraf Series D (issue 32): each of 5 repeats draws its own 200
# test poses; the rest of the series is the pool. 15 random pool poses are measured first, then
# each round adds poses by the rule with the calibration (MCPC + compliance, frame and tool
# registered) fitted on the poses measured so far: random, D-optimal, maximin spread, or pipeline
# (campaign_selection.h). Geometric calibration alone (no learner).
experiment: landgraf2021_campaign_d
seed: 0
data:
  train: data/landgraf2021/Series_D/measurements_iso_cubes.csv
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split: {kind: repeated_random, train_size: 15, test_size: 200, repeats: 5}
calibration:
  model: mcpc
  robot: ur10
  tool_point: [0, 0, 131]
  trust_region: dogleg
  solver: dense_normal_cholesky
  terms: [{kind: compliance}]
learners: []
learning_curve:
  train_sizes: [15, 30, 60, 100, 200, 300, 400]
  selection: [random, d, maximin, pipeline]
  resample_test: true
  campaign: true
outputs: {figures: true}
