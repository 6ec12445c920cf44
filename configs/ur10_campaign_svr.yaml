# The UR10 campaigns of configs/ur10_campaign.yaml with a learner (issue 32): each of 20 repeats
# draws its own 15 test poses (the other 45 are the pool), measures 15 random pool poses first,
# then adds 5 per round by the rule with the MCPC calibration fitted on the poses measured so far.
# Pipelines: MCPC alone, and SVR on [q, joint_sum_trig] tuned by inner 5-fold CV on each training
# part (C x epsilon x ID-DE on/off), as in configs/ur10_pose_selection.yaml.
experiment: ur10_campaign_svr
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
  train_sizes: [15, 20, 25, 30, 35, 45]
  selection: [random, d, maximin, pipeline]
  resample_test: true
  campaign: true
outputs: {figures: true}
