# The pipeline recommended for a few-shot campaign of this UR10 (about 60 tracker poses in one
# region), chosen on the 60 shipped poses (results/README.md, "best pipelines"): MCPC; SVR with
# ID-DE on the joint angles and the sums of the parallel joints' angles (joint_sum_trig), its C,
# epsilon, the number of ID-DE samples and whether a joint error map is fitted under it all chosen
# by grid search on each training part's inner 5-fold CV. On 42 poses the map's own CV favours it
# but the pipeline's CV does not (chosen in 3 of 30 splits): the tuner decides per data set, and
# on random poses over the whole workspace (issue 27's hidden series) the map is what wins.
# The second learner is today's best of results/README.md (ur10_gpr_tuned: SVR on q) under the
# same tuning, for the paired test (tables/against_first.md); 30 seeded random 42/18 splits.
experiment: ur10_best
seed: 0
split: {kind: repeated_random, train_size: 42, repeats: 30}
calibration: {model: mcpc}
diffusion: {mu: [0.99], samples: 65}
learners:
  - {name: svr, label: svr_joint_sums, features: [q, joint_sum_trig]}
  - {name: svr, label: svr_q}
tuning:
  method: grid
  inner_folds: 5
  grid:
    learner.C: [0.3, 1.0, 3.0, 10.0]
    learner.epsilon: [0.01, 0.03, 0.1]
    diffusion.samples: [0, 65]
    calibration.map.enabled: [false, true]
