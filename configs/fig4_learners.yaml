# Fig. 4: the paper's seven learners with and without ID-DE (MAE, MSE, R^2), leak-free, with the
# leaky ablation beside them for comparison.
experiment: fig4_learners
seed: 0
split: {kind: repeated_random, train_size: 42, repeats: 30}
calibration: {model: mcpc}
diffusion: {mu: [0.99], samples: 65}
learners:
  - {name: gbdt}
  - {name: xgboost}
  - {name: random_forest}
  - {name: bayesian_ridge}
  - {name: sgd}
  - {name: svr}
  - {name: mlp}
outputs: {leaky_ablation: true}
