name: tiny
joints:
  - {name: j1, theta: 0.0, d: 100.0, a: 0.0, alpha: 1.5707963267948966, lower: -3, upper: 3}
  - {name: j2, theta: 0.1, d: 0.0, a: 300.0, alpha: 0.0}
base: [0, 0, 0, 0, 0, 0]
tool_point: [1, 2, 3]
links:
  - {mass: 1.0, com: [0, 0, 10]}
  - {mass: 2.0, com: [100, 0, 0]}
payload: {mass: 0.5, com: [0, 0, 5]}
