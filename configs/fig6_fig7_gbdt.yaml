# Figs. 6 and 7: per-axis predicted vs measured residuals, and per-axis mean / max error before
# (nominal, geometric) and after compensation, for ID-GBDTs (mu = 0.99, 65 samples).
experiment: fig6_fig7_gbdt
seed: 0
split: {kind: repeated_random, train_size: 42, repeats: 30}
calibration: {model: mcpc}
diffusion: {mu: [0.99], samples: 65}
learners:
  - {name: gbdt}
