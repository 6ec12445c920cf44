# How many poses, and which (issue 12): learning curves on the 60 shipped UR10 poses with the
# training poses chosen from a pool by each rule. Each of 20 repeats draws its own 15 test poses
# (learning_curve.resample_test); the other 45 are the pool; the training poses of each size are
# chosen from the pool at random or by a pose-selection criterion on their joint angles alone
# (D-optimal, E-optimal, maximin spread; MCPC at its nominal parameters). 45 = the whole pool.
# Pipelines: MCPC alone, and SVR (joint angles + joint_sum_trig features, all ID-DE samples)
# tuned by inner CV.
experiment: ur10_pose_selection
seed: 0
split: {kind: repeated_random, train_size: 15, test_size: 15, repeats: 20}
calibration: {model: mcpc}
diffusion: {mu: [0.99], samples: -1}
learners:
  - {name: svr, features: [q, joint_sum_trig]}
tuning:
  method: grid
  learners: [svr]
  inner_folds: 5
  grid:
    learner.C: [0.3, 1.0, 3.0, 10.0]
    learner.epsilon: [0.01, 0.03, 0.1]
    diffusion.enabled: [false, true]
learning_curve:
  train_sizes: [15, 20, 25, 30, 45]
  selection: [random, d, e, maximin]
  resample_test: true
outputs: {figures: true}
