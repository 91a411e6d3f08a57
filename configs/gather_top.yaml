# Top grasp of a glass (dissertation 3.6.2, Fig. 3.24): 35 object poses x 693 base positions =
# 24,255 episodes in the relative feature space.
#   dx_obj   in {0.07 .. 0.67} step 0.10 m             (7 values)
#   dpsi_obj in {210 .. 330} deg step 30 deg           (5 values; normalised: -150 .. -30 deg)
#   dx_rob   in {-1.13 .. -0.13} step 0.05 m           (21 values)
#   dy_rob   in {-0.60 .. 1.00} step 0.05 m            (33 values)
# Run:  arplace gather configs/gather_top.yaml --store top.sqlite --jobs 2
version: 1
robot: ../robots/b21r.yaml
grasp: top
arm: right
object: glass
seed: 20110302
design:
  obj_dx: [0.07, 0.67, 0.1]
  obj_dpsi: [3.6651914291880923, 5.759586531581287, 0.5235987755982988]   # 210, 330, 30 deg in rad
  rob_dx: [-1.13, -0.13, 0.05]
  rob_dy: [-0.60, 1.00, 0.05]
  rob_dpsi: 0
strategy: grid
runner: mujoco
prefilters:
  - table_distance
  - {capability_map: {file: ../maps/b21r_right.capmap}}   # kinematically unreachable (3.2.2; docs/capability-map.md)
