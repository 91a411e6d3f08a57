# Side grasp of a cup at its handle (dissertation 3.2.1, Fig. 3.5 and 3.8): 64 object poses x 693
# base positions = 44,352 episodes, all in the relative feature space of the table edge.
#   dx_obj   in {0.07 .. 0.77} step 0.10 m             (8 values)
#   dpsi_obj in {190 .. 330} deg step 20 deg           (8 values; normalised to (-180, 180]:
#            -170, -150, ..., -30 deg; -90 deg is the handle pointing to the robot's right)
#   dx_rob   in {-1.13 .. -0.13} step 0.05 m           (21 values)
#   dy_rob   in {-0.60 .. 1.00} step 0.05 m            (33 values)
# Run:  arplace gather configs/gather_side.yaml --store side.sqlite --jobs 2
version: 1
robot: ../robots/b21r.yaml     # relative to this file
grasp: side
arm: right
object: cup
seed: 20110301
design:
  obj_dx: [0.07, 0.77, 0.1]
  obj_dpsi: [3.3161255787892263, 5.759586531581287, 0.3490658503988659]   # 190, 330, 20 deg in rad
  rob_dx: [-1.13, -0.13, 0.05]
  rob_dy: [-0.60, 1.00, 0.05]
  rob_dpsi: 0
strategy: grid
runner: mujoco
prefilters:
  - table_distance             # base radius from the robot file: saves 6,336 episodes (3.2.2)
  - {capability_map: {file: ../maps/b21r_right.capmap}}   # kinematically unreachable (3.2.2; docs/capability-map.md)
