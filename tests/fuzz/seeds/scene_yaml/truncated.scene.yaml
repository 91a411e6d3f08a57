version: 1
grid: {resolution: 0.05, bounds: [0.0, -0.5, 6.0, 5.0]}
samples: {object: 100, seed: 7}
robot:
  pose: [4.5, 3.9, -1.5708]
  covariance: [[0.0016, 0], [0, 0.0016]]
tables:
  - name: kitchen_table
    pose: [3.1, 1.7, 1.5708]
    size: [1.2, 0.8]
    height: 0.727
    covariance: [[0.0004, 0], [0, 0.0004]]
  - name: round_table
    pose: [1.0, 4.0, 0.0]
    round: {radius: 0.5, sides: 11}
  - name: poly_table
    pose: [5.0, 0.5, 0.0]
    polygon: [[-0.3, -0.3], [0.3, -0.3], [0.0, 0.3]]
obstacles:
  - {name: chair, p