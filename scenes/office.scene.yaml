# The case study's kitchen (step 05, the plan choice: scenes/case_study/05_plan_choice.scene.yaml)
# in a synthetic office building of 50 m x 50 m (docs/maps.md): every pose of that scene shifted by
# (12.7, 18.7) m into the office's kitchen room, on the office's map_server map at 5 cm
# (scenes/maps/office.yaml, made by tools/make_office_map.cpp). Without grid.bounds the grid covers
# the map: 1040 x 1040 cells. `arplace query scenes/office.scene.yaml --objects obj1,obj2`; the scale
# benchmark's cases office_* (`arplace bench --cases office`).
version: 1
grid: {resolution: 0.05}
samples: {object: 100, seed: 1}
robot:
  pose: [16.2, 21.65, 3.14159]
  covariance: [[0.0016, 0], [0, 0.0016]]   # sigma 0.04 m (AMCL, 7.2)
tables:
  - name: kitchen_table
    pose: [15.8, 20.4, 1.5708]
    size: [1.2, 0.8]
    height: 0.727
    covariance: [[0.0004, 0], [0, 0.0004]]   # sigma 0.02 m
obstacles:
  - {name: worktable_1, pose: [15, 19, 0], size: [1.6, 0.6], covariance: [[0.0004, 0], [0, 0.0004]]}   # the left worktable at the bottom of Fig. 7.2
  - {name: worktable_chair, pose: [14.65, 19.55, 0], size: [0.45, 0.45], covariance: [[0.0004, 0], [0, 0.0004]]}   # the chair at worktable 1 (7.3.2)
  - {name: worktable_2, pose: [16.9, 19, 0], size: [1.2, 0.6], covariance: [[0.0004, 0], [0, 0.0004]]}   # the right worktable
  - {name: tv_table, pose: [14.7, 22.9, 0], size: [1, 0.5], covariance: [[0.0004, 0], [0, 0.0004]]}   # the TV table at the top of Fig. 7.2
  - {name: cupboard, pose: [13.95, 21.9, 0], size: [0.4, 0.6], covariance: [[0.0004, 0], [0, 0.0004]]}   # the small cupboard beneath it
  - {name: fridge, pose: [18.4, 22.8, 0], size: [0.6, 0.6]}   # static: certain
  - {name: stove_sink, pose: [18.5, 21.1, 1.5708], size: [2, 0.4]}   # stove and sink along the east wall, static
  - {name: dishwasher, pose: [18.5, 19.65, 0], size: [0.4, 0.6]}   # next to the stove (7.1), static
objects:
  - name: obj1
    on: kitchen_table
    pose: [15.63, 20.2, null]
    covariance: [[0.0009, 0], [0, 0.0009]]   # sigma 0.03 m
    types: {cup: 0.15, glass: 0.85}
  - name: obj2
    on: kitchen_table
    pose: [15.7, 20.6, null]
    covariance: [[0.0009, 0], [0, 0.0009]]   # sigma 0.03 m
    types: {cup: 0.25, glass: 0.75}
task:
  arms: [right, left]
  w_success: 30                   # [s] an empty, cheap object (7.3.3)
  w_time: 0.1                     # the task is not urgent (7.3.3)
  w_energy: 0
models: ../models
put_down: [17.95, 19.65, 0.0]       # in front of the dishwasher, facing it (east)
map: {file: maps/office.yaml, unknown: occupied}
