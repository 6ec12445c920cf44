# Joint error maps on Landgraf Series D (632 iso-cube poses, tracker frame, positions only): MCPC
# with the error terms chosen by calibration.selection on each training part's own inner CV
# (compliance, a map of joint 1 or of joint 2 to order 32, a map of the wrist joints to order 16,
# and the prior's weight), nested in 5 seeded random 300/300 splits; the test poses never take
# part in the choice. The same session and joint regions as the training poses (interpolation).
# Baseline and fixed maps: the same config with --set calibration.selection.candidates=[]
# --set calibration.selection.prior_weights=[] (and --set calibration.terms=[...]); see
# results/README.md.
experiment: landgraf2021_series_d_joint_map
seed: 0
data:
  train: data/landgraf2021/Series_D/measurements_iso_cubes.csv
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split: {kind: repeated_random, train_size: 300, test_size: 300, repeats: 5}
calibration:
  model: [mcpc]
  robot: ur10
  tool_point: [0, 0, 131]
  solver: dense_normal_cholesky
  selection:
    candidates:
      - {kind: compliance}
      - {kind: joint_map, joints: [1], max_order: 32}
      - {kind: joint_map, joints: [2], max_order: 32}
      - {kind: joint_map, joints: [3, 4, 5, 6], max_order: 16}
    prior_weights: [0, 0.001, 0.01]
learners: []
outputs: {figures: false}
