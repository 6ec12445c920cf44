# Measurement campaigns on the 60 shipped UR10 poses (issue 32): each of 20 repeats draws its own
# 15 test poses (the other 45 are the pool, as in ur10_pose_selection), measures 10 random pool
# poses first, then adds 5 per round by the rule with the MCPC calibration fitted on the poses
# measured so far: random, D-optimal, maximin spread, or pipeline (the integrated position
# variance over the pool of the calibrated geometry plus a residual process, whose std-dev comes
# from the current fit: campaign_selection.h). Geometric calibration alone (no learner).
experiment: ur10_campaign
seed: 0
split: {kind: repeated_random, train_size: 10, test_size: 15, repeats: 20}
calibration: {model: mcpc}
learners: []
learning_curve:
  train_sizes: [10, 15, 20, 25, 30, 35, 45]
  selection: [random, d, maximin, pipeline]
  resample_test: true
  campaign: true
outputs: {figures: true}
