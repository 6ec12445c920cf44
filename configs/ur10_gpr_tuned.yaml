# Beyond the paper: Gaussian-process regression, and the best leak-free learner of the protocol
# study (SVR) tuned on inner 5-fold CV inside each training part, over its C and epsilon and
# whether to add the ID-DE samples.
experiment: ur10_gpr_tuned
seed: 0
split: {kind: repeated_random, train_size: 42, repeats: 30}
calibration: {model: mcpc}
diffusion: {mu: [0.99], samples: 65}
learners:
  - {name: gpr}
  - {name: svr}
tuning:
  method: grid
  learners: [svr]
  inner_folds: 5
  grid:
    learner.C: [0.3, 1.0, 3.0, 10.0]
    learner.epsilon: [0.01, 0.03, 0.1]
    diffusion.samples: [0, 65]
