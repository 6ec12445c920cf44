calibration:
  model: mcpc
  robot: robots/ur5e.yaml
  tool_point: [0, 0, 100]
  terms: [{kind: harmonics, joints: [2, 3], orders: [1]}]
tuning: {method: grid, grid: {learning_rate: [0.05, 0.1]}}
learners: [{name: gbdt}]
learning_curve: {train_sizes: [20, 30]}
