version: 1
samples: {object: 200, seed: 3}
robot:
  pose: [2.2, 1.7, 0]
  covariance: [[0.0004, 0, 0], [0, 0.0004, 0], [0, 0, 0.0009]]
camera: {pan_tilt: [0.2, 0, 1.2, 0, 0, 0], head: [0.05, 0, 0.1, 0, 0, 0]}
tables:
  - {name: t, pose: [3.1, 1.7, 0], size: [0.8, 1.2], height: 0.727}
objects:
  - name: cup
    on: t
    detection:
      pose: [0.45, 0, -0.573, 0, 0, -1.5708]
      covariance: [[0.0001, 0, 0, 0, 0, 0], [0, 0.0001, 0, 0, 0, 0], [0, 0, 0.0001, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0], [0, 0, 0, 0, 0, 0.01]]
      pan_tilt: [0, 0]
    types: {cup: 1}
models: ../models
map: {file: maps/office.yaml, unknown: free}
