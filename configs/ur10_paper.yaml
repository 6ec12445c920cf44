# The main job (README's first command): the paper's pipeline on the 60 shipped UR10 poses under
# the leak-free protocol. MCPC geometric calibration on each training part, ID-DE on the training
# part only, the paper's seven learners with and without ID-DE, and the membership value x
# generated count ablation for GBDT (the paper's Fig. 5). Figures: Fig. 4 (learners), Fig. 5
# (ablation), Fig. 6 (per-axis predicted vs measured residuals), Fig. 7 (per-axis errors).
experiment: ur10_paper
seed: 0
data:
  train: data/ur10/ur10_laser_tracker.csv
  test: null
split: {kind: repeated_random, train_size: 42, repeats: 30}
calibration: {model: mcpc, robot: ur10, loss: none}
residuals: {source: calibration}
diffusion: {enabled: true, membership: normal, skew: mtd, mu: [0.99], samples: 65, weights: true}
learners:
  - {name: gbdt, n_estimators: 100, learning_rate: 0.1, max_depth: 3}
  - {name: xgboost}
  - {name: random_forest}
  - {name: bayesian_ridge}
  - {name: sgd}
  - {name: svr, C: 1.0, epsilon: 0.1}
  - {name: mlp}
tuning: {method: none}
ablation:
  learner: gbdt
  diffusion.mu: [[0.95], [0.96], [0.97], [0.98], [0.99], [0.995]]
  diffusion.samples: [0, 10, 20, 30, 42, 55, 65, 75, 84]
outputs: {leaky_ablation: true, figures: true}
