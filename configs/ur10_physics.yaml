# Physically grounded error terms on the 60 shipped UR10 poses (results/README.md, "ur10_physics").
#
# Main part: MCPC with the terms chosen by greedy forward selection on each training part's own
# 5-fold CV (calibration.selection; the outer test poses never take part), the prior's weight
# chosen by the same CV; then the learners on the residual that geometry leaves. The calibration
# table shows the elasto-geometric model, tables/selection.md what was chosen per split and the
# optimism of inner-CV and non-nested selection. Fig. 6 is redrawn for ID-GBDTs on this geometry.
#
# Ablation (tables/ablation_paired.md): tuned SVR with ID-DE (the best learner-only pipeline of
# ur10_gpr_tuned) on geometry alone, on each single term (no prior), and on the selected terms,
# each with the joint angles alone and with the physics features joint_sum_trig; every cell
# paired against the first (geometry alone, q: the learner-only pipeline).
experiment: ur10_physics
seed: 0
split: {kind: repeated_random, train_size: 42, repeats: 30}
calibration:
  model: mcpc
  selection: &selection
    candidates:
      - {kind: compliance, joints: [2, 3, 4, 5, 6]}
      - {kind: gravity_shape, joints: [2, 3, 4]}
      - {kind: harmonics, joints: [2, 3], orders: [1]}
      - {kind: harmonics, joints: [1, 2, 3, 4, 5, 6], orders: [1, 2]}
    prior_weights: [0, 0.0001, 0.001, 0.01]
diffusion: {mu: [0.99], samples: 65}
learners:
  - {name: gbdt}
  - {name: svr}
  - {name: gpr, hyper_prior_sd: 1.0}
  - {name: kernel_ridge, features: [q, joint_sum_trig]}
  - {name: ensemble, members: "svr,gpr", gpr.hyper_prior_sd: 1.0, features: [q, joint_sum_trig]}
tuning:
  method: grid
  learners: [svr]
  inner_folds: 5
  grid:
    learner.C: [0.3, 1.0, 3.0, 10.0]
    learner.epsilon: [0.01, 0.03, 0.1]
    diffusion.samples: [0, 65]
ablation:
  learner: svr
  tuned: true
  calibration:
    - {model: mcpc}
    - {model: mcpc, terms: [{kind: compliance, joints: [2, 3, 4, 5, 6]}]}
    - {model: mcpc, terms: [{kind: gravity_shape, joints: [2, 3, 4]}]}
    - {model: mcpc, terms: [{kind: harmonics, joints: [2, 3], orders: [1]}]}
    - {model: mcpc, selection: *selection}
  learners:
    - [{name: svr}]
    - [{name: svr, features: [q, joint_sum_trig]}]
