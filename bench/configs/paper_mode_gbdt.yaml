# The whole-process benchmark of scripts/bench_ratios.sh (issue: speed): paper mode (the data
# set's residual columns), 30 random 42/18 splits, GBDT per axis without and with ID-DE; the
# same work as bench/references.py --paper-mode-run in scikit-learn.
experiment: bench_paper_mode_gbdt
seed: 0
split: {kind: repeated_random, train_size: 42, repeats: 30}
residuals: {source: columns}
diffusion: {mu: [0.99], samples: 65}
learners:
  - {name: gbdt}
