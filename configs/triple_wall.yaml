# triple-wall (paper Fig. 4a / Fig. 5): three soft walls across the corridor, each with a gap on
# alternating sides, so a deformation-free detour exists; a rigid cube moves from one end to the
# other. 8 mm voxels, 30 x 60 x 30 = 54 000 voxels. This is pliant's default scenario.
name: triple_wall
description: three soft walls with alternating gaps; rigid 48 mm cube robot
grid:
  origin: [0.0, 0.0, 0.0]
  size: [0.24, 0.48, 0.24]        # 30 x 60 x 30 voxels
  resolution: 0.008
  outside: infeasible
materials:
  foam: {deformability: 0.5, sensitivity: 1.0}
environment:
  - name: wall1
    shape: box
    size: [0.176, 0.016, 0.24]
    pose: {position: [0.088, 0.128, 0.12]}
    material: foam
  - name: wall2
    shape: box
    size: [0.176, 0.016, 0.24]
    pose: {position: [0.152, 0.248, 0.12]}
    material: foam
  - name: wall3
    shape: box
    size: [0.176, 0.016, 0.24]
    pose: {position: [0.088, 0.368, 0.12]}
    material: foam
robot:
  shape: box
  size: [0.048, 0.048, 0.048]     # 6 x 6 x 6 = 216 points
  material: rigid
start: {position: [0.12, 0.04, 0.12]}
goal: {position: [0.12, 0.44, 0.12]}
planner:
  name: astar
  seed: 1
  time_limit: 30
  params: {p: 0.5, connectivity: 26}
# The paper's hard/soft combinations (pliant plan/sweep/inspect --variant NAME). Without a variant
# the scenario is hard_robot_soft_env.
variants:
  hard_robot_soft_env: {}
  soft_robot_soft_env: {robot: {deformability: 0.5, sensitivity: 2.0}}
  soft_robot_hard_env: {robot: {deformability: 0.5, sensitivity: 2.0}, materials: {foam: rigid}}
  hard_robot_hard_env: {materials: {foam: rigid}}   # fully rigid: only the detour remains
