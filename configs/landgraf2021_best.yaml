# The pipeline recommended for a data-rich laser-tracker campaign of this UR10 (hundreds to
# thousands of random poses), chosen on Landgraf Series A and D only (results/README.md, "best
# pipelines"): MCPC; compliance if the training part's inner CV takes it; a joint error map
# (per joint a Fourier series of its angle, orders 0-64 and ridge by inner CV, second linear stage
# or joint solve by inner CV); XGBoost on the map's residual only where its inner CV beats the
# map alone (stacking: auto), its residual fading to 0 within 0.3 rad beyond the training poses'
# joint ranges (fade_rad: a learner must not extrapolate where nobody measured). No ID-DE: with
# hundreds of poses it changed nothing measurable on A or D and doubles the learner's cost. Every
# choice is made on each training part alone.
#
# Default: Series D, 5 seeded random 300/300 splits. Any other pose file, tracker or base frame:
#   idcal run configs/landgraf2021_best.yaml --set data.train=TRAIN.csv --set data.test=TEST.csv \
#     --set split.kind=holdout [--set data.dialect=null] [--set data.frame=base] \
#     [--set calibration.tool_point=[x,y,z]] [--set calibration.robot=ur10e]
# The first learner is the recommended pipeline; random forest on the same geometry is
# there to compare against (paired over the same splits: tables/against_first.md).
experiment: landgraf2021_best
seed: 0
data:
  train: data/landgraf2021/Series_D/measurements_iso_cubes.csv
  dialect: configs/data/landgraf2021.yaml
  frame: instrument
split: {kind: repeated_random, train_size: 300, test_size: 300, repeats: 5}
calibration:
  model: [mcpc]
  robot: ur10
  tool_point: [0, 0, 131]  # start of the registration (the T-Mac point on the flange axis)
  trust_region: dogleg
  solver: dense_normal_cholesky
  selection: {candidates: [{kind: compliance}]}
  map: {enabled: true}
diffusion: {enabled: false}
learners:
  - {name: xgboost, label: map+xgboost, stacking: auto, fade_rad: 0.3}
  - {name: random_forest, label: map+random_forest, stacking: auto, fade_rad: 0.3}
outputs: {figures: true}
