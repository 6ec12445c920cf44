# Does a calibration transfer between sessions? Fit on all 11,911 poses of Landgraf Series A, then
# on Series D (another tracker station and T-Mac mount) re-register only the tracker frame and the
# tool on k = 5, 10, 20 random poses (the links and the learner stay as fitted on A) and test on
# the other D poses; 20 random choices per k. Orientation (T-Mac) and positions are both fitted:
# `--set calibration.orientation=false` gives the position-only comparison.
experiment: landgraf2021_transfer
seed: 0
data:
  train: data/landgraf2021/Series_A/measurements_grid.csv
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
calibration:
  model: [mcpc]
  robot: ur10
  tool_point: [0, 0, 93]
  orientation: true
  orientation_weight: 100  # mm per rad: 1 mrad of orientation error counts as 0.1 mm
  trust_region: dogleg
  solver: dense_normal_cholesky
diffusion: {enabled: false}  # 11,911 real poses: no few-shot enhancement
learners:
  - {name: gbdt}
  - {name: xgboost}
  - {name: random_forest}
  - {name: bayesian_ridge}
  - {name: sgd}
  - {name: svr}
  - {name: mlp}
  - {name: gpr}
transfer:
  target: data/landgraf2021/Series_D/measurements_iso_cubes.csv
  poses: [5, 10, 20]
  repeats: 20
  register: frame_and_tool  # D has another T-Mac mount: the tool is re-registered too
  huber_mm: 0               # least squares, as in the committed runs
outputs: {figures: false}
